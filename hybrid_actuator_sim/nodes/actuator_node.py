"""
actuator_node: the simulated actuator as a ROS 2 node (see INTERFACE.md).

The plant runs in its own process (:mod:`hybrid_actuator_sim.plant`), on wall-clock
deadlines, and shares its tick records with this one. This process does ROS only: it maps
messages and parameters to validated commands for the plant, and the plant's records to
messages (:class:`~._tick_publisher.TickPublisher`). A busy ROS side delays messages, which
go out late with their true stamps and a measured latency; it never stops the plant.
"""

import math
import sys
import threading
import time

from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from std_msgs.msg import Float64, Int8
from std_srvs.srv import Trigger
from diagnostic_msgs.msg import DiagnosticArray

from ..integrators import METHODS
from ..model.parameters import load_preset
from ..plant import CLOCK_MODES, PlantProcess, PlantSpec
from ..plant.priority import raise_process_priority
from . import _messages as msgs
from ._declare import declare, declare_physics
from ._diagnostics import DiagnosticsWindow
from ._faults import PlantFaultParameters
from ._node_log import NO_LOG, NodeLog
from ._sensors import SensorFaultParameters, declare_sensors
from ._spin import exit_process, run_node
from ._tick_publisher import FLUSH_PUBLISH_S, TickPublisher

__all__ = ['ActuatorNode', 'main']

DIAGNOSTICS_PERIOD_S = 1.0  # wall seconds between /diagnostics messages
REFUSAL_LOG_PERIOD_S = 1.0  # wall seconds between log lines for one refused input
RESET_WAIT_S = 1.0  # wall seconds ~/reset waits for the plant to confirm


class ActuatorNode(Node):
    """Simulated hybrid electro-hydraulic actuator (node name ``hybrid_actuator``)."""

    def __init__(self, **kwargs):
        super().__init__('hybrid_actuator', **kwargs)
        self.finished = threading.Event()  # set when the plant dies: the run ends
        self.exit_code = 0
        self.log = self._open_log()  # before the plant: a bad path ends the start here
        self.log_summary = None  # the log's closing line, once closed
        self.plant = self._start_plant()
        facts = self.plant.facts
        self.limits = facts.limits
        self._start_commands = dict(self.plant.spec.commands)
        try:  # the start frequency, against the highest the step resolves
            self.limits.frequency(self._start_commands['frequency_hz'])
        except ValueError as exc:
            self.get_logger().error(f'parameter drive.frequency: {exc}; starting at 0 Hz')
            self._start_commands['frequency_hz'] = 0.0
            self.plant.command(frequency_hz=0.0)
        self._declare_resolved(facts)
        sensors = declare_sensors(self, facts)
        self._sensor_faults = SensorFaultParameters(self, sensors)
        self._plant_faults = PlantFaultParameters(self, self.plant,
                                                  METHODS[facts.method].supports_faults)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._last_refusal = {}
        self._ticks = TickPublisher(self, self.plant, self._clock_mode,
                                    self.limits.has_directional_valve, self._on_plant_exit,
                                    self._sensor_faults, self.log)
        self._pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_subscription(Float64, 'drive/frequency', self._on_frequency, 10)
        self.create_subscription(Float64, 'drive/amplitude', self._on_amplitude, 10)
        self.create_subscription(Float64, 'load/force', self._on_force, 10)
        self.create_subscription(Float64, 'valve/return', self._on_return_valve, 10)
        self.create_subscription(Int8, 'valve/direction', self._on_direction, 10)
        self.create_service(Trigger, '~/reset', self._on_reset)
        self._diagnostics = DiagnosticsWindow(self.plant, self._ticks, self.log,
                                              self._plant_faults, self._clock_mode,
                                              self.get_logger())
        self._diag_timer = self.create_timer(DIAGNOSTICS_PERIOD_S, self._on_diagnostics)
        if facts.priority_note:
            self.get_logger().warning(facts.priority_note)

    def begin(self):
        """
        Start the plant's clock and the tick publisher (run_node, once set-up is frozen).

        Not in ``__init__``: run_node's full collection holds the GIL for 40-50 ms in this
        process, and under a running plant it was the first second's publish latency
        (38 ms). The node runs nothing until this is called.
        """
        facts = self.plant.facts
        self.log.start()
        self.plant.start()
        self._ticks.start()
        if self._clock_mode == 'wall':  # every thread of ours (DDS too), one below the plant
            note = raise_process_priority(max(self.plant.spec.realtime_priority - 1, 0))
            if note:
                self.get_logger().warning(note)
        overload = self.plant.spec.overload_step_s
        self.get_logger().info(
            f'{self._preset}: {facts.method} at {facts.step_s:g} s'
            + (f' ({overload:g} s on a host too slow for it)' if overload else '')
            + f', lumps {facts.lumps}, '
            f'{1.0 / facts.tick_s:g} Hz, clock {self._clock_mode}, plant process '
            f'{self.plant.pid}; publish drive/frequency [Hz] and drive/amplitude [0..1]'
            + (f'; logging to {self.log.path}' if self.log.path else ''))

    @property
    def unsent_at_exit(self):
        """Return how many committed records the exit had no time left to publish."""
        return self._ticks.unsent_at_exit

    @property
    def refused(self):
        """Return the publishes the middleware refused, by topic (the tick publisher's count)."""
        return self._ticks.refused

    @property
    def published(self):
        """Return the messages sent, by resolved topic name."""
        return self._ticks.published

    # --- construction ---------------------------------------------------------------
    def _open_log(self):
        output = declare(self, 'log.output', '', "the node's own MCAP log of every message it "
                         'publishes and receives (no recorder, no DDS); empty: none',
                         read_only=True)
        overwrite = declare(self, 'log.overwrite', False, 'replace an existing log.output; '
                            'false: write <name>_<n>.mcap beside it instead', read_only=True)
        return NodeLog(self, output, overwrite) if output else NO_LOG

    def _start_plant(self):
        """Declare the run's parameters, start its plant process (falling back if refused)."""
        spec = self._plant_spec()
        try:
            return PlantProcess(spec)
        except ValueError as exc:
            # E.g. a publish_rate whose tick is no whole number of steps: fall back to what
            # always works, and say so.
            self.get_logger().error(f'integrator: {exc}; using staggered at its real-time step '
                                    'and publish_rate 1000 Hz, no overload step')
            return PlantProcess(PlantSpec(**{**spec.__dict__, 'method': 'staggered',
                                             'step_s': 0.0, 'tick_s': 1e-3,
                                             'overload_step_s': 0.0}))

    def _declare_resolved(self, facts):
        """Serve what the plant resolved (read-only, no override): logs and replays read it."""
        from rcl_interfaces.msg import ParameterDescriptor

        for name, value, text in (
                ('integrator.step_in_use', float(facts.step_s),
                 'the step the plant integrates with [s] (integrator.step resolved)'),
                ('integrator.lumps_in_use', [int(n) for n in facts.lumps],
                 'line lumps the plant runs with (port, tube, exit, return)')):
            self.declare_parameter(name, value, ParameterDescriptor(
                description=text, read_only=True), ignore_override=True)

    def _plant_spec(self):
        self._preset = declare(self, 'preset', 'pmn_pt', 'physical parameter set: a name '
                               'from config/presets or a YAML path', read_only=True)
        try:
            base = load_preset(self._preset)
        except (ValueError, FileNotFoundError) as exc:
            self.get_logger().error(f'preset: {exc}; using pmn_pt')
            self._preset, base = 'pmn_pt', load_preset('pmn_pt')
        overrides = declare_physics(self, base)
        try:
            params = base.with_overrides(**overrides)
        except ValueError as exc:
            self.get_logger().error(f'physics: {exc}; using the preset {self._preset} as is')
            params = base
        method = declare(self, 'integrator.method', 'staggered', 'integration method',
                         read_only=True, constraints=' or '.join(sorted(METHODS)))
        if method not in METHODS:
            self.get_logger().error(f'integrator.method = {method!r}: allowed '
                                    f'{", ".join(sorted(METHODS))}; using staggered')
            method = 'staggered'
        step = declare(self, 'integrator.step', 0.0, "integrator step [s]; 0: the preset's "
                       'real-time step (10 us PMN, 6.25 us Terfenol-D, 5-8 us the stiff oils)',
                       0.0, 2e-5, read_only=True)
        overload = declare(self, 'integrator.overload_step', 0.0, 'a coarser step [s] the '
                           'plant takes while the host is too slow for integrator.step, '
                           'rather than drop ticks; 0: none (README, "The plant keeps real time")',
                           0.0, 2e-5, read_only=True)
        overload_load = declare(self, 'integrator.overload_load', PlantSpec.overload_load,
                                "the plant's mean load (compute time over the tick) past "
                                'which it takes the overload step', 0.01, 1.0,
                                read_only=True)
        lumps = declare(self, 'integrator.lumps', 'realtime', "line lumps: 'realtime' (what "
                        "the step affords) or 'preset'", read_only=True,
                        constraints="'realtime' or 'preset'")
        rate = declare(self, 'publish_rate', 1000.0, 'ticks and state messages per second '
                       'of simulation time [Hz]', 1.0, 10000.0, read_only=True)
        trace_rate = declare(self, 'trace.rate', 20000.0, 'sample rate of the high-rate '
                             'trace topic [Hz]; 0 turns it off', 0.0, 1e6, read_only=True)
        self._clock_mode = declare(self, 'clock_mode', 'wall',
                                   "'wall': paced to the wall clock; 'sim': free-running on "
                                   'simulation time, publishing /clock every tick',
                                   read_only=True, constraints="'wall' or 'sim'")
        if self._clock_mode not in CLOCK_MODES:
            self.get_logger().error(f"clock_mode = {self._clock_mode!r}: allowed 'wall' or "
                                    "'sim'; using 'wall'")
            self._clock_mode = 'wall'
        max_catchup = declare(self, 'max_catchup_ticks', PlantSpec.max_catchup_ticks,
                              'ticks the plant may fall behind the wall clock before it '
                              'drops them', 1, 10000, read_only=True)
        ring = declare(self, 'plant.ring_duration', PlantSpec.ring_duration_s, 'plant time '
                       'the shared ring holds while the ROS side stalls [s]; a longer stall '
                       'loses messages', 0.1, 60.0, read_only=True)
        priority = declare(self, 'realtime_priority', 0, 'plant process scheduling: 0 '
                           'normal, 1-99 SCHED_FIFO at that priority (nice -10 where not '
                           'permitted), the CPUs kept out of deep idle while it runs',
                           0, 99, read_only=True)
        mass = declare(self, 'load.mass', 0.0, 'hung load mass m_L [kg]: adds to the moving '
                       'mass and m_L g to the force', 0.0, 1000.0)
        frequency = declare(self, 'drive.frequency', 0.0, 'start pumping frequency [Hz], 0 '
                            'stops the drive (drive/frequency commands it after)', 0.0, 1e4)
        amplitude = declare(self, 'drive.amplitude', 0.0, 'start drive amplitude, fraction '
                            'of the rated drive (drive/amplitude commands it after)', 0.0, 1.0)
        commands = dict(frequency_hz=frequency, amplitude=amplitude, external_force_n=0.0,
                        load_mass_kg=mass, return_valve=0.0, direction=1.0)
        return PlantSpec(params, method=method, step_s=step, lumps=lumps, tick_s=1.0 / rate,
                         trace_rate_hz=trace_rate, clock_mode=self._clock_mode,
                         max_catchup_ticks=max_catchup, ring_duration_s=ring,
                         realtime_priority=priority, overload_step_s=overload,
                         overload_load=overload_load, commands=commands)

    # --- callbacks ------------------------------------------------------------------
    def _on_set_parameters(self, params):
        checks = {'drive.frequency': ('frequency_hz', self.limits.frequency),
                  'drive.amplitude': ('amplitude', self.limits.amplitude),
                  'load.mass': ('load_mass_kg', self.limits.load_mass)}
        for faults in (self._plant_faults, self._sensor_faults):
            refused = faults.apply(params)
            if refused is not None:
                return refused
        changes = {}
        for p in params:
            if p.name in checks:
                field, check = checks[p.name]
                try:
                    changes[field] = check(p.value)
                except (ValueError, TypeError) as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
        if changes:
            self.plant.command(**changes)
        return SetParametersResult(successful=True)

    def _command(self, topic, field, check, msg):
        self.log.received(topic, msg)  # the input as received, taken or refused
        try:
            self.plant.command(**{field: check(msg.data)})
        except ValueError as exc:
            # One line per topic per second, so a flood on one input hides no other.
            now = time.monotonic()
            if now - self._last_refusal.get(topic, -math.inf) >= REFUSAL_LOG_PERIOD_S:
                self._last_refusal[topic] = now
                self.get_logger().error(f'refused: {exc}; keeping the last good command')

    def _on_frequency(self, msg):
        self._command('drive/frequency', 'frequency_hz', self.limits.frequency, msg)

    def _on_amplitude(self, msg):
        self._command('drive/amplitude', 'amplitude', self.limits.amplitude, msg)

    def _on_force(self, msg):
        self._command('load/force', 'external_force_n', self.limits.force, msg)

    def _on_return_valve(self, msg):
        self._command('valve/return', 'return_valve', self.limits.return_valve, msg)

    def _on_direction(self, msg):
        self._command('valve/direction', 'direction', self.limits.direction, msg)

    def _on_reset(self, request, response):
        note = ''
        rec = self._ticks.latest
        if rec is not None and rec[self.plant.facts.layout.column('healthy')] != 1.0:
            # It diverged under the commands in effect: they would diverge it again.
            self.plant.command(**self._start_commands)
            note = '; commands back to their start values (the last ones diverged)'
        request_number = self.plant.request_reset()
        end = time.monotonic() + RESET_WAIT_S
        while (t := self.plant.reset_time(request_number)) is None and time.monotonic() < end:
            time.sleep(self.plant.facts.tick_s / 4)
        response.success = t is not None
        response.message = (f'reset to the rest state at t = {t:.6f} s{note}' if t is not None
                            else f'the plant did not confirm the reset within '
                            f'{RESET_WAIT_S:g} s')
        return response

    def _on_plant_exit(self):
        """Report the plant process dying under us (called from the publisher thread)."""
        self.exit_code = 1
        text = f'the plant process exited unexpectedly (exit code {self.plant.stop()})'
        self.get_logger().error(f'{text}; stopping the node')
        self._publish_diagnostics(msgs.ERROR, text)
        self.finished.set()

    def _on_diagnostics(self):
        if self._ticks.latest is not None and not self.finished.is_set():
            self._publish_diagnostics(*self._diagnostics.take())

    def _publish_diagnostics(self, level, text, values=None):
        sim_t = self._ticks.latest[self.plant.facts.layout.column('t')] \
            if self._ticks.latest is not None else 0.0
        stamp = msgs.stamp(sim_t)
        msg = msgs.diagnostics(stamp, level, text, values or {'plant_pid': self.plant.pid})
        self.log.write(self._pub_diag.topic_name, msg, stamp.sec * 1_000_000_000 + stamp.nanosec)
        self._pub_diag.publish(msg)

    def close(self):
        """Stop the plant, publish what it committed, release it (run_node calls this)."""
        self._ticks.stop()
        self.plant.stop()
        self._ticks.flush()
        self.plant.close()
        self.log_summary = self.log.close(self.plant.lost + self.unsent_at_exit)


def main(args=None, node_class=None):
    """
    Run the actuator node until Ctrl-C or SIGTERM; exit 1 if its plant process died.

    ``node_class``: an ActuatorNode subclass to run instead (the tests' stalling node).
    """
    node = run_node(node_class or ActuatorNode, args)
    counts = ', '.join(f'{t} {n}' for t, n in sorted(node.published.items()))
    refused = ', '.join(f'{t} {n}' for t, n in sorted(node.refused.items()))
    unsent = node.unsent_at_exit
    print(f'actuator_node: published {counts}; plant lost {node.plant.lost} records'
          + (f'; refused by the middleware: {refused}' if refused else '')
          + (f'; {unsent} records not published: the middleware held the exit past '
             f'{FLUSH_PUBLISH_S:g} s' if unsent else ''), file=sys.stderr)
    if node.log_summary:
        print(f'actuator_node: {node.log_summary}' + (
            f'\nreview it with: hybrid-actuator-report {node.log.path} --plots plots'
            if node.log.failure is None else ''), file=sys.stderr)
    exit_process(node.exit_code)


if __name__ == '__main__':  # pragma: no cover
    sys.exit(main())
