"""The ament_python docstring check (ament_pep257)."""

import os

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PATHS = [os.path.join(REPO, p) for p in ('hybrid_actuator_sim', 'test', 'benchmarks',
                                         'launch', 'setup.py')]


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    from ament_pep257.main import main

    assert main(argv=PATHS) == 0, 'Found code style errors / warnings'
