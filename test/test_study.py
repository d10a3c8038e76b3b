"""Monte Carlo studies: sampling, the study file's checks, Dask, worker death, resume."""

import csv
import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from hybrid_actuator_sim.cli import study as study_cli
from hybrid_actuator_sim.execution import DaskEngine
from hybrid_actuator_sim.study import load_study, read_table, run_study

from conftest import REPO

#: A cheap study: one short case per sample (3 cycles at 1 kHz from rest, staggered). 100
#: samples: what these tests check is bookkeeping (each sample once, in order, resumed,
#: rerun after a worker's death), and the module ran its 200 four times over.
CHEAP = """\
preset: pmn_pt
set: {lumps_port: 1, lumps_tube: 3, lumps_exit: 1, lumps_return: 2}
lumps: preset
samples: 100
seed: 7
cycles: 3
frequencies_hz: [1000]
loads_kg: [0]
metrics: [mean_velocity, peak_chamber_pressure]
parameters:
  bulk_modulus: {distribution: normal, mean: 3.4475e+8, stddev: 3.4e+7, low: 2.0e+8}
  reed_thickness: {distribution: lognormal, median: 1.27e-4, sigma: 0.04}
  dynamic_friction: {distribution: uniform, low: 3.0, high: 6.0}
  amplitude: {distribution: normal, mean: 0.98, stddev: 0.02, high: 1.0}
"""


def _study(tmp_path, text=CHEAP, samples=None):
    path = tmp_path / 'study.yaml'
    path.write_text(text)
    return load_study(str(path), samples=samples)


def _same(a, b):
    """Rows equal value for value (NaN equal to NaN)."""
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert x.keys() == y.keys()
        for k in x:
            assert x[k] == y[k] or (isinstance(x[k], float) and math.isnan(x[k])
                                    and math.isnan(y[k])), (k, x, y)


@pytest.fixture(scope='module')
def in_process(tmp_path_factory):
    """Run the cheap study's 100 samples in this process."""
    tmp = tmp_path_factory.mktemp('study')
    study = _study(tmp)
    return study, run_study(study, str(tmp / 'out'))


def test_draws_follow_their_distributions(tmp_path):
    """
    Truncated draws have the moments their definitions give.

    normal(345 MPa, 34 MPa) cut at 200 MPa (4.3 sigma) keeps its mean and stddev (the cut
    removes 1e-5 of the mass); uniform(3, 6) has mean 4.5 and stddev 3/sqrt(12); a
    lognormal with median m and sigma s has ln x of mean ln m and stddev s; the amplitude,
    normal(0.98, 0.02) cut at 1, never exceeds 1. With n = 4000, the standard error of a
    mean is stddev/63: bounds of 4 standard errors.
    """
    study = _study(tmp_path)
    draws = [study.draw(i) for i in range(4000)]
    col = {k: np.array([d[k] for d in draws]) for k in study.parameters}
    se = 4 / math.sqrt(4000)
    assert abs(col['bulk_modulus'].mean() - 3.4475e8) < se * 3.4e7
    assert col['bulk_modulus'].std() == pytest.approx(3.4e7, rel=0.05)
    assert abs(col['dynamic_friction'].mean() - 4.5) < se * 3 / math.sqrt(12)
    assert col['dynamic_friction'].min() >= 3.0 and col['dynamic_friction'].max() <= 6.0
    log_t = np.log(col['reed_thickness'])
    assert abs(log_t.mean() - math.log(1.27e-4)) < se * 0.04
    assert log_t.std() == pytest.approx(0.04, rel=0.05)
    assert col['amplitude'].max() <= 1.0
    # A sample is its own: the same with another sample count, different from its neighbour.
    assert _study(tmp_path, samples=5).draw(3) == study.draw(3) != study.draw(4)


def test_dask_study_equals_in_process_sample_for_sample(in_process, dask_engine, tmp_path):
    study, here = in_process
    there = run_study(study, str(tmp_path / 'dask'), engine=dask_engine)
    assert here.ran == there.ran == 100
    assert len(here.rows) == 100
    assert all(r['status'] == 'ok' for r in here.rows)
    _same(here.rows, there.rows)
    _same(here.summary, there.summary)
    with open(os.path.join(tmp_path, 'dask', 'samples.csv')) as fh:
        assert fh.read() == open(here.table_path).read()


def test_a_killed_worker_loses_and_duplicates_nothing(in_process, tmp_path):
    """SIGKILL one of two workers after 20 samples; Dask reruns its tasks elsewhere."""
    study, here = in_process
    killed = []
    with DaskEngine(workers=2) as engine:
        pids = engine.worker_pids()

        def kill_one(done, total):
            if done >= 20 and not killed:
                pid = sorted(pids.values())[0]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)

        there = run_study(study, str(tmp_path / 'killed'), engine=engine, progress=kill_one)
        assert killed and killed[0] not in engine.worker_pids().values()  # it did die
    with open(there.table_path, newline='') as fh:
        next(fh)
        samples = [int(r['sample']) for r in csv.DictReader(fh)]
    assert sorted(samples) == list(range(100))  # each once
    _same(here.rows, there.rows)


def test_an_interrupted_study_resumes_without_rerunning(in_process, tmp_path):
    study, here = in_process
    out = str(tmp_path / 'resume')

    def interrupt(done, total):
        if done >= 30:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_study(study, out, progress=interrupt)
    kept = read_table(os.path.join(out, 'samples.csv'), study)
    assert len(kept) == 30
    # A kill can also cut the last line: the cut sample is dropped and run again.
    path = os.path.join(out, 'samples.csv')
    with open(path, 'rb+') as fh:
        fh.truncate(os.path.getsize(path) - 20)
    assert len(read_table(path, study)) == 29
    again = run_study(study, out)
    assert (again.resumed, again.ran) == (29, 71)
    _same(here.rows, again.rows)


def test_ctrl_c_on_the_cli_keeps_the_samples_and_the_same_command_resumes(tmp_path):
    """A real SIGINT to hybrid-actuator-study on Dask: exit 130, then resume to the end."""
    text = CHEAP.replace('samples: 100', 'samples: 60').replace('cycles: 3', 'cycles: 20')
    (tmp_path / 'study.yaml').write_text(text)
    out = tmp_path / 'out'
    argv = [sys.executable, '-m', 'hybrid_actuator_sim.cli.study', str(tmp_path / 'study.yaml'),
            '--out', str(out), '--workers', '2', '--no-plots']
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and proc.poll() is None:
            if (out / 'samples.csv').exists() and \
                    len((out / 'samples.csv').read_text().splitlines()) >= 2 + 3:
                break
            time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    assert 'interrupted: the samples done so far are kept in' in err
    study = load_study(str(tmp_path / 'study.yaml'))
    kept = len(read_table(str(out / 'samples.csv'), study))
    assert 3 <= kept < 60
    again = run_study(study, str(out))
    assert (again.resumed, again.ran) == (kept, 60 - kept)
    _same(again.rows, run_study(study, str(tmp_path / 'fresh')).rows)


def test_a_table_of_another_study_is_refused(in_process, tmp_path):
    study, here = in_process
    other = _study(tmp_path, CHEAP.replace('seed: 7', 'seed: 8'), samples=2)
    with pytest.raises(ValueError, match='holds another study'):
        run_study(other, os.path.dirname(here.table_path))


@pytest.mark.parametrize('old, new, match', [
    ('  dynamic_friction: {', '  friction: {',
     r"study.yaml line 13: parameters.friction: unknown parameter; allowed: .*amplitude"),
    ('stddev: 3.4e+7', 'stddev: -3.4e+7',
     r'study.yaml line 11: parameters.bulk_modulus.stddev: -3.4e\+07: must be >= 0'),
    ('low: 3.0, high: 6.0', 'low: 6.0, high: 3.0',
     r'study.yaml line 13: parameters.dynamic_friction.high: bounds reversed or empty: '
     r'low 6 >= high 3'),
    ('distribution: lognormal', 'distribution: weibull',
     r"line 12: parameters.reed_thickness.distribution: 'weibull': allowed normal, uniform"),
    ('high: 1.0}', 'high: 1.5}',
     r'line 14: parameters.amplitude.high: 1.5 leaves the allowed range of amplitude'),
    ('samples: 100', 'samples: 0', r'line 4: samples: 0: allowed range \[1, inf\]'),
    ('loads_kg: [0]', 'loads_kg: [0, -2]', r'line 8: loads_kg.1: -2.0: allowed range'),
    ('metrics: [mean_velocity, peak_chamber_pressure]', 'metrics: [blocked_force]',
     r'line 9: metrics.0: blocked_force needs two or more distinct loads_kg'),
    ('cycles: 3', 'cycels: 3', r"line 6: cycels: unknown setting; allowed: amplitude"),
    ('low: 2.0e+8}', 'low: 9.0e+8}', r'line 11: parameters.bulk_modulus: the bounds'),
    ('frequencies_hz: [1000]', 'frequencies_hz: [1000, 2500]',
     r'line 7: frequencies_hz.1: 2500.0: allowed range \(0, 1000\] \(the input model G\(f\) '
     r'was measured up to 1000 Hz: physics.input_polynomial_max_frequency'),
])
def test_a_bad_study_file_names_the_wrong_line(tmp_path, old, new, match):
    assert old in CHEAP
    with pytest.raises(ValueError, match=match):
        _study(tmp_path, CHEAP.replace(old, new))


def test_cli_runs_the_example_study_and_prints_percentiles(tmp_path, capsys):
    """The shipped study, 6 samples: the 5/50/95th percentile velocity at 600 Hz, plots."""
    out = str(tmp_path / 'tol')
    argv = [os.path.join(REPO, 'config', 'studies', 'pmn_pt_tolerance.yaml'),
            '--samples', '6', '--out', out]
    assert study_cli.main(argv) == 0
    text = capsys.readouterr().out
    line = next(s for s in text.splitlines() if s.startswith('mean_velocity')
                and '600 Hz, 0 kg' in s)
    p5, p50, p95 = (float(v) for v in line.split()[6:9])
    assert 100 < p5 <= p50 <= p95 < 250  # mm/s: pmn_pt runs 180 mm/s at 600 Hz (README)
    for name in ('samples.csv', 'summary.csv', 'histograms.png', 'tornado.png'):
        assert os.path.getsize(os.path.join(out, name)) > 0
    assert study_cli.main(argv) == 0  # again: everything resumed, nothing run
    assert '6 samples (6 from' in capsys.readouterr().out


def test_cli_bad_study_exits_2(tmp_path, capsys):
    path = tmp_path / 'bad.yaml'
    path.write_text(CHEAP.replace('stddev: 3.4e+7', 'stddev: -1'))
    with pytest.raises(SystemExit) as info:
        study_cli.main([str(path), '--out', str(tmp_path / 'o')])
    assert info.value.code == 2
    assert 'line 11: parameters.bulk_modulus.stddev: -1: must be >= 0' in \
        capsys.readouterr().err
