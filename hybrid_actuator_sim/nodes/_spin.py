"""
Run a node on the EventsExecutor (or the default one) until Ctrl-C, SIGTERM or its own end.

rclpy's own signal handlers are not installed. They shut the context down from the signal
handler, in the middle of whatever callback runs, and the EventsExecutor does not stop on
them at all. Instead SIGINT and SIGTERM only set a flag; the executor spins in slices of
:data:`SLICE_S`, and between slices the flag is seen, the node finishes its work (the
recorder its file, the actuator its plant process) while the context is still up, and
only then is rclpy shut down. A SIGINT that was ignored when the process started (a
background job of a script) stays ignored.
"""

import signal

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions
from rclpy.task import Future

__all__ = ['EXECUTORS', 'run_node']

EXECUTORS = ('events', 'single')
SLICE_S = 0.1  # wall seconds between looks at the stop flag


def make_executor(kind, context, logger):
    """Return the executor ``kind`` ('events' or 'single'); 'events' falls back with a warning."""
    if kind == 'events':
        try:
            from rclpy.experimental import EventsExecutor
            return EventsExecutor(context=context)
        except (ImportError, AttributeError) as exc:
            logger.warning(f'executor events: not in this rclpy ({exc}); using single')
    elif kind != 'single':
        logger.error(f"executor = {kind!r}: allowed 'events' or 'single'; using single")
    return SingleThreadedExecutor(context=context)


def run_node(make_node, args=None):
    """
    Build a node with ``make_node()`` and spin it until a signal or ``node.finished``.

    The node declares the parameter ``executor``; it may define ``finished`` (a
    ``threading.Event``) to end the run itself and ``close()`` to finish its work. Return
    the node (or None if building it failed on a signal).
    """
    stop = []
    handlers = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        if signal.getsignal(sig) is not signal.SIG_IGN:
            handlers[sig] = signal.signal(sig, lambda signum, frame: stop.append(signum))
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = None
    try:
        node = make_node()
        executor = make_executor(node.get_parameter('executor').value, node.context,
                                 node.get_logger())
        executor.add_node(node)
        finished = getattr(node, 'finished', None)
        try:
            while not stop and rclpy.ok() and not (finished and finished.is_set()):
                executor.spin_until_future_complete(Future(), timeout_sec=SLICE_S)
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        finally:
            if hasattr(node, 'close'):
                node.close()
            executor.shutdown()
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
        for sig, handler in handlers.items():
            signal.signal(sig, handler)
    return node
