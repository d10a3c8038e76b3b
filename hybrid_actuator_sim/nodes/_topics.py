"""
The QoS of actuator_node's state topics, shared by the node and the recorder.

Reliable, and transient-local with 5 s of history at 1 kHz: a subscriber whose discovery
takes a while (1-2 s with several participants here) still gets every sample from the
first tick on, if it asks for transient-local too, as the recorder does. Volatile
subscribers (controllers, plotters) match as usual.
"""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

__all__ = ['STATE_TOPICS', 'STATE_QOS']

#: The actuator's state topics (relative names), all published with STATE_QOS.
STATE_TOPICS = ('joint_states', 'valves', 'commands', 'pressure/chamber', 'pressure/manifold',
                'pressure/return', 'pressure/accumulator', 'trace')
STATE_QOS = QoSProfile(depth=5000, history=HistoryPolicy.KEEP_LAST,
                       reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL)
