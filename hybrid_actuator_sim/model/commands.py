"""
The actuator's commands, and the one check of them.

:class:`Commands` holds the operating point of each case. :class:`CommandLimits` is the
only validation of a command: the model uses it with no limits but physics
(``Commands.make``), an integrator with what its step resolves and which valves the set
has, and the simulator - and through it the node - as a device, with the ROS input names
and the hardware's force rating. Every refusal reads the same way::

    <input> = <value> <unit>: allowed range [low, high] (why)
"""

from dataclasses import dataclass
import math

import numpy as np

from .derived import G

__all__ = ['Commands', 'CommandLimits', 'COMMAND_FIELDS', 'DEVICE_INPUTS',
           'MIN_STEPS_PER_CYCLE', 'max_frequency_hz', 'input_range_reason']

#: Fewest steps per pumping cycle for a frequency to count as resolved by the step.
MIN_STEPS_PER_CYCLE = 20
#: The commands of one actuator, in the order of the ``commands`` topic (SI units).
COMMAND_FIELDS = ('frequency_hz', 'amplitude', 'external_force_n', 'load_mass_kg',
                  'return_valve', 'direction')
#: The input that sets each command on the device (a ROS topic; the load mass is a
#: parameter), named in the device's refusals.
DEVICE_INPUTS = {'frequency_hz': 'drive/frequency', 'amplitude': 'drive/amplitude',
                 'external_force_n': 'load/force', 'load_mass_kg': 'load mass',
                 'return_valve': 'valve/return', 'direction': 'valve/direction'}


def max_frequency_hz(step_s):
    """Return the highest pumping frequency [Hz] a step of ``step_s`` seconds resolves."""
    return 1.0 / (MIN_STEPS_PER_CYCLE * step_s)


def input_range_reason(f_input_max):
    """
    Return why a drive past ``f_input_max`` [Hz] (``Derived.f_input_max``) is refused.

    One wording for every tool that refuses it (the device, calibration, sweeps, studies):
    each names its own input and range, and adds this as the reason.
    """
    return (f'the input model G(f) was measured up to {f_input_max:g} Hz: '
            'physics.input_polynomial_max_frequency')


@dataclass
class Commands:
    """
    Operating point of each case: arrays of shape (n_cases,) or floats.

    Attributes
    ----------
    frequency_hz : pumping frequency f [Hz]; 0 stops the drive.
    amplitude : commanded drive a as a fraction of the rated drive [0, 1].
    load_mass_kg : hung mass m_L carried by the shaft [kg]; adds m_L g to F_ext.
    external_force_n : further external force on the shaft [N], positive opposes extension.
    return_valve : commanded return-valve opening c in [0, 1] (MODEL.md §7.1); 0 = closed.
    direction : commanded directional-valve position d, +1 extend or -1 retract (§7.2);
        only a parameter set with a directional valve accepts -1.

    """

    frequency_hz: np.ndarray
    amplitude: np.ndarray
    load_mass_kg: np.ndarray
    external_force_n: np.ndarray
    return_valve: np.ndarray = 0.0
    direction: np.ndarray = 1.0

    @classmethod
    def make(cls, frequency_hz, amplitude=1.0, load_mass_kg=0.0, external_force_n=0.0,
             n_cases=None, return_valve=0.0, direction=1.0):
        """Validate (physics only) and broadcast to ``n_cases`` (or their common shape)."""
        return CommandLimits().commands(cls(frequency_hz, amplitude, load_mass_kg,
                                            external_force_n, return_valve, direction),
                                        n_cases)

    def force(self):
        """Return the total external force F_ext = m_L g + external_force_n [N]."""
        return self.load_mass_kg * G + self.external_force_n


def _shown(value, bad):
    """Return the refused value as given (a scalar), or the first refused element."""
    if isinstance(value, (int, float)):
        return repr(value)
    return repr(float(np.asarray(value, dtype=float).reshape(-1)[np.flatnonzero(bad)[0]]))


@dataclass(frozen=True)
class CommandLimits:
    """
    What a run accepts as commands (the defaults: anything physical), and the check.

    Each scalar method (``frequency`` ... ``direction``) checks one raw input and returns
    it as a float, or raises ``ValueError`` naming the input and the allowed range;
    :meth:`commands` checks a whole :class:`Commands` of any batch size the same way.
    """

    max_frequency_hz: float = math.inf  # the highest frequency the step resolves [Hz]
    step_s: float = 0.0  # the integrator step [s], named in the frequency refusal (0: none)
    input_max_frequency_hz: float = math.inf  # the highest the input model holds for [Hz]
    has_return_valve: bool = True
    has_directional_valve: bool = True
    max_force_n: float = math.inf  # |external force| allowed [N]
    device: bool = False  # name the device's inputs (DEVICE_INPUTS), not the fields

    @classmethod
    def of(cls, derived, step_s=None, device=False):
        """
        Return the limits of a run of the set ``derived`` at step ``step_s`` [s].

        A ``device`` also refuses an external force past twice the one that holds the
        cylinder at its rated pressure, 2 P_rated A_o (``physics.pressure_rating``): an
        overload stays testable (/diagnostics warns past the rating), a force of no
        hardware (1e12 N) is refused. The model itself integrates any finite force. And a
        device with a polynomial input refuses a drive past the frequencies it was
        measured at (``physics.input_polynomial_max_frequency``): the fit is no amplifier
        beyond them, and drove pmn_pt's stack at 16 times its rating at 2.5 kHz.
        """
        return cls(max_frequency_hz=max_frequency_hz(step_s) if step_s else math.inf,
                   step_s=float(step_s or 0.0),
                   input_max_frequency_hz=derived.f_input_max if device else math.inf,
                   has_return_valve=derived.rv_gain > 0.0,
                   has_directional_valve=derived.layout.has_directional_valve,
                   max_force_n=2.0 * derived.P_rated * derived.A_o if device else math.inf,
                   device=device)

    def _name(self, field):
        return DEVICE_INPUTS[field] if self.device else field

    def _range(self, field, value, ok, allowed, unit='', why=''):
        """Raise naming ``field`` and its first value not ``ok``, with what is allowed."""
        if ok is True or (ok is not False and np.all(ok)):
            return
        raise ValueError(f'{self._name(field)} = {_shown(value, ~np.asarray(ok))}{unit}: '
                         f'allowed {allowed}{why}')

    def check(self, field, value):
        """Return the command ``field`` (a COMMAND_FIELDS name) checked, as float array."""
        a = np.asarray(value, dtype=float)
        if a.size == 1:  # one value (a node's command, one case): the same test, in floats
            x = float(a.reshape(-1)[0])
            getattr(self, f'_check_{field}')(value, x, math.isfinite(x))
        else:
            getattr(self, f'_check_{field}')(value, a, np.isfinite(a))
        return a

    @property
    def top_frequency_hz(self):
        """Return the highest frequency accepted [Hz]: the step's, or the input model's."""
        return min(self.max_frequency_hz, self.input_max_frequency_hz)

    def _check_frequency_hz(self, value, f, finite):
        top = self.top_frequency_hz
        if self.input_max_frequency_hz < self.max_frequency_hz:
            why = f' ({input_range_reason(top)})'
        elif self.step_s:
            why = (f' (a step of {self.step_s:g} s resolves at most {top:g} Hz:'
                   f' {MIN_STEPS_PER_CYCLE} steps per cycle)')
        else:
            why = ''
        self._range('frequency_hz', value, finite & (f >= 0.0) & (f <= top),
                    f'range [0, {top:g}]', ' Hz', why)

    def _check_amplitude(self, value, a, finite):
        self._range('amplitude', value, finite & (a >= 0.0) & (a <= 1.0), 'range [0, 1]')

    def _check_external_force_n(self, value, F, finite):
        top = self.max_force_n
        self._range('external_force_n', value, finite & (abs(F) <= top),
                    f'range [{-top:.6g}, {top:.6g}]', ' N',
                    ' (the force that holds the cylinder at twice physics.pressure_rating)'
                    if math.isfinite(top) else ' (any finite force)')

    def _check_load_mass_kg(self, value, m, finite):
        self._range('load_mass_kg', value, finite & (m >= 0.0), 'range [0, inf]', ' kg')

    def _check_return_valve(self, value, c, finite):
        self._range('return_valve', value, finite & (c >= 0.0) & (c <= 1.0), 'range [0, 1]')
        self._range('return_valve', value, self.has_return_valve | (c == 0.0),
                    'only 0: the parameter set has no return valve '
                    '(physics.return_valve_diameter = 0)')

    def _check_direction(self, value, s, finite):
        self._range('direction', value, (s == 1.0) | (s == -1.0),
                    '+1 (extend) or -1 (retract)')
        self._range('direction', value, self.has_directional_valve | (s == 1.0),
                    'only +1: the parameter set has no directional valve '
                    '(physics.directional_valve_diameter = 0)')

    def commands(self, c, n_cases=None):
        """Return :class:`Commands` ``c`` checked and broadcast to ``n_cases`` (float)."""
        values = [self.check(name, getattr(c, name)) for name in COMMAND_FIELDS]
        shape = np.broadcast_shapes(*(v.shape for v in values),
                                    () if n_cases is None else (n_cases,))
        size = math.prod(shape)  # the same values reshaped where they fit (one case: cheap)
        f, a, F, m, cv, s = ((v.reshape(shape) if v.size == size else
                              np.broadcast_to(v, shape)).astype(float) for v in values)
        return Commands(f, a, m, F, cv, s)

    def frequency(self, frequency_hz):
        """Check a pumping frequency f [Hz]; 0 stops the drive."""
        return float(self.check('frequency_hz', frequency_hz))

    def amplitude(self, amplitude):
        """Check a drive amplitude a, a fraction of the rated drive in [0, 1]."""
        return float(self.check('amplitude', amplitude))

    def force(self, force_n):
        """Check an external force on the shaft [N], positive opposes extension."""
        return float(self.check('external_force_n', force_n))

    def load_mass(self, mass_kg):
        """Check a hung load mass m_L [kg]."""
        return float(self.check('load_mass_kg', mass_kg))

    def return_valve(self, opening):
        """Check a return-valve opening c in [0, 1] (MODEL.md §7.1)."""
        return float(self.check('return_valve', opening))

    def direction(self, direction):
        """Check a directional-valve command (MODEL.md §7.2): +1 extend, -1 retract."""
        return float(self.check('direction', direction))
