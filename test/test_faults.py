"""
The physical faults (docs/FAULTS.md), each against an expectation derived from the model.

All run the real-time method, which models them; RK4 refuses them.
"""

import numpy as np
import pytest

from hybrid_actuator_sim.analysis.soak import stop_equilibrium
from hybrid_actuator_sim.integrators import make_integrator
from hybrid_actuator_sim.model import Commands, derive, load_preset
from hybrid_actuator_sim.model.state import TRACE_SIGNALS
from hybrid_actuator_sim.model.derived import G
from hybrid_actuator_sim.model.faults import Faults, orifice_gain
from hybrid_actuator_sim.simulator import ActuatorSimulator

from conftest import leak_flow, sink

PMN = load_preset('pmn_pt')  # the sink tests' set


def _velocity(faults, frequency=600.0, amplitude=1.0, seconds=0.1, **set_):
    """Return (mean shaft velocity [m/s] from rest, the simulator) under ``faults``."""
    sim = ActuatorSimulator(load_preset('pmn_pt', **set_))
    sim.set_faults(faults)
    sim.set_amplitude(amplitude)
    sim.set_frequency(frequency)
    for _ in range(int(round(seconds / sim.tick_s))):
        sim.tick()
    assert sim.healthy, sim.last_error
    return sim.outputs().shaft_position / sim.t, sim


def test_amplifier_off_means_no_motion_at_all():
    v, sim = _velocity(Faults(amplifier='off'))
    assert v == 0.0 and sim.outputs().piston_position == 0.0


def test_amplifier_limited_to_half_pumps_about_like_half_amplitude():
    """
    Amplifier limited to half pumps about like half amplitude.

    The PMN drive is a raised cosine u = a V G (1 - cos)/2 from 0 to a V G. Clipped at
    0.5 V (full command) it spans 0 to 0.5 V, the span of amplitude 0.5 (G(600 Hz) = 1.04):
    the stack's stroke, so the volume displaced per cycle, is about the same. The flat top
    holds the chamber at its peak for half the cycle, which changes how long the discharge
    reed is open: worth up to a third either way (+30 % at 200 Hz, -23 % at 600 Hz here),
    and far from the full drive's velocity.
    """
    for f in (300.0, 600.0):
        limited, _ = _velocity(Faults(amplifier='limited', amplifier_limit=0.5), f)
        half, _ = _velocity(Faults(), f, amplitude=0.5)
        full, _ = _velocity(Faults(), f)
        assert 0.7 * half < limited < 1.35 * half
        assert limited < 0.75 * full


def _blocked(faults, seconds=0.1):
    """Hold the shaft with 1500 N (above the blocked force) at 600 Hz; return trace rows."""
    sim = ActuatorSimulator(load_preset('pmn_pt'), trace_rate_hz=100e3)
    sim.set_faults(faults)
    sim.set_force(1500.0)
    sim.set_amplitude(1.0)
    sim.set_frequency(600.0)
    rows = [sim.tick() for _ in range(int(round(seconds / sim.tick_s)))]
    assert sim.healthy and sim.outputs().shaft_position == 0.0
    return np.vstack(rows[len(rows) // 2:]), sim


def test_a_stuck_open_discharge_reed_rectifies_no_pressure():
    """
    A stuck open discharge reed rectifies no pressure.

    The reeds rectify: against a held shaft the sound pump keeps the manifold at the
    chamber's peaks, far above the chamber's mean. With the discharge reed held open, the
    port joins chamber and manifold both ways; with the shaft held no oil flows on
    average, so the port's mean pressure drop (inertance: none; loss: second order) is
    nil and the manifold sits at the chamber's mean: no net pumping.

    (Moving freely the model pumps on nearly as well with the reed stuck open: the sound
    discharge reed never shuts there, r_out >= 0.19 at 100 Hz and 4 kg; the shaft's
    momentum and the intake reed do the rectifying.)
    """
    col = {name: i for i, name in enumerate(TRACE_SIGNALS)}
    sound, _ = _blocked(Faults())
    stuck, _ = _blocked(Faults(discharge_reed='stuck_open'))
    assert sound[:, col['P_h']].mean() > 1.5 * sound[:, col['P_ch']].mean()
    assert stuck[:, col['P_h']].mean() == pytest.approx(stuck[:, col['P_ch']].mean(),
                                                        rel=0.02)
    assert stuck[:, col['P_h']].mean() < 0.5 * sound[:, col['P_h']].mean()


def test_a_stuck_closed_intake_reed_starves_the_chamber():
    """
    A stuck closed intake reed starves the chamber.

    With the intake shut no oil enters the chamber (m_in = 0); the chamber can only expel
    what it held, so the suction strokes pull it down towards the cavitation floor and
    the pumping stops: late in the run the shaft no longer moves.
    """
    col = {name: i for i, name in enumerate(TRACE_SIGNALS)}
    sim = ActuatorSimulator(load_preset('pmn_pt'), trace_rate_hz=100e3)
    sim.set_faults(Faults(intake_reed='stuck_closed'))
    sim.set_amplitude(1.0)
    sim.set_frequency(600.0)
    rows, m_in = [], []
    for _ in range(300):
        rows.append(sim.tick())
        m_in.append(sim.integrator.y[0, sim.derived.layout.m_in])
    rows = np.vstack(rows)
    healthy, _ = _velocity(Faults())
    assert max(abs(m) for m in m_in) == 0.0
    # Drawn down towards the cavitation floor (-2.17 MPa here) on every suction stroke:
    # the trapped oil has nowhere to come from. The sound pump's chamber averages above
    # the accumulator's pressure; the starved one far below it.
    late = rows[-1000:, col['P_ch']]
    assert late.min() < 0.9 * sim.derived.P_floor and late.mean() < 0.3 * sim.derived.P_floor
    creep = (rows[-1, col['x_L']] - rows[len(rows) // 2, col['x_L']]) / 0.15
    assert abs(creep) < 0.02 * healthy


def test_a_piston_leak_lets_a_hung_load_sink_at_the_orifice_rate():
    """
    A piston leak lets a hung load sink at the orifice rate.

    Drive off, 5 kg hung on the shaft: the driving side holds P_h - P_l = (m g - F_d)/A_o
    (the sinking shaft's dynamic friction F_d helps hold it). The worn seal passes
    Q = C_d A sqrt(2/rho0) dP/(dP^2 + p_cr^2)^(1/4), and the shaft sinks at Q/A_o.
    """
    diameter = 0.3e-3
    v, d = sink(PMN, Faults(piston_leak_diameter=diameter))
    dP = (5.0 * G - d.F_d) / d.A_o
    assert v < 0
    assert -v == pytest.approx(leak_flow(diameter, dP, d.rho0) / d.A_o, rel=0.15)
    assert abs(sink(PMN, Faults())[0]) < 0.05 * abs(v)  # a sound seal holds the load


def test_a_worn_seal_on_the_far_stop_holds_the_pressure_of_the_converged_method():
    """
    Parked on the far stop, a worn seal passes the pump's net flow to the driven side.

    Its 2.5 mm first lump fills by h beta Q / V a step, so the seal is solved with the
    driven-side lumps there (``_driven_lumps_implicit``), as the sets' own bypass is. On
    pmn_pt at its 10 us step, with its real-time lumps (1/4/1/2) on both sides, a 0.5 mm
    seal holds P_h within 2 % of the method at 1 us (+1.3 %); taken after the lumps it
    stood 2.3 % high.
    """
    params = load_preset('pmn_pt', lumps_port=1, lumps_tube=4, lumps_exit=1)
    worn = Faults(piston_leak_diameter=0.5e-3)
    real_time = stop_equilibrium(params, 'far', duration_s=0.2, faults=worn)
    converged = stop_equilibrium(params, 'far', step_s=1e-6, lumps='preset', duration_s=0.2,
                                 faults=worn)
    assert real_time == pytest.approx(converged, rel=0.02)


def test_a_worn_seal_is_the_same_orifice_as_the_sets_piston_bypass():
    """
    The fault and ``piston_bypass_diameter`` are one orifice past the piston: areas add.

    A worn seal of diameter a on a sound piston runs bit for bit as a set whose bypass is
    a; a worn seal a on a bypass b as a bypass of sqrt(a^2 + b^2) (round-off apart), since
    two orifices in parallel between the same volumes pass C_d (A_a + A_b) sqrt(2 dP/rho0).
    """
    def run(bypass, worn):
        sim = ActuatorSimulator(load_preset('pmn_pt', piston_bypass_diameter=bypass))
        sim.set_faults(Faults(piston_leak_diameter=worn))
        sim.set_amplitude(1.0)
        sim.set_frequency(600.0)
        sim.set_load_mass(2.0)
        states = []
        for _ in range(100):
            sim.tick()
            states.append(sim.integrator.y[0].copy())
        return np.vstack(states)

    worn_only = run(0.0, 0.4e-3)
    assert np.array_equal(worn_only, run(0.4e-3, 0.0))
    both, single = run(0.3e-3, 0.4e-3), run(0.5e-3, 0.0)
    x_L = derive(load_preset('pmn_pt')).layout.x_L
    assert np.allclose(both[:, x_L], single[:, x_L], rtol=1e-9)  # the shaft
    assert np.allclose(both, single, rtol=1e-6, atol=1e-3)  # every state (pressures in Pa)
    assert not np.allclose(both, worn_only, rtol=1e-3)


def test_a_leaky_discharge_reed_lets_the_load_sink_through_the_pump():
    """
    A leaky discharge reed lets the load sink through the pump.

    A chipped discharge reed passes oil back from the manifold into the chamber. For it
    to leave the chamber the intake must pass it on: with the intake reed also held open,
    the leak is the one restriction between the loaded driving side and the accumulator,
    so the shaft sinks at Q/A_o with the orifice law at dP = (m g - F_d)/A_o.
    """
    diameter = 0.3e-3
    v, d = sink(PMN, Faults(discharge_reed='leaky', reed_leak_diameter=diameter,
                            intake_reed='stuck_open'))
    dP = (5.0 * G - d.F_d) / d.A_o
    assert -v == pytest.approx(leak_flow(diameter, dP, d.rho0) / d.A_o, rel=0.15)
    # A sound intake reed seals the chamber: the leak alone lets nothing through.
    assert abs(sink(PMN, Faults(discharge_reed='leaky', reed_leak_diameter=diameter))[0]) \
        < 0.05 * abs(v)


def test_air_ingress_moves_the_velocity_peak_to_a_lower_frequency():
    """
    Air ingress moves the velocity peak to a lower frequency.

    The pump's peak is where the oil in the chamber and lines stops following the piston:
    a fluid resonance whose frequency grows with sqrt(beta) (MODEL.md §5b). Air that halves
    the bulk modulus moves the peak down.
    """
    freqs = [300.0, 400.0, 500.0, 600.0, 700.0, 800.0, 900.0]

    def peak(faults):
        return max(freqs, key=lambda f: _velocity(faults, f, seconds=40 / f)[0])

    assert peak(Faults(air_ingress=0.5)) < peak(Faults())


def test_a_stuck_return_valve_keeps_retracting_whatever_its_command():
    """Opened under a 5 kg load, then stuck: a closing command no longer holds the load."""
    sim = ActuatorSimulator(load_preset('pmn_pt'))
    sim.set_load_mass(5.0)
    sim.set_amplitude(1.0)
    sim.set_frequency(600.0)
    for _ in range(200):  # pump out to mid-stroke
        sim.tick()
    sim.set_frequency(0.0)
    sim.set_return_valve(1.0)
    for _ in range(20):  # 20 ms: the valve (tau 5 ms) is open
        sim.tick()
    sim.set_faults(Faults(return_valve='stuck'))
    sim.set_return_valve(0.0)
    x0 = sim.outputs().shaft_position
    for _ in range(30):
        sim.tick()
    assert sim.outputs().return_valve > 0.95  # it did not close
    assert sim.outputs().shaft_position < x0 - 1e-3  # and the load keeps sinking
    sim.set_faults(Faults())  # repaired: the last command (closed) applies again
    for _ in range(40):
        sim.tick()
    assert sim.outputs().return_valve < 0.01


def test_faults_make_no_oil_and_change_at_run_time():
    """Every fault at once, switched on mid-run and off again: the balance stays closed."""
    sim = ActuatorSimulator(load_preset('pmn_pt'))
    sim.set_load_mass(2.0)
    sim.set_amplitude(1.0)
    sim.set_frequency(500.0)
    for k in range(600):
        if k == 100:
            sim.set_faults(Faults(discharge_reed='leaky', intake_reed='leaky',
                                  piston_leak_diameter=0.2e-3, air_ingress=0.3,
                                  amplifier='limited', amplifier_limit=0.8))
        if k == 400:
            sim.set_faults(Faults())
        sim.tick()
        assert abs(sim.mass_balance_error) < 1e-10, (k, sim.mass_balance_error)
    assert sim.healthy


def test_bad_faults_are_refused_naming_them():
    for kwargs, match in [(dict(discharge_reed='cracked'), "fault.discharge_reed = 'cracked'"),
                          (dict(piston_leak_diameter=-1e-4), 'fault.piston_leak_diameter'),
                          (dict(air_ingress=1.5), r'fault.air_ingress = 1.5: allowed range'),
                          (dict(amplifier='loud'), "fault.amplifier = 'loud'")]:
        with pytest.raises(ValueError, match=match):
            Faults(**kwargs)
    integ = make_integrator(load_preset('pmn_pt'), 'rk4', Commands.make(0.0, 0.0))
    with pytest.raises(ValueError, match='rk4 method does not model faults'):
        integ.set_faults(Faults(amplifier='off'))
    assert Faults.from_vector(Faults(intake_reed='leaky', air_ingress=0.2).to_vector()) == \
        Faults(intake_reed='leaky', air_ingress=0.2)
    assert orifice_gain(1e-3, 870.0) > 0
