"""
The memory a plant process shares with its node: a header, a command block, a tick ring.

One file in ``/dev/shm`` (a RAM file system), mapped by both processes and unlinked as
soon as both have it, so nothing is left behind even after ``kill -9``. Everything is
float64: counts stay exact up to 2**53, and an aligned 8-byte store is atomic on the
machines we run on, so each field is read whole.

- **Header** (:data:`HEADER`): counters the plant writes (ticks committed, dropped,
  overruns, status) and the node's read position, which the plant reads in ``sim`` clock
  mode to wait for the node (back-pressure).
- **Command block** (:data:`COMMAND_BLOCK`): the node's commands behind a sequence lock.
  The node makes the sequence odd, writes, and makes it even; the plant takes a copy only
  when the sequence was even and unchanged across the copy.
- **Ring** of ``capacity`` records, one per tick (:class:`RecordLayout`), written by the
  plant only. Record ``k`` (1-based tick count) sits in slot ``(k - 1) % capacity``, and
  its first column is ``k``: a reader that finds another number there knows the plant
  overwrote it, and counts it lost.
"""

import mmap
import os
import tempfile
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..model.faults import FAULT_FIELDS, Faults
from ..model.state import TRACE_SIGNALS
from ..simulator import COMMAND_FIELDS, MONITORED_PRESSURES, OUTPUT_FIELDS

__all__ = ['HEADER', 'COMMAND_BLOCK', 'STATUS', 'RecordLayout', 'SharedTicks']

#: Header fields, by index.
HEADER = ('committed', 'read', 'dropped', 'overruns', 'status', 'stop', 'reset_done',
          'reset_t', 'wall_origin', 'plant_pid')
#: Command block fields: the sequence lock, the commands, the physical faults (as floats,
#: Faults.to_vector), the reset request count.
COMMAND_BLOCK = ('sequence', *COMMAND_FIELDS, *FAULT_FIELDS, 'reset_request')
#: Values of the header's ``status``.
STATUS = {'starting': 0.0, 'running': 1.0, 'stopped': 2.0, 'failed': 3.0}


@dataclass(frozen=True)
class RecordLayout:
    """
    The columns of one tick record, for ``trace_rows`` trace rows at most.

    ``tick, t, due_wall, commit_wall, command_sequence, resets, healthy, mass_balance_error,
    compute_s, step_s, overload_ticks, <OUTPUT_FIELDS>, <COMMAND_FIELDS>, <FAULT_FIELDS>,
    peak_<MONITORED_PRESSURES>, trace_count, <trace_rows x TRACE_SIGNALS>``: SI units; wall
    times in seconds of CLOCK_MONOTONIC. ``due_wall`` is when the tick's outputs are due
    (its end, in wall mode); ``compute_s`` is how long the plant took to compute the tick
    (commands, integration, record). ``step_s`` is the step the tick ran at, and
    ``overload_ticks`` how many ticks so far ran at the overload step (plant/governor.py).
    The faults are those the tick ran with (``Faults.to_vector``).
    """

    trace_rows: int

    SCALARS = ('tick', 't', 'due_wall', 'commit_wall', 'command_sequence', 'resets',
               'healthy', 'mass_balance_error', 'compute_s', 'step_s', 'overload_ticks')

    def slice(self, block):
        """Return the column slice of a block: outputs, commands, faults, peaks or trace."""
        starts = {'outputs': len(self.SCALARS)}
        starts['commands'] = starts['outputs'] + len(OUTPUT_FIELDS)
        starts['faults'] = starts['commands'] + len(COMMAND_FIELDS)
        starts['peaks'] = starts['faults'] + len(FAULT_FIELDS)
        starts['trace_count'] = starts['peaks'] + len(MONITORED_PRESSURES)
        starts['trace'] = starts['trace_count'] + 1
        ends = {'outputs': starts['commands'], 'commands': starts['faults'],
                'faults': starts['peaks'],
                'peaks': starts['trace_count'], 'trace_count': starts['trace'],
                'trace': starts['trace'] + self.trace_rows * len(TRACE_SIGNALS)}
        return slice(starts[block], ends[block])

    @property
    def width(self):
        """Return the floats in one record."""
        return self.slice('trace').stop

    # The positions both ends read per tick, worked out once (cached_property writes the
    # instance dict directly, which a frozen dataclass allows).
    @cached_property
    def col(self):
        """Return ``{scalar name: column}`` for :data:`SCALARS`."""
        return {name: i for i, name in enumerate(self.SCALARS)}

    @cached_property
    def outputs(self):
        """Return the slice of the OUTPUT_FIELDS."""
        return self.slice('outputs')

    @cached_property
    def commands(self):
        """Return the slice of the COMMAND_FIELDS in effect."""
        return self.slice('commands')

    @cached_property
    def faults(self):
        """Return the slice of the physical faults the tick ran with (FAULT_FIELDS)."""
        return self.slice('faults')

    @cached_property
    def peaks(self):
        """Return the slice of the tick's peak MONITORED_PRESSURES."""
        return self.slice('peaks')

    @cached_property
    def trace(self):
        """Return the slice of the trace rows (``trace_count`` of them are valid)."""
        return self.slice('trace')

    @cached_property
    def trace_count(self):
        """Return the column of the number of trace rows in the record."""
        return self.slice('trace_count').start

    def column(self, name):
        """Return the index of the scalar column ``name`` (in SCALARS, or trace_count)."""
        if name == 'trace_count':
            return self.slice('trace_count').start
        return self.SCALARS.index(name)


class SharedTicks:
    """
    The mapped header, command block and ring (see the module text).

    Make it with :meth:`create` (the plant) or :meth:`attach` (the node).
    """

    def __init__(self, path, layout, capacity, fd):
        self.path = path
        self.layout = layout
        self.capacity = capacity
        size = 8 * (len(HEADER) + len(COMMAND_BLOCK) + capacity * layout.width)
        self._map = mmap.mmap(fd, size)
        os.close(fd)
        flat = np.frombuffer(self._map, dtype=np.float64)
        self.header = flat[:len(HEADER)]
        self.command = flat[len(HEADER):len(HEADER) + len(COMMAND_BLOCK)]
        self.ring = flat[len(HEADER) + len(COMMAND_BLOCK):].reshape(capacity, layout.width)
        self._h = {name: i for i, name in enumerate(HEADER)}

    @classmethod
    def create(cls, layout, capacity):
        """Create and map a zeroed file in /dev/shm (or the temp directory)."""
        folder = '/dev/shm' if os.path.isdir('/dev/shm') else tempfile.gettempdir()
        fd, path = tempfile.mkstemp(prefix='hybrid_actuator_', suffix='.ticks', dir=folder)
        os.ftruncate(fd, 8 * (len(HEADER) + len(COMMAND_BLOCK) + capacity * layout.width))
        return cls(path, layout, capacity, fd)

    @classmethod
    def attach(cls, path, layout, capacity):
        """Map a file the plant made, and unlink its name: both processes now hold it."""
        fd = os.open(path, os.O_RDWR)
        os.unlink(path)
        return cls(path, layout, capacity, fd)

    def get(self, name):
        """Return a header field."""
        return self.header[self._h[name]]

    def set(self, name, value):
        """Set a header field."""
        self.header[self._h[name]] = value

    # --- the command block (node writes, plant reads) ---------------------------------
    def write_commands(self, values, faults, reset_request):
        """Publish ``values`` (COMMAND_FIELDS order), the faults and the reset count."""
        block = self.command
        block[0] += 1.0  # odd: being written
        n = len(COMMAND_FIELDS)
        block[1:1 + n] = values
        block[1 + n:-1] = faults.to_vector()
        block[-1] = reset_request
        block[0] += 1.0  # even: complete

    @property
    def command_sequence(self):
        """Return the command block's sequence number (odd while it is being written)."""
        return self.command[0]

    def read_commands(self):
        """Return ``(sequence, values, faults, reset_request)``, or None while written."""
        block = self.command
        before = block[0]
        copy = block.copy()
        if before % 2.0 or block[0] != before:
            return None
        n = len(COMMAND_FIELDS)
        return before, copy[1:1 + n], Faults.from_vector(copy[1 + n:-1]), copy[-1]

    def close(self):
        """Unmap (views into the map must be gone; numpy keeps none of ours past this)."""
        self.header = self.command = self.ring = None
        try:
            self._map.close()
        except BufferError:  # a caller still holds a view; the OS unmaps it at exit
            pass
