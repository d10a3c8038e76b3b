"""
The reference integrator: classic RK4 at a fixed step (MODEL.md §5).

At 1 us it is the reference every other method is measured against. It diverges above about
10 us at 300 Hz on the PMN set (MODEL.md §5), hence ``max_step_s``.
"""

from ..model.dynamics import rhs
from .base import FixedStepIntegrator

__all__ = ['RK4', 'rk4_step']


def rk4_step(f, y, h):
    """
    Return y + h/6 (k1 + 2 k2 + 2 k3 + k4) for dy/dt = f(y) (classic RK4).

    Parameters
    ----------
    f : callable, ndarray (n_cases, n_states) -> ndarray (n_cases, n_states)
        The right-hand side dy/dt.
    y : ndarray, shape (n_cases, n_states)
        The state at the step's start.
    h : float
        The step [s].

    """
    k1 = f(y)
    k2 = f(y + (0.5 * h) * k1)
    k3 = f(y + (0.5 * h) * k2)
    k4 = f(y + h * k3)
    return y + (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)


class RK4(FixedStepIntegrator):
    """
    Classic fourth-order Runge-Kutta, the reference method.

    The stick/slip and shut-reed branches are taken on each stage's own state; only u and
    r_c are held through the step (MODEL.md §3.6, §5).
    """

    name = 'rk4'
    order = 4
    n_stages = 4
    max_step_s = 20e-6
    default_step_s = 1e-6

    def _step_impl(self, y, h, held):
        d, F_ext, m_L = self.d, self._F_ext, self._m_L
        self.nfev += 4
        return rk4_step(lambda z: rhs(z, held, F_ext, m_L, d), y, h)
