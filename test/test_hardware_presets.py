"""
One hardware description per prototype, held to every measured anchor (MODEL.md §6).

The README's table (``benchmarks/hardware_table.py``) is computed here on every run: the peak
velocity and its frequency at each test condition (voltage as amplitude, bias pressure,
amplifier, fixture), the blocked force from the load line, and the bias-pressure trend, each
against the issue's target (``analysis.hardware.TOLERANCE``). An anchor the description
cannot reach is listed in ``KNOWN_MISSES`` with the evidence of why; it is a strict xfail,
so a model change that brings it within its target fails here until the list is updated.
"""

import functools

import pytest

from hybrid_actuator_sim.analysis.hardware import ANCHORS, HARDWARE_PRESETS, anchor_table
from hybrid_actuator_sim.integrators.realtime import realtime_lumps, realtime_step_s
from hybrid_actuator_sim.model import load_preset
from hybrid_actuator_sim.model.derived import derive
from hybrid_actuator_sim.model.parameters import INPUT_FIELDS, amplifier_overrides

_FLAT = ('the PMN-PT curves are flat, within 4 % over 550-750 Hz (400 V) and 2 % over '
         '550-700 Hz (300 V), with their maxima near 570 and 610 Hz: the model does not move '
         'the peak with the voltage as the table does (the text says it "remains almost '
         'unchanged"; its summary has the peak "close to 700 Hz", line 8483)')
_BROAD = ('the curve is broad and its maximum sits where the joint fit left it, not where '
          'the one measured condition puts it: the fit places the velocities')
#: (preset, condition, quantity) -> why the one description misses it (README, "Hardware
#: presets": the mechanisms tried and what each did to the residuals).
KNOWN_MISSES = {
    ('pmn_pt_hardware', '400 V, 300 psi', 'frequency_hz'): _FLAT,
    ('terfenol_102mm_hardware', 'LVC5050, 200 psi', 'frequency_hz'): _BROAD,
}


@functools.lru_cache(maxsize=None)
def _table(preset):
    return anchor_table(preset)[0]


def _cases():
    for preset in HARDWARE_PRESETS:
        for anchor in ANCHORS[preset]:
            quantities = {'peak': ['velocity'] + (['frequency_hz'] if anchor.frequency_hz
                                                  == anchor.frequency_hz else []),
                          'blocked': ['force'], 'trend': ['trend_hz']}[anchor.kind]
            for q in quantities:
                key = (preset, anchor.condition.label, q)
                marks = ([pytest.mark.xfail(strict=True, reason=KNOWN_MISSES[key])]
                         if key in KNOWN_MISSES else [])
                yield pytest.param(*key, marks=marks, id='-'.join(key).replace(' ', '_'))


@pytest.mark.parametrize('preset, condition, quantity', list(_cases()))
def test_the_hardware_description_meets_the_anchor(preset, condition, quantity):
    row = next(r for r in _table(preset)
               if r['anchor'].condition.label == condition and r['quantity'] == quantity)
    assert row['ok'], (f'{preset}, {condition}: {quantity} measured {row["measured"]:.4g}, '
                       f'model {row["model"]:.4g} (error {row["error"]:+.3g})')


@pytest.mark.parametrize('preset', HARDWARE_PRESETS)
def test_a_hardware_preset_keeps_the_measured_values(preset):
    """
    Measured and datasheet values stay as measured (issue 17), the fit moves the rest.

    The liquid's bulk modulus is the oil's datasheet value without air (1.793 GPa, MODEL.md
    §6), the free strain the stack's or rod's measured one, the PMN-PT chamber its measured
    2.54 mm, its static friction the 22.3 N its hung weights measured and the rest of the
    dissertation's Table 4.2 as published (F_d 17.8 N, E_a 12 GPa, m_p 0.075 kg, K_s
    0.18 MN/m); the bias is a working input, so the floor is the vapour pressure, in gauge.
    """
    p = load_preset(preset)
    assert p.bulk_modulus == 1.793e9 and p.air_fraction > 0.0
    assert p.cavitation_pressure == pytest.approx(3e3 - 101325.0)
    if preset.startswith('pmn_pt'):
        assert p.free_strain == 1475e-6 and p.chamber_length == 2.54e-3
        assert (p.static_friction, p.dynamic_friction, p.active_modulus, p.piston_mass,
                p.preload_stiffness) == (22.3, 17.8, 12e9, 0.075, 0.18e6)
    else:
        assert p.free_strain == 1600e-6


@pytest.mark.parametrize('preset', HARDWARE_PRESETS)
def test_a_hardware_preset_holds_the_lumps_its_anchors_were_met_with(preset):
    """
    The description is the model its fit and its anchors ran: its own lumps are those.

    The anchors and the fit run the real-time method, whose lumps are the preset's own
    capped by what its step keeps stable (``realtime_lumps``). A preset asking for more
    would be one model in the node and another in an RK4 reference: the 102 mm set at
    2/8/2/2 runs 6 % faster at 1000 Hz than at the 1/5/1/2 it was fitted with (README,
    "Hardware presets"; since its step became 8 us it runs 1/3/1/2, its anchors re-run).
    So its own lumps are exactly what its step affords, and the reference checks the method
    on the model that meets the anchors.
    """
    p = load_preset(preset)
    d = derive(p)
    own = {name: getattr(p, name) for name in
           ('lumps_port', 'lumps_tube', 'lumps_exit', 'lumps_return')}
    assert realtime_lumps(d, realtime_step_s(d)) == own


@pytest.mark.parametrize('rod', ['51mm', '102mm'])
def test_the_lvc5050_preset_swaps_the_amplifier_and_nothing_of_the_pump(rod):
    """The amplifier is an input model (MODEL.md §4's table): the pump stays the same."""
    pump = load_preset(f'terfenol_{rod}_hardware').as_dict()
    other = load_preset(f'terfenol_{rod}_hardware_lvc5050').as_dict()
    changed = {k for k in pump if pump[k] != other[k]}
    assert changed <= set(INPUT_FIELDS) | {'bias_pressure'}
    assert {k: other[k] for k in INPUT_FIELDS} == amplifier_overrides(f'terfenol_{rod}_lvc5050')
