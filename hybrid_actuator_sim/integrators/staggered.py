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

The step is per parameter set (:func:`realtime_step_s`): the largest stable one, capped by
the set's validated ``realtime_step``. The Terfenol-D sets need 5 us: their net flow is a
small difference of reed flows and moves about 1 % per microsecond of reed-timing error.
"""

import math

import numpy as np
from scipy.linalg import expm

from ..model.derived import input_gains
from ..model.state import TRACE_SIGNALS, initial_state
from ._staggered_kernel import generate_kernel
from .base import _as_samples, check_step, resolved_commands

__all__ = ['Staggered', 'check_lump_stability', 'realtime_lumps', 'realtime_step_s',
           'with_lumps']

_TWO_PI = 2.0 * math.pi
#: h omega the real-time lump rule allows on the fixed segments (stable below 2).
_H_OMEGA = 1.6
#: Fixed line segments (MODEL.md §3.8): lump-count field and its segment-length field.
_FIXED_SEGMENTS = (('lumps_port', 'port_length'), ('lumps_tube', 'tube_length'),
                   ('lumps_exit', 'exit_length'))


def _wave_speed(params):
    """Return the oil's acoustic speed c = sqrt(beta/rho0) [m/s]."""
    return math.sqrt(params.bulk_modulus / params.oil_density)


def realtime_lumps(params, step_s):
    """
    Return the lump counts the staggered method can afford at ``step_s`` (a dict).

    The symplectic drift/kick of a lump ladder is stable while h omega < 2, and the
    highest mode of a lump of length L/N is omega ~ 2 c N / L (c = sqrt(beta/rho0)), so each
    fixed segment gets ``N = floor(_H_OMEGA L / (2 c h))`` lumps, at least 1 and at most the
    preset's own. The driven side keeps its own count (implicit near the far stop).
    MODEL.md §5: fewer lumps move the PMN mean velocity little, but the softer Terfenol-D
    fluid needs its lumps - which this rule keeps, since its lower wave speed allows them.
    """
    c = _wave_speed(params)
    out = {name: max(1, min(getattr(params, name),
                            int(_H_OMEGA * getattr(params, length) / (2.0 * c * step_s))))
           for name, length in _FIXED_SEGMENTS}
    out['lumps_return'] = params.lumps_return
    return out


def with_lumps(params, method, step_s, lumps):
    """
    Return ``params`` with the lump counts of the ``lumps`` setting for ``method``.

    'realtime' gives the staggered method what it affords at ``step_s``
    (:func:`realtime_lumps`); 'preset' (and any other method) keeps the set's own.
    """
    if lumps not in ('realtime', 'preset'):
        raise ValueError(f"lumps = {lumps!r}: allowed 'realtime' or 'preset'")
    if method == 'staggered' and lumps == 'realtime':
        return params.with_overrides(**realtime_lumps(params, step_s))
    return params


def check_lump_stability(params, step_s):
    """
    Raise ``ValueError`` if a segment's lumps are too short for the step to be stable.

    Estimated highest mode: omega = 2 c N / L for N > 1 lumps, c / L for a single lump;
    the drift/kick pair needs h omega < 2. The driven side is implicit (or sub-cycled)
    near the far stop instead (see ``_staggered_kernel``), so it is not limited here.
    """
    c = _wave_speed(params)
    omega = _chamber_port_omega(params)
    if omega * step_s >= 2.0:
        raise ValueError(f'bulk_modulus = {params.bulk_modulus:g} Pa: the chamber-port mode '
                         f'({omega:.3g} rad/s) is unstable at a step of {step_s:g} s '
                         f'(h omega = {omega * step_s:.2f} >= 2); use a step below '
                         f'{2.0 / omega:.2g} s (realtime_step_s())')
    omega = _valve_port_omega(params)
    if omega * step_s >= 2.0:
        raise ValueError(f'directional_valve_port_volume = '
                         f'{params.directional_valve_port_volume:g} m^3: the B-port mode '
                         f'({omega:.3g} rad/s) is unstable at a step of {step_s:g} s '
                         f'(h omega = {omega * step_s:.2f} >= 2); use a larger port volume '
                         'or a smaller step')
    for name, length_name in _FIXED_SEGMENTS:
        n = getattr(params, name)
        length = getattr(params, length_name)
        omega = c / length if n == 1 else 2.0 * c * n / length
        if omega * step_s >= 2.0:
            allowed = realtime_lumps(params, step_s)[name]
            raise ValueError(f'{name} = {n}: at a step of {step_s:g} s the staggered method '
                             f'is stable with at most {allowed} lump(s) here (h omega = '
                             f'{omega * step_s:.2f} >= 2); use realtime_lumps() or a smaller '
                             'step')


def _chamber_port_omega(params):
    """
    Return the chamber-port mode [rad/s]: the chamber and first port lump through L_port,out.

    omega^2 = (beta/rho0) (A_port/L_port,out) (1/V_ch + 1/V_port1), the stiffest coupling
    of MODEL.md §5 (about 1.6e5 rad/s on the PMN set); it grows with sqrt(beta).
    """
    a_port = math.pi * params.port_diameter ** 2 / 4.0
    v_ch = math.pi * params.chamber_diameter ** 2 / 4.0 * params.chamber_length
    v_port1 = a_port * params.port_length / params.lumps_port
    return math.sqrt(params.bulk_modulus / params.oil_density * a_port
                     / params.discharge_inertance_length * (1.0 / v_ch + 1.0 / v_port1))


def _valve_port_omega(params):
    """
    Return the stiffest explicit mode a directional valve adds [rad/s] (0 without one).

    The driven side's last lump flow ends in the B-port volume V_port, which the staggered
    step holds through the driven side's sub-cycles: omega^2 = (A_o / (rho0 l)) beta / V_port
    with the shortest lump l = x_L0 / N_return (the shaft at the far stop).
    """
    if params.directional_valve_diameter == 0.0:
        return 0.0
    a_o = math.pi * (params.cylinder_bore ** 2 - params.rod_diameter ** 2) / 4.0
    lump = params.dead_length / params.lumps_return
    return math.sqrt(a_o / (params.oil_density * lump) * params.bulk_modulus
                     / params.directional_valve_port_volume)


def realtime_step_s(params, candidates=(10e-6, 8e-6, 5e-6, 4e-6, 2.5e-6, 2e-6, 1e-6)):
    """
    Return the step [s] the staggered method runs ``params`` at by default.

    The largest candidate that is stable - with the lump counts of :func:`realtime_lumps`
    at that step, the chamber-port (and B-port) mode must keep h omega below ``_H_OMEGA``,
    so a very stiff fluid (a calibration trying a high bulk modulus) gets a smaller step
    instead of a diverging run - and no larger than the set's ``realtime_step``, the step
    its accuracy was validated at against RK4 (0: stability alone). Every candidate
    divides a 1 ms node tick.
    """
    cap = params.realtime_step or math.inf
    for h in candidates:
        if h > cap * (1.0 + 1e-9):
            continue
        trial = params.with_overrides(**realtime_lumps(params, h))
        if max(_chamber_port_omega(trial), _valve_port_omega(trial)) * h < _H_OMEGA:
            return h
    return candidates[-1]


def _reed_transition(omega_r, zeta_r, h):
    """Return the 2x2 transition of [r - r_c, dr/dt] over h (MODEL.md §3.6, exact)."""
    A = np.array([[0.0, 1.0], [-omega_r ** 2, -2.0 * zeta_r * omega_r]])
    return tuple(float(v) for v in expm(A * h).ravel())


class Staggered:
    """
    Staggered semi-implicit fixed-step integrator of one case (see module docstring).

    Same interface as :class:`~hybrid_actuator_sim.integrators.base.FixedStepIntegrator`
    for one case: ``t``, ``y`` (shape (1, n_states)), ``phase``, ``status``, ``message``,
    ``failed``, ``nstep``, ``nfev``, ``set_commands``, ``step``, ``advance``.
    """

    name = 'staggered'
    order = 1
    n_stages = 1
    batched = False
    max_step_s = 20e-6
    default_step_s = 10e-6

    def __init__(self, derived, commands, step_s, y0=None):
        check_step(self, step_s)
        if np.size(commands.frequency_hz) != 1:
            raise ValueError(f'{self.name} integrates one case; got '
                             f'{np.size(commands.frequency_hz)} (use rk4 for a batch)')
        check_lump_stability(derived.params, step_s)
        self.d = derived
        self.h = float(step_s)
        self.t = 0.0
        n = derived.layout.n_states
        y = initial_state(derived) if y0 is None else np.asarray(y0, dtype=float).reshape(-1)
        if y.shape != (n,) or not np.all(np.isfinite(y)):
            raise ValueError(f'y0 must be finite with {n} states')
        self._s = [float(v) for v in y]
        self.phase = np.zeros(1)
        self.valve_opening = np.zeros(1)  # return valve c_v [1], MODEL.md §7.1
        self.spool = np.ones(1)  # directional-valve spool s [1], MODEL.md §7.2
        self.status = 'running'
        self.message = ''
        self.failed = np.zeros(1, dtype=bool)
        self.nstep = 0
        self.nfev = 0
        self._kernel = self._compile()
        self.set_commands(commands)

    n_cases = 1

    @property
    def y(self):
        """Return the state, shape (1, n_states)."""
        return np.array(self._s)[None, :]

    def steps_for(self, duration_s):
        """Return the whole number of steps nearest to ``duration_s`` seconds."""
        return int(round(duration_s / self.h))

    def set_commands(self, commands):
        """Take new commands from the next step on; the drive phase stays continuous."""
        c = resolved_commands(commands, 1, self.h, self.d)
        self.commands = c
        G_ac, G_dc = input_gains(self.d.params, c.frequency_hz)
        half_V = 0.5 * self.d.V_rated * float(c.amplitude[0])
        self._drive = (half_V * float(G_dc[0]), half_V * float(G_ac[0]),
                       _TWO_PI * float(c.frequency_hz[0]) * self.h)
        self._load = (float(c.force()[0]), self.d.m_L0 + float(c.load_mass_kg[0]))
        self._valve_command = float(c.return_valve[0])
        self._direction = float(c.direction[0])

    def select(self, keep):
        """Keep the single case (``keep`` must select it)."""
        if not np.asarray(keep).any():
            raise ValueError('cannot remove the only case of a single-case integrator')

    def _compile(self):
        """Generate and compile the hot loop for this parameter set and step."""
        source, namespace = generate_kernel(
            self.d, self.h, _reed_transition(self.d.omega_r, self.d.zeta_r, self.h))
        exec(compile(source, f'<staggered kernel {self.d.layout.lumps}>', 'exec'), namespace)
        self.kernel_source = source
        return namespace['kernel']

    def step(self):
        """Take one step."""
        self.advance(self.h)

    def advance(self, duration_s, record_every=0):
        """
        Integrate ``duration_s`` seconds (whole steps); return recorded samples.

        Returns ``(t, y)`` with shapes (n_samples,) and (n_samples, 1, n_states), every
        ``record_every``-th step (0: none), as the batch integrators do.
        """
        n_steps = self.steps_for(duration_s)
        ts, ys = self._run(n_steps, record_every)
        return _as_samples(ts, ys, 1, self.d.layout.n_states)

    def advance_trace(self, duration_s, every):
        """
        Integrate ``duration_s`` seconds; return the trace, as the batch integrators do.

        Rows of :data:`~hybrid_actuator_sim.model.state.TRACE_SIGNALS` every ``every``-th
        step, shape (n_samples, 10). The kernel records just these signals into one flat
        list: the full state and its numpy reshaping cost the node 10 % of a tick.
        """
        trace = []
        self._run(self.steps_for(duration_s), every, trace)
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
            at = (self.nstep + k) * self.h
            self._fail(f'({overflow})' if overflow else self.d.layout.names()[
                next(i for i, v in enumerate(state) if not math.isfinite(v))], at)
            return ts, ys
        self.valve_opening = np.array([c_v])
        self.spool = np.array([spool])
        self._s = state
        self.nstep += k
        self.nfev += k
        self.t = self.nstep * self.h
        self.phase = np.array([math.fmod(phase, _TWO_PI)])
        return ts, ys

    def _fail(self, what, at):
        self.failed[:] = True
        self.status = 'failed'
        self.message = (f'non-finite state {what} at t = {at:.6g} s (step {self.h:g} s, '
                        f'method {self.name})')
