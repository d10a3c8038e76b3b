"""The ament_python docstring check (ament_pep257)."""

import pytest

from conftest import LINT_PATHS


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    from ament_pep257.main import main

    assert main(argv=LINT_PATHS) == 0, 'Found code style errors / warnings'
