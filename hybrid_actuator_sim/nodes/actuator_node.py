"""
actuator_node: the simulated actuator as a ROS 2 node (see INTERFACE.md).

The node maps messages and parameters to :class:`~hybrid_actuator_sim.simulator.
ActuatorSimulator` and its outputs back to messages; pacing is
:class:`~hybrid_actuator_sim.pacing.WallClockPacer`. Nothing else happens here.
"""

import collections
import math
import sys
import time

import rclpy
from rclpy.node import Node
from rcl_interfaces.msg import SetParametersResult
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64, Float64MultiArray, Int8
from std_srvs.srv import Trigger
from diagnostic_msgs.msg import DiagnosticArray

from ..integrators import METHODS
from ..model.parameters import load_preset
from ..pacing import WallClockPacer
from ..simulator import ActuatorSimulator
from . import _messages as msgs
from ._declare import declare, declare_physics
from ._spin import quiet_interrupts, spin_until_shutdown
from ._topics import STATE_QOS

__all__ = ['ActuatorNode', 'main']

DIAGNOSTICS_PERIOD_S = 1.0  # wall seconds between /diagnostics messages
REFUSAL_LOG_PERIOD_S = 1.0  # wall seconds between log lines for one refused input
MAX_CALLBACK_HZ = 500.0  # wall-clock timer callbacks per second, at most


class ActuatorNode(Node):
    """Simulated hybrid electro-hydraulic actuator (node name ``hybrid_actuator``)."""

    def __init__(self, **kwargs):
        super().__init__('hybrid_actuator', **kwargs)
        self.simulator = self._build_simulator()
        self._clock_mode = declare(self, 'clock_mode', 'wall',
                                   "'wall': paced to the wall clock; 'sim': free-running on "
                                   'simulation time, publishing /clock every tick',
                                   read_only=True, constraints="'wall' or 'sim'")
        if self._clock_mode not in ('wall', 'sim'):
            self.get_logger().error(f"clock_mode = {self._clock_mode!r}: allowed 'wall' or "
                                    "'sim'; using 'wall'")
            self._clock_mode = 'wall'
        max_catchup = declare(self, 'max_catchup_ticks', 50, 'ticks run back to back to '
                              'catch up before the backlog is dropped', 1, 10000,
                              read_only=True)
        # rclpy's cost per timer callback is a large share of a 1 ms tick, so the timer fires
        # at most MAX_CALLBACK_HZ and each call runs the ticks that are due (stamps exact).
        callback_hz = min(self._rate, MAX_CALLBACK_HZ)
        self._pacer = WallClockPacer(self._rate, max_catchup,
                                     ticks_per_call=int(round(self._rate / callback_hz)))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._last_refusal = {}
        self.published = collections.Counter()  # messages sent, by resolved topic name

        self._pub_joints = self.create_publisher(JointState, 'joint_states', STATE_QOS)
        self._pub_valves = self.create_publisher(JointState, 'valves', STATE_QOS)
        # The commands in effect, stamped with the tick that applied them (on change).
        self._pub_commands = self.create_publisher(JointState, 'commands', STATE_QOS)
        self._applied = None
        self._pub_p = {name: self.create_publisher(FluidPressure, f'pressure/{name}', STATE_QOS)
                       for name in ('chamber', 'manifold', 'return', 'accumulator')}
        self._pub_trace = self.create_publisher(Float64MultiArray, 'trace', STATE_QOS) \
            if self.simulator.trace_every else None
        self._pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self._pub_clock = self.create_publisher(Clock, '/clock', 10) \
            if self._clock_mode == 'sim' else None

        self.create_subscription(Float64, 'drive/frequency', self._on_frequency, 10)
        self.create_subscription(Float64, 'drive/amplitude', self._on_amplitude, 10)
        self.create_subscription(Float64, 'load/force', self._on_force, 10)
        self.create_subscription(Float64, 'valve/return', self._on_return_valve, 10)
        self.create_subscription(Int8, 'valve/direction', self._on_direction, 10)
        self.create_service(Trigger, '~/reset', self._on_reset)

        period = 1.0 / callback_hz if self._clock_mode == 'wall' else 0.0
        self._tick_timer = self.create_timer(period, self._on_tick)
        self._window = (time.monotonic(), self.simulator.t, 0)  # wall, sim time, dropped
        self._diag_timer = self.create_timer(DIAGNOSTICS_PERIOD_S, self._on_diagnostics)
        self.get_logger().info(
            f'{self._preset}: {self.simulator.method} at {self.simulator.step_s:g} s, lumps '
            f'{self.simulator.derived.layout.lumps}, {self._rate:g} Hz, clock '
            f'{self._clock_mode}; publish drive/frequency [Hz] and drive/amplitude [0..1]')

    # --- construction ---------------------------------------------------------------
    def _build_simulator(self):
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
                       'real-time step (10 us PMN sets, 5 us Terfenol-D)', 0.0, 2e-5,
                       read_only=True)
        lumps = declare(self, 'integrator.lumps', 'realtime', "line lumps: 'realtime' (what "
                        "the step affords) or 'preset'", read_only=True,
                        constraints="'realtime' or 'preset'")
        self._rate = declare(self, 'publish_rate', 1000.0, 'ticks and state messages per '
                             'second of simulation time [Hz]', 1.0, 10000.0, read_only=True)
        trace_rate = declare(self, 'trace.rate', 20000.0, 'sample rate of the high-rate '
                             'trace topic [Hz]; 0 turns it off', 0.0, 1e6, read_only=True)
        kwargs = dict(method=method, step_s=step or None, tick_s=1.0 / self._rate,
                      trace_rate_hz=trace_rate)
        try:
            sim = ActuatorSimulator(params, lumps=lumps, **kwargs)
        except ValueError as exc:
            # E.g. a publish_rate whose tick is no whole number of steps: fall back to what
            # always works, and say so.
            self.get_logger().error(f'integrator: {exc}; using staggered at its real-time step '
                                    'and publish_rate 1000 Hz')
            self._rate = 1000.0
            kwargs.update(method='staggered', step_s=None, tick_s=1e-3)
            sim = ActuatorSimulator(params, **kwargs)
        sim.set_load_mass(declare(self, 'load.mass', 0.0, 'hung load mass m_L [kg]: adds to '
                                  'the moving mass and m_L g to the force', 0.0, 1000.0))
        self._initial = (declare(self, 'drive.frequency', 0.0, 'pumping frequency [Hz], 0 '
                                 'stops the drive', 0.0, sim.max_frequency_hz),
                         declare(self, 'drive.amplitude', 0.0, 'drive amplitude, fraction of '
                                 'the rated drive', 0.0, 1.0))
        sim.set_frequency(self._initial[0])
        sim.set_amplitude(self._initial[1])
        return sim

    # --- callbacks ------------------------------------------------------------------
    def _on_set_parameters(self, params):
        setters = {'drive.frequency': self.simulator.set_frequency,
                   'drive.amplitude': self.simulator.set_amplitude,
                   'load.mass': self.simulator.set_load_mass}
        for p in params:
            if p.name in setters:
                try:
                    setters[p.name](p.value)
                except (ValueError, TypeError) as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _command(self, topic, setter, msg):
        try:
            setter(msg.data)
        except ValueError as exc:
            # One line per topic per second, so a flood on one input hides no other.
            now = time.monotonic()
            if now - self._last_refusal.get(topic, -math.inf) >= REFUSAL_LOG_PERIOD_S:
                self._last_refusal[topic] = now
                self.get_logger().error(f'refused: {exc}; keeping the last good command')

    def _on_frequency(self, msg):
        self._command('drive/frequency', self.simulator.set_frequency, msg)

    def _on_amplitude(self, msg):
        self._command('drive/amplitude', self.simulator.set_amplitude, msg)

    def _on_force(self, msg):
        self._command('load/force', self.simulator.set_force, msg)

    def _on_return_valve(self, msg):
        self._command('valve/return', self.simulator.set_return_valve, msg)

    def _on_direction(self, msg):
        self._command('valve/direction', self.simulator.set_direction, msg)

    def _on_reset(self, request, response):
        self.simulator.reset()
        response.success = True
        response.message = f'reset to the rest state at t = {self.simulator.t:.6f} s'
        return response

    def _on_tick(self):
        n = self._pacer.due(time.monotonic()) if self._clock_mode == 'wall' else 1
        for _ in range(n):
            healthy = self.simulator.healthy
            rows = self.simulator.tick()
            if healthy and not self.simulator.healthy:
                self.get_logger().error(f'integration diverged: {self.simulator.last_error};'
                                        ' drive stopped, call ~/reset')
            self._publish(rows)

    def _send(self, publisher, msg):
        publisher.publish(msg)
        self.published[publisher.topic_name] += 1  # only what really went out

    def _publish(self, rows):
        out = self.simulator.outputs()
        t = msgs.stamp(out.t)
        if self._pub_clock is not None:
            self._send(self._pub_clock, Clock(clock=t))
        self._send(self._pub_joints, msgs.joint_states(out, t))
        if self.simulator.commands is not self._applied:
            self._applied = self.simulator.commands
            self._send(self._pub_commands, msgs.commands(self._applied, t))
        self._send(self._pub_valves,
                   msgs.valves(out, t, self.simulator.has_directional_valve))
        for name, value in (('chamber', out.P_ch), ('manifold', out.P_h),
                            ('return', out.P_l), ('accumulator', out.P_acc)):
            self._send(self._pub_p[name], msgs.pressure(value, t, name))
        if self._pub_trace is not None and rows is not None:
            self._send(self._pub_trace, msgs.trace(rows))

    def _on_diagnostics(self):
        wall, sim_t, dropped = time.monotonic(), self.simulator.t, self._pacer.slipped
        rtf = (sim_t - self._window[1]) / max(wall - self._window[0], 1e-9)
        dropped_now = dropped - self._window[2]
        self._window = (wall, sim_t, dropped)
        sim = self.simulator
        balance = sim.mass_balance_error
        peaks = sim.take_peak_pressures()
        level, text = msgs.diagnostic_level(
            healthy=sim.healthy, error=sim.last_error, dropped_in_window=dropped_now,
            mass_balance_error=balance, mass_balance_limit=sim.mass_balance_limit,
            peaks=peaks, rating=sim.derived.P_rated)
        values = {'real_time_factor': f'{rtf:.3f}', 'clock_mode': self._clock_mode,
                  'method': sim.method, 'step_s': f'{sim.step_s:g}',
                  'substeps_per_tick': sim.steps_per_tick, 'ticks': sim.ticks,
                  'overruns': self._pacer.overruns, 'dropped_ticks': dropped,
                  'dropped_ticks_window': dropped_now,
                  'mass_balance_error': f'{balance:.3e}',
                  'pressure_rating_pa': f'{sim.derived.P_rated:.6g}',
                  **{f'peak_{name}_pa': f'{value:.6g}' for name, value in peaks.items()},
                  'integrator_status': sim.integrator.status,
                  'simulation_time_s': f'{sim_t:.6f}'}
        self._pub_diag.publish(msgs.diagnostics(msgs.stamp(sim_t), level, text, values))


def main(args=None):
    """Run the actuator node until shutdown (Ctrl-C or SIGTERM)."""
    node = None
    quiet_interrupts()  # counts and files stay exact at Ctrl-C
    try:
        with rclpy.init(args=args):
            node = ActuatorNode()
            spin_until_shutdown(node)
    except KeyboardInterrupt:
        pass
    if node is not None:  # the context is gone after SIGINT: plain stderr
        counts = ', '.join(f'{t} {n}' for t, n in sorted(node.published.items()))
        print(f'actuator_node: published {counts}; last tick at t = {node.simulator.t:.6f} s',
              file=sys.stderr)
    return 0


if __name__ == '__main__':  # pragma: no cover
    main()
