"""Real-time scheduling for the threads that keep time: asked for, never required."""

import os
import struct

__all__ = ['raise_priority', 'raise_process_priority', 'hold_cpus_awake']

#: Linux's PM QoS device: while a process holds it open with a value written, no CPU enters
#: an idle state whose exit latency exceeds that many microseconds.
CPU_LATENCY_DEVICE = '/dev/cpu_dma_latency'


def hold_cpus_awake(path=CPU_LATENCY_DEVICE):
    """
    Keep every CPU out of deep idle while the returned file descriptor stays open.

    A plant that sleeps a third of each tick pays for it in the next: its core idled (on a
    virtual machine the vCPU halted and its caches went cold), and the tick computed 10-30 %
    slower than back to back (measured here, terfenol_51mm_hardware at 5 us). With an exit
    latency of 0 requested, idle CPUs poll instead of halting, as cyclictest asks for. It
    costs power (host CPU time on a VM), not CPU time of any process here. Return
    ``(fd, '')``, or ``(None, why not)``; closing the descriptor (or exiting) ends it.
    """
    try:
        fd = os.open(path, os.O_WRONLY)
    except OSError as exc:
        return None, f'{path}: not permitted ({exc.strerror or exc}); CPUs may idle deeply'
    try:
        os.write(fd, struct.pack('i', 0))
    except OSError as exc:
        os.close(fd)
        return None, f'{path}: refused ({exc.strerror or exc}); CPUs may idle deeply'
    return fd, ''


def raise_process_priority(priority):
    """
    Ask for SCHED_FIFO at ``priority`` for every thread this process has now.

    The node's threads must all share one priority: a real-time Python thread that waits
    on a lock of a normal DDS thread of its own process starves that thread (measured: a
    37 s stall with the plant overrunning), and a normal GIL holder stalls the real-time
    publisher. Return '' if granted for all, else why not (the threads stay as they were).
    """
    if priority <= 0:
        return ''
    try:
        for tid in os.listdir('/proc/self/task'):
            os.sched_setscheduler(int(tid), os.SCHED_FIFO, os.sched_param(priority))
        return ''
    except (PermissionError, OSError, AttributeError) as exc:
        return (f'realtime_priority {priority}: not permitted for the threads of this '
                f'process ({exc}); they stay at normal priority')


def raise_priority(priority, fifo=True):
    """
    Ask for SCHED_FIFO at ``priority`` (1-99) for the calling thread; 0 asks for nothing.

    Where SCHED_FIFO is not permitted, or ``fifo`` is false, ask for nice -10 instead.
    Return '' if what was asked was granted (or nothing was asked), else one line saying
    what runs instead. On Linux both calls act on the calling thread only.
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
