"""Mapping the simulator's outputs to standard ROS 2 messages (SI units, REP 103)."""

import array
import dataclasses
import math

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64MultiArray, MultiArrayDimension

from ..sensors import faulted_sensors
from ..simulator import TRACE_SIGNALS

__all__ = ['COMMAND_NAMES', 'stamp', 'stamp_parts', 'joint_states', 'valves', 'commands',
           'faults', 'faults_text', 'pressure', 'trace', 'diagnostics', 'diagnostic_level']

#: Names of the ``commands`` JointState entries (position = value, SI units).
COMMAND_NAMES = ['drive_frequency', 'drive_amplitude', 'load_force', 'load_mass',
                 'return_valve', 'direction', 'resets', 'integrator_step']


def stamp_parts(t_s):
    """Return ``(sec, nanosec)`` of simulation time t [s], as :func:`stamp` writes them."""
    # Rounded as a whole: 1.9999999999999998 s is (2, 0), not (1, 0) with the carry lost.
    return divmod(int(round(t_s * 1e9)), 1_000_000_000)


def stamp(t_s):
    """Return a builtin_interfaces/Time for simulation time t [s]."""
    sec, nanosec = stamp_parts(t_s)
    return Time(sec=sec, nanosec=nanosec)


def joint_states(out, time_msg):
    """Return the output shaft and pump piston as a JointState."""
    msg = JointState(name=['output_shaft', 'pump_piston'])
    msg.header.stamp = time_msg
    msg.position = [out.shaft_position, out.piston_position]
    msg.velocity = [out.shaft_velocity, out.piston_velocity]
    msg.effort = [out.hydraulic_force, out.material_force]
    return msg


def valves(out, time_msg, directional=False):
    """
    Return the valve positions and their rates as a JointState.

    Reeds and return valve: opening 0..1. With a directional valve (``directional``) also
    ``directional_valve``: spool position -1 (retract) .. +1 (extend).
    """
    msg = JointState(name=['discharge_reed', 'intake_reed', 'return_valve'] +
                     (['directional_valve'] if directional else []))
    msg.header.stamp = time_msg
    position = [out.r_out, out.r_in, out.return_valve]
    velocity = [out.rdot_out, out.rdot_in, out.return_valve_rate]
    if directional:
        position.append(out.directional_valve)
        velocity.append(out.directional_valve_rate)
    msg.position, msg.velocity = position, velocity
    return msg


def commands(c, time_msg, resets=0, step_s=0.0):
    """
    Return the commands in effect as a JointState (position = value, :data:`COMMAND_NAMES`).

    f [Hz], a [1], F_ext [N], m_L [kg], return-valve opening [1], direction (+1/-1), the
    count of ``~/reset`` calls applied so far (a replay resets where it steps up), and the
    integrator step in use [s] (a replay takes the overload step where the plant did).
    """
    return JointState(header=_header(time_msg), name=COMMAND_NAMES,
                      position=[float(c.frequency_hz[0]), float(c.amplitude[0]),
                                float(c.external_force_n[0]), float(c.load_mass_kg[0]),
                                float(c.return_valve[0]), float(c.direction[0]),
                                float(resets), float(step_s)],
                      velocity=[], effort=[])


def pressure(value_pa, time_msg, frame_id):
    """Return a FluidPressure [Pa], variance 0: a simulated, exact value."""
    msg = FluidPressure(variance=0.0)
    msg.header.frame_id = frame_id
    msg.header.stamp = time_msg
    msg.fluid_pressure = value_pa
    return msg


def trace(rows):
    """
    Return a tick's sub-samples as Float64MultiArray, shape (samples, signals).

    ``layout.dim[1].label`` lists the signal names in column order (SI units):
    ``t,x_L,v_L,P_ch,P_h,P_l,P_acc,r_out,r_in,V``. ``data`` is the last field (the node's
    serialized trace relies on it: :mod:`._wire`).
    """
    n, m = rows.shape
    msg = Float64MultiArray()
    msg.layout.dim = [MultiArrayDimension(label='sample', size=n, stride=n * m),
                      MultiArrayDimension(label=','.join(TRACE_SIGNALS), size=m, stride=m)]
    msg.data = array.array('d', np.ascontiguousarray(rows, dtype=np.float64).tobytes())
    return msg


def diagnostics(time_msg, level, message, values):
    """Return a DiagnosticArray with one status of the simulator."""
    status = DiagnosticStatus(level=level, name='hybrid_actuator: simulator',
                              hardware_id='hybrid_actuator_sim', message=message,
                              values=[KeyValue(key=k, value=str(v)) for k, v in values.items()])
    return DiagnosticArray(header=_header(time_msg), status=[status])


_QUANTILES = {'p50': 50, 'p99': 99, 'max': 100}


def quantiles(values, names=('p50', 'p99', 'max')):
    """Return ``{name: quantile}`` of a window's ``values`` (NaN each when it has none)."""
    figures = np.percentile(values, [_QUANTILES[n] for n in names]) if len(values) \
        else (math.nan,) * len(names)
    return dict(zip(names, figures))


def latency_values(latencies, ros_delays):
    """
    Return a window's publish-latency figures for /diagnostics [ms], as text.

    ``latencies``: each tick's publish minus its due time [s]; ``ros_delays``: its publish
    minus the plant's commit [s]. The difference is the plant's part: it committed the
    tick late, having computed past the deadline (or been held by the host). So
    ``publish_latency_plant_*`` and ``publish_latency_ros_*`` say which side made a window
    late; each quantile is of its own part, and they do not add.
    """
    values = {f'publish_latency_{n}_ms': f'{v * 1e3:.3f}'
              for n, v in quantiles(latencies).items()}
    for part, d in (('plant', latencies - ros_delays), ('ros', ros_delays)):
        values.update({f'publish_latency_{part}_{n}_ms': f'{v * 1e3:.3f}'
                       for n, v in quantiles(d, ('p99', 'max')).items()})
    return values


def faults_text(plant_faults, sensor_faults=None):
    """
    Return the active faults as 'fault.name=value, ...' ('' when none).

    ``plant_faults``: a :class:`~hybrid_actuator_sim.model.faults.Faults`;
    ``sensor_faults``: ``{sensor: mode}`` of the faulted sensors (``active_faults()``).
    """
    return ', '.join([f'fault.{k}={v}' for k, v in plant_faults.active().items()] +
                     [f'fault.sensor.{s}={m}' for s, m in (sensor_faults or {}).items()])


def faults(plant_faults, sensor_values, time_msg):
    """
    Return the faults in effect as a DiagnosticArray: every fault.* parameter, by value.

    ``plant_faults`` is the plant's :class:`~hybrid_actuator_sim.model.faults.Faults`,
    ``sensor_values`` the sensor fault parameters ({name: value}). One status, WARN while
    any fault is active, naming them as ``/diagnostics`` does (:func:`faults_text`); its
    values hold every parameter (a float as its repr, which reads back exactly), so a
    replay takes the faults from it.
    """
    values = {**{f'fault.{k}': v for k, v in dataclasses.asdict(plant_faults).items()},
              **sensor_values}
    active = faults_text(plant_faults, faulted_sensors(sensor_values))
    status = DiagnosticStatus(
        level=DiagnosticStatus.WARN if active else DiagnosticStatus.OK,
        name='hybrid_actuator: faults', hardware_id='hybrid_actuator_sim',
        message=active or 'none',
        values=[KeyValue(key=k, value=str(v)) for k, v in values.items()])
    return DiagnosticArray(header=_header(time_msg), status=[status])


def diagnostic_level(healthy, error, dropped_in_window, mass_balance_error,
                     mass_balance_limit, peaks, rating, lost_in_window=0, faults='',
                     plant_load=math.nan, refused_in_window=0, log_failure='',
                     log_dropped_in_window=0, overload_step=0.0, step=0.0):
    """
    Return ``(level, message)`` of the simulator's status, the worst condition first.

    ERROR: the integration diverged, or the oil mass balance is past its limit (a defect
    of the method, never physics). WARN: a pressure above the hydraulics' rating (named),
    ticks dropped by the plant in this window, or tick messages lost in it because the ROS
    side stalled longer than the ring holds, or publishes the middleware refused
    (``refused_in_window``; all three only while it happens), or the node's own log failed
    (``log_failure``, for the rest of the run) or dropped messages in this window, or an
    injected fault active (``faults``, their list), or the plant at its overload step
    (``overload_step`` [s], not the run's ``step``: the host is too slow for it). OK
    otherwise. ``plant_load`` (the median of the plant's compute time per tick over the
    tick) says whether dropped ticks are the plant's own cost or the host's.
    """
    if not healthy:
        return ERROR, f'integration diverged: {error}'
    if abs(mass_balance_error) > mass_balance_limit:
        return ERROR, (f'oil mass balance off by {mass_balance_error:.3e} (limit '
                       f'{mass_balance_limit:g}): the integration makes or loses oil')
    over = [f'{name} {value / 1e6:.3g} MPa' for name, value in peaks.items() if value > rating]
    if over:
        return WARN, f'pressure above the {rating / 1e6:.3g} MPa rating: {", ".join(over)}'
    if dropped_in_window:
        why = (f'; the plant needs {plant_load:.0%} of each tick to compute it: too slow on '
               'this host for this step (integrator.step, integrator.overload_step), or '
               'run on simulation time (clock_mode sim)' if plant_load > 0.8 else
               '; the host held the plant up (other load)')
        return WARN, (f'cannot keep up with the wall clock: {dropped_in_window} ticks '
                      f'dropped in the last second{why}')
    if overload_step:
        return WARN, (f'the host is too slow for the step {step:g} s: the plant keeps real '
                      f'time at its overload step {overload_step:g} s '
                      '(integrator.overload_step), less accurate')
    if lost_in_window:
        return WARN, (f'{lost_in_window} ticks not published in the last second: the ROS '
                      'side stalled longer than the plant ring holds')
    if refused_in_window:
        return WARN, (f'{refused_in_window} messages refused by the middleware in the last '
                      'second: a reliable reader has not acknowledged the send history')
    if log_failure:
        return WARN, f'log.output failed ({log_failure}): the run is not being logged'
    if log_dropped_in_window:
        return WARN, (f'log.output dropped {log_dropped_in_window} messages in the last '
                      'second: its writer is behind (a slow disk)')
    if faults:
        return WARN, f'faults injected: {faults}'
    return OK, 'running'


def _header(time_msg):
    msg = JointState().header
    msg.stamp = time_msg
    return msg


OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR
