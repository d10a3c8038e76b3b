"""
Recorder throughput: how many messages per second recorder_node writes without loss.

Publishes N sensor_msgs/JointState messages (the actuator's most common type) on one topic,
at increasing target rates, to a recorder_node subprocess that records that topic; then
counts what the MCAP file holds. Prints offered rate, written rate and loss per step.
Usage: python benchmarks/recorder_throughput.py [N_PER_STEP]   (default 20000)
"""

import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'test'))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('ROS_DOMAIN_ID', str(150 + os.getpid() % 50))

from rclpy.qos import QoSProfile, ReliabilityPolicy  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

from hybrid_actuator_sim.logs.reader import read_messages  # noqa: E402
from ros_helpers import BIN, Probe, running  # noqa: E402

RATES = [2000, 5000, 10000, 20000, 50000]  # offered messages per second


def step(rate, n, workdir):
    out = os.path.join(workdir, f'bench_{rate}.mcap')
    probe = Probe('recorder_bench')
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    pub = probe.node.create_publisher(JointState, 'bench', qos)
    try:
        with running(os.path.join(BIN, 'recorder_node'), '-p', f'output:={out}',
                     '-p', 'topics:=[bench]', log_path=os.path.join(workdir, 'rec.log')):
            probe.wait_for(lambda: pub.get_subscription_count() > 0, 30.0, 'the recorder')
            msg = JointState(name=['output_shaft'], position=[0.0], velocity=[0.0],
                             effort=[0.0])
            start = time.perf_counter()
            for k in range(n):
                msg.position[0] = float(k)
                pub.publish(msg)
                delay = start + (k + 1) / rate - time.perf_counter()
                if delay > 0:
                    time.sleep(delay)
            offered = n / (time.perf_counter() - start)
            time.sleep(2.0)
    finally:
        probe.close()
    log_ns = [ns for _, ns, _, _ in read_messages(out)]
    span = (max(log_ns) - min(log_ns)) * 1e-9 if len(log_ns) > 1 else float('nan')
    return offered, len(log_ns), len(log_ns) / span if span else float('nan')


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 20000
    print(f'recorder_node, one JointState topic, {n} messages per step, zstd, 1 MiB chunks')
    print(f'{"offered [msg/s]":>16} {"written [msg/s]":>16} {"lost":>8}')
    with tempfile.TemporaryDirectory() as workdir:
        for rate in RATES:
            offered, count, written = step(rate, n, workdir)
            print(f'{offered:16.0f} {written:16.0f} {n - count:8d}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
