"""
Oil is never made or lost: the mass balance at the end stops and over long runs.

The short versions (20 s of simulated time per case) of ``benchmarks/soak.py``. Each run
is the device as a controller leaves it: parked at a stop under drive, pushed against the
retracted stop, a force beyond what the pump can hold, a random command sequence.
"""

import math

import numpy as np
import pytest

from hybrid_actuator_sim.model import load_preset
from hybrid_actuator_sim.model.conservation import oil_content
from hybrid_actuator_sim.simulator import ActuatorSimulator
from hybrid_actuator_sim.analysis.soak import CASES, run_case, sealed_chamber_pressure

SOAK_S = 20.0


#: Every case on pmn_pt; on Terfenol-D (5 us) the two that reach the cavitation floor; with
#: entrained air (MODEL.md §7.3: its content law) the random case, which visits the stops.
#: benchmarks/soak.py runs every case for 600 s.
SUITE_CASES = [('pmn_pt', case) for case in CASES] + [
    ('terfenol_51mm_lvc623', 'retracted_stop_pushed'),
    ('terfenol_51mm_lvc623', 'random_commands'),
    ('pmn_pt_hardware', 'random_commands')]


@pytest.mark.parametrize('preset, case', SUITE_CASES)
def test_a_long_run_makes_no_oil_and_settles(preset, case):
    """
    Mass balance, pressure bounds and drift over 20 s, against independent limits.

    - Mass: the circuit is closed, so its oil (model/conservation.py) stays what it was:
      relative error below 1e-9 (the method closes to round-off, about 1e-13).
    - Pressure: nothing below the cavitation floor, and the driving side never above the
      sealed-chamber pressure (the blocked stack compressing the chamber oil from the
      accumulator's pressure, ``sealed_chamber_pressure``): the pump cannot push harder;
      with a pushing load, not above twice its static pressure (a step load on the oil
      column overshoots to twice the static value).
    - Settled: over the last quarter the mean driving-side pressure moves by less than 1 %
      of the sealed-chamber pressure, and the pump piston does not drift (its mean moves
      less than 1 um). A case that ends at rest (drive off, valve open) is back at the rest
      pressure P_b, driving side and accumulator, within 10 Pa (``rest_equilibrium``: the
      oil is what it was at rest; 10 Pa is 0.05 mm^3 of oil in pmn_pt's accumulator, and
      both presets reach 0.01 Pa).
    """
    r = run_case(load_preset(preset), case, SOAK_S)
    assert r['finite']
    assert abs(r['mass_balance_error']) < 1e-9
    assert r['min_pressure'] >= r['floor'] - 1e-6
    assert r['peak_P_h'] <= r['sealed_pressure'] * 1.02
    if case != 'random_commands':  # a held state: it settles
        assert abs(r['P_h_drift']) < 0.01 * r['sealed_pressure']
        assert abs(r['piston_drift']) < 1e-6
    if not math.isnan(r['equilibrium']):  # ends at rest: back at the rest pressure
        for settled in (r['P_h_settled'], r['P_acc_settled']):
            assert abs(settled - r['equilibrium']) < 10.0


def test_the_far_stop_settles_below_the_sealed_chamber_pressure():
    """
    Parked at the far stop under full drive, P_h levels off.

    It settles where the discharge reed stops passing net flow: at most the sealed-chamber
    pressure, and no higher after 20 s than after 10 s (before the fix it rose 0.72 MPa/s
    without bound, the accumulator with it).
    """
    params = load_preset('pmn_pt')
    sim = ActuatorSimulator(params)
    sim.set_frequency(600.0)
    sim.set_amplitude(1.0)
    P_h = []
    for k in range(20000):
        sim.tick()
        if k % 1000 == 999:
            P_h.append(sim.outputs().P_h)
    assert sim.outputs().shaft_position == pytest.approx(params.cylinder_length
                                                         - 2 * params.dead_length)
    bound = sealed_chamber_pressure(sim.derived, 600.0, 1.0)
    assert max(P_h) < bound
    assert abs(P_h[-1] - P_h[9]) < 0.01 * bound
    assert abs(sim.outputs().P_acc) < 0.05e6


def test_the_monitor_sees_oil_that_is_made():
    """The monitor is the contract: oil added to a lump shows as that much oil."""
    sim = ActuatorSimulator(load_preset('pmn_pt'))
    d = sim.derived
    j = d.layout.P_lines.start + 2
    volume = d.lump_area[2] * d.lump_length[2]
    before = oil_content(sim.integrator.y[0], d)
    y = sim.integrator.y[0].copy()
    y[j] += d.beta * 1e-11 / volume  # 1e-11 m^3 at the reference density, to first order
    assert oil_content(y, d) - before == pytest.approx(1e-11, rel=1e-3)
    assert math.isfinite(sim.mass_balance_error)
    assert np.isclose(sim.mass_balance_error, 0.0, atol=1e-15)


@pytest.mark.parametrize('preset', ['terfenol_51mm_lvc623', 'terfenol_102mm_lvc623',
                                    'terfenol_102mm_hardware'])
def test_a_pull_the_floor_cannot_hold_yanks_the_shaft_out_without_making_oil(preset):
    """
    A pull at the rating, P_rated A_o (873 N), far past what the floor holds on the shaft.

    The floor holds at most (P_l - P_cav) A_o, about 0.55 kN, so the shaft is yanked from
    the retracted stop to the far stop in milliseconds: the driving side and the tube
    cavitate, and the tube's column, still flowing, empties the lumps behind it. Before
    the column-separation step (``_fixed_lump_effective``) a lump's content went below
    zero and the run ended within 5 ms ("a volume ran out of oil"). Now the stop holds the
    shaft, every content stays at or above zero (a lump of vapour at worst), and the oil
    balance closes to round-off (1e-9 here; the method reaches about 1e-14). With entrained
    air (the hardware preset) a run-dry lump is at absolute zero, and the next tick reads
    its content back from that pressure: once a division by zero, which ended the run.
    """
    sim = ActuatorSimulator(load_preset(preset))
    d = sim.derived
    sim.set_frequency(600.0)
    sim.set_amplitude(1.0)
    sim.set_force(-d.P_rated * d.A_o)
    lowest = math.inf
    for _ in range(500):
        sim.tick()
        y = sim.integrator.y[0]
        lowest = min(lowest, float(d.oil.content(y[d.layout.P_lines]).min()))
    assert sim.healthy, sim.integrator.message
    assert sim.outputs().shaft_position == pytest.approx(d.stroke)
    # Contents of vapour (D = 0), no less, but for one step: a lump that the repair takes
    # lent oil back from, after its own turn, may be short by a millionth of its oil until
    # the next step repairs it (the hardware preset: -7e-7; the reference sets: exactly 0).
    assert lowest >= -1e-6
    assert abs(sim.mass_balance_error) < 1e-9
