"""
The overload step (plant/governor.py): a host too slow for the step keeps real time coarser.

The policy alone, on synthetic loads; the switch in the simulator, against runs that never
switch and against the mass balance; and a plant process that takes it.
"""

import time

import numpy as np
import pytest

from hybrid_actuator_sim.model import load_preset
from hybrid_actuator_sim.model.state import TRACE_SIGNALS
from hybrid_actuator_sim.plant import PlantProcess, PlantSpec
from hybrid_actuator_sim.plant.governor import StepGovernor
from hybrid_actuator_sim.simulator import ActuatorSimulator

FINE, COARSE = 6.25e-6, 1.0 / 120e3  # the 51 mm hardware set's step and overload step


def _feed(governor, load, ticks, lag=0.0):
    """Observe ``ticks`` ticks of ``load``; return the 1-based ticks that switched."""
    return [(k, s) for k in range(1, ticks + 1)
            if (s := governor.observe(load, lag)) is not None]


def test_the_governor_gives_the_step_up_under_load_and_takes_it_back_with_room():
    """
    Check the switches against the policy's arithmetic (module text of plant/governor.py).

    Windows of 250 ticks, high 0.9, so low 0.675; the cost ratio is 8.333/6.25 = 4/3.
    - A mean load of 0.5 never leaves the fine step; 0.95 leaves it at the window's end,
      the 250th tick.
    - On the coarse step a load of 0.6 predicts 0.8 on the fine one, over 0.675: it stays.
      0.45 predicts 0.6: it goes back at the first window end after the 2000-tick dwell.
      The windows restart at the switch, and the 0.6 ticks filled 1000 of them.
    - Overloaded again within 10 000 ticks of the return, the dwell doubles to 4000.
    - A lag of over half the 50-tick catch-up allowance switches at once.
    - ``fall_back`` returns to the fine step at once, and the lag trigger then waits a
      window; overloaded again, that is a relapse.
      A switch refused and undone before any tick ran at it counts for nothing.
    """
    g = StepGovernor(FINE, COARSE, max_catchup_ticks=50, window_ticks=250,
                     dwell_ticks=2000, relapse_ticks=10000)
    assert g.cost_ratio == pytest.approx(4.0 / 3.0) and g.low == pytest.approx(0.675)
    assert _feed(g, 0.5, 1000) == []
    assert _feed(g, 0.95, 250) == [(250, COARSE)]
    assert _feed(g, 0.6, 1000) == []
    assert _feed(g, 0.45, 1500) == [(1000, FINE)]  # 2000 ticks on the coarse step
    assert g.coarse_ticks == 2000 and g.switches == 1
    assert _feed(g, 0.95, 250) == [(250, COARSE)]  # a relapse, 250 ticks after the return
    assert g.dwell == 4000
    assert _feed(g, 0.3, 4000) == [(4000, FINE)]
    assert _feed(g, 0.2, 20000) == []
    assert _feed(g, 0.1, 10, lag=26.0) == [(1, COARSE)]
    assert g.dwell == 2000  # 20 000 ticks after the return: no relapse
    assert g.fall_back() == FINE and g.step_s == FINE  # a command the coarse step cannot run
    assert _feed(g, 0.1, 260, lag=26.0) == [(251, COARSE)]  # a window after the switch
    assert g.dwell == 4000  # a relapse: 251 ticks after the return
    g.fall_back()
    switches, dwell = g.switches, g.dwell
    assert _feed(g, 0.95, 250) == [(250, COARSE)]  # refused at once (no tick at it) ...
    g.fall_back()
    assert (g.switches, g.dwell, g.step_s) == (switches, dwell, FINE)  # ... and undone
    with pytest.raises(ValueError, match='must be longer than the step'):
        StepGovernor(COARSE, FINE, 50)


def _pumping_run(step_for_tick, seconds):
    """
    Run pmn_pt at 600 Hz from rest on to the far stop; the step of each tick from a rule.

    Return the shaft positions per tick [m], P_h per tick [Pa], the largest mass balance
    error [1], the final time [s] and the trace rows of the last tick.
    """
    sim = ActuatorSimulator(load_preset('pmn_pt'), tick_s=1e-3, trace_rate_hz=20000.0)
    sim.set_frequency(600.0)
    sim.set_amplitude(1.0)
    x, P_h, balance = [], [], 0.0
    for k in range(round(seconds * 1e3)):
        sim.set_step(step_for_tick(k))
        rows = sim.tick()
        out = sim.outputs()
        x.append(out.shaft_position)
        P_h.append(out.P_h)
        balance = max(balance, abs(sim.mass_balance_error))
    return np.array(x), np.array(P_h), balance, sim.t, rows


def test_a_run_that_switches_its_step_keeps_its_oil_time_and_trajectory():
    """
    Switch pmn_pt between 10 and 12.5 us every 0.1 s, 12 s: to the far stop and held there.

    - The oil's content is exact at any step (model/conservation.py), so the balance
      closes to round-off across every switch, the far stop included.
    - Time is whole ticks: 12 000 ticks are 12 s, and the last tick's trace still has 20
      rows 50 us apart (4 steps a row at 12.5 us, 5 at 10: the rate's nearest).
    - Both steps are the same method on the same lumps. Each 0.1 s runs one of them, so
      the switched run settles between the two: the mean velocity from 50 to 250 ms, and
      the far stop's reed balance (P_h over the last 3 s), lie between the fine-only and
      the coarse-only runs (to 0.1 % of the value, for the switches' one-step shifts).
    """
    seconds = 12.0
    fine = _pumping_run(lambda k: 1e-5, seconds)
    coarse = _pumping_run(lambda k: 1.25e-5, seconds)
    switched = _pumping_run(lambda k: (1e-5, 1.25e-5)[(k // 100) % 2], seconds)
    x, P_h, balance, t, rows = switched
    assert balance < 1e-12
    assert t == pytest.approx(seconds, abs=1e-9)
    assert rows.shape == (20, len(TRACE_SIGNALS))
    assert np.allclose(np.diff(rows[:, 0]), 50e-6, atol=1e-12)

    def velocity(run):
        return (run[0][250] - run[0][50]) / 0.2

    def stop_pressure(run):
        return run[1][-3000:].mean()

    assert x[-1] == pytest.approx(x.max()) and x.max() > 0.02  # parked at the far stop
    for measure in (velocity, stop_pressure):
        low, high = sorted((measure(fine), measure(coarse)))
        assert low * 0.999 <= measure(switched) <= high * 1.001, measure.__name__


def test_a_step_the_run_cannot_take_is_refused_and_changes_nothing():
    """
    The tick must stay whole steps, and the lumps stable; the trace keeps its rate.

    At 20 kHz a trace row is due every 50 us: 6.25 steps of 8 us, taken as 6 (48 us), as
    a run started at 8 us does, so a tick gives 20 or 21 rows, 22 at most with its end.
    """
    sim = ActuatorSimulator(load_preset('pmn_pt'), tick_s=1e-3, trace_rate_hz=20000.0)
    with pytest.raises(ValueError, match=r'step 7e-06 s: the tick .* whole number of steps'):
        sim.set_step(7e-6)  # 142.9 steps a tick
    with pytest.raises(ValueError, match='stable up to'):
        sim.set_step(25e-6)  # 40 steps a tick, but past the method's bound
    assert sim.trace_rows_per_tick() == 21 and sim.trace_rows_per_tick(8e-6) == 22
    sim.set_step(8e-6)
    assert (sim.steps_per_tick, sim.trace_every) == (125, 6)
    rows = sim.tick()
    assert len(rows) in (20, 21) and np.allclose(np.diff(rows[:, 0]), 48e-6, atol=1e-12)
    sim.set_step(1e-5)
    hardware = ActuatorSimulator(load_preset('pmn_pt_hardware'), tick_s=1e-3)
    with pytest.raises(ValueError, match='chamber-port mode .* is unstable'):
        hardware.set_step(2e-5)  # h omega 3.3 (stable to 12.1 us): 1e-5 s is stable
    reference = ActuatorSimulator(load_preset('pmn_pt'), method='rk4', step_s=1e-6,
                                  tick_s=1e-3)
    with pytest.raises(ValueError, match='only the staggered method'):
        reference.set_step(2e-6)
    assert (sim.step_s, sim.steps_per_tick, sim.trace_every) == (1e-5, 100, 5)
    sim.tick()
    assert sim.t == pytest.approx(2e-3)


@pytest.mark.wall_clock
def test_a_plant_over_its_load_takes_the_overload_step_and_says_so_per_tick():
    """
    A plant told to give its step up past 1 % load does so after its first 250 ms window.

    pmn_pt at 10 us takes 20-60 % of a tick on this host, so the first window's mean is
    over 1 %: tick 251 on runs at 12.5 us, and ``overload_ticks`` counts them. Nothing is
    lost for it, and every tick keeps its 20 trace rows. A 1 % load is never predicted at
    the fine step again (the return needs 0.75 %), so it stays coarse. A frequency the
    coarse step does not resolve puts the plant back on its step. An overload step the
    set cannot take is refused before the plant runs, naming the parameter.
    """
    start = dict(frequency_hz=600.0, amplitude=1.0, external_force_n=0.0, load_mass_kg=0.0,
                 return_valve=0.0, direction=1.0)
    plant = PlantProcess(PlantSpec(load_preset('pmn_pt'), tick_s=1e-3, trace_rate_hz=2e4,
                                   commands=start, overload_step_s=1.25e-5,
                                   overload_load=0.01, max_catchup_ticks=1000))
    try:
        plant.start()
        time.sleep(1.0)
        records = plant.take()
        col = plant.facts.layout.column
        assert plant.lost == 0 and plant.shared.get('dropped') == 0
        step = records[:, col('step_s')]
        assert np.all(step[:250] == 1e-5) and np.all(step[250:] == 1.25e-5)
        assert records[-1, col('overload_ticks')] == len(records) - 250  # this tick too
        assert np.all(records[:, plant.facts.layout.slice('trace_count')] == 20)
        assert np.abs(records[:, col('mass_balance_error')]).max() < 1e-12
    finally:
        plant.close()
    # 7 kHz is within the 8 kHz the 51 mm set's 6.25 us step resolves (20 steps a cycle),
    # not the 6 kHz of its 8.33 us overload step. (pmn_pt's 4 kHz at 12.5 us is past the
    # 1 kHz its input polynomial holds to: a device never drives it there.) Given on the
    # coarse step, it puts the plant back on its step at the tick that takes it; each
    # switch after is refused, so it stays there, pumping, until 600 Hz is commanded: a
    # window later the plant is coarse again.
    fine, coarse = 6.25e-6, 1e-3 / 120
    plant = PlantProcess(PlantSpec(load_preset('terfenol_51mm_hardware'), tick_s=1e-3,
                                   commands=start, overload_step_s=coarse, overload_load=0.01,
                                   max_catchup_ticks=1000))
    try:
        plant.start()
        time.sleep(0.5)
        plant.command(frequency_hz=7000.0)
        time.sleep(0.6)
        records = plant.take()
        col = plant.facts.layout.column
        frequency = records[:, plant.facts.layout.slice('commands')][:, 0]
        k = np.argmax(frequency == 7000.0)
        assert k > 250 and np.all(frequency[k:] == 7000.0)
        step = records[:, col('step_s')]
        assert np.all(step[250:k] == coarse) and np.all(step[k:] == fine)
        assert np.all(records[:, col('healthy')] == 1.0)
        plant.command(frequency_hz=600.0)  # resolved again: the next window takes the step
        time.sleep(0.6)
        later = plant.take()
        frequency = later[:, plant.facts.layout.slice('commands')][:, 0]
        k = np.argmax(frequency == 600.0)
        assert k > 0 and np.all(later[k + 251:, col('step_s')] == coarse)
        assert plant.status == 'running' and plant.lost == 0
    finally:
        plant.close()
    with pytest.raises(ValueError, match=r'integrator.overload_step: step 1.2e-05 s: the tick'):
        PlantProcess(PlantSpec(load_preset('pmn_pt'), tick_s=1e-3, commands=start,
                               overload_step_s=1.2e-5))


def test_a_reset_and_a_fault_keep_the_overload_step():
    """
    A reset and a fault set on the coarse step leave the run on it, the oil exact.

    ``~/reset`` rebuilds the integrator from rest at the run's own step; the overload step
    holds through it (the host is no faster), so the next tick runs at 12.5 us, with time
    going on (the reset keeps it) and the balance counted from the reset. A fault compiles
    its loop at the step in use. A leaky discharge reed moves oil between volumes, so
    the balance still closes to round-off.
    """
    from hybrid_actuator_sim.model.faults import Faults
    sim = ActuatorSimulator(load_preset('pmn_pt'), tick_s=1e-3, trace_rate_hz=20000.0)
    sim.set_frequency(600.0)
    sim.set_amplitude(1.0)
    sim.set_step(1.25e-5)
    for _ in range(50):
        sim.tick()
    sim.reset()
    assert sim.integrator.h == 1.25e-5 and sim.steps_per_tick == 80
    sim.tick()
    assert sim.t == pytest.approx(0.051) and sim.outputs().shaft_position > 0.0
    sim.set_faults(Faults(discharge_reed='leaky'))
    for _ in range(200):
        rows = sim.tick()
    assert sim.integrator.h == 1.25e-5 and len(rows) == 20
    assert abs(sim.mass_balance_error) < 1e-12
    sim.set_step(1e-5)  # back on the fine step, the fault's loop compiled for it too
    sim.tick()
    assert sim.integrator.h == 1e-5 and sim.healthy
