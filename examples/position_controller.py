"""
An example position controller for the simulated actuator (not part of the simulator).

Tracks a position setpoint [m] on ``setpoint`` using the shaft position from
``joint_states``:
- short of the setpoint, it pumps: drive amplitude from a PI law on the error, with
  anti-windup (the integral freezes while the amplitude saturates) and the return valve shut;
- past it, it stops pumping and opens the return valve in proportion to the error, so the
  load pushes the shaft back (the prototypes only pump forward: retraction needs a load);
  or, with ``use_direction`` on a preset that has a directional valve (MODEL.md §7.2,
  e.g. pmn_pt_bidirectional), it switches ``valve/direction`` to -1 and pumps back with the
  same PI law - no load needed. Powered retraction is fast (about 115 mm/s at 500 Hz)
  and each reversal costs the 5 ms spool switch-over, so loop latency matters: through
  ROS on a busy 2-core machine (20-50 ms) the 10 mm setpoint limit-cycles by several
  mm at 500 Hz; ``-p frequency:=250.0`` halves the speed and holds 20 and 45 mm within
  0.2 mm. (On the simulator directly, 5 ms latency, it holds every setpoint.);
- within the dead band, drive off and valve shut: the trapped oil holds the shaft.

The defaults are tuned on the pmn_pt preset with a 2 kg hung load (20 -> 45 -> 10 mm, each
held within 0.3 mm after 0.5-1 s). The valve gain is the delicate one: the valve lags
5 ms and the loop runs at 200 Hz, so a fast retraction overshoots the dead band.

Run it beside actuator_node (give the node a load that exceeds static friction, e.g.
``-p load.mass:=2.0``, or run the node with ``config/pmn_pt_bidirectional.yaml`` and the
controller with ``-p use_direction:=true``)::

    python examples/position_controller.py --ros-args -p setpoint:=0.02
    ros2 topic pub --once setpoint std_msgs/msg/Float64 "{data: 0.045}"
    python examples/position_controller.py --ros-args -p "sequence:=[0.02, 0.045, 0.01]"
"""

import sys

from rclpy.node import Node
from rcl_interfaces.msg import ParameterDescriptor
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Int8

from hybrid_actuator_sim.nodes import run_node


class PositionController(Node):
    """PI pumping, proportional return valve (or powered retraction), dead band."""

    def __init__(self):
        super().__init__('position_controller')

        def param(name, value, text):
            return self.declare_parameter(name, value,
                                          ParameterDescriptor(description=text)).value

        self.setpoint = param('setpoint', 0.0, 'initial position setpoint [m] from the '
                              'retracted stop')
        self.kp = param('kp', 300.0, 'proportional gain, amplitude per metre of error [1/m]')
        self.ki = param('ki', 2000.0, 'integral gain [1/(m s)]')
        self.kv = param('kv', 120.0, 'return-valve opening per metre of overshoot [1/m]')
        self.deadband = param('deadband', 3.0e-4, 'hold within this error [m]')
        self.max_amplitude = param('max_amplitude', 1.0, 'drive amplitude limit [0..1]')
        self.frequency = param('frequency', 500.0, 'pumping frequency while extending [Hz]')
        rate = param('rate', 200.0, 'control rate [Hz]')
        self.sequence = list(param('sequence', [0.0], 'setpoints [m] to step through by '
                                   'themselves (demo); [0.0]: none, follow the topic'))
        self.dwell = param('dwell', 2.0, 'seconds per setpoint of the sequence')
        self.use_direction = param('use_direction', False, 'retract by pumping through the '
                                   'directional valve instead of opening the return valve')
        self.position = None
        self.integral = 0.0
        self.direction = 1  # +1 extend, -1 retract (directional valve)
        self.sent_direction = None
        self.amplitude_pub = self.create_publisher(Float64, 'drive/amplitude', 10)
        self.frequency_pub = self.create_publisher(Float64, 'drive/frequency', 10)
        self.valve_pub = self.create_publisher(Float64, 'valve/return', 10)
        self.direction_pub = self.create_publisher(Int8, 'valve/direction', 10) \
            if self.use_direction else None
        # Depth 1: only the newest sample matters, and a queue of old ones is pure lag.
        self.create_subscription(JointState, 'joint_states', self.on_joint_states, 1)
        self.create_subscription(Float64, 'setpoint', self.on_setpoint, 10)
        self.setpoint_pub = self.create_publisher(Float64, 'setpoint', 10)
        self.next_change = None
        self.period = 1.0 / rate
        self.create_timer(self.period, self.on_timer)

    def on_joint_states(self, msg):
        self.position = msg.position[msg.name.index('output_shaft')]

    def on_setpoint(self, msg):
        self.setpoint = msg.data
        self.integral = 0.0  # a new move starts from a clean integrator

    def on_timer(self):
        if self.position is None:
            return
        self.step_sequence()
        amplitude, valve = self.control(self.setpoint - self.position)
        self.frequency_pub.publish(Float64(data=self.frequency if amplitude > 0 else 0.0))
        self.amplitude_pub.publish(Float64(data=amplitude))
        self.valve_pub.publish(Float64(data=valve))
        if self.direction_pub is not None and self.direction != self.sent_direction:
            self.direction_pub.publish(Int8(data=self.direction))  # a switch, on change only
            self.sent_direction = self.direction

    def step_sequence(self):
        """Publish the next setpoint of ``sequence`` every ``dwell`` seconds (demo mode)."""
        if self.sequence == [0.0]:
            return
        now = self.get_clock().now().nanoseconds * 1e-9
        if self.next_change is None or (now >= self.next_change and len(self.sequence) > 1):
            if self.next_change is not None:
                self.sequence.pop(0)
            self.next_change = now + self.dwell
            self.setpoint_pub.publish(Float64(data=self.sequence[0]))  # recorded with the run

    def control(self, error):
        """Return (drive amplitude, return-valve opening) for a position error [m]."""
        if abs(error) <= self.deadband:
            return 0.0, 0.0
        if error < 0.0 and not self.use_direction:
            self.integral = 0.0
            return 0.0, min(1.0, self.kv * -error)
        direction = 1 if error > 0.0 else -1
        if direction != self.direction:
            self.direction = direction  # the spool switches; start the integral afresh
            self.integral = 0.0
        error = abs(error)
        unclipped = self.kp * error + self.ki * self.integral
        amplitude = min(self.max_amplitude, unclipped)
        if unclipped < self.max_amplitude:  # anti-windup: integrate only when unsaturated
            self.integral += error * self.period
        return max(0.0, amplitude), 0.0


def main(args=None):
    """Run the controller until Ctrl-C or SIGTERM (on the EventsExecutor by default)."""
    run_node(PositionController, args)
    return 0


if __name__ == '__main__':
    sys.exit(main())
