"""
Declaring ROS parameters with descriptors, and refusing bad values with a clear log line.

A value from the YAML or the command line that is out of range or of the wrong type is
refused with one ERROR line naming the parameter, the value and the allowed range; the
parameter then keeps its default, so the node still starts. An integer given for a float
parameter is taken as that float.
"""

import math

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.parameter import Parameter

from ..model.parameters import parameter_info

__all__ = ['declare', 'declare_physics']


def _descriptor(description, low=None, high=None, kind=float, read_only=False,
                constraints=''):
    d = ParameterDescriptor(description=description, read_only=read_only,
                            additional_constraints=constraints)
    if kind is float and low is not None and math.isfinite(low) and math.isfinite(high):
        d.floating_point_range = [FloatingPointRange(from_value=float(low),
                                                     to_value=float(high), step=0.0)]
    if kind is int and low is not None:
        d.integer_range = [IntegerRange(from_value=int(low), to_value=int(high), step=1)]
    return d


def declare(node, name, default, description, low=None, high=None, read_only=False,
            constraints=''):
    """Declare ``name`` with a descriptor; on a bad override log it and keep the default."""
    kind = type(default)
    d = _descriptor(description, low, high, kind, read_only, constraints)
    if kind is float:
        _accept_integer(node, name)
    try:
        return node.declare_parameter(name, default, d).value
    except (InvalidParameterValueException, InvalidParameterTypeException) as exc:
        allowed = constraints or (f'[{low:g}, {high:g}]' if low is not None else
                                  f'a {kind.__name__}')
        node.get_logger().error(f'parameter {name}: refused ({exc}); allowed {allowed}; '
                                f'using the default {default!r}')
        return node.declare_parameter(name, default, d, ignore_override=True).value


def _accept_integer(node, name):
    """
    Turn an integer override of a float parameter into the float (``publish_rate: 500``).

    rclpy types a YAML ``500`` or ``-p publish_rate:=500`` as an integer and refuses it for
    a double parameter; a user means 500.0. The overrides are rclpy's own table.
    """
    overrides = getattr(node, '_parameter_overrides', {})
    given = overrides.get(name)
    if given is not None and type(given.value) is int:
        overrides[name] = Parameter(name, value=float(given.value))


def _refuse_invalid(node, name, check):
    """
    Drop an override of ``name`` that ``check(value)`` refuses, with one ERROR line.

    A physical parameter out of its range would otherwise make the whole set invalid, and
    the node would drop every good override with it; this refuses just the bad one.
    """
    overrides = getattr(node, '_parameter_overrides', {})
    given = overrides.get(name)
    if given is None:
        return
    try:
        check(given.value)
    except (ValueError, TypeError) as exc:
        node.get_logger().error(f'parameter {name}: refused ({exc}); using the preset\'s '
                                'value')
        del overrides[name]


def declare_physics(node, params):
    """
    Declare ``physics.<field>`` for every physical parameter; return the overrides.

    Defaults are the preset's values, so ``ros2 param describe`` shows the set in use.
    Returns the values that differ from the preset.
    """
    overrides = {}
    for name, meta in parameter_info().items():
        value = getattr(params, name)
        kind = meta['kind']
        rng = (f"{'(' if meta['low_open'] else '['}{meta['low']:g}, {meta['high']:g}]"
               if kind in (int, float) else '')
        text = f"{meta['description']} [{meta['unit']}] (MODEL.md {meta['symbol']})"
        default = list(value) if kind is tuple else value
        _refuse_invalid(node, f'physics.{name}', lambda v, name=name: params.with_overrides(
            **{name: tuple(v) if kind is tuple else v}))
        low = meta['low'] if kind is int else None
        got = declare(node, f'physics.{name}', default, text, low,
                      meta['high'] if kind is int else None, read_only=True,
                      constraints=f'range {rng}' if rng else '')
        got = tuple(got) if kind is tuple else got
        if got != value:
            overrides[name] = got
    return overrides
