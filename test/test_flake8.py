"""The ament_python flake8 check (ament_flake8: 99 columns, the ROS 2 rules)."""

import pytest

from conftest import LINT_PATHS


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    from ament_flake8.main import main_with_errors

    rc, errors = main_with_errors(argv=LINT_PATHS)
    assert rc == 0, f'Found {len(errors)} code style errors / warnings:\n' + '\n'.join(errors)
