"""
actuator_node with one callback that stalls its whole process (for test_plant_process.py).

``stall.kind``: 'sleep' sleeps in the callback (the executor is blocked, the GIL is free);
'gil' holds the GIL for the whole stall, as a callback busy in Python would with a long
switch interval: nothing else in the node process runs, the publisher thread included.
"""

import sys
import time

from hybrid_actuator_sim.nodes.actuator_node import ActuatorNode, main

STALL_AT_S = 2.0  # wall seconds after start-up


class StallingNode(ActuatorNode):
    """ActuatorNode plus a one-shot stalling timer."""

    def __init__(self):
        super().__init__()
        self._kind = self.declare_parameter('stall.kind', 'sleep').value
        self._seconds = self.declare_parameter('stall.seconds', 0.2).value
        self._timer = self.create_timer(STALL_AT_S, self._stall)

    def _stall(self):
        self._timer.cancel()
        start = time.monotonic()
        self.get_logger().info(f'stalling ({self._kind}) for {self._seconds} s at '
                               f'monotonic {start:.6f}')
        if self._kind == 'sleep':
            time.sleep(self._seconds)
        else:
            interval = sys.getswitchinterval()
            sys.setswitchinterval(10.0)  # no other thread gets the GIL meanwhile
            while time.monotonic() - start < self._seconds:
                pass
            sys.setswitchinterval(interval)


if __name__ == '__main__':
    sys.exit(main(node_class=StallingNode))  # with actuator_node's closing counts
