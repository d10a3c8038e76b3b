"""The staggered kernel's generator: its printed source is what runs, section by section."""

import math

import pytest

from hybrid_actuator_sim.integrators import RunSpec
from hybrid_actuator_sim.integrators import _staggered_kernel as gen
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
