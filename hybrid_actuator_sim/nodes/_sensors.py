"""
The node's sensor parameters: noise.*, sensors.delay, fault.sensor.* (INTERFACE.md).

Noise and the transport delay are fixed at start (read-only); the sensor faults change at
run time through the parameter services, from the next tick on. A bad value is refused
with one line naming the parameter and what is allowed; at start the default stays.
"""

import collections
from dataclasses import fields

from rcl_interfaces.msg import SetParametersResult

from ..model.faults import Faults
from ..sensors import (NOISE_TYPES, SENSOR_FAULT_DEFAULTS, SENSOR_FAULTS, SENSORS, NoiseSpec,
                       SensorConfig, SensorSuite, faulted_sensors, sensor_ranges)
from ._declare import declare
from ._messages import faults_text

__all__ = ['declare_sensors', 'SensorFaultParameters']

_NOISE_HELP = {
    'type': "'none', 'gaussian' or 'gaussian_quantized' (Gazebo's <noise> type)",
    'mean': 'mean of the white noise [{unit}]',
    'stddev': 'standard deviation of the white noise [{unit}]',
    'bias_mean': 'mean of the constant bias, drawn at start and at reset [{unit}]',
    'bias_stddev': 'standard deviation of the constant bias [{unit}]',
    'dynamic_bias_stddev': 'Gauss-Markov drift of the bias: driving noise density '
                           '[{unit}/sqrt(s)]; stationary stddev = this * sqrt(tau/2)',
    'dynamic_bias_correlation_time': 'correlation time tau of the bias drift [s]',
    'precision': 'quantisation step with gaussian_quantized [{unit}]',
}


def _declare_noise(node, sensor, unit):
    """Declare noise.<sensor>.<field>; return its NoiseSpec (a refused one: none)."""
    values = {}
    for f in fields(NoiseSpec):
        default = f.default
        constraints = ' or '.join(NOISE_TYPES) if f.name == 'type' else ''
        low = None if f.name in ('type', 'mean', 'bias_mean') else 0.0
        values[f.name] = declare(node, f'noise.{sensor}.{f.name}', default,
                                 _NOISE_HELP[f.name].format(unit=unit), low,
                                 None if low is None else 1e12, read_only=True,
                                 constraints=constraints)
    try:
        return NoiseSpec(**values)
    except ValueError as exc:
        node.get_logger().error(f'parameter noise.{sensor}.{exc}; that sensor has no noise')
        return NoiseSpec()


def declare_sensors(node, facts):
    """Declare the sensor parameters; return the :class:`SensorSuite` of the plant ``facts``."""
    noise = {name: _declare_noise(node, name, unit) for name, (_, unit) in SENSORS.items()}
    seed = declare(node, 'noise.seed', 0, 'seed of every random draw of the sensors: the '
                   'same seed, config and commands repeat a run exactly', 0, 2 ** 31 - 1,
                   read_only=True)
    delay = declare(node, 'sensors.delay', 0.0, 'transport delay of every state topic [s], '
                    'a whole number of ticks', 0.0, 10.0, read_only=True)
    ranges = sensor_ranges(facts.stroke_m, facts.pressure_rating_pa)
    try:
        return SensorSuite(SensorConfig(noise, seed, delay), facts.tick_s, ranges)
    except ValueError as exc:
        node.get_logger().error(f'parameter {exc}; no transport delay')
        return SensorSuite(SensorConfig(noise, seed, 0.0), facts.tick_s, ranges)


class SensorFaultParameters:
    """
    fault.sensor.<sensor>, fault.sensor_delay, fault.intermittent_drop_rate, at run time.

    A change is checked at once and staged; the tick publisher takes it at the start of the
    next tick it publishes (:meth:`take_staged`), so every reading of a tick sees one fault
    state, and the ``faults`` topic stamps the tick it took effect at (a replay's timeline).
    """

    def __init__(self, node, suite):
        self.suite = suite
        self._log = node.get_logger()
        self._staged = collections.deque()  # (name, value): appended here, taken by the ticks
        default = SENSOR_FAULT_DEFAULTS
        start = {f'fault.sensor.{name}': declare(
            node, f'fault.sensor.{name}', default[f'fault.sensor.{name}'],
            f'failure of the {name} sensor: ' + ', '.join(SENSOR_FAULTS),
            constraints=' or '.join(SENSOR_FAULTS)) for name in SENSORS}
        start['fault.sensor_delay'] = declare(
            node, 'fault.sensor_delay', default['fault.sensor_delay'], "a 'delayed' sensor's "
            'extra delay [s], a whole number of ticks', 0.0, 10.0)
        start['fault.intermittent_drop_rate'] = declare(
            node, 'fault.intermittent_drop_rate', default['fault.intermittent_drop_rate'],
            "chance that an 'intermittent' sensor's reading is lost", 0.0, 1.0)
        self.values = dict(default)  # in effect, as the ticks publish them
        for name, value in start.items():
            try:
                suite.set_fault_parameter(name, value)
            except ValueError as exc:  # at start a refusal keeps the default
                node.get_logger().error(f'{exc}; using the default')
            else:
                self.values[name] = value

    @staticmethod
    def handles(name):
        """Return whether ``name`` is one of these parameters."""
        return name.startswith('fault.sensor') or name == 'fault.intermittent_drop_rate'

    def apply(self, params):
        """
        Stage the fault parameters among ``params``; return a refusal or None.

        Every value is checked first on a scratch suite, so a refused change leaves every
        fault as it was.
        """
        mine = [p for p in params if self.handles(p.name)]
        scratch = SensorSuite(SensorConfig(), self.suite.tick_s, self.suite.ranges)
        for p in mine:
            try:
                scratch.set_fault_parameter(p.name, p.value)
            except (ValueError, TypeError) as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        self._staged.extend((p.name, p.value) for p in mine)
        if mine:  # said as the physical faults are (the plant's 'faults now')
            after = faulted_sensors({**self.values, **{p.name: p.value for p in mine}})
            self._log.warning(f'sensor faults now: {faults_text(Faults(), after) or "none"}')
        return None

    def take_staged(self):
        """Apply the staged changes (the tick publisher, before a tick); return if any."""
        if not self._staged:
            return False
        while self._staged:
            name, value = self._staged.popleft()
            self.suite.set_fault_parameter(name, value)
            self.values[name] = value
        return True
