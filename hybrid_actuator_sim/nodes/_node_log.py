"""
actuator_node's own MCAP log (``log.output``): what it publishes and receives, without DDS.

A recorder process gets the node's messages through DDS. On a host whose cores are full it
falls behind and loses messages (47-96 % on slow hours of this 2-core VM: the results of
``benchmarks/node_scenario.py``), and a reliable reader that lags blocks the node's publish
for up to Fast DDS's 100 ms. The node already holds every message as bytes
(:mod:`._wire`), so it writes them itself: the bytes it hands to the middleware, whether
the middleware took them or not, with log time the wall time of the publish and publish
time the tick's stamp. The inputs are logged as the node received them, ``/diagnostics``
as it published them, and ``/parameter_events`` as they arrive (faults are parameters).

The publisher thread only queues; a writer thread of its own writes and compresses, so a
chunk's compression never delays a publish. The queue holds MAX_QUEUED messages: past
that (a disk that stalls), messages are counted as dropped, never silently lost. A write
that fails (the disk full) is one error line; the log keeps every chunk it finished, the
node runs on, and what comes after is counted as dropped. The log
ends with the same records a recorder's has: ``hybrid_actuator_sim`` (the node's
parameters, at the start and again at the end) and ``recorder`` (what the log misses: the
plant's ring losses, the records the exit could not publish, and the queue's drops).
"""

import collections
import os
import threading
import time

from rcl_interfaces.msg import ParameterEvent
from rclpy.serialization import serialize_message

from ..logs.schemas import message_definition
from ._losses import RECORD as LOSS_RECORD
from ._mcap_output import open_writer
from ._run_record import write_run_record
from ._topics import ACTUATOR_TOPICS, STATE_TOPICS

__all__ = ['NodeLog', 'NO_LOG']

WRITE_PERIOD_S = 0.05  # wall seconds between the writer thread's looks at the queue
MAX_QUEUED = 200_000  # messages (about 25 s at 1 kHz): a stalled disk drops past this


class NodeLog:
    """The node's MCAP log: ``write`` from any thread, ``close`` once at the end."""

    def __init__(self, node, output, overwrite):
        self.writer = open_writer(node, 'log.output', output, overwrite)
        self.path = os.path.abspath(self.writer.paths[0])
        self._node = node
        self.resolved = {name: node.resolve_topic_name(name) for name in ACTUATOR_TOPICS}
        self.topics = {self.resolved[name]: kind for name, kind in ACTUATOR_TOPICS.items()}
        self._state_topics = [self.resolved[name] for name in STATE_TOPICS
                              if name != 'trace']  # the stamped ones
        self.dropped = collections.Counter()  # by topic: past MAX_QUEUED, or after a failure
        self.failure = None  # the OSError that ended the writing, if one did
        self._queue = collections.deque()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name='node_log', daemon=True)
        node.create_subscription(ParameterEvent, '/parameter_events',
                                 lambda data: self.write(self.resolved['/parameter_events'],
                                                         data), 1000, raw=True)

    def start(self):
        """Write the run record and start the writer thread (the node's ``begin``)."""
        self._guarded(self._write_record)
        self._thread.start()  # its batches yield the GIL to the publisher: _tick_publisher

    def received(self, name, msg):
        """Queue an input message the node received on its topic ``name`` (relative)."""
        self.write(self.resolved[name], msg)

    def write(self, topic, data, stamp_ns=None):
        """
        Queue one message of ``topic`` (resolved name): CDR bytes, or a message to serialize.

        ``stamp_ns``: the publish time [ns] (the tick's stamp); None: the log time.
        """
        if len(self._queue) >= MAX_QUEUED or self.failure is not None:
            self.dropped[topic] += 1
            return
        self._queue.append((topic, data, time.time_ns(), stamp_ns))

    @property
    def dropped_total(self):
        """Return how many messages the log dropped, all topics."""
        return sum(self.dropped.values())

    @property
    def failure_text(self):
        """Return why the writing failed ('' while it has not)."""
        return '' if self.failure is None else str(self.failure.strerror or self.failure)

    def diagnostic_values(self):
        """Return the log's /diagnostics values: its path, what it dropped, what waits."""
        return {'log_output': self.path, 'log_dropped': self.dropped_total,
                'log_queued': len(self._queue)}

    def _run(self):
        while not self._stop.wait(WRITE_PERIOD_S) and self.failure is None:
            self._write_queued()

    def _guarded(self, write):
        """Run ``write``; on an OSError, say so once and count the rest as dropped."""
        if self.failure is not None:
            return
        try:
            write()
        except OSError as exc:
            self.failure = exc
            self._node.get_logger().error(
                f'log.output {self.path}: writing failed ({exc.strerror or exc}); the log '
                'keeps what it wrote, the node runs on, and what follows is counted as dropped')
            while self._queue:
                self.dropped[self._queue.popleft()[0]] += 1

    def _write_queued(self):
        self._guarded(self._write_all_queued)

    def _write_all_queued(self):
        writer, queue = self.writer, self._queue
        while queue:
            topic, data, log_ns, stamp_ns = queue.popleft()
            if topic not in writer.counts:  # a channel per topic that has messages
                writer.add_topic(topic, self.topics[topic],
                                 message_definition(self.topics[topic]))
            if not isinstance(data, bytes):
                data = serialize_message(data)
            writer.write(topic, data, log_ns, stamp_ns)

    def _write_record(self):
        values = {name: p.value for name, p in self._node.get_parameters_by_prefix('').items()}
        write_run_record(self.writer, self._node.get_fully_qualified_name(), values,
                         'actuator_node')

    def close(self, lost_records):
        """
        Write what is queued, the records, and finish the file; return a summary line.

        ``lost_records``: the ticks the node never published (ring losses and what the
        exit had no time for): each is missing on every stamped state topic.
        """
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join()
        self._write_queued()
        missing = {topic: lost_records + self.dropped[topic] for topic in self._state_topics}

        def finish():
            self._write_record()  # the state at the end (the writer skips it if unchanged)
            self.writer.set_metadata(LOSS_RECORD, {
                'writer': 'actuator_node', 'silences': 0, 'ring_lost': lost_records,
                'dropped': self.dropped_total,
                **{f'missing.{topic}': n for topic, n in missing.items()}})
            self.writer.finish()

        self._guarded(finish)
        counts = ', '.join(f'{t} {n}' for t, n in sorted(self.writer.counts.items()))
        dropped = self.dropped_total
        if self.failure is not None:
            return (f'log {self.path} cut short ({self.failure_text}): {counts}; {dropped} '
                    'messages dropped')
        return (f'log written to {self.path}: {counts}'
                + (f'; {dropped} messages dropped (the queue was full)' if dropped else ''))


class _NoLog:
    """NodeLog's interface for a node without ``log.output``: it keeps nothing."""

    path = None
    failure = None
    failure_text = ''

    def start(self):
        """Do nothing: there is no file."""

    def received(self, name, msg):
        """Keep nothing."""

    def write(self, topic, data, stamp_ns=None):
        """Keep nothing."""

    def diagnostic_values(self):
        """Return the /diagnostics values of no log (NodeLog.diagnostic_values's keys)."""
        return {'log_output': 'none', 'log_dropped': 0, 'log_queued': 0}

    def close(self, lost_records):
        """Return no summary line."""
        return None


#: What a node without ``log.output`` writes to: the same calls, nothing kept.
NO_LOG = _NoLog()
