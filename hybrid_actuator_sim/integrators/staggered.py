"""
The real-time method: a staggered semi-implicit step in straight-line scalar Python.

One case at a time, every state a Python float local, one pass per step (no stages):

- input lag (§3.1): exact exponential update for the held drive u;
- reeds (§3.6): exact 2x2 transition of the linear reed oscillator for the held r_c,
  then the clamps of MODEL.md §5;
- "kick": the flow-like states (pump and shaft velocity, port mass flows, lump volume flows)
  from the current pressures. Every loss is implicit, in closed form: the quadratic
  ``alpha m + beta |m| m = b`` has the root ``m = 2 b / (alpha + sqrt(alpha^2 + 4 beta |b|))``,
  which is stable however stiff K_v/r becomes as a reed closes, and never flips the sign of
  the flow (the explicit flip is what lets RK4 pump energy into a blocked line);
- stick/slip (§3.5): Karnopp evaluated on the step's state; a velocity that would cross zero
  under Coulomb friction while the force is within +-F_s sticks instead of chattering;
- "drift": positions and pressures from the new flows (symplectic Euler, stable for
  h omega < 2 on the acoustic modes);
- near the far stop, where the driven-side lumps are too short for that, a backward-Euler
  step of their ladder (sub-cycles with a directional valve, whose network couples in).

The density in the lump inertances uses rho(P) to second order in (P - P_b)/beta
(relative error below 1e-5 at the pressures here). Fewer lumps than the reference is the
speed/fidelity setting (MODEL.md §5); ``benchmarks/realtime.py`` measures both.

The step and lump counts are the real-time policy's (``integrators/realtime.py``): the
largest stable step, capped by the set's validated ``realtime_step``. The Terfenol-D sets need
5 us: their net flow is a small difference of reed flows and moves about 1 % per microsecond
of reed-timing error.
"""

import math

import numpy as np

from ..model.commands import CommandLimits
from ..model.derived import input_gains
from ..model.faults import effective_derived
from ..model.state import TRACE_SIGNALS
from ._staggered_kernel import generate_kernel
from .base import FixedStepIntegrator
from .realtime import check_lump_stability

__all__ = ['Staggered']

_TWO_PI = 2.0 * math.pi


def _reed_transition(omega_r, zeta_r, h):
    """
    Return the 2x2 transition exp(A h) of [r - r_c, dr/dt] over h (MODEL.md §3.6, exact).

    In closed form, not scipy's expm: importing scipy.linalg was 0.38 s of every plant
    process's start and 0.24 s of the node's. A = [[0, 1], [-w^2, -2 z w]] = s I + N with
    s = -z w (half the trace) and N traceless, N^2 = q I with q = (z^2 - 1) w^2. So
    exp(A h) = e^(s h) (c I + S N), with c = cosh(sqrt(q) h) and S = sinh(sqrt(q) h) /
    sqrt(q) when overdamped, cos and sin of sqrt(-q) h when underdamped, and c = 1, S = h
    at critical damping.
    """
    w, z = omega_r, zeta_r
    s, q = -z * w, (z * z - 1.0) * w * w
    if q > 0.0:
        c, S = math.cosh(math.sqrt(q) * h), math.sinh(math.sqrt(q) * h) / math.sqrt(q)
    elif q < 0.0:
        c, S = math.cos(math.sqrt(-q) * h), math.sin(math.sqrt(-q) * h) / math.sqrt(-q)
    else:
        c, S = 1.0, h
    e = math.exp(s * h)
    return (e * (c + S * z * w), e * S, -e * S * w * w, e * (c - S * z * w))


class Staggered(FixedStepIntegrator):
    """
    Staggered semi-implicit fixed-step integrator of one case (see module docstring).

    It fills the base's many-step hooks: one call of the generated kernel runs a whole
    ``advance``, with every state a Python float (``y`` is built from them on demand).
    """

    name = 'staggered'
    order = 1
    n_stages = 1
    batched = False
    max_step_s = 20e-6
    realtime = True
    supports_faults = True
    n_cases = 1

    @classmethod
    def check_setup(cls, derived, step_s):
        """Refuse a step the base refuses, or one a lump or port mode is unstable at."""
        super().check_setup(derived, step_s)
        check_lump_stability(derived, step_s)

    def __init__(self, derived, commands, step_s, y0=None):
        self._d_run = derived  # with the faults' air ingress (the oil's beta) folded in
        self._kernels = {}  # (Faults, step) -> compiled loop: set again, it costs nothing
        super().__init__(derived, commands, step_s, y0)
        self._kernel = self._compile(self.faults)

    @property
    def content_derived(self):
        """Return the derived quantities in use, air ingress included."""
        return self._d_run

    def _on_faults(self, faults):
        d_new = effective_derived(self.d, faults)
        if d_new.oil != self._d_run.oil:
            # The oil keeps its content D as beta changes, and its pressure follows
            # (model/oil.py): holding the pressure instead would make or lose oil.
            lay, old, new = self.d.layout, self._d_run.oil, d_new.oil
            oil = [lay.P_ch, lay.P_h, *range(lay.P_lines.start, lay.P_lines.stop)]
            oil += [lay.P_vp, lay.P_vb] if lay.has_directional_valve else []
            for i in oil:
                self._s[i] = float(new.pressure(old.content(self._s[i])))
        self._d_run = d_new
        if faults.return_valve == 'stuck' and self.faults.return_valve != 'stuck':
            self._valve_command = float(self.valve_opening[0])  # frozen where it is
        elif faults.return_valve != 'stuck':
            self._valve_command = float(self.commands.return_valve[0])
        self._kernel = self._compile(faults)

    @property
    def y(self):
        """Return the state, shape (1, n_states)."""
        return np.array(self._s)[None, :]

    @y.setter
    def y(self, value):
        self._s = [float(v) for v in np.asarray(value, dtype=float).reshape(-1)]

    def _on_commands(self, c):
        G_ac, G_dc = input_gains(self.d.params, c.frequency_hz)
        half_V = 0.5 * self.d.V_rated * float(c.amplitude[0])
        self._drive = (half_V * float(G_dc[0]), half_V * float(G_ac[0]),
                       _TWO_PI * float(c.frequency_hz[0]) * self.h)
        self._load = (float(c.force()[0]), self.d.m_L0 + float(c.load_mass_kg[0]))
        if self.faults.return_valve != 'stuck':
            self._valve_command = float(c.return_valve[0])
        self._direction = float(c.direction[0])

    def set_step(self, step_s):
        """
        Go on at the step ``step_s`` [s] from the next step, with the same state and lumps.

        The plant's overload step (``plant/governor.py``): a host too slow for the set's
        step keeps real time at a coarser one. The state carries over as it stands. The
        contents are exact at any step, so no oil is made. The flows sit half a step from
        the pressures, so the switch shifts them by (h' - h)/2 once: a first-order error
        of one step. A step this set is unstable at, or one under which a command in
        effect is no longer resolved, is refused (ValueError) and nothing changes.
        """
        step_s = float(step_s)
        if step_s == self.h:
            return
        self.check_setup(self.d, step_s)
        limits = CommandLimits.of(self.d, step_s)
        limits.commands(self.commands, self.n_cases)  # refuse before anything changes
        t = self.t
        self._take_step(step_s, limits)
        self.nstep = int(round(t / step_s))  # the kernel stamps (nstep + k) h
        self.t = self.nstep * step_s
        self._on_commands(self.commands)  # the phase advance per step
        self._kernel = self._compile(self.faults)

    def _compile(self, faults):
        """Generate and compile the hot loop for this parameter set, step and faults."""
        key = (faults, self.h)
        if key not in self._kernels:
            source, namespace = generate_kernel(
                self._d_run, self.h, _reed_transition(self.d.omega_r, self.d.zeta_r, self.h),
                faults)
            exec(compile(source, f'<staggered kernel {self.d.layout.lumps}>', 'exec'),
                 namespace)
            self._kernels[key] = (source, namespace['kernel'])
        self.kernel_source, kernel = self._kernels[key]
        return kernel

    def _trace_run(self, n_steps, every):
        """
        Run the kernel recording just the trace signals into one flat list.

        The full state and its numpy reshaping cost the node 10 % of a tick.
        """
        trace = []
        self._run(n_steps, every, trace)
        return np.array(trace).reshape(-1, len(TRACE_SIGNALS))

    def _run(self, n_steps, record_every, trace=None):
        u_dc, u_ac, dphase = self._drive
        F_ext, mass = self._load
        state, phase, c_v, spool, k, ts, ys, overflow = self._kernel(
            self._s, n_steps, record_every, self.nstep, float(self.phase[0]), u_dc, u_ac,
            dphase, F_ext, self.h / mass, float(self.valve_opening[0]), self._valve_command,
            float(self.spool[0]), self._direction, trace)
        if overflow or not all(map(math.isfinite, state)):
            # Keep the last good state (this call's start), and say what went wrong: the
            # exception's reason, or the first non-finite component.
            what = f'({overflow})' if overflow else self.d.layout.names()[
                next(i for i, v in enumerate(state) if not math.isfinite(v))]
            self._fail(np.ones(1, dtype=bool), what, 0, (self.nstep + k) * self.h)
            return ts, ys
        self.valve_opening = np.array([c_v])
        self.spool = np.array([spool])
        self._s = state
        self.nstep += k
        self.nfev += k
        self.t = self.nstep * self.h
        self.phase = np.array([math.fmod(phase, _TWO_PI)])
        return ts, ys
