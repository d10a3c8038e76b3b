"""
One function per subsystem of MODEL.md §3: each returns the derivatives of its states.

Every function takes plain floats or numpy arrays (a batch of cases broadcasts) and the
:class:`~hybrid_actuator_sim.model.derived.Derived` quantities ``d``. Locals are spelled as
in MODEL.md. These are the readable definitions; the fast integrators are tested against
them.
"""

import numpy as np

__all__ = [
    'density',
    'drive_signal',
    'input_lag',
    'pump_piston',
    'chamber',
    'driving_side',
    'shaft_forces',
    'shaft',
    'stuck',
    'reed_command',
    'reed',
    'discharge_flow',
    'intake_flow',
    'line_lumps',
    'accumulator',
    'orifice_flow',
    'piston_bypass_flow',
    'return_valve_flow',
    'spool_openings',
    'directional_valve_flows',
    'valve_port',
]


def density(P, d):
    """Return rho(P), kg/m^3: rho0 exp((P - P_b)/beta) (MODEL.md §3), or §7.3's mixture."""
    return d.rho0 * d.oil.density_ratio(P)


def drive_signal(phase, amplitude, G_ac, G_dc, d):
    """
    Return u = |V_rated a (G_dc - G_ac cos(phase)) / 2|, V (MODEL.md §3.1).

    ``phase`` = 2 pi f t for a constant frequency; the integrators carry it as an
    accumulated phase so a frequency change does not jump the signal.
    """
    return np.abs(0.5 * d.V_rated * amplitude * (G_dc - G_ac * np.cos(phase)))


def input_lag(V, u, d):
    """Return dV/dt = (u - V)/tau (MODEL.md §3.1)."""
    return (u - V) / d.tau


def pump_piston(V, x_p, v_p, P_ch, d):
    """
    Return dv_p/dt of the active material and pumping piston (MODEL.md §3.2).

    ``(m_p + m_a/3) dv_p/dt = K_a (x_free - x_p) - P_ch A_ch - K_s x_p - c_p v_p`` with
    ``x_free = d_A V L_a``.
    """
    x_free = d.d_A * V * d.L_a
    return (d.K_a * (x_free - x_p) - P_ch * d.A_ch - d.K_s * x_p - d.c_p * v_p) / d.m_eff


def chamber(P_ch, x_p, v_p, m_out, m_in, d):
    """Return dP_ch/dt of the compressible pumping chamber [Pa/s] (MODEL.md §3.3)."""
    rho_ch = density(P_ch, d)
    return d.oil.modulus(P_ch) * (rho_ch * d.A_ch * v_p - m_out + m_in) \
        / (rho_ch * d.A_ch * (d.L_ch - x_p))


def driving_side(P_h, x_L, v_L, Q_h, d):
    """Return dP_h/dt of the cylinder's driving side (MODEL.md §3.4)."""
    return d.oil.modulus(P_h) * (Q_h - d.A_o * v_L) / (d.A_o * x_L)


def shaft_forces(P_h, P_l1, F_ext, d):
    """
    Return (F, F_s, F_d) on the output shaft [N] (MODEL.md §3.5).

    ``F = (P_h - P_l1) A_o - F_ext``. A lip seal pressed by the pressure across it
    (``mu_seal`` > 0) adds mu_seal |F_p| to the static and dynamic friction, F_p =
    (P_h - P_l1) A_o the hydraulic force.
    """
    F_p = (P_h - P_l1) * d.A_o
    F_seal = d.mu_seal * np.abs(F_p)
    return F_p - F_ext, d.F_s + F_seal, d.F_d + F_seal


def shaft(v_L, P_h, P_l1, F_ext, m_L, d):
    """
    Return dv_L/dt of the output shaft with Karnopp stiction (MODEL.md §3.5).

    While |v_L| < v_min the friction cancels F up to +-F_s (zero acceleration, velocity
    kept as in the original; :func:`stuck` is what ``stick_model: hold`` zeroes after the
    step), else it is F_d sign(v_L) (:func:`shaft_forces`).
    """
    F, F_s, F_d = shaft_forces(P_h, P_l1, F_ext, d)
    F_f = np.where(np.abs(v_L) < d.v_min, np.clip(F, -F_s, F_s), F_d * np.sign(v_L))
    return (F - F_f - d.c_L * v_L) / (d.m_L0 + m_L)


def stuck(v_L, P_h, P_l1, F_ext, d):
    """
    Return where the shaft is stuck: inside the Karnopp band with |F| <= F_s (§3.5).

    There the friction holds the shaft. The original keeps its small velocity, so a shaft
    that entered the band moving creeps on with no friction at all, up to v_min for as
    long as F stays inside +-F_s: with the drive off it runs to a stop. ``stick_model:
    hold`` sets v_L = 0 there after each step.
    """
    F, F_s, _ = shaft_forces(P_h, P_l1, F_ext, d)
    return (np.abs(v_L) < d.v_min) & (np.abs(F) <= F_s)


def reed_command(dP, d):
    """Return the commanded opening r_c = clip(dP/P_open, -1, 1) (MODEL.md §3.6)."""
    return np.clip(dP / d.P_open, -1.0, 1.0)


def reed(r, rdot, r_c, d):
    """Return d^2r/dt^2 = omega_r^2 (r_c - r) - 2 zeta_r omega_r dr/dt (MODEL.md §3.6)."""
    w = d.omega_r
    return w * w * (r_c - r) - 2.0 * d.zeta_r * w * rdot


def discharge_flow(m_out, r_out, P_ch, P_port1, d):
    """
    Return dm_out/dt through the discharge reed port (MODEL.md §3.7).

    Zero while the reed is shut (r_out <= r_min): the K_v/r loss would be unbounded.
    """
    open_ = r_out > d.r_min
    rho_bar = density(0.5 * (P_ch + P_port1), d)
    v = m_out / (rho_bar * d.A_port)
    loss = d.K_v_out / np.maximum(r_out, d.r_min) * 0.5 * rho_bar * np.abs(v) * v
    return np.where(open_, (d.A_port / d.L_port_out) * ((P_ch - P_port1) - loss), 0.0)


def intake_flow(m_in, r_in, P_acc, P_ch, d):
    """Return dm_in/dt through the manifold tube and intake reed port (MODEL.md §3.7)."""
    open_ = r_in > d.r_min
    v = m_in / (d.rho0 * d.A_port)
    K = d.K_ec * (d.A_port / d.A_t) ** 2 + d.K_bend + d.K_v_in / np.maximum(r_in, d.r_min)
    dm = ((P_acc - P_ch) - d.intake_laminar * m_in - K * 0.5 * d.rho0 * np.abs(v) * v) \
        / d.intake_inertance
    return np.where(open_, dm, 0.0)


def line_lumps(P, Q, Q_in, P_end, L_return, d):
    """
    Return (dP/dt, dQ/dt) of all line lumps (MODEL.md §3.8).

    Parameters
    ----------
    P, Q : ndarray, shape (..., n_lumps)
        Lump pressures [Pa] and volume flows [m^3/s], segments concatenated.
    Q_in : sequence of 4 arrays, shape (...)
        Inflow of each segment's first lump [m^3/s].
    P_end : sequence of 4 arrays, shape (...)
        Pressure beyond each segment's last lump [Pa].
    L_return : ndarray, shape (...)
        Current driven-side length L_o - x_L [m].
    d : Derived
        Derived quantities (lump areas, lengths, losses).

    """
    first, last = d.segment_first, d.segment_last
    Q_up = np.empty_like(Q)
    Q_up[..., 1:] = Q[..., :-1]
    P_down = np.empty_like(P)
    P_down[..., :-1] = P[..., 1:]
    for k in range(4):
        Q_up[..., first[k]] = Q_in[k]
        P_down[..., last[k]] = P_end[k]
    length = np.broadcast_to(d.lump_length, P.shape).copy()
    length[..., first[3]:] = (np.asarray(L_return) / d.n_return)[..., None]
    A = d.lump_area
    volume = A * length
    dP = d.oil.modulus(P) * (Q_up - Q) / volume
    dQ = (A / (density(P, d) * length)) * (P - P_down) - d.lump_laminar * Q \
        - 0.5 * d.lump_end_loss * np.abs(Q) * Q / volume
    return dP, dQ


def accumulator(Q_l, m_in, d):
    """Return dP_acc/dt = K_acc (Q_l - m_in/rho0) / A_acc^2 (MODEL.md §3.9)."""
    return d.K_acc * (Q_l - m_in / d.rho0) / (d.A_acc * d.A_acc)


def orifice_flow(gain, opening, dP, p_cr):
    """
    Return the regularised orifice flow ``gain c dP / (dP^2 + p_cr^2)^(1/4)`` [m^3/s].

    ``gain`` = C_d A_max sqrt(2/rho0): turbulent (square-root law) above the transition
    pressure p_cr, laminar (linear) below it, smooth through dP = 0 (MODEL.md §7.1).
    """
    return gain * opening * dP / (dP * dP + p_cr * p_cr) ** 0.25


def return_valve_flow(P_h, P_acc, c_v, d):
    """
    Return the return-valve flow Q_rv [m^3/s] from the driving side to the accumulator.

    MODEL.md §7.1: ``Q_rv = C_d A_rv,max c_v sqrt(2/rho0) dP / (dP^2 + p_cr^2)^(1/4)``,
    dP = P_h - P_acc.
    """
    return orifice_flow(d.rv_gain, c_v, P_h - P_acc, d.rv_p_cr)


def piston_bypass_flow(P_h, P_l1, d):
    """
    Return the flow past the output piston Q_bp [m^3/s], driving side to driven side.

    The §7.1 orifice law at the piston's bypass (``piston_bypass_diameter``), with a leak
    orifice's transition pressure (§7.4): the seal leakage that stalls the Terfenol-D
    prototype's shaft (docs/HARDWARE.md, "The Terfenol-D stall"). ``P_l1`` is the first
    driven-side lump's pressure.
    """
    return orifice_flow(d.bp_gain, 1.0, P_h - P_l1, d.bp_p_cr)


def spool_openings(spool):
    """
    Return the openings ``(c_PA = c_BT, c_PB = c_AT)`` of a 4/2 valve at spool position s.

    s = +1 extends (P->A, B->T), s = -1 retracts (P->B, A->T); in between the paths
    cross-fade linearly, c_PA = (1 + s)/2 (MODEL.md §7.2). Half way all four are half open
    (an open centre), so the switch-over never blocks the pump.
    """
    w = 0.5 * (1.0 + spool)
    return w, 1.0 - w


def directional_valve_flows(P_vp, P_h, P_vb, P_acc, spool, d):
    """
    Return the four flows ``(Q_PA, Q_PB, Q_AT, Q_BT)`` [m^3/s] of the 4/2 valve (§7.2).

    P is the valve port the manifold (tube exit) ends in, pressure P_vp; A the driving side
    (P_h, area A_o); B the port the driven-side line ends in, P_vb; T the accumulator. Both
    cylinder chambers have the annular area A_o of the reference model (a through-rod
    cylinder), so A is the "bore" side only by name. Each path is an orifice of diameter
    D_dv scaled by its opening (:func:`spool_openings`).
    """
    c_ext, c_ret = spool_openings(spool)
    return (orifice_flow(d.dv_gain, c_ext, P_vp - P_h, d.dv_p_cr),
            orifice_flow(d.dv_gain, c_ret, P_vp - P_vb, d.dv_p_cr),
            orifice_flow(d.dv_gain, c_ret, P_h - P_acc, d.dv_p_cr),
            orifice_flow(d.dv_gain, c_ext, P_vb - P_acc, d.dv_p_cr))


def valve_port(P, Q_net, d):
    """Return dP/dt = beta Q_net / V_port of a directional-valve port volume (§7.2)."""
    return d.oil.modulus(P) * Q_net / d.V_port
