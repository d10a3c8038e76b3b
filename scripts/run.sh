#!/usr/bin/env bash
# Set up .venv, then run actuator_node with its default config, writing its own log of every
# topic to logs/actuator_<date>_<time>.mcap (log.output: no recorder process, no DDS between).
# Ctrl-C stops it and finishes the log.
#   bash scripts/run.sh [CONFIG.yaml]      (default config/actuator.yaml)
#   RUN_SECONDS=30 bash scripts/run.sh     (stop by itself after 30 s)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST  # DDS stays on this machine
CONFIG="${1:-config/actuator.yaml}"
mkdir -p logs
LOG="logs/actuator_$(date +%Y%m%d_%H%M%S).mcap"

.venv/bin/actuator_node --ros-args --params-file "$CONFIG" -p log.output:="$LOG" &
NODE=$!

stop() {
  trap - INT TERM
  kill -TERM "$NODE" 2>/dev/null || true
  wait "$NODE" 2>/dev/null || true
  echo
  echo "Log: $LOG"
  echo "Review it: .venv/bin/hybrid-actuator-report $LOG --plots plots --csv csv"
}
trap stop INT TERM

cat <<MSG

actuator_node is running ($CONFIG), recording to $LOG. The drive starts off.
In another terminal, make it pump and watch it move:
  export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
  .venv/bin/hybrid-actuator-command --amplitude 1 --frequency 600
  .venv/bin/hybrid-actuator-command --force 20      # a 20 N load opposing extension
(with a ROS 2 install: ros2 topic pub --once drive/frequency std_msgs/msg/Float64 "{data: 600}")
Press Ctrl-C to stop.

MSG
if [ -n "${RUN_SECONDS:-}" ]; then
  sleep "$RUN_SECONDS"
  stop
else
  wait "$NODE" || true
  stop
fi
