#!/usr/bin/env bash
# Create .venv (once) and install the package with its test, plot, MCAP, study (Dask) and
# ROS 2 extras.
# Sourced by scripts/run.sh and scripts/test.sh; safe to run again (what is there stays).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
EXTRAS='.[test,plot,mcap,study,ros]'
# A regular install (not -e): setuptools' editable installs skip data_files, and the
# share/ configs and lib/hybrid_actuator_sim/ wrappers must land in the prefix. The package
# is rebuilt every time, so the installed copy is always current.
# uv (from PyPI) fetches and unpacks the wheels in parallel: about 10 s of a fresh set-up
# here, where pip takes 55 s. Where uv cannot be had or cannot install, pip does the same
# install. Neither byte-compiles: compileall does, on every core, without the packages' own
# test suites (this environment may set PYTHONDONTWRITEBYTECODE, and uncompiled, the
# suite's imports took 7.5 s against 2.9 s).
if ! { .venv/bin/python -m pip install --quiet --disable-pip-version-check uv >/dev/null 2>&1 \
    && .venv/bin/uv pip install --quiet --python .venv/bin/python \
        --reinstall-package hybrid_actuator_sim "$EXTRAS"; }; then
  echo "note: uv was not available; installing with pip (slower)"
  .venv/bin/python -m pip install --quiet --disable-pip-version-check --no-compile "$EXTRAS"
fi
.venv/bin/python -m compileall -q -j 0 -x '/tests?/' .venv/lib/python*/site-packages >/dev/null
