"""
The defects found by running the nodes as a user would (issue 14), each as it was hit.

Every test starts the real executables and talks to them over ROS or reads their output.
"""

import os
import pathlib
import re
import signal
import subprocess
import time

import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from rcl_interfaces.srv import GetParameters  # noqa: E402
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402

from ros_helpers import (BIN, NODE_CONFIG as CONFIG, REPO, Probe, ros_env,  # noqa: E402
                         running, stamp_s)

#: The tests that run a node run alone (wall_clock, scripts/test.sh); those that only see a
#: start refused, a recorder with no node, or a parser run beside the parallel pass.
pytestmark = pytest.mark.ros
NODE = os.path.join(BIN, 'actuator_node')
RECORDER = os.path.join(BIN, 'recorder_node')
TRANSIENT_LOCAL = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)


@pytest.fixture
def probe():
    p = Probe('defects_probe')
    yield p
    p.close()


def _run_to_end(cmd, timeout=30.0):
    """Run an executable that should refuse to start; return (exit code, its output)."""
    done = subprocess.run(cmd, capture_output=True, text=True, env=ros_env(), cwd=REPO,
                          timeout=timeout)
    return done.returncode, done.stdout + done.stderr


@pytest.mark.wall_clock
def test_a_namespaced_node_reads_its_params_file_then_a_preset_override(probe, tmp_path):
    """The README's way to another preset: the one params file, then -p preset:=NAME."""
    config = tmp_path / 'actuator.yaml'
    text = pathlib.Path(CONFIG).read_text()
    config.write_text(text.replace('preset: pmn_pt', 'preset: terfenol_51mm_lvc5050')
                      .replace('publish_rate: 1000.0', 'publish_rate: 500.0'))
    probe.record('/left_blade/joint_states', JointState)
    with running(NODE, '-r', '__ns:=/left_blade', '--params-file', str(config), '-p',
                 'preset:=terfenol_51mm_lvc623', log_path=tmp_path / 'node.log'):
        probe.wait_for(lambda: len(probe.received['/left_blade/joint_states']) > 10, 30.0,
                       '/left_blade/joint_states')
    log = (tmp_path / 'node.log').read_text()
    # The file's rate (read under the namespace) and the command line's preset.
    assert re.search(r'terfenol_51mm_lvc623: staggered at 6.25e-06 s, .*, 500 Hz', log), log


@pytest.mark.wall_clock
def test_integer_values_for_float_parameters_are_taken(probe, tmp_path):
    probe.record('joint_states', JointState)
    with running(NODE, '--params-file', CONFIG, '-p', 'publish_rate:=500',
                 log_path=tmp_path / 'node.log'):
        probe.wait_for(lambda: len(probe.received['joint_states']) > 50, 30.0, 'joint_states')
    stamps = [stamp_s(m) for _, m in probe.received['joint_states']]
    assert stamps[-1] - stamps[-2] == pytest.approx(2e-3)  # 500 Hz, as asked
    assert 'refused' not in (tmp_path / 'node.log').read_text()


@pytest.mark.parametrize('kind', ['syntax', 'directory', 'missing'])
def test_a_bad_params_file_is_one_line_and_exit_2(tmp_path, kind):
    path = tmp_path / 'bad.yaml'
    if kind == 'syntax':
        path.write_text('/**/hybrid_actuator:\n  ros__parameters:\n    preset: [pmn_pt\n')
    elif kind == 'directory':
        path.mkdir()
    code, out = _run_to_end([NODE, '--ros-args', '--params-file', str(path)])
    assert code == 2
    expected = {'syntax': 'not valid YAML (line 4, column 1)', 'directory': 'is a directory',
                'missing': 'No such file or directory'}[kind]
    assert f'actuator_node: params file {path}: {expected}' in out
    assert 'Traceback' not in out


def test_the_recorder_never_overwrites_unless_asked(tmp_path):
    existing = tmp_path / 'run.mcap'
    existing.write_bytes(b'a log of yesterday')
    for overwrite in ('false', 'true'):
        with running(RECORDER, '-p', f'output:={existing}', '-p', f'overwrite:={overwrite}',
                     log_path=tmp_path / f'rec_{overwrite}.log') as rec:
            end = time.monotonic() + 20.0
            while 'recording' not in (tmp_path / f'rec_{overwrite}.log').read_text():
                assert time.monotonic() < end, 'the recorder did not start'
                time.sleep(0.1)
        assert rec.returncode == 0
        if overwrite == 'false':
            assert existing.read_bytes() == b'a log of yesterday'
            assert (tmp_path / 'run_1.mcap').stat().st_size > 0
            assert f'writing {tmp_path / "run_1.mcap"} instead' in \
                (tmp_path / 'rec_false.log').read_text()
    assert existing.read_bytes().startswith(b'\x89MCAP')  # overwrite:=true replaced it


def test_a_stopped_recorder_first_writes_what_its_subscriptions_hold(tmp_path):
    """
    A recorder behind its stream when stopped still logs every message that reached it.

    The recorder is built in this process and never spun, as one whose host gave it no CPU:
    300 commands wait in its subscription. They come from a node of the recorder's own
    context, so one DDS participant: Fast DDS hands each sample to the recorder's reader
    inside ``publish()`` (intra-process), and all 300 have reached it when ``close()`` runs,
    whatever the host's load (from another participant, a loaded host once delivered none
    in time). ``close()``, what a Ctrl-C runs, must write all 300 in order; without the
    drain the log would hold none.
    """
    from rclpy.parameter import Parameter

    from hybrid_actuator_sim.logs.reader import read_messages
    from hybrid_actuator_sim.nodes.recorder_node import RecorderNode

    out = tmp_path / 'held.mcap'
    context = rclpy.Context()
    rclpy.init(context=context)
    recorder = sender = None
    try:
        recorder = RecorderNode(context=context, parameter_overrides=[
            Parameter('output', value=str(out)), Parameter('topics', value=['drive/frequency']),
            Parameter('wait_for_node', value=0.0)])
        sender = rclpy.create_node('drain_sender', context=context)
        pub = sender.create_publisher(Float64, '/drive/frequency', TRANSIENT_LOCAL)
        end = time.monotonic() + 20.0
        while pub.get_subscription_count() < 1:
            assert time.monotonic() < end, 'the recorder never matched'
            time.sleep(0.02)
        for i in range(300):
            pub.publish(Float64(data=float(i)))
        recorder.close()
    finally:
        for node in (sender, recorder):
            if node is not None:
                node.destroy_node()
        rclpy.shutdown(context=context)
    values = [m.data for t, _, _, m in read_messages(str(out)) if t == '/drive/frequency']
    assert values == [float(i) for i in range(300)]


@pytest.mark.parametrize('output', ['/proc/x.mcap', 'a_file/x.mcap'])
@pytest.mark.parametrize('executable, parameter', [(RECORDER, 'output'),
                                                   (NODE, 'log.output')])
def test_an_unwritable_output_is_one_line_and_exit_2(tmp_path, output, executable, parameter):
    """The recorder's output and the node's own log alike; the node starts no plant."""
    (tmp_path / 'a_file').write_text('not a directory')
    path = output if output.startswith('/') else str(tmp_path / output)
    code, out = _run_to_end([executable, '--ros-args', '-p', f'{parameter}:={path}'])
    assert code == 2
    assert f'{os.path.basename(executable)}: {parameter} {path}: cannot write it' in out
    assert 'Traceback' not in out and 'plant process' not in out


@pytest.mark.wall_clock
def test_state_is_current_for_a_late_subscriber_and_commands_complete(probe, tmp_path):
    """
    Check the QoS per topic with subscribers that join 3 s after the node started.

    A volatile subscriber's first joint_states is within 0.3 s of the newest; a transient-
    local one on ``commands`` gets the start-up record (stamped at the first tick) and no
    state history exists to flood it.
    """
    with running(NODE, '--params-file', CONFIG, log_path=tmp_path / 'node.log'):
        probe.record('/diagnostics', DiagnosticArray)
        probe.wait_for(lambda: probe.received['/diagnostics'], 30.0, '/diagnostics')
        probe.spin(2.0)
        probe.record('joint_states', JointState)
        probe.record('commands', JointState, TRANSIENT_LOCAL)
        probe.wait_for(lambda: probe.received['joint_states'] and
                       probe.received['commands'], 10.0, 'late samples')
        probe.spin(0.5)
    stamps = [stamp_s(m) for _, m in probe.received['joint_states']]
    assert stamps[0] > 2.0 and stamps[-1] - stamps[0] < 1.0  # no seconds-old history
    assert stamp_s(probe.received['commands'][0][1]) == pytest.approx(1e-3)


@pytest.mark.wall_clock
def test_drive_parameters_are_start_values_and_commands_say_what_runs(probe, tmp_path):
    probe.record('commands', JointState, TRANSIENT_LOCAL)
    with running(NODE, '--params-file', CONFIG, log_path=tmp_path / 'node.log'):
        probe.wait_for_subscribers('drive/amplitude', Float64, timeout=30.0)
        probe.publish('drive/amplitude', Float64(data=1.0))
        probe.wait_for(lambda: any(m.position[1] == 1.0 for _, m in
                                   probe.received['commands']), 10.0, 'the amplitude applied')
        request = GetParameters.Request(names=['drive.amplitude'])
        got = probe.call(GetParameters, '/hybrid_actuator/get_parameters', request)
    assert got.values[0].double_value == 0.0  # the start value, as documented


@pytest.mark.wall_clock
def test_load_force_has_a_physical_range(probe, tmp_path):
    probe.record('commands', JointState, TRANSIENT_LOCAL)
    with running(NODE, '--params-file', CONFIG, log_path=tmp_path / 'node.log'):
        probe.wait_for_subscribers('load/force', Float64, timeout=30.0)
        probe.publish('load/force', Float64(data=1e12))
        probe.publish('load/force', Float64(data=-1500.0))  # an overload, inside the range
        probe.wait_for(lambda: any(m.position[2] == -1500.0 for _, m in
                                   probe.received['commands']), 10.0, 'the good force')
    assert all(m.position[2] != 1e12 for _, m in probe.received['commands'])
    assert 'load/force = 1000000000000.0 N: allowed range [-1774.17, 1774.17]' in \
        (tmp_path / 'node.log').read_text()


@pytest.mark.wall_clock
def test_a_double_ctrl_c_is_a_clean_exit(probe, tmp_path):
    probe.record('/diagnostics', DiagnosticArray)
    with running(NODE, '--params-file', CONFIG, log_path=tmp_path / 'node.log') as proc:
        probe.wait_for(lambda: probe.received['/diagnostics'], 30.0, '/diagnostics')
        plant = int({kv.key: kv.value for kv in
                     probe.received['/diagnostics'][-1][1].status[0].values}['plant_pid'])
        proc.send_signal(signal.SIGINT)
        time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        assert proc.wait(15) == 0
    assert not os.path.exists(f'/proc/{plant}') or \
        open(f'/proc/{plant}/stat').read().rsplit(')', 1)[1].split()[0] == 'Z'


@pytest.mark.wall_clock
def test_the_command_tool_says_what_took_effect_and_what_the_node_refused(tmp_path):
    """
    Each value in effect is said, exit 0; a refused one with the node's reason, exit 1.

    It printed '/drive/frequency <- 2500' although the node refused 2.5 kHz (pmn_pt's input
    holds to 1 kHz). Now it waits for ``commands`` to show each value, and reads the
    node's refusal from /rosout.
    """
    tool = os.path.join(BIN, 'hybrid-actuator-command')
    with running(NODE, '--params-file', CONFIG, log_path=tmp_path / 'node.log'):
        good = _run_to_end([tool, '--amplitude', '1', '--frequency', '600'], timeout=60.0)
        bad = _run_to_end([tool, '--frequency', '2500'], timeout=60.0)
    assert good[0] == 0, good[1]
    assert '/drive/amplitude <- 1: in effect' in good[1]
    assert '/drive/frequency <- 600: in effect' in good[1]
    assert bad[0] == 1, bad[1]
    assert ('/drive/frequency <- 2500: not in effect after 3 s; the node said: refused: '
            'drive/frequency = 2500.0 Hz: allowed range [0, 1000]') in bad[1]


@pytest.mark.parametrize('value', ['inf', '-inf', 'nan'])
def test_the_command_tool_refuses_a_force_that_is_not_finite(value, capsys):
    from hybrid_actuator_sim.nodes.command_cli import build_parser

    with pytest.raises(SystemExit):
        build_parser().parse_args([f'--force={value}'])
    assert f"argument --force: '{value}': must be finite" in capsys.readouterr().err


@pytest.mark.wall_clock
def test_a_bad_physics_override_is_refused_alone(probe, tmp_path):
    with running(NODE, '--params-file', CONFIG, '-p', 'physics.bulk_modulus:=-1.0', '-p',
                 'physics.reed_damping:=0.71', log_path=tmp_path / 'node.log'):
        request = GetParameters.Request(names=['physics.reed_damping',
                                               'physics.bulk_modulus'])
        got = probe.call(GetParameters, '/hybrid_actuator/get_parameters', request, 30.0)
    log = (tmp_path / 'node.log').read_text()
    assert 'parameter physics.bulk_modulus: refused' in log
    assert 'as is' not in log  # the good override was kept
    assert got.values[0].double_value == 0.71
    assert got.values[1].double_value > 0.0  # the preset's


@pytest.mark.wall_clock
def test_the_recorder_defaults_cover_every_topic_of_the_node(probe, tmp_path):
    from hybrid_actuator_sim.nodes.recorder_node import ACTUATOR_TOPICS

    def graph():
        node = probe.node
        if ('hybrid_actuator', '/') not in node.get_node_names_and_namespaces():
            return []
        return (node.get_subscriber_names_and_types_by_node('hybrid_actuator', '/') +
                node.get_publisher_names_and_types_by_node('hybrid_actuator', '/'))

    with running(NODE, '--params-file', CONFIG, log_path=tmp_path / 'node.log'):
        probe.wait_for(lambda: ('/valve/direction', ['std_msgs/msg/Int8']) in graph(), 30.0,
                       'the node in the graph')
        topics = dict((name, types[0]) for name, types in graph())
    recorded = {'/' + name.lstrip('/'): kind for name, kind in ACTUATOR_TOPICS.items()}
    ours = {t: k for t, k in topics.items() if t not in ('/parameter_events', '/rosout')}
    assert ours.items() <= recorded.items()  # valve/direction included
