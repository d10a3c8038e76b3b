"""
A recorder that the host stops: whether it catches up, and whether its stream survives.

Each trial runs recorder_node and actuator_node (config/actuator.yaml, 1 kHz), stops the
recorder with SIGSTOP for ``--stop-s`` seconds, 6 s after the node started, lets it run on
for ``--after-s``, then reads the log's joint_states stamps. A trial reports the samples
lost inside the recorded span (the send history too short) and whether the stream
stalled: recording ended more than 1 s before the node's last tick (the stream died).

The arms (``--arms``, interleaved trial by trial): ``shipped``, the nodes as they come
(Fast DDS's defaults); ``patient``, with their patient shared-memory profile
(``HYBRID_ACTUATOR_SIM_PATIENT_SHM=1``, ``hybrid_actuator_sim/nodes/_fastdds.py``);
``udp``, UDP only (``FASTDDS_BUILTIN_TRANSPORTS=UDPv4``); ``profile``, the XML file that
``--profile`` names. To A/B code, give an arm's nodes another source tree on PYTHONPATH
by hand. Each trial also prints the CPU
seconds that the recorder and the node process took, for the profile's cost.
Usage: python benchmarks/recorder_stall.py [--trials 12] [--stop-s 3] [--arms shipped,patient]
"""

import argparse
import os
import re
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from node_scenario import _cpu_seconds  # noqa: E402

STOP_AT_S = 6.0  # after the node starts: the recorder has matched and is recording
#: The environment of each arm; ros_helpers.running passes it to both nodes.
ARMS = {'shipped': {}, 'patient': {'HYBRID_ACTUATOR_SIM_PATIENT_SHM': '1'},
        'udp': {'FASTDDS_BUILTIN_TRANSPORTS': 'UDPv4'},
        'profile': {'FASTDDS_DEFAULT_PROFILES_FILE': None}}  # --profile FILE


def trial(out, stop_s, after_s, arm):
    """Run one trial; return (recorded, lost inside the span, stalled, CPU s, node hung)."""
    for name in (name for env in ARMS.values() for name in env):
        os.environ.pop(name, None)
    os.environ.update(ARMS[arm])
    logs = out[:-len('.mcap')]
    with running(os.path.join(BIN, 'recorder_node'), '-p', f'output:={out}',
                 log_path=logs + '_recorder.log') as rec:
        time.sleep(2.0)
        try:
            with running(os.path.join(BIN, 'actuator_node'), '--params-file',
                         os.path.join(REPO, 'config', 'actuator.yaml'),
                         log_path=logs + '_node.log') as node:
                time.sleep(STOP_AT_S)
                os.kill(rec.pid, signal.SIGSTOP)
                time.sleep(stop_s)
                os.kill(rec.pid, signal.SIGCONT)
                time.sleep(after_s)
                cpu = (_cpu_seconds(rec.pid), _cpu_seconds(node.pid))
        finally:
            os.kill(rec.pid, signal.SIGCONT)
        time.sleep(1.0)
    t = load_log(out).topics.get('/joint_states')
    if t is None or 'header.stamp.sec' not in t.columns:
        return 0, 0, True, cpu, None  # never matched: no stream at all
    ms = np.unique(np.round(t.stamp * 1000.0).astype(np.int64))  # tick numbers
    lost = int(ms[-1] - ms[0] + 1 - len(ms))
    # The node's last tick, from its closing line "published ..., /joint_states N, ...":
    # a stream that died ends seconds before it.
    # Without that line (the node did not stop within 15 s and was killed), the stop's end.
    published = re.search(r'/joint_states (\d+)', open(logs + '_node.log').read())
    end = int(published.group(1)) - 1000 if published else (STOP_AT_S + stop_s) * 1000
    stalled = ms[-1] < end
    return len(ms), lost, stalled, cpu, published is None


def main(argv=None):
    """Run the trials, arms interleaved; print each trial and the stalls per arm."""
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    ap.add_argument('--trials', type=int, default=12, help='per arm')
    ap.add_argument('--stop-s', type=float, default=3.0, help='SIGSTOP length [s]')
    ap.add_argument('--after-s', type=float, default=8.0, help='run on after it [s]')
    ap.add_argument('--arms', default='shipped,patient',
                    help=f'comma-separated, of {", ".join(ARMS)}')
    ap.add_argument('--profile', metavar='FILE', help="the 'profile' arm's Fast DDS XML")
    ap.add_argument('--keep', metavar='DIR', help='write the logs and MCAPs here, and keep them')
    args = ap.parse_args(argv)
    arms = args.arms.split(',')
    unknown = sorted(set(arms) - set(ARMS))
    if unknown:
        ap.error(f'--arms {",".join(unknown)}: allowed {",".join(ARMS)}')
    if 'profile' in arms:
        if not args.profile:
            ap.error("--arms profile needs --profile FILE")
        ARMS['profile']['FASTDDS_DEFAULT_PROFILES_FILE'] = os.path.abspath(args.profile)
    print(f'recorder_stall: recorder stopped {args.stop_s:g} s, {args.trials} trial(s) per '
          f'arm, arms {", ".join(arms)}', flush=True)
    stalls = {a: 0 for a in arms}
    cpu = {a: [] for a in arms}
    with tempfile.TemporaryDirectory() as scratch:
        tmp = args.keep or scratch
        os.makedirs(tmp, exist_ok=True)
        for k in range(args.trials):
            for arm in arms:
                out = os.path.join(tmp, f'{arm}_{k}.mcap')
                try:
                    recorded, lost, stalled, seconds, hung = trial(out, args.stop_s,
                                                                   args.after_s, arm)
                except FileNotFoundError:  # the recorder never got as far as its file
                    print(f'{arm:8} trial {k + 1:2}: the recorder wrote no file (hung at '
                          'start)', flush=True)
                    stalls[arm] += 1
                    continue
                stalls[arm] += stalled
                cpu[arm].append(seconds)
                print(f'{arm:8} trial {k + 1:2}: {recorded:6} recorded, {lost:5} lost '
                      f'inside the span, {"STALLED" if stalled else "kept up":8}, CPU s '
                      f'recorder {seconds[0]:5.2f} node {seconds[1]:5.2f}'
                      f'{", the node did not stop within 15 s" if hung else ""}', flush=True)
    for arm in arms:
        med = np.median(cpu[arm], axis=0)
        print(f'{arm}: stream stalled in {stalls[arm]} of {args.trials}; median CPU s '
              f'recorder {med[0]:.2f}, node {med[1]:.2f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
