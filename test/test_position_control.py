"""
Closed loop on the virtual actuator: the example controller tracks setpoints.

pmn_pt with a 2 kg hung load; each setpoint (20, 45, 10 mm) must be reached and then held
within +-0.5 mm for 1 s of simulated time, all within 6 s of wall time from the command
(about 0.5-1 s is typical).
"""

import os
import sys

import pytest

rclpy = pytest.importorskip('rclpy')

from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402

from ros_helpers import BIN, REPO, Probe, running, stamp_s  # noqa: E402

pytestmark = [pytest.mark.ros, pytest.mark.wall_clock]
CONTROLLER = [sys.executable, os.path.join(REPO, 'examples', 'position_controller.py')]
TOLERANCE_M = 0.5e-3
HOLD_S = 1.0  # simulated seconds the position must stay within the tolerance
REACH_S = 6.0  # wall seconds allowed per setpoint


def _reached_and_held(probe, setpoint, since):
    """Return whether the last HOLD_S of samples after ``since`` all sit on the setpoint."""
    rows = [(stamp_s(m), m.position[0]) for _, m in probe.received['joint_states']
            if stamp_s(m) >= since]
    if not rows or rows[-1][0] - rows[0][0] < HOLD_S:
        return False
    window = [x for t, x in rows if t >= rows[-1][0] - HOLD_S]
    return all(abs(x - setpoint) <= TOLERANCE_M for x in window)


@pytest.mark.parametrize('config', ['actuator.yaml', 'pmn_pt_noisy.yaml'])
def test_controller_reaches_and_holds_20_45_10_mm(config, tmp_path):
    """The example controller holds its setpoints, with ideal and with realistic sensors."""
    probe = Probe('control_probe')
    probe.record('joint_states', JointState)
    try:
        # A 2 kg hung load: more than static friction, so opening the valve retracts.
        with running(os.path.join(BIN, 'actuator_node'), '--params-file',
                     os.path.join(REPO, 'config', config), '-p', 'load.mass:=2.0',
                     log_path=tmp_path / 'node.log') as node, \
                running(CONTROLLER, '-p', 'setpoint:=0.02',
                        log_path=tmp_path / 'controller.log') as controller:
            probe.wait_for(lambda: probe.received['joint_states'], 30.0, 'joint_states')
            probe.wait_for_subscribers('setpoint', Float64, timeout=30.0)
            # Each wait fails the test unless the shaft reaches and holds the setpoint in time.
            for setpoint in (0.020, 0.045, 0.010):
                probe.publish('setpoint', Float64(data=setpoint))
                since = stamp_s(probe.received['joint_states'][-1][1])
                probe.wait_for(lambda: _reached_and_held(probe, setpoint, since), REACH_S,
                               f'the shaft to reach and hold {1e3 * setpoint:g} mm')
        assert node.returncode == 0 and controller.returncode == 0
    finally:
        probe.close()
