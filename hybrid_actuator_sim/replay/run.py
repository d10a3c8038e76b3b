"""
Replay a log: re-run its command timeline through the model, tick for tick.

The physics of a run depends on the parameter set, the integrator and its step, the tick,
the initial state (the rest state), and the commands with the tick each took effect at,
resets included. A log holds all of it: the ``hybrid_actuator_sim`` metadata record (every
node parameter, the resolved step and lumps among them) and the ``commands`` topic,
stamped with the tick that applied each change, with the count of ``~/reset`` calls. The
plant process takes a command block and a reset at a tick boundary, then integrates the
tick (:mod:`hybrid_actuator_sim.plant.process`); :func:`replay` does the same, in the same
order, with the same :class:`~hybrid_actuator_sim.simulator.ActuatorSimulator`.
"""

import collections
from dataclasses import dataclass, field, replace
import math
from typing import NamedTuple, Optional

import numpy as np

from ..logs.record import RECORD_NAME, run_record
from ..logs.review import fault_states
from ..model.faults import FAULT_FIELDS, Faults
from ..model.parameters import ActuatorParameters, load_preset
from ..sensors import (SENSOR_FAULT_DEFAULTS, SENSORS, NoiseSpec, SensorConfig, SensorSuite,
                       sensor_ranges)
from ..simulator import COMMAND_FIELDS, ActuatorSimulator

__all__ = ['LoggedRun', 'logged_run', 'Event', 'timeline', 'FaultState', 'fault_events',
           'replay', 'Replayed', 'deviations', 'SIGNALS']

#: commands topic names -> simulator command fields (INTERFACE.md order).
COMMAND_NAMES = dict(zip(('drive_frequency', 'drive_amplitude', 'load_force', 'load_mass',
                          'return_valve', 'direction'), COMMAND_FIELDS))
#: Where the log holds each sensor: topic, and the column to read.
_LOGGED_AS = {'shaft_position': ('joint_states', 'position'),
              'shaft_velocity': ('joint_states', 'velocity'),
              'chamber_pressure': ('pressure/chamber', 'fluid_pressure'),
              'manifold_pressure': ('pressure/manifold', 'fluid_pressure'),
              'return_pressure': ('pressure/return', 'fluid_pressure'),
              'accumulator_pressure': ('pressure/accumulator', 'fluid_pressure')}
#: Compared signals, the sensors: name -> (Outputs field, log topic, column).
SIGNALS = {name: (field_, *_LOGGED_AS[name]) for name, (field_, _) in SENSORS.items()}


@dataclass(frozen=True)
class LoggedRun:
    """How a run was set up: everything the physics depends on but the commands."""

    params: ActuatorParameters
    method: str = 'staggered'
    step_s: float = 0.0  # 0: the method's default for the set
    lumps: str = 'realtime'
    tick_s: float = 1e-3
    trace_rate_hz: float = 20000.0
    start_commands: dict = field(default_factory=dict)  # COMMAND_FIELDS -> value
    preset: str = ''
    source: str = 'record'  # or 'preset' (no record: defaults with a given preset)
    sensors: SensorConfig = field(default_factory=SensorConfig)  # noise, seed, delay

    def sensor_suite(self, sim, faulted=False):
        """
        Return the sensors as the node had them (None when they read the truth throughout).

        ``faulted``: a sensor fault is set in the run, so the suite is needed from then on.
        """
        if not (self.sensors.active or faulted):
            return None
        return SensorSuite(self.sensors, self.tick_s,
                           sensor_ranges(sim.derived.stroke, sim.derived.P_rated))

    def simulator(self):
        """Return a simulator set up as the plant was, at rest, with the start commands."""
        sim = ActuatorSimulator(self.params, method=self.method, step_s=self.step_s or None,
                                lumps=self.lumps, tick_s=self.tick_s,
                                trace_rate_hz=self.trace_rate_hz)
        sim.apply_commands(**{**sim.command_values(), **self.start_commands})
        return sim


def logged_run(log, preset=None, overrides=None, method=None):
    """
    Return the :class:`LoggedRun` of ``log``, with a what-if's changes.

    From the log's record; ``preset`` replaces its parameter set (and is required without a
    record), ``overrides`` ({name: value}) change single parameters, ``method`` the
    integrator (its default step then).
    """
    record = run_record(log)
    if record is None and preset is None:
        raise ValueError(f'{log.path} has no {RECORD_NAME} record of the parameters that '
                         'made it; give --preset (and --set) to replay it with a set of your '
                         'choice')
    p = record['parameters'] if record else {}
    if preset is not None:
        params = load_preset(preset)
    else:
        physics = {k[len('physics.'):]: v for k, v in p.items() if k.startswith('physics.')}
        params = ActuatorParameters().with_overrides(**physics)
    if overrides:
        params = params.with_overrides(**overrides)
    run = LoggedRun(
        params=params, method=p.get('integrator.method', 'staggered'),
        step_s=float(p.get('integrator.step_in_use', p.get('integrator.step', 0.0))),
        lumps=p.get('integrator.lumps', 'realtime'),
        tick_s=1.0 / float(p.get('publish_rate', 1000.0)),
        trace_rate_hz=float(p.get('trace.rate', 20000.0)),
        start_commands={'frequency_hz': float(p.get('drive.frequency', 0.0)),
                        'amplitude': float(p.get('drive.amplitude', 0.0)),
                        'load_mass_kg': float(p.get('load.mass', 0.0))},
        preset=preset or p.get('preset', ''), source='preset' if record is None else 'record',
        sensors=_sensor_config(p))
    if preset is not None or (method is not None and method != run.method):
        # Another set or method: its own default step (the logged one may not suit it).
        run = replace(run, method=method or run.method, step_s=0.0)
    return run


def _sensor_config(p):
    """Return the SensorConfig of a record's noise.* and sensors.delay parameters."""
    fields_ = {name: {f: p[f'noise.{name}.{f}'] for f in NoiseSpec.__annotations__
                      if f'noise.{name}.{f}' in p} for name in SENSORS}
    return SensorConfig.from_fields({name: v for name, v in fields_.items() if v},
                                    int(p.get('noise.seed', 0)),
                                    float(p.get('sensors.delay', 0.0)))


class Event(NamedTuple):
    """What changed at a tick's start: the commands in effect, the resets, the step."""

    commands: dict  # COMMAND_FIELDS -> value
    resets: int  # ~/reset calls applied so far
    step_s: Optional[float] = None  # the integrator step in use [s]; None: not logged


def timeline(log, tick_s):
    """
    Return ``{tick: Event}`` from the log's ``commands`` topic.

    Tick k (1-based) ends at k * tick_s; a command stamped there was applied at its start,
    and the tick ran at the ``integrator_step`` logged with it (the plant's overload step
    switches at tick boundaries; logs from before it have none).
    """
    cmd = log.topic('commands')
    if cmd is None or not len(cmd):
        raise ValueError(f'{log.path} has no commands topic: nothing says what the device '
                         'was told, so it cannot be replayed')
    names = cmd.names()
    out = {}
    for t, row in zip(cmd.stamp, cmd['position']):
        values = dict(zip(names, row.tolist()))
        commands = {COMMAND_NAMES[n]: v for n, v in values.items() if n in COMMAND_NAMES}
        step = values.get('integrator_step')
        out[int(round(t / tick_s))] = Event(commands, int(values.get('resets', 0)),
                                            step if step else None)
    return out


class FaultState(NamedTuple):
    """The faults in effect from a tick on: the plant's, and the sensor fault parameters."""

    plant: Faults
    sensors: dict  # SENSOR_FAULT_DEFAULTS names -> value


def fault_events(log, tick_s):
    """
    Return ``{tick: FaultState}`` from the log's ``faults`` topic ({} without one).

    The node publishes every fault.* parameter in effect, stamped with the tick that took
    a change (the plant's at its tick boundary, a sensor's before that tick's readings).
    Logs made before it have only ``/parameter_events``, which a replay cannot place to
    the tick: they replay the sound plant.
    """
    out = {}
    for t, values in fault_states(log):
        plant = Faults(**{f: values[f'fault.{f}'] for f in FAULT_FIELDS})
        out[int(round(t / tick_s))] = FaultState(
            plant, {name: values[name] for name in SENSOR_FAULT_DEFAULTS})
    return out


@dataclass
class Replayed:
    """The replayed outputs, one row per tick: ``t`` [s] and every :data:`SIGNALS` entry."""

    t: np.ndarray
    signals: dict  # name -> array
    ticks: int
    healthy: bool
    message: str = ''
    step_ticks: dict = field(default_factory=dict)  # step [s] -> ticks replayed at it
    steps_refused: int = 0  # logged step switches this set cannot take (a what-if)
    fault_changes: int = 0  # logged fault states taken
    faults_refused: int = 0  # logged physical faults this run cannot take (RK4: a what-if)


def replay(run, events, last_tick, sink=None, progress=None, faults=None):
    """
    Re-run ticks 1..``last_tick`` of ``events`` (:func:`timeline`) with ``run``.

    ``sink(sim, rows, changed, resets, fault_state)``, if given, sees every tick: the
    simulator after it, the trace rows, whether the commands (or a reset) changed at it,
    the resets so far and the FaultState taken at it (None: none). A run with the log's
    own step (``run.step_s`` set) takes each logged step where the plant took it: the
    plant switches before it takes the tick's commands (plant/process.py). ``faults``
    (:func:`fault_events`) are taken at their ticks, after the commands and before a
    reset, as the plant takes them; a sensor fault before the tick's readings.
    """
    faults = faults or {}
    sim = run.simulator()
    faulted = any(s != SENSOR_FAULT_DEFAULTS for _, s in faults.values())
    # The node's sensors, drawing as it drew: same seed, same order, reading only while
    # they can differ from the truth (the node skips them otherwise).
    sensors = run.sensor_suite(sim, faulted)
    resets, refused, faults_refused = 0, 0, 0
    step_ticks = collections.Counter()
    fields_ = [f for f, _, _ in SIGNALS.values()]
    out = np.empty((last_tick, len(fields_)))
    t = np.empty(last_tick)
    for k in range(1, last_tick + 1):
        event = Event(*events[k]) if k in events else None
        changed = event is not None or k == 1
        if event is not None:
            if run.step_s and event.step_s is not None and event.step_s != sim.step_s:
                try:
                    sim.set_step(event.step_s)
                except ValueError:  # a what-if set that is unstable there: keep the step
                    refused += 1
            sim.apply_commands(**event.commands)
        state = faults.get(k)
        if state is not None:
            if state.plant != sim.faults:
                try:
                    sim.set_faults(state.plant)
                except ValueError:  # a what-if method without faults (RK4): sound
                    faults_refused += 1
            if sensors is not None:
                for name, value in state.sensors.items():
                    sensors.set_fault_parameter(name, value)
        if event is not None and event.resets != resets:  # after the commands, as there
            resets = event.resets
            sim.reset()
            if sensors is not None:  # the tick publisher redraws the biases then
                sensors.reset()
        step_ticks[sim.step_s] += 1
        rows = sim.tick()
        o = sim.outputs()
        t[k - 1] = o.t
        out[k - 1] = [getattr(o, f) for f in fields_]
        if sensors is not None and sensors.active:
            read = sensors.measure({name: out[k - 1, i] for i, name in enumerate(SIGNALS)})
            out[k - 1] = [math.nan if read[name] is None else read[name] for name in SIGNALS]
        if sink is not None:
            sink(sim, rows, changed, resets, state)
        if progress is not None and k % 1000 == 0:
            progress(k, last_tick)
    return Replayed(t, {name: out[:, i] for i, name in enumerate(SIGNALS)}, last_tick,
                    sim.healthy, sim.last_error, dict(step_ticks), refused,
                    sum(k <= last_tick for k in faults), faults_refused)


def logged_signals(log):
    """Return ``{signal: (t [s], values)}`` of the log's recorded states."""
    out = {}
    for name, (_, topic_name, column) in SIGNALS.items():
        topic = log.topic(topic_name)
        if topic is None or not len(topic):
            continue
        values = topic[column]
        if values.ndim == 2:  # joint_states: the output shaft's entry
            names = topic.names()
            values = values[:, names.index('output_shaft') if 'output_shaft' in names else 0]
        out[name] = (topic.stamp, values)
    return out


def deviations(log, replayed, tick_s):
    """Return ``{signal: (max |replay - log|, RMS, samples compared)}`` on the logged ticks."""
    out = {}
    for name, (t, values) in logged_signals(log).items():
        k = np.round(t / tick_s).astype(int) - 1
        ok = (k >= 0) & (k < replayed.ticks)
        diff = replayed.signals[name][k[ok]] - values[ok]
        if len(diff):
            out[name] = (float(np.max(np.abs(diff))), float(np.sqrt(np.mean(diff ** 2))),
                         int(len(diff)))
        else:
            out[name] = (math.nan, math.nan, 0)
    return out
