"""
State layout of the actuator model, defined once (MODEL.md §2), and the initial state.

A state vector holds 14 scalar states followed by the line-lump pressures and then the
line-lump volume flows, segment after segment (discharge port, manifold tube, tube exit,
cylinder driven side), and, only when the parameter set has a directional valve (MODEL.md
§7.2), the pressures of its P and B ports last (so every other index is the same).
States are arrays of shape ``(n_states,)`` or, for a batch of independent cases,
``(n_cases, n_states)``; the layout indexes the last axis.
"""

from dataclasses import dataclass

import numpy as np

__all__ = ['SCALAR_STATES', 'SEGMENTS', 'TRACE_SIGNALS', 'StateLayout', 'initial_state',
           'layout_for', 'trace_rows']

#: Scalar states in order, with MODEL.md symbols as names.
SCALAR_STATES = (
    'V',         # drive signal after the input lag [V]
    'x_p',       # pumping-piston displacement into the chamber [m]
    'v_p',       # its velocity [m/s]
    'x_L',       # output-shaft position = driving-side column length [m]
    'v_L',       # output-shaft velocity [m/s]
    'P_acc',     # accumulator pressure [Pa]
    'P_ch',      # pumping-chamber pressure [Pa]
    'P_h',       # driving-side pressure [Pa]
    'm_out',     # discharge port mass flow [kg/s]
    'm_in',      # intake port mass flow [kg/s]
    'r_out',     # discharge reed opening [1]
    'rdot_out',  # its rate [1/s]
    'r_in',      # intake reed opening [1]
    'rdot_in',   # its rate [1/s]
)

#: Line segments in state order (MODEL.md §3.8).
SEGMENTS = ('port', 'tube', 'exit', 'return')

#: Signals of the high-rate trace, in column order (SI units): t simulation time [s], P_l the
#: mean pressure of the driven-side lumps, the rest states of the same name.
TRACE_SIGNALS = ('t', 'x_L', 'v_L', 'P_ch', 'P_h', 'P_l', 'P_acc', 'r_out', 'r_in', 'V')


@dataclass(frozen=True)
class StateLayout:
    """Indices of every state; ``P[seg]`` and ``Q[seg]`` are slices of lump blocks."""

    lumps: tuple  # lumps per segment, in SEGMENTS order
    n_states: int
    P_lines: slice  # all lump pressures
    Q_lines: slice  # all lump flows
    P: dict  # segment name -> slice of its lump pressures
    Q: dict  # segment name -> slice of its lump flows
    P_vp: int = None  # directional-valve P-port pressure (MODEL.md §7.2), None: no valve
    P_vb: int = None  # directional-valve B-port pressure

    @property
    def has_directional_valve(self):
        """Return whether the layout carries the directional valve's port pressures."""
        return self.P_vp is not None

    def __getattr__(self, name):
        # Scalar state indices by name (layout.P_ch == 6); cached on first use.
        try:
            index = SCALAR_STATES.index(name)
        except ValueError:
            raise AttributeError(name) from None
        object.__setattr__(self, name, index)
        return index

    def names(self):
        """Return a name for every state, e.g. ``P_tube[3]``."""
        out = list(SCALAR_STATES)
        for prefix in ('P', 'Q'):
            for seg, n in zip(SEGMENTS, self.lumps):
                out += [f'{prefix}_{seg}[{k}]' for k in range(n)]
        if self.has_directional_valve:
            out += ['P_vp', 'P_vb']
        return out


def layout_for(params):
    """Return the :class:`StateLayout` for a parameter set's lump counts."""
    lumps = (params.lumps_port, params.lumps_tube, params.lumps_exit, params.lumps_return)
    n_scalar = len(SCALAR_STATES)
    n_lumps = sum(lumps)
    P, Q, start = {}, {}, 0
    for seg, n in zip(SEGMENTS, lumps):
        P[seg] = slice(n_scalar + start, n_scalar + start + n)
        Q[seg] = slice(n_scalar + n_lumps + start, n_scalar + n_lumps + start + n)
        start += n
    n_states = n_scalar + 2 * n_lumps
    valve = {}
    if params.directional_valve_diameter > 0.0:
        valve = dict(P_vp=n_states, P_vb=n_states + 1)
        n_states += 2
    return StateLayout(lumps=lumps, n_states=n_states,
                       P_lines=slice(n_scalar, n_scalar + n_lumps),
                       Q_lines=slice(n_scalar + n_lumps, n_scalar + 2 * n_lumps), P=P, Q=Q,
                       **valve)


def initial_state(derived, n_cases=None):
    """
    Return the rest state at the bias pressure (MODEL.md §3.10).

    Everything at rest at P_b, x_L = x_L0, V = 0 and x_p at the static balance of the bias
    pressure on the piston: ``0 = -K_a x_p - P_b A_ch - K_s x_p``.

    Returns
    -------
    y0 : ndarray, shape (n_states,) or (n_cases, n_states)

    """
    layout = layout_for(derived.params)
    y = np.zeros(layout.n_states)
    P_b = derived.P_b
    y[layout.x_p] = -P_b * derived.A_ch / (derived.K_a + derived.K_s)
    y[layout.x_L] = derived.x_L0
    y[[layout.P_acc, layout.P_ch, layout.P_h]] = P_b
    y[layout.P_lines] = P_b
    if layout.has_directional_valve:
        y[[layout.P_vp, layout.P_vb]] = P_b
    if n_cases is None:
        return y
    return np.tile(y, (n_cases, 1))


def trace_rows(layout, t, y):
    """Return :data:`TRACE_SIGNALS` at times ``t`` (n,) of states ``y`` (n, n_states): (n, 10)."""
    P_l = y[:, layout.P['return']].mean(axis=1)
    return np.column_stack([t, y[:, layout.x_L], y[:, layout.v_L], y[:, layout.P_ch],
                            y[:, layout.P_h], P_l, y[:, layout.P_acc], y[:, layout.r_out],
                            y[:, layout.r_in], y[:, layout.V]])
