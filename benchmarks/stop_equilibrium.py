"""
The pressure a pump holds against an end stop: the real-time method against its converged self.

For every preset given (default: every shipped one) and both stops of
``hybrid_actuator_sim.analysis.soak.STOPS`` (the far stop; the retracted stop under a load
of twice the blocked force), the reed-balance pressure of the driving side
(``stop_equilibrium``: from the rest pressure, full drive at 600 Hz, 1 s) by

- the real-time method: the preset's real-time step and lumps, what the node runs;
- the same method converged: 1 us, MODEL.md's own lump layout (the preset's lumps).

It prints both, the real-time error, and the sealed-chamber bound. This is the held
pressure a blocked force is made of (F = (P_h - P_l) A_o), so its error is the blocked
force's. ``--frequencies`` drives at other pumping frequencies than 600 Hz: the held
pressure of a small sealed volume (the retracted stop) follows how the pump's harmonics
meet its resonance with the lines, so one frequency can hide a large error.

``--cross`` splits the error. It adds the converged step on the real-time lumps, from
rest (against the real-time column: the step's part; against the converged column: the
lumps' part), and the same from the real-time run's final state. Where that last one
keeps the real-time pressure while from rest it does not, the converged method has both
balances, and the real-time step reached the other one.

The ``shut`` column names the reeds that stayed shut over each run's last two cycles
(``d`` discharge, ``i`` intake; real-time / converged). With the discharge reed shut the
run is trapped: its driving side holds its own oil, and any pressure above the chamber's
peak is a balance, so its held pressure is what the approach left (docs/CONSERVATION.md,
"A trapped balance"). Where the converged run is trapped the error compares the chamber
peaks instead (``edge``), the lowest of those balances and the pump's own. With the
intake shut the pump side's oil is fixed, and its balance is that content's. Usage::

    python benchmarks/stop_equilibrium.py [PRESET ...] [--stops far,retracted]
        [--frequencies 600,550] [--cross] [--jobs N]
"""

import argparse
from concurrent.futures import ProcessPoolExecutor
import os
import sys

from hybrid_actuator_sim.analysis.soak import (DRIVE_HZ, STOPS, sealed_chamber_pressure,
                                               shut_label, stop_balance)
from hybrid_actuator_sim.cli.common import float_list
from hybrid_actuator_sim.integrators import RunSpec
from hybrid_actuator_sim.model import load_preset
from hybrid_actuator_sim.model.parameters import preset_names

CONVERGED = dict(step_s=1e-6, lumps='preset')


def _one(job):
    preset, stop, frequency_hz, cross = job
    params = load_preset(preset)
    run = RunSpec.of(params, 'staggered')
    fast = stop_balance(params, stop, frequency_hz=frequency_hz)
    split = ()
    if cross:  # the converged step on the real-time lumps: from rest, from fast's end
        split = tuple(stop_balance(run.params, stop, frequency_hz=frequency_hz, y0=y0,
                                   **CONVERGED).pressure_pa for y0 in (None, fast.state))
    return (preset, stop, frequency_hz, run, fast,
            stop_balance(params, stop, frequency_hz=frequency_hz, **CONVERGED),
            sealed_chamber_pressure(run.derived, frequency_hz, 1.0, run.derived.P_b), split)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('presets', nargs='*')
    ap.add_argument('--stops', type=lambda text: [s for s in text.split(',') if s],
                    default=list(STOPS),
                    help=f'comma-separated, of {", ".join(STOPS)} (default: both)')
    ap.add_argument('--frequencies', type=float_list, default=[DRIVE_HZ],
                    help='pumping frequencies [Hz], a,b,c or start:stop:step '
                    f'(default {DRIVE_HZ:g})')
    ap.add_argument('--cross', action='store_true',
                    help='split the error into step, lumps and which balance (see above)')
    ap.add_argument('--jobs', type=int, default=os.cpu_count() or 1)
    args = ap.parse_args(argv)
    for stop in args.stops:
        if stop not in STOPS:
            ap.error(f'--stops: {stop!r} is not one of {", ".join(STOPS)}')
    for f in args.frequencies:
        if not 0.0 < f <= 5000.0:
            ap.error(f'--frequencies: {f:g} Hz is outside (0, 5000]')
    jobs = [(p, s, f, args.cross) for p in (args.presets or preset_names())
            for s in args.stops for f in args.frequencies]
    print('stop equilibrium: mean P_h over the last 1/6 of 1 s at full drive, from the rest '
          'pressure; real-time method against 1 us with the preset\'s lumps')
    print(f'{"preset":34} {"stop":9} {"f [Hz]":>6} {"h [us]":>6} {"lumps":>9} '
          f'{"real-time":>9} {"converged":>9} {"shut":>5} {"error":>12} {"sealed":>7} '
          f'{"P_ch peak rt / conv":>19}'
          + (f' {"1us rt-lumps":>12} {"from rt end":>11}' if args.cross else '') + '   [MPa]')
    worst = (0.0, '')
    with ProcessPoolExecutor(args.jobs) as pool:
        for preset, stop, f, run, fast, converged, sealed, split in pool.map(_one, jobs):
            edge = converged.trapped
            error = 100.0 * ((fast.chamber_peak_pa / converged.chamber_peak_pa) if edge else
                             (fast.pressure_pa / converged.pressure_pa)) - 100.0
            if abs(error) > abs(worst[0]):
                worst = (error, f'{preset}, {stop} stop, {f:g} Hz')
            lumps = '/'.join(str(n) for n in run.derived.layout.lumps)
            shut = '/'.join(shut_label(b.trapped, b.intake_shut).rjust(2)
                            for b in (fast, converged))
            print(f'{preset:34} {stop:9} {f:6g} {run.step_s * 1e6:6g} {lumps:>9} '
                  f'{fast.pressure_pa / 1e6:9.4f} {converged.pressure_pa / 1e6:9.4f} {shut} '
                  f'{error:+6.2f}%{" edge" if edge else "     "} {sealed / 1e6:7.3f} '
                  f'{fast.chamber_peak_pa / 1e6:9.4f} {converged.chamber_peak_pa / 1e6:9.4f}'
                  + ''.join(f' {p / 1e6:{w}.4f}' for p, w in zip(split, (12, 11))), flush=True)
    print(f'worst real-time error: {worst[0]:+.2f}% ({worst[1]})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
