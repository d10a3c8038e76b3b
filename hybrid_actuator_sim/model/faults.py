"""
Physical faults of the actuator (docs/FAULTS.md, the model's §7.4), validated.

A :class:`Faults` is what broke: a reed stuck or chipped, a worn piston seal, air in the oil,
the amplifier, the return valve. The default is nothing (every field at its 'ok' value). The
real-time method compiles the active ones into its loop at the tick they are set; with none
active it runs the same loop as without this module.
"""

from dataclasses import asdict, dataclass, fields, replace
import math

__all__ = ['AMPLIFIER_FAULTS', 'FAULT_FIELDS', 'FAULT_RANGES', 'Faults', 'REED_FAULTS',
           'VALVE_FAULTS', 'effective_derived', 'orifice_gain']

REED_FAULTS = ('ok', 'stuck_open', 'stuck_closed', 'leaky')
AMPLIFIER_FAULTS = ('ok', 'off', 'limited')
VALVE_FAULTS = ('ok', 'stuck')
#: The string faults and the names they take.
_CHOICES = {'discharge_reed': REED_FAULTS, 'intake_reed': REED_FAULTS,
            'amplifier': AMPLIFIER_FAULTS, 'return_valve': VALVE_FAULTS}
#: The numeric faults: (low, high, unit).
FAULT_RANGES = {'reed_leak_diameter': (0.0, 2e-3, 'm'), 'piston_leak_diameter': (0.0, 2e-3, 'm'),
                'air_ingress': (0.0, 0.9, ''), 'amplifier_limit': (0.0, 1.0, '')}
#: A leak orifice's discharge coefficient, and its laminar-turbulent transition [Pa]
#: (as the return valve's, MODEL.md §7.1).
LEAK_CD = 0.64
LEAK_TRANSITION_PA = 5e3


def orifice_gain(diameter_m, rho0):
    """Return C_d A sqrt(2/rho0) of a leak orifice of ``diameter_m`` [m^3/(s Pa^0.5)]."""
    return LEAK_CD * math.pi * diameter_m ** 2 / 4.0 * math.sqrt(2.0 / rho0)


@dataclass(frozen=True)
class Faults:
    """
    What is broken (every field as the ``fault.<name>`` node parameter of INTERFACE.md).

    Attributes
    ----------
    discharge_reed, intake_reed : str
        'ok', 'stuck_open' (held fully open), 'stuck_closed' (held shut) or 'leaky' (a
        permanent leak of ``reed_leak_diameter`` past the seat, the reed otherwise sound).
    reed_leak_diameter : float
        Diameter of a leaky reed's leak orifice [m].
    piston_leak_diameter : float
        A worn output-piston seal: an orifice between the two cylinder sides [m], 0 none.
    air_ingress : float
        Fraction by which entrained air lowers the oil's bulk modulus [1], 0 none.
    amplifier : str
        'ok', 'off' (no drive) or 'limited' (the drive clipped at ``amplifier_limit``).
    amplifier_limit : float
        The clipping level, a fraction of the rated drive [1].
    return_valve : str
        'ok' or 'stuck': the return valve frozen at its opening when the fault set in.

    """

    discharge_reed: str = 'ok'
    intake_reed: str = 'ok'
    reed_leak_diameter: float = 0.2e-3
    piston_leak_diameter: float = 0.0
    air_ingress: float = 0.0
    amplifier: str = 'ok'
    amplifier_limit: float = 0.5
    return_valve: str = 'ok'

    def __post_init__(self):
        for name, allowed in _CHOICES.items():
            if getattr(self, name) not in allowed:
                raise ValueError(f'fault.{name} = {getattr(self, name)!r}: allowed '
                                 f'{", ".join(allowed)}')
        for name, (low, high, unit) in FAULT_RANGES.items():
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value)
                    and low <= value <= high):
                raise ValueError(f'fault.{name} = {value!r}{" " + unit if unit else ""}: '
                                 f'allowed range [{low:g}, {high:g}]')

    def active(self):
        """Return ``{name: value}`` of what is broken (the settings of a fault omitted)."""
        out = {k: v for k, v in asdict(self).items() if k in _CHOICES and v != 'ok'}
        if self.piston_leak_diameter > 0.0:
            out['piston_leak_diameter'] = self.piston_leak_diameter
        if self.air_ingress > 0.0:
            out['air_ingress'] = self.air_ingress
        if 'leaky' in (self.discharge_reed, self.intake_reed):
            out['reed_leak_diameter'] = self.reed_leak_diameter
        if self.amplifier == 'limited':
            out['amplifier_limit'] = self.amplifier_limit
        return out

    def to_vector(self):
        """Return the faults as floats (a string as its index), in FAULT_FIELDS order."""
        return [float(_CHOICES[f].index(v)) if f in _CHOICES else float(v)
                for f, v in ((f, getattr(self, f)) for f in FAULT_FIELDS)]

    @classmethod
    def from_vector(cls, values):
        """Return the :class:`Faults` that :meth:`to_vector` gave ``values``."""
        return cls(**{f: _CHOICES[f][int(v)] if f in _CHOICES else float(v)
                      for f, v in zip(FAULT_FIELDS, values)})


#: The fields of :class:`Faults`, in order.
FAULT_FIELDS = tuple(f.name for f in fields(Faults))


def effective_derived(d, faults):
    """
    Return the derived quantities the faulted plant runs with.

    Air ingress lowers the oil's bulk modulus, beta (1 - air_ingress) (with entrained air,
    the liquid's), and its wave speed with it; the accumulator's gas spring (K_acc) is not
    the oil and keeps its stiffness.
    """
    if not faults.air_ingress:
        return d
    oil = d.oil.scaled(1.0 - faults.air_ingress)
    beta = oil.stability_modulus
    return replace(d, oil=oil, beta=beta, c_wave=math.sqrt(beta / d.rho0))
