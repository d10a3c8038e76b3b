"""
Base class of the fixed-step integrators: one contract, the per-step hooks of MODEL.md §5.

Like scipy's ``OdeSolver``, the base owns the bookkeeping and a method fills hooks:

- :meth:`FixedStepIntegrator.check_setup` (class): refuse a step (or lump layout) the
  method cannot run; the base checks the step is positive and within ``max_step_s``;
- ``_step_impl``: one step of a batch of cases. The base's per-step bookkeeping runs around
  it in the reference order: hold the reed commands (from the state at the step's start)
  and the drive (at the step's end), take the step, apply the post-step constraints,
  advance the valves, t and the drive phase, check the state is finite;
- or, for a method that runs many steps in one call (the staggered kernel), ``_run``
  and ``_trace_run`` instead, with ``_on_commands`` to fold the commands it needs.

Commands (one check: :class:`~hybrid_actuator_sim.model.commands.CommandLimits`), status
and failure, ``steps_for``, ``advance``, ``advance_trace`` and ``select`` are the base's.
"""

import math

import numpy as np

from ..model.commands import CommandLimits, Commands
from ..model.conservation import acting_state
from ..model.derived import input_gains
from ..model.dynamics import apply_constraints, held_commands
from ..model.faults import Faults
from ..model.state import initial_state, trace_rows

__all__ = ['FixedStepIntegrator']

_TWO_PI = 2.0 * math.pi


class FixedStepIntegrator:
    """
    Integrate a batch of independent cases of the actuator model at a fixed step.

    Parameters
    ----------
    derived : Derived
        Quantities of the parameter set (:func:`hybrid_actuator_sim.model.derive`).
    commands : Commands
        Operating point per case; its shape sets ``n_cases``.
    step_s : float
        Fixed step h [s].
    y0 : ndarray, shape (n_cases, n_states), optional
        Initial state; default the rest state of MODEL.md §3.10.

    Attributes
    ----------
    t : float
        Simulation time [s].
    y : ndarray, shape (n_cases, n_states)
    phase : ndarray, shape (n_cases,)
        Drive phase [rad], accumulated so a frequency change keeps the drive continuous.
    status : str
        'running' or 'failed'; ``message`` says why a case failed, ``failed`` which.
    nstep, nfev : int
        Steps taken and right-hand-side evaluations (per batch), for benchmarks.

    """

    name = None
    order = None
    n_stages = None
    #: Largest step [s] the method is stable at on the reference sets (for input checks).
    max_step_s = None
    #: Whether one integrator steps many cases at once (numpy batch) or one case.
    batched = True
    #: Step [s] used when none is given (None: the real-time policy's, integrators.realtime).
    default_step_s = None
    #: Whether the real-time policy sets this method's step and lump counts by default.
    realtime = False
    #: Whether the method models the physical faults (docs/FAULTS.md).
    supports_faults = False

    @classmethod
    def check_setup(cls, derived, step_s):
        """Raise ``ValueError`` unless the method can run the set ``derived`` at ``step_s``."""
        if not (isinstance(step_s, (int, float)) and math.isfinite(step_s) and step_s > 0):
            raise ValueError(f'step_s = {step_s!r}: must be a positive number of seconds')
        if cls.max_step_s is not None and step_s > cls.max_step_s:
            raise ValueError(f'step_s = {step_s:g} s: {cls.name} is stable up to '
                             f'{cls.max_step_s:g} s on the reference sets')

    def _take_step(self, step_s, limits):
        """Set the step ``step_s`` [s], its command ``limits``, and what follows from them."""
        self.h = step_s
        self.limits = limits
        # The return valve follows its command with the first-order lag tau_v (exact).
        self._valve_decay = math.exp(-step_s / self.d.rv_tau)
        # The directional spool moves at a constant rate: -1 <-> +1 in T_sw (MODEL.md §7.2).
        self._spool_travel = 2.0 * step_s / self.d.dv_switch_time

    def __init__(self, derived, commands, step_s, y0=None):
        self.check_setup(derived, step_s)
        self.d = derived
        self.t = 0.0
        step_s = float(step_s)
        self._take_step(step_s, CommandLimits.of(derived, step_s))
        n_cases = np.shape(commands.frequency_hz)[0] if np.ndim(commands.frequency_hz) else 1
        if not self.batched and n_cases != 1:
            raise ValueError(f'{self.name} integrates one case; got {n_cases} '
                             '(use rk4 for a batch)')
        if y0 is None:
            y0 = initial_state(derived, n_cases)
        y0 = np.array(y0, dtype=float, ndmin=2)
        n = derived.layout.n_states
        if y0.ndim != 2 or y0.shape != (n_cases, n):
            raise ValueError(f'y0 has shape {y0.shape}: expected ({n_cases}, {n})')
        if not np.all(np.isfinite(y0)):
            raise ValueError('y0 contains non-finite values')
        self.y = y0
        self.phase = np.zeros(n_cases)
        self.valve_opening = np.zeros(n_cases)  # return valve c_v [1], MODEL.md §7.1
        self.spool = np.ones(n_cases)  # directional-valve spool s [1], MODEL.md §7.2
        self.status = 'running'
        self.message = ''
        self.failed = np.zeros(n_cases, dtype=bool)
        self.nstep = 0
        self.nfev = 0
        self.faults = Faults()
        self.set_commands(commands)

    @property
    def n_cases(self):
        """Return the number of cases in the batch."""
        return self.y.shape[0]

    def set_commands(self, commands):
        """Take new commands from the next step on; the drive phase stays continuous."""
        self.commands = self.limits.commands(commands, self.n_cases)
        self._on_commands(self.commands)

    def _on_commands(self, c):
        """Fold the checked commands ``c`` into what the steps read (hook)."""
        self._G_ac, self._G_dc = input_gains(self.d.params, c.frequency_hz)
        self._omega = _TWO_PI * c.frequency_hz
        self._F_ext = c.force()
        self._m_L = c.load_mass_kg

    def set_faults(self, faults):
        """Take the physical ``faults`` (a Faults) from the next step on."""
        if faults.active() and not self.supports_faults:
            raise ValueError(f'the {self.name} method does not model faults (fault.*); the '
                             'real-time method (staggered) does')
        if faults != self.faults:
            self._on_faults(faults)
            self.faults = faults

    def _on_faults(self, faults):
        """Fold new ``faults`` into the steps (hook; ``self.faults`` still the old)."""

    @property
    def content_derived(self):
        """Return the derived quantities the state's oil content is counted with."""
        return self.d

    def steps_for(self, duration_s):
        """Return the whole number of steps nearest to ``duration_s`` seconds."""
        return int(round(duration_s / self.h))

    def step(self):
        """Take one step of size h; on a non-finite state set status 'failed'."""
        self.advance(self.h)

    def advance(self, duration_s, record_every=0):
        """
        Integrate ``duration_s`` seconds (rounded to whole steps); return the samples.

        Every ``record_every``-th state is recorded (0: none). Stops early when the
        integration fails (see ``status``).

        Returns
        -------
        t : ndarray, shape (n_samples,)
            Sample times [s].
        y : ndarray, shape (n_samples, n_cases, n_states)

        """
        ts, ys = self._run(self.steps_for(duration_s), record_every)
        return (np.array(ts, dtype=float),
                np.array(ys, dtype=float).reshape(-1, self.n_cases, self.d.layout.n_states))

    def advance_trace(self, duration_s, every):
        """
        Integrate ``duration_s`` seconds; return the trace of the first case.

        Rows of :data:`~hybrid_actuator_sim.model.state.TRACE_SIGNALS` every ``every``-th
        step, shape (n_samples, len(TRACE_SIGNALS)), with t counted from this integrator's
        start.
        """
        return self._trace_run(self.steps_for(duration_s), every)

    def _run(self, n_steps, record_every):
        """Take ``n_steps`` steps; return lists of the recorded (t, y) (hook)."""
        ts, ys = [], []
        for k in range(1, n_steps + 1):
            self._one_step()
            if record_every and k % record_every == 0:
                ts.append(self.t)
                ys.append(self.y.copy())
            if self.status == 'failed':
                break
        return ts, ys

    def _trace_run(self, n_steps, every):
        """Take ``n_steps`` steps; return the first case's trace rows (hook)."""
        t, y = self.advance(n_steps * self.h, record_every=every)
        return trace_rows(self.d.layout, t, acting_state(y[:, 0, :], self.d))

    def _one_step(self):
        phase_end = self.phase + self._omega * self.h
        held = held_commands(self.y, phase_end, self.commands.amplitude, self._G_ac,
                             self._G_dc, self.d, c_v=self.valve_opening, spool=self.spool)
        y = self._step_impl(self.y, self.h, held)
        apply_constraints(y, self.d, self._F_ext)
        self.y = y
        c = self.commands.return_valve
        self.valve_opening = c + (self.valve_opening - c) * self._valve_decay
        self.spool = np.clip(self.commands.direction, self.spool - self._spool_travel,
                             self.spool + self._spool_travel)
        self.t += self.h
        self.phase = np.mod(phase_end, _TWO_PI)
        self.nstep += 1
        if not np.all(np.isfinite(y)):
            bad = ~np.all(np.isfinite(y), axis=1)
            case = int(np.flatnonzero(bad)[0])
            comp = int(np.flatnonzero(~np.isfinite(y[case]))[0])
            self._fail(bad, self.d.layout.names()[comp], case, self.t)

    def _fail(self, bad, what, case, at):
        """Mark the cases ``bad`` failed; ``what`` (a state, or a reason) went wrong."""
        self.failed |= bad
        self.status = 'failed'
        self.message = (f'non-finite state {what} in case {case} at t = {at:.6g} s '
                        f'(step {self.h:g} s, method {self.name})')

    def select(self, keep):
        """Keep only the cases ``keep`` (index array or mask) in the batch."""
        if not self.batched and not np.asarray(keep).any():
            raise ValueError(f'{self.name} integrates one case: it cannot be removed')
        self.y = self.y[keep]
        self.phase = self.phase[keep]
        self.valve_opening = self.valve_opening[keep]
        self.spool = self.spool[keep]
        self.failed = self.failed[keep]
        c = self.commands
        self.set_commands(Commands(c.frequency_hz[keep], c.amplitude[keep],
                                   c.load_mass_kg[keep], c.external_force_n[keep],
                                   c.return_valve[keep], c.direction[keep]))
        if not np.any(self.failed):
            self.status, self.message = 'running', ''

    def _step_impl(self, y, h, held):
        """Return the state after one step from ``y`` with ``held`` commands (hook)."""
        raise NotImplementedError
