"""
Derived quantities of a parameter set, computed once (areas, stiffnesses, omega_r, lines).

The right-hand side only reads these; nothing here is recomputed per step, as Hopsan
computes its characteristic impedances in ``initialize()``.
"""

from dataclasses import dataclass
import math

import numpy as np

from .faults import LEAK_TRANSITION_PA, orifice_gain
from .oil import oil_law
from .parameters import ActuatorParameters
from .state import StateLayout, layout_for

__all__ = ['Derived', 'derive', 'G', 'input_gains']

G = 9.81  # m/s^2, gravity for hung loads (MODEL.md §3.5)


def _area(d):
    return math.pi * d * d / 4.0


@dataclass(frozen=True)
class Derived:
    """Quantities derived from :class:`ActuatorParameters` (SI; MODEL.md symbols)."""

    params: ActuatorParameters
    layout: StateLayout
    # drive and pump (§3.1-3.2)
    V_rated: float
    f_input_max: float  # Hz: the highest drive the input model holds for (inf: a low-pass)
    d_A: float  # 1/V, free strain per volt
    L_a: float
    tau: float
    A_a: float
    K_a: float  # N/m
    m_a: float
    m_eff: float  # m_p + m_a/3
    A_ch: float
    L_ch: float
    V_ch: float  # chamber volume A_ch L_ch [m^3]
    K_ch: float
    K_d: float
    K_s: float
    omega_p: float  # rad/s
    c_p: float  # N s/m
    # cylinder and shaft (§3.4-3.5)
    A_o: float
    L_o: float
    x_L0: float
    stroke: float  # shaft travel between the end stops, L_o - 2 x_L0 [m]
    m_L0: float
    F_s: float
    F_d: float
    v_min: float
    c_L: float
    mu_seal: float  # seal friction per unit of hydraulic force across the piston, 1
    stick_hold: bool  # a stuck shaft is held at rest (stick_model 'hold'), else it creeps
    bp_gain: float  # C_d A_bp sqrt(2/rho0) of the leakage past the output piston (0: none)
    bp_p_cr: float  # its laminar-turbulent transition, Pa (a leak orifice's, §7.4)
    # reeds and ports (§3.6-3.7)
    omega_r: float
    zeta_r: float
    r_min: float
    P_open: float
    A_port: float
    L_port: float
    L_port_out: float
    A_t: float
    L_t: float
    K_v_out: float
    K_v_in: float
    K_bend: float
    K_ec: float
    intake_inertance: float  # L_t/A_t + L_port/A_port, 1/m
    intake_laminar: float  # R_t L_t + R_port L_port, 1/(m s)
    # oil and accumulator (§3.9)
    rho0: float
    oil: object  # the content law D(P) and beta_eff(P) (model/oil.py)
    beta: float  # Pa: the constant beta, or with air the largest beta_eff up to the rating
    c_wave: float  # acoustic speed sqrt(beta/rho0) [m/s]: the stability bounds use it
    P_b: float
    A_acc: float
    K_acc: float  # N/m
    P_floor: float  # Pa, cavitation: no pressure acts below it (MODEL.md §5b)
    P_rated: float  # Pa, hydraulics rating
    # line lumps (§3.8): per-lump arrays over the concatenated segments
    lump_area: np.ndarray  # m^2
    lump_length: np.ndarray  # m (driven-side entries are recomputed from x_L)
    lump_laminar: np.ndarray  # R*A = 8 pi nu / A, 1/s
    lump_end_loss: np.ndarray  # K on the last lump of each segment, 0 elsewhere
    segment_first: tuple  # index of the first lump of port, tube, exit, return
    pump_lumps: slice  # the port, tube and exit lumps: the discharge line, pump side
    segment_last: tuple  # index of the last lump of each segment
    segment_length: tuple  # length of each segment [m] (driven side: L_o - x_L0, at rest)
    n_return: int
    # §7.1 return valve
    rv_gain: float  # C_d A_rv,max sqrt(2/rho0), m^3/(s Pa^0.5)
    rv_p_cr: float  # Pa
    rv_tau: float  # s
    # §7.2 directional valve (dv_gain 0: none)
    dv_gain: float  # C_d A_dv sqrt(2/rho0) per path, m^3/(s Pa^0.5)
    dv_p_cr: float  # Pa
    dv_switch_time: float  # s, full cross-fade -1 <-> +1
    V_port: float  # m^3, oil volume of each valve port (P and B)


def input_gains(params, frequency_hz):
    """
    Return ``(G_ac, G_dc)`` of the amplifier and coil or stack at f (MODEL.md §3.1).

    ``frequency_hz`` may be a float or an array.
    """
    f = np.asarray(frequency_hz, dtype=float)
    if params.input_model == 'polynomial':
        g = np.polyval(params.input_polynomial, f)
        return g, g
    w = 2.0 * math.pi * f
    g_ac = params.input_gain / np.sqrt((1.0 - params.input_c2 * w * w) ** 2
                                       + (params.input_c1 * w) ** 2)
    return g_ac, np.full_like(g_ac, params.input_gain_dc)


def _diaphragm_stiffness(p):
    """Return K_d of the clamped annular plate loaded at r_i = D_ch/2 (MODEL.md §3.2)."""
    r_i = p.chamber_diameter / 2.0
    s = r_i / p.diaphragm_outer_radius
    c = (3.0 * (1.0 - p.diaphragm_poisson ** 2) / 16.0) * (1.0 - s * s * (s * s
                                                                          + 4.0 * math.log(s)))
    return math.pi * p.diaphragm_modulus * p.diaphragm_thickness ** 3 / (c * r_i * r_i)


def _reed_frequency(p):
    """Return omega_r of a cantilever reed with added fluid mass, rad/s (MODEL.md §3.6)."""
    inertia = p.reed_width * p.reed_thickness ** 3 / 12.0
    mass_per_length = (p.reed_density * p.reed_width * p.reed_thickness
                       + math.pi / 4.0 * p.oil_density * p.reed_width ** 2)
    return 1.875 ** 2 * math.sqrt(p.reed_modulus * inertia
                                  / (mass_per_length * p.reed_length ** 4))


def derive(p):
    """Return the :class:`Derived` quantities of parameter set ``p``."""
    A_a = _area(p.active_diameter)
    K_a = p.active_modulus * A_a / p.active_length
    m_a = p.active_density * A_a * p.active_length
    A_ch = _area(p.chamber_diameter)
    oil = oil_law(p)
    beta_rest = oil.modulus(p.bias_pressure)  # the oil's stiffness at rest (beta if constant)
    K_ch = beta_rest * A_ch / p.chamber_length
    K_d = _diaphragm_stiffness(p)
    # MODEL.md §3.2: omega_p and c_p with m_p alone, as in the original code.
    omega_p = math.sqrt((K_a + K_ch + K_d + p.preload_stiffness) / p.piston_mass)
    c_p = 2.0 * p.pump_damping_ratio * omega_p * p.piston_mass
    A_o = math.pi * (p.cylinder_bore ** 2 - p.rod_diameter ** 2) / 4.0
    A_port = _area(p.port_diameter)
    A_t = _area(p.tube_diameter)
    A_te = _area(p.exit_diameter)
    A_acc = _area(p.accumulator_diameter)

    def laminar(area):  # R = 8 pi nu / A^2 (Hagen-Poiseuille), MODEL.md §3.7
        return 8.0 * math.pi * p.viscosity / area ** 2

    counts = (p.lumps_port, p.lumps_tube, p.lumps_exit, p.lumps_return)
    areas = (A_port, A_t, A_te, A_o)
    lengths = (p.port_length, p.tube_length, p.exit_length,
               p.cylinder_length - p.dead_length)  # driven side: replaced from x_L per call
    end_losses = (p.bend_loss, p.bend_loss, p.entry_loss, (A_o / A_t) ** 2 * p.entry_loss)
    lump_area, lump_length, lump_end_loss, first, last = [], [], [], [], []
    for n, a, length, k in zip(counts, areas, lengths, end_losses):
        first.append(len(lump_area))
        lump_area += [a] * n
        lump_length += [length / n] * n
        lump_end_loss += [0.0] * (n - 1) + [k]
        last.append(len(lump_area) - 1)
    lump_area = np.array(lump_area)
    return Derived(
        params=p, layout=layout_for(p),
        V_rated=p.rated_voltage, d_A=p.free_strain / p.rated_voltage, L_a=p.active_length,
        f_input_max=(p.input_polynomial_max_frequency if p.input_model == 'polynomial'
                     else math.inf),
        tau=p.input_lag, A_a=A_a, K_a=K_a, m_a=m_a, m_eff=p.piston_mass + m_a / 3.0,
        A_ch=A_ch, L_ch=p.chamber_length, V_ch=A_ch * p.chamber_length, K_ch=K_ch, K_d=K_d,
        K_s=p.preload_stiffness, omega_p=omega_p, c_p=c_p,
        A_o=A_o, L_o=p.cylinder_length, x_L0=p.dead_length,
        stroke=p.cylinder_length - 2.0 * p.dead_length, m_L0=p.shaft_mass,
        F_s=p.static_friction, F_d=p.dynamic_friction, v_min=p.stiction_velocity,
        c_L=p.viscous_friction, mu_seal=p.seal_friction_coefficient,
        stick_hold=p.stick_model == 'hold',
        bp_gain=orifice_gain(p.piston_bypass_diameter, p.oil_density),
        bp_p_cr=LEAK_TRANSITION_PA,
        omega_r=_reed_frequency(p), zeta_r=p.reed_damping, r_min=p.reed_min_opening,
        P_open=p.reed_open_pressure, A_port=A_port, L_port=p.port_length,
        L_port_out=p.discharge_inertance_length, A_t=A_t, L_t=p.tube_length,
        K_v_out=p.discharge_loss, K_v_in=p.intake_loss, K_bend=p.bend_loss,
        K_ec=0.42 * (1.0 - (p.tube_diameter / p.accumulator_diameter) ** 2),
        intake_inertance=p.tube_length / A_t + p.port_length / A_port,
        intake_laminar=laminar(A_t) * p.tube_length + laminar(A_port) * p.port_length,
        rho0=p.oil_density, oil=oil, beta=oil.stability_modulus,
        c_wave=math.sqrt(oil.stability_modulus / p.oil_density), P_b=p.bias_pressure,
        A_acc=A_acc, K_acc=p.gas_stiffness_ratio * beta_rest * A_acc / p.accumulator_length,
        P_floor=p.cavitation_pressure, P_rated=p.pressure_rating,
        lump_area=lump_area, lump_length=np.array(lump_length),
        lump_laminar=8.0 * math.pi * p.viscosity / lump_area,
        lump_end_loss=np.array(lump_end_loss),
        segment_first=tuple(first), pump_lumps=slice(0, first[3]),
        segment_last=tuple(last), segment_length=lengths,
        n_return=p.lumps_return,
        rv_gain=p.return_valve_cd * _area(p.return_valve_diameter) * math.sqrt(
            2.0 / p.oil_density),
        rv_p_cr=p.return_valve_transition_pressure, rv_tau=p.return_valve_lag,
        dv_gain=p.directional_valve_cd * _area(p.directional_valve_diameter) * math.sqrt(
            2.0 / p.oil_density),
        dv_p_cr=p.directional_valve_transition_pressure,
        dv_switch_time=p.directional_valve_switch_time, V_port=p.directional_valve_port_volume,
    )
