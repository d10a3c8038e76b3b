"""
``hybrid-actuator-calibrate``: fit a preset to measured data; write the fitted preset.

The work is :func:`hybrid_actuator_sim.analysis.calibration.calibrate`; this parses and
validates the arguments, writes the preset YAML with its provenance, prints the fit quality
and saves a PNG of measured against simulated.
"""

import argparse
import datetime
import math
import os
import sys

import numpy as np

from .. import __version__
from ..analysis.calibration import (MIN_LOG_CYCLES, calibrate, check_input_range, parse_fit,
                                    read_log_points, read_measurements)
from ..integrators import realtime_step_s
from ..model.derived import G, derive
from ..model.parameters import (load_preset, parse_override, preset_names, preset_path,
                                preset_text, read_preset)
from .common import Progress, add_engine_arguments, engine_from_args, positive_float

__all__ = ['build_parser', 'main', 'write_preset']

_EXAMPLES = """examples:
  hybrid-actuator-calibrate --preset pmn_pt --data config/calibration/pmn_pt.csv \\
      --fit reed_damping=0.3:4 --fit bulk_modulus=2e8:3e9 --out my_pmn.yaml --plot fit.png
  hybrid-actuator-calibrate ... --global-samples 16 --workers 2   (runs on local Dask)

CSV columns: frequency_hz, amplitude, mean_velocity_m_s and load_kg and/or force_n;
optional bias_pressure_pa (the test's bias: one fit over rows at several biases, with
air_fraction > 0), amplifier (a preset whose input model the test used),
peak_manifold_pressure_pa and is_peak (1: the maximum over f).
"""


def build_parser():
    """Return the argument parser of ``hybrid-actuator-calibrate``."""
    p = argparse.ArgumentParser(prog='hybrid-actuator-calibrate', description='Fit physical '
                                'parameters of a preset to measured points.',
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog=_EXAMPLES)
    p.add_argument('--preset', required=True, metavar='NAME|PATH', help='start parameter set')
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument('--data', metavar='CSV', help='measured points')
    source.add_argument('--log', nargs='+', metavar='MCAP', help='a recorded log (or split '
                        'series) with the topic contract: one point per constant-command '
                        'segment that moves')
    p.add_argument('--fit', action='append', default=[], metavar='NAME=LOW:HIGH',
                   help='a parameter to fit and its bounds (SI), repeatable')
    p.add_argument('--set', dest='overrides', action='append', default=[],
                   metavar='KEY=VALUE', help='override a parameter before fitting')
    p.add_argument('--out', required=True, metavar='YAML', help='the fitted preset to write')
    p.add_argument('--name', help='preset name recorded in the file (default: from --out)')
    p.add_argument('--plot', metavar='PNG', help='measured against simulated')
    p.add_argument('--cycles', type=positive_float, default=30.0,
                   help='pumping cycles per simulated point (default: %(default)s)')
    p.add_argument('--peak-delta', type=positive_float, default=50.0, metavar='HZ',
                   help='flank offset of the peak condition (default: %(default)s)')
    p.add_argument('--max-evaluations', type=int, default=60,
                   help='budget of model evaluations of the local fit (default: %(default)s)')
    p.add_argument('--global-samples', type=int, default=0, metavar='N',
                   help='random starts tried before the local fit (default: %(default)s)')
    p.add_argument('--seed', type=int, default=0, help='seed of the random starts')
    add_engine_arguments(p)
    return p


def write_preset(result, base_path, out, name, data_path, points, overrides=None):
    """
    Write the fitted preset: ``base:`` the base preset, what differs from it, provenance.

    ``overrides`` (the ``--set`` values, {name: value}) replace base values before the fit's
    and are recorded in the provenance as ``set``. A shipped base is named; any other is
    given by its absolute path.
    """
    base, _ = read_preset(base_path)
    stem = os.path.splitext(os.path.basename(base_path))[0]
    shipped = stem in preset_names() and os.path.samefile(preset_path(stem), base_path)
    base_ref = stem if shipped else os.path.abspath(base_path)
    overrides = dict(overrides or {})
    values = dict(overrides)
    values.update({k: float(v) for k, v in result.fitted.items()})
    # The fit holds at the step it was simulated at: pin it, so a later default cannot
    # silently change the calibrated model.
    step_s = realtime_step_s(derive(result.params))
    values['realtime_step'] = step_s
    provenance = {
        'data': data_path, 'date': datetime.date.today().isoformat(),
        'set': overrides, 'step_s': step_s,
        'fitted': {k: {'start': float(result.start[k]), 'value': float(v),
                       'bounds': [float(b) for b in result.bounds[k]]}
                   for k, v in result.fitted.items()},
        'rms_residual_start': result.rms_start, 'rms_residual_final': result.rms_final,
        'points': [_anchor(p, s) for p, s in zip(points, result.simulated)],
        'warnings': list(result.warnings),
    }
    text = preset_text(
        name, values, base=base_ref, provenance=provenance,
        writer='hybrid-actuator-calibrate (see provenance)',
        description=f'{base.get("name", "")} calibrated to {os.path.basename(data_path)} '
                    f'by hybrid-actuator-calibrate {__version__}',
        source=f'fitted from {base.get("name", base_path)} ({base.get("source", "")})')
    with open(out, 'w', encoding='utf-8') as fh:
        fh.write(text)


def _anchor(point, sim):
    """Return one point's provenance: its conditions, measured, simulated, residual."""
    out = {'frequency_hz': point.frequency_hz, 'amplitude': point.amplitude,
           'load_kg': point.load_kg, 'force_n': point.force_n}
    if math.isfinite(point.bias_pressure_pa):
        out['bias_pressure_pa'] = point.bias_pressure_pa
    if point.amplifier:
        out['amplifier'] = point.amplifier
    out.update(measured_m_s=point.mean_velocity_m_s, simulated_m_s=float(sim[0]),
               residual=float(sim[0] / point.mean_velocity_m_s - 1.0))
    return out


def _plot(points, result, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    f = [p.frequency_hz for p in points]
    ax.plot(f, [1e3 * p.mean_velocity_m_s for p in points], 'ko', label='measured')
    ax.plot(f, [1e3 * s[0] for s in result.simulated], 'rx', ms=9, label='calibrated model')
    for p, s in zip(points, result.simulated):
        if p.force_n or p.load_kg:
            ax.annotate(f'{p.force_n + G * p.load_kg:.0f} N', (p.frequency_hz, 1e3 * s[0]))
    ax.set_xlabel('pumping frequency [Hz]')
    ax.set_ylabel('mean velocity [mm/s]')
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


class UnusableLog(Exception):
    """A log with too few segments to fit to (exit 1, with the reasons)."""


def _log_points(paths):
    from ..logs.mcapfile import NotMcapError

    try:
        points, skipped = read_log_points(paths)
    except (NotMcapError, IsADirectoryError) as exc:
        raise ValueError(f'--log: {exc}') from None
    if len(points) < 2:
        why = '; '.join(f'{label}: {reason}' for label, reason in skipped) or 'no segments'
        raise UnusableLog(f'--log {" ".join(paths)}: {len(points)} usable segment(s), a fit '
                          f'needs 2 or more (a segment counts if the drive is on and the shaft '
                          f'moves {MIN_LOG_CYCLES}+ whole cycles off the stops). Skipped: '
                          f'{why}')
    print(f'{len(points)} data points from the log'
          + (f'; skipped {len(skipped)} segment(s): '
             + '; '.join(f'{label}: {reason}' for label, reason in skipped)
             if skipped else ''), file=sys.stderr)
    return points


def main(argv=None):
    """Run the calibration CLI; return 0, 1 if the fit is doubtful, 2 on bad input."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.max_evaluations < 1:
        parser.error(f'--max-evaluations {args.max_evaluations}: must be >= 1')
    if args.global_samples < 0:
        parser.error(f'--global-samples {args.global_samples}: must be >= 0')
    try:
        base_path = preset_path(args.preset)
        overrides = dict(parse_override(o) for o in args.overrides)
        params = load_preset(args.preset, **overrides)
        points = read_measurements(args.data) if args.data else _log_points(args.log)
        check_input_range(params, points)
        fit = [parse_fit(text, params) for text in args.fit]
        if not fit:
            raise ValueError('--fit: give at least one NAME=LOW:HIGH')
    except UnusableLog as exc:
        print(f'hybrid-actuator-calibrate: {exc}', file=sys.stderr)
        return 1
    except (ValueError, FileNotFoundError, OSError) as exc:
        parser.error(str(exc))
    progress = Progress('calibrate')
    with engine_from_args(parser, args) as engine:
        result = calibrate(params, points, fit, cycles=args.cycles,
                           peak_delta_hz=args.peak_delta, max_evaluations=args.max_evaluations,
                           global_samples=args.global_samples, seed=args.seed,
                           progress=lambda n, rms: progress(
                               n, args.max_evaluations + args.global_samples),
                           engine=engine)
    progress.close()
    name = args.name or os.path.splitext(os.path.basename(args.out))[0]
    write_preset(result, base_path, args.out, name, args.data or ' '.join(args.log), points,
                 overrides)
    print(f'{"parameter":28} {"start":>12} {"fitted":>12}   bounds')
    for f in fit:
        print(f'{f.name:28} {result.start[f.name]:12.5g} {result.fitted[f.name]:12.5g}   '
              f'[{f.low:g}, {f.high:g}]')
    print(f'rms residual {result.rms_start:.4f} -> {result.rms_final:.4f} '
          f'({result.evaluations} model evaluations)')
    print(f'{"f [Hz]":>7} {"amp.":>5} {"bias [MPa]":>10} {"load":>8} {"measured [mm/s]":>16} '
          f'{"model [mm/s]":>13} {"residual":>9}')
    for p, s in zip(points, result.simulated):
        load = f'{p.force_n + G * p.load_kg:.1f} N'
        bias = p.bias_pressure_pa if math.isfinite(p.bias_pressure_pa) else params.bias_pressure
        v = 1e3 * s[0] if math.isfinite(s[0]) else float('nan')
        print(f'{p.frequency_hz:7g} {p.amplitude:5g} {bias * 1e-6:10.3f} {load:>8} '
              f'{1e3 * p.mean_velocity_m_s:16.2f} {v:13.2f} '
              f'{v / (1e3 * p.mean_velocity_m_s) - 1.0:+9.1%}')
    for w in result.warnings:
        print(f'warning: {w}', file=sys.stderr)
    print(f'wrote {args.out}', file=sys.stderr)
    if args.plot:
        _plot(points, result, args.plot)
    return 1 if result.warnings or not np.isfinite(result.rms_final) else 0


if __name__ == '__main__':  # pragma: no cover
    sys.exit(main())
