"""Shared helpers of the test suite: short runs of the model, ROS environment."""

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

from hybrid_actuator_sim.integrators import make_integrator
from hybrid_actuator_sim.model import Commands, load_preset

# ROS 2 tests talk over loopback only, on a domain of this run (ROS_NOTES.md).
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('ROS_DOMAIN_ID', str(100 + os.getpid() % 100))

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: What the ament linters check (explicit, so they never walk into .venv).
LINT_PATHS = [os.path.join(REPO, p) for p in ('hybrid_actuator_sim', 'test', 'benchmarks',
                                              'examples', 'launch', 'setup.py')]

ONE_LUMP = dict(lumps_port=1, lumps_tube=1, lumps_exit=1, lumps_return=1)


def simulate(params, method, duration_s, step_s, frequency_hz=600.0, amplitude=1.0,
             load_mass_kg=0.0, external_force_n=0.0):
    """Run one case from rest; return (derived, t [s] from 0, y of shape (n, n_states))."""
    integ = make_integrator(params, method, Commands.make(frequency_hz, amplitude, load_mass_kg,
                                                          external_force_n), step_s,
                            lumps='preset')
    d = integ.d
    y0 = integ.y[0].copy()
    t, y = integ.advance(duration_s, record_every=1)
    assert integ.status == 'running', integ.message
    return d, np.r_[0.0, t], np.vstack([y0, y[:, 0, :]])


def map_in_processes(fn, *iterables):
    """
    Return ``list(map(fn, *iterables))``, computed two at a time in worker processes.

    For the suite's long pure-physics runs: the machine has two cores, and while one test
    runs no node does. Under pytest-xdist (scripts/test.sh) the other core already runs
    other tests, so the map stays in this process. Spawned, not forked, as the test process
    may hold rclpy's threads; ``fn`` and its arguments must pickle.
    """
    if os.environ.get('PYTEST_XDIST_WORKER'):
        return list(map(fn, *iterables))
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context('spawn')) as pool:
        return list(pool.map(fn, *iterables))


@pytest.fixture
def pmn():
    """Return the PMN reference parameter set."""
    return load_preset('pmn_pt')


@pytest.fixture(scope='module')
def dask_engine():
    """Return a DaskEngine on a 2-worker LocalCluster, shared by a module's tests."""
    from hybrid_actuator_sim.execution import DaskEngine, dask_available

    if not dask_available():
        pytest.skip('dask.distributed is not installed (the study extra)')
    engine = DaskEngine(workers=2)
    yield engine
    engine.close()
