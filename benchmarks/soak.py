"""
Soak: minutes of simulated time in the states a controller leaves the actuator in.

For every shipped preset (or those given) and every case of
``hybrid_actuator_sim.analysis.soak.CASES`` (parked at the far stop under full drive,
pushed back to the retracted stop, pushed and pulled above the blocked force, a seeded
random command sequence that ends at rest), ROS-free and as fast as the kernel runs.
Prints the oil mass-balance error, the lowest acting pressure against the cavitation
floor, the settled driving-side pressure against the bound (what the case's commands can
lead to: the sealed-chamber pressure, a held load's lift-off, a stepped load's peak), the
peak against ``ram`` (the same bound with the discharge line's energy added to a stepped
load's, or what a landing on a stop can ram up, ``analysis.soak.landing_peak``, whichever
is largest) and the rating, the pump piston's and the shaft's drift and whether everything
stayed finite.
Usage::

    python benchmarks/soak.py [SECONDS] [PRESET ...] [--jobs N] [--cases a,b]
        [--overload-step S [--switch-every T]]

``--overload-step`` switches each run between its step and S every T seconds (1 s), the
plant's overload step at its worst (plant/governor.py): the same targets hold.

Default: 600 s per case, every shipped preset, one process per core. Targets: mass balance
within 1e-6; nothing below the floor; the peak at or below ``ram``; P_h settled at or
below the bound and its drift within 1 % of it, unless the pump side is trapped
(``shut``: the reeds that stayed shut over the last window, d discharge and i intake;
with the intake shut the chamber, lines and driving side keep the oil the case's history
left them, docs/CONSERVATION.md); a case that ends at rest (the retracted case, and the
random sequence for its last quarter) back at the rest pressure (``rest_equilibrium``)
within 1 % of that bound; the pump piston's and the shaft's drift under 1 um; everything
finite. Drifts are between the two
halves of the final state: the last two quarters, or the random sequence's last two
eighths.
"""

import argparse
from concurrent.futures import ProcessPoolExecutor
import os
import sys

from hybrid_actuator_sim.analysis.soak import CASES, run_case, shut_label
from hybrid_actuator_sim.model import load_preset
from hybrid_actuator_sim.model.parameters import preset_names


def _one(job):
    preset, case, seconds, overload_step, switch_every = job
    return preset, run_case(load_preset(preset), case, seconds, overload_step_s=overload_step,
                            switch_every_s=switch_every)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('seconds', nargs='?', type=float, default=600.0)
    ap.add_argument('presets', nargs='*')
    ap.add_argument('--jobs', type=int, default=os.cpu_count() or 1)
    ap.add_argument('--cases', default=','.join(CASES),
                    help=f'comma-separated subset of {",".join(CASES)}')
    ap.add_argument('--overload-step', type=float, default=0.0,
                    help='switch between the step and this one [s] (0: never)')
    ap.add_argument('--switch-every', type=float, default=1.0,
                    help='simulated seconds between switches (with --overload-step)')
    args = ap.parse_args(argv)
    presets = args.presets or preset_names()
    cases = args.cases.split(',')
    unknown = sorted(set(cases) - set(CASES))
    if unknown:
        ap.error(f'--cases {",".join(unknown)}: allowed {",".join(CASES)}')
    jobs = [(p, c, args.seconds, args.overload_step, args.switch_every)
            for p in presets for c in cases]
    switching = (f', switched to {args.overload_step:g} s and back every '
                 f'{args.switch_every:g} s' if args.overload_step else '')
    print(f'soak: {args.seconds:g} s simulated per case, staggered at each preset\'s '
          f'real-time step{switching}, {args.jobs} process(es)')
    print(f'{"preset":34} {"case":22} {"mass bal.":>10} {"min P":>8} {"floor":>8} '
          f'{"peak P_h":>8} {"ram":>7} {"settled":>8} {"equil.":>8} {"bound":>8} {"rating":>7} '
          f'{"drift P_h":>9} '
          f'{"x_p drift":>9} {"x_L drift":>9} {"rest off":>9} {"shut":>4} {"ok":>3} '
          f'{"RTF":>5}   '
          '[pressures MPa; rest off: settled less equil., Pa]')
    worst = 0.0
    with ProcessPoolExecutor(args.jobs) as pool:
        for preset, r in pool.map(_one, jobs):
            worst = max(worst, abs(r['mass_balance_error']))
            print(f'{preset:34} {r["case"]:22} {r["mass_balance_error"]:10.2e} '
                  f'{r["min_pressure"] / 1e6:8.3f} {r["floor"] / 1e6:8.3f} '
                  f'{r["peak_P_h"] / 1e6:8.3f} {r["peak_bound"] / 1e6:7.3f} '
                  f'{r["P_h_settled"] / 1e6:8.3f} '
                  f'{r["equilibrium"] / 1e6:8.3f} '
                  f'{r["pressure_bound"] / 1e6:8.3f} {r["rating"] / 1e6:7.2f} '
                  f'{r["P_h_drift"] / 1e6:9.5f} {r["piston_drift"] * 1e6:8.3f}u '
                  f'{r["shaft_drift"] * 1e6:8.3f}u '
                  f'{r["P_h_settled"] - r["equilibrium"]:9.3g} '
                  f'{shut_label(r["discharge_shut"], r["intake_shut"]):>4} '
                  f'{"yes" if r["finite"] else "NO":>3} '
                  f'{r["duration_s"] / r["wall_s"]:5.2f}', flush=True)
    print(f'worst mass-balance error: {worst:.2e}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
