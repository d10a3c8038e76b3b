"""
The oil's mass balance and the cavitation floor (MODEL.md §5b), defined once.

The circuit is closed: the pump chamber, the line lumps, both cylinder sides, the valve
ports and the accumulator exchange oil and nothing else, so its total mass must stay what
it was at the start. :func:`oil_content` is that mass divided by rho0 [m^3], read from a
state; ``integrators/staggered`` moves exactly this content between volumes, so its
balance closes to round-off:

- every oil volume V at P holds V D(y), D = rho/rho0 = (2 + y)/(2 - y), y = (P - P_b)/beta:
  the [1/1] Pade form of MODEL.md §3's rho0 exp(y), whose tangent modulus beta (1 - y^2/4)
  is §3's beta to 1e-4 at the pressures here. Its inverse, P = P_b + 2 beta (D - 1)/(D + 1),
  costs one division, so the method can carry D and add contents exactly. With entrained
  air (MODEL.md §7.3) D is the mixture's, in closed form both ways (model/oil.py);
- the accumulator holds its oil volume A_acc^2 P_acc / K_acc above the rest charge (§3.9).

Flows between volumes are contents per second (mass flow / rho0), so a flow that leaves
one volume enters the next unchanged. (MODEL.md §3 passes one volume flow between lumps of
different density, which makes or loses mass in proportion to the pressure drop: the
reference RK4 integrates §3 as written.)

A pressure state below the cavitation floor P_cav is content short of filling its volume:
a vapour cavity of V (P_cav - P)/beta. Flows and forces see the floor
(:func:`acting_state`); the cavity fills again before the pressure rises.
"""

import numpy as np

__all__ = ['acting_state', 'oil_content', 'pressure_indices', 'pump_side_content']


def pressure_indices(layout):
    """Return the state indices of every pressure (chamber, P_h, P_acc, lumps, valve)."""
    idx = [layout.P_ch, layout.P_h, layout.P_acc]
    idx += list(range(layout.P_lines.start, layout.P_lines.stop))
    if layout.has_directional_valve:
        idx += [layout.P_vp, layout.P_vb]
    return np.array(idx)


def acting_state(y, d):
    """Return a copy of state(s) ``y`` with every pressure at least the cavitation floor."""
    y = np.array(y, dtype=float)
    idx = pressure_indices(d.layout)
    y[..., idx] = np.maximum(y[..., idx], d.P_floor)
    return y


def _content(d, P, V):
    """Return the oil content [m^3] of volume(s) ``V`` [m^3] at pressure(s) ``P`` [Pa]."""
    return V * d.oil.content(P)


def pump_side_content(y, d):
    """
    Return the oil of the pump side, mass / rho0 [m^3]: chamber, fixed lumps, driving side.

    What the two reeds and the piston enclose: with both reeds shut, the return valve
    shut and no flow past the piston, this content is fixed, however the oil moves inside
    (docs/CONSERVATION.md). A directional valve's ports (§7.2) are not in it.
    """
    lay = d.layout
    y = np.asarray(y, dtype=float)
    total = _content(d, y[..., lay.P_ch], d.A_ch * (d.L_ch - y[..., lay.x_p]))
    total = total + _content(d, y[..., lay.P_h], d.A_o * y[..., lay.x_L])
    pump = d.pump_lumps
    fixed = d.lump_area[pump] * d.lump_length[pump]
    return total + np.sum(_content(d, y[..., lay.P_lines][..., pump], fixed), axis=-1)


def oil_content(y, d):
    """
    Return the oil in the circuit, mass / rho0 [m^3], of state(s) ``y`` (module text).

    Only differences in time mean something: the accumulator's rest charge is left out.
    """
    lay = d.layout
    y = np.asarray(y, dtype=float)
    total = pump_side_content(y, d)
    first_return = d.segment_first[3]
    V_return = np.asarray(d.A_o * (d.L_o - y[..., lay.x_L]) / d.n_return)
    total = total + np.sum(_content(d, y[..., lay.P_lines][..., first_return:],
                                    V_return[..., None]), axis=-1)
    if lay.has_directional_valve:
        total = total + _content(d, y[..., lay.P_vp], d.V_port) + _content(
            d, y[..., lay.P_vb], d.V_port)
    return total + d.A_acc ** 2 / d.K_acc * y[..., lay.P_acc]
