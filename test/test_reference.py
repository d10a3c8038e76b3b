"""The reference point of MODEL.md §5, reproduced by the reference RK4 at 1 us."""

import pytest

from hybrid_actuator_sim.analysis import mean_velocity

from conftest import simulate


@pytest.mark.slow
def test_pmn_600hz_reference_point(pmn):
    # PMN set, 400 V polynomial, full drive, no load, 600 Hz, 10 cycles from rest,
    # 2/8/2/2 lumps, RK4 at 1 us, slope over the whole run: about 180.4 mm/s.
    d, t, y = simulate(pmn, 'rk4', 10 / 600, 1e-6, frequency_hz=600.0)
    v = mean_velocity(t, y[:, d.layout.x_L])
    assert v == pytest.approx(0.1804, rel=5e-3)
