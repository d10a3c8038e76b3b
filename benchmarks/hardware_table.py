"""
Every measured anchor of each prototype against its one hardware description.

For ``pmn_pt_hardware``, ``terfenol_51mm_hardware`` and ``terfenol_102mm_hardware``
(``hybrid_actuator_sim.analysis.hardware``): the peak velocity and its frequency at each
measured condition (voltage, bias pressure, amplifier, fixture), the blocked force from the
load line, and the bias-pressure trend; then a plot per prototype,
``docs/hardware_<prototype>.png``: velocity against frequency at each condition, the
measured peaks marked. Prints the README's table (markdown). Usage::

    python benchmarks/hardware_table.py [PRESET ...] [--plots DIR]

Targets (issue 17): peak velocity within 10 %, its frequency within 75 Hz, blocked force
within 15 %, the trend in the right direction and within 100 Hz of the measured band.
``test/test_hardware_presets.py`` checks the same table on every run.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

from hybrid_actuator_sim.analysis.hardware import (  # noqa: E402
    ANCHORS, FREQUENCIES_HZ, HARDWARE_PRESETS, anchor_table)

DOCS = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'docs')
_UNITS = {'velocity': (1e3, 'mm/s'), 'frequency_hz': (1.0, 'Hz'), 'force': (1.0, 'N'),
          'trend_hz': (1.0, 'Hz')}


def _cell(row):
    scale, unit = _UNITS[row['quantity']]
    if row['quantity'] == 'trend_hz':
        lo, hi = row['anchor'].band_hz
        measured = f'{lo:g}-{hi:g} {unit}'
    else:
        measured = f'{scale * row["measured"]:.4g} {unit}'
    model = f'{scale * row["model"]:.4g} {unit}'
    if row['quantity'] in ('velocity', 'force'):
        error = f'{100 * row["error"]:+.1f} %'
    else:
        error = f'{row["error"]:+.0f} Hz'
    return measured, model, error


def _plot(preset, curves, path):
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for (label, v), colour in zip(curves.items(), plt.rcParams['axes.prop_cycle'].by_key()[
            'color']):
        ax.plot(FREQUENCIES_HZ, 1e3 * v, '-', color=colour, label=f'model, {label}')
        for a in ANCHORS[preset]:
            if a.kind == 'peak' and a.condition.label == label:
                f = a.frequency_hz if a.frequency_hz == a.frequency_hz else None
                if f is None:  # frequency not published: a line at the measured peak
                    ax.axhline(1e3 * a.velocity_m_s, color=colour, ls=':', lw=1)
                else:
                    ax.plot(f, 1e3 * a.velocity_m_s, 'o', color=colour, ms=8, mfc='none',
                            mew=2, label=f'measured peak, {label}')
    ax.set_xlabel('pumping frequency [Hz]')
    ax.set_ylabel('steady velocity [mm/s]')
    ax.set_title(f'{preset}: one description, every measured condition')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('presets', nargs='*', default=list(HARDWARE_PRESETS))
    ap.add_argument('--plots', default=DOCS, help='folder for hardware_<prototype>.png')
    args = ap.parse_args(argv)
    os.makedirs(args.plots, exist_ok=True)  # before the first (slow) preset, not after it
    print('| preset | anchor | condition | measured | model | error | within target |')
    print('|---|---|---|---|---|---|---|')
    misses = 0
    for preset in args.presets:
        rows, curves = anchor_table(preset)
        for row in rows:
            measured, model, error = _cell(row)
            what = {'velocity': 'peak velocity', 'frequency_hz': 'peak frequency',
                    'force': 'blocked force', 'trend_hz': 'peak frequency (trend)'}[
                        row['quantity']]
            print(f'| {preset} | {what} | {row["anchor"].condition.label} | {measured} | '
                  f'{model} | {error} | {"yes" if row["ok"] else "**no**"} |')
            misses += not row['ok']
        prototype = preset[:-len('_hardware')]
        _plot(preset, curves, os.path.join(args.plots, f'hardware_{prototype}.png'))
    print(f'\n{misses} anchor(s) outside their target')
    return 0


if __name__ == '__main__':
    sys.exit(main())
