"""
Calibration: fit physical parameters so the model matches measured actuator data.

Measured points (frequency, hung load or force, amplitude, mean velocity, optionally the
peak manifold pressure) are simulated with the real-time method from rest to a steady
velocity; :func:`calibrate` adjusts the chosen parameters within bounds with
``scipy.optimize.least_squares`` (in log coordinates, so parameters of any magnitude are
scaled alike). A point marked ``is_peak`` is the measured maximum over frequency (MODEL.md
§6 reports peaks): the model is also run at f - 8, 7, ..., 1 and f + 1, 2, 3, 4, 6, 8 times
``peak_delta_hz`` and penalised wherever it is faster there (a curve can be locally flat at
f yet peak far below it).
"""

import csv
from dataclasses import dataclass, field
import math

import numpy as np

from ..execution import InProcessEngine
from ..integrators import make_integrator
from ..model.commands import Commands, input_range_reason
from ..model.derived import derive
from ..model.parameters import amplifier_overrides, parameter_info
from ..model.state import TRACE_SIGNALS
from .metrics import steady_velocity

__all__ = ['MeasuredPoint', 'FitParameter', 'CalibrationResult', 'PointRun', 'run_point',
           'read_measurements', 'read_log_points', 'parse_fit', 'check_input_range',
           'simulate_point', 'calibrate']

_REQUIRED = ('frequency_hz', 'amplitude', 'mean_velocity_m_s')
_OPTIONAL = ('load_kg', 'force_n', 'bias_pressure_pa', 'amplifier', 'peak_manifold_pressure_pa',
             'is_peak')
# Multiples of peak_delta_hz. Far above as far as below: a joint fit over several conditions
# otherwise finds descriptions whose true maximum sits 400 Hz above the measured one.
_PEAK_OFFSETS = (-8, -7, -6, -5, -4, -3, -2, -1, 1, 2, 3, 4, 6, 8)
_PEAK_WEIGHT = 3.0  # a peak in the wrong place misleads more than a few % of magnitude
_PEAK_RANGE_HZ = (100.0, 1000.0)  # flanks are checked within the pumping range only


@dataclass(frozen=True)
class MeasuredPoint:
    """One measurement: operating point and measured figures (SI units)."""

    frequency_hz: float
    amplitude: float
    mean_velocity_m_s: float
    load_kg: float = 0.0
    force_n: float = 0.0
    peak_manifold_pressure_pa: float = math.nan
    is_peak: bool = False
    cycles: float = math.nan  # cycles from rest the measurement spans, if known (a log)
    bias_pressure_pa: float = math.nan  # gauge bias of the test; NaN: the set's own
    amplifier: str = ''  # a preset whose input model (amplifier) the test used; '': own


@dataclass(frozen=True)
class FitParameter:
    """A parameter to fit, with its bounds (SI units, both inclusive)."""

    name: str
    low: float
    high: float


@dataclass
class CalibrationResult:
    """Outcome of :func:`calibrate`."""

    params: object  # the fitted ActuatorParameters
    fitted: dict  # name -> fitted value
    start: dict  # name -> start value
    bounds: dict  # name -> (low, high)
    residuals_start: np.ndarray
    residuals_final: np.ndarray
    simulated: list  # per point: (steady velocity, peak manifold pressure) at the fit
    evaluations: int
    warnings: list = field(default_factory=list)

    @property
    def rms_start(self):
        """Return the root-mean-square residual before fitting."""
        return float(np.sqrt(np.mean(self.residuals_start ** 2)))

    @property
    def rms_final(self):
        """Return the root-mean-square residual after fitting."""
        return float(np.sqrt(np.mean(self.residuals_final ** 2)))


def _number(row, key, line, path):
    try:
        value = float(row[key])
    except (TypeError, ValueError):
        raise ValueError(f'{path} line {line}: {key} = {row[key]!r} is not a number') from None
    if not math.isfinite(value) and key != 'peak_manifold_pressure_pa':
        raise ValueError(f'{path} line {line}: {key} = {row[key]!r} must be finite')
    return value


#: The highest pumping frequency a measured point may have [Hz]: ten times the prototypes'
#: range, and what a 10 us step still resolves (MIN_STEPS_PER_CYCLE steps per cycle).
MAX_MEASURED_FREQUENCY_HZ = 5000.0


def read_measurements(path):
    """
    Read measured points from CSV; raise ``ValueError`` naming the file, line and column.

    Columns: ``frequency_hz`` ((0, 5000] Hz), ``amplitude`` ([0, 1]), ``mean_velocity_m_s``
    (> 0) and at least one of ``load_kg`` (hung mass) and ``force_n`` (external force);
    optional ``bias_pressure_pa`` (the test's gauge bias, a working input with entrained
    air, MODEL.md §7.3; empty: the set's own), ``amplifier`` (a preset whose input model
    the test used, ``INPUT_FIELDS``; empty: the set's own), ``peak_manifold_pressure_pa``
    (empty: not measured) and ``is_peak`` (0/1).
    """
    with open(path, newline='', encoding='utf-8') as fh:
        reader = csv.DictReader(fh)
        columns = reader.fieldnames or []
        missing = [c for c in _REQUIRED if c not in columns]
        if missing or not ({'load_kg', 'force_n'} & set(columns)):
            need = missing + ([] if {'load_kg', 'force_n'} & set(columns)
                              else ['load_kg or force_n'])
            raise ValueError(f'{path}: missing column(s) {", ".join(need)}; required '
                             f'{", ".join(_REQUIRED)} and load_kg or force_n')
        unknown = [c for c in columns if c not in _REQUIRED + _OPTIONAL]
        if unknown:
            raise ValueError(f'{path}: unknown column(s) {", ".join(unknown)}; allowed '
                             f'{", ".join(_REQUIRED + _OPTIONAL)}')
        points = []
        for line, row in enumerate(reader, start=2):
            f = _number(row, 'frequency_hz', line, path)
            a = _number(row, 'amplitude', line, path)
            if not 0 < f <= MAX_MEASURED_FREQUENCY_HZ:
                raise ValueError(f'{path} line {line}: frequency_hz = {f:g}: allowed range '
                                 f'(0, {MAX_MEASURED_FREQUENCY_HZ:g}] Hz (the prototypes pump '
                                 'at 100-1000 Hz)')
            if not 0.0 <= a <= 1.0:
                raise ValueError(f'{path} line {line}: amplitude = {a:g}: allowed [0, 1]')
            load = _number(row, 'load_kg', line, path) if row.get('load_kg') else 0.0
            if load < 0:
                raise ValueError(f'{path} line {line}: load_kg = {load:g}: must be >= 0')
            v = _number(row, 'mean_velocity_m_s', line, path)
            if not v > 0:
                raise ValueError(f'{path} line {line}: mean_velocity_m_s = {v:g}: must be > 0 '
                                 '(the pump only extends; a stalled point has no speed to fit)')
            p = row.get('peak_manifold_pressure_pa') or ''
            points.append(MeasuredPoint(
                frequency_hz=f, amplitude=a, mean_velocity_m_s=v,
                load_kg=load,
                force_n=_number(row, 'force_n', line, path) if row.get('force_n') else 0.0,
                peak_manifold_pressure_pa=float(p) if p.strip() else math.nan,
                bias_pressure_pa=_bias(row, line, path), amplifier=_amplifier(row, line, path),
                is_peak=(row.get('is_peak') or '0').strip() in ('1', 'true', 'True')))
    if not points:
        raise ValueError(f'{path}: no measured points')
    return points


#: Fewest whole pumping cycles a log segment must move for to make a data point.
MIN_LOG_CYCLES = 20


def read_log_points(paths, min_cycles=MIN_LOG_CYCLES):
    """
    Return (points, skipped) from a recorded log: one MeasuredPoint per usable segment.

    A segment of constant commands (:mod:`hybrid_actuator_sim.logs.review`) is usable if the
    drive is on and the shaft moves, off the stops, for ``min_cycles`` whole cycles or more
    in one stretch, extending. Its point is the steady velocity: the least-squares slope of
    the position (the high-rate trace where recorded) over the last half of that stretch,
    as :func:`simulate_point` measures a run. A segment opened by a ``~/reset`` that stays
    off the far stop (or a log's first, recorded from the first tick) is a run from rest:
    its point carries its cycles, and the fit simulates exactly that run. ``skipped`` lists
    (segment label, reason) for the others.
    """
    from ..logs.columns import load_log
    from ..logs.review import segments, shaft

    log = load_log(paths)
    sh = shaft(log)
    tick = float(np.median(np.diff(sh.t))) if len(sh.t) > 1 else 1e-3
    points, skipped = [], []
    segs = segments(log, sh)
    for seg in segs:
        c = seg.commands
        f, a = c.get('drive_frequency', 0.0), c.get('drive_amplitude', 0.0)
        label = f'{seg.t_start:.3f} s ({seg.label})'
        if not (f > 0 and a > 0):
            skipped.append((label, 'drive off'))
            continue
        # From rest: opened by a reset, or the run's first tick (recorded from the start).
        opened = 'reset' in seg.label or (seg is segs[0] and len(sh.t) and
                                          abs(sh.t[0] - tick) < tick / 2 and
                                          abs(seg.t_start - tick) < tick / 2)
        from_rest = opened and not seg.seconds.get('far')
        if from_rest:  # the run from rest: from the reset's tick to the segment's end
            t0, t1 = seg.t_start - tick, seg.t_end - tick
        else:  # the longest stretch off the stops, of which the last half is steady
            moves = [(b - s0, s0, b) for s0, b, st in seg.spans if st == 'moving']
            _, t0, t1 = max(moves) if moves else (0.0, seg.t_start, seg.t_start)
        if (t1 - t0) * f < min_cycles:
            skipped.append((label, f'moves for fewer than {min_cycles} cycles off the stops'))
            continue
        sel = (sh.fine_t > t0) & (sh.fine_t <= t1 + 1e-9)
        v = steady_velocity(sh.fine_t[sel] - t0, sh.fine_x[sel])
        if not v > 0:
            skipped.append((label, f'not extending ({1e3 * v:.2f} mm/s)'))
            continue
        points.append(MeasuredPoint(
            frequency_hz=f, amplitude=a, mean_velocity_m_s=v, load_kg=c.get('load_mass', 0.0),
            force_n=c.get('load_force', 0.0),
            cycles=(t1 - t0) * f if from_rest else math.nan))
    return points, skipped


def parse_fit(text, params):
    """
    Parse ``name=low:high`` into a :class:`FitParameter`, checked against ``params``.

    The name must be a numeric physical parameter, ``low < high`` within its allowed
    range, and the start value (the preset's) inside the bounds.
    """
    name, sep, bounds = text.partition('=')
    name = name.strip()
    info = parameter_info()
    if not sep or ':' not in bounds:
        raise ValueError(f'--fit {text!r}: expected name=low:high')
    if name not in info or info[name]['kind'] is not float:
        floats = sorted(n for n, m in info.items() if m['kind'] is float)
        raise ValueError(f'--fit {name!r}: not a numeric physical parameter; allowed: '
                         f'{", ".join(floats)}')
    try:
        low, high = (float(v) for v in bounds.split(':'))
    except ValueError:
        raise ValueError(f'--fit {text!r}: bounds must be numbers low:high') from None
    meta = info[name]
    if not (math.isfinite(low) and math.isfinite(high) and low < high and low > 0):
        raise ValueError(f'--fit {name}: bounds {low:g}:{high:g} must be finite with '
                         '0 < low < high (fits run in log coordinates)')
    if low < meta['low'] or high > meta['high']:
        raise ValueError(f'--fit {name}: bounds {low:g}:{high:g} leave its allowed range '
                         f"[{meta['low']:g}, {meta['high']:g}]")
    start = getattr(params, name)
    if not low <= start <= high:
        raise ValueError(f'--fit {name}: bounds {low:g}:{high:g} exclude the start value '
                         f'{start:g} {meta["unit"]}')
    return FitParameter(name, low, high)


def _bias(row, line, path):
    """Return a row's bias_pressure_pa [Pa, gauge], NaN where empty (the set's own)."""
    if not (row.get('bias_pressure_pa') or '').strip():
        return math.nan
    value, allowed = _number(row, 'bias_pressure_pa', line, path), parameter_info()[
        'bias_pressure']
    if not allowed['low'] <= value <= allowed['high']:
        raise ValueError(f'{path} line {line}: bias_pressure_pa = {value:g}: allowed '
                         f'[{allowed["low"]:g}, {allowed["high"]:g}] Pa (gauge)')
    return value


def _amplifier(row, line, path):
    """Return a row's amplifier (a preset whose input model the test used), '' if empty."""
    name = (row.get('amplifier') or '').strip()
    if name:
        try:
            amplifier_overrides(name)
        except (OSError, ValueError) as exc:
            raise ValueError(f'{path} line {line}: amplifier = {name!r}: {exc}') from None
    return name


_T, _X_L, _P_H = (TRACE_SIGNALS.index(name) for name in ('t', 'x_L', 'P_h'))


def _run(params, f, a, m, F, cycles, bias=math.nan, amplifier='', faults=None):
    """Return (steady velocity [m/s], peak manifold pressure [Pa]) of one run from rest."""
    if math.isfinite(bias):
        params = params.with_overrides(bias_pressure=bias)
    if amplifier:
        params = params.with_overrides(**amplifier_overrides(amplifier))
    integ = make_integrator(params, 'staggered', Commands.make(f, a, m, F))
    if faults is not None and faults.active():
        integ.set_faults(faults)
    # Every step's trace row, not its full state: the same t, x_L and P_h (a peak lies
    # above the floor the trace clamps to), at 0.6 of the time (the state's 30-value rows
    # and their array cost 2.5x the bare run).
    trace = integ.advance_trace(cycles / f, 1)
    if integ.status != 'running':
        return math.nan, math.nan
    v = steady_velocity(trace[:, _T], trace[:, _X_L])
    return v, float(trace[:, _P_H].max())


def check_input_range(params, points):
    """
    Raise ``ValueError`` naming the first point past the frequencies its input was measured at.

    A polynomial input model (the PMN-PT stack's G(f)) holds only over its tests
    (``input_polynomial_max_frequency``); past them the fit runs away and the model with
    it (pmn_pt diverges from 2.5 kHz), so such a point has nothing to fit. A point's own
    ``amplifier`` is the input model it is checked with.
    """
    for i, p in enumerate(points, start=1):
        q = params.with_overrides(**amplifier_overrides(p.amplifier)) if p.amplifier \
            else params
        top = derive(q).f_input_max
        if p.frequency_hz > top:
            raise ValueError(f'point {i} ({p.frequency_hz:g} Hz, amplitude {p.amplitude:g}): '
                             f'frequency_hz = {p.frequency_hz:g} Hz: allowed range (0, '
                             f'{top:g}] ({input_range_reason(top)})')


def simulate_point(params, point, cycles=30, faults=None):
    """
    Return (steady velocity [m/s], peak manifold pressure [Pa]) at a measured point.

    ``faults`` (a Faults, optional) runs it with physical faults set: a mechanism to try.
    """
    return run_point(PointRun(params, point.frequency_hz, point.amplitude, point.load_kg,
                              point.force_n, cycles, bias_pressure_pa=point.bias_pressure_pa,
                              amplifier=point.amplifier, faults=faults))


@dataclass(frozen=True)
class PointRun:
    """One run from rest, as shipped to an engine: a parameter set and its commands (SI)."""

    params: object
    frequency_hz: float
    amplitude: float
    load_kg: float
    force_n: float
    cycles: float
    trial: str = ''  # the fitted values of this trial, for an error message
    bias_pressure_pa: float = math.nan  # the test's bias; NaN: the set's own
    amplifier: str = ''  # the test's amplifier: a preset's input model; '': the set's own
    faults: object = None  # physical faults to run with (a Faults), if any

    def describe(self):
        """Name the run and the trial's parameters for an error message."""
        bias = (f', bias {self.bias_pressure_pa:g} Pa' if math.isfinite(self.bias_pressure_pa)
                else '') + (f', amplifier of {self.amplifier}' if self.amplifier else '')
        return (f'{self.frequency_hz:g} Hz, amplitude {self.amplitude:g}, '
                f'{self.load_kg:g} kg, {self.force_n:g} N{bias}; '
                f'{self.trial or "start values"}')


def run_point(run):
    """Return (steady velocity [m/s], peak manifold pressure [Pa]) of a :class:`PointRun`."""
    return _run(run.params, run.frequency_hz, run.amplitude, run.load_kg, run.force_n,
                run.cycles, run.bias_pressure_pa, run.amplifier, run.faults)


def _point_runs(params, points, cycles, peak_delta_hz, trial=''):
    """Return the runs an evaluation needs: per point its own, then its peak flanks."""
    runs = []
    for p in points:
        own = p.cycles if math.isfinite(p.cycles) else cycles  # a log's segment: its own
        runs.append(PointRun(params, p.frequency_hz, p.amplitude, p.load_kg, p.force_n,
                             own, trial, p.bias_pressure_pa, p.amplifier))
        if p.is_peak:
            runs += [PointRun(params, p.frequency_hz + df, p.amplitude, p.load_kg, p.force_n,
                              cycles, trial, p.bias_pressure_pa, p.amplifier)
                     for df in _flank_offsets(p, peak_delta_hz)]
    return runs


def _flank_offsets(point, peak_delta_hz):
    """Return the frequency offsets [Hz] of a peak point's flanks, within the pumping range."""
    return [df for df in (k * peak_delta_hz for k in _PEAK_OFFSETS)
            if _PEAK_RANGE_HZ[0] <= point.frequency_hz + df <= _PEAK_RANGE_HZ[1]]


def _residuals(points, results, peak_delta_hz, v_scale):
    """Return (residuals, per point (v, p_h)) from the results of :func:`_point_runs`."""
    res, sims = [], []
    results = iter(results)
    for p in points:
        v, p_h = next(results)
        sims.append((v, p_h))
        res.append((v - p.mean_velocity_m_s) / v_scale)
        if math.isfinite(p.peak_manifold_pressure_pa):
            res.append((p_h - p.peak_manifold_pressure_pa) / p.peak_manifold_pressure_pa)
        if p.is_peak:
            for _ in _flank_offsets(p, peak_delta_hz):
                v_side, _ = next(results)
                res.append(_PEAK_WEIGHT * max(0.0, v_side - v) / v_scale)
    r = np.array(res)
    return np.where(np.isfinite(r), r, 10.0), sims  # a diverged run counts as far off


def _evaluate(engine, trials, points, cycles, peak_delta_hz, v_scale):
    """Return [(residuals, sims)] per (params, label) trial, all runs in one engine batch."""
    plans = [_point_runs(params, points, cycles, peak_delta_hz, label)
             for params, label in trials]
    results = iter(engine.map(run_point, [run for plan in plans for run in plan]))
    return [_residuals(points, [next(results) for _ in plan], peak_delta_hz, v_scale)
            for plan in plans]


class _BudgetSpent(Exception):
    """The local fit has used its ``max_evaluations``."""


def calibrate(params, points, fit, cycles=30, peak_delta_hz=50.0, max_evaluations=60,
              global_samples=0, seed=0, progress=None, engine=None):
    """
    Fit ``fit`` (FitParameters) so the model matches ``points``; return the result.

    Parameters
    ----------
    params : ActuatorParameters
        The start (a preset, possibly with overrides).
    points : list of MeasuredPoint
        The measurements.
    fit : list of FitParameter
        Parameters to adjust, with bounds.
    cycles : float
        Pumping cycles per simulated point (steady velocity over the last half).
    peak_delta_hz : float
        Unit offset [Hz] of the peak condition for points marked ``is_peak``.
    max_evaluations : int
        Budget of residual evaluations of the local fit, its finite-difference Jacobians
        included (the global samples come on top); it is never exceeded.
    global_samples : int
        Random starts (uniform in log coordinates, reproducible with ``seed``) evaluated
        before the local fit, which then starts from the best of them and the preset: the
        measured peaks can lie in a basin far from the reference set.
    seed : int
        Seed of the random starts.
    progress : callable(evaluations, rms), optional
        Called after each evaluation.
    engine : Engine, optional
        Where the runs go (:mod:`hybrid_actuator_sim.execution`; default: this process).

    """
    from scipy.optimize import least_squares

    if not fit:
        raise ValueError('nothing to fit: give at least one parameter with bounds')
    check_input_range(params, points)
    v_scale = max(abs(p.mean_velocity_m_s) for p in points) or 1.0
    lo = np.log([f.low for f in fit])
    hi = np.log([f.high for f in fit])
    start = {f.name: getattr(params, f.name) for f in fit}
    x0 = np.log([start[f.name] for f in fit])
    # Keep the start strictly inside the bounds (least_squares needs an interior point).
    x0 = np.clip(x0, lo + 1e-9 * (hi - lo), hi - 1e-9 * (hi - lo))
    engine = InProcessEngine() if engine is None else engine
    count = [0]

    def trial(x):
        values = {f.name: float(np.exp(v)) for f, v in zip(fit, x)}
        label = ', '.join(f'{k} = {v:g}' for k, v in values.items())
        return params.with_overrides(**values), label

    def evaluate(xs):
        out = _evaluate(engine, [trial(x) for x in xs], points, cycles, peak_delta_hz,
                        v_scale)
        for r, _ in out:
            count[0] += 1
            if progress is not None:
                progress(count[0], float(np.sqrt(np.mean(r ** 2))))
        return [r for r, _ in out]

    local = {'count': 0, 'best': None, 'cost': math.inf}

    def fun(x):
        # scipy's max_nfev does not count the finite-difference Jacobian's evaluations,
        # so the budget is kept here: past it the fit stops at the best point it saw.
        if local['count'] >= max_evaluations:
            raise _BudgetSpent
        local['count'] += 1
        r = evaluate([x])[0]
        cost = float(np.sum(r ** 2))
        if cost < local['cost']:
            local.update(best=np.array(x, dtype=float), cost=cost)
        return r

    (r0, sims0), = _evaluate(engine, [(params, '')], points, cycles, peak_delta_hz, v_scale)
    rng = np.random.default_rng(seed)
    best, best_cost = x0, float(np.sum(r0 ** 2))
    starts = [lo + rng.random(len(fit)) * (hi - lo) for _ in range(global_samples)]
    for x, r in zip(starts, evaluate(starts) if starts else []):
        cost = float(np.sum(r ** 2))
        if cost < best_cost:
            best, best_cost = x, cost
    warnings = []
    try:
        x_fit = least_squares(fun, best, bounds=(lo, hi), diff_step=0.05,
                              max_nfev=max_evaluations, x_scale=np.maximum(hi - lo, 1e-3)).x
    except _BudgetSpent:
        x_fit = local['best'] if local['cost'] < best_cost else best
        warnings.append(f'the budget of {max_evaluations} evaluations ran out before the fit '
                        'converged: the best point it saw is kept (raise --max-evaluations)')
    if np.array_equal(x_fit, x0):  # nothing beat the start: keep it (exp(log(v)) may miss v)
        fitted_params, r1, sims, fitted = params, r0, sims0, dict(start)
    else:
        fitted_params, label = trial(x_fit)
        (r1, sims), = _evaluate(engine, [(fitted_params, label)], points, cycles,
                                peak_delta_hz, v_scale)
        fitted = {f.name: float(np.exp(v)) for f, v in zip(fit, x_fit)}
    for f, v in zip(fit, x_fit):
        span = np.log(f.high) - np.log(f.low)
        if min(v - np.log(f.low), np.log(f.high) - v) < 0.01 * span:
            warnings.append(f'{f.name} = {fitted[f.name]:g} is pinned at its bound '
                            f'[{f.low:g}, {f.high:g}]: the data want it beyond; widen the '
                            'bounds or fit another parameter')
    if np.sqrt(np.mean(r1 ** 2)) >= 0.99 * np.sqrt(np.mean(r0 ** 2)):
        warnings.append('the residual did not improve: the chosen parameters do not move '
                        'the model towards the data')
    return CalibrationResult(params=fitted_params, fitted=fitted, start=start,
                             bounds={f.name: (f.low, f.high) for f in fit},
                             residuals_start=r0, residuals_final=r1, simulated=sims,
                             evaluations=count[0], warnings=warnings)
