#!/usr/bin/env bash
# Set up .venv and run the whole test suite. Extra arguments go to pytest, in every pass.
# Test-only tools, outside the repository: Foxglove's npm packages (to read our logs as
# Foxglove does) in ~/.cache/hybrid_actuator_sim/npm, and Debian's chromium (to look at the
# HTML report). Where they cannot be installed, their tests skip and say why.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
# The test-only tools install in the background, beside the first two passes (the tests
# that use them are marked test_tools and run last, after the install). On a fresh
# machine that is most of a minute off the run.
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
domain="${ROS_DOMAIN_ID:-$(( $$ % 100 + 100 ))}"
# Three passes, the first two at once:
# - the tests that keep no wall clock share both cores (pytest-xdist, a file's tests on
#   one worker, so a module's shared runs are made once), in the background, in a session
#   of their own at the lowest priority (nice 19 for the session's scheduling group, Linux's
#   autogroup, and for its processes): they take only the CPU the timed pass leaves idle.
#   Its workers talk DDS on $domain and $domain + 31 (test/conftest.py);
# - the tests that start a node or check a real-time plant's timing run one at a time, at
#   normal priority, on a domain of their own ($domain + 62);
# - then, the tools installed, the tests that use them (test_tools).
# The first pass's output follows the others'.
# Exit 5 is pytest's "nothing selected": fine for a pass that extra arguments empty.
parallel_log=$(mktemp)
ROS_DOMAIN_ID=$domain setsid -w bash -c \
  'echo 19 > /proc/self/autogroup 2>/dev/null; exec nice -n 19 "$@"' parallel \
  .venv/bin/python -m pytest -q -n 2 --dist loadfile -m 'not wall_clock and not test_tools' \
  "$@" > "$parallel_log" 2>&1 &
parallel_pid=$!
# The group is gone once the pass has ended: under set -e a failed kill would be the exit code.
trap 'kill -- -"$parallel_pid" 2>/dev/null || true; rm -f "$parallel_log"' EXIT
parallel=0 serial=0 tools_pass=0
export ROS_DOMAIN_ID=$(( (domain + 62) % 233 ))
.venv/bin/python -m pytest -q -m 'wall_clock and not test_tools' "$@" || serial=$?
wait "$tools" || true
.venv/bin/python -m pytest -q -m test_tools "$@" || tools_pass=$?
wait "$parallel_pid" || parallel=$?
echo "--- the parallel pass (beside the timed one):"
cat "$parallel_log"
if [ "$parallel" = 5 ] && [ "$serial" = 5 ] && [ "$tools_pass" = 5 ]; then exit 5; fi
for code in "$parallel" "$serial" "$tools_pass"; do
  case "$code" in 0 | 5) ;; *) exit "$code" ;; esac
done
