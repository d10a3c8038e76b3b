"""
The ``actuator_node`` executable: start the plant process, then import and run the node.

The plant's imports (numpy, the model) then run beside the node's (rclpy), not after
them: the node's start is about 0.3 s shorter (plant/launch.py).
"""


def main(args=None):
    """Start a spare plant process, then run :func:`.actuator_node.main`."""
    from ..plant.launch import start_spare

    start_spare()
    from .actuator_node import main as node_main

    node_main(args)
