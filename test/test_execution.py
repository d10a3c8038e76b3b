"""The execution layer: in-process and Dask engines, order, failures, and the tools on it."""

import sys
import time

import pytest

from hybrid_actuator_sim.analysis.calibration import FitParameter, MeasuredPoint, calibrate
from hybrid_actuator_sim.cli import sweep as sweep_cli
from hybrid_actuator_sim.execution import (DASK_HINT, SCHEDULER_ENV, CaseFailed, DaskEngine,
                                           InProcessEngine, make_engine)
from hybrid_actuator_sim.model import load_preset

from conftest import ONE_LUMP


class Sleep:
    """A task that sleeps, then returns its tag; tag 'boom' raises."""

    def __init__(self, seconds, tag):
        self.seconds, self.tag = seconds, tag

    def describe(self):
        return f'sleep {self.seconds} s, tag {self.tag}'


def nap(task):
    time.sleep(task.seconds)
    if task.tag == 'boom':
        raise ZeroDivisionError('the model divided by zero')
    return task.tag


def test_dask_returns_results_in_submission_order(dask_engine):
    """
    The first task takes longest, so it finishes after others; map still returns them in order.

    It sleeps 1 s and the rest 20 ms, on two workers: a short task on the other worker is
    done long before it. (Sleeps 50 ms apart came out in submission order once, on a host
    whose hypervisor took half its CPU time.)
    """
    tasks = [Sleep(1.0, 0)] + [Sleep(0.02, i) for i in range(1, 6)]
    finished = [i for i, _ in dask_engine.as_completed(nap, tasks)]
    assert sorted(finished) == list(range(6))
    assert finished != list(range(6))  # completion order is not submission order
    assert dask_engine.map(nap, tasks) == list(range(6))


@pytest.mark.parametrize('where', ['in_process', 'dask'])
def test_a_failing_task_names_its_case_and_cause(where, request):
    engine = InProcessEngine() if where == 'in_process' else request.getfixturevalue(
        'dask_engine')
    tasks = [Sleep(0.0, 'a'), Sleep(0.01, 'boom'), Sleep(0.0, 'c')]
    with pytest.raises(CaseFailed) as info:
        engine.map(nap, tasks)
    assert info.value.index == 1
    assert 'task 1 (sleep 0.01 s, tag boom) failed: ZeroDivisionError: the model divided ' \
           'by zero (at test_execution.py' in str(info.value)


def test_sweep_on_an_existing_scheduler_named_by_the_environment(
        dask_engine, monkeypatch, capsys):
    """DASK_SCHEDULER_ADDRESS sends the CLI to that cluster; the rows equal in-process ones."""
    monkeypatch.setenv(SCHEDULER_ENV, dask_engine.cluster.scheduler_address)
    argv = ['--preset', 'pmn_pt', '--frequencies', '500,1000', '--loads', '0,1',
            '--cycles', '2', '--step', '2e-6', '--set', 'lumps_tube=1']
    assert sweep_cli.main(argv) == 0
    remote = capsys.readouterr()
    assert 'Dask: 2 worker(s), dashboard http' in remote.err
    monkeypatch.delenv(SCHEDULER_ENV)
    assert sweep_cli.main(argv) == 0
    local = capsys.readouterr()
    assert 'Dask' not in local.err
    table = [line.split()[:7] for line in remote.out.splitlines()[1:]]  # without wall time
    assert table == [line.split()[:7] for line in local.out.splitlines()[1:]]
    assert len(table) == 4


def test_calibration_on_dask_equals_in_process(dask_engine):
    params = load_preset('pmn_pt', **ONE_LUMP)
    points = [MeasuredPoint(500.0, 1.0, 0.15), MeasuredPoint(800.0, 1.0, 0.12, load_kg=1.0)]
    fit = [FitParameter('reed_damping', 1.0, 8.0)]
    kw = dict(cycles=6, max_evaluations=3, global_samples=2, seed=3)
    here = calibrate(params, points, fit, **kw)
    there = calibrate(params, points, fit, engine=dask_engine, **kw)
    assert there.fitted == here.fitted
    assert there.simulated == here.simulated
    assert there.evaluations == here.evaluations >= 2 + 1  # the global starts, then local


def test_without_dask_the_tools_run_here_and_say_how_to_go_parallel(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, 'distributed', None)  # import distributed fails
    monkeypatch.delenv(SCHEDULER_ENV, raising=False)
    engine = make_engine()
    assert isinstance(engine, InProcessEngine) and engine.note == DASK_HINT
    assert "pip install 'hybrid_actuator_sim[study]'" in DASK_HINT
    with pytest.raises(RuntimeError, match=r'Dask is not installed: for parallel runs'):
        make_engine(workers=2)
    with pytest.raises(SystemExit) as info:
        sweep_cli.main(['--frequencies', '500', '--cycles', '1', '--workers', '2'])
    assert info.value.code == 2
    assert 'Dask is not installed' in capsys.readouterr().err


def test_engine_options_are_checked():
    with pytest.raises(ValueError, match='give one, not both'):
        make_engine(workers=2, scheduler='tcp://127.0.0.1:1')
    with pytest.raises(ValueError, match='workers = 0: must be an integer >= 1'):
        DaskEngine(workers=0)
    with pytest.raises(SystemExit):
        sweep_cli.main(['--workers', '0'])
