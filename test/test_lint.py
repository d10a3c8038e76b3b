"""Linters as tests (flake8, pep257 via pydocstyle), configured in setup.cfg."""

import os
import subprocess
import sys

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PATHS = ['hybrid_actuator_sim', 'test', 'benchmarks', 'setup.py']


@pytest.mark.parametrize('tool', ['flake8', 'pydocstyle'])
def test_linter_is_clean(tool):
    result = subprocess.run([sys.executable, '-m', tool, *PATHS], cwd=REPO,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
