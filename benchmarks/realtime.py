"""
Real-time factor and accuracy of the real-time method against RK4 at 1 us (0.5 us with air).

For the reference and hardware presets at 100, 200, ... 1000 Hz (no load, full amplitude,
20 cycles from rest): the real-time factor (simulated seconds per wall second, one core) of
the ``staggered`` method at the preset's real-time step (``realtime_step_s``: 10 us PMN,
6.25 us Terfenol-D, 6.25-8 us the hardware sets) with its real-time lump counts, its mean-velocity
error and its peak chamber-pressure errors against the reference RK4 at 1 us with the
preset's own lumps: over the run, which from rest is mostly the first strokes' spike, and
over its last half, the steady cycle's (``steady_peak_chamber_pressure_pa`` of the sweep).
With entrained air
(MODEL.md §7.3: the hardware presets) the oil is up to 5x stiffer at pressure, and RK4 at
1 us diverges on the short lumps: the reference runs at 0.5 us there (``rk4_step_s``), and
at half that where 0.5 us diverges too (``_rk4_figures``; the step that ran is printed).

The RK4 reference is slow (about 10 minutes for all presets, as a batch per preset); it is
cached in ``benchmarks/rk4_reference.json`` under a key that hashes the parameter set, the
settings and the model's code (``reference_key``), so it is recomputed when any of them
changes, or with ``--refresh``. Usage::

    python benchmarks/realtime.py [--presets a,b] [--step 1e-5] [--lumps preset] [--refresh]

``--step`` forces one step for every preset, and ``--lumps preset`` the presets' own lumps
at it; ``--lumps-of-step S`` the lumps of the step S (``--step 1.25e-5 --lumps-of-step
1e-5``: pmn_pt at an overload step of 12.5 us, as the node runs it).
"""

import argparse
import glob
import hashlib
import json
import os
import sys
import time

import numpy as np

import hybrid_actuator_sim
from hybrid_actuator_sim.analysis.metrics import mean_velocity
from hybrid_actuator_sim.analysis.sweep import run_sweep
from hybrid_actuator_sim.integrators import RunSpec
from hybrid_actuator_sim.integrators.realtime import realtime_lumps
from hybrid_actuator_sim.integrators.spec import LUMP_SETTINGS
from hybrid_actuator_sim.model import Commands, derive, load_preset

FREQUENCIES = [100.0 * k for k in range(1, 11)]
# The six reference sets of MODEL.md §4 and the three hardware descriptions, the Terfenol-D
# ones with both amplifiers (README, "Hardware presets"); the calibrated presets run at their
# own stable step (see README).
REFERENCE_PRESETS = ['pmn_pt', 'pmn_pt_300v', 'terfenol_51mm_lvc623', 'terfenol_51mm_lvc5050',
                     'terfenol_102mm_lvc623', 'terfenol_102mm_lvc5050', 'pmn_pt_hardware',
                     'terfenol_51mm_hardware', 'terfenol_102mm_hardware',
                     'terfenol_51mm_hardware_lvc5050', 'terfenol_102mm_hardware_lvc5050']
CYCLES = 20
CACHE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'rk4_reference.json')


#: What the RK4 reference depends on besides the parameter set: a change to any of these
#: files changes the key, so the cache can never go stale silently.
REFERENCE_CODE = ['model/*.py', 'integrators/base.py', 'integrators/rk4.py',
                  'analysis/sweep.py', 'analysis/metrics.py']


def rk4_step_s(params):
    """Return the RK4 reference's step [s]: 1 us (MODEL.md §5), 0.5 us with entrained air."""
    return 0.5e-6 if params.air_fraction > 0.0 else 1e-6


def reference_key(params):
    """Return the cache key of a preset's RK4 reference: a hash of what sets its numbers."""
    package = os.path.dirname(hybrid_actuator_sim.__file__)
    digest = hashlib.sha256(json.dumps(
        {'params': params.as_dict(), 'cycles': CYCLES, 'frequencies': FREQUENCIES,
         'method': 'rk4', 'step_s': rk4_step_s(params)}, sort_keys=True,
        default=repr).encode())
    for pattern in REFERENCE_CODE:
        for path in sorted(glob.glob(os.path.join(package, pattern))):
            with open(path, 'rb') as fh:
                digest.update(fh.read())
    return digest.hexdigest()[:16]


def reference(presets, refresh):
    """Return {preset: {f: (mean velocity, peak P_ch, steady peak P_ch)}} from RK4 (cached)."""
    cache = {}
    if os.path.exists(CACHE) and not refresh:
        with open(CACHE, encoding='utf-8') as fh:
            cache = json.load(fh)
    cached = {k: v for k, v in cache.get('results', {}).items()
              if isinstance(v, dict) and 'figures' in v}  # older layouts: recomputed
    results = {}
    for name in presets:
        key = reference_key(load_preset(name))
        if key in cached:
            results[name] = cached[key]['figures']
            continue
        results[name] = _rk4_figures(name, load_preset(name), key)
        _store(key, name, results[name])
    return results


def _rk4_figures(name, params, key):
    """
    Return a preset's RK4 figures at rk4_step_s, or at half of it where that diverged.

    Explicit RK4 has the stiff K_v/r loss of a reed that reopens with flow in it (MODEL.md
    §5): pmn_pt_hardware's Table 4.2 set (K_v,out 284) diverges at 0.5 us after 12 cycles
    at 400 Hz and not at 0.25 us. A diverged reference would compare nothing, so the step
    is halved (at most twice) and the step that ran is stored with the figures.
    """
    step_s = rk4_step_s(params)
    for _ in range(3):
        print(f'computing RK4 {1e6 * step_s:g} us reference for {name} (key {key}) ...',
              file=sys.stderr)
        with np.errstate(all='ignore'):
            rows = run_sweep(params, FREQUENCIES, cycles=CYCLES, method='rk4', step_s=step_s,
                             preset=name)
        figures = {str(r['frequency_hz']): [r['mean_velocity_m_s'],
                                            r['peak_chamber_pressure_pa'],
                                            r['steady_peak_chamber_pressure_pa']]
                   for r in rows}
        if np.all(np.isfinite(list(figures.values()))):
            figures['rk4_step_s'] = step_s
            return figures
        step_s *= 0.5
    raise RuntimeError(f'{name}: RK4 diverges down to {2e6 * step_s:g} us')


def _store(key, name, figures):
    """Add one preset's reference to the cache file, read afresh (runs may overlap)."""
    cache = {}
    if os.path.exists(CACHE):
        with open(CACHE, encoding='utf-8') as fh:
            cache = json.load(fh).get('results', {})
    # A preset's entries under older keys are stale: replaced by this one.
    cache = {k: v for k, v in cache.items() if v.get('preset') != name}
    cache[key] = {'preset': name, 'figures': figures}
    with open(CACHE + '.tmp', 'w', encoding='utf-8') as fh:
        json.dump({'results': cache}, fh, indent=1)
    os.replace(CACHE + '.tmp', CACHE)


def fast_run(run, f):
    """Return (mean velocity, peak P_ch, its last half's, real-time factor) of a staggered run."""
    d = run.derived
    lay = d.layout
    integ = run.integrator(Commands.make(f, 1.0))
    duration = CYCLES / f
    tic = time.perf_counter()
    t, y = integ.advance(duration, record_every=1)
    wall = time.perf_counter() - tic
    v = mean_velocity(np.r_[0.0, t], np.r_[d.x_L0, y[:, 0, lay.x_L]])
    P_ch = y[:, 0, lay.P_ch]
    steady = P_ch[len(P_ch) // 2 - 1:]  # the sweep's last half: steps k >= n // 2
    return v, float(P_ch.max()), float(steady.max()), duration / wall


def pure_speed(run, f, duration=0.1, repeats=3):
    """
    Return the real-time factor without recording (what the node pays per tick).

    The best of ``repeats`` runs of ``duration`` simulated seconds (as ``timeit`` does): on
    a shared machine the slower runs measure the neighbours, not the kernel.
    """
    integ = run.integrator(Commands.make(f, 1.0))
    best = 0.0
    for _ in range(repeats):
        tic = time.perf_counter()
        integ.advance(duration)
        best = max(best, duration / (time.perf_counter() - tic))
    return best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--presets', default=','.join(REFERENCE_PRESETS))
    ap.add_argument('--step', type=float, default=None,
                    help="staggered step [s] for every preset (default: each preset's "
                    'real-time step)')
    ap.add_argument('--lumps', choices=LUMP_SETTINGS, default='realtime',
                    help="'realtime': what the step affords; 'preset': the set's own (those "
                    'of its real-time step on the hardware sets: how the plant runs at an '
                    'integrator.overload_step)')
    ap.add_argument('--lumps-of-step', type=float, default=None, metavar='S',
                    help='the lumps the real-time rule gives at the step S [s], at --step: '
                    'how a set whose real-time step is S runs at an integrator.overload_step '
                    '(the node keeps the fine step\'s lumps)')
    ap.add_argument('--refresh', action='store_true', help='recompute the RK4 reference')
    args = ap.parse_args(argv)
    presets = args.presets.split(',')
    ref = reference(presets, args.refresh)
    print(f'staggered, {CYCLES} cycles from rest, against RK4 (1 us; 0.5 us with air). '
          'RTF rec: the accuracy run, '
          'recording every step; RTF bare: best of 3 runs without recording (what the node '
          'pays)')
    print(f'{"preset":24} {"h [us]":>6} {"lumps":>9} {"f [Hz]":>6} {"RTF rec":>7} {"RTF bare":>8} '
          f'{"v_ref [mm/s]":>12} {"v err":>7} {"P_ch err":>8} {"steady":>7}')
    worst = {'rtf': (np.inf, ''), 'v': (0.0, ''), 'p': (0.0, ''), 'ps': (0.0, '')}
    for name in presets:
        params, lumps = load_preset(name), args.lumps
        if args.lumps_of_step:  # the fine step's lumps, as the plant keeps them
            params = params.with_overrides(**realtime_lumps(derive(params), args.lumps_of_step))
            lumps = 'preset'
        run = RunSpec.of(params, 'staggered', args.step, lumps)
        step = run.step_s
        lump_text = '/'.join(str(v) for v in run.derived.layout.lumps)
        ref_step = ref[name].get('rk4_step_s', rk4_step_s(params))
        if ref_step != rk4_step_s(params):
            print(f'{name}: its RK4 reference ran at {1e6 * ref_step:g} us '
                  f'({1e6 * rk4_step_s(params):g} us diverged)')
        for f in FREQUENCIES:
            v_ref, p_ref, ps_ref = ref[name][str(f)]
            v, p, ps, rtf = fast_run(run, f)
            bare = pure_speed(run, f)
            ev, ep, eps = 100 * (v / v_ref - 1), 100 * (p / p_ref - 1), 100 * (ps / ps_ref - 1)
            where = f'{name} {f:g} Hz'
            print(f'{name:24} {1e6 * step:6g} {lump_text:>9} {f:6g} {rtf:7.2f} {bare:8.2f} '
                  f'{1e3 * v_ref:12.2f} {ev:+6.2f}% {ep:+7.2f}% {eps:+6.2f}%')
            if bare < worst['rtf'][0]:
                worst['rtf'] = (bare, where)
            if abs(ev) > abs(worst['v'][0]):
                worst['v'] = (ev, where)
            if abs(ep) > abs(worst['p'][0]):
                worst['p'] = (ep, where)
            if abs(eps) > abs(worst['ps'][0]):
                worst['ps'] = (eps, where)
    print(f'worst real-time factor (no recording): {worst["rtf"][0]:.2f} ({worst["rtf"][1]})')
    print(f'worst mean-velocity error: {worst["v"][0]:+.2f}% ({worst["v"][1]})')
    print(f'worst peak chamber-pressure error: {worst["p"][0]:+.2f}% ({worst["p"][1]})')
    print(f'worst steady peak chamber-pressure error (last half): {worst["ps"][0]:+.2f}% '
          f'({worst["ps"][1]})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
