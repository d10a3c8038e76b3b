"""
Long runs in the states a controller leaves the actuator in, and what they must keep.

Each case is a command timeline run for minutes of simulated time through
:class:`~hybrid_actuator_sim.simulator.ActuatorSimulator` (no ROS). :func:`run_case`
returns the oil mass-balance error, the pressure extremes, the settling of the driving
side against :func:`sealed_chamber_pressure`, and the pump piston's drift. Used by
``benchmarks/soak.py`` (600 s per case) and ``test/test_conservation.py`` (20 s).
"""

import math
import time
from typing import NamedTuple

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq

from ..integrators import RunSpec
from ..model.commands import Commands
from ..model.derived import input_gains
from ..model.state import TRACE_SIGNALS, initial_state
from ..simulator import ActuatorSimulator

__all__ = ['CASES', 'run_case', 'rest_equilibrium', 'sealed_chamber_pressure', 'blocked_force',
           'stepped_load_peak', 'stored_energy', 'line_energy', 'landing_peak', 'STOPS',
           'StopBalance', 'shut_label', 'stop_balance', 'stop_equilibrium']
#: The stops a pump can be held against: the far stop, or the retracted stop under a load
#: twice the blocked force (a small driving-side volume).
STOPS = ('far', 'retracted')

#: An event time meaning: as soon as the shaft reaches the far stop.
FAR_STOP = 'far_stop'
#: The soak cases, each a command timeline (see :func:`_timeline`).
CASES = ('far_stop', 'retracted_stop_pushed', 'push_above_blocked', 'pull_above_blocked',
         'pull_runaway', 'random_commands')
#: The trace's reed openings, r_out and r_in (TRACE_SIGNALS columns).
_REED_COLUMNS = [TRACE_SIGNALS.index('r_out'), TRACE_SIGNALS.index('r_in')]
_X_L_COLUMN, _V_L_COLUMN, _P_H_COLUMN = (TRACE_SIGNALS.index(n) for n in ('x_L', 'v_L', 'P_h'))
#: Pumping frequency of the held cases [Hz].
DRIVE_HZ = 600.0
#: The largest pushing load of each case that pushes, as a fraction of the blocked force.
PUSH_FRACTION = {'retracted_stop_pushed': 0.5, 'push_above_blocked': 2.0,
                 'random_commands': 0.8}
#: Where each case's final state begins, as a fraction of its duration (default 0.5): its
#: settling is judged over the two halves of the rest of the run.
SETTLE_FROM = {'random_commands': 0.75}


def sealed_chamber_pressure(d, frequency_hz, amplitude, P_start=0.0):
    """
    Return the highest pressure the pump can make [Pa]: the chamber sealed at P_start.

    Both reeds shut, the stack at its peak free displacement x_free = d_A u_max L_a
    (u_max = V_rated a (G_dc + G_ac)/2, MODEL.md §3.1) compresses the chamber oil, whose
    stiffness K_c = beta A_ch^2 / V_ch (with air, beta_eff's largest value: still a bound)
    acts in series with the stack K_a and beside the
    preload spring K_s (§3.2-3.3, quasi-static: the pump mode is far above the drive):

        P = P_start + (K_a x_free / A_ch) K_c / (K_a + K_s + K_c)

    The discharge reed passes flow only while P_ch exceeds the manifold, so a blocked
    driving side settles at or below this: the reed balance, where the cycle's forward and
    back flows through the reed cancel.
    """
    G_ac, G_dc = input_gains(d.params, frequency_hz)
    u_max = 0.5 * d.V_rated * amplitude * (float(G_dc) + float(G_ac))
    x_free = d.d_A * u_max * d.L_a
    K_c = d.beta * d.A_ch ** 2 / (d.A_ch * d.L_ch)
    return P_start + d.K_a * x_free / d.A_ch * K_c / (d.K_a + d.K_s + K_c)


def stepped_load_peak(d, force_n, P_start, v_start=0.0, x_L=None, moving_mass=None,
                      P_driven=None, line_energy_j=0.0):
    """
    Return the highest pressure [Pa] a load stepped onto the trapped driving side reaches.

    A pushing load ``force_n`` [N] is stepped onto the shaft while the driving side's oil
    is at ``P_start`` [Pa], the shaft at ``x_L`` [m] (default x_L0, the retracted stop)
    moving at ``v_start`` [m/s] with ``moving_mass`` [kg] (default the shaft's), and the
    driven side holds ``P_driven`` [Pa] (default P_b). The oil's mass m = rho0 V_h D(P_start),
    V_h = A_o x_L, is trapped, so its volume is V(P) = V_h D(P_start) / D(P) (D the content
    law, model/oil.py). The shaft stops where the oil has stored the work done on it:

        integral from P_start to P_peak of (P - P_F) (-dV) = moving_mass v_start^2 / 2,
        P_F = P_driven + force_n / A_o (the static pressure).

    By parts, with -dV = V_h D(P_start) d(-1/D): (P - P_F)(-1/D) from P_start to P_peak,
    plus the integral of dP / D, equals the right side over V_h D(P_start). For a constant
    modulus -1/D is linear in P to O(P/beta), and P_peak = 2 P_F - P_start: twice the
    static rise from rest. Entrained air (MODEL.md §7.3) makes the oil a hardening spring,
    soft near vacuum and stiff at the rating, and a step from a low pressure reaches far
    more. ``line_energy_j`` [J] adds what the discharge line behind the driving side holds,
    measured from P_F (:func:`line_energy`): its oil's motion, and a line below P_F that
    the column swings against. The shaft stops on the retracted stop at the latest, where
    the trapped oil fills A_o x_L0: the peak is at most that pressure (the stop takes the
    load's remaining energy), and a load stepped onto a shaft already on the stop
    compresses nothing.
    Friction and valve losses take energy out; oil let in (the pump, a valve below
    the accumulator's pressure) or a driven side that rings push in more, so it is the
    lossless estimate of the trapped column, not a strict bound.
    """
    oil = d.oil
    x_L = d.x_L0 if x_L is None else x_L
    mass = d.m_L0 if moving_mass is None else moving_mass
    P_F = (d.P_b if P_driven is None else P_driven) + force_n / d.A_o
    P_start = max(P_start, d.P_floor)
    D_start = float(oil.content(P_start))

    def stored(P):  # the work per unit content, (P - P_F)(-1/D) + integral of dP/D
        integral = quad(lambda s: 1.0 / float(oil.content(s)), P_start, P)[0]
        return ((P_start - P_F) / D_start - (P - P_F) / float(oil.content(P)) + integral)

    target = (0.5 * mass * v_start * v_start + line_energy_j) / (d.A_o * x_L * D_start)
    low = max(P_start, P_F)
    # The retracted stop ends the travel: there the oil fills A_o x_L0, D = D_start x_L/x_L0.
    at_stop = float(oil.pressure(D_start * x_L / d.x_L0))
    if stored(low) >= target or at_stop <= low:
        return max(min(low, at_stop), P_start)
    high = min(low + abs(P_F - P_start) + 1e5, at_stop)
    while stored(high) < target:
        if high >= at_stop:
            return at_stop  # the stop takes the rest, the load's remaining energy
        high = min(low + 2.0 * (high - low), at_stop)
    return brentq(lambda P: stored(P) - target, low, high, xtol=1.0, rtol=1e-10)


def stored_energy(d, volume, P, P_ref):
    """
    Return the energy [J] a fixed ``volume`` [m^3] of oil at ``P`` holds, measured from ``P_ref``.

    Oil let into a fixed volume V raises its pressure as (V/beta_eff(P)) dP/dt = Q (the
    content law, model/oil.py), so U = V times the integral from P_ref to P of
    (p - P_ref)/beta_eff(p) dp has dU/dt = (P - P_ref) Q: the work the inflow does
    against P_ref. It is never negative, on either side of P_ref. For a constant modulus
    U = V (P - P_ref)^2/(2 beta); entrained air (MODEL.md §7.3) makes the oil soft near
    vacuum, where the same swing stores far more. Pressures below the cavitation floor
    act as the floor.
    """
    P, P_ref = max(P, d.P_floor), max(P_ref, d.P_floor)
    if d.params.air_fraction == 0.0:
        return volume * (P - P_ref) ** 2 / (2.0 * d.beta)
    modulus = d.oil.modulus
    return volume * abs(quad(lambda p: (p - P_ref) / float(modulus(p)), P_ref, P)[0])


def line_energy(d, y, P_ref):
    """
    Return the energy [J] of the discharge line in state ``y``, measured from ``P_ref``.

    The kinetic energy of its flows, sum I_j Q_j^2/2 over the discharge port (I = rho0
    L_port,out/A_port, its flow m_out/rho0) and the port, tube and exit lumps (I_j = rho0
    L_j/A_j), and the :func:`stored_energy` of each lump's volume A_j L_j at its pressure.
    """
    lay = d.layout
    fixed = d.pump_lumps
    length, area = d.lump_length[fixed], d.lump_area[fixed]
    kinetic = _line_kinetic_energy(d, y[lay.m_out] / d.rho0, y[lay.Q_lines][fixed])
    return kinetic + sum(stored_energy(d, a * L, float(p), P_ref)
                         for a, L, p in zip(area, length, y[lay.P_lines][fixed]))


def _line_kinetic_energy(d, port_flow, lump_flows):
    """Return sum I Q^2/2 [J] of the discharge port's and the line lumps' flows [m^3/s]."""
    fixed = d.pump_lumps
    inertance = d.lump_length[fixed] / d.lump_area[fixed]  # over rho0
    return 0.5 * d.rho0 * (d.L_port_out / d.A_port * port_flow ** 2
                           + float(np.sum(inertance * np.asarray(lump_flows) ** 2)))


def landing_peak(d, P_h, flow, P_pump, stop='far'):
    """
    Return the highest driving-side pressure [Pa] a landing on a stop can ram up.

    The shaft lands on ``stop`` (one of :data:`STOPS`) with the driving side at ``P_h``
    [Pa], pumped by a chamber that delivers at ``P_pump`` [Pa] at most
    (:func:`sealed_chamber_pressure` at the drive in effect). The stop halts the shaft in
    a step, but the discharge line's oil runs on into the now fixed driving side.
    ``flow`` [m^3/s] is the line's flow then: one value for every lump (the shaft's
    displacement flow A_o v_L, what the line carried on average), or one per port, tube
    and exit lump (the discharge port carries the first). With the line's inertances
    I_j = rho0 L_j/A_j (the discharge port's rho0 L_port,out/A_port with them), take the
    energy measured from the pump's pressure,

        W = sum I_j Q_j^2/2 + sum U_k(P_k),

    U_k the :func:`stored_energy` of each volume (the driving side's A_o x_L on the stop,
    x_L0 + stroke or x_L0, and the line's lumps), for a constant modulus C_k (P_k -
    P_pump)^2/2 with C_k = V_k/beta. Its rate is (P_ch - P_pump) times the reed's flow, less
    the losses: the flows between the volumes only pass on what they carry (Tellegen). So
    the pump adds nothing while it delivers at or below P_pump, friction only takes, and
    the driving side's U_h(P_h,peak) <= W at the landing (the line's volumes taken at P_h
    then). For a constant modulus that is

        P_h,peak <= P_pump + sqrt((1 + C_line/C_h) (P_h - P_pump)^2 + sum I_j Q_j^2 / C_h).

    With no flow that is 2 P_pump - P_h for a side below the pump's pressure: the line's
    own overshoot, twice the step, as a water hammer's. Like :func:`stepped_load_peak` it
    is the lossless estimate, not a strict bound: it assumes the chamber at or below
    P_pump while its reed is open, and no oil leaving the driving side, neither of which
    the model guarantees, and with one ``flow`` it leaves out the line's ripple.
    """
    if stop not in STOPS:
        raise ValueError(f'stop = {stop!r}: allowed {", ".join(STOPS)}')
    fixed = d.pump_lumps
    length, area = d.lump_length[fixed], d.lump_area[fixed]
    Q = np.broadcast_to(np.asarray(flow, dtype=float), length.shape)
    kinetic = _line_kinetic_energy(d, Q[0], Q)
    V_h = d.A_o * (d.x_L0 + (d.stroke if stop == 'far' else 0.0))
    W = kinetic + stored_energy(d, V_h + float(np.sum(area * length)), P_h, P_pump)
    low = max(P_pump, d.P_floor)
    high = low + math.sqrt(2.0 * W * d.beta / V_h) + 1e5  # the stiffest oil's: a bracket
    while stored_energy(d, V_h, high, P_pump) < W:
        high = low + 2.0 * (high - low)
    return brentq(lambda P: stored_energy(d, V_h, P, P_pump) - W, low, high, xtol=1.0,
                  rtol=1e-10)


def blocked_force(d, frequency_hz=DRIVE_HZ, amplitude=1.0):
    """Return the force the sealed-chamber pressure holds on the shaft [N]."""
    return sealed_chamber_pressure(d, frequency_hz, amplitude) * d.A_o


def _timeline(case, d, duration_s, seed):
    """Return [(t_s or FAR_STOP, {command: value})] of a case, in order."""
    F_block = blocked_force(d)
    push = PUSH_FRACTION.get(case, 0.0) * F_block
    drive = dict(frequency=DRIVE_HZ, amplitude=1.0)
    if case == 'far_stop':
        return [(0.0, drive)]
    if case == 'retracted_stop_pushed':
        # Pump out, then switch the drive off and let a pushing load drive the shaft back
        # through the return valve: it ends at rest (rest_equilibrium).
        return [(0.0, drive), (0.3, dict(frequency=0.0, amplitude=0.0, force=push,
                                         return_valve=1.0))]
    if case == 'push_above_blocked':
        return [(0.0, dict(drive, force=push))]
    if case == 'pull_above_blocked':
        # Parked at the far stop, then pulled with twice the blocked force: the stop holds.
        return [(0.0, drive), (FAR_STOP, dict(force=-2.0 * F_block))]
    if case == 'pull_runaway':
        # From the retracted stop, a pull at the hydraulics' rating (P_rated A_o, far past
        # what the vapour floor holds) yanks the shaft out to the far stop: the driving
        # side and the tube cavitate, the column separates, and the stop then holds.
        return [(0.0, dict(drive, force=-d.P_rated * d.A_o))]
    if case == 'random_commands':
        # Random commands, then at rest for the last quarter (drive off, no load, valve
        # open): whatever the sequence did, the oil must be back at P_b, the pump piston
        # and the shaft where the rest leaves them, and still (rest_equilibrium).
        rng = np.random.default_rng(seed)
        events, t = [], 0.0
        at_rest = SETTLE_FROM[case] * duration_s
        while t < at_rest:
            events.append((t, dict(frequency=float(rng.choice([0.0, 200.0, 400.0, 600.0,
                                                               800.0, 1000.0])),
                                   amplitude=float(rng.uniform(0.0, 1.0)),
                                   force=float(rng.uniform(-push, push)),
                                   return_valve=float(rng.choice([0.0, 0.0, 0.3, 1.0])))))
            t += float(rng.uniform(0.2, 2.0))
        return events + [(at_rest, dict(frequency=0.0, amplitude=0.0, force=0.0,
                                        return_valve=1.0))]
    raise ValueError(f'case = {case!r}: allowed {", ".join(CASES)}')


def _due(when, t, sim):
    if when == FAR_STOP:
        d = sim.derived
        return sim.outputs().shaft_position >= d.stroke - 1e-9
    return when <= t + 1e-12


def _apply(sim, commands):
    setters = dict(frequency=sim.set_frequency, amplitude=sim.set_amplitude,
                   force=sim.set_force, return_valve=sim.set_return_valve)
    for name, value in commands.items():
        if name == 'return_valve' and sim.params.return_valve_diameter == 0.0:
            continue
        setters[name](value)


def run_case(params, case, duration_s, seed=1, trace_rate_hz=20000.0, overload_step_s=0.0,
             switch_every_s=1.0):
    """
    Run one soak case; return a dict of what it kept (module docstring).

    With ``overload_step_s`` [s] the run switches between its step and that one every
    ``switch_every_s`` [s] (``ActuatorSimulator.set_step``): the plant's overload step,
    at its worst, flapping through every state of the case.

    Keys: ``mass_balance_error`` [1], ``min_pressure`` and ``peak_P_h`` [Pa] (acting
    pressures from the 20 kHz trace), ``floor`` and ``rating`` [Pa], ``pressure_bound``
    [Pa] (the largest command bound of the case's commands, ``_event_bounds``: what each
    can lead to from the state it was given in, which the settled pressure is held to),
    ``peak_bound`` [Pa] (what the discharge line's oil adds, which the peak is held to:
    the largest of the same bounds with the line's energy in a stepped load's, and of
    ``_landing_bound`` at each landing on a stop),
    ``equilibrium`` [Pa] (:func:`rest_equilibrium`, NaN where the pump holds the state),
    ``P_h_settled`` and ``P_acc_settled`` [Pa] (means over the last settling window: the
    last quarter, or the last eighth where the final state begins at 3/4, SETTLE_FROM),
    ``P_h_drift`` [Pa] (that mean less the window's before it), ``piston_drift`` and
    ``shaft_drift`` [m] (the same for x_p and x_L), ``discharge_shut`` and
    ``intake_shut`` (that reed never open past r_min in the last window's trace: with the
    intake shut the pump side holds the oil its history left, docs/CONSERVATION.md, "A
    trapped balance"), ``finite``, ``healthy`` and ``wall_s``.
    """
    sim = ActuatorSimulator(params, trace_rate_hz=trace_rate_hz)
    events = _timeline(case, sim.derived, duration_s, seed)
    n_ticks = int(round(duration_s / sim.tick_s))
    steps = (sim.step_s, overload_step_s)
    switch_every = int(round(switch_every_s / sim.tick_s)) if overload_step_s else 0
    start = int(round(SETTLE_FROM.get(case, 0.5) * n_ticks))
    half = (n_ticks - start) // 2  # the settling windows: [start, start + half), the rest
    sums = {'P_h': [0.0, 0.0], 'P_acc': [0.0, 0.0], 'x_p': [0.0, 0.0], 'x_L': [0.0, 0.0]}
    min_p, peak_h, finite = math.inf, -math.inf, True
    reed_peak = np.zeros(2)  # the largest r_out, r_in of the last window's trace
    tic = time.perf_counter()
    k_event = 0
    bound = ram = -math.inf
    last_row = None  # the trace row before this tick's, to catch a landing between ticks
    for k in range(n_ticks):
        t = k * sim.tick_s
        while k_event < len(events) and _due(events[k_event][0], t, sim):
            command, with_line = _event_bounds(sim, events[k_event][1])
            bound, ram = max(bound, command), max(ram, with_line)
            _apply(sim, events[k_event][1])
            k_event += 1
        if switch_every and k % switch_every == 0:
            sim.set_step(steps[(k // switch_every) % 2])
        rows = sim.tick()
        if rows is not None and len(rows):
            pressures = rows[:, 3:7]  # P_ch, P_h, P_l, P_acc (TRACE_SIGNALS)
            finite &= bool(np.all(np.isfinite(rows)))
            min_p = min(min_p, float(pressures.min()))
            peak_h = max(peak_h, float(rows[:, 4].max()))
            before = rows if last_row is None else np.vstack([last_row, rows])
            for landed, stop in _landings(sim.derived, before):
                ram = max(ram, _landing_bound(sim, before[landed - 1], stop))
            last_row = rows[-1:]
        window = (k - start) // half  # 0: the first settling window, 1: the last
        if window in (0, 1):
            out = sim.outputs()
            if window == 1 and rows is not None and len(rows):
                np.maximum(reed_peak, rows[:, _REED_COLUMNS].max(axis=0), out=reed_peak)
            sums['P_h'][window] += out.P_h
            sums['P_acc'][window] += out.P_acc
            sums['x_p'][window] += out.piston_position
            sums['x_L'][window] += out.shaft_position
    wall = time.perf_counter() - tic
    mean = {key: [v / max(half, 1) for v in pair] for key, pair in sums.items()}
    d = sim.derived
    return dict(
        case=case, duration_s=duration_s, mass_balance_error=sim.mass_balance_error,
        min_pressure=min_p, peak_P_h=peak_h, floor=d.P_floor, rating=d.P_rated,
        pressure_bound=bound, peak_bound=max(bound, ram),
        equilibrium=rest_equilibrium(case, d), P_h_settled=mean['P_h'][1],
        P_acc_settled=mean['P_acc'][1], P_h_drift=mean['P_h'][1] - mean['P_h'][0],
        piston_drift=mean['x_p'][1] - mean['x_p'][0],
        shaft_drift=mean['x_L'][1] - mean['x_L'][0],
        discharge_shut=bool(reed_peak[0] <= d.r_min), intake_shut=bool(reed_peak[1] <= d.r_min),
        finite=finite and sim.healthy,
        healthy=sim.healthy, wall_s=wall)


def rest_equilibrium(case, d):
    """
    Return the pressure [Pa] every volume settles at in a case that ends at rest (else NaN).

    ``retracted_stop_pushed`` and ``random_commands`` end with the drive off (no voltage:
    the stack is back at its rest length), the return valve open and the shaft at rest: on
    the retracted stop, which takes the pushing load, or with no load where it stopped. The
    two sides of the output piston hold A_o L_o between them wherever it is. That is the
    geometry of the rest state (MODEL.md §3.10), with one pressure P everywhere (the valve
    joins the driving side to the accumulator, the reeds open for any pressure difference,
    the piston sits at its static balance). The oil is what it was at rest, so
    sum V_i D(P) + A_acc^2 P / K_acc = sum V_i D(P_b): with D rising in P and the
    accumulator's term in P - P_b, P = P_b is the one root. Oil made or lost would move it
    by K_acc dV / A_acc^2 (the soft accumulator takes it): 214 Pa per mm^3 of oil on pmn_pt.

    The pumped stops (the far stop, a pushing load on the retracted stop) settle at the
    reed balance instead, where the discharge reed passes no net oil over a cycle: the
    drift criterion, bounded by :func:`sealed_chamber_pressure`.
    """
    return d.P_b if case in ('retracted_stop_pushed', 'random_commands') else math.nan


def stop_equilibrium(params, stop, step_s=None, lumps='realtime', duration_s=1.0,
                     frequency_hz=DRIVE_HZ, faults=None):
    """
    Return the reed-balance pressure [Pa] of the driving side with the shaft on ``stop``.

    The shaft starts on the stop with everything at the rest pressure P_b, under full
    drive (and, on the retracted stop, a pushing load of twice the blocked force, so it
    never leaves it); the mean P_h over the last sixth of ``duration_s`` is returned. The
    pump raises the trapped driving side until its discharge reed passes no net oil over a
    cycle: the balance reached from below, as from rest (docs/CONSERVATION.md: it need not
    be the only one). With ``step_s`` 1e-6 and ``lumps='preset'`` the staggered method is
    converged in its step, on MODEL.md's own lump layout: the reference the real-time
    method (``step_s=None``, its real-time lumps) is held to. The shaft never moves, so no
    other state differs between the two. ``faults`` (a Faults) runs it with §7.4 faults
    set, a worn seal for one.
    """
    return stop_balance(params, stop, step_s, lumps, duration_s, frequency_hz,
                        faults).pressure_pa


class StopBalance(NamedTuple):
    """What :func:`stop_balance` returns: a parked pump's held pressure and how it holds it."""

    pressure_pa: float  # mean P_h over the last sixth of the run [Pa]
    state: np.ndarray  # the run's final state
    chamber_peak_pa: float  # highest P_ch over the last PARKED_CYCLES cycles [Pa]
    trapped: bool  # the discharge reed stayed shut (at or below r_min) over those cycles
    intake_shut: bool  # so did the intake reed: the pump side's oil is fixed (see below)


#: Drive cycles at the end of a stop run that are recorded every step for its chamber peak.
PARKED_CYCLES = 2


def stop_balance(params, stop, step_s=None, lumps='realtime', duration_s=1.0,
                 frequency_hz=DRIVE_HZ, faults=None, y0=None):
    """
    Return :func:`stop_equilibrium`'s pressure, the final state and the chamber's peak.

    ``y0`` (a state of the run's layout, its shaft on ``stop``) starts it there instead of
    at rest: from another run's final state, it shows whether that run's balance is also
    one of this run's (a parked pump can have more than one). The last
    :data:`PARKED_CYCLES` drive cycles are recorded every step, for the chamber's peak and
    whether each reed opened (a :class:`StopBalance`).

    A trapped run's driving side holds its own oil: no flow reaches it through the shut
    reed, and a bypass past the piston would bleed it until the reed opened again. So any
    P_h above the chamber's peak holds unchanged, and the held pressure is what the
    approach left; only the chamber's peak, the lowest of those balances, is the pump's
    (docs/CONSERVATION.md, "A trapped balance").

    With the intake shut (``intake_shut``) no oil leaves or enters the chamber, the
    discharge lines and the driving side together: their balance is that content's, also
    set by the history. A shaft landing on the far stop rams in more than pumping up on it
    from rest does, and the pump can never give the surplus back.
    """
    if stop not in STOPS:
        raise ValueError(f'stop = {stop!r}: allowed {", ".join(STOPS)}')
    run = RunSpec.of(params, 'staggered', step_s, lumps)
    d = run.derived
    lay = d.layout
    force = 2.0 * blocked_force(d) if stop == 'retracted' else 0.0
    if y0 is None:
        y0 = initial_state(d)
        if stop == 'far':
            y0[lay.x_L] = d.x_L0 + d.stroke
    integ = run.integrator(Commands.make(frequency_hz, 1.0, external_force_n=force),
                           y0=np.asarray(y0, dtype=float)[None, :])
    if faults is not None:
        integ.set_faults(faults)
    every = max(1, int(round(1e-5 / run.step_s)))
    tail_s = min(PARKED_CYCLES / frequency_hz, duration_s / 6.0)
    _, y = integ.advance(duration_s - tail_s, record_every=every)
    _, tail = integ.advance(tail_s, record_every=1)
    P_h = np.concatenate([y[:, 0, lay.P_h], tail[::every, 0, lay.P_h]])
    return StopBalance(float(P_h[-max(1, len(P_h) // 6):].mean()), tail[-1, 0].copy(),
                       float(tail[:, 0, lay.P_ch].max()),
                       bool(tail[:, 0, lay.r_out].max() <= d.r_min),
                       bool(tail[:, 0, lay.r_in].max() <= d.r_min))


def shut_label(discharge_shut, intake_shut):
    """Return which reeds stayed shut, as the benchmarks print it: d, i, di, or '-'."""
    return ('d' if discharge_shut else '') + ('i' if intake_shut else '') or '-'


def _landings(d, rows):
    """Yield (index, stop) of the trace ``rows`` where the shaft has just reached a stop."""
    x_L = rows[:, _X_L_COLUMN]
    for stop, on in (('far', x_L >= d.x_L0 + d.stroke - 1e-12),
                     ('retracted', x_L <= d.x_L0 + 1e-12)):
        for index in np.nonzero(on[1:] & ~on[:-1])[0] + 1:
            yield index, stop


def _landing_bound(sim, row, stop):
    """
    Return :func:`landing_peak` for a landing on ``stop`` whose trace row before it is ``row``.

    The line's flow is taken as the shaft's displacement flow A_o v_L (the trace has no
    lump flows); the pump delivers at the sealed-chamber pressure of the drive in effect.
    """
    d, now = sim.derived, sim.command_values()
    pump = _pump_pressure(d, now['frequency_hz'], now['amplitude'])
    return landing_peak(d, float(row[_P_H_COLUMN]), d.A_o * float(row[_V_L_COLUMN]), pump,
                        stop)


def _pump_pressure(d, frequency_hz, amplitude):
    """Return the highest pressure [Pa] the pump makes at a drive: sealed, or P_b when off."""
    if frequency_hz <= 0:
        return d.P_b
    return sealed_chamber_pressure(d, frequency_hz, amplitude, d.P_b)


def _event_bounds(sim, commands):
    """
    Return the highest driving-side pressures [Pa] a command can lead to, from the state now.

    The first is the largest of: the sealed-chamber pressure at the drive in effect after
    it; for a pushing load, the pressure that lifts it off the retracted stop,
    P_b + (F + F_s)/((1 - mu_seal) A_o) (held there, the shaft cannot relieve the pump
    below that); and the load's :func:`stepped_load_peak` from the present state, the
    trapped column's own overshoot. The second, for the peak's bound, is the same with
    the discharge line's :func:`line_energy`, measured from the load's static pressure,
    in the stepped load's.
    """
    d, out, now = sim.derived, sim.outputs(), sim.command_values()
    frequency = commands.get('frequency', now['frequency_hz'])
    amplitude = commands.get('amplitude', now['amplitude'])
    bound = _pump_pressure(d, frequency, amplitude)
    force = commands.get('force', now['external_force_n'])
    if force <= 0.0:
        return bound, bound
    bound = max(bound, d.P_b + (force + d.F_s) / ((1.0 - d.mu_seal) * d.A_o))  # lift-off
    line = line_energy(d, sim.integrator.y[0], out.P_l + force / d.A_o)
    column, with_line = (stepped_load_peak(
        d, force, out.P_h, out.shaft_velocity, out.shaft_position + d.x_L0,
        d.m_L0 + now['load_mass_kg'], out.P_l, energy) for energy in (0.0, line))
    return max(bound, column), max(bound, with_line)
