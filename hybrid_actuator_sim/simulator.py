"""
The actuator as a virtual device: commands in, ticks of integration, named outputs.

This is what the ROS node drives, with no ROS in it: it validates commands (a bad one
raises ``ValueError`` naming the input and its range, and the last good command stays),
integrates one tick at a time in sub-steps, keeps the drive phase continuous across
frequency changes, stops the drive when the integration diverges, and computes the
quantities a controller reads (shaft position from the retracted stop, hydraulic force,
pressures, reed openings) from the state.
"""

from dataclasses import dataclass, fields
import math

import numpy as np

from .integrators import RunSpec
from .model.commands import COMMAND_FIELDS, CommandLimits, Commands
from .model.conservation import acting_state, oil_content
from .model.faults import Faults
from .model.state import TRACE_SIGNALS, trace_rows

__all__ = ['TRACE_SIGNALS', 'Outputs', 'OUTPUT_FIELDS', 'COMMAND_FIELDS', 'CommandLimits',
           'ActuatorSimulator', 'MASS_BALANCE_LIMIT', 'MONITORED_PRESSURES']

#: Relative oil mass-balance error past which the staggered integration is reported broken:
#: it closes to about 1e-13 (model/conservation.py), so anything near this is a defect.
MASS_BALANCE_LIMIT = 1e-6
#: The pressures checked against the hydraulics' rating, as Outputs fields.
MONITORED_PRESSURES = ('P_ch', 'P_h', 'P_l', 'P_acc')
_TRACE_PRESSURE_COLUMNS = tuple(TRACE_SIGNALS.index(name) for name in MONITORED_PRESSURES)


@dataclass(frozen=True)
class Outputs:
    """What the device reports at one instant (SI units)."""

    t: float  # simulation time [s]
    shaft_position: float  # x_L - x_L0, from the retracted stop [m]
    shaft_velocity: float  # [m/s]
    hydraulic_force: float  # (P_h - P_l1) A_o [N]
    piston_position: float  # x_p [m]
    piston_velocity: float  # [m/s]
    material_force: float  # K_a (x_free - x_p), force on the active material [N]
    P_ch: float  # [Pa]
    P_h: float  # manifold (driving side) [Pa]
    P_l: float  # driven side, mean of its lumps [Pa]
    P_acc: float  # [Pa]
    r_out: float  # discharge reed opening [1]
    rdot_out: float  # [1/s]
    r_in: float  # intake reed opening [1]
    rdot_in: float  # [1/s]
    return_valve: float  # opening c_v of the return valve [1]
    return_valve_rate: float  # its rate [1/s]
    directional_valve: float  # spool position s of the directional valve [1], +1 extends
    directional_valve_rate: float  # its rate [1/s] (constant while switching over)
    P_vp: float  # directional valve P port [Pa] (P_h without a directional valve)
    P_vb: float  # directional valve B port [Pa] (P_acc without one)


#: The Outputs fields in order (a plant process ships them as one row of floats).
OUTPUT_FIELDS = tuple(f.name for f in fields(Outputs))


def _whole(ratio):
    """Return ``ratio`` as a whole number (>= 1) if it is one to round-off, else 0."""
    n = round(ratio)
    return int(n) if n >= 1 and abs(ratio - n) < 1e-6 else 0


class ActuatorSimulator:
    """
    One actuator stepped in ticks.

    Parameters
    ----------
    params : ActuatorParameters
    method : str
        Integrator name (``staggered`` for real time, ``rk4`` for the reference).
    step_s : float, optional
        Integrator step [s]; default (None or 0): for ``staggered`` the set's real-time
        step (``realtime_step_s``: stable, and validated for accuracy), else the method's own.
    lumps : {'realtime', 'preset'}
        'realtime' replaces the lump counts by what the staggered method affords at its
        step (``realtime_lumps``); 'preset' keeps the parameter set's own.
    tick_s : float
        Duration of one tick [s] (1/publish_rate); a whole number of steps.
    trace_rate_hz : float
        Sample rate of the tick's high-rate trace [Hz] (0: no trace); rounded to a whole
        number of steps per sample.

    """

    def __init__(self, params, method='staggered', step_s=None, lumps='realtime',
                 tick_s=1e-3, trace_rate_hz=0.0):
        run = RunSpec.of(params, method, step_s, lumps)
        step_s = run.step_s
        n = _whole(tick_s / step_s)
        if not n:
            raise ValueError(f'tick {tick_s:g} s must be a whole number of steps of '
                             f'{step_s:g} s')
        self.run = run
        self.params = run.params
        self.derived = run.derived
        self.method = method
        self.step_s = step_s
        self.tick_s = float(tick_s)
        self.steps_per_tick = n
        if trace_rate_hz < 0:
            raise ValueError(f'trace rate = {trace_rate_hz!r} Hz: must be >= 0')
        self.trace_rate_hz = float(trace_rate_hz)
        self.trace_every = self.trace_steps(step_s)
        self.limits = CommandLimits.of(self.derived, step_s, device=True)
        self._commands = Commands.make(0.0, 0.0, n_cases=1)
        self.faults = Faults()
        self.last_error = ''
        self.ticks = 0
        self.reset()

    # --- commands -------------------------------------------------------------------
    @property
    def max_frequency_hz(self):
        """Return the highest drive frequency accepted [Hz]: the step's or the input's."""
        return self.limits.top_frequency_hz

    @property
    def commands(self):
        """Return the current :class:`Commands` (one case)."""
        return self._commands

    def set_frequency(self, frequency_hz):
        """Set the pumping frequency f [Hz], 0 stops the drive; effective next tick."""
        self.apply_commands(frequency_hz=self.limits.frequency(frequency_hz))

    def set_amplitude(self, amplitude):
        """Set the drive amplitude a, a fraction of the rated drive in [0, 1]."""
        self.apply_commands(amplitude=self.limits.amplitude(amplitude))

    def set_force(self, force_n):
        """Set the external force on the shaft [N], positive opposes extension."""
        self.apply_commands(external_force_n=self.limits.force(force_n))

    def set_load_mass(self, mass_kg):
        """Set the hung load mass m_L [kg] (adds m_L to the moving mass and m_L g)."""
        self.apply_commands(load_mass_kg=self.limits.load_mass(mass_kg))

    def set_return_valve(self, opening):
        """Command the return valve (MODEL.md §7.1) opening c in [0, 1]; 0 closes it."""
        self.apply_commands(return_valve=self.limits.return_valve(opening))

    @property
    def has_directional_valve(self):
        """Return whether the parameter set has a directional valve (MODEL.md §7.2)."""
        return self.limits.has_directional_valve

    def set_direction(self, direction):
        """Command the directional valve (MODEL.md §7.2): +1 extend, -1 retract."""
        self.apply_commands(direction=self.limits.direction(direction))

    def command_values(self):
        """Return the commands in effect as ``{COMMAND_FIELDS name: value}``."""
        return {name: float(getattr(self._commands, name)[0]) for name in COMMAND_FIELDS}

    def apply_commands(self, **changes):
        """
        Take the given commands (COMMAND_FIELDS names, already validated) from the next tick.

        The setters validate one input each; this is what they, and a plant process taking
        a whole validated command record, call. Values already in effect change nothing (a
        controller re-sends its commands at its rate), so they are not taken again.
        """
        current = self.command_values()
        values = {**current, **changes}
        if values == current:
            return
        # The integrator's limits are the one check (its step's frequency limit included);
        # a plant applies commands up to every tick, so they are not checked twice.
        self.integrator.set_commands(Commands(**{k: np.array([float(v)])
                                                 for k, v in values.items()}))
        self._commands = self.integrator.commands

    def set_faults(self, faults):
        """
        Take the physical ``faults`` (docs/FAULTS.md) from the next tick on; they last.

        A reset keeps them: the hardware is still broken. ``Faults()`` clears them all.
        """
        self.integrator.set_faults(faults)
        self.faults = faults

    # --- stepping -------------------------------------------------------------------
    def set_step(self, step_s):
        """
        Integrate at the step ``step_s`` [s] from the next tick on (the overload step).

        See ``plant/governor.py``. ``step_s`` must keep the tick a whole number of steps.
        The trace keeps its rate to the nearest whole step (:meth:`trace_steps`), as at the
        start. The lumps stay those in use, and it must be stable with them. A reset keeps
        the step. Refused with a ValueError naming the step; nothing changes then.
        """
        step_s = float(step_s)
        if step_s == self.step_s:
            return
        if self.method != 'staggered':
            raise ValueError(f'step {step_s:g} s: only the staggered method changes its step '
                             f'in a run (method {self.method})')
        steps = _whole(self.tick_s / step_s)
        if not steps:
            raise ValueError(f'step {step_s:g} s: the tick ({self.tick_s:g} s) must be a '
                             'whole number of steps')
        self.integrator.set_step(step_s)
        self.step_s, self.steps_per_tick = step_s, steps
        self.trace_every = self.trace_steps(step_s)

    def trace_steps(self, step_s):
        """Return the steps of ``step_s`` [s] per trace row, nearest the rate (0: no trace)."""
        return max(1, int(round(1.0 / (self.trace_rate_hz * step_s)))) \
            if self.trace_rate_hz else 0

    def trace_rows_per_tick(self, step_s=None):
        """Return the most trace rows a tick at ``step_s`` [s] (default: the step) gives."""
        step_s = step_s or self.step_s
        every = self.trace_steps(step_s)
        return -(-round(self.tick_s / step_s) // every) + 1 if every else 0

    @property
    def t(self):
        """Return the simulation time [s]."""
        return self._t_offset + self.integrator.t

    @property
    def healthy(self):
        """Return whether the integration is running (not diverged)."""
        return self.integrator.status == 'running'

    def tick(self):
        """
        Integrate one tick; return ``trace`` rows (n, len(TRACE_SIGNALS)) or None.

        If the integration diverges the drive is stopped and the state is kept as it was
        at the start of the tick; ``healthy`` turns false until :meth:`reset`.
        """
        self.ticks += 1
        if not self.healthy:
            self._t_offset += self.tick_s  # time goes on; the device is halted
            return None
        before = self.integrator.y[0].copy()
        t_before = self.t
        if self.trace_every:
            rows = self.integrator.advance_trace(self.tick_s, self.trace_every)
            rows[:, 0] += self._t_offset  # the integrator counts from the last reset
        else:
            self.integrator.advance(self.tick_s)
            rows = None
        if not self.healthy:
            self.last_error = self.integrator.message
            self._halted_state = before
            self._t_offset += t_before + self.tick_s - self.t  # this tick's time passes too
            self.apply_commands(amplitude=0.0)
            return None
        self._track_peaks(rows)
        return rows

    # --- monitors -------------------------------------------------------------------
    @property
    def mass_balance_error(self):
        """
        Return the oil mass made (+) or lost (-) since the last reset, relative [1].

        The circuit is closed (model/conservation.py): no oil crosses its boundary, so the
        integrated net inflow is zero and the balance is the stored content now against at
        the reset, over the circuit's oil volume at rest.
        """
        y = self.integrator.y[0] if self._halted_state is None else self._halted_state
        content = oil_content(y, self.integrator.content_derived)  # air ingress: its beta
        return float((content - self._content0) / self._oil_volume)

    def take_peak_pressures(self):
        """Return ``{name: peak [Pa]}`` of MONITORED_PRESSURES since the last call."""
        peaks, self._peaks = self._peaks, {}
        return peaks

    @property
    def mass_balance_limit(self):
        """
        Return the relative mass-balance error past which the integration is broken [1].

        MASS_BALANCE_LIMIT for ``staggered``, which closes to round-off; no limit (inf) for
        the RK4 reference, which integrates MODEL.md §3 as written and is not conservative.
        """
        return MASS_BALANCE_LIMIT if self.method == 'staggered' else math.inf

    def _track_peaks(self, rows):
        if rows is None or not len(rows):  # no trace: the tick's end state, as a trace row
            rows = trace_rows(self.derived.layout, [self.t],
                              acting_state(self.integrator.y, self.derived))
        top = rows[:, _TRACE_PRESSURE_COLUMNS].max(axis=0)
        for name, value in zip(MONITORED_PRESSURES, top):
            if value > self._peaks.get(name, -math.inf):
                self._peaks[name] = float(value)

    def reset(self):
        """Return to the rest state of MODEL.md §3.10; time and commands carry on."""
        t = getattr(self, 'integrator', None)
        self._t_offset = 0.0 if t is None else self.t
        self.integrator = self.run.integrator(self._commands)
        self.integrator.set_faults(self.faults)
        if self.step_s != self.run.step_s:  # the overload step holds through a reset
            self.integrator.set_step(self.step_s)
        self._halted_state = None
        self.last_error = ''
        y0 = self.integrator.y[0]
        self._content0 = oil_content(y0, self.derived)
        self._oil_volume = self._content0 - self.derived.A_acc ** 2 / self.derived.K_acc \
            * y0[self.derived.layout.P_acc]
        self._peaks = {}

    # --- outputs --------------------------------------------------------------------
    def outputs(self):
        """Return the :class:`Outputs` at the current time."""
        d = self.derived
        lay = d.layout
        y = self.integrator.y[0] if self._halted_state is None else self._halted_state
        # A cavitating volume reports the floor, not its content; a list indexes cheaply.
        y = acting_state(y, d).tolist()
        P_ret = y[lay.P['return']]
        x_free = d.d_A * y[lay.V] * d.L_a
        c_v = float(self.integrator.valve_opening[0])
        spool = float(self.integrator.spool[0])
        spool_target = float(self._commands.direction[0])
        spool_rate = 0.0 if spool == spool_target else \
            math.copysign(2.0 / d.dv_switch_time, spool_target - spool)
        valve = lay.has_directional_valve
        return Outputs(
            t=self.t,
            shaft_position=float(y[lay.x_L] - d.x_L0), shaft_velocity=float(y[lay.v_L]),
            hydraulic_force=float((y[lay.P_h] - P_ret[0]) * d.A_o),
            piston_position=float(y[lay.x_p]), piston_velocity=float(y[lay.v_p]),
            material_force=float(d.K_a * (x_free - y[lay.x_p])),
            P_ch=float(y[lay.P_ch]), P_h=float(y[lay.P_h]), P_l=sum(P_ret) / len(P_ret),
            P_acc=float(y[lay.P_acc]), r_out=float(y[lay.r_out]),
            rdot_out=float(y[lay.rdot_out]), r_in=float(y[lay.r_in]),
            rdot_in=float(y[lay.rdot_in]), return_valve=c_v,
            return_valve_rate=(float(self._commands.return_valve[0]) - c_v) / d.rv_tau,
            directional_valve=spool, directional_valve_rate=spool_rate,
            P_vp=float(y[lay.P_vp] if valve else y[lay.P_h]),
            P_vb=float(y[lay.P_vb] if valve else y[lay.P_acc]))
