"""
The sensors between the plant and a controller: delay, noise and sensor faults, per tick.

The plant (and the ``trace`` topic) stay ground truth; a :class:`SensorSuite` turns each
tick's true outputs into what the sensors report, in this order:

1. noise (:mod:`.noise`) on the sample taken this tick;
2. the transport delay, ``sensors.delay`` (whole ticks): the reading published now is the
   one sampled that many ticks ago (the rest state's before the run had that many);
3. the sensor's fault, PX4's failure types: ``off`` (no reading), ``stuck`` (the reading
   at the fault's onset, frozen), ``garbage`` (uniform over the sensor's range),
   ``delayed`` (``fault.sensor_delay`` more), ``intermittent`` (each reading dropped with
   probability ``fault.intermittent_drop_rate``).

One seeded generator (``noise.seed``) makes every draw, in a fixed order, so a run with the
same seed, config and command and fault timeline is repeated exactly.
"""

import collections
from dataclasses import dataclass, field
import math

import numpy as np

from .noise import GaussianNoise, NoiseSpec

__all__ = ['SENSORS', 'SENSOR_FAULTS', 'SENSOR_FAULT_DEFAULTS', 'SensorConfig', 'SensorSuite',
           'faulted_sensors', 'sensor_ranges', 'ticks_of']

#: Each sensor: the Outputs field it reads, and its unit.
SENSORS = {'shaft_position': ('shaft_position', 'm'),
           'shaft_velocity': ('shaft_velocity', 'm/s'),
           'chamber_pressure': ('P_ch', 'Pa'),
           'manifold_pressure': ('P_h', 'Pa'),
           'return_pressure': ('P_l', 'Pa'),
           'accumulator_pressure': ('P_acc', 'Pa')}
SENSOR_FAULTS = ('ok', 'off', 'stuck', 'garbage', 'delayed', 'intermittent')
#: The fault.* parameters of the sensors and their values with nothing broken.
SENSOR_FAULT_DEFAULTS = {**{f'fault.sensor.{name}': 'ok' for name in SENSORS},
                         'fault.sensor_delay': 0.0, 'fault.intermittent_drop_rate': 0.5}
#: |shaft velocity| a garbage reading spans [m/s]: above any pumping speed here.
GARBAGE_VELOCITY_M_S = 1.0


def faulted_sensors(values):
    """Return ``{sensor: mode}`` of the ``fault.sensor.<sensor>`` parameters not 'ok'."""
    prefix = 'fault.sensor.'
    return {k[len(prefix):]: v for k, v in values.items() if k.startswith(prefix) and v != 'ok'}


def sensor_ranges(stroke_m, pressure_rating_pa):
    """Return ``{sensor: (low, high)}``: the span of each sensor (garbage readings)."""
    pressure = (0.0, pressure_rating_pa)
    return {'shaft_position': (0.0, stroke_m),
            'shaft_velocity': (-GARBAGE_VELOCITY_M_S, GARBAGE_VELOCITY_M_S),
            'chamber_pressure': pressure, 'manifold_pressure': pressure,
            'return_pressure': pressure, 'accumulator_pressure': pressure}


def ticks_of(name, seconds, tick_s):
    """Return ``seconds`` as a whole number of ticks; refuse anything else."""
    n = seconds / tick_s
    if not (math.isfinite(n) and n >= 0 and abs(n - round(n)) < 1e-6):
        raise ValueError(f'{name} = {seconds!r} s: must be a whole number of ticks of '
                         f'{tick_s:g} s, >= 0')
    return int(round(n))


@dataclass(frozen=True)
class SensorConfig:
    """What the sensors do at start: noise per sensor, seed, transport delay [s]."""

    noise: dict = field(default_factory=dict)  # sensor -> NoiseSpec (missing: none)
    seed: int = 0
    delay_s: float = 0.0

    def __post_init__(self):
        for name, spec in self.noise.items():
            if name not in SENSORS:
                raise ValueError(f'noise.{name}: unknown sensor; allowed '
                                 f'{", ".join(SENSORS)}')
            if not isinstance(spec, NoiseSpec):
                raise ValueError(f'noise.{name}: expected a NoiseSpec')

    @classmethod
    def from_fields(cls, values, seed=0, delay_s=0.0):
        """Build from ``{sensor: {field: value}}`` (parameters); errors name noise.<s>.<f>."""
        noise = {}
        for name, spec in values.items():
            try:
                noise[name] = NoiseSpec(**spec)
            except ValueError as exc:
                raise ValueError(f'noise.{name}.{exc}') from None
        return cls(noise, seed, delay_s)

    @property
    def active(self):
        """Return whether any sensor differs from the truth with no fault set."""
        return self.delay_s > 0 or any(s.active for s in self.noise.values())


class SensorSuite:
    """
    The sensors of one run; :meth:`measure` once per tick, in tick order.

    Parameters
    ----------
    config : SensorConfig
    tick_s : float
        The tick [s]: one sample per sensor per tick.
    ranges : dict
        ``{sensor: (low, high)}`` of each sensor (:func:`sensor_ranges`).

    """

    def __init__(self, config, tick_s, ranges):
        self.config = config
        self.tick_s = tick_s
        self.ranges = ranges
        self.rng = np.random.default_rng(config.seed)
        self._delay = ticks_of('sensors.delay', config.delay_s, tick_s)
        self._noise = {name: GaussianNoise(spec, tick_s, self.rng)
                       for name, spec in config.noise.items() if spec.active}
        self.faults = {name: 'ok' for name in SENSORS}
        self._fault_delay = 0
        self.drop_rate = SENSOR_FAULT_DEFAULTS['fault.intermittent_drop_rate']
        self._stuck = {}
        self._history = {name: collections.deque() for name in SENSORS}

    @property
    def active(self):
        """Return whether the readings can differ from the truth (else: skip the suite)."""
        return self.config.active or any(f != 'ok' for f in self.faults.values())

    def reset(self):
        """Redraw every constant bias (a plant reset); delays and faults carry on."""
        for noise in self._noise.values():
            noise.reset()

    # --- faults (the node's fault.* parameters, at run time) --------------------------
    def set_fault(self, sensor, mode):
        """Set the fault of ``sensor`` (a SENSOR_FAULTS name) from the next tick on."""
        if sensor not in SENSORS:
            raise ValueError(f'fault.sensor.{sensor}: unknown sensor; allowed '
                             f'{", ".join(SENSORS)}')
        if mode not in SENSOR_FAULTS:
            raise ValueError(f'fault.sensor.{sensor} = {mode!r}: allowed '
                             f'{", ".join(SENSOR_FAULTS)}')
        if mode == 'stuck' and self.faults[sensor] != 'stuck':
            self._stuck.pop(sensor, None)  # frozen at the next reading
        self.faults[sensor] = mode

    def set_fault_delay(self, seconds):
        """Set ``fault.sensor_delay`` [s], a whole number of ticks: a delayed sensor's extra."""
        self._fault_delay = ticks_of('fault.sensor_delay', seconds, self.tick_s)

    def set_drop_rate(self, rate):
        """Set ``fault.intermittent_drop_rate``: the chance an intermittent reading is lost."""
        if not (isinstance(rate, (int, float)) and 0.0 <= rate <= 1.0):
            raise ValueError(f'fault.intermittent_drop_rate = {rate!r}: allowed range [0, 1]')
        self.drop_rate = float(rate)

    def set_fault_parameter(self, name, value):
        """Set the node parameter ``name`` (a SENSOR_FAULT_DEFAULTS key) to ``value``."""
        if name == 'fault.sensor_delay':
            self.set_fault_delay(value)
        elif name == 'fault.intermittent_drop_rate':
            self.set_drop_rate(value)
        elif name.startswith('fault.sensor.'):
            self.set_fault(name[len('fault.sensor.'):], value)
        else:
            raise ValueError(f'{name}: not a sensor fault parameter; allowed '
                             f'{", ".join(SENSOR_FAULT_DEFAULTS)}')

    def active_faults(self):
        """Return ``{sensor: mode}`` of the sensors whose fault is not 'ok'."""
        return {s: m for s, m in self.faults.items() if m != 'ok'}

    # --- one tick ---------------------------------------------------------------------
    def measure(self, true_values):
        """
        Return ``{sensor: reading, or None when there is none}`` for this tick.

        ``true_values``: ``{sensor: the plant's value}`` of every sensor in SENSORS.
        """
        out = {}
        for name in SENSORS:
            x = true_values[name]
            noise = self._noise.get(name)
            sample = noise.apply(x) if noise is not None else x
            history = self._history[name]
            history.append(sample)
            mode = self.faults[name]
            lag = self._delay + (self._fault_delay if mode == 'delayed' else 0)
            while len(history) > self._delay + self._fault_delay + 1:
                history.popleft()
            # Before the run has `lag` ticks, the earliest reading stands in (the rest state).
            reading = history[-1 - lag] if lag < len(history) else history[0]
            out[name] = self._faulted(name, mode, reading)
        return out

    def _faulted(self, name, mode, reading):
        if mode in ('ok', 'delayed'):
            return reading
        if mode == 'off':
            return None
        if mode == 'stuck':
            return self._stuck.setdefault(name, reading)
        if mode == 'garbage':
            return float(self.rng.uniform(*self.ranges[name]))
        return None if self.rng.uniform() < self.drop_rate else reading  # intermittent
