"""
The state messages as serialized CDR, refilled each tick: what ``publish(msg)`` sends, cheaper.

``publish(msg)`` converts a Python message to C field by field, and filling the message
runs each field's setter checks first: together about a third of a state message's
publish here, eight messages a tick at 1 kHz. The state messages keep one layout for a
whole run (their names, sizes and frame ids never change), so their bytes differ only in
the stamp and the values. :class:`OutputsMessage` has a builder of :mod:`._messages` make
the message once from sentinel values, serializes it with rclpy's own serializer, and
finds where each value landed; refilling it is then one ``struct.pack``, and
``publish(bytes)`` hands the bytes to the middleware as they are. The builders stay the
one mapping from outputs to message fields, and the bytes are ``serialize_message``'s by
construction, but for CDR's alignment padding, which rmw leaves as it finds it and every
reader skips (``test/test_wire.py`` deserializes them and compares field by field).
"""

import operator
import struct

import numpy as np
from builtin_interfaces.msg import Time
from rclpy.serialization import serialize_message

from ..simulator import OUTPUT_FIELDS, TRACE_SIGNALS, Outputs
from . import _messages as msgs

__all__ = ['OutputsMessage', 'TraceMessage']

_CDR_LE = b'\x00\x01'  # the encapsulation of little-endian CDR, as rmw serializes here
# A stamp whose 8 bytes occur nowhere else (a valid Time: nanosec below 1e9).
_SEC, _NANOSEC = 0x3A3A3A3A, 0x3B3B3B3B


def _sentinel(k):
    """Return the ``k``-th value marker: a double whose bytes no other field makes."""
    return struct.unpack('<d', b'\xa5\x5a' + struct.pack('<H', k + 1) + b'\xa5\x5a\xf0\x3f')[0]


class OutputsMessage:
    """
    A state message's bytes from a stamp and :class:`~hybrid_actuator_sim.simulator.Outputs`.

    ``build(out, time_msg)`` is the message's builder; ``message(sec, nanosec, out)``
    returns the bytes of ``serialize_message(build(out, Time(sec=sec, nanosec=nanosec)))``
    (module text: the padding aside).
    ``fields`` lists the Outputs fields the message carries, in the order of its bytes.
    """

    def __init__(self, build):
        markers = {name: _sentinel(k) for k, name in enumerate(OUTPUT_FIELDS)}
        data = serialize_message(build(Outputs(**markers), Time(sec=_SEC, nanosec=_NANOSEC)))
        if data[:2] != _CDR_LE:
            raise RuntimeError(f'serialized as {data[:2]!r}, not little-endian CDR')
        places = [(self._find(data, struct.pack('<iI', _SEC, _NANOSEC)), 'iI', None)]
        for name, value in markers.items():
            pattern = struct.pack('<d', value)
            if pattern in data:  # an output this message carries
                places.append((self._find(data, pattern), 'd', name))
        places.sort()
        if places[0][2] is not None:
            raise RuntimeError('the stamp must come first: the header is the first field')
        fmt, self._args, end = '<', [], 0
        for at, code, _ in places:  # constant bytes, then the value(s) that go there
            fmt += f'{at - end}s{code}'
            self._args += [data[end:at]] + [0] * len(code)
            end = at + struct.calcsize('<' + code)
        fmt += f'{len(data) - end}s'
        self._args.append(data[end:])
        self._struct = struct.Struct(fmt)
        self.fields = tuple(name for _, _, name in places[1:])
        get = operator.attrgetter(*self.fields)
        self._get = get if len(self.fields) > 1 else lambda out: (get(out),)
        self._values = slice(4, 2 * len(self.fields) + 3, 2)  # after chunk, sec, nsec, chunk
        if self.message(_SEC, _NANOSEC, Outputs(**markers)) != data:
            raise RuntimeError('the message does not refill to its own bytes')

    @staticmethod
    def _find(data, pattern):
        at = data.find(pattern)
        if at < 0 or data.find(pattern, at + 1) >= 0:
            raise RuntimeError('a value marker is missing or not unique in the message')
        return at

    def message(self, sec, nanosec, out):
        """Return the serialized message of ``out`` stamped (sec, nanosec)."""
        args = self._args
        args[1], args[2] = sec, nanosec
        args[self._values] = self._get(out)
        return self._struct.pack(*args)


class TraceMessage:
    """
    The ``trace`` message's bytes: a constant head for its row count, then the rows.

    ``data`` is the message's last field, so the bytes of ``msgs.trace(rows)`` end with
    the rows' own float64 bytes, in row order.
    """

    def __init__(self, n_rows):
        self.n_rows = n_rows
        markers = np.array([_sentinel(k) for k in range(n_rows * len(TRACE_SIGNALS))])
        rows = markers.reshape(n_rows, len(TRACE_SIGNALS))
        data = serialize_message(msgs.trace(rows))
        self._head = data[:len(data) - rows.nbytes]
        if data[:2] != _CDR_LE or self.message(rows) != data:
            raise RuntimeError('the trace does not end with its rows\' bytes')

    def message(self, rows):
        """Return the serialized trace of ``rows`` (n_rows, len(TRACE_SIGNALS)), float64."""
        return self._head + np.ascontiguousarray(rows, dtype=np.float64).tobytes()
