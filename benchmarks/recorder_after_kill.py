"""
A recorder killed with SIGKILL, and the next one: what a Fast DDS health-check timeout costs.

Each trial runs actuator_node (config/actuator.yaml, 1 kHz) and a recorder, kills the
recorder with SIGKILL 6 s in, starts a second recorder at once, lets it record 14 s, then
counts the joint_states it holds. A killed process leaves its shared-memory port behind,
and Fast DDS reclaims it only after the port's health-check timeout: the longer that
timeout (the patient profile, ``nodes/_fastdds.py``), the longer the node's writers may
wait on the dead port. The arms, interleaved: ``shipped`` (Fast DDS's defaults), ``5s``
(a copy of the patient profile with a 5 s timeout) and ``30s`` (the patient profile as
packaged, ``HYBRID_ACTUATOR_SIM_PATIENT_SHM=1``); and ``clean``, Fast DDS's defaults with
the first recorder stopped by SIGINT, the baseline of what a second recorder gets in that
time. Usage::

    python benchmarks/recorder_after_kill.py [--trials 2]
"""

import argparse
import os
import signal
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'test'))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('ROS_DOMAIN_ID', str(150 + os.getpid() % 50))

from hybrid_actuator_sim.logs.columns import load_log  # noqa: E402
from hybrid_actuator_sim.nodes._fastdds import PROFILE  # noqa: E402
from ros_helpers import BIN, REPO, running  # noqa: E402

KILL_AT_S = 6.0  # after the node starts: the first recorder has matched and is recording
SECOND_S = 14.0  # how long the second recorder records


def trial(folder, arm, kill=True):
    """Run one trial in the environment as it is; return the second recorder's joint_states."""
    folder = tempfile.mkdtemp(dir=folder)  # a recorder refuses to overwrite a log
    recorder = os.path.join(BIN, 'recorder_node')
    with running(os.path.join(BIN, 'actuator_node'), '--params-file',
                 os.path.join(REPO, 'config', 'actuator.yaml'),
                 log_path=f'{folder}/{arm}_node.log'):
        with running(recorder, '-p', f'output:={folder}/{arm}_a.mcap',
                     log_path=f'{folder}/{arm}_a.log') as first:
            time.sleep(KILL_AT_S)
            if kill:
                os.kill(first.pid, signal.SIGKILL)
                first.wait()
        with running(recorder, '-p', f'output:={folder}/{arm}_b.mcap',
                     log_path=f'{folder}/{arm}_b.log'):
            time.sleep(SECOND_S)
    t = load_log(f'{folder}/{arm}_b.mcap').topics.get('/joint_states')
    return 0 if t is None or 'header.stamp.sec' not in t.columns else len(t.stamp)


def main(argv=None):
    """Run the trials, arms interleaved; print what each second recorder holds."""
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    ap.add_argument('--trials', type=int, default=2, help='per arm')
    args = ap.parse_args(argv)
    print(f'recorder_after_kill: first recorder killed at {KILL_AT_S:g} s, the second '
          f'records {SECOND_S:g} s (about {SECOND_S * 1000:.0f} ticks)')
    with tempfile.TemporaryDirectory() as folder:
        five = os.path.join(folder, 'patient_5s.xml')
        with open(PROFILE) as src, open(five, 'w') as dst:
            dst.write(src.read().replace('<healthy_check_timeout_ms>30000<',
                                         '<healthy_check_timeout_ms>5000<'))
        arms = {'clean': {}, 'shipped': {}, '5s': {'FASTDDS_DEFAULT_PROFILES_FILE': five},
                '30s': {'HYBRID_ACTUATOR_SIM_PATIENT_SHM': '1'}}
        for k in range(args.trials):
            for arm, env in arms.items():
                for name in (name for other in arms.values() for name in other):
                    os.environ.pop(name, None)  # only this arm's choice is in force
                os.environ.update(env)
                n = trial(folder, arm, kill=arm != 'clean')
                print(f'{arm:8} trial {k + 1}: the second recorder holds {n} joint_states',
                      flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
