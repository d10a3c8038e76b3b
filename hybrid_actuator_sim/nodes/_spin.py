"""
Run a node on the EventsExecutor (or the default one) until Ctrl-C, SIGTERM or its own end.

rclpy's own signal handlers are not installed. They shut the context down from the signal
handler, in the middle of whatever callback runs, and the EventsExecutor does not stop on
them at all. Instead SIGINT and SIGTERM only append to a list; the executor spins in
slices of :data:`SLICE_S`, and between slices the list is seen, the node finishes its work
(the recorder its file, the actuator its plant process) while the context is still up,
and only then is rclpy shut down. Further signals change nothing. A SIGINT that was
ignored when the process started (a background job of a script) stays ignored.
"""

import gc
import os
import signal
import sys

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions
from rclpy.task import Future

from ._declare import declare
from ._fastdds import use_patient_shared_memory

__all__ = ['EXECUTORS', 'StartupError', 'check_params_files', 'run_node', 'exit_process']

EXECUTORS = ('events', 'single')
SLICE_S = 0.1  # wall seconds between looks at the stop flag


class StartupError(Exception):
    """A node cannot start as configured; the message says why in one line (exit 2)."""


def check_params_files(args):
    """
    Raise StartupError naming a ``--params-file`` that is missing, a directory, or bad YAML.

    rcl refuses such a file with a traceback that names neither the problem nor, for a
    parse error, the line in words; this says both first.
    """
    import yaml

    args = list(sys.argv if args is None else args)
    for flag, path in zip(args, args[1:]):
        if flag != '--params-file':
            continue
        if os.path.isdir(path):
            raise StartupError(f'params file {path}: is a directory, not a YAML file')
        try:
            with open(path, encoding='utf-8') as fh:
                yaml.safe_load(fh)
        except OSError as exc:
            raise StartupError(f'params file {path}: {exc.strerror}') from None
        except yaml.YAMLError as exc:
            mark = getattr(exc, 'problem_mark', None)
            where = f' (line {mark.line + 1}, column {mark.column + 1})' if mark else ''
            problem = getattr(exc, 'problem', None) or str(exc).splitlines()[0]
            raise StartupError(f'params file {path}: not valid YAML{where}: {problem}') \
                from None


def _catch_signals():
    """
    Make SIGINT and SIGTERM append to the returned list; return it and the re-arm function.

    The EventsExecutor takes both signals for itself when it is made, and puts the default
    actions back when it is destroyed, so a second Ctrl-C during shutdown killed the
    process (exit -2): re-arm after each.
    """
    stop = []
    wanted = [sig for sig in (signal.SIGINT, signal.SIGTERM)
              if signal.getsignal(sig) is not signal.SIG_IGN]

    def arm():
        for sig in wanted:
            signal.signal(sig, lambda signum, frame: stop.append(signum))

    arm()
    return stop, arm


def _refuse(reason):
    """End the process before it ran: one line on stderr, exit code 2."""
    print(f'{os.path.basename(sys.argv[0])}: {reason}', file=sys.stderr)
    raise SystemExit(2)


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

    The parameter ``executor`` is declared here, for every node alike. The node may define
    ``begin()`` to start its own threads once set-up is collected and frozen (a full
    collection holds the GIL for tens of ms), ``finished`` (a ``threading.Event``) to end
    the run itself and ``close()`` to finish its work. Return
    the node. A bad params file, or a node that raises StartupError, ends the process with
    one line on stderr and exit code 2.
    """
    try:
        check_params_files(args)
    except StartupError as exc:
        _refuse(exc)
    stop, arm = _catch_signals()
    dds_left_alone = use_patient_shared_memory()
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as exc:  # rcl's RCLError: the arguments, as rcl reads them
        _refuse(str(exc).split(', at ')[0])
    node = None
    try:
        try:
            node = make_node()
        except StartupError as exc:
            _refuse(exc)
        node.get_logger().debug(f'Fast DDS: your configuration ({dds_left_alone})'
                                if dds_left_alone else
                                'Fast DDS: the patient shared-memory profile (nodes/_fastdds.py)')
        if not node.has_parameter('executor'):
            declare(node, 'executor', 'events', "rclpy executor: 'events' (the "
                    "EventsExecutor, less CPU per message) or 'single' (the default one)",
                    read_only=True, constraints=' or '.join(EXECUTORS))
        executor = make_executor(node.get_parameter('executor').value, node.context,
                                 node.get_logger())
        executor.add_node(node)
        arm()
        gc.collect()
        gc.freeze()  # what set-up made is never scanned again by a collection mid-run
        if hasattr(node, 'begin'):  # its own threads start only now, set-up frozen
            node.begin()
        finished = getattr(node, 'finished', None)
        try:
            while not stop and rclpy.ok() and not (finished and finished.is_set()):
                executor.spin_until_future_complete(Future(), timeout_sec=SLICE_S)
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        finally:
            # Stop the executor before the node finishes its work: the EventsExecutor puts
            # the default signal actions back as it goes, so re-arm after it is gone.
            executor.shutdown()
            executor.remove_node(node)
            del executor
            gc.collect()
            arm()
            if hasattr(node, 'close'):
                node.close()
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown(uninstall_handlers=False)  # they are ours, and stay until exit
        arm()
    return node


def exit_process(code):
    """
    End the process now with ``code``, once the node is done (after :func:`run_node`).

    Python's finalization puts the default signal actions back and then tears down for
    tens of milliseconds; a second Ctrl-C landing there ended a clean run with -2. All work
    is finished by now (files closed, plant stopped, rclpy shut down), so skip it.
    """
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)
