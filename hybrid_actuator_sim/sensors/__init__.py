"""
The sensor models between the plant and the node's state topics (no ROS).

:class:`SensorSuite` applies Gazebo's Gaussian noise (:mod:`.noise`), a transport delay in
whole ticks and PX4's sensor failure types to each tick's outputs; the plant and the
``trace`` topic stay ground truth. INTERFACE.md, "Sensor models and faults".
"""

from .noise import NOISE_TYPES, GaussianNoise, NoiseSpec
from .suite import (SENSOR_FAULT_DEFAULTS, SENSOR_FAULTS, SENSORS, SensorConfig, SensorSuite,
                    faulted_sensors, sensor_ranges, ticks_of)

__all__ = ['NOISE_TYPES', 'GaussianNoise', 'NoiseSpec', 'SENSOR_FAULT_DEFAULTS',
           'SENSOR_FAULTS', 'SENSORS',
           'SensorConfig', 'SensorSuite', 'faulted_sensors', 'sensor_ranges', 'ticks_of']
