"""
Publishing the plant's tick records: one thread, woken by the plant, messages pre-serialized.

The thread blocks on the plant's notify pipe (the GIL is free meanwhile), takes every
record committed since it last looked, and publishes each tick's messages in order,
stamped with the tick's simulation time: joint_states, commands and faults (when they
changed), valves, the four pressures, trace, and in sim clock mode ``/clock`` last, so
that every tick's messages are out before its clock. A stalled node process delays this
thread, never the plant: the records wait in the ring, and go out late with their true
stamps. The state messages go out as serialized bytes refilled in place (:mod:`._wire`);
``commands``, ``faults`` and ``/clock``, rare or optional, as messages. A sensor fault set
through the parameters is taken at the start of the next tick published, so each tick's
readings see one fault state, and ``faults`` stamps the tick each change took effect at.

A publish that the middleware refuses is counted per topic (``refused``), and the thread
goes on. Per record it measures the publish latency, the wall time of its joint_states publish
minus the tick's due wall time, for ``/diagnostics``, and its ROS side's part, the publish
minus the plant's commit (the rest is the plant's: it committed late); and per window the
longest single publish call and its topic, which tells a stall inside DDS from one
elsewhere in the node.
"""

import collections
import dataclasses
import sys
import threading
import time

import numpy as np
from rclpy._rclpy_pybind11 import RCLError
from rclpy.duration import Duration
from rosgraph_msgs.msg import Clock
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64MultiArray

from ..simulator import COMMAND_FIELDS, MONITORED_PRESSURES, TRACE_SIGNALS, Outputs
from ..model.commands import Commands
from ..model.faults import Faults
from ..sensors import SENSORS
from . import _messages as msgs
from ._node_log import NO_LOG
from ._topics import COMMANDS_QOS, STATE_QOS
from ._wire import OutputsMessage, TraceMessage

__all__ = ['TickPublisher', 'PRESSURE_TOPICS', 'FLUSH_PUBLISH_S']

#: pressure/<name> topic names and the Outputs field each carries.
PRESSURE_TOPICS = {'chamber': 'P_ch', 'manifold': 'P_h', 'return': 'P_l',
                   'accumulator': 'P_acc'}
WAIT_SLICE_S = 0.1  # wall seconds between looks at the stop flag while the plant is quiet
LATENCY_BIN_S = 1e-4  # resolution of the whole run's latency quantiles [s]
SWITCH_INTERVAL_S = 5e-4  # [s] the longest another thread holds the GIL from the publisher
LATENCY_BINS = 10_000  # up to 1 s; anything longer counts in the last bin
FLUSH_ACK_S = 1.0  # wall seconds the last messages may take to be acknowledged at exit
FLUSH_PUBLISH_S = 5.0  # wall seconds the exit may spend publishing what the plant committed


class TickPublisher:
    """
    The node's state publishers and the thread that feeds them from a PlantProcess.

    ``on_plant_exit()`` is called (from the thread) if the plant exits while
    the node did not ask it to. ``sensors`` (a SensorSuite) turns the true outputs into
    readings while any noise, delay or sensor fault is set; trace stays the truth.
    ``log`` (a NodeLog, or NO_LOG) gets every message the thread sends, refused or not.
    """

    def __init__(self, node, plant, clock_mode, directional_valve, on_plant_exit,
                 sensor_faults, log=NO_LOG):
        self.plant = plant
        self._log = log  # every message sent goes into it too
        self._sensor_faults = sensor_faults  # SensorFaultParameters: staged changes, values
        self.sensors = sensor_faults.suite
        self._resets_seen = 0
        self._directional = directional_valve
        self._on_plant_exit = on_plant_exit
        self._layout = plant.facts.layout
        self.published = collections.Counter()  # messages sent, by resolved topic name
        self.refused = collections.Counter()  # publishes the middleware refused, by topic
        self.unsent_at_exit = 0  # records the exit had no time left to publish
        self._pending = ()  # records taken but not yet published when the thread stopped
        pub = node.create_publisher
        self._joints = pub(JointState, 'joint_states', STATE_QOS)
        self._valves = pub(JointState, 'valves', STATE_QOS)
        # The commands in effect, stamped with the tick that applied them (on change).
        self._commands_pub = pub(JointState, 'commands', COMMANDS_QOS)
        # The faults in effect, physical and sensor, the same way.
        self._faults_pub = pub(DiagnosticArray, 'faults', COMMANDS_QOS)
        self._fault_vector = None  # the physical faults last published
        self._pressures = {name: pub(FluidPressure, f'pressure/{name}', STATE_QOS)
                           for name in PRESSURE_TOPICS}
        self._trace_pub = pub(Float64MultiArray, 'trace', STATE_QOS) \
            if plant.facts.trace_every else None
        self._clock = pub(Clock, '/clock', 10) if clock_mode == 'sim' else None
        self._applied = None  # the command sequence last seen
        self._applied_step = None  # the integrator step [s] last seen
        self._applied_values = None  # the commands, resets and step last published
        # Each state message's bytes, refilled each tick (the trace's per row count).
        self._joints_wire = OutputsMessage(msgs.joint_states)
        self._valves_wire = OutputsMessage(
            lambda out, t: msgs.valves(out, t, directional_valve))
        self._pressures_wire = {name: OutputsMessage(_pressure_builder(name, field))
                                for name, field in PRESSURE_TOPICS.items()}
        self._trace_wire = None
        # What the diagnostics read: the latest record, this window's figures, totals.
        self.latest = None
        # [s], this window: (publish minus due, publish minus commit) per tick, one list so
        # that a window taken while a tick is published cannot part the two.
        self.latencies = []
        self.compute = []  # [s], the plant's compute time per tick, this window
        self._histogram = np.zeros(LATENCY_BINS, dtype=np.int64)  # of the whole run
        self.latency_max = 0.0  # [s], of the whole run
        self.window_peaks = {}
        self.slowest_call = (0.0, '')  # ([s], topic) of this window's longest publish call
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name='tick_publisher', daemon=True)

    def start(self):
        """Start the thread (after the plant's clock started)."""
        # A thread waiting for the GIL asks for it only after the switch interval (5 ms by
        # default): the executor's callbacks, or the node log's writer, would hold the
        # publisher that long, and its ticks go out late.
        sys.setswitchinterval(min(sys.getswitchinterval(), SWITCH_INTERVAL_S))
        self._thread.start()

    def stop(self):
        """End the thread (before the node stops the plant: that exit is no failure)."""
        self._stop.set()
        self._thread.join()

    def flush(self):
        """
        Publish every record the plant committed that the thread did not publish.

        Within FLUSH_PUBLISH_S: where the middleware makes each publish slow (a dead
        shared-memory port being rebuilt), the rest is counted in ``unsent_at_exit``, and
        the node still stops. Then wait (up to FLUSH_ACK_S in all) until the reliable
        subscribers acknowledged them, so the last ticks reach a recorder before the
        node's participant is gone.
        """
        deadline = time.monotonic() + FLUSH_PUBLISH_S
        records = [*self._pending, *self.plant.take()]
        for k, record in enumerate(records):
            if time.monotonic() > deadline:
                self.unsent_at_exit = len(records) - k
                break
            self._publish(record)
        end = time.monotonic() + FLUSH_ACK_S
        for pub in (self._joints, self._valves, self._commands_pub, self._trace_pub,
                    *self._pressures.values()):
            if pub is not None:
                pub.wait_for_all_acked(Duration(seconds=max(end - time.monotonic(), 0.0)))

    def take_window(self):
        """
        Return what was measured since the last call.

        ``(latencies [s], ROS delays [s], compute times [s], {name: peak [Pa]}, (longest
        publish call [s], its topic))``. A tick's latency (publish minus due) is the
        plant's lateness (commit minus due: it computed past the deadline) plus the ROS
        side's delay (publish minus commit).
        """
        pairs, self.latencies = self.latencies, []
        latencies, ros_delays = np.asarray(pairs, dtype=float).reshape(-1, 2).T
        compute, self.compute = np.asarray(self.compute), []
        peaks, self.window_peaks = self.window_peaks, {}
        slowest, self.slowest_call = self.slowest_call, (0.0, '')
        self._histogram += np.bincount(
            np.minimum(latencies / LATENCY_BIN_S, LATENCY_BINS - 1).astype(int),
            minlength=LATENCY_BINS)[:LATENCY_BINS] if len(latencies) else 0
        self.latency_max = max(self.latency_max, latencies.max(initial=0.0))
        return latencies, ros_delays, compute, peaks, slowest

    def run_latency_ms(self, q):
        """Return the ``q``-quantile of the publish latency since the start [ms] (bin top)."""
        cumulative = np.cumsum(self._histogram)
        if not cumulative[-1]:
            return float('nan')
        return (np.searchsorted(cumulative, q * cumulative[-1]) + 1) * LATENCY_BIN_S * 1e3

    # --- the thread -------------------------------------------------------------------
    def _run(self):
        while not self._stop.is_set():
            alive = self.plant.wait(WAIT_SLICE_S)
            self._publish_all()
            if not alive:
                if not self._stop.is_set():
                    self._on_plant_exit()
                return

    def _publish_all(self):
        records = self.plant.take()
        for k, record in enumerate(records):
            if self._stop.is_set():  # the exit publishes the rest, within its time
                self._pending = records[k:]
                return
            self._publish(record)

    def _send(self, publisher, msg, stamp_ns=None):
        self._log.write(publisher.topic_name, msg, stamp_ns)  # refused or not: before it
        started = time.monotonic()
        try:
            publisher.publish(msg)
        except RCLError:
            # Fast DDS refuses a write whose history stays full of samples a reliable
            # reader has not acknowledged: count it and go on with the next tick (a thread
            # that died here left the node running and publishing nothing).
            self.refused[publisher.topic_name] += 1
            return
        took = time.monotonic() - started
        if took > self.slowest_call[0]:
            self.slowest_call = (took, publisher.topic_name)
        self.published[publisher.topic_name] += 1  # only what really went out

    def _publish(self, rec):
        lay = self._layout
        col = lay.col
        out = Outputs(*rec[lay.outputs].tolist())
        missing = ()
        faults_changed = self._sensor_faults.take_staged()  # before this tick's readings
        if self.sensors.active:
            out, missing = self._sensed(out, rec[col['resets']])
        sec, nanosec = msgs.stamp_parts(out.t)
        stamp_ns = sec * 1_000_000_000 + nanosec
        self._send(self._joints, self._joints_wire.message(sec, nanosec, out), stamp_ns)
        now = time.monotonic()
        self.latencies.append((now - rec[col['due_wall']], now - rec[col['commit_wall']]))
        self.compute.append(rec[col['compute_s']])
        step_s = rec[col['step_s']]
        if rec[col['command_sequence']] != self._applied or step_s != self._applied_step:
            self._applied, self._applied_step = rec[col['command_sequence']], step_s
            # A new sequence may carry faults only (parameter_events logs those): publish
            # when the commands, the resets or the step (the overload step) changed.
            applied = (*rec[lay.commands].tolist(), rec[col['resets']], step_s)
            if applied != self._applied_values:
                self._applied_values = applied
                values = dict(zip(COMMAND_FIELDS, applied))
                self._send(self._commands_pub,
                           msgs.commands(Commands.make(**values, n_cases=1), msgs.stamp(out.t),
                                         int(rec[col['resets']]), step_s), stamp_ns)
            vector = tuple(rec[lay.faults].tolist())
            faults_changed = faults_changed or vector != self._fault_vector
            self._fault_vector = vector
        if faults_changed:
            self._send(self._faults_pub,
                       msgs.faults(Faults.from_vector(self._fault_vector),
                                   self._sensor_faults.values, msgs.stamp(out.t)), stamp_ns)
        self._send(self._valves, self._valves_wire.message(sec, nanosec, out), stamp_ns)
        for name, field in PRESSURE_TOPICS.items():
            if field in missing:  # that sensor gave no reading this tick
                continue
            self._send(self._pressures[name],
                       self._pressures_wire[name].message(sec, nanosec, out), stamp_ns)
        n = int(rec[lay.trace_count])
        if self._trace_pub is not None and n:
            rows = rec[lay.trace][:n * len(TRACE_SIGNALS)].reshape(n, len(TRACE_SIGNALS))
            if self._trace_wire is None or self._trace_wire.n_rows != n:
                self._trace_wire = TraceMessage(n)
            self._send(self._trace_pub, self._trace_wire.message(rows))
        if self._clock is not None:
            self._send(self._clock, Clock(clock=msgs.stamp(out.t)))
        for name, value in zip(MONITORED_PRESSURES, rec[lay.peaks].tolist()):
            if value > self.window_peaks.get(name, -np.inf):
                self.window_peaks[name] = value
        self.latest = rec

    def _sensed(self, out, resets):
        """Return ``(out with the sensors' readings, Outputs fields with no reading)``."""
        if resets != self._resets_seen:  # a plant reset redraws the sensors' biases
            self._resets_seen = resets
            self.sensors.reset()
        readings = self.sensors.measure({name: getattr(out, field)
                                         for name, (field, _) in SENSORS.items()})
        values = {SENSORS[name][0]: float('nan') if v is None else v
                  for name, v in readings.items()}
        missing = {SENSORS[name][0] for name, v in readings.items() if v is None}
        return dataclasses.replace(out, **values), missing


def _pressure_builder(name, field):
    """Return the builder of the pressure/<name> message, from the Outputs ``field``."""
    return lambda out, t: msgs.pressure(getattr(out, field), t, name)
