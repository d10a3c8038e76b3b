"""
A recorder that the host stops: whether it catches up, and whether its stream survives.

Each trial runs recorder_node and actuator_node (config/actuator.yaml, 1 kHz), stops the
recorder with SIGSTOP for ``--stop-s`` seconds, 6 s after the node started, lets it run on
for ``--after-s``, then reads the log's joint_states stamps. A trial reports the samples
lost inside the recorded span (the send history too short) and whether the stream
stalled: recording ended at the stop although the node ran on (the stream died).

With ``--profile FILE`` the trials alternate between Fast DDS's default transports and
that profile (FASTDDS_DEFAULT_PROFILES_FILE, for both nodes), for an interleaved A/B;
``benchmarks/fastdds_shm_patient.xml`` is the one tried.
Usage: python benchmarks/recorder_stall.py [--trials 12] [--stop-s 3] [--profile FILE]
"""

import argparse
import os
import signal
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'test'))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('ROS_DOMAIN_ID', str(150 + os.getpid() % 50))

from hybrid_actuator_sim.logs.columns import load_log  # noqa: E402
from ros_helpers import BIN, REPO, running  # noqa: E402

STOP_AT_S = 6.0  # after the node starts: the recorder has matched and is recording


def trial(out, stop_s, after_s, profile=None):
    """Run one trial; return (recorded, lost inside the span, stalled)."""
    os.environ.pop('FASTDDS_DEFAULT_PROFILES_FILE', None)
    if profile:  # ros_helpers.running passes this environment to both nodes
        os.environ['FASTDDS_DEFAULT_PROFILES_FILE'] = profile
    logs = os.path.dirname(out)
    with running(os.path.join(BIN, 'recorder_node'), '-p', f'output:={out}',
                 log_path=os.path.join(logs, 'recorder.log')) as rec:
        time.sleep(2.0)
        try:
            with running(os.path.join(BIN, 'actuator_node'), '--params-file',
                         os.path.join(REPO, 'config', 'actuator.yaml'),
                         log_path=os.path.join(logs, 'node.log')):
                time.sleep(STOP_AT_S)
                os.kill(rec.pid, signal.SIGSTOP)
                time.sleep(stop_s)
                os.kill(rec.pid, signal.SIGCONT)
                time.sleep(after_s)
        finally:
            os.kill(rec.pid, signal.SIGCONT)
        time.sleep(1.0)
    t = load_log(out).topics['/joint_states']
    ms = np.unique(np.round(t.stamp * 1000.0).astype(np.int64))  # tick numbers
    lost = int(ms[-1] - ms[0] + 1 - len(ms))
    # The node ran STOP_AT_S + stop_s + after_s; a stream that died ends near STOP_AT_S.
    stalled = ms[-1] / 1000.0 < STOP_AT_S + stop_s
    return len(ms), lost, stalled


def main(argv=None):
    """Run the trials, arms interleaved; print each trial and the stalls per arm."""
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    ap.add_argument('--trials', type=int, default=12, help='per arm')
    ap.add_argument('--stop-s', type=float, default=3.0, help='SIGSTOP length [s]')
    ap.add_argument('--after-s', type=float, default=8.0, help='run on after it [s]')
    ap.add_argument('--profile', help='a Fast DDS XML profile to alternate with the default')
    args = ap.parse_args(argv)
    arms = [('default', None)] + ([('profile', os.path.abspath(args.profile))]
                                  if args.profile else [])
    print(f'recorder_stall: recorder stopped {args.stop_s:g} s, {args.trials} trial(s) per '
          f'arm, arms {", ".join(a for a, _ in arms)}', flush=True)
    stalls = {a: 0 for a, _ in arms}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.trials):
            for arm, profile in arms:
                out = os.path.join(tmp, f'{arm}_{k}.mcap')
                recorded, lost, stalled = trial(out, args.stop_s, args.after_s, profile)
                stalls[arm] += stalled
                print(f'{arm:8} trial {k + 1:2}: {recorded:6} recorded, {lost:5} lost '
                      f'inside the span, {"STALLED" if stalled else "kept up"}', flush=True)
    for arm, _ in arms:
        print(f'{arm}: stream stalled in {stalls[arm]} of {args.trials}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
