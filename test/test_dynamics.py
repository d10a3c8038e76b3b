"""Right-hand side and state layout (MODEL.md §2-3): rest, batch consistency, checks."""

import numpy as np
import pytest

from hybrid_actuator_sim.model import (Commands, derive, dynamics, initial_state, layout_for,
                                       load_preset)

from conftest import simulate


def test_layout_counts_and_names_follow_the_lumps():
    p = load_preset('pmn_pt', lumps_port=3, lumps_tube=5, lumps_exit=1, lumps_return=2)
    lay = layout_for(p)
    assert lay.n_states == 14 + 2 * (3 + 5 + 1 + 2)
    names = lay.names()
    assert len(set(names)) == lay.n_states
    assert names[lay.P['tube'].start] == 'P_tube[0]'
    assert names[lay.Q['return'].stop - 1] == 'Q_return[1]'
    assert names[lay.P_ch] == 'P_ch'


@pytest.mark.parametrize('preset', ['pmn_pt', 'terfenol_102mm_lvc5050'])
def test_rest_state_is_an_equilibrium_without_drive(preset):
    d = derive(load_preset(preset, bias_pressure=2e6))
    y0 = initial_state(d)
    dy = dynamics(0.0, y0, Commands.make(600.0, 0.0), d)
    assert np.max(np.abs(dy)) < 1e-6
    assert y0[d.layout.x_p] < 0  # the bias pressure pushes the piston back (MODEL.md §3.10)


def test_without_drive_nothing_moves(pmn):
    d, t, y = simulate(pmn, 'rk4', 2e-3, 2e-6, amplitude=0.0)
    assert np.array_equal(y[-1], y[0])


def test_batch_rhs_equals_case_by_case(pmn):
    d, t, y = simulate(pmn, 'rk4', 2e-3, 2e-6, frequency_hz=700.0)
    states = y[[400, 700, 1000]]
    c = Commands.make([300.0, 600.0, 900.0], [1.0, 0.5, 0.8], [0.0, 1.0, 2.0], [0.0, 5.0, -3.0])
    batch = dynamics(1e-4, states, c, d)
    for i in range(3):
        one = Commands.make(c.frequency_hz[i], c.amplitude[i], c.load_mass_kg[i],
                            c.external_force_n[i])
        np.testing.assert_allclose(batch[i], dynamics(1e-4, states[i], one, d), rtol=1e-13,
                                   atol=0)


@pytest.mark.parametrize('kwargs, match', [
    (dict(frequency_hz=-1.0),               r'frequency_hz = -1.0 Hz: allowed range \[0, inf\]'),
    (dict(frequency_hz=float('nan')),       r'frequency_hz = nan Hz'),
    (dict(frequency_hz=100.0, amplitude=1.5), r'amplitude = 1.5: allowed range \[0, 1\]'),
    (dict(frequency_hz=100.0, load_mass_kg=-2.0), r'load_mass_kg = -2.0 kg'),
    (dict(frequency_hz=100.0, external_force_n=float('inf')), r'external_force_n = inf N'),
])
def test_bad_commands_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Commands.make(**kwargs)


def test_dynamics_checks_the_state(pmn):
    d = derive(pmn)
    c = Commands.make(600.0)
    with pytest.raises(ValueError, match=r'y has shape \(41,\)'):
        dynamics(0.0, np.zeros(41), c, d)
    y = initial_state(d)
    y[d.layout.P_h] = np.nan
    with pytest.raises(ValueError, match='non-finite'):
        dynamics(0.0, y, c, d)
