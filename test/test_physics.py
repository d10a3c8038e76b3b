"""Physics limits with independent expectations (no fitted numbers)."""

import re

import numpy as np
import pytest

from hybrid_actuator_sim.analysis import run_sweep
from hybrid_actuator_sim.integrators import make_integrator
from hybrid_actuator_sim.model import Commands, derive, initial_state, input_gains, load_preset
from hybrid_actuator_sim.model.derived import G
from hybrid_actuator_sim.model.dynamics import held_commands, rhs
from hybrid_actuator_sim.simulator import ActuatorSimulator

from conftest import ONE_LUMP, leak_flow, simulate, sink


def test_low_frequency_flow_approaches_the_ideal_displacement_flow():
    # Stiff fluid: compressibility costs nothing. Friction stays on: without it the shaft
    # coasts after each stroke and draws oil on through both open reeds (+14 % at 50 Hz).
    p = load_preset('pmn_pt', bulk_modulus=2 * 344.75e6, **ONE_LUMP)
    f = 50.0
    d, t, y = simulate(p, 'rk4', 2 / f, 4e-6, frequency_hz=f)
    g_ac, _ = input_gains(p, f)
    # Stroke of the piston under the preload spring: x_free K_a / (K_a + K_s).
    stroke = p.free_strain * p.active_length * g_ac * d.K_a / (d.K_a + d.K_s)
    ideal_velocity = d.A_ch * stroke * f / d.A_o
    velocity = (y[-1, d.layout.x_L] - y[0, d.layout.x_L]) / t[-1]  # whole cycles
    assert velocity == pytest.approx(ideal_velocity, rel=0.05)


def test_held_shaft_pressure_saturates_below_the_stack_blocked_pressure():
    # The reference RK4 cannot show this: its explicit K_v/r loss flips the sign of the
    # closing reed's flow and pumps energy into the blocked line (P_h 5-16 MPa rising
    # with the step). The staggered method's implicit loss update has no such leak.
    p = load_preset('pmn_pt')
    f = 600.0
    d, t, y = simulate(p, 'staggered', 60 / f, 2e-6, frequency_hz=f, external_force_n=1e4)
    lay = d.layout
    g_ac, _ = input_gains(p, f)
    blocked = d.K_a * p.free_strain * p.active_length * g_ac / d.A_ch
    P_h = y[:, lay.P_h]
    assert np.ptp(y[:, lay.x_L]) == 0.0  # held at its retracted stop
    sixth = len(P_h) // 6
    windows = [P_h[k * sixth:(k + 1) * sixth].max() for k in range(6)]
    assert max(windows) < blocked
    assert windows[0] > 0.5 * blocked  # it did climb
    assert abs(windows[-1] - windows[-2]) < 0.02 * windows[-1]  # and saturated


def test_mass_pumped_out_balances_what_reached_cylinder_and_accumulator(pmn):
    d, t, y = simulate(pmn, 'rk4', 5 / 600, 1e-6, frequency_hz=600.0)
    lay = d.layout
    rho = d.rho0 * np.exp((y[:, lay.P_lines] - d.P_b) / d.beta)
    volume = d.lump_area * d.lump_length
    ret = slice(d.segment_first[3], None)
    volume_ret = d.A_o * (d.L_o - y[:, [lay.x_L]]) / d.n_return
    rho_h = d.rho0 * np.exp((y[:, lay.P_h] - d.P_b) / d.beta)
    discharge_side = (rho[:, :ret.start] * volume[:ret.start]).sum(1) \
        + rho_h * d.A_o * y[:, lay.x_L]
    return_side = (rho[:, ret] * volume_ret).sum(1) \
        + d.rho0 * y[:, lay.P_acc] * d.A_acc ** 2 / d.K_acc
    pumped_out = np.trapezoid(y[:, lay.m_out], t)
    drawn_in = np.trapezoid(y[:, lay.m_in], t)
    assert pumped_out > 1e-4  # kg: the run did pump
    assert discharge_side[-1] - discharge_side[0] == pytest.approx(pumped_out, rel=1e-3)
    assert return_side[0] - return_side[-1] == pytest.approx(drawn_in, rel=1e-3)
    rho_ch = d.rho0 * np.exp((y[:, lay.P_ch] - d.P_b) / d.beta)
    chamber = rho_ch * d.A_ch * (d.L_ch - y[:, lay.x_p])
    assert chamber[-1] - chamber[0] == pytest.approx(drawn_in - pumped_out, rel=5e-3)


@pytest.mark.parametrize('pull_fraction, moves', [(0.9, False), (1.5, True)])
def test_shaft_moves_only_above_the_static_friction_force(pull_fraction, moves):
    p = load_preset('pmn_pt', **ONE_LUMP)
    # A pull (negative F_ext) on the shaft with the drive off.
    d, t, y = simulate(p, 'rk4', 5e-3, 2e-6, amplitude=0.0,
                       external_force_n=-pull_fraction * p.static_friction)
    travel = y[-1, d.layout.x_L] - y[0, d.layout.x_L]
    if moves:
        assert travel > 1e-7
    else:
        assert travel == 0.0


def test_velocity_falls_monotonically_with_load():
    p = load_preset('pmn_pt', **ONE_LUMP)
    rows = run_sweep(p, [600.0], [0.0, 1.0, 2.0, 4.0], cycles=6, method='rk4', step_s=2e-6)
    v = [r['mean_velocity_m_s'] for r in rows]
    assert v[0] > 0.1
    assert all(a > b for a, b in zip(v, v[1:]))


@pytest.mark.parametrize('method, step_s', [('rk4', 2e-6), ('staggered', None)])
@pytest.mark.parametrize('mu, moves', [(0.8, False), (0.6, True)])
def test_a_pressed_seal_holds_its_share_of_the_hydraulic_force(method, step_s, mu, moves):
    """
    With ``seal_friction_coefficient`` mu, the seal holds F_s + mu |F_p| at rest.

    Drive off, no load, the discharge side (port, tube, exit lumps and P_h) raised by dP
    at rest, so the force across the piston is F_p = dP A_o = 50 N. The seal then holds
    F_s + mu F_p: with F_s = 13.36 N, mu 0.8 holds 53.4 N > 50 N and the shaft stays put;
    mu 0.6 holds 43.4 N < 50 N and it moves.
    """
    p = load_preset('pmn_pt', **ONE_LUMP, seal_friction_coefficient=mu)
    d = derive(p)
    lay = d.layout
    y0 = initial_state(d)
    dP = 50.0 / d.A_o
    for seg in ('port', 'tube', 'exit'):
        y0[lay.P[seg]] += dP
    y0[lay.P_h] += dP
    integ = make_integrator(p, method, Commands.make(600.0, 0.0), step_s, lumps='preset', y0=y0)
    t, y = integ.advance(2e-3, record_every=1)
    assert integ.status == 'running', integ.message
    travel = y[-1, 0, lay.x_L] - y0[lay.x_L]
    if moves:
        assert travel > 1e-6
    else:
        assert abs(travel) < 1e-9


@pytest.mark.parametrize('method, step_s', [('rk4', 2e-6), ('staggered', None)])
@pytest.mark.parametrize('stick_model', ['original', 'hold'])
def test_a_stuck_shaft_creeps_in_the_original_and_stays_put_when_held(method, step_s,
                                                                      stick_model):
    """
    MODEL.md §3.5's band: with |v_L| < v_min and |F| <= F_s the acceleration is zero.

    Drive off, every volume at the rest pressure (F = 0), the shaft at mid-stroke moving at
    v0 = v_min / 2. The original keeps v0: the friction cancels F, and F stays far inside
    +-F_s (the pump's reeds, which need no preload, pass the oil the driving side draws at a
    few hundred Pa: F_p about 0.04 N against F_s = 13.4 N). So it creeps on, x = v0 t, as
    it does with the drive switched off after pumping. With ``stick_model: hold`` the
    stuck shaft is at rest after its first step: it moves at most v0 h.
    """
    p = load_preset('pmn_pt', **ONE_LUMP, stick_model=stick_model)
    d = derive(p)
    lay = d.layout
    y0 = initial_state(d)
    v0, duration = 0.5 * d.v_min, 0.005
    y0[lay.x_L] = d.x_L0 + 0.5 * d.stroke
    y0[lay.v_L] = v0
    integ = make_integrator(p, method, Commands.make(600.0, 0.0), step_s, lumps='preset', y0=y0)
    t, y = integ.advance(duration, record_every=1)
    assert integ.status == 'running', integ.message
    travel = y[-1, 0, lay.x_L] - y0[lay.x_L]
    if stick_model == 'original':
        assert travel == pytest.approx(v0 * t[-1], rel=1e-3)
    else:
        assert 0.0 <= travel <= v0 * integ.h * (1 + 1e-9)
        assert y[-1, 0, lay.v_L] == 0.0


def test_with_the_drive_switched_off_a_held_shaft_stays_where_it_stopped():
    """
    The node's configs run ``stick_model: hold``: pump, switch off, and the shaft stays.

    600 Hz full drive for 0.15 s (the shaft mid-stroke, moving at about 20 mm/s), then the
    drive off with the return valve shut, through the simulator the node runs. Friction
    (F_d = 4.5 N on 0.07 kg) stops the shaft within milliseconds, and F_s holds it: over
    the next 10 s it must not move at all. The original reading of the band (previous
    test) creeps here at 0.8 mm/s all the way to the far stop.
    """
    sim = ActuatorSimulator(load_preset('pmn_pt', stick_model='hold'))
    sim.set_frequency(600.0)
    sim.set_amplitude(1.0)
    for _ in range(150):
        sim.tick()
    moving = sim.outputs().shaft_velocity
    sim.set_amplitude(0.0)
    sim.set_frequency(0.0)
    for _ in range(100):
        sim.tick()
    stopped = sim.outputs().shaft_position
    for _ in range(10000):
        sim.tick()
    assert abs(moving) > 5 * sim.derived.v_min
    assert sim.outputs().shaft_position == stopped
    assert sim.outputs().shaft_velocity == 0.0


def test_a_device_drives_a_polynomial_input_only_where_it_was_measured():
    """
    pmn_pt's stack voltage G(f) is a quartic fitted to tests run at 100 Hz - 1 kHz.

    Its leading term 7.831e-13 f^4 (MODEL.md §4) is 0.78 at 1 kHz and 30.6 at 2.5 kHz: past
    the tests the fit runs away. At 2.5 kHz it asks for 16 times the rated drive, and the
    pump diverges within 20 ms (a chamber runs out of oil). So a device refuses the drive
    there, naming the input, the range and the parameter that sets it; a set measured
    further may raise it. A second-order input (Terfenol-D's amplifier and coil) falls
    off as a low-pass does, and takes any frequency its step resolves.
    """
    f_top = 1000.0
    assert input_gains(load_preset('pmn_pt'), f_top)[0] == pytest.approx(1.1319, abs=1e-4)
    assert input_gains(load_preset('pmn_pt'), 2500.0)[0] > 16.0
    sim = ActuatorSimulator(load_preset('pmn_pt'))
    with pytest.raises(ValueError, match=re.escape(
            'drive/frequency = 2500.0 Hz: allowed range [0, 1000] (the input model G(f) was '
            'measured up to 1000 Hz: physics.input_polynomial_max_frequency)')):
        sim.set_frequency(2500.0)
    assert sim.command_values()['frequency_hz'] == 0.0  # nothing changed
    sim.set_frequency(f_top)
    sim.set_amplitude(1.0)
    for _ in range(300):
        sim.tick()
    assert sim.healthy  # the top of the range runs (benchmarks/soak.py: for minutes)
    # Where the limit is raised, the fit's drive is what breaks the plant.
    wild = ActuatorSimulator(load_preset('pmn_pt', input_polynomial_max_frequency=3000.0))
    wild.set_frequency(2500.0)
    wild.set_amplitude(1.0)
    for _ in range(20):
        wild.tick()
    assert not wild.healthy
    assert wild.t == pytest.approx(0.020, abs=1e-12)  # halted, its time goes on: 20 ticks
    terfenol = ActuatorSimulator(load_preset('terfenol_51mm_hardware'))
    assert terfenol.max_frequency_hz == 8000.0  # its 6.25 us step's, 20 steps a cycle
    terfenol.set_frequency(5000.0)
    terfenol.set_amplitude(1.0)
    for _ in range(100):
        terfenol.tick()
    assert terfenol.healthy


def test_a_hung_load_sinks_through_the_piston_bypass_at_the_orifice_rate():
    """
    ``piston_bypass_diameter``: the leakage past the output piston, as an orifice.

    Drive off, 5 kg hung on the shaft mid-stroke, the return valve shut. The pump's
    discharge reed is shut against the loaded driving side, so the bypass is its one way
    out: the shaft sinks, and in steady sinking its forces balance, the dynamic friction
    F_d helping to hold the load: dP = P_h - P_l1 = (m g - F_d)/A_o. The driving side's
    oil leaves through the bypass at the §7.1 orifice law with a leak's transition,
    Q = C_d A sqrt(2/rho0) dP / (dP^2 + p_cr^2)^(1/4), into the driven side the piston
    vacates, so the shaft sinks at -Q/A_o. Without the bypass it holds. (The real-time
    method; RK4's right-hand side is held to the same law below.)
    """
    diameter = 0.3e-3
    v, d = sink(load_preset('pmn_pt', piston_bypass_diameter=diameter))
    dP = (5.0 * G - d.F_d) / d.A_o
    assert v < 0
    assert -v == pytest.approx(leak_flow(diameter, dP, d.rho0) / d.A_o, rel=0.05)
    assert abs(sink(load_preset('pmn_pt'))[0]) < 0.02 * abs(v)  # no bypass: it holds


def test_the_reference_model_moves_the_bypass_flow_from_driving_to_driven_side():
    """
    RK4's right-hand side: the bypass takes Q out of the driving side, into the driven one.

    At a state with dP = 1 MPa across the piston (the driving side raised), the bypass
    changes only two rates (MODEL.md §3.4, §3.8): dP_h/dt by -beta_eff(P_h) Q/(A_o x_L)
    and the first driven-side lump's by +beta_eff(P_l1) Q/V_l1, with Q the orifice law at
    dP. Every other derivative is the same to the bit.
    """
    dP = 1e6
    rates = []
    for diameter in (0.0, 0.5e-3):
        d = derive(load_preset('pmn_pt', piston_bypass_diameter=diameter))
        lay = d.layout
        y = initial_state(d)
        y[lay.x_L] = 0.03
        y[lay.P_h] += dP
        rates.append(rhs(y, held_commands(y, 0.0, 0.0, 0.0, 0.0, d), 0.0, d.m_L0, d))
    l1 = lay.P_lines.start + d.segment_first[3]
    Q = leak_flow(0.5e-3, dP, d.rho0)
    change = rates[1] - rates[0]
    assert change[lay.P_h] == pytest.approx(-d.oil.modulus(y[lay.P_h]) * Q / (d.A_o * 0.03))
    V_l1 = d.lump_area[d.segment_first[3]] * (d.L_o - 0.03) / d.n_return
    assert change[l1] == pytest.approx(d.oil.modulus(y[l1]) * Q / V_l1)
    change[[lay.P_h, l1]] = 0.0
    assert not change.any()
