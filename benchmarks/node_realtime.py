"""
actuator_node in real time: achieved real-time factor, message rates, overruns.

Starts the installed actuator_node (default config/pmn_pt.yaml: publish_rate 1000 Hz, trace
on at 20 kHz, wall clock), drives it at 600 Hz for DURATION seconds of wall time from an
rclpy subscriber in this process, then prints the node's own /diagnostics (real-time
factor, overruns, dropped ticks) and the received rate per topic. Usage::

    python benchmarks/node_realtime.py [DURATION_S] [CONFIG.yaml]   (default 60, pmn_pt)
"""

import os
import sys
import tempfile
import time

import yaml

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'test'))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('ROS_DOMAIN_ID', str(150 + os.getpid() % 50))

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from sensor_msgs.msg import FluidPressure, JointState  # noqa: E402
from std_msgs.msg import Float64, Float64MultiArray  # noqa: E402

from ros_helpers import BIN, REPO, Probe, running  # noqa: E402

TOPICS = {'joint_states': JointState, 'valves': JointState, 'pressure/chamber': FluidPressure,
          'pressure/manifold': FluidPressure, 'pressure/return': FluidPressure,
          'pressure/accumulator': FluidPressure, 'trace': Float64MultiArray,
          '/diagnostics': DiagnosticArray}


def main():
    duration = float(sys.argv[1]) if len(sys.argv) > 1 else 60.0
    config = sys.argv[2] if len(sys.argv) > 2 else os.path.join(REPO, 'config', 'pmn_pt.yaml')
    probe = Probe('node_benchmark')
    log = os.path.join(tempfile.gettempdir(), 'node_realtime.log')
    try:
        for topic, kind in TOPICS.items():
            probe.record(topic, kind)
        with running(os.path.join(BIN, 'actuator_node'), '--params-file', config,
                     log_path=log):
            for topic in ('drive/amplitude', 'drive/frequency'):
                probe.wait_for_subscribers(topic, Float64, timeout=30.0)
            probe.publish('drive/amplitude', Float64(data=1.0))
            probe.publish('drive/frequency', Float64(data=600.0))
            for msgs in probe.received.values():
                msgs.clear()
            start = time.monotonic()
            probe.spin(duration)
            wall = time.monotonic() - start
    finally:
        probe.close()
    diags = [{kv.key: kv.value for kv in m.status[0].values}
             for _, m in probe.received['/diagnostics']]
    first, last = diags[0], diags[-1]
    sim = float(last['simulation_time_s']) - float(first['simulation_time_s'])
    wall_diag = (len(diags) - 1) * 1.0
    with open(config, encoding='utf-8') as fh:
        node_params = yaml.safe_load(fh)['hybrid_actuator']['ros__parameters']
    print(f'actuator_node, {os.path.basename(config)}, 600 Hz, publish_rate '
          f'{node_params.get("publish_rate", 1000.0):g} Hz, trace 20 kHz, {duration:g} s wall')
    print(f'real-time factor over the run (simulated / wall, from /diagnostics): '
          f'{sim / wall_diag:.4f}')
    print(f'node-reported real-time factor, worst 1 s window: '
          f'{min(float(d["real_time_factor"]) for d in diags[1:]):.3f}')
    print(f'overruns (ticks caught up late): {int(last["overruns"]) - int(first["overruns"])}'
          f', dropped ticks: {int(last["dropped_ticks"]) - int(first["dropped_ticks"])}')
    for topic in TOPICS:
        print(f'  {topic:22} {len(probe.received[topic]) / wall:9.1f} msg/s received')
    return 0


if __name__ == '__main__':
    sys.exit(main())
