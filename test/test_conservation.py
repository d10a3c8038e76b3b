"""
Oil is never made or lost: the mass balance at the end stops and over long runs.

The short versions of ``benchmarks/soak.py``: 10 s of simulated time per case, where the
benchmark runs 600 s. Each run is the device as a controller leaves it: parked at a stop
under drive, pushed against the retracted stop, a force beyond what the pump can hold, a
random command sequence.
"""

import math

import numpy as np
import pytest

from hybrid_actuator_sim.integrators import RunSpec
from hybrid_actuator_sim.model import Commands, load_preset
from hybrid_actuator_sim.model.conservation import oil_content, pump_side_content
from hybrid_actuator_sim.simulator import ActuatorSimulator
from hybrid_actuator_sim.analysis.soak import (CASES, DRIVE_HZ, _landings, landing_peak,
                                               line_energy, run_case, sealed_chamber_pressure,
                                               stepped_load_peak, stop_balance,
                                               stop_equilibrium, stored_energy)
from hybrid_actuator_sim.model.derived import derive
from hybrid_actuator_sim.model.oil import P_ATM
from hybrid_actuator_sim.model.state import TRACE_SIGNALS, initial_state

from conftest import map_in_processes

#: Simulated seconds per case. 10 s, not the 20 s pmn_pt had: the soak fixture was the
#: parallel pass's largest cost (66 CPU seconds of its 104 s file, 2026-12-21), and at
#: 10 s every check keeps its margin (pmn_pt's drift at most 1.2e-4 of the bound, against
#: the 1e-2 allowed; back at rest within 0.02 Pa, against 10 Pa). The runs past a minute
#: are benchmarks/soak.py's (600 s per case).
SOAK_S = 10.0


#: Every case on pmn_pt; on Terfenol-D (5 us) the two that reach the cavitation floor; with
#: entrained air (MODEL.md §7.3: its content law) the random case, which visits the stops.
#: benchmarks/soak.py runs every case for 600 s. {(preset, case): simulated seconds}.
SUITE_CASES = {**{('pmn_pt', case): SOAK_S for case in CASES},
               ('terfenol_51mm_lvc623', 'retracted_stop_pushed'): SOAK_S,
               ('terfenol_51mm_lvc623', 'random_commands'): SOAK_S,
               ('pmn_pt_hardware', 'random_commands'): SOAK_S}


@pytest.fixture(scope='module')
def soak_runs():
    """Run every suite case once, two at a time: {(preset, case): run_case's result}."""
    results = map_in_processes(run_case, [load_preset(p) for p, _ in SUITE_CASES],
                               [case for _, case in SUITE_CASES], list(SUITE_CASES.values()))
    return dict(zip(SUITE_CASES, results))


@pytest.mark.parametrize('preset, case', list(SUITE_CASES))
def test_a_long_run_makes_no_oil_and_settles(soak_runs, preset, case):
    """
    Mass balance, pressure bounds and drift over 10 s, against independent limits.

    - Mass: the circuit is closed, so its oil (model/conservation.py) stays what it was:
      relative error below 1e-9 (the method closes to round-off, about 1e-13).
    - Pressure: nothing below the cavitation floor, and the driving side never above what
      the case's commands can lead to (``pressure_bound``, each from the state it was given
      in): the sealed-chamber pressure at the drive in effect (the blocked stack
      compressing the chamber oil from the rest pressure: the pump cannot push harder); a
      pushing load's lift-off pressure (held on the retracted stop, the shaft cannot relieve
      the pump below it); a load's stepped peak (``stepped_load_peak``: the trapped column's
      lossless overshoot). The peak may pass it after a landing on a stop, where the
      discharge line's oil rams the trapped side: it is held to ``peak_bound``, which
      adds ``landing_peak`` at each landing (the line's energy measured from the pump's
      pressure).
    - Settled: at or below that bound where the intake still opens (a shut intake
      leaves the pump side holding the oil its history gave it, docs/CONSERVATION.md, "A
      trapped balance"). Between the two halves of the final state (the last two
      quarters; the last two eighths of the random sequence, which ends at rest for its
      last quarter) the mean driving-side pressure moves by less than 1 % of the
      sealed-chamber pressure, and neither the pump piston nor the shaft drifts (their
      means move less than 1 um). A case that ends at rest (drive off, valve open, the
      shaft still) is back at the rest pressure P_b, driving side and accumulator, within
      10 Pa (``rest_equilibrium``: the oil is what it was at rest; 10 Pa is 0.05 mm^3 of
      oil in pmn_pt's accumulator, and pmn_pt's cases reach 0.02 Pa).
    """
    r = soak_runs[preset, case]
    assert r['finite']
    assert abs(r['mass_balance_error']) < 1e-9
    assert r['min_pressure'] >= r['floor'] - 1e-6
    assert r['peak_P_h'] <= r['peak_bound']
    assert abs(r['P_h_drift']) < 0.01 * r['pressure_bound']
    if not r['intake_shut']:
        assert r['P_h_settled'] <= r['pressure_bound']
    assert abs(r['piston_drift']) < 1e-6
    assert abs(r['shaft_drift']) < 1e-6
    if not math.isnan(r['equilibrium']):  # ends at rest: back at the rest pressure
        for settled in (r['P_h_settled'], r['P_acc_settled']):
            assert abs(settled - r['equilibrium']) < 10.0


def test_a_stepped_load_on_oil_of_constant_modulus_overshoots_to_twice_its_static_rise():
    """
    The trapped column as a linear spring: stiffness beta A_o / x_L (V_h = A_o x_L).

    A load F stepped onto it at rest (P_start = P_b, v = 0), lossless, swings to twice its
    static rise, P_b + 2 F/A_o. Moving at v with mass m, energy adds m v^2 / 2 = (V_h /
    2 beta) ((P - P_F)^2 - (P_start - P_F)^2), so P - P_F = sqrt((P_start - P_F)^2 + beta m
    v^2 / V_h). The Pade law's volume is linear in P to O(P/beta): 2e-3 here.
    """
    d = derive(load_preset('pmn_pt'))
    x_L = d.x_L0 + 0.5 * d.stroke
    F = 100.0
    P_F = d.P_b + F / d.A_o
    assert stepped_load_peak(d, F, d.P_b, x_L=x_L) == pytest.approx(2 * P_F - d.P_b, rel=1e-3)
    m, v, P0 = 0.5, 0.2, d.P_b + 0.3e6
    V_h = d.A_o * x_L
    expected = P_F + math.sqrt((P0 - P_F) ** 2 + d.beta * m * v * v / V_h)
    assert stepped_load_peak(d, F, P0, v, x_L, m) == pytest.approx(expected, rel=3e-3)
    # On the retracted stop a pushing load compresses nothing: the stop takes it.
    assert stepped_load_peak(d, F, d.P_b) == pytest.approx(d.P_b, abs=1.0)


def test_a_stepped_load_on_aerated_oil_follows_the_isothermal_air_law():
    """
    With entrained air (MODEL.md §7.3) the column is a hardening spring.

    Per unit of liquid the mixture fills v(p) = A0 - k p + c/p at absolute pressure p
    (model/oil.py: k = (1 - alpha)/beta_l, c = alpha p_atm), so the work stored from p0 to
    p against a static q is the integral of (p - q)(k + c/p^2) dp, E(p) - E(p0) with
    E(p) = k (p^2/2 - q p) + c (ln p + q/p). Equal to the load's kinetic energy over the
    liquid V_h / v(p0), it fixes the peak: from the 102 mm hardware set's pump trough
    (0.38 MPa gauge, 0.25 m/s out) a 468 N step reaches about 9 MPa, 3.5 times its static
    rise, where a constant modulus gives 4.7 MPa.
    """
    d = derive(load_preset('terfenol_102mm_hardware'))
    oil = d.oil
    k, c = (1 - oil.alpha) / oil.beta_l, oil.alpha * P_ATM
    A0 = (1 - oil.alpha) * (1 + P_ATM / oil.beta_l)
    F, P0, v0, x_L = 468.0, 0.38e6, 0.25, 0.0206
    q = d.P_b + F / d.A_o + P_ATM
    p0 = P0 + P_ATM

    def E(p):
        return k * (p * p / 2 - q * p) + c * (math.log(p) + q / p)

    liquid = d.A_o * x_L / (A0 - k * p0 + c / p0)
    target = E(p0) + 0.5 * d.m_L0 * v0 * v0 / liquid
    lo, hi = q, 1e9  # E rises past q: bisect for E(p) = target
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if E(mid) < target else (lo, mid)
    peak = stepped_load_peak(d, F, P0, v0, x_L)
    assert peak == pytest.approx(lo - P_ATM, rel=1e-6)
    assert 8.5e6 < peak < 9.5e6
    assert peak > 1.5 * (2 * q - p0 - P_ATM)  # far past the linear spring's overshoot


def test_the_retracted_stops_pressure_spike_is_the_stepped_loads():
    """
    The 102 mm hardware set's retracted case: drive off and a push stepped on mid-stroke.

    The soak's peak (9.0 MPa, past the 6.9 MPa rating) is the trapped column's lossless
    overshoot from the state the load was stepped on in, to 5 %: the aerated oil's
    hardening spring, not a numerical artefact (a constant modulus would give 4.7 MPa).
    Without the set's piston bypass, which lets part of the column through and so keeps the
    peak below that lossless bound.

    Why 5 %: that state, after 0.3 s of pumping with slamming reeds, moves with the last
    bit of the arithmetic. Sixteen one-ulp changes of the reed transition put the peak
    between -3.2 % and +1.2 % of each run's own bound (friction and the valves take energy
    out; a ringing driven side puts some in). The 1 % this held before was one trajectory.

    The bound is the driving side's alone, so the line behind it must be resolved: with
    the tube in the 3 lumps the set runs at 8 us, its last lump is soft enough to take in
    a sixth of the overshoot (-16 % at 1 us too), where 4, 5 or MODEL.md's 2/8/2/2 lumps
    give -2.6 to -3.2 % at 1 us. So this runs the 5 lumps at 5 us the set ran before; with
    its bypass, as shipped, the soak's peaks are the same either way (5.5-5.8 MPa).
    """
    params = load_preset('terfenol_102mm_hardware', piston_bypass_diameter=0.0,
                         lumps_tube=5, realtime_step=5e-6)
    r = run_case(params, 'retracted_stop_pushed', 0.5)
    assert r['pressure_bound'] > 8e6
    assert r['peak_P_h'] == pytest.approx(r['pressure_bound'], rel=0.05)
    assert abs(r['mass_balance_error']) < 1e-9


def test_the_far_stop_settles_below_the_sealed_chamber_pressure():
    """
    Parked at the far stop under full drive, P_h levels off.

    It settles where the discharge reed stops passing net flow: at most the sealed-chamber
    pressure, and no higher after 20 s than after 10 s (before the fix it rose 0.72 MPa/s
    without bound, the accumulator with it).
    """
    params = load_preset('pmn_pt')
    sim = ActuatorSimulator(params)
    sim.set_frequency(600.0)
    sim.set_amplitude(1.0)
    P_h = []
    for k in range(20000):
        sim.tick()
        if k % 1000 == 999:
            P_h.append(sim.outputs().P_h)
    assert sim.outputs().shaft_position == pytest.approx(params.cylinder_length
                                                         - 2 * params.dead_length)
    bound = sealed_chamber_pressure(sim.derived, 600.0, 1.0)
    assert max(P_h) < bound
    assert abs(P_h[-1] - P_h[9]) < 0.01 * bound
    assert abs(sim.outputs().P_acc) < 0.05e6


@pytest.mark.parametrize('preset', ['terfenol_51mm_hardware', 'terfenol_102mm_hardware',
                                    'pmn_pt_hardware'])
def test_a_bypass_on_the_far_stop_holds_the_converged_pressure(preset):
    """
    On the far stop a bypass passes the pump's net flow on through a 2.5 mm lump.

    The shaft is parked, so in the steady state the flow Q the pump delivers goes through
    the bypass into the driven side's last lumps and on to the accumulator: P_h - P_l1 =
    f^-1(Q) across the piston, P_l1 - P_acc the lumps' drop. The first lump is a few
    millimetres long, and the bypass fills it by h beta Q / V (about 0.15 MPa at 5 us)
    each step. Taken apart from the lumps, the lumps drained it from that top each
    step, and P_h stood 8 % (51 mm) and 17 % (102 mm) above what the method holds at
    1 us (0.93 against 0.80 MPa on the 102 mm set). Solved with them, the real-time
    step holds the converged pressure within 1 %, and the first lump sits at the
    accumulator's pressure; so too with pmn_pt_hardware's smaller bypass (0.55 mm).
    """
    params = load_preset(preset)
    real_time = stop_equilibrium(params, 'far', duration_s=0.2)
    converged = stop_equilibrium(params, 'far', step_s=1e-6, lumps='preset', duration_s=0.2)
    assert real_time == pytest.approx(converged, rel=0.01)


def test_a_stop_run_started_on_its_balance_stays_there():
    """
    ``stop_balance`` can start a parked pump from a state instead of from rest.

    That is how the stop benchmark tells a second balance from a step error: a run
    started on another run's final state either keeps that balance or leaves it. The
    pump needs about 0.1 s to fill the driving side from rest, so 12 ms from rest are
    well below the balance (1.18 against 1.54 MPa on pmn_pt). 12 ms from the state the
    0.3 s run ended in hold it within the ripple of the window, a few hundredths.
    """
    params = load_preset('pmn_pt')
    balance, end = stop_balance(params, 'far', duration_s=0.3)[:2]
    from_rest = stop_balance(params, 'far', duration_s=0.012).pressure_pa
    from_end = stop_balance(params, 'far', duration_s=0.012, y0=end).pressure_pa
    assert from_rest < 0.85 * balance
    assert from_end == pytest.approx(balance, rel=0.02)


def test_a_trapped_driving_side_holds_any_pressure_above_the_chamber_peak():
    """
    With the discharge reed shut, a parked pump's held pressure is what its approach left.

    pmn_pt_hardware, its leak past the piston closed (a leak passes the pump's flow on, as
    in the bypass test above). On the far stop at 500 Hz, full drive,
    start the driving side and the discharge lines at k P_sealed (k = 1.05, 1.10), above
    any pressure the chamber reaches (it peaks 2 % below the sealed pressure). The reed's
    command (P_ch - P_port1) / P_open is then negative all cycle, so the reed stays shut,
    no oil reaches the driving side, and the parked shaft cannot change its volume: its
    content, and so P_h, stay as they started, to round-off. Each start is a balance. From
    rest the pump fills the driving side until the reed stops opening: there it holds a
    pressure at or just above the chamber's peak (the lowest balance, the pump's own),
    near the bound. The discharge line's momentum at the reed's last openings may carry
    it past the quasi-static bound by a few per cent (1.6-1.7 % on this set at 6.25, 5, 2
    and 1 us alike: the model's, not the step's). docs/CONSERVATION.md, "A trapped balance".
    """
    params = load_preset('pmn_pt_hardware', piston_bypass_diameter=0.0)
    d = RunSpec.of(params, 'staggered').derived  # the real-time lumps stop_balance runs
    lay = d.layout
    sealed = sealed_chamber_pressure(d, 500.0, 1.0, d.P_b)
    for k in (1.05, 1.10):
        y0 = initial_state(d)
        y0[lay.x_L] = d.x_L0 + d.stroke
        for volume in (lay.P['port'], lay.P['tube'], lay.P['exit'], lay.P_h):
            y0[volume] = k * sealed
        held = stop_balance(params, 'far', duration_s=0.2, frequency_hz=500.0, y0=y0)
        assert held.trapped
        assert held.pressure_pa == pytest.approx(k * sealed, rel=1e-9)
        assert held.state[lay.P_h] == pytest.approx(k * sealed, rel=1e-9)
        assert held.chamber_peak_pa < sealed
    from_rest = stop_balance(params, 'far', duration_s=0.2, frequency_hz=500.0)
    assert from_rest.trapped
    assert from_rest.chamber_peak_pa <= from_rest.pressure_pa * (1.0 + 1e-3) < 1.03 * sealed


def test_a_landing_traps_the_oil_it_rams_into_the_pump_side():
    """
    Once the intake no longer opens, the pump side keeps the oil a landing rammed into it.

    pmn_pt_calibrated (fast reeds, no bypass) driven from rest at 600 Hz lands on the far
    stop at 0.2 s, and the discharge line's momentum rams the driving side to about
    2.05 MPa. From 0.24 s on its intake reed stays shut: the chamber's trough never falls
    to P_acc again. Then the chamber, the discharge lines and the driving side exchange oil
    among themselves only, so their content (``pump_side_content``, the same law the
    method moves) must stay what it was, to round-off, while every pressure in them
    swings with the pump. The landing's surplus has no way out, so the pump holds more
    than it does pumping up on the stop from rest (1.75 against 1.72 MPa): its balance is
    that content's, above the quasi-static sealed pressure (1.71 MPa).
    """
    params = load_preset('pmn_pt_calibrated')
    run = RunSpec.of(params, 'staggered')
    d, lay = run.derived, run.derived.layout
    integ = run.integrator(Commands.make(DRIVE_HZ, 1.0))
    t, y = integ.advance(0.6, record_every=2)
    y = y[:, 0]
    landed = y[:, lay.x_L] >= d.x_L0 + d.stroke - 1e-12
    assert landed.any() and t[np.argmax(landed)] < 0.25
    after = t >= 0.3
    assert y[after, lay.r_in].max() <= d.r_min
    content = pump_side_content(y[after], d)
    assert np.ptp(content) < 1e-12 * content[0]
    assert np.ptp(y[after, lay.P_ch]) > 1e6  # the pump works on: only the content holds
    held = y[t >= 0.5, lay.P_h].mean()
    from_rest = stop_balance(params, 'far', duration_s=0.6).pressure_pa
    assert held > 1.01 * from_rest
    assert held > 1.01 * sealed_chamber_pressure(d, DRIVE_HZ, 1.0, d.P_b)


@pytest.mark.parametrize('preset', ['pmn_pt_calibrated', 'pmn_pt_300v_calibrated'])
def test_a_landing_rams_past_the_sealed_pressure_but_not_past_its_energy(preset):
    """
    The fast-reed fits' far-stop peak is the landing's ram, within ``landing_peak``.

    Driven from rest at 600 Hz, each lands on the far stop and the discharge line's oil
    runs on into the trapped driving side: within 25 ms P_h peaks at 2.05 and 1.33 MPa,
    far past the quasi-static sealed pressure (1.71, 0.86 MPa), 0.35 and 0.16 ms after
    the landing before the peak (pmn_pt_calibrated bounces once). The energy of the line
    measured from the pump's pressure P_pump, W = sum I Q^2/2 + sum C (P - P_pump)^2/2,
    does not grow while the chamber delivers at or below P_pump (Tellegen: the flows
    between the volumes pass on what they carry), so C_h (P_peak - P_pump)^2/2 <= W at the
    landing. Checked from the state before that landing (3.17 and 2.66 MPa): with the
    lump flows, and with the displacement flow A_o v_L the soak takes. The line's kinetic
    energy alone,
    P_h + sqrt(sum I Q^2/C_h), falls short on pmn_pt_calibrated (1.21 MPa): the pump's
    pressure term, its water-hammer doubling, is what holds it.
    """
    run = RunSpec.of(load_preset(preset), 'staggered')
    d, lay = run.derived, run.derived.layout
    integ = run.integrator(Commands.make(DRIVE_HZ, 1.0))
    t, y = integ.advance(0.3, record_every=1)
    y = y[:, 0]
    on = y[:, lay.x_L] >= d.x_L0 + d.stroke - 1e-12
    landings = np.nonzero(on[1:] & ~on[:-1])[0] + 1
    assert len(landings)
    first = landings[0]  # the shaft may bounce: the peak's own landing is the last before it
    at_peak = first + int(np.argmax(y[first:first + int(round(0.025 / run.step_s)), lay.P_h]))
    before = y[landings[landings <= at_peak][-1] - 1]
    peak = y[at_peak, lay.P_h]
    sealed = sealed_chamber_pressure(d, DRIVE_HZ, 1.0, d.P_b)
    assert peak > 1.15 * sealed
    lumps = before[lay.Q_lines][:d.segment_first[3]]
    assert peak <= landing_peak(d, before[lay.P_h], lumps, sealed)
    assert peak <= landing_peak(d, before[lay.P_h], d.A_o * before[lay.v_L], sealed)
    if preset == 'pmn_pt_calibrated':
        no_pump = landing_peak(d, before[lay.P_h], lumps, before[lay.P_h])
        assert no_pump < peak
        with pytest.raises(ValueError, match="stop = 'middle': allowed far, retracted"):
            landing_peak(d, before[lay.P_h], lumps, sealed, stop='middle')


def test_the_soak_holds_a_landing_peak_to_its_ram():
    """
    The soak's peak bound takes in the landings it sees in the trace.

    pmn_pt_calibrated's far-stop case lands at 0.2 s and peaks at 2.07 MPa, 21 % past its
    command bound (the sealed 1.71 MPa), which the settled pressure is still held to; at
    the landing, from the trace row before it, ``landing_peak`` gives about 3.1 MPa.
    The landing detection itself: a trace that reaches the far stop, leaves it, comes
    back and then retracts to the retracted stop has three landings, at the rows where
    each stop is first reached.
    """
    r = run_case(load_preset('pmn_pt_calibrated'), 'far_stop', 0.5)
    assert r['peak_P_h'] > 1.15 * r['pressure_bound']
    assert r['pressure_bound'] < r['peak_P_h'] <= r['peak_bound']
    d = derive(load_preset('pmn_pt'))
    far, rest = d.x_L0 + d.stroke, d.x_L0
    x_L = [rest + 1e-3, far - 1e-4, far, far, far - 1e-5, far, rest + 1e-4, rest, rest]
    rows = np.zeros((len(x_L), len(TRACE_SIGNALS)))
    rows[:, TRACE_SIGNALS.index('x_L')] = x_L
    assert sorted(_landings(d, rows)) == [(2, 'far'), (5, 'far'), (7, 'retracted')]


def test_the_energy_a_volume_stores_follows_its_oil_law():
    """
    U(P) = V times the integral from P_ref to P of (p - P_ref)/beta_eff(p) dp.

    For a constant modulus that is V (P - P_ref)^2/(2 beta) (pmn_pt). With entrained air
    (the 102 mm hardware set) per unit of liquid v(p) = A0 - k p + c/p, p absolute, so
    1/beta_eff = (k + c/p^2)/v(p): integrated here by the trapezoid rule on that formula,
    not on the oil law's modulus. From the rest pressure to 5 MPa the soft air stores
    more than the stiffest (largest) modulus would, and below the floor a pressure acts as
    the floor.
    """
    d = derive(load_preset('pmn_pt'))
    V, P, P_ref = 2e-6, 3e6, 1e6
    assert stored_energy(d, V, P, P_ref) == pytest.approx(V * (P - P_ref) ** 2 / (2 * d.beta))
    assert stored_energy(d, V, -P, P_ref) == stored_energy(d, V, d.P_floor, P_ref)
    d = derive(load_preset('terfenol_102mm_hardware'))
    oil = d.oil
    k, c = (1 - oil.alpha) / oil.beta_l, oil.alpha * P_ATM
    A0 = (1 - oil.alpha) * (1 + P_ATM / oil.beta_l)
    P_ref, P = d.P_b, 5e6
    p = np.linspace(P_ref, P, 200001) + P_ATM
    f = (p - P_ref - P_ATM) * (k + c / p ** 2) / (A0 - k * p + c / p)
    expected = V * float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(p)))
    assert stored_energy(d, V, P, P_ref) == pytest.approx(expected, rel=1e-6)
    assert expected > 1.2 * V * (P - P_ref) ** 2 / (2 * d.beta)


def test_the_line_energy_is_its_flows_motion_and_its_lumps_compression():
    """
    At rest on P_ref the line holds nothing; one lump flow Q adds rho0 L Q^2/(2 A).

    And a lump at P holds its volume's :func:`stored_energy` from P_ref (pmn_pt: for a
    constant modulus A L (P - P_ref)^2/(2 beta)).
    """
    d = derive(load_preset('pmn_pt'))
    lay = d.layout
    y = initial_state(d)
    y[lay.P_lines] = d.P_b
    assert line_energy(d, y, d.P_b) == pytest.approx(0.0, abs=1e-15)
    j = d.segment_first[1]  # the tube's first lump
    y[lay.Q_lines.start + j] = 2e-5
    L, A = d.lump_length[j], d.lump_area[j]
    assert line_energy(d, y, d.P_b) == pytest.approx(0.5 * d.rho0 * L / A * 2e-5 ** 2)
    y[lay.P_lines.start + j] = d.P_b + 1e6
    assert line_energy(d, y, d.P_b) == pytest.approx(
        0.5 * d.rho0 * L / A * 2e-5 ** 2 + A * L * 1e12 / (2 * d.beta))


def test_a_load_stepped_onto_a_moving_line_is_held_to_the_line_s_energy():
    """
    The 51 mm LVC623 fit's retracted case: drive off and a push stepped on at 0.3 s.

    The shaft then vibrates with the pump (0.18 m/s) and the discharge line sits near
    -0.25 MPa, well below the load's static pressure P_F (1.10 MPa). The trapped column's
    own overshoot from that state, ``stepped_load_peak``, is 2.57 MPa; P_h peaks at
    2.88. In the energy measured from P_F the line counts as well, the motion of its oil
    and the compression it lacks, which the column swings against (for a constant
    modulus its volume adds to the start's (P - P_F)^2 term, as in ``landing_peak``): with
    it the peak's bound is 3.03 MPa. The command bound stays the column's own.
    """
    r = run_case(load_preset('terfenol_51mm_lvc623_calibrated'), 'retracted_stop_pushed', 0.6)
    assert r['pressure_bound'] < r['peak_P_h'] <= r['peak_bound']


def test_the_monitor_sees_oil_that_is_made():
    """The monitor is the contract: oil added to a lump shows as that much oil."""
    sim = ActuatorSimulator(load_preset('pmn_pt'))
    d = sim.derived
    j = d.layout.P_lines.start + 2
    volume = d.lump_area[2] * d.lump_length[2]
    before = oil_content(sim.integrator.y[0], d)
    y = sim.integrator.y[0].copy()
    y[j] += d.beta * 1e-11 / volume  # 1e-11 m^3 at the reference density, to first order
    assert oil_content(y, d) - before == pytest.approx(1e-11, rel=1e-3)
    assert math.isfinite(sim.mass_balance_error)
    assert np.isclose(sim.mass_balance_error, 0.0, atol=1e-15)


@pytest.mark.parametrize('preset', ['terfenol_51mm_lvc623', 'terfenol_102mm_lvc623',
                                    'terfenol_102mm_hardware'])
def test_a_pull_the_floor_cannot_hold_yanks_the_shaft_out_without_making_oil(preset):
    """
    A pull at the rating, P_rated A_o (873 N), far past what the floor holds on the shaft.

    The floor holds at most (P_l - P_cav) A_o, about 0.55 kN, so the shaft is yanked from
    the retracted stop to the far stop in milliseconds: the driving side and the tube
    cavitate, and the tube's column, still flowing, empties the lumps behind it. Before
    the column-separation step (``_fixed_lump_effective``) a lump's content went below
    zero and the run ended within 5 ms ("a volume ran out of oil"). Now the stop holds the
    shaft, every content stays at or above zero (a lump of vapour at worst), and the oil
    balance closes to round-off (1e-9 here; the method reaches about 1e-14). With entrained
    air (the hardware preset) a run-dry lump is at absolute zero, and the next tick reads
    its content back from that pressure: once a division by zero, which ended the run.
    """
    sim = ActuatorSimulator(load_preset(preset))
    d = sim.derived
    sim.set_frequency(600.0)
    sim.set_amplitude(1.0)
    sim.set_force(-d.P_rated * d.A_o)
    lowest = math.inf
    for _ in range(500):
        sim.tick()
        y = sim.integrator.y[0]
        lowest = min(lowest, float(d.oil.content(y[d.layout.P_lines]).min()))
    assert sim.healthy, sim.integrator.message
    assert sim.outputs().shaft_position == pytest.approx(d.stroke)
    # Contents of vapour (D = 0), no less, but for one step: a lump that the repair takes
    # lent oil back from, after its own turn, may be short by a millionth of its oil until
    # the next step repairs it. That is one step's flow, so the bound scales with the step,
    # a millionth per 5 us: the hardware preset -7e-7 at 5 us, -1.1e-6 at its 8 us; the
    # reference sets exactly 0.
    assert lowest >= -1e-6 * sim.step_s / 5e-6
    assert abs(sim.mass_balance_error) < 1e-9
