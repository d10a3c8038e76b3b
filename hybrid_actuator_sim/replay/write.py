"""
Write a replay as a log with the node's own topics and messages (needs the ROS messages).

The messages are built by the node's builders (:mod:`hybrid_actuator_sim.nodes._messages`)
and serialized by rclpy, so a replay's log reads exactly like a recorded one: the report,
the replay and the calibration take it as they take the node's.
"""

from ..logs.record import PRESET_ATTACHMENT, RECORD_NAME
from ..logs.schemas import message_definition
from ..logs.writer import McapLogWriter

__all__ = ['ReplayLog', 'write_runs_from_rest']

_TOPICS = {'/joint_states': 'sensor_msgs/msg/JointState',
           '/valves': 'sensor_msgs/msg/JointState',
           '/commands': 'sensor_msgs/msg/JointState',
           '/faults': 'diagnostic_msgs/msg/DiagnosticArray',
           '/pressure/chamber': 'sensor_msgs/msg/FluidPressure',
           '/pressure/manifold': 'sensor_msgs/msg/FluidPressure',
           '/pressure/return': 'sensor_msgs/msg/FluidPressure',
           '/pressure/accumulator': 'sensor_msgs/msg/FluidPressure',
           '/trace': 'std_msgs/msg/Float64MultiArray'}
_PRESSURES = {'chamber': 'P_ch', 'manifold': 'P_h', 'return': 'P_l', 'accumulator': 'P_acc'}


class ReplayLog:
    """A :func:`~.run.replay` sink writing every tick to ``path`` as the node would."""

    def __init__(self, path, record=None, preset_yaml=None):
        try:
            from rclpy.serialization import serialize_message

            from ..nodes import _messages
        except ImportError as exc:
            raise RuntimeError(f'--out needs the ROS 2 message packages ({exc}); install '
                               "the 'ros' extra or source a ROS 2 install") from None
        self._serialize, self._msgs = serialize_message, _messages
        self.writer = McapLogWriter(path, overwrite=True)
        for topic, type_name in _TOPICS.items():
            self.writer.add_topic(topic, type_name, message_definition(type_name))
        if record:
            self.writer.set_metadata(RECORD_NAME, record)
        if preset_yaml:
            self.writer.set_attachment(PRESET_ATTACHMENT, 'application/yaml', preset_yaml)

    def __call__(self, sim, rows, changed, resets, faults=None):
        m = self._msgs
        out = sim.outputs()
        t = m.stamp(out.t)
        ns = t.sec * 1_000_000_000 + t.nanosec

        def put(topic, msg):
            self.writer.write(topic, self._serialize(msg), ns, ns)

        put('/joint_states', m.joint_states(out, t))
        if changed:
            put('/commands', m.commands(sim.commands, t, resets, sim.step_s))
        if faults is not None:  # the FaultState taken at this tick
            put('/faults', m.faults(faults.plant, faults.sensors, t))
        put('/valves', m.valves(out, t, sim.derived.layout.has_directional_valve))
        for name, field in _PRESSURES.items():
            put(f'/pressure/{name}', m.pressure(getattr(out, field), t, name))
        if rows is not None and len(rows):
            put('/trace', m.trace(rows))

    def close(self):
        """Finish the file."""
        self.writer.finish()


def write_runs_from_rest(path, params, conditions, seconds=0.1, tick_s=1e-3):
    """
    Write a node-format log of runs from rest, one per condition: a log made without hardware.

    Each (frequency [Hz], hung load [kg]) of ``conditions`` runs at full drive for
    ``seconds`` after a reset, as a calibration from a log wants its segments.
    """
    from .run import LoggedRun, replay

    run = LoggedRun(params=params, tick_s=tick_s, start_commands={})
    events, k = {}, 1
    for i, (f, m) in enumerate(conditions):
        events[k] = ({'frequency_hz': f, 'amplitude': 1.0, 'load_mass_kg': m}, i + 1)
        k += int(round(seconds / tick_s))
    sink = ReplayLog(path)
    replay(run, events, k - 1, sink=sink)
    sink.close()
