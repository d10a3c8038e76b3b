"""
What the walls' compliance does to the PMN-PT anchors, with the air matched at 300 psi.

The prototype's peak moved from 600-800 Hz at 300 psi to 500-600 Hz at 100 psi (MODEL.md
§6). Entrained air alone moves it too far: its compliance falls as 1/p^2, so from 300 to
100 psi beta_eff falls fivefold. Walls that give (``wall_compliance`` c_w: the pump body's
internal parts, O-rings, lines) add a compliance that does not fall with pressure, in
series with the oil. For each c_w the air fraction is set so that beta_eff at 300 psi,
where the peaks were measured, stays the fitted set's; every other value stays as fitted.
Each row is ``pmn_pt_hardware``'s whole anchor table (``analysis.hardware``): the two
peaks at 300 psi, the fixture, the blocked force and the 100 psi peak. Usage::

    python benchmarks/hardware_walls.py [C_W ...]   (1/Pa; default 0 to 1.2e-9)

docs/HARDWARE.md, "The walls' compliance", has the run.
"""

import sys

from scipy.optimize import brentq

from hybrid_actuator_sim.analysis.hardware import anchor_table
from hybrid_actuator_sim.model import load_preset
from hybrid_actuator_sim.model.oil import oil_law
from hybrid_actuator_sim.model.parameters import PSI

PRESET = 'pmn_pt_hardware'
COMPLIANCES = (0.0, 0.4e-9, 0.6e-9, 0.8e-9, 1.0e-9, 1.2e-9)  # 1/Pa
_SHORT = {'400 V, 300 psi': '400 V', '300 V, 300 psi': '300 V',
          '400 V, 200 psi, 0.54 kg fixture': 'fixture', '400 V, 100 psi': '100 psi'}
_QUANTITY = {'velocity': 'v', 'frequency_hz': 'f', 'force': 'F_block', 'trend_hz': 'f'}


def air_for(params, wall_compliance, bias_pa=300 * PSI):
    """Return the air fraction that gives ``params``'s beta_eff at ``bias_pa`` with these walls."""
    target = oil_law(params).modulus(bias_pa)

    def excess(alpha):
        walls = params.with_overrides(wall_compliance=wall_compliance, air_fraction=alpha)
        return oil_law(walls).modulus(bias_pa) - target
    return brentq(excess, 1e-6, 0.4, xtol=1e-9)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    base = load_preset(PRESET)
    compliances = [float(a) for a in argv] or COMPLIANCES
    header = None
    for c_w in compliances:
        alpha = air_for(base, c_w)
        params = base.with_overrides(wall_compliance=c_w, air_fraction=alpha)
        rows = anchor_table(PRESET, params=params)[0]
        cells = []
        for r in rows:
            relative = r['quantity'] in ('velocity', 'force')
            mark = '' if r['ok'] else '*'
            cells.append(f'{100 * r["error"]:+.1f} %{mark}' if relative
                         else f'{r["model"]:.0f} Hz{mark}')
        if header is None:
            header = [f'{_SHORT.get(r["anchor"].condition.label, r["anchor"].condition.label)}'
                      f' {_QUANTITY[r["quantity"]]}' for r in rows]
            print(f'# {PRESET}: each anchor against MODEL.md §6 (velocity and force relative; '
                  'frequencies as the model has them); * outside the target')
            print('| c_w [1/Pa] | air | beta_eff 100 psi | ' + ' | '.join(header) + ' | in |')
            print('|' + '---|' * (len(header) + 4))
        beta_100 = oil_law(params).modulus(100 * PSI)
        print(f'| {c_w:.2g} | {100 * alpha:.2f} % | {beta_100 / 1e6:.0f} MPa | '
              + ' | '.join(cells) + f' | {sum(r["ok"] for r in rows)} of {len(rows)} |',
              flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
