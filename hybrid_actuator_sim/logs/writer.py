"""
MCAP writer for serialized ROS 2 messages: ros2 profile, ros2msg schemas, splitting.

Messages arrive as CDR bytes and are written as they are. Files are chunked and
compressed (zstd by default); with ``split_size_bytes`` or ``split_duration_s`` the log
rolls over to ``name_0001.mcap``, ``name_0002.mcap`` ..., each a complete MCAP file.
Metadata records and attachments are bag-wide facts: each file of a series gets them, and
one set again with new values is written again (readers take the last of a name).
:meth:`McapLogWriter.finish` is idempotent, so it is safe in ``finally``.
"""

import os
import struct

__all__ = ['COMPRESSIONS', 'McapLogWriter', 'header_stamp_ns']

COMPRESSIONS = ('zstd', 'lz4', 'none')


def header_stamp_ns(cdr):
    """Return the header stamp [ns] of a CDR message that starts with std_msgs/Header."""
    little = cdr[1] in (1, 3)  # encapsulation: CDR_LE / PL_CDR_LE
    sec, nanosec = struct.unpack('<iI' if little else '>iI', cdr[4:12])
    return sec * 1_000_000_000 + nanosec


class McapLogWriter:
    """
    Write serialized messages of several topics into one MCAP log (or a split series).

    Parameters
    ----------
    path : str
        Output ``.mcap`` path (the first file of a split series keeps this name).
    compression : {'zstd', 'lz4', 'none'}
    chunk_size : int
        Target chunk size [bytes]; a recorder killed mid-write loses at most one chunk.
    split_size_bytes, split_duration_s : float
        Start a new file past this size or log-time span; 0 disables.

    """

    def __init__(self, path, compression='zstd', chunk_size=1 << 20, split_size_bytes=0,
                 split_duration_s=0.0, overwrite=False):
        from mcap.writer import CompressionType

        if compression not in COMPRESSIONS:
            raise ValueError(f'compression = {compression!r}: allowed '
                             f'{", ".join(COMPRESSIONS)}')
        if not chunk_size >= 1024:
            raise ValueError(f'chunk_size = {chunk_size!r} bytes: must be >= 1024')
        if split_size_bytes < 0 or split_duration_s < 0:
            raise ValueError('split_size_bytes and split_duration_s must be >= 0')
        self._compression = {'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4,
                             'none': CompressionType.NONE}[compression]
        self.chunk_size = int(chunk_size)
        self.split_size = int(split_size_bytes)
        self.split_ns = int(split_duration_s * 1e9)
        self.overwrite = bool(overwrite)
        path = self._free(path)  # the first file names the series
        self.base, self.ext = os.path.splitext(path)
        self.ext = self.ext or '.mcap'
        self.paths = []
        self.counts = {}
        self._topics = {}  # topic -> (type, definition)
        self._facts = {}  # ('metadata' | 'attachment', name) -> what to write in each file
        self._file = None
        self._open(path)

    def _open(self, path):
        from mcap.writer import Writer

        directory = os.path.dirname(os.path.abspath(path))
        os.makedirs(directory, exist_ok=True)
        self._stream = open(path, 'wb')
        self._file = Writer(self._stream, chunk_size=self.chunk_size,
                            compression=self._compression)
        self._file.start(profile='ros2', library='hybrid_actuator_sim')
        self._schemas, self._channels = {}, {}
        self._first_ns = None
        self.paths.append(path)
        for topic, (type_name, definition) in self._topics.items():
            self._channel(topic, type_name, definition)
        for (kind, name), value in self._facts.items():
            self._write_fact(kind, name, value)

    def _channel(self, topic, type_name, definition):
        if type_name not in self._schemas:
            self._schemas[type_name] = self._file.register_schema(
                name=type_name, encoding='ros2msg', data=definition.encode())
        self._channels[topic] = self._file.register_channel(
            topic=topic, message_encoding='cdr', schema_id=self._schemas[type_name])

    def set_metadata(self, name, values):
        """Write the metadata record ``name`` ({str: str}); again in every later file."""
        self._set_fact('metadata', name, {str(k): str(v) for k, v in values.items()})

    def set_attachment(self, name, media_type, data):
        """Attach ``data`` (bytes) as ``name``; again in every later file."""
        self._set_fact('attachment', name, (media_type, bytes(data)))

    def _set_fact(self, kind, name, value):
        if self._facts.get((kind, name)) == value or self._file is None:
            return
        self._facts[(kind, name)] = value
        self._write_fact(kind, name, value)

    def _write_fact(self, kind, name, value):
        if kind == 'metadata':
            self._file.add_metadata(name, value)
        else:
            import time

            now = time.time_ns()
            self._file.add_attachment(create_time=now, log_time=now, name=name,
                                      media_type=value[0], data=value[1])

    def add_topic(self, topic, type_name, definition):
        """Register a topic with its ROS type (``pkg/msg/Name``) and ros2msg definition."""
        self._topics[topic] = (type_name, definition)
        self._channel(topic, type_name, definition)
        self.counts.setdefault(topic, 0)

    def write(self, topic, cdr, log_time_ns, publish_time_ns=None):
        """Write one serialized message; roll over to a new file when a split is due."""
        if self._first_ns is None:
            self._first_ns = log_time_ns
        elif (self.split_ns and log_time_ns - self._first_ns >= self.split_ns) or \
                (self.split_size and self._stream.tell() >= self.split_size):
            self._roll()
            self._first_ns = log_time_ns
        self._file.add_message(self._channels[topic], log_time=log_time_ns, data=cdr,
                               publish_time=log_time_ns if publish_time_ns is None
                               else publish_time_ns)
        self.counts[topic] += 1

    def _free(self, path):
        """Return ``path``, or unless overwriting, ``<stem>_<n><ext>``: the first not taken."""
        if self.overwrite or not os.path.exists(path):
            return path
        stem, ext = os.path.splitext(path)
        n = 1
        while os.path.exists(f'{stem}_{n}{ext}'):
            n += 1
        return f'{stem}_{n}{ext}'

    def _roll(self):
        self._close_file()
        self._open(self._free(f'{self.base}_{len(self.paths):04d}{self.ext}'))

    def _close_file(self):
        if self._file is not None:
            self._file.finish()
            self._stream.close()
            self._file = None

    @property
    def closed(self):
        """Whether :meth:`finish` has closed the series."""
        return self._file is None

    def finish(self):
        """Write the summary and index and close the file (idempotent)."""
        self._close_file()
