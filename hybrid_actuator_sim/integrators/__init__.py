"""
Fixed-step integrators of the actuator model, selectable by name.

``make_integrator('rk4', derived, commands, step_s)`` builds one; ``METHODS`` lists them.
"""

from .base import FixedStepIntegrator
from .rk4 import RK4, rk4_step
from .staggered import Staggered

__all__ = ['FixedStepIntegrator', 'RK4', 'Staggered', 'rk4_step', 'METHODS', 'make_integrator']

METHODS = {cls.name: cls for cls in (RK4, Staggered)}


def make_integrator(method, derived, commands, step_s=None, y0=None):
    """Return an integrator of the named ``method`` (default step: its own)."""
    try:
        cls = METHODS[method]
    except KeyError:
        raise ValueError(f'method = {method!r}: allowed {", ".join(sorted(METHODS))}') from None
    if step_s is None:
        step_s = cls.default_step_s
    return cls(derived, commands, step_s, y0=y0)
