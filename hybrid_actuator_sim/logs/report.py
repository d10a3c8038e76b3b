"""
Offline review of a recorded run: summary, CSV export and plots.

:func:`load_log` reads an MCAP log (complete, or truncated by a killed recorder: then every
complete chunk) into per-topic arrays; :func:`summarize` gives the duration, message
counts, the mean velocity of each constant-command segment and the peak pressures;
:func:`export_csv` and :func:`plot_log` write files a person or a spreadsheet opens.
"""

import csv
import os

import numpy as np

from ..analysis.metrics import mean_velocity
from .reader import is_complete, read_messages, recover_messages

__all__ = ['Log', 'load_log', 'summarize', 'format_summary', 'export_csv', 'plot_log']

_INPUTS = ('drive/frequency', 'drive/amplitude', 'load/force', 'valve/return',
           'valve/direction')
_PRESSURES = ('chamber', 'manifold', 'return', 'accumulator')


class Log:
    """Messages of one log, by topic: ``topics[name] = [(log_ns, publish_ns, msg), ...]``."""

    def __init__(self, path, topics, complete):
        self.path = path
        self.topics = topics
        self.complete = complete

    def find(self, suffix):
        """Return the messages of the topic whose name ends with ``suffix`` (or [])."""
        for name, msgs in self.topics.items():
            if name == suffix or name.endswith('/' + suffix):
                return msgs
        return []

    def series(self, suffix, *fields):
        """Return (t [s] from header stamps, columns...) of a stamped topic as arrays."""
        msgs = self.find(suffix)
        t = np.array([_stamp(m) for _, _, m in msgs])
        cols = [np.array([f(m) for _, _, m in msgs], dtype=float) for f in fields]
        return (t, *cols)


def load_log(paths):
    """
    Read one file or a split series into a :class:`Log`, merged in log-time order.

    A truncated file yields its complete chunks (and the log is marked incomplete).
    """
    paths = [paths] if isinstance(paths, (str, os.PathLike)) else list(paths)
    topics, complete = {}, True
    for path in paths:
        ok = is_complete(path)
        complete &= ok
        for topic, log_ns, pub_ns, msg in (read_messages(path) if ok
                                           else recover_messages(path)):
            topics.setdefault(topic, []).append((log_ns, pub_ns, msg))
    for msgs in topics.values():
        msgs.sort(key=lambda m: m[0])
    return Log(', '.join(str(p) for p in paths), topics, complete)


def _shaft(log):
    return log.series('joint_states', lambda m: m.position[0], lambda m: m.velocity[0],
                      lambda m: m.effort[0])


def _segments(log):
    """
    Return [(start, end, {command: value})] of constant commands, in simulation time [s].

    From the node's ``commands`` topic (stamped with the tick that applied them). A log
    without it falls back to the input topics' reception times mapped onto the shaft
    samples received then, which is right only for messages received live.
    """
    applied = log.find('commands')
    if applied:
        events = [(_stamp(m), dict(zip(m.name, m.position))) for _, _, m in applied]
    else:
        events, state = [], {}
        for ns, name, value in sorted((ns, name, m.data) for name in _INPUTS
                                      for ns, _, m in log.find(name)):
            state[name] = value
            events.append((_sim_time(log, ns), dict(state)))
    bounds = [(None, {})] + events
    return [(start, end, cmd) for (start, cmd), (end, _) in
            zip(bounds, bounds[1:] + [(None, None)])]


def _sim_time(log, log_ns):
    """Return the simulation time [s] of the shaft sample received at or after ``log_ns``."""
    shaft = log.find('joint_states')
    if not shaft:
        return 0.0
    received = np.array([ns for ns, _, _ in shaft])
    i = min(int(np.searchsorted(received, log_ns)), len(shaft) - 1)
    return _stamp(shaft[i][2])


def summarize(log):
    """Return a dict: duration [s], counts, segments with mean velocity, peak pressures."""
    counts = {t: len(m) for t, m in sorted(log.topics.items())}
    t, x, v, F = _shaft(log)
    segments = []
    # Samples parked at the far stop say nothing about the pumping velocity.
    moved = len(x) and x.max() > x.min() + 1e-6
    parked = (x >= x.max() - 1e-9) & (v == 0.0) if moved else np.zeros(len(x), dtype=bool)
    for start, end, cmd in _segments(log):
        sel = ~parked
        if start is not None:
            sel &= t >= start
        if end is not None:
            sel &= t < end
        if sel.sum() >= 2 and np.ptp(t[sel]) > 0:
            velocity = mean_velocity(t[sel], x[sel])
            segments.append(dict(t_start=float(t[sel][0]), t_end=float(t[sel][-1]),
                                 commands=cmd, mean_velocity_m_s=velocity,
                                 samples=int(sel.sum())))
    peaks = {}
    for name in _PRESSURES:
        _, p = log.series(f'pressure/{name}', lambda m: m.fluid_pressure)
        if len(p):
            peaks[name] = float(p.max())
    return dict(path=log.path, complete=log.complete,
                duration_s=float(t[-1] - t[0]) if len(t) > 1 else 0.0,
                counts=counts, segments=segments, peak_pressures_pa=peaks)


def format_summary(s):
    """Return the summary as text for a terminal."""
    lines = [f'{s["path"]}: {"complete" if s["complete"] else "TRUNCATED, recovered chunks"}',
             f'duration {s["duration_s"]:.3f} s (simulation time)', 'messages:']
    lines += [f'  {t:28} {n}' for t, n in s['counts'].items()]
    lines.append('constant-command segments:')
    for seg in s['segments']:
        cmd = ', '.join(f'{k} = {v:g}' for k, v in seg['commands'].items()) or 'initial'
        lines.append(f'  {seg["t_start"]:9.3f} .. {seg["t_end"]:9.3f} s  {cmd:50}  mean '
                     f'velocity {1e3 * seg["mean_velocity_m_s"]:8.2f} mm/s (off the stops)')
    lines.append('peak pressures:')
    lines += [f'  {k:12} {1e-6 * v:9.4f} MPa' for k, v in s['peak_pressures_pa'].items()]
    return '\n'.join(lines)


def _rows(log, topic):
    """Return (header, rows) of one topic for CSV."""
    msgs = log.topics[topic]
    if not msgs:
        return ['log_time_s'], []
    sample = msgs[0][2]
    if hasattr(sample, 'header') and hasattr(sample, 'name'):  # JointState
        names = list(sample.name)
        header = ['t'] + [f'{n}_{f}' for n in names for f in ('position', 'velocity', 'effort')]
        rows = [[_stamp(m)] + [getattr(m, f)[i] if len(getattr(m, f)) > i else ''
                               for i in range(len(names)) for f in ('position', 'velocity',
                                                                    'effort')]
                for _, _, m in msgs]
    elif hasattr(sample, 'fluid_pressure'):
        header, rows = ['t', 'pressure_pa'], [[_stamp(m), m.fluid_pressure] for _, _, m in msgs]
    elif hasattr(sample, 'layout'):  # the trace: one row per sub-sample
        labels = sample.layout.dim[1].label.split(',')
        width = len(labels)
        header = labels
        rows = [list(m.data[k:k + width]) for _, _, m in msgs
                for k in range(0, len(m.data), width)]
    elif hasattr(sample, 'data'):
        header = ['log_time_s', 'value']
        rows = [[ns * 1e-9, m.data] for ns, _, m in msgs]
    else:
        header = ['log_time_s', 'publish_time_s']
        rows = [[ns * 1e-9, pub * 1e-9] for ns, pub, _ in msgs]
    return header, rows


def _stamp(m):
    return m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec


def export_csv(log, directory, topics=None):
    """Write one CSV per topic (all, or those named in ``topics``); return the paths."""
    os.makedirs(directory, exist_ok=True)
    wanted = [t for t in log.topics if topics is None or t in topics or t.lstrip('/') in topics]
    if topics is not None:
        missing = sorted(set(t.lstrip('/') for t in topics)
                         - set(t.lstrip('/') for t in wanted))
        if missing:
            raise ValueError(f'topic(s) {", ".join(missing)} not in the log; it has '
                             f'{", ".join(sorted(log.topics))}')
    paths = []
    for topic in wanted:
        header, rows = _rows(log, topic)
        path = os.path.join(directory, topic.strip('/').replace('/', '_') + '.csv')
        with open(path, 'w', newline='', encoding='utf-8') as fh:
            w = csv.writer(fh)
            w.writerow(header)
            w.writerows(rows)
        paths.append(path)
    return paths


def plot_log(log, directory):
    """Write PNG plots of shaft motion, pressures, reed openings (and the trace)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    os.makedirs(directory, exist_ok=True)
    paths = []

    def save(fig, name):
        fig.tight_layout()
        path = os.path.join(directory, name)
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)

    t, x, v, _ = _shaft(log)
    if len(t):
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
        a1.plot(t, 1e3 * x, label='shaft position')
        setpoints = log.find('setpoint')  # a controller's, if one was recorded
        if setpoints:
            ts = [_sim_time(log, ns) for ns, _, _ in setpoints] + [t[-1]]
            vs = [m.data for _, _, m in setpoints]
            a1.step(ts, 1e3 * np.array(vs + vs[-1:]), where='post', ls='--',
                    label='setpoint')
            a1.legend()
        a1.set_ylabel('shaft position [mm]')
        a2.plot(t, 1e3 * v, lw=0.5)
        a2.set_ylabel('shaft velocity [mm/s]')
        a2.set_xlabel('simulation time [s]')
        for a in (a1, a2):
            a.grid(True, alpha=0.3)
        save(fig, 'shaft.png')
    series = [(name, *log.series(f'pressure/{name}', lambda m: m.fluid_pressure))
              for name in _PRESSURES]
    if any(len(tp) for _, tp, _ in series):
        fig, ax = plt.subplots(figsize=(8, 4))
        for name, tp, p in series:
            if len(tp):
                ax.plot(tp, 1e-6 * p, lw=0.6, label=name)
        ax.set_xlabel('simulation time [s]')
        ax.set_ylabel('pressure [MPa]')
        ax.grid(True, alpha=0.3)
        ax.legend()
        save(fig, 'pressures.png')
    tv, r_out, r_in = log.series('valves', lambda m: m.position[0], lambda m: m.position[1])
    if len(tv):
        fig, ax = plt.subplots(figsize=(8, 3.5))
        ax.plot(tv, r_out, lw=0.6, label='discharge reed')
        ax.plot(tv, r_in, lw=0.6, label='intake reed')
        ax.set_xlabel('simulation time [s]')
        ax.set_ylabel('reed opening [0..1]')
        ax.grid(True, alpha=0.3)
        ax.legend()
        save(fig, 'valves.png')
    if log.find('trace'):
        header, rows = _rows(log, next(t for t in log.topics if t.endswith('trace')))
        data = np.array(rows)
        moving = data[:, header.index('v_L')] != 0.0
        end = data[moving, 0].max() if moving.any() else data[-1, 0]
        win = (data[:, 0] > end - 0.01) & (data[:, 0] <= end)  # the last 10 ms of motion
        fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
        tt = 1e3 * (data[win, 0] - data[win, 0][0])
        axes[0].plot(tt, 1e3 * data[win, header.index('x_L')])
        axes[0].set_ylabel('x_L [mm]')
        for name in ('P_ch', 'P_h', 'P_acc'):
            axes[1].plot(tt, 1e-6 * data[win, header.index(name)], label=name)
        axes[1].set_ylabel('pressure [MPa]')
        axes[1].legend(fontsize=8)
        for name in ('r_out', 'r_in'):
            axes[2].plot(tt, data[win, header.index(name)], label=name)
        axes[2].set_ylabel('reed opening')
        axes[2].legend(fontsize=8)
        axes[2].set_xlabel('time in window [ms] (high-rate trace, last 10 ms of motion)')
        for a in axes:
            a.grid(True, alpha=0.3)
        save(fig, 'trace.png')
    return paths
