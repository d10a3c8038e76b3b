"""
What each candidate mechanism does to the PMN-PT hardware description's residuals.

The one description (``pmn_pt_hardware``) misses the 300 V / 400 V ratio, and missed the
blocked force until it took the dissertation's Table 4.2 (README, "Hardware presets"; the
last row takes MODEL.md §4's values back). MODEL.md §7.3 lists candidates: an amplifier current
limit, preload, seat leakage; a seal whose friction grows with the pressure across it
(``seal_friction_coefficient``). Each is applied on top of the fitted set, one at a time, and
the four anchors the fit uses are re-run at their measured frequency (no refit):

- 400 V, 300 psi, 800 Hz, no load (measured 330.2 mm/s);
- 300 V (amplitude 0.75), 300 psi, 600 Hz (223.5 mm/s);
- 400 V, 200 psi, 600 Hz, the 0.54 kg fixture (185 mm/s);
- 400 V, 200 psi, 600 Hz, 3.2 kg (101 mm/s, the load line to the 62.7 N blocked force).

It prints each residual, the 300 V / 400 V ratio (measured 0.677) and the blocked force of
the load line through the last two. Leaks and the amplifier limit are the real-time
method's faults (docs/FAULTS.md) used as mechanisms.

For a Terfenol-D hardware preset it runs that preset's whole anchor table instead
(``analysis.hardware.anchor_table``: each amplifier's peak and its frequency over the
frequency grid, the blocked force through the five hung masses), for TERFENOL_CANDIDATES.
Both rods stalled at the same 89 N, and the dissertation built the second prototype with
"improved seals to reduce leakage": a leak across the output piston is the candidate
there (now the sets' ``piston_bypass_diameter``; the rows vary it). The measured 4 mil
reed is tried against the peak frequencies (docs/HARDWARE.md). Usage::

    python benchmarks/hardware_mechanisms.py [PRESET]
"""

import sys

from hybrid_actuator_sim.analysis.calibration import MeasuredPoint, simulate_point
from hybrid_actuator_sim.analysis.hardware import ANCHORS as HARDWARE_ANCHORS, anchor_table
from hybrid_actuator_sim.analysis.metrics import blocked_force
from hybrid_actuator_sim.model import load_preset
from hybrid_actuator_sim.model.faults import Faults
from hybrid_actuator_sim.model.parameters import LBF, PSI

#: (frequency [Hz], amplitude, bias [Pa], hung mass [kg], measured [m/s])
ANCHORS = [(800.0, 1.0, 300 * PSI, 0.0, 0.3302), (600.0, 0.75, 300 * PSI, 0.0, 0.2235),
           (600.0, 1.0, 200 * PSI, 0.54, 0.185), (600.0, 1.0, 200 * PSI, 3.2, 0.101)]
#: label -> (parameter changes: factor on the fitted value, or a value), faults
CANDIDATES = [
    ('the fitted set', {}, Faults()),
    ('air fraction x 0.3', {'air_fraction': ('x', 0.3)}, Faults()),
    ('air fraction x 2', {'air_fraction': ('x', 2.0)}, Faults()),
    ('reed opening pressure x 4', {'reed_open_pressure': ('x', 4.0)}, Faults()),
    ('intake loss x 0.2', {'intake_loss': ('x', 0.2)}, Faults()),
    ('static friction x 3', {'static_friction': ('x', 3.0)}, Faults()),
    ('viscous seal friction 200 N s/m', {'viscous_friction': 200.0}, Faults()),
    ('shaft mass x 3', {'shaft_mass': ('x', 3.0)}, Faults()),
    ('accumulator gas x 10 stiffer', {'gas_stiffness_ratio': ('x', 10.0)}, Faults()),
    ('stack preload spring 1 MN/m', {'preload_stiffness': 1e6}, Faults()),
    ('stack modulus x 0.5 (soft path)', {'active_modulus': ('x', 0.5)}, Faults()),
    ('stack modulus x 0.25', {'active_modulus': ('x', 0.25)}, Faults()),
    ('piston seal leak 0.5 mm', {}, Faults(piston_leak_diameter=0.5e-3)),
    ('piston seal leak 0.8 mm', {}, Faults(piston_leak_diameter=0.8e-3)),
    ('piston seal leak 1.2 mm', {}, Faults(piston_leak_diameter=1.2e-3)),
    ('discharge reed seat leak 0.3 mm', {},
     Faults(discharge_reed='leaky', reed_leak_diameter=0.3e-3)),
    ('intake reed seat leak 0.6 mm', {},
     Faults(intake_reed='leaky', reed_leak_diameter=0.6e-3)),
    ('amplifier limited to 0.8', {}, Faults(amplifier='limited', amplifier_limit=0.8)),
    ('pressed seal, mu 0.3', {'seal_friction_coefficient': 0.3}, Faults()),
    ('pressed seal, mu 0.5', {'seal_friction_coefficient': 0.5}, Faults()),
    ('pressed seal, mu 0.7', {'seal_friction_coefficient': 0.7}, Faults()),
    # What the fit of 2026-12-25 added, taken out again (docs/HARDWARE.md, "The walls'
    # compliance"): rigid walls with the air that keeps beta_eff at 300 psi, and no leak.
    ('rigid walls, air 5.9 %', {'wall_compliance': 0.0, 'air_fraction': 0.0594}, Faults()),
    ('no leak past the piston', {'piston_bypass_diameter': 0.0}, Faults()),
    # What Table 4.2 changed (docs/HARDWARE.md, "The published table"), back to MODEL.md §4.
    ('MODEL.md §4 friction, stack, piston',
     {'static_friction': 3 * LBF, 'dynamic_friction': LBF, 'active_modulus': 15e9,
      'piston_mass': 0.1044, 'preload_stiffness': 1.6e6}, Faults()),
]


#: label -> (parameter changes, faults), on a Terfenol-D hardware description (its whole
#: anchor table). A worn seal adds its area to the set's own bypass.
_MEASURED_REED = {'reed_thickness': 1.0e-4, 'discharge_loss': 15.0}  # 4 mil; the reference loss
TERFENOL_CANDIDATES = [
    ('the fitted set', {}, Faults()),
    ('piston seal leak 0.6 mm', {}, Faults(piston_leak_diameter=0.6e-3)),
    ('piston seal leak 1.0 mm', {}, Faults(piston_leak_diameter=1.0e-3)),
    ('discharge reed seat leak 0.3 mm', {}, Faults(discharge_reed='leaky',
                                                   reed_leak_diameter=0.3e-3)),
    ('bypass 1.10 mm', {'piston_bypass_diameter': 1.10e-3}, Faults()),
    ('bypass 1.20 mm', {'piston_bypass_diameter': 1.20e-3}, Faults()),
    ('bypass 1.25 mm', {'piston_bypass_diameter': 1.25e-3}, Faults()),
    ('bypass 1.40 mm', {'piston_bypass_diameter': 1.40e-3}, Faults()),
    ('measured reed, zeta 0.3, K_v 15', dict(_MEASURED_REED, reed_damping=0.3), Faults()),
    ('measured reed, zeta 0.5, K_v 15', dict(_MEASURED_REED, reed_damping=0.5), Faults()),
    ('measured reed, zeta 0.5, air 2 %', dict(_MEASURED_REED, reed_damping=0.5,
                                              air_fraction=0.02), Faults()),
    ('0.15 mm reed, zeta 0.6, air 2 %', {'reed_thickness': 1.5e-4, 'reed_damping': 0.6,
                                         'air_fraction': 0.02}, Faults()),
    # The air alone (docs/HARDWARE.md, "The 51 mm set's air"): only the bias separates the
    # two amplifiers' peaks, and the air sets how far it moves beta_eff between them.
    *((f'air {100 * a:g} %', {'air_fraction': a}, Faults())
      for a in (0.022, 0.04, 0.07, 0.095, 0.115, 0.14)),
]


def terfenol_main(preset):
    """Print the anchor table's errors for each of TERFENOL_CANDIDATES on ``preset``."""
    header = None
    base = load_preset(preset)
    for label, changes, faults in TERFENOL_CANDIDATES:
        rows, _ = anchor_table(preset, base.with_overrides(**changes), faults)
        if header is None:
            what = {'velocity': 'v', 'frequency_hz': 'f', 'force': 'F_block'}
            header = [f'{r["anchor"].condition.label.split(",")[0]} {what[r["quantity"]]}'
                      for r in rows]
            print(f'{preset}: errors against MODEL.md §6 (velocity and force relative, '
                  'frequency in Hz); * outside the target')
            print(f'{"mechanism":34} ' + ' '.join(f'{h:>15}' for h in header))
        cells = [(f'{r["error"]:+.1%}' if r['quantity'] != 'frequency_hz'
                  else f'{r["error"]:+.0f} Hz') + ('' if r['ok'] else '*') for r in rows]
        print(f'{label:34} ' + ' '.join(f'{c:>15}' for c in cells), flush=True)
    return 0


def velocity(params, faults, f, amplitude, bias, load_kg, cycles=30):
    """Return the steady velocity [m/s] from rest, as the calibration fits it."""
    point = MeasuredPoint(f, amplitude, 0.0, load_kg=load_kg, bias_pressure_pa=bias)
    return simulate_point(params, point, cycles, faults)[0]


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in HARDWARE_ANCHORS and argv[0] != 'pmn_pt_hardware':
        return terfenol_main(argv[0])  # a Terfenol-D description: its whole anchor table
    base = load_preset(argv[0] if argv else 'pmn_pt_hardware')
    print(f'{"mechanism":34} {"400V":>7} {"300V":>7} {"fixture":>7} {"3.2 kg":>7} '
          f'{"ratio":>6} {"F_block":>8}   [residuals against MODEL.md §6]')
    for label, changes, faults in CANDIDATES:
        values = {k: getattr(base, k) * v[1] if isinstance(v, tuple) else v
                  for k, v in changes.items()}
        p = base.with_overrides(**values)
        v = [velocity(p, faults, f, a, b, m) for f, a, b, m, _ in ANCHORS]
        loads = [a[3] for a in ANCHORS[2:]]
        try:  # the load line through the last two, at v = 0
            f_block = blocked_force(loads, v[2:])
        except ValueError:
            f_block = float('inf')
        res = ' '.join(f'{x / a[4] - 1:+7.1%}' for x, a in zip(v, ANCHORS))
        print(f'{label:34} {res} {v[1] / v[0]:6.3f} {f_block:6.1f} N', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
