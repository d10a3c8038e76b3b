"""
The QoS of actuator_node's output topics, per topic, and the type of each of its topics.

Shared by the node, its own log and the recorder.

- **State topics** (joint_states, valves, pressure/*, trace): reliable and volatile, with
  1000 samples (1 s at 1 kHz) of send history for a reader that lags. A reader that lags
  further loses the oldest; a recorder counts them from the stamps (:mod:`._losses`).
  Not more: while a reliable reader does not acknowledge, Fast DDS's writer keeps a
  per-reader record of every unacknowledged sample in a vector, and every publish shifts
  or grows it (seen in py-spy: ``ReaderProxy::add_change``, ``change_has_been_removed``),
  so a publish costs in proportion to the history. A recorder stopped for 3 s took the
  node to a median 13.9 CPU seconds in a 17 s run with 5000 (6.1-14.5), against 5.9
  (5.6-6.9) with 1000, and its stream stalled in 3 of 6 trials, against none (both with
  the patient profile; ``benchmarks/recorder_stall_results.txt``, 2026-12-21). A
  controller paused in a debugger, or a stuck ``ros2 topic echo``, would do the same.
  A subscriber gets current samples from its match on: ``ros2 topic echo`` (which copies
  the publisher's QoS), PlotJuggler and a controller see now, not seconds ago, and
  nothing old floods in. A recorder gets every sample from its match on (1-2 s after the
  node starts, here).
- **commands**: reliable and transient-local, the last 100 changes. It is the complete
  record of what the device ran, on change and stamped with the tick that applied each, so
  a recorder started with the node holds every command from the first tick although it
  matched later. A late subscriber gets at most 100 old ones (``echo --once`` prints the
  oldest of them; ``--qos-durability volatile`` waits for the next).
- **faults**: the same QoS. Every fault.* parameter in effect (physical and sensor), on
  change and stamped with the tick it took effect at: the fault timeline a replay runs
  (``/parameter_events`` times a change only to within the ROS side's lag).
"""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

__all__ = ['ACTUATOR_TOPICS', 'STATE_TOPICS', 'STATE_QOS', 'COMMANDS_QOS', 'LATCHED_TOPICS']

#: Every topic of actuator_node, inputs included, with its type.
ACTUATOR_TOPICS = {
    'joint_states': 'sensor_msgs/msg/JointState',
    'valves': 'sensor_msgs/msg/JointState',
    'commands': 'sensor_msgs/msg/JointState',
    'faults': 'diagnostic_msgs/msg/DiagnosticArray',
    'pressure/chamber': 'sensor_msgs/msg/FluidPressure',
    'pressure/manifold': 'sensor_msgs/msg/FluidPressure',
    'pressure/return': 'sensor_msgs/msg/FluidPressure',
    'pressure/accumulator': 'sensor_msgs/msg/FluidPressure',
    'trace': 'std_msgs/msg/Float64MultiArray',
    'drive/frequency': 'std_msgs/msg/Float64',
    'drive/amplitude': 'std_msgs/msg/Float64',
    'load/force': 'std_msgs/msg/Float64',
    'valve/return': 'std_msgs/msg/Float64',
    'valve/direction': 'std_msgs/msg/Int8',
    '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
    '/clock': 'rosgraph_msgs/msg/Clock',
    '/parameter_events': 'rcl_interfaces/msg/ParameterEvent',  # faults, changes in the run
}

#: The actuator's state topics (relative names), all published with STATE_QOS.
STATE_TOPICS = ('joint_states', 'valves', 'pressure/chamber', 'pressure/manifold',
                'pressure/return', 'pressure/accumulator', 'trace')
STATE_QOS = QoSProfile(depth=1000, history=HistoryPolicy.KEEP_LAST,
                       reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE)
COMMANDS_QOS = QoSProfile(depth=100, history=HistoryPolicy.KEEP_LAST,
                          reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: The topics published with COMMANDS_QOS: the record of what the device ran.
LATCHED_TOPICS = ('commands', 'faults')
