"""The package in a colcon workspace and after a pip install: installed executables run."""

import os
import shutil
import subprocess
import sys
import sysconfig

import pytest

rclpy = pytest.importorskip('rclpy')

from sensor_msgs.msg import JointState  # noqa: E402

from ros_helpers import BIN, REPO, Probe, running  # noqa: E402

#: Not wall_clock: these run beside the parallel pass (scripts/test.sh). The installed node
#: they start has only to publish, and each worker talks on a domain of its own (conftest).
pytestmark = pytest.mark.ros
PKG = 'hybrid_actuator_sim'
_ANYWHERE = shutil.ignore_patterns('.git', '__pycache__', '*.egg-info', '.pytest_cache', '*.mcap')
#: A run's output at the checkout's root (``logs/`` of scripts/run.sh, colcon's own folders);
#: only there: ``hybrid_actuator_sim/logs`` is a package. Ignoring it everywhere once hid a
#: workspace whose installed actuator_node could not import it.
_AT_ROOT = {'.venv', 'build', 'install', 'log', 'logs', 'plots', 'csv'}


def _left_out(folder, names):
    """Return what ``shutil.copytree`` leaves out of the workspace's copy of the checkout."""
    ignored = set(_ANYWHERE(folder, names))
    if os.path.samefile(folder, REPO):
        ignored |= _AT_ROOT & set(names)
    return ignored


def _receives_joint_states(executable, config, tmp_path, env_extra):
    """Start ``executable`` with ``config``; return whether joint_states arrive."""
    probe = Probe('workspace_probe')
    saved = dict(os.environ)
    os.environ.update(env_extra)  # the child inherits it through ros_env()
    try:
        probe.record('joint_states', JointState)
        # realtime_priority 0: this runs beside the timed pass (scripts/test.sh), where a
        # second SCHED_FIFO plant would take a core from the plant under test.
        with running(str(executable), '--params-file', str(config), '-p',
                     'realtime_priority:=0', log_path=tmp_path / 'node.log') as proc:
            probe.wait_for(lambda: len(probe.received['joint_states']) > 10, 60.0,
                           'joint_states from the installed node')
        assert proc.returncode == 0, (tmp_path / 'node.log').read_text()
        return True
    finally:
        os.environ.clear()
        os.environ.update(saved)
        probe.close()


@pytest.mark.slow
@pytest.mark.parametrize('symlink', [False, True], ids=['install', 'symlink-install'])
def test_colcon_build_installs_executables_config_and_launch(tmp_path, symlink):
    colcon = os.path.join(BIN, 'colcon')
    if not os.path.exists(colcon):
        pytest.fail('colcon is not installed: pip install colcon-common-extensions')
    ws = tmp_path / 'ws'
    shutil.copytree(REPO, ws / 'src' / PKG, ignore=_left_out)
    env = dict(os.environ, PATH=BIN + os.pathsep + os.environ['PATH'])
    cmd = [colcon, 'build'] + (['--symlink-install'] if symlink else [])
    result = subprocess.run(cmd, cwd=ws, env=env, capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr
    prefix = ws / 'install' / PKG
    for rel in (f'lib/{PKG}/actuator_node', f'lib/{PKG}/recorder_node',
                f'share/{PKG}/package.xml', f'share/{PKG}/config/actuator.yaml',
                f'share/{PKG}/config/presets/terfenol_51mm_lvc623.yaml',
                f'share/{PKG}/launch/sim.launch.py',
                f'share/ament_index/resource_index/packages/{PKG}'):
        assert (prefix / rel).exists(), rel
    site = prefix / os.path.relpath(sysconfig.get_path('purelib'), sys.prefix)
    assert _receives_joint_states(prefix / 'lib' / PKG / 'actuator_node',
                                  prefix / 'share' / PKG / 'config' / 'actuator.yaml', tmp_path,
                                  {'PYTHONPATH': str(site), 'AMENT_PREFIX_PATH': str(prefix)})


def test_pip_install_puts_executables_where_ros2_run_looks(tmp_path):
    exe = os.path.join(sys.prefix, 'lib', PKG, 'actuator_node')
    assert os.access(exe, os.X_OK), f'{exe} missing: not installed with pip?'
    assert os.access(os.path.join(sys.prefix, 'lib', PKG, 'recorder_node'), os.X_OK)
    config = os.path.join(sys.prefix, 'share', PKG, 'config', 'actuator.yaml')
    assert _receives_joint_states(exe, config, tmp_path, {})
