"""
What happened in a run: constant-command segments, where the shaft was, how fast it went.

The segments come from the node's ``commands`` topic, stamped with the tick that applied
each change, so a segment runs from one change to the next (the last to the end of the
log). Within a segment each ``joint_states`` sample is at the far stop, at the retracted
stop, still (mid-stroke, not moving), or moving; the end stops come from the node's
``stroke_m`` diagnostic (or, in older logs, the highest position the shaft rested at).

The shaft's velocity at the state rate is mostly the intra-cycle motion of the pumping
(±600 mm/s at 600 Hz, aliased by a 1 kHz sampling). What a user means by the speed is its
mean over whole pumping cycles: the displacement over an integer number of cycles divided
by their duration, read from the high-rate ``trace`` where it was recorded.
"""

from dataclasses import dataclass, field
import math

from dataclasses import fields

import numpy as np

from ..model.faults import Faults
from ..sensors import SENSOR_FAULT_DEFAULTS

__all__ = ['COMMAND_LABELS', 'Shaft', 'Segment', 'shaft', 'command_timeline', 'segments',
           'cycle_averaged_velocity', 'trace_columns', 'representative_window',
           'peak_pressures', 'at_sim_time', 'fault_states', 'fault_timeline', 'FAULT_DEFAULTS',
           'INPUT_COMMANDS', 'PRESSURES', 'PLANT_COUNTERS', 'plant_timing', 'plant_timing_text']

#: Pressure topics under ``pressure/``.
PRESSURES = ('chamber', 'manifold', 'return', 'accumulator')
#: How a change of each command is labelled on plots and in the summary.
COMMAND_LABELS = {
    'drive_frequency': lambda v: f'{v:g} Hz',
    'drive_amplitude': lambda v: f'amplitude {v:g}',
    'load_force': lambda v: f'{v:+g} N',
    'load_mass': lambda v: f'{v:g} kg',
    'return_valve': lambda v: f'return {v:.1f}',
    'direction': lambda v: f'direction {v:+g}',
    'resets': lambda v: 'reset',
}
#: Each input topic of the node, and its entry in ``commands``.
INPUT_COMMANDS = {'drive/frequency': 'drive_frequency', 'drive/amplitude': 'drive_amplitude',
                  'load/force': 'load_force', 'valve/return': 'return_valve',
                  'valve/direction': 'direction'}
STOP_TOLERANCE_M = 1e-5  # a sample this close to an end stop is at it
STILL_WINDOW_S = 0.02  # displacement window of the still test
STILL_DISPLACEMENT_M = 1e-6  # less than this over the window: still (50 um/s)
_SIGNIFICANT_S = 0.01  # a state held for less than this does not make a segment mixed
_STATES = ('moving', 'far', 'retracted', 'still')
_STATE_NAMES = {'moving': 'moving', 'far': 'at the far stop',
                'retracted': 'at the retracted stop', 'still': 'still (mid-stroke)'}


@dataclass
class Shaft:
    """The output shaft: state-rate samples and, where recorded, the high-rate trace."""

    t: np.ndarray  # [s] simulation time of each joint_states sample
    x: np.ndarray  # [m] position from the retracted stop
    v: np.ndarray  # [m/s]
    stroke_m: float  # travel between the stops [m] (NaN if not known)
    fine_t: np.ndarray  # [s] the trace's sample times (or t)
    fine_x: np.ndarray  # [m] position at them, from the retracted stop (or x)


def trace_columns(log):
    """Return the trace's columns {label: array} over all its sub-samples (or {})."""
    tr = log.topic('trace')
    if tr is None or not len(tr) or 'data' not in tr or tr['data'].dtype == object:
        return {}
    labels = tr['layout.dim[1].label'][0].split(',')
    rows = tr['data'].reshape(-1, len(labels))
    return {name: rows[:, i] for i, name in enumerate(labels)}


def _diagnostic(log, key):
    diag = log.topic('diagnostics')
    if diag is None:
        return None
    i = 0
    while f'status[0].values[{i}].key' in diag:
        keys = diag[f'status[0].values[{i}].key']
        if len(keys) and keys[-1] == key:
            return diag[f'status[0].values[{i}].value'][-1]
        i += 1
    return None


#: The plant's counters in /diagnostics that say how it kept its time: ticks, dropped
#: ticks, messages the ROS side did not publish, and the overload step with its ticks.
PLANT_COUNTERS = ('ticks', 'dropped_ticks', 'lost_messages', 'overload_step_s',
                  'overload_ticks')


def plant_timing(log):
    """Return the PLANT_COUNTERS of the log's last /diagnostics, as floats ({}: none)."""
    values = {key: _diagnostic(log, key) for key in PLANT_COUNTERS}
    return {key: float(v) for key, v in values.items() if v is not None}


def plant_timing_text(plant):
    """Return the line of how the plant kept its time (``plant_timing``'s dict)."""
    if 'ticks' not in plant:
        return 'plant: its time not reported (the log has no /diagnostics of the node)'
    ticks = int(plant['ticks'])
    text = (f'plant, by its last /diagnostics: {ticks} ticks, '
            f'{int(plant.get("dropped_ticks", 0))} dropped (plant time lost), '
            f'{int(plant.get("lost_messages", 0))} not published')
    if plant.get('overload_step_s'):
        n = int(plant.get('overload_ticks', 0))
        text += (f'; {n} ({n / max(ticks, 1):.1%}) at the overload step '
                 f'{plant["overload_step_s"]:g} s (integrator.overload_step)')
    return text


def shaft(log):
    """Return the :class:`Shaft` of a log (empty arrays if it has no joint_states)."""
    js = log.topic('joint_states')
    if js is None or not len(js):
        empty = np.zeros(0)
        return Shaft(empty, empty, empty, math.nan, empty, empty)
    i = js.names().index('output_shaft') if 'output_shaft' in js.names() else 0
    t, x, v = js.stamp, js['position'][:, i], js['velocity'][:, i]
    stroke = _diagnostic(log, 'stroke_m')
    stroke = float(stroke) if stroke is not None else _rest_maximum(x, v)
    trace = trace_columns(log)
    fine_t, fine_x = t, x
    if 'x_L' in trace and len(trace['t']) > len(t):
        # The trace holds x_L itself; the offset to the position (x_L0) is their difference.
        fine_t = trace['t']
        k = np.searchsorted(fine_t, t[0])
        offset = np.interp(t[0], fine_t, trace['x_L']) - x[0] if k < len(fine_t) else 0.0
        fine_x = trace['x_L'] - offset
    return Shaft(t, x, v, stroke, fine_t, fine_x)


def _rest_maximum(x, v):
    """Return the highest position the shaft rested at for 10+ samples (a far stop)."""
    if not len(x):
        return math.nan
    top = x.max()
    resting = (x >= top - STOP_TOLERANCE_M) & (v == 0.0)
    return float(top) if resting.sum() >= 10 else math.nan


def command_timeline(log):
    """
    Return [(t [s], {command: value})]: the commands in effect from each change on.

    From ``commands`` (stamped with the applying tick), without its ``integrator_step``:
    a switch to the overload step changes no command, so it opens no segment. Logs without
    ``commands`` fall back to the input topics' reception, placed at the shaft sample
    received next: right only for messages received live.
    """
    cmd = log.topic('commands')
    if cmd is not None and len(cmd):
        names = cmd.names()
        out = []
        for t, row in zip(cmd.stamp, cmd['position']):
            values = {n: float(v) for n, v in zip(names, row) if n != 'integrator_step'}
            if not out or values != out[-1][1]:
                out.append((float(t), values))
        return out
    events, state, out = [], {}, []
    for topic, name in INPUT_COMMANDS.items():
        inp = log.topic(topic)
        if inp is not None:
            events += [(lt, name, float(v)) for lt, v in zip(inp.log_time, inp['data'])]
    events.sort()
    times = at_sim_time(log, np.array([e[0] for e in events]))
    for t, (_, name, value) in zip(times, events):
        state[name] = value
        out.append((float(t), dict(state)))
    return out


def _states(sh):
    """Return the state of each joint_states sample: one of _STATES."""
    state = np.full(len(sh.t), 'moving', dtype=object)
    if not len(sh.t):
        return state
    lo = np.interp(sh.t - STILL_WINDOW_S / 2, sh.t, sh.x)
    hi = np.interp(sh.t + STILL_WINDOW_S / 2, sh.t, sh.x)
    state[np.abs(hi - lo) < STILL_DISPLACEMENT_M] = 'still'
    state[sh.x <= STOP_TOLERANCE_M] = 'retracted'
    if math.isfinite(sh.stroke_m):
        state[sh.x >= sh.stroke_m - STOP_TOLERANCE_M] = 'far'
    return state


def _runs(t, state, end):
    """Return [(t0, t1, state)] of runs of equal states; a run ends where the next starts."""
    if not len(t):
        return []
    change = np.flatnonzero(state[1:] != state[:-1]) + 1
    starts = np.r_[0, change]
    ends = np.r_[change, len(t)]
    return [(float(t[a]), float(t[b]) if b < len(t) else float(end), str(state[a]))
            for a, b in zip(starts, ends)]


def _cycle_mean(sh, t0, t1, frequency):
    """Return (mean velocity over whole cycles in [t0, t1], cycles, seconds) or None."""
    duration = t1 - t0
    if frequency > 0:
        cycles = math.floor(duration * frequency + 1e-9)
        if cycles < 1:
            return None
        span = cycles / frequency
    else:
        cycles, span = 0, duration
        if span <= 0:
            return None
    x0, x1 = np.interp([t0, t0 + span], sh.fine_t, sh.fine_x)
    return (x1 - x0) / span, cycles, span


@dataclass
class Segment:
    """A stretch of constant commands and what the shaft did in it (times in seconds)."""

    t_start: float
    t_end: float
    commands: dict
    label: str  # what changed at its start ('start' for the first)
    status: str  # 'moving', 'at the far stop', 'at the retracted stop', 'still (mid-stroke)',
    # 'mixed', or 'not recorded' (no joint_states sample in it)
    spans: list = field(default_factory=list)  # [(t0, t1, state)]
    seconds: dict = field(default_factory=dict)  # state -> time spent [s]
    mean_velocity_m_s: float = math.nan  # over whole pumping cycles while moving
    cycles: int = 0  # whole cycles that velocity is the mean over

    def as_dict(self):
        """Return the segment as JSON-ready data."""
        out = dict(vars(self))
        out['spans'] = [list(s) for s in self.spans]
        out['mean_velocity_m_s'] = None if math.isnan(self.mean_velocity_m_s) \
            else self.mean_velocity_m_s
        return out


def _label(previous, commands):
    if previous is None:
        return 'start'
    changed = [COMMAND_LABELS.get(k, lambda v, k=k: f'{k} {v:g}')(v)
               for k, v in commands.items() if previous.get(k) != v]
    return ', '.join(changed) or 'unchanged'


def segments(log, sh=None):
    """Return the run's :class:`Segment` list, in time order."""
    sh = shaft(log) if sh is None else sh
    timeline = command_timeline(log)
    if not len(sh.t):
        return []
    end = float(sh.t[-1]) + (float(np.median(np.diff(sh.t))) if len(sh.t) > 1 else 0.0)
    if not timeline or timeline[0][0] > sh.t[0]:
        timeline = [(float(sh.t[0]), timeline[0][1] if timeline else {})] + timeline
    state = _states(sh)
    out, previous = [], None
    for k, (t0, commands) in enumerate(timeline):
        t1 = timeline[k + 1][0] if k + 1 < len(timeline) else end
        sel = (sh.t >= t0) & (sh.t < t1)
        spans = _runs(sh.t[sel], state[sel], t1)
        seconds = {s: sum(b - a for a, b, st in spans if st == s) for s in _STATES}
        significant = min(_SIGNIFICANT_S, 0.5 * max(t1 - t0, 1e-9))
        held = [s for s in _STATES if seconds[s] >= significant]
        if not held and any(seconds.values()):  # only a few samples were recorded
            held = [max(seconds, key=seconds.get)]
        status = _STATE_NAMES[held[0]] if len(held) == 1 else \
            ('mixed' if held else 'not recorded')
        means = [m for a, b, s in spans if s == 'moving'
                 for m in [_cycle_mean(sh, a, b, commands.get('drive_frequency', 0.0))] if m]
        seg = Segment(t0, t1, commands, _label(previous, commands), status, spans, seconds)
        if means:
            seg.cycles = sum(m[1] for m in means)
            seg.mean_velocity_m_s = float(sum(m[0] * m[2] for m in means)
                                          / sum(m[2] for m in means))
        out.append(seg)
        previous = commands
    return out


def cycle_averaged_velocity(sh, segs):
    """Return v over a window of whole pumping cycles (about 20 ms) at each sample [m/s]."""
    out = np.full(len(sh.t), np.nan)
    for seg in segs:
        f = seg.commands.get('drive_frequency', 0.0)
        window = max(1, round(0.02 * f)) / f if f > 0 else 0.02
        sel = (sh.t >= seg.t_start + window / 2) & (sh.t < seg.t_end - window / 2)
        t = sh.t[sel]
        x0 = np.interp(t - window / 2, sh.fine_t, sh.fine_x)
        x1 = np.interp(t + window / 2, sh.fine_t, sh.fine_x)
        out[sel] = (x1 - x0) / window
    return out


def representative_window(seg, at=None, cycles=3):
    """
    Return (t0, t1) [s]: a few pumping cycles from the middle of ``seg``'s longest move.

    Without a move, from the middle of the segment; ``at`` [s] centres it there instead.
    """
    f = seg.commands.get('drive_frequency', 0.0)
    width = cycles / f if f > 0 else 0.01
    if at is None:
        moves = [(b - a, a, b) for a, b, s in seg.spans if s == 'moving']
        _, a, b = max(moves) if moves else (0, seg.t_start, seg.t_end)
        at = 0.5 * (a + b)
    t0 = min(max(at - width / 2, seg.t_start), max(seg.t_end - width, seg.t_start))
    return t0, min(t0 + width, seg.t_end)


def peak_pressures(log):
    """Return {name: peak pressure [Pa]} of the pressure topics present."""
    out = {}
    for name in PRESSURES:
        topic = log.topic(f'pressure/{name}')
        if topic is not None and len(topic):
            out[name] = float(topic['fluid_pressure'].max())
    return out


def at_sim_time(log, log_time):
    """Return the simulation time [s] of the shaft sample received at or after each log time."""
    js = log.topic('joint_states')
    if js is None or not len(js):
        return np.zeros(len(log_time))
    i = np.minimum(np.searchsorted(js.log_time, log_time), len(js) - 1)
    return js.stamp[i]


#: Every fault.* parameter of the actuator node and its value when nothing is broken.
FAULT_DEFAULTS = {**{f'fault.{f.name}': f.default for f in fields(Faults)},
                  **SENSOR_FAULT_DEFAULTS}
#: rcl_interfaces/ParameterValue type -> the field holding the value.
_VALUE_FIELDS = {1: 'bool_value', 2: 'integer_value', 3: 'double_value', 4: 'string_value'}


def fault_states(log):
    """
    Return [(t [s], {fault parameter: value})] from the log's ``faults`` topic ([]: none).

    The node publishes every fault.* parameter in effect, on change, stamped with the tick
    that took the change; a value reads back with its parameter's type (FAULT_DEFAULTS).
    """
    topic = log.topic('faults')
    if topic is None or not len(topic):
        return []
    columns, i = [], 0
    while f'status[0].values[{i}].key' in topic:
        columns.append((topic[f'status[0].values[{i}].key'],
                        topic[f'status[0].values[{i}].value']))
        i += 1
    out = []
    for j, t in enumerate(topic.stamp):
        values = {str(keys[j]): str(texts[j]) for keys, texts in columns}
        out.append((float(t), {name: type(default)(values[name]) if isinstance(
            default, float) else values[name] for name, default in FAULT_DEFAULTS.items()}))
    return out


def fault_timeline(log, node='hybrid_actuator'):
    """
    Return [(t [s], parameter, value)]: each fault.* setting of ``node``, in time order.

    From the ``faults`` topic where the log has it: each change at the tick that took it
    (and a start value other than the default at the first tick). Else from
    /parameter_events: a declaration with a value other than the default (a fault set at
    start) and every change, ``t`` the simulation time of the shaft sample received next,
    as for commands read from their topics: within the ROS side's lag.
    """
    states = fault_states(log)
    if states:
        found, previous = [], FAULT_DEFAULTS
        for t, values in states:
            found += [(t, name, v) for name, v in values.items() if v != previous[name]]
            previous = values
        return found
    events = log.topic('parameter_events')
    if events is None or not len(events):
        return []
    cols = events.columns
    found = []
    for kind in ('new_parameters', 'changed_parameters'):
        k = 0
        while f'{kind}[{k}].name' in cols:
            names, types = cols[f'{kind}[{k}].name'], cols[f'{kind}[{k}].value.type']
            for i in range(len(events)):
                name = names[i]
                if not (isinstance(name, str) and name in FAULT_DEFAULTS) or \
                        not str(cols['node'][i]).endswith(node):
                    continue
                field = _VALUE_FIELDS.get(int(types[i]), 'string_value')
                value = cols[f'{kind}[{k}].value.{field}'][i]
                value = value.item() if hasattr(value, 'item') else value
                if kind == 'new_parameters' and value == FAULT_DEFAULTS[name]:
                    continue
                found.append((events.log_time[i], name, value))
            k += 1
    found.sort(key=lambda e: e[0])
    times = at_sim_time(log, np.array([e[0] for e in found]))
    return [(float(t), name, value) for t, (_, name, value) in zip(times, found)]
