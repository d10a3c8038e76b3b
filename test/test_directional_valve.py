"""The directional valve of MODEL.md §7.2: absent by default, powered retraction, smooth switch."""

import numpy as np
import pytest

from hybrid_actuator_sim.integrators import RunSpec, make_integrator
from hybrid_actuator_sim.model import Commands, derive, initial_state, input_gains, load_preset
from hybrid_actuator_sim.simulator import ActuatorSimulator

PRESET = 'pmn_pt_bidirectional'


def _run(method, step_s, lumps, frequency_hz, switch_at_s, duration_s, x0=0.03):
    """Drive from x0 at full amplitude, switch to retract at ``switch_at_s``; return run."""
    run = RunSpec.of(load_preset(PRESET), method, step_s, lumps)
    d = run.derived
    y0 = initial_state(d)
    y0[d.layout.x_L] = x0
    integ = run.integrator(Commands.make(frequency_hz, 1.0), y0=y0[None, :])
    every = max(1, int(round(1e-5 / step_s)))
    t1, y1 = integ.advance(switch_at_s, record_every=every)
    integ.set_commands(Commands.make(frequency_hz, 1.0, direction=-1.0))
    t2, y2 = integ.advance(duration_s - switch_at_s, record_every=every)
    assert integ.status == 'running', integ.message
    return d, np.concatenate([t1, t2]), np.concatenate([y1, y2])[:, 0, :]


def _slope(t, x, t0, t1):
    keep = (t > t0) & (t < t1)
    return np.polyfit(t[keep], x[keep], 1)[0]


def test_without_a_valve_the_layout_is_the_reference_and_retract_is_refused():
    d = derive(load_preset('pmn_pt'))
    assert d.layout.n_states == 42 and not d.layout.has_directional_valve
    with pytest.raises(ValueError, match=r'direction = -1.0: allowed only \+1: the parameter '
                                         'set has no directional valve'):
        make_integrator(d.params, 'rk4', Commands.make(500.0, direction=-1.0), 1e-6)
    with pytest.raises(ValueError, match=r'direction = 0.5: allowed \+1 \(extend\) or -1'):
        Commands.make(500.0, direction=0.5)
    sim = ActuatorSimulator(load_preset('pmn_pt'))
    with pytest.raises(ValueError, match='valve/direction = -1: allowed only \\+1: the '
                                         'parameter set has no directional valve'):
        sim.set_direction(-1)
    sim = ActuatorSimulator(load_preset(PRESET))
    with pytest.raises(ValueError, match=r'valve/direction = 0: allowed \+1'):
        sim.set_direction(0)
    assert sim.has_directional_valve
    assert derive(load_preset(PRESET)).layout.n_states == 44  # P_vp, P_vb appended


def test_reversed_direction_retracts_the_shaft_under_drive():
    d, t, y = _run('staggered', 1e-5, 'realtime', 500.0, 0.1, 0.2)
    x = y[:, d.layout.x_L]
    v_extend = _slope(t, x, 0.03, 0.1)
    v_retract = _slope(t, x, 0.13, 0.2)
    assert v_extend > 0.1  # m/s: the valve's 4 mm paths hardly throttle extension
    # Powered retraction: no load, no return valve, only the pump through P->B.
    assert v_retract < -0.3 * v_extend
    assert x[-1] < x[int(np.searchsorted(t, 0.1))] - 5e-3


def test_valve_extends_nearly_like_the_reference_topology():
    # The valve adds two 4 mm orifices and two 4 cc ports: extension loses a few percent.
    v = {}
    for name in ('pmn_pt', PRESET):
        integ = make_integrator(load_preset(name), 'staggered', Commands.make(500.0, 1.0), 1e-5)
        d = integ.d
        t, y = integ.advance(0.06, record_every=10)
        v[name] = _slope(t, y[:, 0, d.layout.x_L], 0.02, 0.06)
    assert v[PRESET] == pytest.approx(v['pmn_pt'], rel=0.05)
    assert v[PRESET] < v['pmn_pt']


@pytest.mark.parametrize('frequency_hz, x0', [(300.0, 0.03), (1000.0, 0.03), (600.0, 0.06)])
def test_switch_mid_stroke_stays_below_the_blocked_pressure(frequency_hz, x0):
    d, t, y = _run('staggered', 1e-5, 'realtime', frequency_hz, 0.05, 0.1, x0=x0)
    lay = d.layout
    assert np.all(np.isfinite(y))
    p = d.params
    g_ac, _ = input_gains(p, frequency_hz)
    blocked = d.K_a * p.free_strain * p.active_length * g_ac / d.A_ch  # the stack's limit
    window = (t > 0.045) & (t < 0.08)  # the 5 ms switch-over and what follows
    columns = [lay.P_h, lay.P_vp, lay.P_vb] + list(range(lay.P['return'].start,
                                                         lay.P['return'].stop))
    assert y[np.ix_(window, columns)].max() < blocked
    # The spool crosses over linearly: fully retracting T_sw after the command.
    assert _slope(t, y[:, lay.x_L], 0.06, 0.1) < 0


def test_simulator_reports_the_spool_crossing_over_linearly():
    sim = ActuatorSimulator(load_preset(PRESET), tick_s=1e-3)
    sim.set_frequency(500.0)
    sim.set_amplitude(1.0)
    for _ in range(20):
        sim.tick()
    sim.set_direction(-1)
    T = sim.params.directional_valve_switch_time
    positions = []
    for _ in range(int(round(T / 1e-3)) + 2):
        sim.tick()
        positions.append(sim.outputs().directional_valve)
    # 2 / T_sw per second: -1 after T_sw, and each 1 ms tick moves it 2e-3 / T_sw.
    assert positions[0] == pytest.approx(1.0 - 2.0 * 1e-3 / T)
    assert positions[-1] == -1.0
    assert sim.outputs().directional_valve_rate == 0.0


@pytest.mark.slow
def test_retraction_agrees_with_the_reference_rk4():
    v = {}
    # RK4 at 2 us: -0.1155 m/s, within 0.2 % of its 1 us value (-0.1157), in half the time.
    # The slope over 15 ms, from 15 ms after the switch, is within 0.1 % of the one over
    # 0.02-0.05 s (-0.11558 against -0.11547 by RK4, -0.11439 against -0.11428 by the
    # real-time method): the retraction is steady, in 30 % less RK4.
    for method, step_s, lumps in (('staggered', 1e-5, 'realtime'), ('rk4', 2e-6, 'preset')):
        d, t, y = _run(method, step_s, lumps, 500.0, 0.005, 0.035, x0=0.04)
        v[method] = _slope(t, y[:, d.layout.x_L], 0.02, 0.035)
    assert v['rk4'] < -0.05
    assert v['staggered'] == pytest.approx(v['rk4'], rel=0.03)
