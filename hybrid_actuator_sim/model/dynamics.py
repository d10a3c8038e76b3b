"""
The full right-hand side of MODEL.md §3, wired from the subsystem functions.

``dynamics`` is the public, validating entry; ``rhs`` trusts its inputs and is what the
integrators call. The per-step hooks of MODEL.md §5 live here too: the held commands (drive
u and reed commands r_c, fixed through a step) and the post-step constraints (end stops,
reed limits, shut-reed flows).
"""

from dataclasses import dataclass

import numpy as np

from . import subsystems as sub
from .commands import CommandLimits
from .conservation import acting_state
from .derived import input_gains
from .state import SCALAR_STATES

__all__ = ['HeldCommands', 'held_commands', 'rhs', 'dynamics', 'apply_constraints']

_N_SCALAR = len(SCALAR_STATES)


@dataclass
class HeldCommands:
    """
    What is held through a step.

    The drive u [V] and reed commands r_c [1] (MODEL.md §5), the return-valve opening
    c_v [1] (§7.1) and the directional-valve spool position s [1] (§7.2): actuator
    positions, updated between steps like the drive phase.
    """

    u: np.ndarray
    r_c_out: np.ndarray
    r_c_in: np.ndarray
    c_v: np.ndarray = 0.0  # return-valve opening [1] (MODEL.md §7.1), held like u
    spool: np.ndarray = 1.0  # directional-valve spool s in [-1, 1] (§7.2), +1 extends


def held_commands(y, phase_end, amplitude, G_ac, G_dc, d, c_v=0.0, spool=1.0):
    """
    Return the :class:`HeldCommands` for the step starting at state ``y``.

    The reed commands come from the state at the step's start; the drive u from the drive
    phase at the step's end (MODEL.md §5).
    """
    lay = d.layout
    y = acting_state(y, d)
    P_ch = y[..., lay.P_ch]
    return HeldCommands(
        u=sub.drive_signal(phase_end, amplitude, G_ac, G_dc, d),
        r_c_out=sub.reed_command(P_ch - y[..., lay.P['port'].start], d),
        r_c_in=sub.reed_command(y[..., lay.P_acc] - P_ch, d),
        c_v=c_v,
        spool=spool,
    )


def rhs(y, held, F_ext, m_L, d):
    """
    Return dy/dt of MODEL.md §3 for state(s) ``y`` (no checks; integrators call this).

    Parameters
    ----------
    y : ndarray, shape (n_states,) or (n_cases, n_states)
        State(s), laid out as ``d.layout``.
    held : HeldCommands
        Drive u and reed commands r_c, held through the step.
    F_ext, m_L : float or ndarray, shape (n_cases,)
        External force [N] and carried load mass [kg].
    d : Derived
        Derived quantities of the parameter set.

    """
    lay = d.layout
    # Pressure states are contents; below the cavitation floor the floor acts
    # (model/conservation.py). The derivatives are content rates either way.
    y = acting_state(y, d)
    (V, x_p, v_p, x_L, v_L, P_acc, P_ch, P_h, m_out, m_in,
     r_out, rdot_out, r_in, rdot_in) = np.moveaxis(y[..., :_N_SCALAR], -1, 0)
    P = y[..., lay.P_lines]
    Q = y[..., lay.Q_lines]
    first, last = d.segment_first, d.segment_last
    P_port1 = P[..., first[0]]

    # MODEL.md §7.2: with a directional valve the tube exit ends in the valve's P port and
    # the driven side in its B port; without one, at P_h and P_acc as in §3.8.
    if lay.has_directional_valve:
        P_vp, P_vb = y[..., lay.P_vp], y[..., lay.P_vb]
        Q_PA, Q_PB, Q_AT, Q_BT = sub.directional_valve_flows(P_vp, P_h, P_vb, P_acc,
                                                             held.spool, d)
        exit_end, return_end = P_vp, P_vb
        Q_to_h, Q_to_acc = Q_PA - Q_AT, Q_AT + Q_BT
    else:
        exit_end, return_end = P_h, P_acc
        Q_to_h, Q_to_acc = Q[..., last[2]], Q[..., last[3]]

    dy = np.empty_like(y)
    dy[..., lay.V] = sub.input_lag(V, held.u, d)  # §3.1
    dy[..., lay.x_p] = v_p
    dy[..., lay.v_p] = sub.pump_piston(V, x_p, v_p, P_ch, d)  # §3.2
    dy[..., lay.P_ch] = sub.chamber(P_ch, x_p, v_p, m_out, m_in, d)  # §3.3
    Q_rv = sub.return_valve_flow(P_h, P_acc, held.c_v, d)  # §7.1 (0 while closed)
    Q_h = Q_to_h - Q_rv
    Q_return = d.A_o * v_L  # the driven side's inflow: what the piston displaces ...
    if d.bp_gain:  # ... and the leakage past it (§7.3 candidate)
        Q_bp = sub.piston_bypass_flow(P_h, P[..., first[3]], d)
        Q_h, Q_return = Q_h - Q_bp, Q_return + Q_bp
    dy[..., lay.P_h] = sub.driving_side(P_h, x_L, v_L, Q_h, d)  # §3.4
    dy[..., lay.x_L] = v_L
    dy[..., lay.v_L] = sub.shaft(v_L, P_h, P[..., first[3]], F_ext, m_L, d)  # §3.5
    dy[..., lay.r_out] = rdot_out
    dy[..., lay.rdot_out] = sub.reed(r_out, rdot_out, held.r_c_out, d)  # §3.6
    dy[..., lay.r_in] = rdot_in
    dy[..., lay.rdot_in] = sub.reed(r_in, rdot_in, held.r_c_in, d)
    dy[..., lay.m_out] = sub.discharge_flow(m_out, r_out, P_ch, P_port1, d)  # §3.7
    dy[..., lay.m_in] = sub.intake_flow(m_in, r_in, P_acc, P_ch, d)
    Q_in = (m_out / sub.density(P_port1, d), Q[..., last[0]], Q[..., last[1]], Q_return)
    P_end = (P[..., first[1]], P[..., first[2]], exit_end, return_end)
    dy[..., lay.P_lines], dy[..., lay.Q_lines] = sub.line_lumps(
        P, Q, Q_in, P_end, d.L_o - x_L, d)  # §3.8
    dy[..., lay.P_acc] = sub.accumulator(Q_to_acc + Q_rv, m_in, d)  # §3.9
    if lay.has_directional_valve:
        dy[..., lay.P_vp] = sub.valve_port(P_vp, Q[..., last[2]] - Q_PA - Q_PB, d)  # §7.2
        dy[..., lay.P_vb] = sub.valve_port(P_vb, Q[..., last[3]] + Q_PB - Q_BT, d)
    return dy


def apply_constraints(y, d, F_ext=0.0):
    """
    Apply MODEL.md §5's post-step clamps to ``y`` in place, in the reference order.

    1. End stops: x_L clipped to [x_L0, L_o - x_L0] (the 5 mm dead volume at each end keeps
       the driving-side and driven-side volumes finite), v_L zeroed there.
    2. Reed openings clipped to [0, 1].
    3. A reed at or below r_min is shut: its port flow is set to zero.
    4. A reed rate pushing past a limit is zeroed.

    With ``stick_model: hold`` a stuck shaft (:func:`subsystems.stuck`, under the external
    force ``F_ext`` [N]) is first held at rest, v_L = 0.
    """
    lay = d.layout
    if d.stick_hold:
        P_h, P_l1 = (np.maximum(y[..., i], d.P_floor)  # acting pressures, as rhs sees them
                     for i in (lay.P_h, lay.P_lines.start + d.segment_first[3]))
        held = sub.stuck(y[..., lay.v_L], P_h, P_l1, F_ext, d)
        y[..., lay.v_L] = np.where(held, 0.0, y[..., lay.v_L])
    x_L = y[..., lay.x_L]
    lo, hi = d.x_L0, d.L_o - d.x_L0
    at_stop = (x_L <= lo) | (x_L >= hi)
    if np.any(at_stop):
        y[..., lay.x_L] = np.clip(x_L, lo, hi)
        y[..., lay.v_L] = np.where(at_stop, 0.0, y[..., lay.v_L])
    for r_i, rdot_i, m_i in ((lay.r_out, lay.rdot_out, lay.m_out),
                             (lay.r_in, lay.rdot_in, lay.m_in)):
        r = np.clip(y[..., r_i], 0.0, 1.0)
        y[..., r_i] = r
        y[..., m_i] = np.where(r <= d.r_min, 0.0, y[..., m_i])
        rdot = y[..., rdot_i]
        y[..., rdot_i] = np.where(((r <= 0.0) & (rdot < 0.0)) | ((r >= 1.0) & (rdot > 0.0)),
                                  0.0, rdot)
    return y


def dynamics(t, y, commands, d):
    """
    Return dy/dt at time t [s] for state(s) y under ``commands``, with checks.

    The drive phase is 2 pi f t (constant frequency from t = 0) and the reed commands come
    from ``y`` itself, i.e. the derivative at the start of a reference step.

    Parameters
    ----------
    t : float
        Time [s]; sets the drive phase 2 pi f t.
    y : array_like, shape (n_states,) or (n_cases, n_states)
        State(s), laid out as ``d.layout``.
    commands : Commands
        Operating point of each case.
    d : Derived
        Derived quantities of the parameter set.

    Raises
    ------
    ValueError
        If ``y`` has the wrong length for the lump counts or is not finite, or a command
        is out of range (:class:`~hybrid_actuator_sim.model.commands.CommandLimits`).

    """
    commands = CommandLimits.of(d).commands(commands)
    y = np.asarray(y, dtype=float)
    n = d.layout.n_states
    if y.ndim not in (1, 2) or y.shape[-1] != n:
        raise ValueError(f'y has shape {y.shape}: expected (n_states,) or (n_cases, '
                         f'n_states) with n_states = {n}')
    if not np.all(np.isfinite(y)):
        raise ValueError('y contains non-finite values')
    G_ac, G_dc = input_gains(d.params, commands.frequency_hz)
    held = held_commands(y, 2 * np.pi * commands.frequency_hz * t, commands.amplitude,
                         G_ac, G_dc, d)
    return rhs(y, held, commands.force(), commands.load_mass_kg, d)
