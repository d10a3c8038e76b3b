"""
Run a node until Ctrl-C or SIGTERM, treating the shutdown race as a normal exit.

rclpy shuts the context down from its signal handler; a timer callback that is publishing
at that moment then fails with an RCLError ("context is invalid"). That is the end of the
run, not an error.

rclpy's SIGINT handler then calls the Python handler it found at ``rclpy.init``, which by
default raises KeyboardInterrupt at whatever bytecode runs: between a publish and its
count, or inside a write. :func:`quiet_interrupts`, called before ``rclpy.init``, makes
that handler raise nothing, so the run ends through the shutdown alone.
"""

import signal

import rclpy
from rclpy.executors import ExternalShutdownException

__all__ = ['quiet_interrupts', 'spin_until_shutdown']


def quiet_interrupts():
    """
    Make SIGINT only shut rclpy down (call before ``rclpy.init``; see module text).

    Only Python's default handler is replaced: an ignored SIGINT (a background job of a
    script, stopped by SIGTERM) stays as it was.
    """
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        signal.signal(signal.SIGINT, lambda signum, frame: None)


def spin_until_shutdown(node):
    """Spin ``node``; return normally on Ctrl-C, SIGTERM or external shutdown."""
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok(context=node.context):
            raise  # a real error while the context is still up
