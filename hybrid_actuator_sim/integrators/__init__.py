"""
Fixed-step integrators of the actuator model, selectable by name.

``make_integrator('rk4', derived, commands, step_s)`` builds one; ``METHODS`` lists them.
"""

from .base import FixedStepIntegrator
from .rk4 import RK4, rk4_step
from .staggered import Staggered, realtime_step_s

__all__ = ['FixedStepIntegrator', 'RK4', 'Staggered', 'rk4_step', 'METHODS', 'default_step_s',
           'make_integrator']

METHODS = {cls.name: cls for cls in (RK4, Staggered)}


def _method(method):
    try:
        return METHODS[method]
    except KeyError:
        raise ValueError(f'method = {method!r}: allowed {", ".join(sorted(METHODS))}') from None


def default_step_s(method, params):
    """
    Return the step [s] ``method`` runs ``params`` at by default.

    For ``staggered`` the set's real-time step (:func:`realtime_step_s`: stable, and no
    larger than its validated ``realtime_step``), else the method's own.
    """
    cls = _method(method)
    return realtime_step_s(params) if cls is Staggered else cls.default_step_s


def make_integrator(method, derived, commands, step_s=None, y0=None):
    """Return an integrator of the named ``method`` (default step: :func:`default_step_s`)."""
    cls = _method(method)
    if step_s is None:
        step_s = default_step_s(method, derived.params)
    return cls(derived, commands, step_s, y0=y0)
