"""The return valve of MODEL.md §7.1: off by default, and the orifice law when open."""

import numpy as np
import pytest

from hybrid_actuator_sim.integrators import RunSpec
from hybrid_actuator_sim.model import Commands, initial_state, load_preset
from hybrid_actuator_sim.simulator import ActuatorSimulator


def _retract(method, step_s, lumps):
    """Hold 5 kg on a half-extended shaft, drive off, open the valve; return the run."""
    run = RunSpec.of(load_preset('pmn_pt'), method, step_s, lumps)
    d = run.derived
    y0 = initial_state(d)
    y0[d.layout.x_L] = 0.03  # m
    integ = run.integrator(Commands.make(0.0, 0.0, 5.0, return_valve=1.0), y0=y0[None, :])
    t, y = integ.advance(0.06, record_every=1)
    assert integ.status == 'running', integ.message
    return d, t, y[:, 0, :]


@pytest.mark.parametrize('method, step_s, lumps', [
    ('staggered', 1e-5, 'realtime'),
    ('rk4',       5e-6, 'preset'),  # stable with the reeds shut: -0.1098 m/s, as staggered
])
def test_open_valve_retracts_a_hung_load_at_the_orifice_rate(method, step_s, lumps):
    d, t, y = _retract(method, step_s, lumps)
    lay = d.layout
    late = t > 0.03  # the valve (tau_v 5 ms) is open and the motion steady
    v = np.polyfit(t[late], y[late, lay.x_L], 1)[0]
    dP = y[late, lay.P_h] - y[late, lay.P_acc]
    assert v < -1e-3  # it retracts
    # The orifice law for the measured pressure difference, valve fully open:
    # Q = C_d A sqrt(2/rho0) dP / (dP^2 + p_cr^2)^(1/4); the shaft follows Q / A_o.
    p = d.params
    area = np.pi * p.return_valve_diameter ** 2 / 4
    Q = p.return_valve_cd * area * np.sqrt(2 / p.oil_density) * dP \
        / (dP ** 2 + p.return_valve_transition_pressure ** 2) ** 0.25
    assert -v == pytest.approx(Q.mean() / d.A_o, rel=0.03)
    # The pressure that pushes the oil out is the load's: m g - friction, over A_o.
    assert dP.mean() == pytest.approx((5.0 * 9.81 - p.dynamic_friction) / d.A_o, rel=0.05)


def test_closed_valve_holds_the_load():
    run = RunSpec.of(load_preset('pmn_pt'), 'staggered', 1e-5)
    d = run.derived
    y0 = initial_state(d)
    y0[d.layout.x_L] = 0.03
    integ = run.integrator(Commands.make(0.0, 0.0, 5.0), y0=y0[None])
    t, y = integ.advance(0.06, record_every=1)
    assert abs(y[-1, 0, d.layout.x_L] - 0.03) < 1e-4  # only the oil's compliance


def test_valve_commands_are_validated():
    with pytest.raises(ValueError, match=r'return_valve = 1.5: allowed range \[0, 1\]'):
        Commands.make(100.0, return_valve=1.5)
    sim = ActuatorSimulator(load_preset('pmn_pt', return_valve_diameter=0.0))
    with pytest.raises(ValueError, match='valve/return.*no return valve'):
        sim.set_return_valve(0.5)
    sim = ActuatorSimulator(load_preset('pmn_pt'))
    with pytest.raises(ValueError, match=r'valve/return = -0.1: allowed range \[0, 1\]'):
        sim.set_return_valve(-0.1)
