"""ROS 2 nodes: the only part of the package that imports rclpy."""


def run_node(make_node, args=None):
    """Run a node as ours run (see :func:`._spin.run_node`): for examples and tools."""
    from ._spin import run_node as run

    return run(make_node, args)
