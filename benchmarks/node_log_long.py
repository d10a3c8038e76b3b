"""
The node's own log over a long run: memory, the writer's queue, and a log that holds it all.

Runs ``actuator_node`` (``config/actuator.yaml`` or CONFIG, a 2 kg load, ``log.output``) and
``examples/position_controller.py`` stepping through setpoints (it publishes drive commands
at 200 Hz, all of which the node logs) for MINUTES of wall time, then stops both and prints:

- the node process's resident memory, sampled every 30 s;
- the writer's queue (``log_queued`` of each 1 s ``/diagnostics``, read back from the log):
  median, p99 and max;
- the log against the node's closing counts, topic by topic, and its size;
- the joint_states stamps: first, last, count, and the gaps (a gap is a tick the plant
  dropped, which ``/diagnostics`` counts too).

Usage::

    python benchmarks/node_log_long.py [--minutes 10] [CONFIG.yaml]
"""

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'test'))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('ROS_DOMAIN_ID', str(200 + os.getpid() % 30))

from ros_helpers import (BIN, NODE_CONFIG, REPO, closing_counts, mcap_message_counts,  # noqa: E402
                         ros_env, stop)

from hybrid_actuator_sim.logs.columns import load_log  # noqa: E402
from hybrid_actuator_sim.logs.reader import read_messages  # noqa: E402

SEQUENCE = '[0.02, 0.045, 0.01, 0.03, 0.05, 0.015, 0.04, 0.025, 0.055, 0.01, 0.035, 0.02]'
SAMPLE_S = 30.0


def _rss_mb(pid):
    with open(f'/proc/{pid}/status') as fh:
        kb = next(int(line.split()[1]) for line in fh if line.startswith('VmRSS'))
    return kb / 1024.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('config', nargs='?', default=NODE_CONFIG)
    parser.add_argument('--minutes', type=float, default=10.0)
    args = parser.parse_args()
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))
    with tempfile.TemporaryDirectory() as folder:
        mcap, node_out = os.path.join(folder, 'long.mcap'), os.path.join(folder, 'node.txt')
        with open(node_out, 'wb') as out, open(os.devnull, 'wb') as quiet:
            node = subprocess.Popen(
                [os.path.join(BIN, 'actuator_node'), '--ros-args', '--params-file',
                 args.config, '-p', 'load.mass:=2.0', '-p', f'log.output:={mcap}'],
                stdout=out, stderr=subprocess.STDOUT, env=ros_env(), cwd=REPO,
                start_new_session=True)
            controller = None
            rss = []
            try:
                time.sleep(3.0)
                controller = subprocess.Popen(
                    [sys.executable, os.path.join(REPO, 'examples', 'position_controller.py'),
                     '--ros-args', '-p', f'sequence:={SEQUENCE}', '-p', 'dwell:=5.0'],
                    stdout=quiet, stderr=subprocess.STDOUT, env=ros_env(), cwd=REPO,
                    start_new_session=True)
                end = time.monotonic() + 60.0 * args.minutes
                while time.monotonic() < end:
                    rss.append((time.monotonic(), _rss_mb(node.pid)))
                    time.sleep(min(SAMPLE_S, max(end - time.monotonic(), 0.0)))
            finally:
                if controller is not None:
                    stop(controller, 30.0, signal.SIGTERM)
                code = stop(node, 30.0, signal.SIGTERM)
        with open(node_out, encoding='utf-8') as fh:
            published, lost = closing_counts(fh.read())
        counts = mcap_message_counts(mcap)
        log = load_log(mcap)
        size = os.path.getsize(mcap)
        queued = np.array([float(kv.value) for _, _, _, m in read_messages(mcap, ['/diagnostics'])
                           for kv in m.status[0].values if kv.key == 'log_queued'])
        stamps = np.sort(log.topics['/joint_states']['header.stamp.sec'] * 1.0
                         + log.topics['/joint_states']['header.stamp.nanosec'] * 1e-9)
    t0 = rss[0][0]
    print(f'node_log_long: {os.path.basename(args.config)}, {args.minutes:g} min, node exit '
          f'{code}, {os.cpu_count()} cores')
    print('  node resident memory [MB], every minute and the last: '
          + ', '.join(f'{(t - t0) / 60:.1f} min {mb:.1f}' for t, mb in rss[::2] + rss[-1:]))
    print(f'  writer queue (log_queued, {len(queued)} windows): median '
          f'{np.median(queued):.0f}, p99 {np.percentile(queued, 99):.0f}, max '
          f'{queued.max():.0f} messages')
    mismatched = {t: (n, counts.get(t)) for t, n in published.items() if counts.get(t) != n}
    print(f'  log {size / 1e6:.0f} MB, complete {log.complete}; topics as published: '
          f'{"all" if not mismatched else mismatched}; plant lost {lost} records')
    gaps = int(np.sum(np.round(np.diff(stamps) / 1e-3) - 1))
    print(f'  joint_states: {len(stamps)} stamps, {stamps[0]:.3f} to {stamps[-1]:.3f} s, '
          f'{gaps} ticks missing between them')
    return 0


if __name__ == '__main__':
    sys.exit(main())
