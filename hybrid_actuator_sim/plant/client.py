"""
The node's handle on its plant process: start it, send commands, take its tick records.

No ROS here: the node wires these calls to topics, and a test or a benchmark can drive a
plant process the same way without ROS.
"""

import os
import pickle
import select
import subprocess

import numpy as np

from ..model.faults import Faults
from ..simulator import COMMAND_FIELDS
from . import launch
from .ring import STATUS, SharedTicks

__all__ = ['PlantError', 'PlantProcess']

STOP_TIMEOUT_S = 3.0  # wall seconds a stopped plant may take to exit before it is killed


class PlantError(RuntimeError):
    """The plant process could not be started, or refused the run (message says why)."""


class PlantProcess:
    """
    A running plant process for one :class:`~hybrid_actuator_sim.plant.spec.PlantSpec`.

    Construction starts the process and waits for it to build the run (a refused run
    raises ``ValueError`` with the plant's reason); :meth:`start` starts its clock.
    """

    def __init__(self, spec):
        self.spec = spec
        self._proc, self._notify = launch.take()  # the spare the node started early, or new
        try:
            pickle.dump(spec, self._proc.stdin)
            self._proc.stdin.flush()
            reply = pickle.load(self._proc.stdout)
        except (EOFError, BrokenPipeError, pickle.UnpicklingError) as exc:
            self._reap()
            raise PlantError(f'the plant process exited while starting (exit code '
                             f'{self._proc.returncode}): {exc!r}') from None
        if reply[0] == 'error':
            self._reap()
            raise ValueError(reply[1])
        self.facts = reply[1]
        self.shared = SharedTicks.attach(self.facts.path, self.facts.layout,
                                         self.facts.capacity)
        self._values = dict(spec.commands)
        self._faults = Faults()
        self._resets = 0
        self.read = 0  # records taken
        self.lost = 0  # records overwritten before the node could take them
        self._tick_col = self.facts.layout.column('tick')

    @property
    def pid(self):
        """Return the plant's process id."""
        return self._proc.pid

    def start(self):
        """Start the plant's clock."""
        self._proc.stdin.write(b'g')
        self._proc.stdin.flush()

    # --- commands ---------------------------------------------------------------------
    def command(self, **changes):
        """Send the commands (COMMAND_FIELDS names, validated) with ``changes`` applied."""
        self._values.update(changes)
        self._send()

    def request_reset(self):
        """Ask for a reset at the next tick boundary; return the request's number."""
        self._resets += 1
        self._send()
        return self._resets

    def reset_time(self, request):
        """Return the simulation time [s] of reset ``request`` once done, else None."""
        if self.shared.get('reset_done') >= request:
            return float(self.shared.get('reset_t'))
        return None

    def set_faults(self, faults):
        """Send the physical ``faults`` (a Faults, validated): the plant takes them next tick."""
        self._faults = faults
        self._send()

    def _send(self):
        self.shared.write_commands([self._values[name] for name in COMMAND_FIELDS],
                                   self._faults, self._resets)

    # --- records ----------------------------------------------------------------------
    def wait(self, timeout_s):
        """Wait up to ``timeout_s`` for new records; return False once the plant is gone."""
        ready, _, _ = select.select([self._notify], [], [], timeout_s)
        if ready and not os.read(self._notify, 65536):
            return False  # end of file: the plant exited
        return True

    def take(self):
        """Return the records committed since the last call, oldest first (a copy)."""
        shared = self.shared
        committed = int(shared.get('committed'))
        first = max(self.read, committed - shared.capacity)
        self.lost += first - self.read
        if committed <= first:
            return np.empty((0, self.facts.layout.width))
        slots = np.arange(first, committed) % shared.capacity
        records = shared.ring[slots]  # fancy indexing copies
        intact = records[:, self._tick_col] == np.arange(first + 1, committed + 1)
        self.lost += int((~intact).sum())  # overwritten while we copied
        self.read = committed
        shared.set('read', committed)
        return records[intact]

    # --- lifetime ---------------------------------------------------------------------
    @property
    def returncode(self):
        """Return the plant's exit code, or None while it runs."""
        return self._proc.poll()

    @property
    def status(self):
        """Return the plant's status name from the shared header."""
        value = self.shared.get('status')
        return next(name for name, code in STATUS.items() if code == value)

    def stop(self):
        """Stop the plant (it finishes its tick), kill it if it hangs; return its exit code."""
        if self._proc.poll() is None:
            self.shared.set('stop', 1.0)
        return self._reap()

    def _reap(self):
        try:
            self._proc.wait(STOP_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()
        for stream in (self._proc.stdin, self._proc.stdout):
            try:
                stream.close()
            except OSError:
                pass
        return self._proc.returncode

    def close(self):
        """Stop the plant and release the pipe and the shared memory."""
        code = self.stop()
        os.close(self._notify)
        self.shared.close()
        return code
