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
force's. Usage::

    python benchmarks/stop_equilibrium.py [PRESET ...] [--jobs N]
"""

import argparse
from concurrent.futures import ProcessPoolExecutor
import os
import sys

from hybrid_actuator_sim.analysis.soak import (DRIVE_HZ, STOPS, sealed_chamber_pressure,
                                               stop_equilibrium)
from hybrid_actuator_sim.integrators import RunSpec
from hybrid_actuator_sim.model import load_preset
from hybrid_actuator_sim.model.parameters import preset_names

CONVERGED = dict(step_s=1e-6, lumps='preset')


def _one(job):
    preset, stop = job
    params = load_preset(preset)
    run = RunSpec.of(params, 'staggered')
    return (preset, stop, run, stop_equilibrium(params, stop),
            stop_equilibrium(params, stop, **CONVERGED),
            sealed_chamber_pressure(run.derived, DRIVE_HZ, 1.0, run.derived.P_b))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('presets', nargs='*')
    ap.add_argument('--jobs', type=int, default=os.cpu_count() or 1)
    args = ap.parse_args(argv)
    jobs = [(p, s) for p in (args.presets or preset_names()) for s in STOPS]
    print(f'stop equilibrium: mean P_h over the last 1/6 of 1 s at {DRIVE_HZ:g} Hz full drive, '
          'from the rest pressure; real-time method against 1 us with the preset\'s lumps')
    print(f'{"preset":34} {"stop":9} {"h [us]":>6} {"lumps":>9} {"real-time":>9} '
          f'{"converged":>9} {"error":>7} {"sealed":>7}   [MPa]')
    worst = (0.0, '')
    with ProcessPoolExecutor(args.jobs) as pool:
        for preset, stop, run, fast, converged, sealed in pool.map(_one, jobs):
            error = 100.0 * (fast / converged - 1.0)
            if abs(error) > abs(worst[0]):
                worst = (error, f'{preset}, {stop} stop')
            lumps = '/'.join(str(n) for n in run.derived.layout.lumps)
            print(f'{preset:34} {stop:9} {run.step_s * 1e6:6g} {lumps:>9} {fast / 1e6:9.4f} '
                  f'{converged / 1e6:9.4f} {error:+6.2f}% {sealed / 1e6:7.3f}', flush=True)
    print(f'worst real-time error: {worst[0]:+.2f}% ({worst[1]})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
