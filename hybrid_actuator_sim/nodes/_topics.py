"""
The QoS of actuator_node's output topics, chosen per topic, shared by node and recorder.

- **State topics** (joint_states, valves, pressure/*, trace): reliable and volatile, with
  5000 samples (5 s at 1 kHz) of send history for a reader that lags: a recorder stopped
  for 1.5 s catches up on every sample (with 1000 it lost about 470), unless Fast DDS's
  shared-memory stream stalls for good, which a stop can make it do at random (README,
  "Known gaps"). A subscriber gets
  current samples from its match on: ``ros2 topic echo`` (which copies the publisher's
  QoS), PlotJuggler and a controller see now, not seconds ago, and nothing old floods in.
  A recorder gets every sample from its match on (1-2 s after the node starts, here).
- **commands**: reliable and transient-local, the last 100 changes. It is the complete
  record of what the device ran, on change and stamped with the tick that applied each, so
  a recorder started with the node holds every command from the first tick although it
  matched later. A late subscriber gets at most 100 old ones (``echo --once`` prints the
  oldest of them; ``--qos-durability volatile`` waits for the next).
"""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

__all__ = ['STATE_TOPICS', 'STATE_QOS', 'COMMANDS_QOS']

#: The actuator's state topics (relative names), all published with STATE_QOS.
STATE_TOPICS = ('joint_states', 'valves', 'pressure/chamber', 'pressure/manifold',
                'pressure/return', 'pressure/accumulator', 'trace')
STATE_QOS = QoSProfile(depth=5000, history=HistoryPolicy.KEEP_LAST,
                       reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE)
COMMANDS_QOS = QoSProfile(depth=100, history=HistoryPolicy.KEEP_LAST,
                          reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)
