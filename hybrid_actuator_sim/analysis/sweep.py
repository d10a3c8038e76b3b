"""
Frequency and load sweeps: many independent runs from rest, as one vectorised batch.

Each case (frequency f, hung load m_L) runs ``cycles`` pumping cycles from the rest state;
its figures are the mean velocity (slope over the whole run), the steady velocity (slope
over the last half), the output flow, the peak chamber and manifold pressures, and the
steady peak chamber pressure (over the last half: from rest the first strokes, against a
line still at rest, spike above the cycle that follows). The cases
share one state array of shape (n_cases, n_states): a step costs about as much for ten cases
as for one, so a sweep is far cheaper as a batch than case by case. Cases are ordered by
duration and leave the batch when they finish. An engine with several workers (see
:mod:`hybrid_actuator_sim.execution`) gets the cases as balanced groups, each a
:class:`SweepTask` it runs as a batch.
"""

from dataclasses import dataclass
from functools import partial
import time

import numpy as np

from ..execution import InProcessEngine
from ..integrators import RunSpec
from ..model.commands import Commands
from .metrics import SlopeAccumulator

__all__ = ['CSV_COLUMNS', 'SweepTask', 'run_sweep', 'run_sweep_task', 'sweep_cases']

#: Columns of a sweep row, in CSV order.
CSV_COLUMNS = ('preset', 'frequency_hz', 'load_kg', 'amplitude', 'cycles', 'method', 'step_s',
               'mean_velocity_m_s', 'steady_velocity_m_s', 'flow_m3_s',
               'peak_chamber_pressure_pa', 'steady_peak_chamber_pressure_pa',
               'peak_manifold_pressure_pa', 'status', 'wall_s')

_CHUNK_STEPS = 2000  # steps per recorded block (bounds memory; one progress call each)


def sweep_cases(frequencies_hz, loads_kg=(0.0,)):
    """Return the (frequency [Hz], load [kg]) pairs of a sweep: every load at every f."""
    freqs = [float(f) for f in frequencies_hz]
    loads = [float(m) for m in loads_kg]
    for f in freqs:
        if not f > 0 or not np.isfinite(f):
            raise ValueError(f'frequency {f!r} Hz: a sweep needs frequencies > 0')
    for m in loads:
        if not m >= 0 or not np.isfinite(m):
            raise ValueError(f'load {m!r} kg: allowed range [0, inf)')
    if not freqs or not loads:
        raise ValueError('a sweep needs at least one frequency and one load')
    return [(f, m) for m in loads for f in freqs]


def run_sweep(params, frequencies_hz, loads_kg=(0.0,), amplitude=1.0, cycles=10,
              method='rk4', step_s=None, mode='batch', engine=None, progress=None, preset='',
              lumps='preset'):
    """
    Run a sweep and return one dict per case with the keys of ``CSV_COLUMNS``.

    Parameters
    ----------
    params : ActuatorParameters
        The parameter set.
    frequencies_hz, loads_kg : sequences of float
        Pumping frequencies f [Hz] (> 0) and hung loads m_L [kg] (>= 0); every pair runs.
    amplitude : float
        Drive amplitude a in [0, 1].
    cycles : float
        Pumping cycles per case, from rest.
    method, step_s : str, float
        Integrator and its step [s] (default: for ``staggered`` the set's real-time step,
        ``realtime_step_s``, as the node runs it; else the method's own).
    mode : {'batch', 'serial'}
        One vectorised batch, or one case at a time (for comparison).
    engine : Engine, optional
        Where the cases run (:mod:`hybrid_actuator_sim.execution`; default: this process).
        With several workers the cases go as one balanced batch per worker.
    progress : callable(done, total), optional
        Called now and then with case-steps done and in all.
    preset : str
        Name recorded in the rows.
    lumps : {'preset', 'realtime'}
        'realtime' gives the staggered method the lump counts it affords at its step
        (as the node does); 'preset' keeps the parameter set's own.

    """
    cases = sweep_cases(frequencies_hz, loads_kg)
    if not cycles > 0:
        raise ValueError(f'cycles = {cycles!r}: must be > 0')
    if mode not in ('batch', 'serial'):
        raise ValueError(f"mode = {mode!r}: allowed 'batch' or 'serial'")
    run = RunSpec.of(params, method, step_s, lumps)
    step_s = run.step_s
    # One integrator built (and dropped) here refuses a bad step, lump count or operating
    # point before any task is shipped.
    run.integrator(Commands.make(max(f for f, _ in cases), amplitude, max(m for _, m in cases)))
    engine = InProcessEngine() if engine is None else engine
    if mode == 'serial':
        groups = [[c] for c in cases]
    elif engine.workers > 1:
        groups = _balanced_groups(cases, cycles, engine.workers)
    else:
        groups = [cases]
    tasks = [SweepTask(run, tuple(g), amplitude, cycles, preset) for g in groups]
    steps = [sum(round(cycles / f / step_s) for f, _ in g) for g in groups]
    total = sum(steps)
    done = [0]

    def report(n):
        done[0] += n
        if progress is not None:
            progress(done[0], total)

    if engine.in_process:  # the batch reports its progress chunk by chunk
        run = partial(run_sweep_task, progress=report)
        parts = engine.map(run, tasks)
    else:
        parts = [None] * len(tasks)
        for i, part in engine.as_completed(run_sweep_task, tasks):
            parts[i] = part
            report(steps[i])
    rows = [r for part in parts for r in part]
    key = {c: i for i, c in enumerate(cases)}
    rows.sort(key=lambda r: key[(r['frequency_hz'], r['load_kg'])])
    return rows


@dataclass(frozen=True)
class SweepTask:
    """
    One batch of a sweep, as shipped to an engine: a run's numerics and its cases.

    ``cases`` are (frequency [Hz], hung load [kg]) pairs, all run with ``amplitude`` for
    ``cycles`` pumping cycles as ``run`` (a :class:`~hybrid_actuator_sim.integrators.RunSpec`)
    says.
    """

    run: RunSpec
    cases: tuple
    amplitude: float
    cycles: float
    preset: str = ''

    def describe(self):
        """Name the task's cases for an error message."""
        cases = ', '.join(f'{f:g} Hz/{m:g} kg' for f, m in self.cases)
        return (f'{self.preset or "sweep"}: {cases}, amplitude {self.amplitude:g}, '
                f'{self.run.method}')


def run_sweep_task(task, progress=None):
    """Run a :class:`SweepTask` as one batch; return its rows (order of completion)."""
    return _run_batch(task.run, list(task.cases), task.amplitude, task.cycles, task.preset,
                      progress)


def _balanced_groups(cases, cycles, n):
    """Split cases into ``n`` groups of similar simulated duration (longest first)."""
    groups = [[] for _ in range(n)]
    load = [0.0] * n
    for c in sorted(cases, key=lambda c: -cycles / c[0]):
        i = load.index(min(load))
        groups[i].append(c)
        load[i] += cycles / c[0]
    return [g for g in groups if g]


def _run_batch(run, cases, amplitude, cycles, preset, progress=None):
    """
    Run ``cases`` as one batch; return their rows (order of completion).

    Single-case methods (``batched = False``) run the cases one after another.
    """
    if not run.integrator_class.batched and len(cases) > 1:
        return [row for case in cases
                for row in _run_batch(run, [case], amplitude, cycles, preset, progress)]
    d, step_s = run.derived, run.step_s
    lay = d.layout
    f = np.array([c[0] for c in cases])
    m = np.array([c[1] for c in cases])
    order = np.argsort(cycles / f, kind='stable')
    f, m = f[order], m[order]
    end_step = np.round(cycles / f / step_s).astype(int)
    half_step = end_step // 2
    integ = run.integrator(Commands.make(f, amplitude, m))
    n = len(f)
    y0 = integ.y
    full = SlopeAccumulator(n, 0.0, y0[:, lay.x_L])
    half = SlopeAccumulator(n, 0.0, y0[:, lay.x_L])
    full.add([0.0], y0[None, :, lay.x_L])
    half.add([0.0], y0[None, :, lay.x_L], (half_step == 0)[None, :])
    peak_ch = y0[:, lay.P_ch].copy()
    peak_ch_half = np.where(half_step == 0, y0[:, lay.P_ch], -np.inf)
    peak_h = y0[:, lay.P_h].copy()
    rows = []
    wall_share = np.zeros(n)
    tic = time.perf_counter()
    while len(f):
        steps = min(int(end_step[0]) - integ.nstep, _CHUNK_STEPS)
        first_step = integ.nstep + 1
        t, y = integ.advance(steps * integ.h, record_every=1)
        k = first_step + np.arange(len(t))
        x = y[:, :, lay.x_L]
        in_half = k[:, None] >= half_step[None, :]
        full.add(t, x)
        half.add(t, x, in_half)
        if len(t):
            np.maximum(peak_ch, y[:, :, lay.P_ch].max(axis=0), out=peak_ch)
            np.maximum(peak_ch_half, np.where(in_half, y[:, :, lay.P_ch], -np.inf).max(axis=0),
                       out=peak_ch_half)
            np.maximum(peak_h, y[:, :, lay.P_h].max(axis=0), out=peak_h)
        toc = time.perf_counter()
        wall_share += (toc - tic) / len(f)
        tic = toc
        if progress is not None:
            progress(steps * len(f))
        done = (end_step <= integ.nstep) | integ.failed
        if not np.any(done):
            continue
        v_full, v_half = full.slope(), half.slope()
        for i in np.flatnonzero(done):
            ok = not integ.failed[i]
            nan = float('nan')
            rows.append({
                'preset': preset, 'frequency_hz': float(f[i]), 'load_kg': float(m[i]),
                'amplitude': float(amplitude), 'cycles': cycles, 'method': run.method,
                'step_s': step_s,
                'mean_velocity_m_s': float(v_full[i]) if ok else nan,
                'steady_velocity_m_s': float(v_half[i]) if ok else nan,
                'flow_m3_s': float(d.A_o * v_full[i]) if ok else nan,
                'peak_chamber_pressure_pa': float(peak_ch[i]) if ok else nan,
                'steady_peak_chamber_pressure_pa': float(peak_ch_half[i]) if ok else nan,
                'peak_manifold_pressure_pa': float(peak_h[i]) if ok else nan,
                'status': 'ok' if ok else integ.message,
                'wall_s': float(wall_share[i]),
            })
        keep = ~done
        f, m, end_step, half_step = f[keep], m[keep], end_step[keep], half_step[keep]
        peak_ch, peak_h, wall_share = peak_ch[keep], peak_h[keep], wall_share[keep]
        peak_ch_half = peak_ch_half[keep]
        full.select(keep)
        half.select(keep)
        if len(f):
            integ.select(keep)
    return rows
