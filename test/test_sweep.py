"""Sweeps and the sweep CLI: batch against case-by-case, files, bad input."""

import csv
import re

import numpy as np
import pytest

from hybrid_actuator_sim.analysis import (CSV_COLUMNS, blocked_force, load_line, max_power,
                                          mean_velocity, run_sweep, steady_velocity)
from hybrid_actuator_sim.analysis.soak import sealed_chamber_pressure
from hybrid_actuator_sim.cli import sweep as sweep_cli
from hybrid_actuator_sim.integrators import RunSpec
from hybrid_actuator_sim.model import Commands, load_preset

from conftest import ONE_LUMP

FAST = dict(cycles=3, method='rk4', step_s=2e-6)


@pytest.fixture(scope='module')
def small():
    return load_preset('pmn_pt', **ONE_LUMP)


def test_batch_equals_case_by_case_and_on_dask(small, dask_engine):
    # Two run lengths (3 cycles at 1 and 2 kHz) in one batch: the shorter case's rows stop
    # at its own end. Half the simulated time of 500 Hz and 1 kHz, for the same check.
    kw = dict(frequencies_hz=[1000.0, 2000.0], loads_kg=[0.0, 1.0], **FAST)
    batch = run_sweep(small, **kw)
    serial = run_sweep(small, mode='serial', **kw)
    parallel = run_sweep(small, engine=dask_engine, **kw)
    assert [(r['frequency_hz'], r['load_kg']) for r in batch] == \
        [(1000.0, 0.0), (2000.0, 0.0), (1000.0, 1.0), (2000.0, 1.0)]
    for a, b, c in zip(batch, serial, parallel):
        for key in ('mean_velocity_m_s', 'steady_velocity_m_s', 'peak_chamber_pressure_pa'):
            assert a[key] == pytest.approx(b[key], rel=1e-9)
            assert a[key] == pytest.approx(c[key], rel=1e-9)
        assert a['status'] == 'ok'
        assert a['flow_m3_s'] > 0


def test_staggered_sweep_runs_case_by_case(small):
    rows = run_sweep(small, [500.0, 1000.0], cycles=3, method='staggered', step_s=5e-6)
    ref = run_sweep(small, [500.0, 1000.0], **FAST)
    for r, q in zip(rows, ref):
        assert r['mean_velocity_m_s'] == pytest.approx(q['mean_velocity_m_s'], rel=0.03)


def test_the_steady_peak_is_the_last_halfs():
    """
    The steady peak chamber pressure is the largest P_ch of the run's last half.

    From rest the first strokes push the line's oil from standstill, and the chamber spikes
    above the cycle that follows; the steady peak leaves them out. Checked against the same
    run made directly, every step recorded: the sweep's last half is its steps k >= n // 2
    (1.451 MPa on pmn_pt at 600 Hz, against 1.480 over the run). Mid-stroke the discharge
    reed opens below the sealed-chamber pressure (2.09 MPa), so the steady peak is below it.
    """
    params = load_preset('pmn_pt')
    row = run_sweep(params, [600.0], cycles=10, method='staggered', step_s=5e-6)[0]
    run = RunSpec.of(params, 'staggered', 5e-6)
    n = round(10 / 600.0 / 5e-6)
    _, y = run.integrator(Commands.make(600.0, 1.0)).advance(n * 5e-6, record_every=1)
    P_ch = y[:, 0, run.derived.layout.P_ch]
    assert len(P_ch) == n
    assert row['peak_chamber_pressure_pa'] == pytest.approx(P_ch.max(), rel=1e-12)
    steady = row['steady_peak_chamber_pressure_pa']
    assert steady == pytest.approx(P_ch[n // 2 - 1:].max(), rel=1e-12)
    assert steady < row['peak_chamber_pressure_pa']
    assert steady < sealed_chamber_pressure(run.derived, 600.0, 1.0, run.derived.P_b)


def test_line_fits_are_exact_on_lines():
    t = np.linspace(0, 1, 101)
    x = 0.005 + 0.12 * t
    assert mean_velocity(t, x) == pytest.approx(0.12)
    assert steady_velocity(t, np.where(t < 0.5, 0.0, 0.3 * (t - 0.5))) == pytest.approx(0.3)
    loads = np.array([0.0, 2.0, 4.0])
    v = 0.1 - 0.001 * 9.81 * loads  # v0 = 0.1 m/s, 1 mm/s per N
    assert blocked_force(loads, v) == pytest.approx(100.0)
    F_block, v0 = load_line(loads, v)
    assert max_power(F_block, v0) == pytest.approx(2.5)
    with pytest.raises(ValueError, match='does not fall with load'):
        load_line(loads, 0.1 + 0.001 * loads)


def test_cli_writes_csv_and_plot(tmp_path, capsys):
    out_csv, out_png = tmp_path / 's.csv', tmp_path / 's.png'
    code = sweep_cli.main(['--preset', 'pmn_pt', '--frequencies', '500:1000:500',
                           '--loads', '0,1', '--cycles', '3', '--step', '2e-6',
                           '--set', 'lumps_tube=1', '--set', 'lumps_port=1',
                           '--csv', str(out_csv), '--plot', str(out_png)])
    assert code == 0
    with open(out_csv, newline='') as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == CSV_COLUMNS
    assert len(rows) == 4 and {r['preset'] for r in rows} == {'pmn_pt'}
    assert out_png.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    table = capsys.readouterr().out
    assert 'v_mean [mm/s]' in table and '1000' in table


@pytest.mark.parametrize('argv, match', [
    (['--amplitude', '1.5'],               r'--amplitude: 1.5: allowed range \[0, 1\]'),
    (['--frequencies', '100,-5'],          r'-5 in .100,-5.: allowed range \[0, inf\)'),
    (['--frequencies', '0'],               r'frequency 0.0 Hz: a sweep needs frequencies > 0'),
    (['--frequencies', '9:1:1'],           r'need step > 0 and stop >= start'),
    (['--cycles', '0'],                    r'--cycles: 0: allowed range \(0, inf\)'),
    (['--preset', 'nope'],                 r"unknown preset 'nope'; allowed: .*pmn_pt"),
    (['--set', 'lumps_tube=0'],            r'lumps_tube = 0 1: allowed range \[1, 64\]'),
    (['--set', 'beta=1'],                  r"unknown parameter 'beta'"),
    (['--method', 'euler'],                r"invalid choice: 'euler'"),
    (['--step', '1e-4'],                   r'step_s = 0.0001 s: rk4 is stable up to'),
    (['--method', 'staggered', '--step', '1e-5', '--lumps', 'preset'],
     r'lumps_tube = 8: at a step of 1e-05 s'),
    (['--frequencies', '900,2500'],
     r'--frequencies 2500 Hz: allowed up to 1000 Hz \(the input model G\(f\) was measured up '
     r'to 1000 Hz: physics.input_polynomial_max_frequency; --set it to extrapolate\)'),
    (['--step', '1e-5', '--frequencies', '6000', '--set', 'input_polynomial_max_frequency=1e4'],
     r'frequency_hz = 6000.0 Hz: allowed range \[0, 5000\] \(a step of 1e-05 s'),
])
def test_cli_refuses_bad_input_with_exit_2(argv, match, capsys):
    with pytest.raises(SystemExit) as info:
        sweep_cli.main(argv + ['--cycles', '1'] if '--cycles' not in argv else argv)
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert 'Traceback' not in err
    assert re.search(match, err), err
