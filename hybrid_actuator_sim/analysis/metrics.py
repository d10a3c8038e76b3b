"""
Performance figures of a run: mean velocity, flow, blocked force, maximum power.

MODEL.md §3.10 and §6: the mean output velocity is the slope of the least-squares line
through x_L(t); blocked force extrapolates the force-velocity load line to zero velocity;
the maximum power of a linear load line is F_block v_no-load / 4.
"""

import numpy as np

from ..model.derived import G

__all__ = ['mean_velocity', 'steady_velocity', 'load_line', 'blocked_force',
           'max_power', 'SlopeAccumulator']


def mean_velocity(t, x):
    """Return the least-squares slope of x(t) [m/s] over the whole run (MODEL.md §3.10)."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.shape != x.shape or t.size < 2:
        raise ValueError(f't and x must be 1-D of equal length >= 2, got {t.shape}, {x.shape}')
    tc = t - t.mean()
    return float(np.dot(tc, x - x.mean()) / np.dot(tc, tc))


def steady_velocity(t, x):
    """Return the least-squares slope of x(t) [m/s] over the last half of the run."""
    t = np.asarray(t, dtype=float)
    half = t >= t[0] + 0.5 * (t[-1] - t[0])
    return mean_velocity(t[half], np.asarray(x)[half])


def load_line(load_kg, velocity_m_s):
    """
    Fit the force-velocity line v = v0 + k F through hung loads F = m g.

    Returns
    -------
    (F_block, v0) : (float, float)
        Force at zero velocity [N] (the blocked force) and the no-load intercept [m/s].

    Raises
    ------
    ValueError
        With fewer than two distinct loads, or a line that does not fall with load.

    """
    F = G * np.asarray(load_kg, dtype=float)
    v = np.asarray(velocity_m_s, dtype=float)
    if F.shape != v.shape or np.unique(F).size < 2:
        raise ValueError('load_line needs at least two distinct loads with one velocity each')
    k, v0 = np.polyfit(F, v, 1)
    if not k < 0:
        raise ValueError(f'load line slope {k:g} (m/s)/N does not fall with load: '
                         'no blocked force')
    return float(-v0 / k), float(v0)


def blocked_force(load_kg, velocity_m_s):
    """Return the blocked force [N]: the load line extrapolated to zero velocity."""
    return load_line(load_kg, velocity_m_s)[0]


def max_power(F_block, v_no_load):
    """Return the maximum output power F_block v_no-load / 4 [W] of a linear load line."""
    return F_block * v_no_load / 4.0


class SlopeAccumulator:
    """
    Running least-squares slope of x(t) for a batch, without storing the samples.

    Sums are taken about a reference point (t0, x0) to keep the cancellation small.
    ``add(t, x, mask)`` adds a block of samples, per case where ``mask`` is true.
    """

    def __init__(self, n_cases, t0, x0):
        self.t0 = float(t0)
        self.x0 = np.array(x0, dtype=float)
        self.n = np.zeros(n_cases)
        self.st = np.zeros(n_cases)
        self.sx = np.zeros(n_cases)
        self.stt = np.zeros(n_cases)
        self.stx = np.zeros(n_cases)

    def add(self, t, x, mask=None):
        """Add samples: t [s], shape (n,); x [m], shape (n, n_cases); mask like x."""
        tt = (np.asarray(t, dtype=float) - self.t0)[:, None]
        xx = np.asarray(x, dtype=float) - self.x0
        w = np.ones_like(xx) if mask is None else np.asarray(mask, dtype=float)
        self.n += w.sum(axis=0)
        self.st += (w * tt).sum(axis=0)
        self.sx += (w * xx).sum(axis=0)
        self.stt += (w * tt * tt).sum(axis=0)
        self.stx += (w * tt * xx).sum(axis=0)

    def select(self, keep):
        """Keep only the cases ``keep``."""
        for name in ('x0', 'n', 'st', 'sx', 'stt', 'stx'):
            setattr(self, name, getattr(self, name)[keep])

    def slope(self):
        """Return the slope [m/s] per case (NaN with fewer than two samples)."""
        den = self.n * self.stt - self.st ** 2
        with np.errstate(invalid='ignore', divide='ignore'):
            return np.where(self.n >= 2, (self.n * self.stx - self.st * self.sx) / den, np.nan)
