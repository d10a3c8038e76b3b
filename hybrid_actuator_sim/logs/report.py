"""
Offline review of a recorded run: summary, CSV export (plots: :mod:`.plots`, :mod:`.html`).

:func:`load_log` reads an MCAP log (complete, or truncated by a killed recorder: then every
complete chunk) into per-topic columns; :func:`summarize` gives the duration, message
counts, the segments of :mod:`.review` and the peak pressures; :func:`export_csv` writes
one CSV per topic.
"""

import csv
import os

import numpy as np

from .columns import Log, load_log
from .record import run_record
from .review import (fault_timeline, peak_pressures, plant_timing, plant_timing_text,
                     segments, shaft)

__all__ = ['Log', 'load_log', 'summarize', 'format_summary', 'export_csv', 'topic_table']


def summarize(log, segs=None):
    """Return a JSON-ready dict: duration [s], counts, timing, segments, faults, peaks."""
    sh = shaft(log)
    segs = segments(log, sh) if segs is None else segs
    return dict(path=log.path, complete=log.complete, record=run_record(log),
                losses=log.record('recorder'),  # what the recorder counted as missed
                plant=plant_timing(log),  # how the plant kept its time (its last window)
                duration_s=float(sh.t[-1] - sh.t[0]) if len(sh.t) > 1 else 0.0,
                counts={name: len(t) for name, t in log.topics.items() if len(t)},
                stroke_m=sh.stroke_m if np.isfinite(sh.stroke_m) else None,
                segments=[s.as_dict() for s in segs],
                faults=[{'t': t, 'parameter': name, 'value': value}
                        for t, name, value in fault_timeline(log)],
                faults_source='faults' if log.topic('faults') is not None
                and len(log.topic('faults')) else 'parameter_events',
                peak_pressures_pa=peak_pressures(log))


def _losses_line(losses):
    """Return the line of what the log's writer counted as missed (its ``recorder`` record)."""
    if losses is None:
        return 'missed: not counted (the log has no recorder record)'
    who = losses.get('writer', 'recorder_node')  # actuator_node writes its own log.output
    missing = {k[len('missing.'):]: int(v) for k, v in losses.items()
               if k.startswith('missing.') and int(v)}
    silences = int(losses.get('silences', 0))
    if not missing and not silences:
        return f'missed: nothing (ticks of the stamped state topics, per {who})'
    parts = [f'{n} ticks on {t}' for t, n in missing.items()]
    if silences:
        parts.append(f'{silences} silence(s) of a matched publisher')
    return f'missed, per {who}: ' + ', '.join(parts)


def _seconds(value):
    return f'{value:8.3f} s' if value else '        -'


def format_summary(s):
    """Return the summary as text for a terminal."""
    lines = [f'{s["path"]}: {"complete" if s["complete"] else "TRUNCATED, recovered chunks"}',
             f'duration {s["duration_s"]:.3f} s (simulation time)'
             + (f'; stroke {1e3 * s["stroke_m"]:.2f} mm' if s['stroke_m'] else ''),
             'messages:']
    r = s.get('record')
    lines.insert(2, f'made by {r["node"]}: preset {r["preset"]}, {r["integrator"]} at '
                    f'{float(r["step_s"]):g} s, {float(r["publish_rate"]):g} Hz, clock '
                    f'{r["clock_mode"]}; hybrid_actuator_sim {r["version"]}; '
                    f'{len(r["parameters"])} parameters (the hybrid_actuator_sim record)'
                 if r else 'made by: unknown (the log has no hybrid_actuator_sim record)')
    lines.insert(3, _losses_line(s.get('losses')))
    lines.insert(4, plant_timing_text(s.get('plant', {})))
    lines += [f'  {t:28} {n}' for t, n in s['counts'].items()]
    lines.append('segments (from commands; velocity: mean over whole pumping cycles while '
                 'moving):')
    lines.append(f'  {"start":>8} {"end":>8}  {"change":22} {"status":22} {"far stop":>10} '
                 f'{"retracted":>10} {"moving":>10}  velocity')
    for seg in s['segments']:
        sec = seg['seconds']
        v = seg['mean_velocity_m_s']
        speed = '-' if v is None else (f'{1e3 * v:.2f} mm/s' + (
            f' ({seg["cycles"]} cycles)' if seg['cycles'] else ''))
        lines.append(f'  {seg["t_start"]:8.3f} {seg["t_end"]:8.3f}  {seg["label"][:22]:22} '
                     f'{seg["status"][:22]:22} {_seconds(sec["far"]):>10} '
                     f'{_seconds(sec["retracted"]):>10} {_seconds(sec["moving"]):>10}  {speed}')
    faults = s.get('faults', [])
    source = ('the faults topic, at the tick that took each'
              if s.get('faults_source') == 'faults'
              else '/parameter_events, within the ROS side\'s lag')
    lines.append(f'faults (from {source}):' + ('' if faults else ' none'))
    lines += [f'  {f["t"]:8.3f} {f["parameter"]} = {f["value"]}' for f in faults]
    lines.append('peak pressures:')
    lines += [f'  {k:12} {1e-6 * v:9.4f} MPa' for k, v in s['peak_pressures_pa'].items()]
    return '\n'.join(lines)


def topic_table(topic, full_trace=False):
    """
    Return (header, columns) of one topic for CSV: a list of names, a list of arrays.

    JointState: t and ``<name>_position/_velocity/_effort``; FluidPressure: t and
    pressure_pa; the trace: its labelled columns, every sub-sample with ``full_trace``, else
    the first of each message (the state rate); others: log time and each field.
    """
    cols = topic.columns
    if 'name[0]' in cols and 'position' in cols and 'header.stamp.sec' in cols:
        header, data = ['t'], [topic.stamp]
        for i, name in enumerate(topic.names()):
            for field in ('position', 'velocity', 'effort'):
                values = cols[field]
                if values.dtype != object and values.ndim == 2 and values.shape[1] > i:
                    header.append(f'{name}_{field}')
                    data.append(values[:, i])
        return header, data
    if 'fluid_pressure' in cols:
        return ['t', 'pressure_pa'], [topic.stamp, cols['fluid_pressure']]
    if 'layout.dim[1].label' in cols and cols['data'].dtype != object:
        labels = cols['layout.dim[1].label'][0].split(',')
        rows = cols['data'].reshape(len(topic), -1, len(labels))
        rows = rows.reshape(-1, len(labels)) if full_trace else rows[:, 0, :]
        return labels, [rows[:, i] for i in range(len(labels))]
    header, data = ['log_time_s'], [topic.log_time]
    for path, values in cols.items():
        if values.ndim == 1:
            header.append(path)
            data.append(values)
    return header, data


def export_csv(log, directory, topics=None, full_trace=False):
    """Write one CSV per topic (all, or those named in ``topics``); return the paths."""
    os.makedirs(directory, exist_ok=True)
    wanted = [t for t in log.topics if len(log.topics[t]) and (
        topics is None or t in topics or t.lstrip('/') in topics)]
    if topics is not None:
        missing = sorted(set(t.lstrip('/') for t in topics)
                         - set(t.lstrip('/') for t in wanted))
        if missing:
            raise ValueError(f'topic(s) {", ".join(missing)} not in the log; it has '
                             f'{", ".join(sorted(log.topics))}')
    paths = []
    for name in wanted:
        header, data = topic_table(log.topics[name], full_trace)
        path = os.path.join(directory, name.strip('/').replace('/', '_') + '.csv')
        with open(path, 'w', newline='', encoding='utf-8') as fh:
            csv.writer(fh).writerow(header)
            if all(d.dtype != object for d in data):
                np.savetxt(fh, np.column_stack(data), delimiter=',', fmt='%.10g')
            else:
                csv.writer(fh).writerows(zip(*data))
        paths.append(path)
    return paths
