"""
``hybrid-actuator-command``: send commands, and set faults, on a running actuator_node.

For machines without the ``ros2`` CLI (a pip install): publishes each given command once,
after its subscriber is matched, so the first message is not lost; ``--fault`` sets the
node's ``fault.*`` parameters through its parameter service, as ``ros2 param set`` does.
Then it waits for the node's ``commands`` to show each value in effect, and says so; a
command the node refused (out of range) is named with the node's own reason, from its
log on ``/rosout``, and the exit code is 1.
"""

import argparse
import sys
import time

import rclpy
from rcl_interfaces.msg import Log, Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Int8

from ..cli.common import finite_float, non_negative_float, unit_float
from ..logs.review import INPUT_COMMANDS
from ._topics import COMMANDS_QOS

__all__ = ['build_parser', 'main']


def fault_setting(text):
    """Parse ``NAME=VALUE`` of ``--fault`` into ('fault.NAME', value: float or str)."""
    name, sep, value = text.partition('=')
    if not sep or not name.strip() or not value.strip():
        raise argparse.ArgumentTypeError(f'{text!r}: expected NAME=VALUE, e.g. '
                                         'discharge_reed=leaky')
    name = name.strip()
    name = name if name.startswith('fault.') else f'fault.{name}'
    try:
        return name, float(value)
    except ValueError:
        return name, value.strip()


def build_parser():
    """Return the argument parser of ``hybrid-actuator-command``."""
    p = argparse.ArgumentParser(
        prog='hybrid-actuator-command', description='Publish drive/amplitude, '
        'drive/frequency, load/force, valve/return and valve/direction to actuator_node '
        '(in this order).',
        epilog='example: hybrid-actuator-command --amplitude 1 --frequency 600\n'
               '         hybrid-actuator-command --frequency 0        # stop pumping\n'
               '         hybrid-actuator-command --fault discharge_reed=leaky '
               '--fault reed_leak_diameter=3e-4',
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--frequency', type=non_negative_float, metavar='HZ',
                   help='pumping frequency [Hz], 0 stops the drive')
    p.add_argument('--amplitude', type=unit_float, help='drive amplitude, 0..1')
    p.add_argument('--force', type=finite_float, metavar='N',
                   help='external force on the shaft [N], positive opposes extension')
    p.add_argument('--return-valve', type=unit_float, metavar='OPENING',
                   help='return valve opening 0..1 (retracts the shaft under a load)')
    p.add_argument('--direction', type=int, choices=(1, -1), metavar='{1,-1}',
                   help='directional valve: 1 extend, -1 retract (presets with a '
                   'directional valve only)')
    p.add_argument('--fault', type=fault_setting, action='append', default=[],
                   metavar='NAME=VALUE', help='set the node parameter fault.NAME (repeat '
                   'for several; ok or 0 clears one; sensor.shaft_position=stuck for a '
                   'sensor): docs/FAULTS.md')
    p.add_argument('--namespace', default='', help='namespace of the actuator node')
    p.add_argument('--timeout', type=float, default=10.0, metavar='SECONDS',
                   help='how long to wait for the node (default: %(default)s)')
    return p


#: How long the node may take to show a command in effect [s]: its next tick, and the
#: message's way back on a busy host.
CONFIRM_S = 3.0


class _Watch:
    """The node's latest ``commands``, and its refusals on ``/rosout`` since we started."""

    def __init__(self, node):
        self.applied = None
        self.refusals = []
        self._since = node.get_clock().now().nanoseconds
        node.create_subscription(JointState, 'commands', self._on_commands, COMMANDS_QOS)
        node.create_subscription(Log, '/rosout', self._on_log, QoSProfile(
            depth=100, reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL))

    def _on_commands(self, msg):
        self.applied = dict(zip(msg.name, msg.position))

    def _on_log(self, msg):
        stamp = msg.stamp.sec * 1_000_000_000 + msg.stamp.nanosec
        if msg.name.endswith('hybrid_actuator') and 'refused' in msg.msg and \
                stamp >= self._since:
            self.refusals.append(msg.msg)

    def in_effect(self, topic, value):
        return self.applied is not None and self.applied.get(INPUT_COMMANDS[topic]) == value


def _confirm(node, watch, sent):
    """Wait for each sent (topic, value) to be in effect; print each; return if all were."""
    end = time.monotonic() + CONFIRM_S
    while not all(watch.in_effect(t, v) for t, v in sent) and time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
    ok = True
    for topic, value in sent:
        name = node.resolve_topic_name(topic)
        if watch.in_effect(topic, value):
            print(f'{name} <- {value:g}: in effect')
            continue
        ok = False
        why = [r for r in watch.refusals if f'{topic} =' in r]
        print(f'{name} <- {value:g}: not in effect after {CONFIRM_S:g} s' +
              (f'; the node said: {why[-1]}' if why else ''), file=sys.stderr)
    return ok


def _all_matched(node, pub, topic):
    subs = node.get_subscriptions_info_by_topic(topic)
    return (any(s.node_name == 'hybrid_actuator' for s in subs)
            and pub.get_subscription_count() >= len(subs))


def main(argv=None):
    """Send the commands; return 0, or 1 if the node was not found or did not take one."""
    args = build_parser().parse_args(argv)
    commands = [(t, v, kind) for t, v, kind in (
        ('drive/amplitude', args.amplitude, Float64), ('drive/frequency', args.frequency, Float64),
        ('load/force', args.force, Float64), ('valve/return', args.return_valve, Float64),
        ('valve/direction', args.direction, Int8)) if v is not None]
    if not commands and not args.fault:
        build_parser().error('give at least one of --frequency, --amplitude, --force, '
                             '--return-valve, --direction, --fault')
    with rclpy.init():
        node = Node('actuator_command', namespace=args.namespace or None)
        if args.fault and not _set_faults(node, args.fault, args.timeout):
            return 1
        watch = _Watch(node)
        for topic, value, kind in commands:
            pub = node.create_publisher(kind, topic, 10)
            end = time.monotonic() + args.timeout
            name = node.resolve_topic_name(topic)
            # Publish once actuator_node's subscription, and every other one on the graph
            # (a recorder), is matched: the first matched alone may not be the node.
            while not _all_matched(node, pub, name):
                if time.monotonic() > end:
                    print(f'no subscriber on {node.resolve_topic_name(topic)} after '
                          f'{args.timeout:g} s: is actuator_node running (same '
                          'ROS_DOMAIN_ID)?', file=sys.stderr)
                    return 1
                rclpy.spin_once(node, timeout_sec=0.05)
            pub.publish(kind(data=value))
        ok = _confirm(node, watch, [(t, float(v)) for t, v, _ in commands])
        node.destroy_node()
    return 0 if ok else 1


def _set_faults(node, settings, timeout):
    """Set the fault parameters in one request; print each result; return success."""
    client = node.create_client(SetParameters, 'hybrid_actuator/set_parameters')
    if not client.wait_for_service(timeout_sec=timeout):
        print(f'no service {client.srv_name} after {timeout:g} s: is actuator_node running '
              '(same ROS_DOMAIN_ID)?', file=sys.stderr)
        return False
    params = [Parameter(name=name, value=ParameterValue(
        type=ParameterType.PARAMETER_DOUBLE, double_value=value) if isinstance(value, float)
        else ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=value))
        for name, value in settings]
    future = client.call_async(SetParameters.Request(parameters=params))
    rclpy.spin_until_future_complete(node, future, timeout_sec=timeout)
    if not future.done():
        print(f'no answer from {client.srv_name} after {timeout:g} s', file=sys.stderr)
        return False
    ok = True
    for (name, value), result in zip(settings, future.result().results):
        if result.successful:
            print(f'{name} <- {value}')
        else:
            print(f'{name}: refused: {result.reason}', file=sys.stderr)
            ok = False
    return ok


if __name__ == '__main__':  # pragma: no cover
    sys.exit(main())
