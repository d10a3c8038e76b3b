"""
``hybrid-actuator-sweep``: velocity against frequency (and load) from the model.

The work is :func:`hybrid_actuator_sim.analysis.sweep.run_sweep`; this module parses and
validates the arguments, shows a progress bar on stderr and writes the table, CSV and PNG.
"""

import argparse
import csv
import sys


from ..analysis.metrics import load_line, max_power
from ..analysis.sweep import CSV_COLUMNS, run_sweep
from ..integrators import METHODS
from ..model.commands import input_range_reason
from ..model.derived import G, derive
from ..model.parameters import load_preset, preset_names
from .common import (Progress, add_engine_arguments, engine_from_args, float_list, override,
                     positive_float, unit_float)

__all__ = ['build_parser', 'main', 'plot_sweep', 'write_csv']

_EXAMPLES = """examples:
  hybrid-actuator-sweep --preset pmn_pt --frequencies 100:1000:100
  hybrid-actuator-sweep --preset terfenol_51mm_lvc623 --frequencies 200,300,400 \\
      --loads 0,2,4 --method rk4 --step 2e-6 --csv out.csv --plot out.png
  hybrid-actuator-sweep --preset pmn_pt --set reed_damping=0.71 --frequencies 600
  hybrid-actuator-sweep --preset pmn_pt --frequencies 100:1000:50 --workers 2
"""


def build_parser():
    """Return the argument parser of ``hybrid-actuator-sweep``."""
    p = argparse.ArgumentParser(
        prog='hybrid-actuator-sweep', formatter_class=argparse.RawDescriptionHelpFormatter,
        description='Simulate the actuator from rest at each frequency and load and report '
                    'the mean output velocity, flow and peak pressures.',
        epilog=_EXAMPLES)
    p.add_argument('--preset', default='pmn_pt', metavar='NAME|PATH',
                   help=f'parameter set: {", ".join(preset_names())} or a YAML path '
                        '(default: %(default)s)')
    p.add_argument('--frequencies', type=float_list, default=float_list('100:1000:100'),
                   metavar='HZ', help='pumping frequencies [Hz]: a list "100,200" or '
                   'start:stop:step with stop included (default: 100:1000:100)')
    p.add_argument('--loads', type=float_list, default=[0.0], metavar='KG',
                   help='hung load masses [kg], list or start:stop:step (default: 0)')
    p.add_argument('--amplitude', type=unit_float, default=1.0,
                   help='drive amplitude as a fraction of the rated drive, 0..1 '
                        '(default: %(default)s)')
    p.add_argument('--cycles', type=positive_float, default=10.0,
                   help='pumping cycles per case from rest (default: %(default)s)')
    p.add_argument('--method', choices=sorted(METHODS), default='rk4',
                   help='integrator (default: %(default)s)')
    p.add_argument('--step', type=positive_float, default=None, metavar='SECONDS',
                   help="integrator step [s] (default: staggered at the preset's real-time "
                   "step, rk4 at its 1 us)")
    p.add_argument('--lumps', choices=('realtime', 'preset'), default='realtime',
                   help="with --method staggered: 'realtime' lump counts (what its step "
                        "affords, as the node uses) or the preset's own (default: "
                        '%(default)s)')
    p.add_argument('--set', dest='overrides', action='append', default=[],
                   type=override, metavar='KEY=VALUE',
                   help='override a physical parameter (SI), repeatable')
    add_engine_arguments(p)
    p.add_argument('--serial', action='store_true',
                   help='run the cases one by one instead of as one batch')
    p.add_argument('--csv', metavar='PATH', help='write the results as CSV')
    p.add_argument('--plot', metavar='PATH', help='write a PNG of velocity against frequency')
    return p


def write_csv(rows, path):
    """Write sweep rows to ``path`` with the columns of ``CSV_COLUMNS``."""
    with open(path, 'w', newline='', encoding='utf-8') as fh:
        w = csv.DictWriter(fh, fieldnames=CSV_COLUMNS)
        w.writeheader()
        w.writerows(rows)


def plot_sweep(rows, path, title=''):
    """Write a PNG: velocity against frequency per load; with several loads, load lines."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    loads = sorted({r['load_kg'] for r in rows})
    freqs = sorted({r['frequency_hz'] for r in rows})
    ncols = 2 if len(loads) > 1 else 1
    fig, axes = plt.subplots(1, ncols, figsize=(6.5 * ncols, 4.5), squeeze=False)
    ax = axes[0, 0]
    for m in loads:
        sel = sorted((r for r in rows if r['load_kg'] == m), key=lambda r: r['frequency_hz'])
        ax.plot([r['frequency_hz'] for r in sel],
                [1e3 * r['mean_velocity_m_s'] for r in sel], 'o-', label=f'{m:g} kg')
    ax.set_xlabel('pumping frequency f [Hz]')
    ax.set_ylabel('mean output velocity [mm/s]')
    ax.grid(True, alpha=0.3)
    ax.legend(title='hung load')
    ax.set_title(title)
    if ncols == 2:
        ax = axes[0, 1]
        for f in freqs:
            sel = sorted((r for r in rows if r['frequency_hz'] == f), key=lambda r: r['load_kg'])
            F = [G * r['load_kg'] for r in sel]
            v = [1e3 * r['mean_velocity_m_s'] for r in sel]
            try:
                F_block, v0 = load_line([r['load_kg'] for r in sel],
                                        [r['mean_velocity_m_s'] for r in sel])
                label = (f'{f:g} Hz: F_block {F_block:.1f} N, '
                         f'P_max {max_power(F_block, v0):.2f} W')
                ax.plot([0, F_block], [1e3 * v0, 0], ':', color='gray')
            except ValueError:
                label = f'{f:g} Hz'
            ax.plot(F, v, 'o-', label=label)
        ax.set_xlabel('load force m_L g [N]')
        ax.set_ylabel('mean output velocity [mm/s]')
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _print_table(rows, out):
    out.write(f'{"f [Hz]":>8} {"load [kg]":>9} {"v_mean [mm/s]":>13} {"v_steady [mm/s]":>15} '
              f'{"flow [cc/s]":>11} {"P_ch max [MPa]":>14} {"P_h max [MPa]":>13} '
              f'{"wall [s]":>8}\n')
    for r in rows:
        out.write(f'{r["frequency_hz"]:8g} {r["load_kg"]:9g} {1e3 * r["mean_velocity_m_s"]:13.2f} '
                  f'{1e3 * r["steady_velocity_m_s"]:15.2f} {1e6 * r["flow_m3_s"]:11.2f} '
                  f'{1e-6 * r["peak_chamber_pressure_pa"]:14.3f} '
                  f'{1e-6 * r["peak_manifold_pressure_pa"]:13.3f} {r["wall_s"]:8.2f}'
                  + ('' if r['status'] == 'ok' else f'  FAILED: {r["status"]}') + '\n')


def main(argv=None):
    """Run the sweep CLI; return the exit code (0 ok, 1 failed case, 2 bad input)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        params = load_preset(args.preset, **dict(args.overrides))
    except (ValueError, FileNotFoundError) as exc:
        parser.error(str(exc))
    top = derive(params).f_input_max
    past = [f for f in args.frequencies if f > top]
    if past:  # the fit runs away there: pmn_pt showed 1.1 m/s at 2.5 kHz
        parser.error(f'--frequencies {past[0]:g} Hz: allowed up to {top:g} Hz '
                     f'({input_range_reason(top)}; --set it to extrapolate)')
    progress = Progress('sweep')
    try:
        with engine_from_args(parser, args) as engine:
            rows = run_sweep(params, args.frequencies, args.loads, amplitude=args.amplitude,
                             cycles=args.cycles, method=args.method, step_s=args.step,
                             mode='serial' if args.serial else 'batch', engine=engine,
                             progress=progress, preset=args.preset, lumps=args.lumps)
    except ValueError as exc:
        progress.close()
        parser.error(str(exc))
    progress.close()
    _print_table(rows, sys.stdout)
    if args.csv:
        write_csv(rows, args.csv)
    if args.plot:
        plot_sweep(rows, args.plot, title=args.preset)
    return 0 if all(r['status'] == 'ok' for r in rows) else 1


if __name__ == '__main__':  # pragma: no cover
    sys.exit(main())
