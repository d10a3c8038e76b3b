"""
The offline review of a real recorded run: segments, velocity, markers, HTML, Foxglove.

One module fixture records the README's command sequence with the real nodes: pump at
600 Hz, then a 20 N load, then drive off and return valve open. Every check reads that
MCAP file back, but two that need no node: the refusal of files that are not MCAP, and the
browser's look at the HTML report of a node-format log written without ROS traffic
(``write_runs_from_rest``). The first runs in the parallel pass; the browser's, and the
two that decode with Foxglove's npm packages, in the last pass, after scripts/test.sh has
installed those tools (``test_tools``).
"""

import csv
import json
import os
import re
import shutil
import subprocess
import time
import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402

from hybrid_actuator_sim.cli import report as report_cli  # noqa: E402
from hybrid_actuator_sim.logs.columns import load_log  # noqa: E402
from hybrid_actuator_sim.logs.html import write_html  # noqa: E402
from hybrid_actuator_sim.logs.reader import read_messages  # noqa: E402
from hybrid_actuator_sim.logs.report import summarize  # noqa: E402
from hybrid_actuator_sim.model import load_preset  # noqa: E402
from hybrid_actuator_sim.nodes._topics import COMMANDS_QOS  # noqa: E402
from hybrid_actuator_sim.replay.write import write_runs_from_rest  # noqa: E402
from hybrid_actuator_sim.simulator import ActuatorSimulator  # noqa: E402

from foxglove_helpers import (HAS_FOXGLOVE, assert_foxglove_reads_as_python,  # noqa: E402
                              foxglove, needs_foxglove)
from ros_helpers import BIN, REPO, Probe, running  # noqa: E402

pytestmark = pytest.mark.ros
#: The tests that read the recorded run: they run alone, with the nodes (scripts/test.sh).
recorded = pytest.mark.wall_clock
#: (wall seconds after the node is up, topic, value): the README's sequence, shortened.
SEQUENCE = [(0.3, 'drive/amplitude', 1.0), (0.35, 'drive/frequency', 600.0),
            (1.6, 'load/force', 20.0), (2.6, 'drive/frequency', 0.0),
            (2.65, 'valve/return', 1.0)]
RUN_S = 5.0
#: The node's rate: the review does not depend on it, and at a quarter of the messages of
#: 1 kHz the recorder (beside a SCHED_FIFO node and plant) keeps up on a loaded host, so
#: every command is in the log.
RATE_HZ = 250.0
TICK_S = 1.0 / RATE_HZ
COMMAND_OF = {'drive/amplitude': 'drive_amplitude', 'drive/frequency': 'drive_frequency',
              'load/force': 'load_force', 'valve/return': 'return_valve'}


def _published(probe):
    """Return the topics the actuator node publishes, once it is in the graph."""
    def names():
        node = probe.node
        if ('hybrid_actuator', '/') not in node.get_node_names_and_namespaces():
            return set()
        return {n for n, _ in node.get_publisher_names_and_types_by_node('hybrid_actuator',
                                                                         '/')}

    probe.wait_for(lambda: '/trace' in names(), 30.0, 'the node in the graph')
    return names()


def _applied(probe, topic, value):
    """Return whether the node's latest /commands message shows ``topic`` at ``value``."""
    received = probe.received['/commands']
    if not received:
        return False
    msg = received[-1][1]
    return dict(zip(msg.name, msg.position))[COMMAND_OF[topic]] == value


@pytest.fixture(scope='module')
def run(tmp_path_factory):
    """Record the sequence; return (log path, the node's published topics)."""
    tmp = tmp_path_factory.mktemp('report')
    out = tmp / 'run.mcap'
    probe = Probe('report_test_probe')
    probe.record('/commands', JointState, COMMANDS_QOS)
    try:
        with running(os.path.join(BIN, 'recorder_node'), '-p', f'output:={out}',
                     log_path=tmp / 'recorder.log') as rec:
            probe.wait_for(lambda: 'recording' in (tmp / 'recorder.log').read_text(), 20.0,
                           'the recorder to start')
            time.sleep(1.0)
            with running(os.path.join(BIN, 'actuator_node'), '--params-file',
                         os.path.join(REPO, 'config', 'actuator.yaml'),
                         '-p', f'publish_rate:={RATE_HZ}', log_path=tmp / 'node.log'):
                for topic in ('drive/frequency', 'load/force', 'valve/return'):
                    probe.wait_for_subscribers(topic, Float64, count=2, timeout=30.0)
                probe.wait_for_recorder(tmp / 'recorder.log')
                published = _published(probe)
                start = time.monotonic()
                for delay, topic, value in SEQUENCE:
                    probe.spin(max(0.0, start + delay - time.monotonic()))
                    probe.publish(topic, Float64(data=value))
                    # One segment per command, as the tests expect, even on a slow host.
                    probe.wait_for(lambda t=topic, v=value: _applied(probe, t, v), 10.0,
                                   f'the node to apply {topic} {value}')
                probe.spin(max(0.0, start + RUN_S - time.monotonic()))
            time.sleep(1.0)
        assert rec.returncode == 0
    finally:
        probe.close()
    return str(out), published


@pytest.fixture(scope='module')
def review(run):
    path, _ = run
    log = load_log(path)
    return log, summarize(log)


def _commands(path):
    """Return [(stamp [s], {name: value})] of the log's commands, read by mcap_ros2."""
    return [(m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec, dict(zip(m.name, m.position)))
            for _, _, _, m in read_messages(path, ['/commands'])]


@recorded
def test_every_segment_with_its_true_span_and_stop_status(run, review):
    """
    Segments run from one applied command to the next; the shaft's place follows physics.

    pmn_pt at 600 Hz and full drive pumps about 180 mm/s: the 61.1 mm stroke is used up in
    about 0.35 s of the 1.25 s the command holds, so that segment moves, then sits at the
    far stop ('mixed'). 20 N is under half the blocked force at 600 Hz (about 44 N), so the
    shaft stays at the far stop. With the drive off and the return valve open, the load
    drives it back (about 65 mm/s: under 1 s for the stroke) to the retracted stop.
    """
    path, _ = run
    _, s = review
    applied = _commands(path)
    segs = s['segments']
    assert [round(g['t_start'], 6) for g in segs] == [round(t, 6) for t, _ in applied]
    assert [round(g['t_end'], 6) for g in segs[:-1]] == [round(t, 6) for t, _ in applied[1:]]
    log, _ = review
    assert segs[-1]['t_end'] == pytest.approx(log.topic('joint_states').stamp[-1] + TICK_S)
    by_label = {g['label']: g for g in segs}
    assert segs[0]['status'] == 'at the retracted stop'
    pump, load, back = by_label['600 Hz'], by_label['+20 N'], by_label['return 1.0']
    assert pump['status'] == 'mixed'
    assert [st for _, _, st in pump['spans']] == ['moving', 'far']
    assert 0.25 < pump['seconds']['moving'] < 0.5
    assert pump['seconds']['far'] == pytest.approx(pump['t_end'] - pump['t_start']
                                                   - pump['seconds']['moving'], abs=2 * TICK_S)
    assert load['status'] == 'at the far stop'
    assert back['status'] == 'mixed' and [st for _, _, st in back['spans']][-2:] == \
        ['moving', 'retracted']
    assert 0.6 < back['seconds']['moving'] < 1.4 and back['seconds']['retracted'] > 0.3
    assert back['mean_velocity_m_s'] == pytest.approx(-s['stroke_m']
                                                      / back['seconds']['moving'], rel=0.05)
    assert s['stroke_m'] == pytest.approx(0.0711 - 2 * 0.005, abs=1e-4)  # 2.8 in - 2 x 5 mm


@recorded
def test_moving_velocity_is_the_simulators_mean_for_that_command(review):
    """The 600 Hz segment's whole-cycle mean while moving is the simulator's, within 3 %."""
    _, s = review
    pump = next(g for g in s['segments'] if g['label'] == '600 Hz')
    assert pump['cycles'] > 100, pump
    sim = ActuatorSimulator(load_preset('pmn_pt'))
    sim.set_amplitude(1.0)
    sim.set_frequency(600.0)
    duration = pump['cycles'] / 600.0
    while sim.t < duration - 1e-9:
        sim.tick()
    expected = sim.outputs().shaft_position / sim.t  # from rest, over whole cycles
    assert pump['mean_velocity_m_s'] == pytest.approx(expected, rel=0.03)


@recorded
def test_markers_sit_at_the_command_stamps(run, review, tmp_path):
    path, _ = run
    log, s = review
    page = tmp_path / 'report.html'
    write_html(log, str(page))
    marks = json.loads(re.search(r'<script type="application/json" id="markers">(.*?)'
                                 r'</script>', page.read_text()).group(1))
    stamps = [t for t, _ in _commands(path)][1:]  # every change after the start
    # Changes closer than 1 % of the run share a marker, its labels joined in order.
    assert ', '.join(m['label'] for m in marks) == \
        'amplitude 1, 600 Hz, +20 N, 0 Hz, return 1.0'
    times = [m['t'] for m in marks]
    assert set(np.round(times, 6)) <= set(np.round(stamps, 6))
    span = s['duration_s']
    for t in stamps:
        assert min(t - m for m in times if m <= t + 1e-9) < 0.01 * span + 1e-9
    shapes = [x for x in re.findall(r'"x0":([0-9.e+-]+)', page.read_text())]
    assert {round(float(x), 6) for x in shapes} >= {round(m['t'], 6) for m in marks}


@recorded
def test_cli_writes_plots_csv_and_a_decimated_trace(run, review, tmp_path, capsys):
    path, _ = run
    log, s = review
    assert report_cli.main([path, '--plots', str(tmp_path / 'p'), '--csv', str(tmp_path / 'c'),
                            '--topics', 'joint_states,trace', '--at', '1.0']) == 0
    out = capsys.readouterr().out
    assert '600 Hz' in out and 'mixed' in out and 'at the far stop' in out
    for name in ('shaft.png', 'pressures.png', 'valves.png', 'trace.png'):
        assert (tmp_path / 'p' / name).read_bytes()[:4] == b'\x89PNG'
    with open(tmp_path / 'c' / 'trace.csv', newline='') as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:3] == ['t', 'x_L', 'v_L'] and len(rows) - 1 == s['counts']['/trace']
    assert report_cli.main([path, '--csv', str(tmp_path / 'full'), '--topics', 'trace',
                            '--full-trace']) == 0
    with open(tmp_path / 'full' / 'trace.csv') as fh:
        per_tick = log.topic('trace')['layout.dim[0].size'][0]
        assert sum(1 for _ in fh) - 1 == per_tick * s['counts']['/trace']


@recorded
def test_columns_equal_what_mcap_ros2_decodes(run, review):
    """The vectorised decoder against mcap_ros2's message-by-message one, every message."""
    path, _ = run
    log, _ = review
    ref = {}
    for topic, _, _, m in read_messages(path):
        ref.setdefault(topic, []).append(m)
    for topic, msgs in ref.items():
        t = log.topics[topic]
        assert len(t) == len(msgs), topic
        first = msgs[0]
        if hasattr(first, 'header'):
            assert np.array_equal(t['header.stamp.sec'], [m.header.stamp.sec for m in msgs])
        if hasattr(first, 'position'):
            assert t.names() == list(first.name)
            assert np.array_equal(t['position'], [list(m.position) for m in msgs]), topic
        if hasattr(first, 'fluid_pressure'):
            assert np.array_equal(t['fluid_pressure'], [m.fluid_pressure for m in msgs])
        if topic == '/trace':
            assert np.array_equal(t['data'], [list(m.data) for m in msgs])
        if topic == '/diagnostics':
            values = [{kv.key: kv.value for kv in m.status[0].values} for m in msgs]
            i = list(values[0]).index('ticks')
            assert list(t[f'status[0].values[{i}].value']) == [v['ticks'] for v in values]


def test_files_that_are_not_mcap_exit_non_zero(tmp_path, capsys):
    empty = tmp_path / 'empty.mcap'
    empty.write_bytes(b'')
    noise = tmp_path / 'noise.mcap'
    noise.write_bytes(np.random.default_rng(1).bytes(4096))
    for argv, match in (([str(empty)], 'not an MCAP file (it is empty'),
                        ([str(noise)], 'not an MCAP file (it starts with'),
                        ([str(tmp_path)], 'is a directory'),
                        (['--fix-schemas', str(noise), str(tmp_path / 'o.mcap')],
                         'not an MCAP file')):
        with pytest.raises(SystemExit) as info:
            report_cli.main(argv)
        assert info.value.code == 2
        assert match in capsys.readouterr().err


def _chromium():
    return shutil.which('chromium') or shutil.which('chromium-browser')


_CHROMIUM_FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic',
                   '--no-first-run', '--disable-background-networking',
                   '--disable-component-update', '--disable-sync', '--hide-scrollbars',
                   '--virtual-time-budget=15000']


@pytest.mark.test_tools
@pytest.mark.skipif(_chromium() is None, reason="Debian's chromium is not installed "
                    '(scripts/test.sh installs it where apt-get and root allow)')
def test_html_report_loads_its_plots_in_a_real_browser(tmp_path):
    """The report of a node-format log (two runs from rest, no ROS traffic) in chromium."""
    log_path = str(tmp_path / 'offline.mcap')
    write_runs_from_rest(log_path, load_preset('pmn_pt'), [(600.0, 0.0), (300.0, 2.0)])
    page = tmp_path / 'report.html'
    write_html(load_log(log_path), str(page))
    assert 'cdn' not in page.read_text()[:2000].lower()  # nothing fetched: it opens offline
    common = [_chromium(), *_CHROMIUM_FLAGS, f'--user-data-dir={tmp_path / "profile"}']
    dom = subprocess.run([*common, '--dump-dom', page.as_uri()], capture_output=True,
                         text=True, timeout=120).stdout
    assert re.search(r'<div id="js-errors"></div>', dom), 'the page raised script errors'
    assert dom.count('class="main-svg"') >= 1  # Plotly drew the figure
    assert dom.count('class="scatterlayer') >= 1 or 'gl-container' in dom
    shot = tmp_path / 'report.png'
    subprocess.run([*common, '--window-size=1400,1500', f'--screenshot={shot}',
                    page.as_uri()], capture_output=True, timeout=120)
    assert shot.read_bytes()[:4] == b'\x89PNG' and shot.stat().st_size > 20000


@recorded
def test_the_recorded_runs_html_report_holds_its_plots_offline(review, tmp_path):
    """The real run's page: Plotly inline (no CDN), a figure per plot, the segment table."""
    log, summary = review
    page = tmp_path / 'report.html'
    write_html(log, str(page))
    text = page.read_text()
    assert 'cdn' not in text[:2000].lower()
    assert 'Plotly.newPlot' in text or 'Plotly.react' in text
    assert '600 Hz' in text and len(summary['segments']) >= 3


@recorded
@pytest.mark.test_tools
@needs_foxglove
def test_foxglove_decodes_every_message_as_python_does(run, review):
    path, _ = run
    _, s = review
    assert_foxglove_reads_as_python(path, s['counts'])


def _old_style_copy(src, dst):
    """Write ``src`` as logs were written before the fix: ``MSG: pkg/msg/Name``."""
    from mcap.reader import make_reader
    from mcap.writer import Writer

    with open(src, 'rb') as fin, open(dst, 'wb') as fout:
        w = Writer(fout)
        w.start(profile='ros2', library='old')
        schemas, channels = {}, {}
        for schema, channel, message in make_reader(fin).iter_messages():
            if schema.id not in schemas:
                text = re.sub(r'^MSG: (\w+)/(\w+)$', r'MSG: \1/msg/\2', schema.data.decode(),
                              flags=re.MULTILINE)
                schemas[schema.id] = w.register_schema(schema.name, 'ros2msg', text.encode())
            if channel.id not in channels:
                channels[channel.id] = w.register_channel(channel.topic, 'cdr',
                                                          schemas[schema.id])
            w.add_message(channels[channel.id], message.log_time, message.data,
                          message.publish_time)
        w.finish()


@recorded
@pytest.mark.test_tools
def test_fix_schemas_makes_an_old_log_readable_by_foxglove(run, tmp_path, capsys):
    path, _ = run
    old, fixed = str(tmp_path / 'old.mcap'), str(tmp_path / 'fixed.mcap')
    _old_style_copy(path, old)
    assert report_cli.main(['--fix-schemas', old, fixed]) == 0
    assert 'schema(s) fixed' in capsys.readouterr().out
    a, b = load_log(old), load_log(fixed)  # the same messages, value for value
    for topic in a.topics:
        for column in a.topics[topic].columns:
            x, y = a.topics[topic][column], b.topics[topic][column]
            assert len(x) == len(y) and all(  # object columns hold per-message arrays
                np.array_equal(u, v) for u, v in zip(x, y)), (topic, column)
    if HAS_FOXGLOVE:
        before, after = foxglove(old), foxglove(fixed)
        assert before['/joint_states']['errors'] == before['/joint_states']['count'] > 0
        assert 'std_msgs/Header' in before['/joint_states']['error']
        assert all(e['errors'] == 0 for e in after.values())


def _layout_topics(node):
    """Yield every topic a Foxglove layout's panels name."""
    if isinstance(node, dict):
        for key, value in node.items():
            if key == 'value' and isinstance(value, str) and value.startswith('/'):
                yield re.match(r'(/[\w/]+?)\.', value).group(1)
            elif key in ('topicPath', 'topicToRender'):
                yield value
            else:
                yield from _layout_topics(value)
    elif isinstance(node, list):
        for item in node:
            yield from _layout_topics(item)


@recorded
def test_layouts_parse_and_name_the_nodes_topics(run):
    _, published = run
    with open(os.path.join(REPO, 'config', 'foxglove', 'hybrid_actuator.json')) as fh:
        layout = json.load(fh)
    topics = set(_layout_topics(layout['configById']))
    assert {'/joint_states', '/pressure/chamber', '/valves', '/trace', '/diagnostics',
            '/commands'} <= topics
    assert topics <= published, topics - published
    panels = set(re.findall(r'[\w]+![\w]+', json.dumps(layout['layout'])))
    assert panels == set(layout['configById'])  # every panel placed, none missing
    assert any(p.startswith('Parameters!') for p in panels)
    root = ElementTree.parse(os.path.join(REPO, 'config', 'plotjuggler',
                                          'hybrid_actuator.xml')).getroot()
    curves = [c.get('name') for c in root.iter('curve')]
    assert len(curves) >= 8
    for name in curves:
        assert any(name.startswith(t + '/') for t in published), name
