"""
The node's pre-serialized state messages are the messages its builders make.

The node publishes joint_states, valves, the pressures and trace as CDR bytes refilled in
place (``nodes/_wire.py``). A subscriber must get exactly what ``publish(msg)`` of the
builder's message would have sent: here the bytes are deserialized by rclpy and compared
field by field with the builder's message, for random values, stamps and row counts.
(Byte for byte they may differ in CDR's alignment padding, which rmw leaves uninitialised.)
"""

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from builtin_interfaces.msg import Time  # noqa: E402
from rclpy.serialization import deserialize_message  # noqa: E402
from sensor_msgs.msg import FluidPressure, JointState  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402

from hybrid_actuator_sim.nodes import _messages as msgs  # noqa: E402
from hybrid_actuator_sim.nodes._tick_publisher import (  # noqa: E402
    PRESSURE_TOPICS, _pressure_builder)
from hybrid_actuator_sim.nodes._wire import OutputsMessage, TraceMessage  # noqa: E402
from hybrid_actuator_sim.simulator import OUTPUT_FIELDS, TRACE_SIGNALS, Outputs  # noqa: E402

BUILDERS = {
    'joint_states': (msgs.joint_states, JointState),
    'valves': (lambda out, t: msgs.valves(out, t, False), JointState),
    'valves (directional)': (lambda out, t: msgs.valves(out, t, True), JointState),
    **{f'pressure/{name}': (_pressure_builder(name, field), FluidPressure)
       for name, field in PRESSURE_TOPICS.items()},
}


def _random_outputs(rng):
    scale = 10.0 ** rng.integers(-9, 8, size=len(OUTPUT_FIELDS))
    return Outputs(**{name: float(v) for name, v in
                      zip(OUTPUT_FIELDS, rng.standard_normal(len(OUTPUT_FIELDS)) * scale)})


@pytest.mark.parametrize('topic', BUILDERS)
def test_a_refilled_message_is_the_builders_message(topic):
    build, msg_type = BUILDERS[topic]
    wire = OutputsMessage(build)
    rng = np.random.default_rng(7)
    for _ in range(200):
        out = _random_outputs(rng)
        sec, nanosec = int(rng.integers(0, 2**31 - 1)), int(rng.integers(0, 10**9))
        got = deserialize_message(wire.message(sec, nanosec, out), msg_type)
        assert got == build(out, Time(sec=sec, nanosec=nanosec))


def test_each_message_carries_the_outputs_the_interface_names():
    """INTERFACE.md's mapping, written out here, against what the bytes were found to hold."""
    assert set(OutputsMessage(msgs.joint_states).fields) == {
        'shaft_position', 'piston_position', 'shaft_velocity', 'piston_velocity',
        'hydraulic_force', 'material_force'}
    assert set(OutputsMessage(BUILDERS['valves (directional)'][0]).fields) == {
        'r_out', 'r_in', 'return_valve', 'directional_valve', 'rdot_out', 'rdot_in',
        'return_valve_rate', 'directional_valve_rate'}
    assert OutputsMessage(BUILDERS['pressure/manifold'][0]).fields == ('P_h',)


@pytest.mark.parametrize('n_rows', [1, 20, 57])
def test_a_refilled_trace_is_the_builders_trace(n_rows):
    wire = TraceMessage(n_rows)
    rng = np.random.default_rng(n_rows)
    for _ in range(20):
        rows = rng.standard_normal((n_rows, len(TRACE_SIGNALS))) * 1e6
        got = deserialize_message(wire.message(rows), Float64MultiArray)
        assert got == msgs.trace(rows)
        assert np.array_equal(np.asarray(got.data).reshape(n_rows, -1), rows)


def test_a_stamp_is_the_time_rounded_to_the_nanosecond_with_its_carry():
    """
    1.9999999999999998 s, the double just below 2 s, is stamped 2 s and 0 ns.

    The seconds were taken first and the fraction rounded alone, so its 1e9 ns wrapped to 0
    and the stamp went back a whole second (1 s, 0 ns): a log with a tick out of order,
    once time was a sum of ticks (a plant halted after it diverged).
    """
    t = float(np.nextafter(2.0, 0.0))
    assert t < 2.0
    assert msgs.stamp_parts(t) == (2, 0)
    assert msgs.stamp_parts(0.9450000000000001) == (0, 945_000_000)
    assert msgs.stamp_parts(3600.0 + 1e-3 * 17) == (3600, 17_000_000)
    stamp = msgs.stamp(t)
    assert (stamp.sec, stamp.nanosec) == (2, 0)
