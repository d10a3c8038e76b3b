#!/usr/bin/env bash
# Set up .venv and run the whole test suite. Extra arguments go to pytest, in both passes.
# Test-only tools, outside the repository: Foxglove's npm packages (to read our logs as
# Foxglove does) in ~/.cache/hybrid_actuator_sim/npm, and Debian's chromium (to look at the
# HTML report). Where they cannot be installed, their tests skip and say why.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
# The test-only tools install in the background, beside the parallel pass (none of its
# tests uses them: those that do are marked wall_clock or test_tools and run in the second
# pass, after the install). On a fresh machine that is most of a minute off the run.
NPM_CACHE="${XDG_CACHE_HOME:-$HOME/.cache}/hybrid_actuator_sim/npm"
install_test_tools() {
  if command -v npm >/dev/null && [ ! -d "$NPM_CACHE/node_modules/@foxglove/rosmsg2-serialization" ]; then
    mkdir -p "$NPM_CACHE"
    npm install --prefix "$NPM_CACHE" --no-audit --no-fund --silent \
      @mcap/core@2 @mcap/support@1 @foxglove/rosmsg@5.0.5 @foxglove/rosmsg2-serialization@3 \
      >/dev/null 2>&1 || echo "note: npm could not install Foxglove's packages; their test will skip"
  fi
  if ! command -v chromium >/dev/null && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    { apt-get install -y -q chromium || { apt-get update -q && apt-get install -y -q chromium; }; } \
      >/dev/null 2>&1 || echo "note: could not install chromium; the HTML browser test will skip"
  fi
}
install_test_tools &
tools=$!
# Loopback-only DDS discovery, and a domain of our own so leftover nodes do not cross.
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$(( $$ % 100 + 100 ))}"
# Two passes. The tests that keep no wall clock share both cores (pytest-xdist, a file's
# tests on one worker, so a module's shared runs are made once); then the tests that start a
# node or check a real-time plant's timing run one at a time, as a plant beside a busy core
# drops ticks.
# Exit 5 is pytest's "nothing selected": fine for one pass that extra arguments empty.
parallel=0 serial=0
.venv/bin/python -m pytest -q -n 2 --dist loadfile -m 'not wall_clock and not test_tools' "$@" \
  || parallel=$?
wait "$tools" || true
.venv/bin/python -m pytest -q -m 'wall_clock or test_tools' "$@" || serial=$?
if [ "$parallel" = 5 ] && [ "$serial" = 5 ]; then exit 5; fi
for code in "$parallel" "$serial"; do
  case "$code" in 0 | 5) ;; *) exit "$code" ;; esac
done
