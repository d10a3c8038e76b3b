"""
``hybrid-actuator-replay``: re-run a log's command timeline and compare with the log.

The work is :mod:`hybrid_actuator_sim.replay`; this parses the arguments, prints the
deviations and writes the comparison plot, the CSV and the replay's own log.
"""

import argparse
import os
import sys

import numpy as np

from ..integrators import METHODS
from ..logs.columns import load_log
from ..logs.mcapfile import NotMcapError
from ..logs.review import fault_timeline
from ..replay import (SIGNALS, deviations, fault_events, logged_run, logged_signals, replay,
                      timeline)
from ..sensors import SENSOR_FAULT_DEFAULTS
from .common import Progress, override

__all__ = ['build_parser', 'main']

_EXAMPLES = """examples:
  hybrid-actuator-replay run.mcap                          # the log's own parameters
  hybrid-actuator-replay run.mcap --set bulk_modulus=2e8 --plot compare.png   # what if
  hybrid-actuator-replay run.mcap run_0001.mcap --out replay.mcap --csv compare.csv
  hybrid-actuator-replay old.mcap --preset pmn_pt          # a log without its record
"""
_UNITS = {'shaft_position': ('m', 1.0), 'shaft_velocity': ('m/s', 1.0)}


def build_parser():
    """Return the argument parser of ``hybrid-actuator-replay``."""
    p = argparse.ArgumentParser(
        prog='hybrid-actuator-replay', formatter_class=argparse.RawDescriptionHelpFormatter,
        description='Re-run the command timeline of a recorded log (its commands topic, '
                    'stamped with the tick that applied each) through the model in '
                    'simulation time, and print how far the replay is from the log.',
        epilog=_EXAMPLES)
    p.add_argument('logs', metavar='LOG.mcap', nargs='+',
                   help='the log, or all files of a split series')
    p.add_argument('--preset', metavar='NAME|PATH',
                   help="replay with this parameter set instead of the log's")
    p.add_argument('--set', dest='overrides', action='append', default=[],
                   type=override, metavar='KEY=VALUE',
                   help='change a physical parameter (SI), repeatable: a what-if')
    p.add_argument('--method', choices=sorted(METHODS),
                   help="integrator (default: the log's; another runs at its default step)")
    p.add_argument('--out', metavar='MCAP', help="write the replay as a log (the node's "
                   'topics; needs the ROS 2 messages)')
    p.add_argument('--plot', metavar='PNG', help='write a comparison plot')
    p.add_argument('--csv', metavar='CSV', help='write logged and replayed signals per tick')
    return p


def _plot(log, replayed, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    logged = logged_signals(log)
    rows = [('shaft_position', 1e3, 'position [mm]'), ('chamber_pressure', 1e-6,
                                                       'P_ch [MPa]')]
    fig, axes = plt.subplots(len(rows) + 1, 1, figsize=(9, 7), sharex=True)
    for ax, (name, scale, label) in zip(axes, rows):
        if name in logged:
            t, v = logged[name]
            ax.plot(t, scale * v, lw=0.8, label='log')
        ax.plot(replayed.t, scale * replayed.signals[name], lw=0.8, ls='--', label='replay')
        ax.set_ylabel(label)
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
    if 'shaft_position' in logged:
        t, v = logged['shaft_position']
        k = np.round(t / (replayed.t[1] - replayed.t[0] if replayed.ticks > 1 else 1e-3))
        k = k.astype(int) - 1
        ok = (k >= 0) & (k < replayed.ticks)
        axes[-1].plot(t[ok], 1e6 * (replayed.signals['shaft_position'][k[ok]] - v[ok]), lw=0.8)
    axes[-1].set_ylabel('replay - log [um]')
    axes[-1].set_xlabel('simulation time [s]')
    axes[-1].grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _csv(log, replayed, tick_s, path):
    logged = logged_signals(log)
    header, cols = ['t'], [replayed.t]
    for name in SIGNALS:
        column = np.full(replayed.ticks, np.nan)
        if name in logged:
            t, v = logged[name]
            k = np.round(t / tick_s).astype(int) - 1
            ok = (k >= 0) & (k < replayed.ticks)
            column[k[ok]] = v[ok]
        header += [f'{name}_log', f'{name}_replay']
        cols += [column, replayed.signals[name]]
    with open(path, 'w', encoding='utf-8') as fh:
        fh.write(','.join(header) + '\n')
        np.savetxt(fh, np.column_stack(cols), delimiter=',', fmt='%.17g')


def main(argv=None):
    """Run the replay CLI; return 0, 1 if the replay diverged, 2 on bad input."""
    parser = build_parser()
    args = parser.parse_args(argv)
    for path in args.logs:
        if not os.path.isfile(path):
            parser.error(f'LOG.mcap {path!r}: no such file')
    try:
        log = load_log(args.logs)
        run = logged_run(log, preset=args.preset, overrides=dict(args.overrides),
                         method=args.method)
        events = timeline(log, run.tick_s)
        faults = fault_events(log, run.tick_s)
        run.simulator()  # refuses a step or set that cannot run, before any work
    except (NotMcapError, ValueError, FileNotFoundError) as exc:
        parser.error(str(exc))
    js = log.topic('joint_states')
    ends = [max(events)] + ([int(round(js.stamp[-1] / run.tick_s))] if js is not None
                            and len(js) else [])
    last = max(ends)
    sink = None
    if args.out:
        from ..replay.write import ReplayLog
        try:
            sink = ReplayLog(args.out, record=log.record('hybrid_actuator_sim'),
                             preset_yaml=log.attachment('preset.yaml'))
        except RuntimeError as exc:
            parser.error(str(exc))
    progress = Progress('replay')
    replayed = replay(run, events, last, sink=sink, progress=progress, faults=faults)
    progress.close()
    if sink is not None:
        sink.close()
    what = 'its own parameters' if run.source == 'record' and not (
        args.preset or args.overrides or args.method) else 'a what-if'
    print(f'{log.path}: {last} ticks of {run.tick_s * 1e3:g} ms replayed with {what} '
          f'({run.preset or "preset"}, {run.method}'
          + (f', {", ".join(f"{k} = {v:g}" for k, v in args.overrides)}' if args.overrides
             else '') + ')')
    if len(replayed.step_ticks) > 1:  # the plant took its overload step in the run
        print('ticks per step, as the plant ran them: ' + ', '.join(
            f'{n} at {step:g} s' for step, n in sorted(replayed.step_ticks.items())))
    if replayed.fault_changes > 1 or any(state.plant.active() or state.sensors !=
                                         SENSOR_FAULT_DEFAULTS for state in faults.values()):
        print(f'faults as logged (the faults topic): {replayed.fault_changes} state(s), '
              'each from its tick' + (f'; {replayed.faults_refused} physical one(s) refused '
                                      f'by {run.method}: replayed sound'
                                      if replayed.faults_refused else ''))
    elif not faults and fault_timeline(log):
        print('the log changes faults (/parameter_events) but has no faults topic to place '
              'them to the tick: replayed without them')
    if replayed.steps_refused:
        print(f'{replayed.steps_refused} logged step switch(es) refused by this set: the '
              'what-if stayed on its step there')
    print(f'{"signal":22} {"max |replay - log|":>20} {"RMS":>12} {"samples":>8}')
    for name, (top, rms, n) in deviations(log, replayed, run.tick_s).items():
        unit = _UNITS.get(name, ('Pa', 1.0))[0]
        print(f'{name:22} {top:17.3e} {unit:>2} {rms:12.3e} {n:8d}')
    if not replayed.healthy:
        print(f'the replay diverged: {replayed.message}', file=sys.stderr)
    if args.plot:
        _plot(log, replayed, args.plot)
    if args.csv:
        _csv(log, replayed, run.tick_s, args.csv)
    return 0 if replayed.healthy else 1


if __name__ == '__main__':  # pragma: no cover
    sys.exit(main())
