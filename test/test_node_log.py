"""
actuator_node's own log (``log.output``): every message it sends and receives, in real MCAP.

The node is the real executable under a namespace, driven over real ROS 2 topics; the log
is read back with mcap's own reader (raw bytes) and with the package's (decoded).
"""

import json
import os
import re

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from mcap.reader import make_reader  # noqa: E402
from rclpy.qos import QoSProfile, ReliabilityPolicy  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402

from hybrid_actuator_sim.logs.columns import load_log  # noqa: E402
from hybrid_actuator_sim.logs.reader import read_messages  # noqa: E402
from hybrid_actuator_sim.replay import (deviations, logged_run as logged_run_of,  # noqa: E402
                                        replay, timeline)
from foxglove_helpers import assert_foxglove_reads_as_python, needs_foxglove  # noqa: E402
from ros_helpers import (BIN, NODE_CONFIG, Probe, closing_counts, closing_refusals,  # noqa: E402
                         mcap_message_counts, running)

pytestmark = [pytest.mark.ros, pytest.mark.wall_clock]
NODE = os.path.join(BIN, 'actuator_node')
NS = '/left_blade'


def _raw(path, topic):
    """Return ``{publish_time_ns: bytes}`` of ``topic`` in the MCAP file, as written."""
    with open(path, 'rb') as fh:
        return {m.publish_time: bytes(m.data)
                for _, _, m in make_reader(fh).iter_messages(topics=[topic])}


@pytest.fixture(scope='module')
def logged_run(tmp_path_factory):
    """
    Run the node 4 s with its log on an existing file's name, pumping from 1 s on.

    A probe takes joint_states as bytes, the way any subscriber gets them. Returns
    (log path, the file that was there, node output, the probe's {stamp [ns]: bytes}).
    """
    tmp = tmp_path_factory.mktemp('node_log')
    taken = tmp / 'run.mcap'
    taken.write_bytes(b'an earlier log')
    received = {}
    probe = Probe('node_log_probe')
    try:
        probe.node.create_subscription(
            JointState, f'{NS}/joint_states',
            lambda data: received.setdefault(int.from_bytes(data[4:8], 'little') * 10**9
                                             + int.from_bytes(data[8:12], 'little'), data),
            QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE), raw=True)
        with running(NODE, '-r', f'__ns:={NS}', '--params-file', NODE_CONFIG,
                     '-p', f'log.output:={taken}', log_path=tmp / 'node.log') as proc:
            probe.wait_for(lambda: len(received) > 100, 30.0, 'joint_states')
            probe.wait_for_subscribers(f'{NS}/drive/frequency', Float64)
            probe.wait_for_subscribers(f'{NS}/drive/amplitude', Float64)
            probe.publish(f'{NS}/drive/frequency', Float64(data=600.0))
            probe.publish(f'{NS}/drive/amplitude', Float64(data=1.0))
            probe.spin(3.0)
        assert proc.returncode == 0
    finally:
        probe.close()
    return tmp / 'run_1.mcap', taken, (tmp / 'node.log').read_text(), received


def test_the_log_holds_every_message_the_node_published(logged_run):
    """
    The node's closing counts, topic by topic, are the log's: nothing sent is missing.

    A publish the middleware refused (a reader that lagged) is in the log too.
    """
    path, _, out, _ = logged_run
    published, lost = closing_counts(out)
    for topic, n in closing_refusals(out).items():
        published[topic] += n
    assert published[f'{NS}/joint_states'] > 2000  # about 4 s at 1 kHz
    counts = mcap_message_counts(path)
    for topic, n in published.items():
        assert counts.get(topic) == n, topic
    assert lost == 0
    record = load_log(str(path)).record('recorder')
    assert record['writer'] == 'actuator_node'
    assert int(record[f'missing.{NS}/joint_states']) == 0


def test_the_logged_bytes_are_what_a_subscriber_received(logged_run):
    """Byte for byte, every joint_states the probe got over DDS is the log's of its stamp."""
    path, _, _, received = logged_run
    logged = _raw(path, f'{NS}/joint_states')
    assert len(received) > 1000
    assert all(logged[stamp] == data for stamp, data in received.items())
    ticks = sorted(logged)  # stamped by the tick: 1 ms apart, none twice
    assert len(set(ticks)) == len(ticks) and ticks[0] == 1_000_000


def test_inputs_commands_and_the_run_record_say_what_made_the_log(logged_run):
    """The inputs as received, the commands they became, and the node's own parameters."""
    path, taken, _, _ = logged_run
    assert taken.read_bytes() == b'an earlier log'  # kept: the log went beside it
    messages = list(read_messages(str(path)))
    inputs = [(t, m.data) for t, _, _, m in messages if t.startswith(f'{NS}/drive/')]
    assert inputs == [(f'{NS}/drive/frequency', 600.0), (f'{NS}/drive/amplitude', 1.0)]
    commands = [dict(zip(m.name, m.position)) for t, _, _, m in messages
                if t == f'{NS}/commands']
    assert commands[0]['drive_frequency'] == 0.0 and commands[-1]['drive_frequency'] == 600.0
    assert commands[-1]['drive_amplitude'] == 1.0
    declared = {p.name for t, _, _, m in messages if t == '/parameter_events'
                and m.node == f'{NS}/hybrid_actuator' for p in m.new_parameters}
    assert {'preset', 'drive.frequency', 'fault.reed_leak_diameter'} <= declared
    assert any(t == '/diagnostics' for t, *_ in messages)
    record = load_log(str(path)).record('hybrid_actuator_sim')
    assert record['node'] == f'{NS}/hybrid_actuator' and record['preset'] == 'pmn_pt'
    assert json.loads(record['parameters'])['log.output'] == str(logged_run[1])


def test_the_replay_gives_back_the_nodes_log(logged_run):
    """
    The log's record and commands are enough to re-run it: the same shaft, tick by tick.

    The replay starts from the log's own parameters (the node's, as it wrote them) and its
    commands at the ticks that applied them; pumping at 600 Hz from 1 s on, the shaft moves
    tens of mm, so a command one tick off would show as micrometres.
    """
    path = str(logged_run[0])
    log = load_log(path)
    run = logged_run_of(log)
    replayed = replay(run, timeline(log, run.tick_s),
                      int(round(log.topic('joint_states').stamp[-1] / run.tick_s)))
    position = log.topic('joint_states')['position'][:, 0]
    assert position.max() - position.min() > 5e-3  # it pumped
    worst, _, samples = deviations(log, replayed, run.tick_s)['shaft_position']
    assert worst <= 1e-9 and samples == len(position)  # m, on every logged tick


@pytest.mark.test_tools
@needs_foxglove
def test_foxglove_decodes_the_nodes_log(logged_run):
    """The log Foxglove opens after ``scripts/run.sh``: every message, without error."""
    path = str(logged_run[0])
    assert_foxglove_reads_as_python(path, mcap_message_counts(path))


def test_a_log_that_cannot_be_written_is_one_error_and_the_node_runs_on(tmp_path):
    """
    /dev/full refuses every write (ENOSPC), as a full disk does.

    The node says so in one line and in /diagnostics (WARN), keeps publishing, and its
    closing line counts what the log dropped; it exits 0, since the plant ran as asked.
    """
    with running(NODE, '--params-file', NODE_CONFIG, '-p', 'log.output:=/dev/full',
                 '-p', 'log.overwrite:=true', log_path=tmp_path / 'node.log') as proc:
        probe = Probe('node_log_full_probe')
        try:
            probe.record('/joint_states', JointState)
            probe.record('/diagnostics', DiagnosticArray)
            probe.wait_for(lambda: any('log.output failed' in m.status[0].message
                                       for _, m in probe.received['/diagnostics']), 30.0,
                           'a /diagnostics WARN for the failed log')
            assert len(probe.received['/joint_states']) > 100
        finally:
            probe.close()
    out = (tmp_path / 'node.log').read_text()
    assert proc.returncode == 0 and 'Traceback' not in out
    assert out.count('log.output /dev/full: writing failed (No space left on device)') == 1
    published, _ = closing_counts(out)
    dropped = int(re.search(r'log /dev/full cut short .*; (\d+) messages dropped', out)[1])
    assert dropped >= sum(published.values())  # everything the node sent, and its inputs
