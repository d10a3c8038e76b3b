"""The real-time method (staggered) against the reference RK4, and at the extremes."""

import importlib.util
import os
import re

import numpy as np
import pytest

from hybrid_actuator_sim.analysis import mean_velocity
from hybrid_actuator_sim.integrators import RunSpec, make_integrator, realtime_step_s
from hybrid_actuator_sim.integrators.realtime import check_lump_stability
from hybrid_actuator_sim.model import Commands, derive, input_gains, load_preset
from hybrid_actuator_sim.model.state import TRACE_SIGNALS, trace_rows
from hybrid_actuator_sim.simulator import ActuatorSimulator

from conftest import map_in_processes, simulate

STEP = 10e-6  # the PMN sets' real-time step (MODEL.md §5)


def step_of(name, **overrides):
    """Return the preset's real-time step [s] (10 us PMN, 6.25 us Terfenol-D)."""
    return realtime_step_s(derive(load_preset(name, **overrides)))


def realtime(name, step_s=STEP, **overrides):
    """Return a preset with the lump counts the staggered method uses at ``step_s``."""
    return RunSpec.of(load_preset(name, **overrides), 'staggered', step_s).params


def test_real_time_steps_divide_a_tick_and_respect_the_validated_step():
    assert step_of('pmn_pt') == STEP
    assert step_of('terfenol_51mm_lvc5050') == pytest.approx(6.25e-6)  # its realtime_step
    assert step_of('pmn_pt', realtime_step=8e-6) == pytest.approx(8e-6)
    # A stiff oil gets a smaller stable step whatever the validated one.
    assert step_of('pmn_pt', bulk_modulus=4e9) < STEP
    # Every default goes through the same rule; RK4 keeps its own step and the lumps.
    terfenol = load_preset('terfenol_51mm_lvc5050')
    run = RunSpec.of(terfenol, 'staggered')
    assert run.step_s == pytest.approx(6.25e-6) and run.params == realtime(
        'terfenol_51mm_lvc5050', 6.25e-6)
    assert RunSpec.of(terfenol, 'rk4') == RunSpec(terfenol, 'rk4', 1e-6)
    integ = make_integrator(terfenol, 'staggered', Commands.make(300.0, 1.0))
    assert integ.h == pytest.approx(6.25e-6)
    # The policy's lumps are stable at its step, and the preset's own are refused there.
    with pytest.raises(ValueError, match=r'lumps_tube = 8: at a step of 1e-05 s'):
        RunSpec.of(load_preset('pmn_pt'), 'staggered', lumps='preset').check()


def figures(d, t, y):
    return mean_velocity(t, y[:, d.layout.x_L]), y[:, d.layout.P_ch].max()


def test_converges_to_rk4_with_the_same_lumps(pmn):
    # Same lumps, small step: the scheme itself, without the lump reduction.
    f = 1000.0
    ref = figures(*simulate(pmn, 'rk4', 5 / f, 1e-6, frequency_hz=f))
    fast = figures(*simulate(pmn, 'staggered', 5 / f, 1e-6, frequency_hz=f))
    assert fast[0] == pytest.approx(ref[0], rel=0.005)
    assert fast[1] == pytest.approx(ref[1], rel=0.01)


#: (preset, frequency [Hz], cycles from rest, RK4 step [s]) where the real-time method meets
#: RK4. RK4 at 2 us is within 0.13 % of its 1 us velocity on the first two (0.09 and 0.13 %),
#: in half the time; the third, 0.75 % off at 2 us, keeps 1 us.
AGREEMENT_CASES = [
    ('pmn_pt',                600.0, 10, 2e-6),
    ('terfenol_51mm_lvc623',  300.0, 6, 2e-6),
    # 20 cycles from rest as in the benchmark: +0.3 % at 6.25 us, +1.1 % at 8 us; 10
    # cycles, in half the RK4: +0.65 % in velocity, +0.37 % in peak chamber pressure.
    ('terfenol_102mm_lvc623', 700.0, 10, 1e-6),
]


def agreement_figures(key):
    """Return (mean velocity, peak chamber pressure) of ((name, f, cycles, h_rk4), method)."""
    (name, f, cycles, h_rk4), method = key
    if method == 'rk4':
        return figures(*simulate(load_preset(name), 'rk4', cycles / f, h_rk4, frequency_hz=f))
    h = step_of(name)
    return figures(*simulate(realtime(name, h), 'staggered', cycles / f, h, frequency_hz=f))


@pytest.fixture(scope='module')
def agreement_runs():
    """Run every agreement case by both methods, two at a time: {(case, method): figures}."""
    keys = [(case, method) for case in AGREEMENT_CASES for method in ('rk4', 'staggered')]
    return dict(zip(keys, map_in_processes(agreement_figures, keys)))


@pytest.mark.slow
@pytest.mark.parametrize('case', AGREEMENT_CASES, ids=lambda c: f'{c[0]}-{c[1]:g}-{c[2]}')
def test_agrees_with_rk4_within_the_real_time_tolerances(agreement_runs, case):
    ref, fast = agreement_runs[case, 'rk4'], agreement_runs[case, 'staggered']
    assert fast[0] == pytest.approx(ref[0], rel=0.02)  # mean velocity
    assert fast[1] == pytest.approx(ref[1], rel=0.05)  # peak chamber pressure


@pytest.mark.parametrize('frequency_hz', [100.0, 600.0])
def test_a_stiff_piston_bypass_is_taken_at_the_steps_end_pressures(frequency_hz):
    """
    The 51 mm set's bypass (1.30 mm) evens its two sides out in a few us, under the step.

    Its laminar conductance C_d A sqrt(2/rho0)/sqrt(p_cr) against the two end volumes'
    stiffness beta_eff/V is a time constant of a few us (2 us with the set's earlier air);
    the step is 6.25 us. Taken after the step's other flows, at the pressures they left
    and with the ends' own beta_eff, the
    real-time step agrees with the same method at 1 us (its lumps) within 2 % in mean
    velocity from rest. Taken at the step's start with the rating's modulus, as the §7.4
    leaks are, the 1.45 mm bypass of the first round was 19 % off at 100 Hz and 9 % at
    600 Hz (26.7 against 22.5, 87.7 against 80.2 mm/s), converging at first order.
    """
    name = 'terfenol_51mm_hardware'
    cycles = {100.0: 5, 600.0: 10}[frequency_hz]
    h = step_of(name)
    params = realtime(name, h)
    assert params.piston_bypass_diameter == pytest.approx(1.30e-3)
    v_rt, v_fine = (figures(*simulate(params, 'staggered', cycles / frequency_hz, step,
                                      frequency_hz=frequency_hz))[0] for step in (h, 1e-6))
    assert v_rt == pytest.approx(v_fine, rel=0.02)


def test_a_bypass_does_not_slow_the_last_millimetres_to_the_far_stop():
    """
    Near the far stop the bypass is solved with the short driven-side lumps.

    Started 4 mm short of the far stop at 800 Hz, the 51 mm set's shaft lands after
    176.5 ms with the method at 1 us (72.2 ms before its air went 2.2 -> 10.5 %). Its two
    last lumps are then under 11.8 mm long, the implicit pass's range at 6.25 us. With
    the leak taken after that pass, each step it raised the first lump by h beta q / V,
    the lumps worked against that top, and the pressure the shaft pushed against stood
    high: with the set's earlier lumps (1/4/1/2) the shaft took 74.9 ms at 5 us against
    49.4 ms (+52 %), and P_h peaked at 1.33 against 1.18 MPa. Solved with the lumps, the
    real-time step lands within 5 % and peaks within 2 % (now 176.45 against 176.49 ms and
    0.900 against 0.908 MPa; with 2.2 % air 72.7 ms and 1.157 against 1.176 MPa, and 50.8
    against 49.5 ms before the set's refit).
    """
    params = load_preset('terfenol_51mm_hardware')
    arrivals, peaks = [], []
    for step in (step_of('terfenol_51mm_hardware'), 1e-6):
        run = RunSpec.of(params, 'staggered', step)
        d, lay = run.derived, run.derived.layout
        far = d.x_L0 + d.stroke
        y0 = run.integrator(Commands.make(800.0, 1.0)).y
        y0[0, lay.x_L] = far - 4e-3
        integ = run.integrator(Commands.make(800.0, 1.0), y0=y0)
        t, y = integ.advance(0.2, record_every=int(round(1e-5 / step)))
        landed = y[:, 0, lay.x_L] >= far - 1e-9
        assert landed.any()
        arrivals.append(t[np.argmax(landed)])
        peaks.append(y[:, 0, lay.P_h].max())
    assert arrivals[0] == pytest.approx(arrivals[1], rel=0.05)
    assert peaks[0] == pytest.approx(peaks[1], rel=0.02)


def _physical(d, y):
    lay = d.layout
    assert np.all(np.isfinite(y))
    assert np.all((y[:, lay.x_L] >= d.x_L0) & (y[:, lay.x_L] <= d.L_o - d.x_L0))
    for r in (lay.r_out, lay.r_in):
        assert np.all((y[:, r] >= 0.0) & (y[:, r] <= 1.0))


@pytest.mark.parametrize('name', ['pmn_pt', 'terfenol_102mm_lvc5050'])
def test_1000_hz_full_amplitude_stays_finite_and_physical(name):
    h = step_of(name)
    d, t, y = simulate(realtime(name, h), 'staggered', 20e-3, h, frequency_hz=1000.0)
    _physical(d, y)
    assert mean_velocity(t, y[:, d.layout.x_L]) > 0


def test_heavy_load_stalls_the_shaft_and_stays_finite():
    p = realtime('pmn_pt')
    d = derive(p)
    g_ac, _ = input_gains(p, 600.0)
    stack_blocked_force = d.K_a * p.free_strain * p.active_length * g_ac / d.A_ch * d.A_o
    d, t, y = simulate(p, 'staggered', 50e-3, STEP, frequency_hz=600.0,
                       external_force_n=2 * stack_blocked_force)
    _physical(d, y)
    assert np.ptp(y[:, d.layout.x_L]) == 0.0  # never left the retracted stop


def test_shaft_runs_into_the_far_stop_and_stays_there():
    d, t, y = simulate(realtime('pmn_pt'), 'staggered', 0.6, STEP, frequency_hz=600.0)
    _physical(d, y)
    lay = d.layout
    at_stop = y[:, lay.x_L] == d.L_o - d.x_L0
    assert at_stop[-1] and at_stop.sum() > 1000  # held there for a while
    assert np.all(y[at_stop, lay.v_L] == 0.0)


def test_sudden_frequency_change_keeps_the_drive_phase_and_stays_finite():
    integ = make_integrator(load_preset('pmn_pt'), 'staggered', Commands.make(300.0, 1.0))
    d = integ.d
    t1, y1 = integ.advance(10e-3, record_every=1)
    phase_before = integ.phase[0]
    integ.set_commands(Commands.make(900.0, 1.0))
    t2, y2 = integ.advance(10e-3, record_every=1)
    n = integ.steps_for(10e-3)
    expected = np.mod(phase_before + 2 * np.pi * 900.0 * STEP * n, 2 * np.pi)
    assert integ.phase[0] == pytest.approx(expected, abs=1e-9)
    V = np.r_[y1[:, 0, d.layout.V], y2[:, 0, d.layout.V]]
    jump = abs(V[len(t1)] - V[len(t1) - 1])
    typical = np.max(np.abs(np.diff(V[len(t1):])))
    assert jump <= typical  # no step in the drive at the switch
    _physical(d, y2[:, 0, :])
    assert integ.status == 'running'


def test_a_refused_command_leaves_the_commands_in_effect():
    """
    One check, the integrator's: a refused value changes nothing and says what is allowed.

    The simulator hands the integrator its commands unchecked, and the integrator's limits
    (its step's frequency limit included) refuse before anything is taken: the commands in
    effect stay the last good ones, as a node keeps running on its last good command.
    """
    sim = ActuatorSimulator(load_preset('pmn_pt'))
    sim.apply_commands(frequency_hz=600.0, amplitude=0.5)
    before = sim.command_values()
    for bad, says in ((dict(amplitude=2.0), 'amplitude = 2.0: allowed range [0, 1]'),
                      (dict(frequency_hz=1e6), 'a step of 1e-05 s resolves at most'),
                      (dict(external_force_n=float('nan')), 'external_force_n = nan N')):
        with pytest.raises(ValueError, match=re.escape(says)):
            sim.apply_commands(**bad)
        assert sim.command_values() == before
    sim.tick()
    assert sim.healthy and sim.command_values() == before


def test_unstable_lump_counts_are_refused():
    with pytest.raises(ValueError, match=r'lumps_tube = 8: at a step of 1e-05 s.*at most 4'):
        check_lump_stability(derive(load_preset('pmn_pt')), 1e-5)
    check_lump_stability(derive(realtime('pmn_pt')), STEP)


def test_diverging_state_is_a_status_not_a_crash():
    integ = make_integrator(load_preset('pmn_pt'), 'staggered', Commands.make(600.0, 1.0))
    d = integ.d
    integ._s[d.layout.P_ch] = 1e308  # a state no physics reaches
    before = list(integ._s)
    integ.advance(1e-3)
    assert integ.status == 'failed'
    assert 'non-finite state' in integ.message and 'staggered' in integ.message
    # It names what went wrong, not always the last scalar (rdot_in), and keeps the last
    # good state (the call's start) instead of a half-updated one.
    assert 'rdot_in' not in integ.message
    assert list(integ._s) == before and integ.t == 0.0


@pytest.mark.parametrize('name', ['pmn_pt', 'pmn_pt_bidirectional'])
def test_the_kernel_trace_equals_the_trace_of_the_full_state(name):
    # The node's trace comes from a recording path of its own inside the generated loop;
    # it must match the trace taken from the full recorded state, sample for sample.
    run = RunSpec.of(load_preset(name), 'staggered', STEP)
    d = run.derived
    runs = [run.integrator(Commands.make(600.0, 1.0)) for _ in range(2)]
    fast = runs[0].advance_trace(2e-3, 5)
    t, y = runs[1].advance(2e-3, record_every=5)
    slow = trace_rows(d.layout, t, y[:, 0, :])
    assert fast.shape == (40, len(TRACE_SIGNALS))
    np.testing.assert_allclose(fast, slow, rtol=1e-12, atol=0.0)
    assert np.array_equal(runs[0].y, runs[1].y)  # the recording does not touch the state


def test_the_rk4_reference_cache_key_follows_the_parameters_and_the_model_code():
    """benchmarks/realtime.py's cache went stale silently when keyed on settings alone."""
    path = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                        'benchmarks', 'realtime.py')
    spec = importlib.util.spec_from_file_location('realtime_benchmark', path)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    p = load_preset('pmn_pt')
    key = bench.reference_key(p)
    assert bench.reference_key(load_preset('pmn_pt')) == key  # deterministic
    assert bench.reference_key(p.with_overrides(bulk_modulus=7e8)) != key
    # A change to any file the reference depends on changes the key too.
    bench.REFERENCE_CODE = bench.REFERENCE_CODE + ['integrators/staggered.py']
    assert bench.reference_key(p) != key
