"""Real-time scheduling for the threads that keep time: asked for, never required."""

import os

__all__ = ['raise_priority']


def raise_priority(priority, fifo=True):
    """
    Ask for SCHED_FIFO at ``priority`` (1-99) for the calling thread; 0 asks for nothing.

    Where SCHED_FIFO is not permitted, or ``fifo`` is false, ask for nice -10 instead.
    Return '' if what was asked was granted (or nothing was asked), else one line saying
    what runs instead. On Linux both calls act on the calling thread only.

    The node's threads take ``fifo=False``: a real-time thread that waits on a lock of a
    normal DDS thread of its own process starves it (measured: a 37 s stall).
    """
    if priority <= 0:
        return ''
    if not fifo:
        try:
            os.setpriority(os.PRIO_PROCESS, 0, -10)
            return ''
        except (PermissionError, OSError) as exc:
            return f'realtime_priority {priority}: nice -10 not permitted ({exc})'
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
        return ''
    except (PermissionError, OSError, AttributeError) as exc:
        fifo = exc
    try:
        os.setpriority(os.PRIO_PROCESS, 0, -10)
        return (f'realtime_priority {priority}: SCHED_FIFO not permitted ({fifo}); running '
                'at nice -10 instead')
    except (PermissionError, OSError) as exc:
        return (f'realtime_priority {priority}: neither SCHED_FIFO ({fifo}) nor a raised '
                f'nice level ({exc}) is permitted; running at normal priority')
