"""
Run a node until Ctrl-C or SIGTERM, treating the shutdown race as a normal exit.

rclpy shuts the context down from its signal handler; a timer callback that is publishing
at that moment then fails with an RCLError ("context is invalid"). That is the end of the
run, not an error.
"""

import rclpy
from rclpy.executors import ExternalShutdownException

__all__ = ['spin_until_shutdown']


def spin_until_shutdown(node):
    """Spin ``node``; return normally on Ctrl-C, SIGTERM or external shutdown."""
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok(context=node.context):
            raise  # a real error while the context is still up
