"""
Start a plant process before its spec is known, so that its imports overlap the node's.

A plant process spends about 0.3 s importing numpy and the model before it reads its spec;
the node spends about 0.7 s importing rclpy and itself. ``actuator_node`` calls
:func:`start_spare` first thing, and :class:`~hybrid_actuator_sim.plant.client.PlantProcess`
takes that process (:func:`take`) instead of starting one. A spare nobody takes reads end
of file when its node exits, and exits too. This module imports nothing heavy.
"""

import os
import subprocess
import sys

__all__ = ['spawn', 'start_spare', 'take']

_spare = None


def spawn():
    """Start ``python -m hybrid_actuator_sim.plant.process``; return (Popen, notify fd)."""
    read_fd, write_fd = os.pipe()
    try:
        proc = subprocess.Popen(
            [sys.executable, '-m', 'hybrid_actuator_sim.plant.process', str(write_fd)],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, pass_fds=(write_fd,))
    finally:
        os.close(write_fd)  # only the plant holds it: its exit is our end of file
    return proc, read_fd


def start_spare():
    """Start one plant process for this process's first :func:`take`."""
    global _spare
    if _spare is None:
        _spare = spawn()


def take():
    """Return the spare (Popen, notify fd) if one was started and still lives, else a new one."""
    global _spare
    spare, _spare = _spare, None
    if spare is not None and spare[0].poll() is None:
        return spare
    if spare is not None:
        os.close(spare[1])
    return spawn()
