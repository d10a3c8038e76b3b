"""
recorder_node: record actuator topics to MCAP as serialized CDR (see INTERFACE.md).

Subscriptions take the messages as bytes (``raw=True``) and hand them to
:class:`~hybrid_actuator_sim.logs.writer.McapLogWriter` unchanged: log time is the
reception time, publish time the header stamp where the type has a header. Topics of the
actuator are subscribed at once with their known types; any other configured topic is
picked up with its type as soon as it appears in the graph. The actuator node's parameters
go in as the metadata record ``hybrid_actuator_sim`` (:mod:`._run_record`).

What the log misses is counted as it happens (:mod:`._losses`): ticks missing from the
stamped state topics, and state topics that fell silent with their publisher matched, in
warnings, the closing summary and the metadata record ``recorder``. On a stop the recorder
first writes what its subscriptions already hold (:meth:`RecorderNode.drain`): a recorder
behind its stream, stopped after the node, still logs every message that reached it.
"""

import datetime
import os
import sys
import time

from rclpy.node import Node

from ..logs.schemas import has_header, message_definition
from ..logs.writer import COMPRESSIONS, header_stamp_ns
from ..plant.priority import raise_process_priority
from ._declare import declare
from ._losses import RECORD as LOSS_RECORD, LossWatch
from ._mcap_output import open_writer
from ._run_record import RunRecord
from ._spin import exit_process, run_node
from ._topics import ACTUATOR_TOPICS, COMMANDS_QOS, LATCHED_TOPICS, STATE_QOS, STATE_TOPICS

__all__ = ['ACTUATOR_TOPICS', 'RecorderNode', 'main']

#: Every topic but ``commands`` and ``faults`` (COMMANDS_QOS: their history from before
#: discovery completed) is recorded reliable and volatile, which matches anyone's publisher.
QOS = STATE_QOS
DISCOVERY_PERIOD_S = 0.5  # how often to look for configured topics not yet subscribed


def _default_output():
    return datetime.datetime.now().strftime('actuator_%Y%m%d_%H%M%S.mcap')


def _import_type(type_name):
    import importlib

    pkg, _, name = type_name.split('/')
    return getattr(importlib.import_module(f'{pkg}.msg'), name)


class RecorderNode(Node):
    """Record topics to an MCAP file (node name ``actuator_recorder``)."""

    def __init__(self, **kwargs):
        super().__init__('actuator_recorder', **kwargs)
        output = declare(self, 'output', '', '.mcap path; empty: actuator_<date>_<time>.mcap '
                         'in the working directory', read_only=True) or _default_output()
        topics = declare(self, 'topics', list(ACTUATOR_TOPICS), 'topics to record '
                         '(relative names resolve in this namespace)', read_only=True)
        compression = declare(self, 'compression', 'zstd', 'chunk compression',
                              read_only=True, constraints=' or '.join(COMPRESSIONS))
        chunk = declare(self, 'chunk_size', 1 << 20, 'chunk size [bytes]', 1024, 1 << 30,
                        read_only=True)
        split_size = declare(self, 'split.size', 0, 'start a new file past this many bytes '
                             '(0: never)', 0, 1 << 40, read_only=True)
        split_duration = declare(self, 'split.duration', 0.0, 'start a new file after this '
                                 'many seconds (0: never)', 0.0, 1e7, read_only=True)
        overwrite = declare(self, 'overwrite', False, 'replace an existing output file; '
                            'false: write <name>_<n>.mcap beside it instead', read_only=True)
        target = declare(self, 'node', 'hybrid_actuator', 'the actuator node whose parameters '
                         'the log records (relative names resolve in this namespace)',
                         read_only=True)
        wait_s = declare(self, 'wait_for_node', 10.0, 'how long to wait for that node at '
                         'start [s]; then the log goes without the record', 0.0, 3600.0,
                         read_only=True)
        # Below the plant and the actuator node (their 10 and 9 in the shipped configs), above
        # a controller: a recorder at normal priority beside a plant that keeps its ticks on
        # a slow host fell seconds behind (README, "The plant keeps real time").
        self._priority = declare(self, 'realtime_priority', 8, 'recorder scheduling: 0 '
                                 'normal, 1-99 SCHED_FIFO at that priority for every thread '
                                 'of the recorder, DDS ones too (one warning where not '
                                 'permitted)', 0, 99, read_only=True)
        self.writer = open_writer(self, 'output', output, overwrite, compression=compression,
                                  chunk_size=chunk, split_size_bytes=split_size,
                                  split_duration_s=split_duration)
        output = self.writer.paths[0]
        self.output = os.path.abspath(output)
        self._wanted = {self.resolve_topic_name(t): t for t in topics}
        self._subs = {}
        for resolved, name in self._wanted.items():
            if name in ACTUATOR_TOPICS:
                self._subscribe(resolved, ACTUATOR_TOPICS[name],
                                COMMANDS_QOS if name in LATCHED_TOPICS else QOS)
        self.losses = LossWatch(self.get_logger(), {  # callbacks run only once we are built
            r: self._subs[r] for r, name in self._wanted.items()
            if name in STATE_TOPICS and self._subs.get(r)}, DISCOVERY_PERIOD_S)
        self.create_timer(DISCOVERY_PERIOD_S, self._on_discovery)
        self.create_timer(DISCOVERY_PERIOD_S, self.losses.check)
        self.run_record = RunRecord(self, self.writer, target, wait_s)
        self.get_logger().info(f'recording {len(self._wanted)} topics to {self.output}')

    def begin(self):
        """Take ``realtime_priority`` for every thread, the executor's and DDS's (run_node)."""
        note = raise_process_priority(self._priority)
        if note:
            self.get_logger().warning(note)

    def _subscribe(self, topic, type_name, qos=QOS):
        try:
            definition = message_definition(type_name)
            msg_type = _import_type(type_name)
        except (LookupError, ImportError, AttributeError, ValueError) as exc:
            self.get_logger().error(f'cannot record {topic} ({type_name}): {exc}')
            self._subs[topic] = None
            return
        self.writer.add_topic(topic, type_name, definition)
        stamped = has_header(type_name)
        self._subs[topic] = self.create_subscription(
            msg_type, topic, lambda data: self._on_message(topic, data, stamped), qos,
            raw=True)

    def _on_discovery(self):
        for topic, types in self.get_topic_names_and_types():
            if topic in self._wanted and topic not in self._subs and types:
                self._subscribe(topic, types[0])

    def _on_message(self, topic, data, stamped):
        now = time.time_ns()
        if not self.writer.counts.get(topic):  # tells the operator (and tests) data flows
            self.get_logger().info(f'first message on {topic}')
        stamp = header_stamp_ns(data) if stamped else None
        self.losses.received(topic, now, stamp)
        self.writer.write(topic, data, now, now if stamp is None else stamp)

    def drain(self):
        """
        Write what the subscriptions hold and the executor has not handed on; return how many.

        Called once the executor has stopped. A subscription holds at most its QoS depth,
        so taking that many from each ends even while a node still publishes.
        """
        taken = 0
        for sub in filter(None, self._subs.values()):
            for _ in range(sub.qos_profile.depth):
                with sub.handle:
                    got = sub.handle.take_message(sub.msg_type, sub.raw)
                if got is None:
                    break
                sub.callback(got[0])  # what the executor would have called: _on_message
                taken += 1
        return taken

    def close(self):
        """Finish the file (summary and index); safe to call twice. Return a summary."""
        drained = 0 if self.writer.closed else self.drain()
        if drained:
            self.get_logger().info(f'wrote {drained} message(s) still queued at the stop')
        self.run_record.write()  # the state at the end, if the parameters changed
        self.writer.set_metadata(LOSS_RECORD, self.losses.record())
        self.writer.finish()
        counts = ', '.join(f'{t} {n}' for t, n in sorted(self.writer.counts.items()))
        self.summary = f'wrote {", ".join(self.writer.paths)}: {counts}{self.losses.summary()}'
        return self.summary


def main(args=None):
    """Record until SIGINT or SIGTERM, then finish the file."""
    node = run_node(RecorderNode, args)
    print(f'{node.summary}\nlog written to {", ".join(node.writer.paths)}\n'
          f'review it with: hybrid-actuator-report {node.writer.paths[0]} --plots plots',
          file=sys.stderr)
    exit_process(0)


if __name__ == '__main__':  # pragma: no cover
    main()
