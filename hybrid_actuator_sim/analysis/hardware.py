"""
The measured anchors of each prototype (MODEL.md §6) against one hardware description.

A hardware preset (``pmn_pt_hardware``, ``terfenol_51mm_hardware``,
``terfenol_102mm_hardware``) is one parameter set per physical prototype, with the bias
pressure a working input (entrained air, MODEL.md §7.3) and the amplifier swappable.
:func:`anchor_table` runs it at every measured condition and compares:

- a peak: the steady no-load (or fixture-loaded) velocity over frequency, its maximum and
  where it sits (targets ±10 % and ±75 Hz);
- a blocked force: the least-squares load line through the test's hung masses at the
  condition, extrapolated to zero velocity (MODEL.md §6; target ±15 %);
- a bias trend: the peak frequency at a lower bias, below the one at the test bias and
  within 100 Hz of the measured band.

Velocities are steady velocities 30 cycles from rest, as the calibration fits them
(``analysis.calibration.simulate_point``).
"""

from dataclasses import dataclass, field
import math

import numpy as np

from ..model.parameters import PSI, load_preset
from .calibration import MeasuredPoint, simulate_point
from .metrics import blocked_force

__all__ = ['Condition', 'Anchor', 'ANCHORS', 'FREQUENCIES_HZ', 'HARDWARE_PRESETS', 'TOLERANCE',
           'anchor_table', 'velocity_curve']

#: Targets of the table (issue 17): peak velocity, its frequency, blocked force, trend.
TOLERANCE = {'velocity': 0.10, 'frequency_hz': 75.0, 'force': 0.15, 'trend_hz': 100.0}
#: The frequency grid a peak is looked for on [Hz].
FREQUENCIES_HZ = tuple(float(f) for f in range(200, 1001, 50))


@dataclass(frozen=True)
class Condition:
    """A test condition: drive amplitude, gauge bias [Pa], hung mass [kg], amplifier."""

    label: str
    amplitude: float
    bias_pressure_pa: float
    load_kg: float = 0.0
    amplifier: str = ''  # a preset whose input model the test used; '': the preset's own

    def point(self, frequency_hz, load_kg=None):
        """Return this condition at ``frequency_hz`` as a point to simulate (no measurement)."""
        return MeasuredPoint(frequency_hz, self.amplitude, 0.0,
                             load_kg=self.load_kg if load_kg is None else load_kg,
                             bias_pressure_pa=self.bias_pressure_pa, amplifier=self.amplifier)


@dataclass(frozen=True)
class Anchor:
    """
    One measured figure of MODEL.md §6 and the condition it was measured at.

    ``kind``: 'peak' (``velocity_m_s`` at ``frequency_hz``, NaN if not published),
    'blocked' (``force_n``, from the load line through ``loads_kg`` at ``frequency_hz``) or
    'trend' (the peak at this condition lies in ``band_hz``, and below the peak of
    ``above``).
    """

    kind: str
    condition: Condition
    velocity_m_s: float = math.nan
    frequency_hz: float = math.nan
    force_n: float = math.nan
    loads_kg: tuple = ()
    band_hz: tuple = ()
    above: str = ''
    note: str = ''
    source: str = field(default='MODEL.md §6')


_BIAS = {psi: psi * PSI for psi in (50, 100, 200, 300)}
_PMN_300 = Condition('400 V, 300 psi', 1.0, _BIAS[300])
_PMN_FIXTURE = Condition('400 V, 200 psi, 0.54 kg fixture', 1.0, _BIAS[200], 0.54)


#: The graduated weights of the Terfenol-D load tests [kg] (dissertation §2.4.2).
TERFENOL_LOADS_KG = (1.4, 2.5, 3.6, 5.9, 8.2)


def _terfenol(rod, f623, v623, f5050, v5050, f_load):
    lvc623 = Condition('LVC623, 100 psi', 1.0, _BIAS[100], amplifier=f'terfenol_{rod}_lvc623')
    lvc5050 = Condition('LVC5050, 200 psi', 1.0, _BIAS[200], amplifier=f'terfenol_{rod}_lvc5050')
    # The load tests' own input model: the coil's flux was fitted again under the hung
    # masses (the dissertation's Table 3.1 and its code's 'load' lines).
    loaded = Condition('LVC5050 load tests, 200 psi', 1.0, _BIAS[200],
                       amplifier=f'terfenol_{rod}_lvc5050_load')
    return [
        Anchor('peak', lvc623, v623, f623,
               note='measured at 50 and 100 psi; the model at 100 psi'),
        Anchor('peak', lvc5050, v5050, f5050,
               note='measured at 100 and 200 psi; the model at 200 psi'),
        Anchor('blocked', loaded, force_n=89.0, frequency_hz=f_load, loads_kg=TERFENOL_LOADS_KG,
               note=f'the load tests: LVC5050 with its input model of those tests, the line '
                    f'through the five hung masses at {f_load:g} Hz (Figures 2.14-2.15); '
                    'their bias is not given, the model at 200 psi'),
    ]


#: The anchors of each hardware preset, from MODEL.md §6 and the dissertation's test text.
ANCHORS = {
    'pmn_pt_hardware': [
        Anchor('peak', _PMN_300, 0.3302, 800.0),
        Anchor('peak', Condition('300 V, 300 psi', 0.75, _BIAS[300]), 0.2235, 600.0,
               note='300 V = amplitude 0.75 (1120 against 1475 ppm free strain)'),
        Anchor('peak', _PMN_FIXTURE, 0.185, note='the frequency is not published'),
        Anchor('blocked', _PMN_FIXTURE, force_n=62.7, loads_kg=(0.54, 3.2),
               note='the load tests ran at 400 V, 200 psi, with the fixture'),
        Anchor('trend', Condition('400 V, 100 psi', 1.0, _BIAS[100]), band_hz=(500.0, 600.0),
               above='400 V, 300 psi',
               note='peak at 500-600 Hz at 100 psi, 600-800 Hz at 300 psi'),
    ],
    'terfenol_51mm_hardware': _terfenol('51mm', 325.0, 0.084, 500.0, 0.098, 350.0),
    'terfenol_102mm_hardware': _terfenol('102mm', 350.0, 0.088, 525.0, 0.090, 525.0),
}
HARDWARE_PRESETS = tuple(ANCHORS)


def velocity_curve(params, condition, frequencies_hz=FREQUENCIES_HZ, cycles=30, faults=None):
    """Return steady velocities [m/s] over ``frequencies_hz`` at ``condition``."""
    return np.array([simulate_point(params, condition.point(f), cycles, faults)[0]
                     for f in frequencies_hz])


def _peak(frequencies, v):
    """Return (v_max, f at the max): a parabola through the grid's best three points."""
    i = int(np.nanargmax(v))
    if 0 < i < len(v) - 1:
        a, b, c = v[i - 1], v[i], v[i + 1]
        den = a - 2 * b + c
        shift = 0.5 * (a - c) / den if den < 0 else 0.0
        step = frequencies[i + 1] - frequencies[i]
        return b - 0.25 * (a - c) * shift, frequencies[i] + shift * step
    return v[i], frequencies[i]


def _blocked(params, condition, frequency_hz, loads_kg, cycles=30, faults=None):
    """Return the blocked force [N]: the load line through the hung masses, at v = 0."""
    v = [simulate_point(params, condition.point(frequency_hz, m), cycles, faults)[0]
         for m in loads_kg]
    try:
        return blocked_force(loads_kg, v)
    except ValueError:  # the line does not fall with load: nothing blocks it
        return math.inf


def anchor_table(preset, params=None, faults=None):
    """
    Return (rows, curves) for a hardware preset: each anchor measured against the model.

    ``params`` replaces the preset's parameter set, and ``faults`` (a Faults) adds physical
    faults to every run: both for trying a mechanism on the description.

    A row: ``anchor``, ``quantity`` ('velocity', 'frequency_hz', 'force' or 'trend_hz'),
    ``measured``, ``model``, ``error`` (relative for velocity and force, Hz otherwise) and
    ``ok`` (within TOLERANCE). ``curves`` maps a condition's label to its velocity curve.
    """
    params = load_preset(preset) if params is None else params
    curves, peaks, rows = {}, {}, []

    def curve(cond):
        if cond.label not in curves:
            curves[cond.label] = velocity_curve(params, cond, faults=faults)
            peaks[cond.label] = _peak(np.array(FREQUENCIES_HZ), curves[cond.label])
        return peaks[cond.label]

    def row(anchor, quantity, measured, model, relative):
        error = model / measured - 1.0 if relative else model - measured
        rows.append(dict(anchor=anchor, quantity=quantity, measured=measured, model=model,
                         error=error, ok=abs(error) <= TOLERANCE[quantity]))

    for a in ANCHORS[preset]:
        if a.kind == 'peak':
            v, f = curve(a.condition)
            row(a, 'velocity', a.velocity_m_s, v, True)
            if math.isfinite(a.frequency_hz):
                row(a, 'frequency_hz', a.frequency_hz, f, False)
        elif a.kind == 'blocked':
            f = a.frequency_hz if math.isfinite(a.frequency_hz) else curve(a.condition)[1]
            row(a, 'force', a.force_n,
                _blocked(params, a.condition, f, a.loads_kg, faults=faults), True)
        else:  # trend: the peak in the band, and below the higher bias's peak
            f = curve(a.condition)[1]
            above = next(c for c in (b.condition for b in ANCHORS[preset])
                         if c.label == a.above)
            lo, hi = a.band_hz
            miss = max(lo - f, f - hi, 0.0)
            rows.append(dict(anchor=a, quantity='trend_hz', measured=0.5 * (lo + hi),
                             model=f, error=miss,
                             ok=miss <= TOLERANCE['trend_hz'] and f < curve(above)[1]))
    return rows, curves
