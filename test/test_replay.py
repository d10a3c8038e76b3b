"""
Self-describing logs and replay: the record, the attachment, the replay, calibration.

A module fixture records the real nodes on simulation time with several command changes,
a load change and a ``~/reset``. The replay of that log must give back its joint_states to
1e-9 m (INTERFACE.md: the determinism promise).
"""

import dataclasses
import os
import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from rcl_interfaces.srv import ListParameters  # noqa: E402
from rclpy.qos import QoSProfile, ReliabilityPolicy  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from hybrid_actuator_sim.cli import replay as replay_cli  # noqa: E402
from hybrid_actuator_sim.cli import report as report_cli  # noqa: E402
from hybrid_actuator_sim.logs.columns import load_log  # noqa: E402
from hybrid_actuator_sim.logs.record import run_record  # noqa: E402
from hybrid_actuator_sim.model import load_preset  # noqa: E402
from hybrid_actuator_sim.replay import deviations, logged_run, replay, timeline  # noqa: E402
from hybrid_actuator_sim.sensors import SensorConfig  # noqa: E402

from ros_helpers import BIN, REPO, Probe, running, stamp_s  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.wall_clock]
LATEST = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
#: (simulation seconds after the sequence starts, action, argument). On simulation time,
#: not wall time: a sim clock runs as fast as the host lets it, which was 0.37 of real
#: time on a loaded host.
SEQUENCE = [(0.2, 'drive/amplitude', 1.0), (0.25, 'drive/frequency', 500.0),
            (0.7, 'load/force', 10.0), (1.1, 'reset', None), (1.3, 'drive/frequency', 700.0),
            (1.6, 'load/force', 0.0)]


@pytest.fixture(scope='module')
def recorded(tmp_path_factory):
    """Record the sequence on sim time; return (log path, the node's parameter names)."""
    tmp = tmp_path_factory.mktemp('replay')
    out = tmp / 'run.mcap'
    probe = Probe('replay_test_probe')
    # The latest sample only: the sim clock can run faster than the probe takes 1 kHz.
    probe.record('joint_states', JointState, qos=LATEST)
    # Each change is awaited in effect before the next: on a fast host the sim clock runs
    # several times real time, and two changes 50 ms of sim time apart were otherwise
    # published within one of the probe's 20 ms polls and applied at the same tick.
    probe.record('commands', JointState)

    def sim_now():
        received = probe.received['joint_states']
        return stamp_s(received[-1][1]) if received else 0.0

    try:
        with running(os.path.join(BIN, 'recorder_node'), '-p', f'output:={out}',
                     log_path=tmp / 'recorder.log') as rec:
            probe.wait_for(lambda: 'recording' in (tmp / 'recorder.log').read_text(), 20.0,
                           'the recorder')
            with running(os.path.join(BIN, 'actuator_node'), '--params-file',
                         os.path.join(REPO, 'config', 'actuator.yaml'), '-p',
                         'clock_mode:=sim', '-p', 'physics.bulk_modulus:=3.2e8',
                         # A noisy chamber transducer: the replay must draw as the node drew.
                         '-p', 'noise.chamber_pressure.type:=gaussian', '-p',
                         'noise.chamber_pressure.stddev:=2000.0', '-p', 'noise.seed:=11',
                         log_path=tmp / 'node.log'):
                probe.wait_for_subscribers('drive/frequency', Float64, count=2, timeout=30.0)
                probe.wait_for_subscribers('load/force', Float64, count=2, timeout=30.0)
                probe.wait_for_recorder(tmp / 'recorder.log')
                names = probe.call(ListParameters, '/hybrid_actuator/list_parameters',
                                   ListParameters.Request(depth=0)).result.names
                probe.wait_for(lambda: 'record: ' in (tmp / 'recorder.log').read_text(), 20.0,
                               'the recorder to read the parameters')
                start = sim_now()
                for delay, what, value in [*SEQUENCE, (2.2, None, None)]:
                    probe.wait_for(lambda: sim_now() >= start + delay, 60.0,
                                   f'simulation time {start + delay:.2f} s')
                    applied = len(probe.received['commands'])
                    if what == 'reset':
                        assert probe.call(Trigger, '/hybrid_actuator/reset',
                                          Trigger.Request()).success
                    elif what is not None:
                        probe.publish(what, Float64(data=value))
                    if what is not None:
                        probe.wait_for(lambda: len(probe.received['commands']) > applied,
                                       30.0, f'{what} in effect')
            time.sleep(0.5)
        assert rec.returncode == 0
    finally:
        probe.close()
    return str(out), set(names)


def test_the_log_records_every_parameter_and_a_loadable_preset(recorded, tmp_path, capsys):
    path, names = recorded
    log = load_log(path)
    record = run_record(log)
    assert set(record['parameters']) == names  # every parameter of the node
    assert record['node'] == '/hybrid_actuator' and record['preset'] == 'pmn_pt'
    assert record['integrator'] == 'staggered' and float(record['step_s']) == 1e-5
    assert record['clock_mode'] == 'sim' and float(record['publish_rate']) == 1000.0
    attached = tmp_path / 'preset.yaml'
    attached.write_bytes(log.attachment('preset.yaml'))
    params = load_preset(str(attached))
    assert params.bulk_modulus == 3.2e8  # the override, resolved into the set
    physics = {k[8:]: v for k, v in record['parameters'].items() if k.startswith('physics.')}
    assert params.as_dict() == {k: tuple(v) if isinstance(v, list) else v
                                for k, v in physics.items()}
    assert report_cli.main([path]) == 0
    out = capsys.readouterr().out
    assert 'made by /hybrid_actuator: preset pmn_pt, staggered at 1e-05 s' in out


def test_the_replay_gives_back_the_logged_joint_states(recorded, tmp_path, capsys):
    """Same parameters, same ticks, same commands and reset: the same states, to 1e-9 m."""
    path, _ = recorded
    log = load_log(path)
    cmd = log.topic('commands')
    assert cmd['position'][:, cmd.names().index('resets')].max() == 1  # the reset is logged
    assert len(cmd) >= 6  # every command change, each at its tick
    out = str(tmp_path / 'replay.mcap')
    assert replay_cli.main([path, '--out', out, '--plot', str(tmp_path / 'c.png'),
                            '--csv', str(tmp_path / 'c.csv')]) == 0
    rows = {line.split()[0]: line.split() for line in capsys.readouterr().out.splitlines()}
    assert float(rows['shaft_position'][1]) <= 1e-9  # m
    assert int(rows['shaft_position'][-1]) > 1000  # compared over the logged ticks
    assert float(rows['chamber_pressure'][1]) <= 1e-3  # Pa, its noise drawn as the node drew
    # Without the log's sensor model the same plant is 2 kPa (the noise) off.
    run = logged_run(log)
    assert run.sensors.noise['chamber_pressure'].stddev == 2000.0 and run.sensors.seed == 11
    quiet = replay(dataclasses.replace(run, sensors=SensorConfig()), timeline(log, run.tick_s),
                   int(round(log.topic('joint_states').stamp[-1] / run.tick_s)))
    assert 500.0 < deviations(log, quiet, run.tick_s)['chamber_pressure'][1] < 5000.0
    # Its --out log is a log of the same run: the replay's states, written as the node's.
    again = load_log(out)
    assert np.array_equal(again.topic('joint_states')['position'][-500:],
                          log.topic('joint_states')['position'][-500:])
    assert (tmp_path / 'c.png').read_bytes()[:4] == b'\x89PNG'


def test_a_what_if_moves_the_chamber_pressure_the_right_way(recorded):
    """
    Half the bulk modulus, half the chamber's stiffness: a lower peak chamber pressure.

    The chamber is the pump's hydraulic spring, P = beta dV / V (MODEL.md §3.4): the same
    piston stroke against oil half as stiff raises half the pressure before the discharge
    reed opens, so the peak falls (not to half: the reed opens at a lower pressure too).
    """
    path, _ = recorded
    log = load_log(path)
    run = logged_run(log, overrides={'bulk_modulus': 1.6e8})
    assert run.params.bulk_modulus == 1.6e8
    events = timeline(log, run.tick_s)
    last = int(round(log.topic('joint_states').stamp[-1] / run.tick_s))
    soft = replay(run, events, last)
    logged = log.topic('pressure/chamber')['fluid_pressure'].max()
    assert soft.signals['chamber_pressure'].max() < 0.95 * logged
    dev = deviations(log, soft, run.tick_s)
    assert dev['chamber_pressure'][0] > 1e4  # Pa: a what-if is no replay


def test_without_the_node_the_recorder_records_and_says_why(tmp_path):
    out = tmp_path / 'alone.mcap'
    with running(os.path.join(BIN, 'recorder_node'), '-p', f'output:={out}', '-p',
                 'wait_for_node:=1.0', log_path=tmp_path / 'rec.log') as rec:
        end = time.monotonic() + 20
        while 'not found within' not in (tmp_path / 'rec.log').read_text():
            assert time.monotonic() < end, (tmp_path / 'rec.log').read_text()
            time.sleep(0.1)
    assert rec.returncode == 0
    text = (tmp_path / 'rec.log').read_text()
    assert 'node /hybrid_actuator not found within wait_for_node = 1 s: the log has no ' \
           'hybrid_actuator_sim record' in text
    log = load_log(str(out))
    assert log.complete and run_record(log) is None
    with pytest.raises(ValueError, match='no hybrid_actuator_sim record'):
        logged_run(log)
