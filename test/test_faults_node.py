"""Sensor noise, sensor faults and physical faults through the real node and recorder."""

import os
import subprocess

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue  # noqa: E402
from rcl_interfaces.srv import SetParameters  # noqa: E402
from sensor_msgs.msg import FluidPressure, JointState  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402

from hybrid_actuator_sim.logs.columns import load_log  # noqa: E402
from hybrid_actuator_sim.logs.plots import markers  # noqa: E402
from hybrid_actuator_sim.logs.reader import read_messages  # noqa: E402
from hybrid_actuator_sim.logs.report import format_summary, summarize  # noqa: E402
from hybrid_actuator_sim.logs.review import fault_timeline, segments  # noqa: E402
from hybrid_actuator_sim.model.state import TRACE_SIGNALS  # noqa: E402
from hybrid_actuator_sim.sensors import (SENSORS, NoiseSpec, SensorConfig,  # noqa: E402
                                         SensorSuite, sensor_ranges)

from ros_helpers import (BIN, NODE_CONFIG as CONFIG, Probe,  # noqa: E402
                         assert_drops_only_where_starved, ros_env, running, stamp_s)

pytestmark = [pytest.mark.ros, pytest.mark.wall_clock]
NODE = os.path.join(BIN, 'actuator_node')
SIGMA = 1e-4  # m, the shaft encoder's white noise in this test
SEED = 7
#: The tests' publish rate [Hz] and tick [s]. At 1 kHz a Python probe of four topics (or
#: the recorder) beside the plant and the node oversubscribes two cores: it then falls a
#: second behind and loses or misdates what the tests look at. The faults act the same at
#: any rate, so the tests run at a quarter of the messages.
RATE_HZ = 250.0
TICK_S = 1.0 / RATE_HZ


def _set(probe, name, value):
    """Set a string parameter of the node through its service; return the result."""
    param = Parameter(name=name, value=ParameterValue(type=ParameterType.PARAMETER_STRING,
                                                      string_value=value))
    response = probe.call(SetParameters, '/hybrid_actuator/set_parameters',
                          SetParameters.Request(parameters=[param]))
    return response.results[0]


def _faults(probe):
    """Return (level, faults value) of the latest /diagnostics, or None."""
    if not probe.received['/diagnostics']:
        return None
    status = probe.received['/diagnostics'][-1][1].status[0]
    return status.level, {kv.key: kv.value for kv in status.values}.get('faults')


def test_noise_is_seeded_and_exact_and_a_sensor_fault_applies_at_run_time(tmp_path):
    probe = Probe('faults_probe')
    try:
        probe.record('joint_states', JointState)
        probe.record('pressure/chamber', FluidPressure)
        probe.record('pressure/manifold', FluidPressure)
        probe.record('/diagnostics', DiagnosticArray)
        with running(NODE, '--params-file', CONFIG, '-p', f'publish_rate:={RATE_HZ}',
                     '-p', 'noise.shaft_position.type:=gaussian',
                     '-p', f'noise.shaft_position.stddev:={SIGMA}', '-p', f'noise.seed:={SEED}',
                     log_path=tmp_path / 'node.log'):
            probe.wait_for(lambda: len(probe.received['joint_states']) > 150, 30.0,
                           '150 joint_states')
            assert not _set(probe, 'fault.sensor.chamber_pressure', 'melted').successful
            result = _set(probe, 'fault.sensor.chamber_pressure', 'off')
            assert result.successful, result.reason
            t_set = stamp_s(probe.received['joint_states'][-1][1])
            probe.wait_for(lambda: (_faults(probe) or (0, ''))[1] ==
                           'fault.sensor.chamber_pressure=off', 10.0, 'the fault in diagnostics')
            level = _faults(probe)[0]
            probe.spin(0.5)
            assert _set(probe, 'fault.sensor.chamber_pressure', 'ok').successful
            probe.spin(0.5)
    finally:
        probe.close()
    # At rest (drive off) the shaft sits at 0 exactly: every reading is pure noise, the
    # very draws an offline suite with the same seed makes, tick for tick.
    stamps = [stamp_s(m) for _, m in probe.received['joint_states']]
    readings = np.array([m.position[0] for _, m in probe.received['joint_states']])
    ticks = np.round(np.array(stamps) / TICK_S).astype(int)
    suite = SensorSuite(SensorConfig({'shaft_position': NoiseSpec(type='gaussian',
                                                                  stddev=SIGMA)}, SEED),
                        TICK_S, sensor_ranges(0.0611, 7e6))
    offline = [suite.measure({name: 0.0 for name in SENSORS})['shaft_position']
               for _ in range(ticks.max())]
    np.testing.assert_array_equal(readings, np.array(offline)[ticks - 1])
    assert abs(readings.std() - SIGMA) < 0.1 * SIGMA
    # The fault: WARN while on, no chamber readings (the manifold's go on), back after.
    assert level == DiagnosticStatus.WARN
    # By stamps, not by arrivals: on a loaded host messages published before the fault
    # still arrive in the window (16 did once). The chamber's readings stop for the 0.5 s
    # the fault was on (at least the half second spun before it was set back), while the
    # manifold's go on, with at most the gaps of ticks the plant dropped under load.
    chamber = np.array([stamp_s(m) for _, m in probe.received['pressure/chamber']])
    manifold = np.array([stamp_s(m) for _, m in probe.received['pressure/manifold']])
    assert np.diff(chamber).max() > np.diff(manifold).max() + 0.4
    assert manifold.max() > t_set + 0.4 and chamber.max() > t_set + 0.5


def test_a_physical_fault_set_at_run_time_acts_at_once_and_is_in_the_log(tmp_path):
    """
    A physical fault set at run time acts at once and is in the log.

    fault.amplifier=off through the parameter service, pumping at 600 Hz: the drive (the
    trace's V, ground truth) is gone within the ticks the ROS side lags by; no tick is
    dropped but where the host starved the plant; the recorder's log holds the
    /parameter_events entry; the diagnostics list it.
    """
    out = tmp_path / 'run.mcap'
    probe = Probe('faults_probe')
    try:
        # The diagnostics only (RATE_HZ): a recorder behind by a second would date the
        # change, at the next shaft sample it received, a second late.
        probe.record('/diagnostics', DiagnosticArray)
        with running(os.path.join(BIN, 'recorder_node'), '-p', f'output:={out}',
                     log_path=tmp_path / 'recorder.log') as rec:
            with running(NODE, '--params-file', CONFIG, '-p', f'publish_rate:={RATE_HZ}',
                         '-p', 'drive.frequency:=600.0',
                         '-p', 'drive.amplitude:=1.0', log_path=tmp_path / 'node.log'):
                probe.wait_for_recorder(tmp_path / 'recorder.log')
                probe.spin(0.3)
                refused = _set(probe, 'fault.amplifier', 'loud')
                assert not refused.successful and "fault.amplifier = 'loud'" in refused.reason
                # As a user without the ros2 CLI sets it (a service call, like ros2 param set).
                done = subprocess.run([os.path.join(BIN, 'hybrid-actuator-command'), '--fault',
                                       'amplifier=off'], capture_output=True, text=True,
                                      env=ros_env(), timeout=60)
                assert done.returncode == 0 and 'fault.amplifier <- off' in done.stdout, done
                probe.wait_for(lambda: (_faults(probe) or (0, ''))[1] == 'fault.amplifier=off',
                               10.0, 'the fault in diagnostics')
                probe.spin(0.5)
                windows = [{kv.key: kv.value for kv in m.status[0].values}
                           for _, m in probe.received['/diagnostics']]
            probe.spin(0.5)
        assert rec.returncode == 0
    finally:
        probe.close()
    assert_drops_only_where_starved([v for v in windows if 'dropped_ticks' in v])
    log = load_log(str(out))
    rows = log.topic('trace')
    values = rows['data'].reshape(-1, len(TRACE_SIGNALS))
    t, V = values[:, TRACE_SIGNALS.index('t')], values[:, TRACE_SIGNALS.index('V')]
    driven = t[V > 1e-6]
    # When the change took effect: the faults topic stamps the tick that took it (its
    # end, as every stamp), so the drive stops at t_set - TICK_S. The stack voltage then
    # falls with the input lag (10 us) from its last value, below 1 uV within 0.25 ms.
    (t_set, name, value), = fault_timeline(log)
    assert (name, value) == ('fault.amplifier', 'off')
    assert driven.min() < t_set - 0.2  # it pumped before
    assert t_set - TICK_S <= driven.max() < t_set - TICK_S + 0.25e-3, \
        (tmp_path / 'node.log').read_text()
    events = [m for topic, _, _, m in read_messages(str(out), ['/parameter_events'])
              if any(p.name == 'fault.amplifier' for p in m.changed_parameters)]
    assert [p.value.string_value for p in events[0].changed_parameters] == ['off']
    # The report's fault timeline and markers; a fault alone opens no command segment.
    summary = summarize(log)
    assert [(f['parameter'], f['value']) for f in summary['faults']] == \
        [('fault.amplifier', 'off')]
    assert [g['label'] for g in summary['segments']] == ['start']
    assert 'fault.amplifier=off' in [label for _, label in markers(
        segments(log), summary['duration_s'], fault_timeline(log))]
    assert 'fault.amplifier = off' in format_summary(summary)


def test_a_faulted_run_replays_to_the_tick_from_its_faults_topic(tmp_path):
    """
    ``faults`` stamps each fault state with the tick that took it: the replay is exact.

    pmn_pt pumps 3 kg at 600 Hz, half drive: 28 mm/s, 2 s to the far stop, so the shaft
    is still moving when the faults come. A leaky discharge reed (physical: oil runs back
    through the leak, the shaft slows), the chamber transducer 'garbage' (a uniform draw
    per tick from the sensors' seeded generator, so the replay draws the same numbers only
    if it takes the fault at the same tick), the amplifier 'limited' (the drive clipped at
    half), then each back to 'ok'. In the node's own log, every message. The replay with
    the logged faults gives back the shaft to 1e-9 m and the chamber readings to 1e-3 Pa;
    without them (the sound plant, as replays did before) the shaft is over 10 um off.
    """
    from hybrid_actuator_sim.replay import (deviations, fault_events, logged_run, replay,
                                            timeline)
    out = tmp_path / 'run.mcap'
    probe = Probe('fault_replay_probe')
    changes = [('fault.discharge_reed', 'leaky'), ('fault.sensor.chamber_pressure', 'garbage'),
               ('fault.amplifier', 'limited'), ('fault.discharge_reed', 'ok'),
               ('fault.sensor.chamber_pressure', 'ok'), ('fault.amplifier', 'ok')]
    try:
        probe.record('joint_states', JointState)
        with running(NODE, '--params-file', CONFIG, '-p', f'publish_rate:={RATE_HZ}',
                     '-p', 'drive.amplitude:=0.5', '-p', 'load.mass:=3.0',
                     '-p', f'log.output:={out}', log_path=tmp_path / 'node.log'):
            # Pumping from when the probe is matched (discovery can take seconds).
            probe.wait_for_subscribers('drive/frequency', Float64, timeout=30.0)
            probe.publish('drive/frequency', Float64(data=600.0))
            probe.wait_for(lambda: any(m.velocity[0] > 0.0 for _, m in
                                       probe.received['joint_states']), 30.0, 'the pumping')
            for name, value in changes:
                result = _set(probe, name, value)
                assert result.successful, result.reason
                probe.spin(0.25)
    finally:
        probe.close()
    log = load_log(str(out))
    run = logged_run(log)
    events, faults = timeline(log, run.tick_s), fault_events(log, run.tick_s)
    assert min(faults) == 1 and len(faults) == 1 + len(changes)  # the start, each change
    states = [faults[k] for k in sorted(faults)]
    assert states[1].plant.discharge_reed == 'leaky'
    assert states[2].sensors['fault.sensor.chamber_pressure'] == 'garbage'
    assert states[3].plant.amplifier == 'limited' and not states[-1].plant.active()
    last = int(round(log.topic('joint_states').stamp[-1] / run.tick_s))
    from hybrid_actuator_sim.replay.write import ReplayLog
    sink = ReplayLog(str(tmp_path / 'replay.mcap'))
    exact = deviations(log, replay(run, events, last, sink=sink, faults=faults), run.tick_s)
    sink.close()
    # --out's log holds the same fault states at the same ticks.
    assert fault_events(load_log(str(tmp_path / 'replay.mcap')), run.tick_s) == faults
    assert exact['shaft_position'][0] <= 1e-9, exact
    assert exact['chamber_pressure'][0] <= 1e-3, exact
    sound = deviations(log, replay(run, events, last), run.tick_s)
    assert sound['shaft_position'][0] > 1e-5, sound
    text = (tmp_path / 'node.log').read_text()
    assert 'sensor faults now: fault.sensor.chamber_pressure=garbage' in text
    report = format_summary(summarize(log))  # the timeline at the ticks, from the topic
    assert 'faults (from the faults topic, at the tick that took each):' in report
    t_leaky = (sorted(faults)[1]) * run.tick_s
    assert f'{t_leaky:8.3f} fault.discharge_reed = leaky' in report
