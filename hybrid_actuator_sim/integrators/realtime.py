"""
The real-time policy: the step and lump counts the staggered method runs a set at.

Everything here works from :class:`~hybrid_actuator_sim.model.derived.Derived`: the wave
speed c = sqrt(beta/rho0), segment lengths, areas and volumes come from ``derive()``, never
recomputed from the raw parameters.

The symplectic drift/kick of the staggered step is stable while h omega < 2 on every
explicit mode (MODEL.md §5). Two kinds of mode bound it:

- a lump ladder: the highest mode of a lump of length L/N is omega ~ 2 c N / L, so the
  fixed segments get as many lumps as the step affords (:func:`realtime_lumps`);
- the chamber-port and directional-valve B-port couplings, which do not depend on the lump
  counts much and so bound the step itself (:func:`realtime_step_s`).

The driven side is implicit (or sub-cycled) near the far stop, so it is not limited here.
"""

import math

from ..model.derived import derive

__all__ = ['H_OMEGA', 'check_lump_stability', 'realtime_lumps', 'realtime_step_s',
           'STEP_CANDIDATES_S']

#: h omega the real-time rule allows on the explicit modes (stable below 2).
H_OMEGA = 1.6
#: Steps [s] the real-time rule chooses from, largest first; each divides a 1 ms tick.
STEP_CANDIDATES_S = (10e-6, 8e-6, 6.25e-6, 5e-6, 4e-6, 2.5e-6, 2e-6, 1e-6)
#: Fixed line segments (MODEL.md §3.8): lump-count field, index in Derived's segments.
_FIXED_SEGMENTS = (('lumps_port', 0), ('lumps_tube', 1), ('lumps_exit', 2))


def realtime_lumps(d, step_s):
    """
    Return the lump counts the staggered method can afford at ``step_s`` (a dict).

    Each fixed segment gets ``N = floor(H_OMEGA L / (2 c h))`` lumps, at least 1 and at
    most the preset's own. The driven side keeps its own count (implicit near the far
    stop). MODEL.md §5: fewer lumps move the PMN mean velocity little, but the softer
    Terfenol-D fluid needs its lumps - which this rule keeps, since its lower wave speed
    allows them.
    """
    out = {name: max(1, min(getattr(d.params, name),
                            int(H_OMEGA * d.segment_length[i] / (2.0 * d.c_wave * step_s))))
           for name, i in _FIXED_SEGMENTS}
    out['lumps_return'] = d.n_return
    return out


def chamber_port_omega(d):
    """
    Return the chamber-port mode [rad/s]: the chamber and first port lump through L_port,out.

    omega^2 = c^2 (A_port/L_port,out) (1/V_ch + 1/V_port1), the stiffest coupling of
    MODEL.md §5 (about 1.6e5 rad/s on the PMN set); it grows with sqrt(beta).
    """
    v_port1 = d.A_port * float(d.lump_length[d.segment_first[0]])
    return d.c_wave * math.sqrt(d.A_port / d.L_port_out * (1.0 / d.V_ch + 1.0 / v_port1))


def valve_port_omega(d):
    """
    Return the stiffest explicit mode a directional valve adds [rad/s] (0 without one).

    The driven side's last lump flow ends in the B-port volume V_port, which the staggered
    step holds through the driven side's sub-cycles: omega^2 = (A_o / (rho0 l)) beta / V_port
    with the shortest lump l = x_L0 / N_return (the shaft at the far stop).
    """
    if not d.layout.has_directional_valve:
        return 0.0
    lump = d.x_L0 / d.n_return
    return math.sqrt(d.A_o / (d.rho0 * lump) * d.beta / d.V_port)


def realtime_step_s(d, candidates=STEP_CANDIDATES_S):
    """
    Return the step [s] the staggered method runs the set ``d`` at by default.

    The largest candidate that is stable - with the lump counts of :func:`realtime_lumps`
    at that step, the chamber-port (and B-port) mode must keep h omega below ``H_OMEGA``,
    so a very stiff fluid (a calibration trying a high bulk modulus) gets a smaller step
    instead of a diverging run - and no larger than the set's ``realtime_step``, the step
    its accuracy was validated at against RK4 (0: stability alone).
    """
    cap = d.params.realtime_step or math.inf
    for h in candidates:
        if h > cap * (1.0 + 1e-9):
            continue
        trial = derive(d.params.with_overrides(**realtime_lumps(d, h)))
        if max(chamber_port_omega(trial), valve_port_omega(trial)) * h < H_OMEGA:
            return h
    return candidates[-1]


def check_lump_stability(d, step_s):
    """
    Raise ``ValueError`` if a mode of the set ``d`` is unstable at ``step_s``.

    Estimated highest lump mode: omega = 2 c N / L for N > 1 lumps, c / L for a single
    lump; the chamber-port and B-port modes as above. Each needs h omega < 2.
    """
    omega = chamber_port_omega(d)
    if omega * step_s >= 2.0:
        raise ValueError(f'bulk_modulus = {d.beta:g} Pa: the chamber-port mode '
                         f'({omega:.3g} rad/s) is unstable at a step of {step_s:g} s '
                         f'(h omega = {omega * step_s:.2f} >= 2); use a step below '
                         f'{2.0 / omega:.2g} s (realtime_step_s())')
    omega = valve_port_omega(d)
    if omega * step_s >= 2.0:
        raise ValueError(f'directional_valve_port_volume = {d.V_port:g} m^3: the B-port mode '
                         f'({omega:.3g} rad/s) is unstable at a step of {step_s:g} s '
                         f'(h omega = {omega * step_s:.2f} >= 2); use a larger port volume '
                         'or a smaller step')
    for name, i in _FIXED_SEGMENTS:
        n = getattr(d.params, name)
        length = d.segment_length[i]
        omega = d.c_wave / length if n == 1 else 2.0 * d.c_wave * n / length
        if omega * step_s >= 2.0:
            allowed = realtime_lumps(d, step_s)[name]
            raise ValueError(f'{name} = {n}: at a step of {step_s:g} s the staggered method '
                             f'is stable with at most {allowed} lump(s) here (h omega = '
                             f'{omega * step_s:.2f} >= 2); use realtime_lumps() or a smaller '
                             'step')
