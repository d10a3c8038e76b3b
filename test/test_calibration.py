"""Calibration: recovering known parameters from the model's own data, and bad input."""

import re

import pytest

from hybrid_actuator_sim.analysis.calibration import (FitParameter, MeasuredPoint, calibrate,
                                                      check_input_range, parse_fit,
                                                      read_measurements, simulate_point)
from hybrid_actuator_sim.cli import calibrate as calibrate_cli
from hybrid_actuator_sim.model import load_preset
from hybrid_actuator_sim.replay.write import write_runs_from_rest


def _synthetic(true_params, operating_points):
    """Return 'measurements' made by the model itself at known parameters."""
    points = []
    for f, load in operating_points:
        p = MeasuredPoint(frequency_hz=f, amplitude=1.0, mean_velocity_m_s=0.0, load_kg=load)
        v, _ = simulate_point(true_params, p, cycles=20)
        points.append(MeasuredPoint(frequency_hz=f, amplitude=1.0, mean_velocity_m_s=v,
                                    load_kg=load))
    return points


@pytest.mark.parametrize('name, value, low, high', [
    ('reed_damping',   1.5,   0.5, 6.0),
    ('free_strain',    9e-4,  3e-4, 2e-3),
])
def test_recovers_a_known_parameter_from_synthetic_data(name, value, low, high):
    start = load_preset('pmn_pt')
    true = start.with_overrides(**{name: value})
    points = _synthetic(true, [(400.0, 0.0), (800.0, 0.0), (600.0, 2.0)])
    result = calibrate(start, points, [FitParameter(name, low, high)], cycles=20,
                       max_evaluations=30)
    assert result.fitted[name] == pytest.approx(value, rel=0.05)
    assert result.rms_final < 0.1 * result.rms_start
    assert not result.warnings


def test_reports_a_fit_pinned_at_its_bound():
    start = load_preset('pmn_pt')
    points = _synthetic(start.with_overrides(reed_damping=1.0), [(500.0, 0.0), (800.0, 0.0)])
    # The truth (1.0) lies below the allowed range: the fit ends on the bound, and says so.
    result = calibrate(start, points, [FitParameter('reed_damping', 2.0, 6.0)], cycles=20,
                       max_evaluations=20)
    assert result.fitted['reed_damping'] == pytest.approx(2.0, rel=0.02)
    assert any('pinned at its bound' in w for w in result.warnings)


def test_the_evaluation_budget_is_never_exceeded():
    """
    ``max_evaluations`` is the whole local fit, finite-difference Jacobians included.

    Two parameters: one Jacobian alone costs 2 evaluations, so a budget of 3 ends inside
    the first iteration. scipy's ``max_nfev`` counts neither, and gave 32 for a budget of
    5 before. The fit stops, keeps the best point it saw, and says why.
    """
    start = load_preset('pmn_pt')
    points = _synthetic(start.with_overrides(reed_damping=1.5), [(400.0, 0.0)])
    seen = []
    result = calibrate(start, points, [FitParameter('reed_damping', 0.5, 6.0),
                                       FitParameter('free_strain', 3e-4, 2e-3)],
                       cycles=6, max_evaluations=3,
                       progress=lambda n, rms: seen.append(n))
    assert result.evaluations == 3
    assert seen == [1, 2, 3]
    assert any('budget of 3 evaluations ran out' in w for w in result.warnings)
    assert result.rms_final <= result.rms_start


def test_one_fit_over_rows_at_several_biases_recovers_the_air_fraction():
    """
    A row's bias is its test's: data made at two biases by a known air fraction give it back.

    With entrained air (MODEL.md §7.3) the bias sets the oil's stiffness, so the two rows
    see one description at two stiffnesses; a fit that ignored the column would see two
    points of one condition and could not match both. The truth is the PMN-PT hardware set
    with 3 % air: at the set's own 0.9 % the 600 Hz velocity hardly moves with the air at
    either bias (within 4 % over 0.1-1.5 %, not monotonic: its walls carry most of the
    compliance), so no fit could tell the air from those rows; at 2-6 % the 100 psi row
    falls about 8 % per point of air while the 300 psi row stays within 3 %.
    """
    true = load_preset('pmn_pt_hardware').with_overrides(air_fraction=0.03)
    start = true.with_overrides(air_fraction=0.5 * true.air_fraction)
    points = []
    for bias in (0.69e6, 2.07e6):
        p = MeasuredPoint(600.0, 1.0, 0.0, bias_pressure_pa=bias)
        v, _ = simulate_point(true, p, cycles=12)
        points.append(MeasuredPoint(600.0, 1.0, v, bias_pressure_pa=bias))
    assert abs(points[0].mean_velocity_m_s / points[1].mean_velocity_m_s - 1) > 0.05
    result = calibrate(start, points, [FitParameter('air_fraction', 1e-3, 0.3)], cycles=12,
                       max_evaluations=15)
    assert result.fitted['air_fraction'] == pytest.approx(true.air_fraction, rel=0.05)


def test_cli_writes_a_preset_with_provenance_that_loads(tmp_path, capsys):
    data = tmp_path / 'm.csv'
    start = load_preset('pmn_pt')
    points = _synthetic(start.with_overrides(reed_damping=1.5), [(400.0, 0.0), (800.0, 0.0)])
    data.write_text('frequency_hz,amplitude,load_kg,mean_velocity_m_s\n' + ''.join(
        f'{p.frequency_hz},1.0,0,{p.mean_velocity_m_s}\n' for p in points))
    out = tmp_path / 'fitted.yaml'
    code = calibrate_cli.main(['--preset', 'pmn_pt', '--data', str(data), '--fit',
                               'reed_damping=0.5:6', '--out', str(out), '--cycles', '20',
                               '--set', 'return_valve_lag=0.004',  # closed: no effect here
                               '--plot', str(tmp_path / 'fit.png')])
    assert code == 0
    fitted = load_preset(str(out))
    assert fitted.reed_damping == pytest.approx(1.5, rel=0.05)
    assert fitted.bulk_modulus == start.bulk_modulus  # everything else from the preset
    assert fitted.return_valve_lag == 0.004  # ... but what --set changed
    import yaml
    doc = yaml.safe_load(out.read_text())
    # Written as the base and what differs from it, through the preset reader's module.
    assert doc['base'] == 'pmn_pt'
    assert set(doc['parameters']) == {'reed_damping', 'return_valve_lag', 'realtime_step'}
    assert doc['provenance']['data'] == str(data)
    assert doc['provenance']['fitted']['reed_damping']['bounds'] == [0.5, 6.0]
    assert doc['provenance']['set'] == {'return_valve_lag': 0.004}
    # The step the fit was simulated at is pinned in the preset.
    assert doc['provenance']['step_s'] == fitted.realtime_step == pytest.approx(1e-5)
    assert (tmp_path / 'fit.png').read_bytes()[:4] == b'\x89PNG'
    assert 'rms residual' in capsys.readouterr().out


@pytest.mark.parametrize('csv_text, match', [
    ('frequency_hz,amplitude\n600,1\n',
     'missing column.*mean_velocity_m_s, load_kg or force_n'),
    ('frequency_hz,amplitude,load_kg,mean_velocity_m_s\n0,1,0,0.1\n',
     r'line 2: frequency_hz = 0: allowed range \(0, 5000\] Hz'),
    ('frequency_hz,amplitude,load_kg,mean_velocity_m_s\n-50,1,0,0.1\n',
     r'line 2: frequency_hz = -50: allowed range'),
    ('frequency_hz,amplitude,load_kg,mean_velocity_m_s\n1e6,1,0,0.1\n',
     r'line 2: frequency_hz = 1e\+06: allowed range \(0, 5000\] Hz'),
    ('frequency_hz,amplitude,load_kg,mean_velocity_m_s\n600,1,0,-0.1\n',
     r'line 2: mean_velocity_m_s = -0.1: must be > 0'),
    ('frequency_hz,amplitude,load_kg,mean_velocity_m_s\n600,1,0,0\n',
     r'line 2: mean_velocity_m_s = 0: must be > 0'),
    ('frequency_hz,amplitude,load_kg,mean_velocity_m_s\n600,1.5,0,0.1\n',
     r'line 2: amplitude = 1.5: allowed \[0, 1\]'),
    ('frequency_hz,amplitude,load_kg,mean_velocity_m_s\n600,1,0,fast\n',
     r"line 2: mean_velocity_m_s = 'fast' is not a number"),
    ('frequency_hz,amplitude,load_kg,mean_velocity_m_s,colour\n600,1,0,0.1,red\n',
     'unknown column.*colour'),
    ('frequency_hz,amplitude,load_kg,mean_velocity_m_s,bias_pressure_pa\n600,1,0,0.1,-5\n',
     r'line 2: bias_pressure_pa = -5: allowed \[0, 2e\+07\] Pa'),
    ('frequency_hz,amplitude,load_kg,mean_velocity_m_s,amplifier\n600,1,0,0.1,lvc9\n',
     r"line 2: amplifier = 'lvc9': .*lvc9"),
])
def test_bad_measurements_are_refused(tmp_path, csv_text, match):
    path = tmp_path / 'bad.csv'
    path.write_text(csv_text)
    with pytest.raises(ValueError, match=match):
        read_measurements(str(path))


def test_a_point_past_its_input_models_measured_range_is_refused(tmp_path, capsys):
    """
    pmn_pt's G(f) holds to 1 kHz (its tests); a 2.5 kHz point would fit a diverged model.

    Before, the point's model velocity was NaN, the fit "did not improve", and a preset
    was written anyway. Now the command line refuses it, naming the point and the range,
    with exit code 2 and nothing written. The 51 mm Terfenol-D set's second-order input
    takes the same row (a low-pass extrapolates).
    """
    path = tmp_path / 'high.csv'
    path.write_text('frequency_hz,amplitude,load_kg,mean_velocity_m_s\n600,1,0,0.18\n'
                    '2500,1,0,0.05\n')
    points = read_measurements(str(path))
    with pytest.raises(ValueError, match=re.escape(
            'point 2 (2500 Hz, amplitude 1): frequency_hz = 2500 Hz: allowed range (0, 1000] '
            '(the input model G(f) was measured up to 1000 Hz: '
            'physics.input_polynomial_max_frequency)')):
        check_input_range(load_preset('pmn_pt'), points)
    check_input_range(load_preset('terfenol_51mm_hardware'), points)  # no polynomial
    out = tmp_path / 'fit.yaml'
    with pytest.raises(SystemExit) as exit_:
        calibrate_cli.main(['--preset', 'pmn_pt', '--data', str(path), '--fit',
                            'free_strain=0.8e-3:2e-3', '--out', str(out)])
    assert exit_.value.code == 2 and not out.exists()
    assert 'point 2 (2500 Hz, amplitude 1)' in capsys.readouterr().err


@pytest.mark.parametrize('text, match', [
    ('reed_damping=5:6',     r'bounds 5:6 exclude the start value 4'),
    ('reed_damping',         r'expected name=low:high'),
    ('lumps_tube=1:8',       r'not a numeric physical parameter'),
    ('reed_damping=3:2',     r'must be finite with 0 < low < high'),
    ('reed_min_opening=1e-5:2', r'leave its allowed range'),
])
def test_bad_fit_specifications_are_refused(text, match):
    with pytest.raises(ValueError, match=match):
        parse_fit(text, load_preset('pmn_pt'))


def test_cli_bad_input_exits_2(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        calibrate_cli.main(['--preset', 'pmn_pt', '--data', str(tmp_path / 'none.csv'),
                            '--fit', 'reed_damping=1:5', '--out', str(tmp_path / 'o.yaml')])
    assert info.value.code == 2
    assert 'none.csv' in capsys.readouterr().err


@pytest.mark.ros
def test_calibration_from_a_log_recovers_two_changed_parameters(tmp_path, capsys):
    """A log made with free_strain +15 % and discharge_loss -20 %: both back within 5 %."""
    pytest.importorskip('rclpy')  # the log's messages are serialized by rclpy
    true = load_preset('pmn_pt')
    changed = true.with_overrides(free_strain=1.15 * true.free_strain,
                                  discharge_loss=0.8 * true.discharge_loss)
    log = str(tmp_path / 'synthetic.mcap')
    write_runs_from_rest(log, changed, [(f, m) for f in (300.0, 700.0) for m in (0.0, 2.0)])
    out = tmp_path / 'fitted.yaml'
    code = calibrate_cli.main(['--preset', 'pmn_pt', '--log', log, '--out', str(out),
                               '--fit', 'free_strain=0.8e-3:2e-3',
                               '--fit', 'discharge_loss=5:30'])
    err = capsys.readouterr().err
    assert '4 data points from the log' in err
    assert code == 0, err
    fitted = load_preset(str(out))
    assert fitted.free_strain == pytest.approx(changed.free_strain, rel=0.05)
    assert fitted.discharge_loss == pytest.approx(changed.discharge_loss, rel=0.05)


@pytest.mark.ros
def test_calibration_refuses_a_log_without_enough_segments(tmp_path, capsys):
    pytest.importorskip('rclpy')
    params = load_preset('pmn_pt')
    few = str(tmp_path / 'few.mcap')
    write_runs_from_rest(few, params, [(500.0, 0.0)])
    assert calibrate_cli.main(['--preset', 'pmn_pt', '--log', few, '--out',
                               str(tmp_path / 'x.yaml'), '--fit', 'free_strain=1e-3:2e-3']) == 1
    err = capsys.readouterr().err
    assert '1 usable segment(s), a fit needs 2 or more' in err
    assert not (tmp_path / 'x.yaml').exists()
