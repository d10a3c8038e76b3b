"""actuator_node with real rclpy: the executable as a subprocess, and in-process."""

import math
import os
import re

import numpy as np
import pytest
import yaml

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64, Float64MultiArray, Int8  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from hybrid_actuator_sim.analysis import mean_velocity, run_sweep  # noqa: E402
from hybrid_actuator_sim.simulator import TRACE_SIGNALS  # noqa: E402

from ros_helpers import (BIN, NODE_CONFIG as CONFIG, Probe, closing_counts,  # noqa: E402
                         node_config_params, running, stamp_s)

pytestmark = [pytest.mark.ros, pytest.mark.wall_clock]
NODE = os.path.join(BIN, 'actuator_node')


@pytest.fixture
def probe():
    p = Probe()
    yield p
    p.close()


def _start(probe, tmp_path, *extra):
    """
    Start the node with the PMN config; wait for its first joint_states.

    The probe takes only the topics these tests read: each 1 kHz topic more costs the
    Python probe about 0.1 ms a message, and a probe behind its stream makes every wait long.
    """
    for topic, kind in (('joint_states', JointState), ('commands', JointState),
                        ('trace', Float64MultiArray), ('/diagnostics', DiagnosticArray)):
        probe.record(topic, kind)
    ctx = running(NODE, '--params-file', CONFIG, *extra, log_path=tmp_path / 'node.log')
    proc = ctx.__enter__()
    probe.wait_for(lambda: probe.received['joint_states'], 30.0, 'joint_states')
    for topic in ('drive/frequency', 'drive/amplitude', 'load/force'):
        probe.wait_for_subscribers(topic, Float64, timeout=30.0)
    return ctx, proc


def _shaft(probe, since_stamp=0.0):
    rows = [(stamp_s(m), m.position[0], m.velocity[0])
            for _, m in probe.received['joint_states'] if stamp_s(m) >= since_stamp]
    return [r[0] for r in rows], [r[1] for r in rows]


def _model_positions(probe, stamps):
    """
    Return the model's shaft positions at ``stamps`` for the commands the node logged.

    One replay from the first tick: call it once, after the run, with every stamp to check
    (commands after a stamp do not change the state at it).
    """
    from hybrid_actuator_sim.replay import LoggedRun, replay
    from hybrid_actuator_sim.replay.run import COMMAND_NAMES

    events = {}
    for _, m in probe.received['commands']:
        values = dict(zip(m.name, m.position))
        events[int(round(stamp_s(m) / 1e-3))] = (
            {COMMAND_NAMES[n]: v for n, v in values.items() if n in COMMAND_NAMES},
            int(values['resets']))
    last = int(round(stamps[-1] / 1e-3))
    run = LoggedRun(params=node_config_params(), step_s=1e-5)
    x = replay(run, events, last).signals['shaft_position']
    return [float(x[int(round(t / 1e-3)) - 1]) for t in stamps]


def test_drive_rate_bad_commands_and_reset(probe, tmp_path):
    # What the sweep CLI reports for the same preset, method and frequency.
    ref = run_sweep(node_config_params(), [600.0], cycles=120, method='staggered',
                    step_s=1e-5, lumps='realtime')[0]
    ctx, proc = _start(probe, tmp_path)
    try:
        # Samples come on the configured 1 kHz grid of simulation time (the node's own
        # counts, checked at the end, show every state topic got every tick; a loaded probe
        # may miss some of its 1 kHz samples).
        probe.spin(0.5)
        steps = np.diff([stamp_s(m) for _, m in probe.received['joint_states']])
        assert np.allclose(steps / 1e-3, np.round(steps / 1e-3), atol=1e-6)
        assert np.isclose(np.median(steps), 1e-3)
        _, x = _shaft(probe)
        assert max(abs(v) for v in x) == 0.0  # drive off in the shipped config
        # Amplitude first (no motion at f = 0), then frequency: the drive starts at phase 0.
        probe.publish('drive/amplitude', Float64(data=1.0))
        probe.spin(0.2)
        t_cmd = stamp_s(probe.received['joint_states'][-1][1])
        probe.publish('drive/frequency', Float64(data=600.0))
        probe.wait_for(lambda: _shaft(probe, t_cmd)[1][-1] > 1e-4, 10.0, 'the shaft to move')
        # The commands topic says when 600 Hz applied; its message can arrive after the
        # state of that tick (topics are not ordered against each other).
        probe.wait_for(lambda: any(m.position[0] == 600.0 for _, m in probe.received['commands']),
                       10.0, 'the commands topic to show 600 Hz')
        # Every sample the probe got is the simulator's, run with the commands at the ticks
        # the node applied them (the commands topic): the node's physics is the model's.
        # Checked after the run, in one replay (``checks``: stamps and received positions).
        checks = [_shaft(probe, t_cmd)]
        t_start = next(stamp_s(m) for _, m in probe.received['commands']
                       if m.position[0] == 600.0) - 1e-3  # the tick that applied 600 Hz
        probe.wait_for(lambda: _shaft(probe)[0][-1] > t_start + 0.2, 10.0, '0.2 s of motion')
        # A loaded probe may not take every 1 kHz message, but the samples it got
        # are the model's (above), so the model's fill the gaps: every tick of the window.
        window = [t_start + 0.1 + 1e-3 * k for k in range(101)]
        # Bad commands: refused with a log line naming input and range; motion goes on
        # at the last good command (the shaft is mid-stroke here, ~25 mm from the stop).
        # 2.5 kHz is past the frequencies pmn_pt's input polynomial was measured at: it
        # drove the stack at 16 times its rating there, and the plant diverged.
        for topic, value in (('drive/frequency', 2500.0), ('drive/amplitude', 2.0),
                             ('load/force', math.inf)):
            probe.publish(topic, Float64(data=value))
        probe.publish('valve/direction', Int8(data=-1))  # pmn_pt has no directional valve
        t_bad = stamp_s(probe.received['joint_states'][-1][1])
        x_bad = probe.received['joint_states'][-1][1].position[0]
        probe.wait_for(lambda: _shaft(probe)[0][-1] > t_bad + 0.06, 5.0, '60 ms more')
        t, x = _shaft(probe, t_bad + 0.01)
        # Still pumping (or held at the far stop it reached), exactly as the model does with
        # the last good commands: the bad ones changed nothing (commands, below).
        assert x[-1] >= x_bad
        checks.append((t, x))
        applied = probe.received['commands'][-1][1]
        assert dict(zip(applied.name, applied.position)) == {
            'drive_frequency': 600.0, 'drive_amplitude': 1.0, 'load_force': 0.0,
            'load_mass': 0.0, 'return_valve': 0.0, 'direction': 1.0,
            'resets': 0.0, 'integrator_step': 1e-5}  # the last good ones; no reset yet
        probe.spin(1.1)  # past the per-topic log throttle
        probe.publish('drive/frequency', Float64(data=math.nan))
        probe.spin(0.2)
        # ~/reset puts the shaft back at the retracted stop.
        assert x[-1] > 0.01
        response = probe.call(Trigger, '/hybrid_actuator/reset', Trigger.Request())
        assert response.success
        # The probe lags the node; the response says when (simulation time) it reset.
        t_reset = float(re.search(r't = ([0-9.]+) s', response.message).group(1))
        probe.wait_for(lambda: _shaft(probe)[0][-1] > t_reset + 0.01, 5.0, 'samples after')
        t, x = _shaft(probe, t_reset + 0.5e-3)
        # Back at the retracted stop at t_reset, and pumping again from there. A loaded
        # probe may miss the first samples, so bound x by what the pump can do since.
        assert x[0] <= 0.4 * (t[0] - t_reset)  # m: below 0.4 m/s, twice pmn_pt's peak
        # The trace carries the tick's sub-samples at 20 kHz, labelled.
        tr = probe.received['trace'][-1][1]
        assert tr.layout.dim[1].label == ','.join(TRACE_SIGNALS)
        assert tr.layout.dim[0].size == 20 and len(tr.data) == 20 * len(TRACE_SIGNALS)
        diag = probe.received['/diagnostics'][-1][1].status[0]
        values = {kv.key: kv.value for kv in diag.values}
        assert float(values['real_time_factor']) > 0.0  # measured in benchmarks/, not here
        assert values['substeps_per_tick'] == '100'
        assert values['integrator_status'] == 'running'  # INTERFACE.md: integrator health
    finally:
        ctx.__exit__(None, None, None)
    assert proc.returncode == 0
    stamps = sorted([stamp for t, _ in checks for stamp in t] + window)
    model = dict(zip(stamps, _model_positions(probe, stamps)))
    for t, x in checks:
        assert [model[stamp] for stamp in t] == pytest.approx(x, abs=1e-9)
    v_node = mean_velocity(window, [model[stamp] for stamp in window])
    assert v_node == pytest.approx(ref['steady_velocity_m_s'], rel=0.03)
    log = (tmp_path / 'node.log').read_text()
    counts, _ = closing_counts(log)
    state = {t: n for t, n in counts.items() if t not in ('/commands', '/faults')}
    assert len(state) == 7 and len(set(state.values())) == 1  # every topic, every tick
    assert ('drive/frequency = 2500.0 Hz: allowed range [0, 1000] (the input model G(f) was '
            'measured up to 1000 Hz: physics.input_polynomial_max_frequency)') in log
    assert 'drive/frequency = nan Hz: allowed range' in log
    assert 'drive/amplitude = 2.0: allowed range [0, 1]' in log
    assert 'load/force = inf N: allowed range [-1774.17, 1774.17]' in log
    assert 'valve/direction = -1: allowed only +1: the parameter set has no directional' in log


def test_force_above_blocked_force_stalls_the_shaft(probe, tmp_path):
    ctx, proc = _start(probe, tmp_path)
    try:
        probe.publish('load/force', Float64(data=1000.0))  # N; the stack blocks near 300 N
        # Topics carry no order between them: start the drive once the node applied the load.
        probe.wait_for(lambda: probe.received['commands'] and dict(zip(
            probe.received['commands'][-1][1].name,
            probe.received['commands'][-1][1].position))['load_force'] == 1000.0, 10.0,
            'the load in effect')
        probe.publish('drive/amplitude', Float64(data=1.0))
        probe.publish('drive/frequency', Float64(data=600.0))
        probe.spin(1.5)
        _, x = _shaft(probe)
        assert max(x) < 1e-5
        js = probe.received['joint_states'][-1][1]
        assert js.effort[0] > 100.0  # the hydraulic force built up against the load
    finally:
        ctx.__exit__(None, None, None)
    assert proc.returncode == 0


def test_bad_parameters_are_refused_and_the_node_runs(probe, tmp_path):
    ctx, proc = _start(probe, tmp_path, '-p', 'publish_rate:=0.0', '-p', 'preset:=nope',
                       '-p', 'physics.lumps_tube:=0', '-p', 'clock_mode:=fast')
    try:
        # It runs: ticks keep coming (a wait, not a 0.5 s window: a loaded host lags).
        probe.wait_for(lambda: len(probe.received['joint_states']) > 100, 10.0,
                       '100 joint_states')
    finally:
        ctx.__exit__(None, None, None)
    assert proc.returncode == 0
    log = (tmp_path / 'node.log').read_text()
    assert 'parameter publish_rate: refused' in log and '[1, 10000]' in log
    assert "preset: unknown preset 'nope'" in log
    assert 'parameter physics.lumps_tube: refused' in log
    assert "clock_mode = 'fast': allowed 'wall' or 'sim'" in log


def test_a_rate_the_step_cannot_tick_falls_back_and_runs(probe, tmp_path):
    ctx, proc = _start(probe, tmp_path, '-p', 'publish_rate:=300.0')  # 3.33 ms / 10 us
    try:
        probe.wait_for(lambda: len(probe.received['joint_states']) > 100, 10.0,
                       '100 joint_states')
        js = probe.received['joint_states']
        assert stamp_s(js[-1][1]) - stamp_s(js[-2][1]) == pytest.approx(1e-3)  # 1 kHz
    finally:
        ctx.__exit__(None, None, None)
    assert proc.returncode == 0
    log = (tmp_path / 'node.log').read_text()
    assert ('tick 0.00333333 s must be a whole number of steps of 1e-05 s; using staggered '
            'at its real-time step and publish_rate 1000 Hz') in log


def test_in_process_sim_clock_publishes_clock_every_tick():
    from rclpy.parameter import Parameter

    from hybrid_actuator_sim.nodes.actuator_node import ActuatorNode

    probe = Probe('sim_probe')
    node = None
    try:
        # A calibrated preset with a stiff oil: the default step 0 picks its stable 5 us.
        node = ActuatorNode(context=probe.context, parameter_overrides=[
            Parameter('preset', value='pmn_pt_300v_calibrated'),
            Parameter('clock_mode', value='sim'), Parameter('drive.frequency', value=500.0),
            Parameter('drive.amplitude', value=1.0)])
        assert node.plant.facts.step_s == 5e-6 and node.plant.facts.steps_per_tick == 200
        probe.executor.add_node(node)
        node.begin()  # what run_node does once set-up is frozen
        probe.record('/clock', Clock)
        probe.record('joint_states', JointState)
        probe.wait_for(lambda: len(probe.received['joint_states']) > 300, 30.0, 'sim ticks')
        clocks = [c.clock.sec + c.clock.nanosec * 1e-9 for _, c in probe.received['/clock']]
        steps = {round(b - a, 9) for a, b in zip(clocks, clocks[1:])}
        assert steps == {0.001}
        assert probe.received['joint_states'][-1][1].position[0] > 0.0
    finally:
        if node is not None:
            probe.executor.remove_node(node)
            node.close()
            node.destroy_node()
        probe.close()


SHIPPED_CONFIGS = sorted(p for p in os.listdir(os.path.join(os.path.dirname(CONFIG)))
                         if p.endswith('.yaml'))


@pytest.mark.parametrize('config', SHIPPED_CONFIGS)
def test_every_shipped_config_starts_as_it_says(probe, tmp_path, config):
    """
    Each node config in ``config/`` starts with every parameter it sets taken, no ERROR.

    A value the node refuses is logged at ERROR and replaced by a default (a refused
    overload step, say, falls back to none), and the node still runs: only its log says
    so. So each config runs until its first /diagnostics, and then its log has no ERROR
    line, its start line names its preset, and /diagnostics reports the step and the
    overload step the config asks for (0: the preset's; none: 0).
    """
    path = os.path.join(os.path.dirname(CONFIG), config)
    with open(path) as fh:
        (section,) = yaml.safe_load(fh).values()
    params = section['ros__parameters']
    integrator = params.get('integrator', {})
    probe.record('/diagnostics', DiagnosticArray)
    log = tmp_path / 'node.log'
    with running(NODE, '--params-file', path, log_path=log) as proc:
        probe.wait_for(lambda: any(kv.key == 'overload_step_s' for _, m in
                                   probe.received['/diagnostics'] for kv in m.status[0].values),
                       30.0, 'the first /diagnostics')
    assert proc.returncode == 0
    text = log.read_text()
    assert '[ERROR]' not in text, text
    assert f"[hybrid_actuator]: {params['preset']}: " in text
    values = {kv.key: kv.value for kv in probe.received['/diagnostics'][-1][1].status[0].values}
    assert float(values['overload_step_s']) == pytest.approx(
        integrator.get('overload_step', 0.0), rel=1e-5)
    if integrator.get('step'):
        assert f"at {integrator['step']:g} s" in text
