"""The staggered kernel's generator: its printed source is what runs, section by section."""

import math
import re

import numpy as np
import pytest
from scipy.linalg import expm

from hybrid_actuator_sim.integrators import RunSpec
from hybrid_actuator_sim.integrators import _staggered_kernel as gen
from hybrid_actuator_sim.integrators.staggered import _reed_transition
from hybrid_actuator_sim.integrators.show_kernel import main as show_kernel
from hybrid_actuator_sim.model import Commands, load_preset


@pytest.mark.parametrize('name', ['pmn_pt', 'pmn_pt_bidirectional', 'terfenol_51mm_lvc623',
                                  'pmn_pt_hardware'])
def test_the_printed_kernel_is_the_one_that_runs(name, capsys):
    assert show_kernel([name]) == 0
    out = capsys.readouterr().out
    header, source = out.split('\n', 1)
    run = RunSpec.of(load_preset(name), 'staggered')
    lumps = run.derived.layout.lumps
    assert header == (f'# staggered kernel of {name}: step {run.step_s:g} s, lumps port '
                      f'{lumps[0]}, tube {lumps[1]}, exit {lumps[2]}, return {lumps[3]}, '
                      f'{run.derived.layout.n_states} states')
    integ = run.integrator(Commands.make(600.0, 1.0))
    namespace = {'_sqrt': math.sqrt, '_cos': math.cos, '_ran_dry': gen._ran_dry}
    exec(compile(source, 'printed', 'exec'), namespace)
    # Same bytecode, constants and names: the printed text compiles to the running loop.
    assert namespace['kernel'].__code__ == integ._kernel.__code__


@pytest.mark.parametrize('zeta_r', [0.0, 0.05, 0.7, 1.0, 1.0 + 1e-9, 3.0])
def test_the_reed_transition_is_the_matrix_exponential(zeta_r):
    """
    The closed form equals scipy's expm of A h, A = [[0, 1], [-w^2, -2 z w]] (MODEL.md §3.6).

    Undamped, underdamped, critical and just above, and overdamped, at pmn_pt's reed
    frequency and 10 us, and at ten times the step (an argument where the two branches'
    cos and cosh differ from 1 by far more than round-off).
    """
    omega_r = RunSpec.of(load_preset('pmn_pt'), 'staggered').derived.omega_r
    for h in (1e-5, 1e-4):
        A = np.array([[0.0, 1.0], [-omega_r ** 2, -2.0 * zeta_r * omega_r]])
        expected = expm(A * h).ravel()
        got = np.array(_reed_transition(omega_r, zeta_r, h))
        np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12 * abs(expected).max())


def test_show_kernel_refuses_an_unstable_layout_with_the_reason(capsys):
    assert show_kernel(['pmn_pt', '--lumps', 'preset']) == 2
    assert 'lumps_tube = 8: at a step of 1e-05 s' in capsys.readouterr().err


def test_fragment_folds_exact_literals_and_indents_code_where_it_stands():
    h = 0.1 + 0.2  # not a short decimal: the literal must round-trip
    inner = gen.Code('a = 1\nb = 2')
    text = gen.fragment(
        '''
        if x:
            {inner}
            {nothing}
        y = {h} * {n}
        ''', inner=inner, nothing=gen.Code(''), h=h, n=3)
    assert text == f'if x:\n    a = 1\n    b = 2\ny = {h!r} * 3'
    assert float(text.rsplit('= ', 1)[1].split(' *')[0]) == h


def test_input_lag_fragment_is_the_exact_first_order_update():
    """
    Check the §3.1 fragment against the exact solution of the input lag.

    MODEL.md §3.1: dV/dt = (u - V)/tau with u held over the step integrates exactly to
    V(h) = u + (V0 - u) exp(-h/tau); the fragment must compute that, not an Euler step.
    """
    d = RunSpec.of(load_preset('pmn_pt'), 'staggered').derived
    h = 1e-5
    scope = {'u': 80.0, 'V': 10.0}
    exec(gen._input_lag(d, h), scope)
    assert scope['V'] == pytest.approx(80.0 + (10.0 - 80.0) * math.exp(-h / d.tau), rel=1e-15)


def test_reed_fragment_clamps_at_the_seat_and_stops_the_closing_motion():
    """
    Check the §3.6 reed fragment's clamp at the seat.

    MODEL.md §3.6 and §5: a reed driven shut past its seat ends at r = 0 with no closing
    velocity left; a reed within its range just follows the exact transition.
    """
    transition = (0.9, 1e-6, -5e3, 0.8)  # (R00, R01, R10, R11), any stable transition
    code = gen._reeds(transition)
    scope = {'r_out': 0.01, 'rdot_out': -1e4, 'rc_out': -1.0,  # slammed shut
             'r_in': 0.5, 'rdot_in': 0.0, 'rc_in': 0.5}  # at rest at its command
    exec(code, scope)
    assert scope['r_out'] == 0.0 and scope['rdot_out'] == 0.0
    assert scope['r_out_old'] == 0.01
    assert scope['r_in'] == 0.5 and scope['rdot_in'] == 0.0


def test_a_reed_shut_and_pushed_shut_skips_its_transition_and_stays_exactly_shut():
    """
    Check the reed fragment's shortcut against the transition it skips.

    With r = 0, rdot = 0 and r_c <= 0 the transition gives r = r_c (1 - R00) <= 0 and
    rdot = -R10 r_c <= 0 (R00 in [0, 1], R10 <= 0), which the clamps return to r = rdot = 0:
    skipping it changes nothing. Any other state (open, opening, or a command to open)
    takes the full transition.
    """
    transition = (0.99997, 4.8e-6, -13.05, 0.936)
    full = gen._reeds(transition)
    for r, rdot, rc in [(0.0, 0.0, -0.3), (0.0, 0.0, 0.0), (0.0, 0.0, 0.2), (0.0, 5.0, -1.0),
                        (0.4, -3.0, -1.0)]:
        scope = {'r_out': r, 'rdot_out': rdot, 'rc_out': rc,
                 'r_in': r, 'rdot_in': rdot, 'rc_in': rc}
        exec(full, scope)
        e = r - rc
        r_new = rc + transition[0] * e + transition[1] * rdot
        rdot_new = transition[2] * e + transition[3] * rdot
        if r_new <= 0.0:
            r_new, rdot_new = 0.0, max(rdot_new, 0.0)
        elif r_new >= 1.0:
            r_new, rdot_new = 1.0, min(rdot_new, 0.0)
        assert (scope['r_out'], scope['rdot_out']) == (r_new, rdot_new)
        assert (scope['r_in'], scope['rdot_in']) == (r_new, rdot_new)
    assert 'if r_out > 0.0 or rdot_out > 0.0 or rc_out > 0.0:' in full


@pytest.mark.parametrize('x_star, tolerance', [(2e3, 1e-4), (20e3, 1e-4), (1e6, 1e-9)])
def test_a_stiff_leak_settles_where_its_orifice_law_passes_the_inflow(x_star, tolerance):
    """
    The leak fragment (``_leak``), fed a steady inflow, settles where f(dP) = Q.

    Two volumes joined by the 51 mm hardware set's bypass, of stiffness k (dP/dV, the two
    together), and an inflow Q taken before the leak, as the kernel's other flows are: each
    step dP += h k Q, the fragment's flow q, then dP -= h k q. Settled, q = Q (the contents'
    balance), and the difference left at the step's end, which the shaft sees next, is the
    one the §7.1 law passes Q at: f(dP) = Q, f = K dP / (dP^2 + p_cr^2)^(1/4). Here Q is
    f(x*) and k makes h k G = 1 there, as on that set at 6.25 us; x* is below p_cr (5 kPa),
    four p_cr, and 200 p_cr. Backward Euler solved by the law's tangent alone settles at
    12.7 kPa for x* = 20 kPa, where f is 0.78 Q: the law is concave, so the tangent
    over-passes (the 1.55 % it cost that set at 100 Hz); a Newton step from there left
    3.9e-4, 0.65 % and 0.57 % of f at the three. The fragment starts from the smaller of
    the roots for the law's square-root part and for its laminar slope, each exact in its
    limit, and its Newton step leaves 3.4e-5, 3.3e-5 and 5e-12.
    """
    d = RunSpec.of(load_preset('terfenol_51mm_hardware'), 'staggered').derived
    gain, p_cr, h = d.bp_gain, gen.LEAK_TRANSITION_PA, 6.25e-6

    def law(x):
        return gain * x / (x * x + p_cr * p_cr) ** 0.25

    den = x_star ** 2 + p_cr ** 2
    slope = gain * (den - 0.5 * x_star ** 2) / den ** 1.25
    inflow, k = law(x_star), 1.0 / (h * slope)
    code = compile(gen._leak('q', gain, h * k), 'leak', 'exec')
    dP = 0.0
    for _ in range(200):
        scope = {'sqrt': math.sqrt, 'dP': dP + h * k * inflow}
        exec(code, scope)
        dP += h * k * (inflow - scope['q'])
    assert scope['q'] == pytest.approx(inflow, rel=1e-9)
    assert law(dP) == pytest.approx(inflow, rel=tolerance)


@pytest.mark.parametrize('name, faults', [
    ('pmn_pt', {}), ('terfenol_51mm_lvc623', {}), ('pmn_pt_bidirectional', {}),
    ('pmn_pt_hardware', {}),
    ('pmn_pt', {'discharge_reed': 'leaky', 'intake_reed': 'stuck_open',
                'piston_leak_diameter': 0.3e-3, 'amplifier': 'limited', 'air_ingress': 0.2}),
    ('pmn_pt_bidirectional', {'discharge_reed': 'stuck_closed', 'intake_reed': 'leaky',
                              'piston_leak_diameter': 0.3e-3})])
def test_the_step_reads_only_acting_pressures_never_a_stale_state(name, faults):
    """
    Check that no step line reads a pressure state the step no longer forms.

    The loop keeps contents D and forms the acting pressures E* from them (P3 itself only
    for the records); P3 keeps the value it was unpacked with. A line reading P3 (not
    E3, and not P_acc, which is a state) would silently see the pressure of the call's
    start.
    """
    run = RunSpec.of(load_preset(name), 'staggered')
    source, _ = gen.generate_kernel(run.derived, run.step_s, (0.9, 1e-6, -5e3, 0.8),
                                    gen.Faults(**faults))
    step = source.split('for k in range(1, n_steps + 1):', 1)[1].split('if k == k_record:')[0]
    code = re.sub(r'#.*', '', step)  # comments may name a pressure
    assert re.findall(r'\bP(?:_ch|_h|_vp|_vb|\d+)\b', code) == []
    assert 'E_ch' in step and 'E0' in step
