"""Shared helpers of the test suite: short runs of the model, ROS environment."""

import math
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

from hybrid_actuator_sim.integrators import RunSpec, make_integrator
from hybrid_actuator_sim.model import Commands, initial_state, load_preset
from hybrid_actuator_sim.model.faults import LEAK_CD, LEAK_TRANSITION_PA, Faults

# ROS 2 tests talk over loopback only, on a domain of this run (ROS_NOTES.md), and each
# pytest-xdist worker on one of its own: the parallel pass starts nodes on both workers
# at once, and a probe must hear only its own test's node. Fast DDS's ports allow 0-232.
# scripts/test.sh gives the timed pass, which runs beside the parallel one, domain + 62.
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('ROS_DOMAIN_ID', str(100 + os.getpid() % 100))
_WORKER = os.environ.get('PYTEST_XDIST_WORKER', '')  # gw0, gw1, ...: worker k adds 31 k
if _WORKER[2:].isdigit():
    os.environ['ROS_DOMAIN_ID'] = str((int(os.environ['ROS_DOMAIN_ID']) + 31 * int(_WORKER[2:]))
                                      % 233)

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: What the ament linters check (explicit, so they never walk into .venv).
LINT_PATHS = [os.path.join(REPO, p) for p in ('hybrid_actuator_sim', 'test', 'benchmarks',
                                              'examples', 'launch', 'setup.py')]

ONE_LUMP = dict(lumps_port=1, lumps_tube=1, lumps_exit=1, lumps_return=1)


def sink(params, faults=Faults(), mass_kg=5.0, seconds=0.3):
    """
    Drive off, shaft mid-stroke, ``mass_kg`` hung: return (mean velocity [m/s], d).

    The real-time method, over the last two thirds of the run: the load first settles on
    the oil's compliance (a lightly damped ~75 Hz bounce of about a millimetre per second).
    """
    run = RunSpec.of(params, 'staggered')
    d = run.derived
    y0 = initial_state(d)
    y0[d.layout.x_L] = 0.03  # m
    integ = run.integrator(Commands.make(0.0, 0.0, mass_kg), y0=y0[None])
    integ.set_faults(faults)
    t, y = integ.advance(seconds, record_every=10)
    assert integ.status == 'running', integ.message
    late = t > seconds / 3
    x = y[late, 0, d.layout.x_L]
    return (x[-1] - x[0]) / (t[late][-1] - t[late][0]), d


def leak_flow(diameter, dP, rho0):
    """Return a leak's §7.1 orifice flow, C_d A sqrt(2/rho0) dP / (dP^2 + p_cr^2)^(1/4)."""
    area = math.pi * diameter ** 2 / 4
    return LEAK_CD * area * math.sqrt(2 / rho0) * dP / (dP ** 2 + LEAK_TRANSITION_PA ** 2) \
        ** 0.25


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


@pytest.fixture(scope='session')
def dask_engine():
    """
    Return a DaskEngine on a 2-worker LocalCluster, shared by every test of the session.

    One cluster per test process, not per module: each start spawns a scheduler and two
    workers that import the package, and three modules started their own.
    """
    from hybrid_actuator_sim.execution import DaskEngine, dask_available

    if not dask_available():
        pytest.skip('dask.distributed is not installed (the study extra)')
    engine = DaskEngine(workers=2)
    yield engine
    engine.close()


#: The costliest files first (CPU seconds of each, run alone, 2026-12-21: 104, 70, 52, 50,
#: 46; test_plant_process.py mostly waits, 19 s for 6 CPU s). pytest-xdist hands a file to
#: the first free worker in collection order, so a costly file collected last kept one
#: core busy while the other had nothing left. Files not named keep their order, after.
COSTLIEST_FIRST = ('test_conservation.py', 'test_study.py', 'test_realtime.py', 'test_sweep.py',
                   'test_physics.py', 'test_plant_process.py', 'test_hardware_presets.py',
                   'test_calibration.py', 'test_workspace.py', 'test_directional_valve.py',
                   'test_reference.py', 'test_execution.py', 'test_calibrated_presets.py',
                   'test_return_valve.py')


def pytest_collection_modifyitems(items):
    """Order the files by COSTLIEST_FIRST (a stable sort: a file's tests stay together)."""
    rank = {name: i for i, name in enumerate(COSTLIEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))
