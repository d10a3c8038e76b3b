#!/usr/bin/env bash
# Create .venv (once) and install the package with its test, plot, MCAP, study (Dask) and
# ROS 2 extras.
# Sourced by scripts/run.sh and scripts/test.sh; safe to run again (pip skips what is there).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
# A regular install (not -e): setuptools' editable installs skip data_files, and the
# share/ configs and lib/hybrid_actuator_sim/ wrappers must land in the prefix. pip
# rebuilds a local directory every time, so the installed copy is always current.
# pip byte-compiles what it installs one file at a time: 45 of a fresh set-up's 100 s here.
# compileall does it on every core, skipping the packages' own test suites: 73 s in all.
.venv/bin/python -m pip install --quiet --disable-pip-version-check --no-compile \
  '.[test,plot,mcap,study,ros]'
.venv/bin/python -m compileall -q -j 0 -x '/tests?/' .venv/lib/python*/site-packages >/dev/null
