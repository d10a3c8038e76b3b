"""
The oil's content law: density and bulk modulus against pressure, defined once.

Every oil volume V at gauge pressure P holds V D(P) of oil, D = rho/rho0, with D(P_b) = 1:
rho0 is the density at the bias pressure. Two laws, chosen by ``air_fraction``:

- :class:`PadeOil` (``air_fraction`` 0, the reference model, MODEL.md §3): one constant
  ``bulk_modulus`` beta. D = (2 beta + p)/(2 beta - p), p = P - P_b, the [1/1] Pade form of
  §3's exp(p/beta) (model/conservation.py says why);
- :class:`AeratedOil` (MODEL.md §7.3): a liquid of bulk modulus beta_l (``bulk_modulus``)
  with entrained air, volume fraction alpha at the atmosphere. Per unit of liquid at the
  atmosphere, the mixture's volume at absolute pressure p = P + p_atm is

      v(p) = (1 - alpha) (1 - (p - p_atm)/beta_l) + alpha p_atm / p

  the air isothermal (n = 1) and the liquid linear in pressure. Then D = v(P_b)/v(P), and
  the tangent modulus -v/(dv/dp) is §7.3's beta_eff(p) (its liquid term has (1 - alpha)
  (1 - ...) for (1 - alpha), a 1e-3 difference at the rating). Isothermal, because it makes
  the inverse a quadratic with a closed form, which the real-time step evaluates per
  volume per step; small bubbles at 100-1000 Hz exchange heat with the oil on that time
  scale, and the fit absorbs the rest into alpha. The pressure cannot reach absolute zero:
  a content short of its volume expands the air (the soft floor of §7.3), and the
  cavitation floor P_cav holds below that as in the reference model.

Compliant walls (``wall_compliance`` c_w > 0) add their give to the oil's, in series
(:func:`in_series_with_walls`): pressure-independent, where the air's compliance falls
as 1/p^2, so they weaken how far the bias moves beta_eff.

Each law gives the functions the RK4 reference and the analyses use (vectorised), and the
text the real-time kernel is generated from (the same formulae, the constants folded):
``content_text``, ``pressure_lines``, ``acting_lines`` and ``density_series``, so the
kernel's generator never asks which law it has.
"""

from dataclasses import dataclass
import functools

import numpy as np

__all__ = ['P_ATM', 'PadeOil', 'AeratedOil', 'in_series_with_walls', 'oil_law']

P_ATM = 101325.0  # Pa, the atmosphere the air fraction is given at


def _lit(value):
    return repr(float(value))


@dataclass(frozen=True)
class PadeOil:
    """MODEL.md §3's oil: one constant bulk modulus ``beta`` [Pa] about ``P_b`` [Pa]."""

    beta: float
    P_b: float

    def content(self, P):
        """Return D = rho/rho0 at gauge pressure(s) ``P`` [Pa]."""
        p = P - self.P_b
        return (2.0 * self.beta + p) / (2.0 * self.beta - p)

    def pressure(self, D):
        """Return the gauge pressure [Pa] of content(s) ``D``."""
        return self.P_b + 2.0 * self.beta * (D - 1.0) / (D + 1.0)

    def modulus(self, P):
        """Return the bulk modulus [Pa] §3's pressure equations use: beta, constant."""
        return self.beta

    def density_ratio(self, P):
        """Return rho/rho0 = exp((P - P_b)/beta), MODEL.md §3 as the RK4 reference has it."""
        return np.exp((P - self.P_b) / self.beta)

    def scaled(self, factor):
        """Return this oil with its modulus times ``factor`` (a fault's air ingress)."""
        return PadeOil(self.beta * factor, self.P_b)

    @property
    def stability_modulus(self):
        """Return the largest modulus the oil reaches [Pa]: beta."""
        return self.beta

    # --- the kernel's text: the same formulae, constants folded ------------------------
    def content_text(self, pressure):
        """Return the text of D at the pressure named ``pressure`` (as :meth:`content`)."""
        two_beta = _lit(2.0 * self.beta)
        p = pressure if self.P_b == 0.0 else f'({pressure} - {_lit(self.P_b)})'
        return f'({two_beta} + {p}) / ({two_beta} - {p})'

    def pressure_lines(self, target, content):
        """
        Return the line setting ``target`` to the gauge pressure of ``content``.

        :meth:`pressure` as P_b + 2 beta - 4 beta / (D + 1): one division and two
        additions per volume per step.
        """
        return [f'{target} = {_lit(self.P_b + 2.0 * self.beta)} - {_lit(4.0 * self.beta)} '
                f'/ ({content} + 1.0)']

    def acting_lines(self, target, content):
        """Return :meth:`pressure_lines`, for a content above the cavitation floor's."""
        return self.pressure_lines(target, content)

    def acting_modulus_lines(self, target, content, modulus):
        """Return :meth:`acting_lines`, and ``modulus`` set to beta_eff there: the constant."""
        return self.acting_lines(target, content) + [f'{modulus} = {_lit(self.beta)}']

    def density_series(self):
        """
        Return (s1, s2): rho0/rho(P) ~ 1 - s1 dp + s2 dp^2, dp = P - P_b.

        exp(-dp/beta) to second order, as :meth:`density_ratio` has it.
        """
        return 1.0 / self.beta, 0.5 / (self.beta * self.beta)


@dataclass(frozen=True)
class AeratedOil:
    """
    MODEL.md §7.3's oil: liquid modulus ``beta_l`` [Pa], air fraction ``alpha`` at P_ATM.

    ``P_b`` [Pa, gauge] is where D = 1; ``P_max`` [Pa, gauge] the highest pressure the
    stability bound covers (the rating).
    """

    beta_l: float
    alpha: float
    P_b: float
    P_max: float

    # v(p) = A0 - k p + c / p with p absolute; v_b = v(P_b + p_atm). Computed once per law:
    # the RK4 right-hand side reads them on every evaluation.
    @functools.cached_property
    def _k(self):
        return (1.0 - self.alpha) / self.beta_l

    @functools.cached_property
    def _c(self):
        return self.alpha * P_ATM

    @functools.cached_property
    def _A0(self):
        return (1.0 - self.alpha) * (1.0 + P_ATM / self.beta_l)

    @functools.cached_property
    def _v_b(self):
        p = self.P_b + P_ATM
        return self._A0 - self._k * p + self._c / p

    def content(self, P):
        """
        Return D = v(P_b)/v(P) at gauge pressure(s) ``P`` [Pa].

        Written as v_b p / ((A0 - k p) p + c), p absolute, so that a volume run dry (D = 0,
        the pressure at absolute zero: column separation) maps back to D = 0, not to a
        division by zero.
        """
        p = P + P_ATM
        return self._v_b * p / ((self._A0 - self._k * p) * p + self._c)

    def pressure(self, D):
        """
        Return the gauge pressure [Pa] of content(s) ``D``: v(p) = v_b / D solved for p.

        k p^2 + (v_b/D - A0) p - c = 0; times D, with w = v_b - A0 D, the positive root is
        p = 2 c D / (w + sqrt(w^2 + 4 k c D^2)): no division by D, and D <= 0 (a volume
        run dry) gives p <= 0, under the cavitation floor, where the caller stops.
        """
        w = self._v_b - self._A0 * D
        return (2.0 * self._c * D / (w + np.sqrt(w * w + 4.0 * self._k * self._c * D * D))
                - P_ATM)

    def modulus(self, P):
        """Return beta_eff [Pa] at gauge pressure(s) ``P``: -v / (dv/dp), 0 at vacuum."""
        p = P + P_ATM
        return ((self._A0 - self._k * p) * p + self._c) * p / (self._k * p * p + self._c)

    def density_ratio(self, P):
        """Return rho/rho0 at ``P``: the content D (the air's own mass is negligible)."""
        return self.content(P)

    def scaled(self, factor):
        """Return this oil with its liquid modulus times ``factor`` (a fault's air ingress)."""
        return AeratedOil(self.beta_l * factor, self.alpha, self.P_b, self.P_max)

    @property
    def stability_modulus(self):
        """Return the largest modulus up to the rating [Pa]: beta_eff(P_max)."""
        return float(self.modulus(self.P_max))

    # --- the kernel's text: the same formulae, constants folded ------------------------
    def content_text(self, pressure):
        """Return the text of D at the pressure named ``pressure`` (as :meth:`content`)."""
        p = f'({pressure} + {_lit(P_ATM)})'
        return (f'{_lit(self._v_b)} * {p} / (({_lit(self._A0 - self._k * P_ATM)} - '
                f'{_lit(self._k)} * {pressure}) * {p} + {_lit(self._c)})')

    def pressure_lines(self, target, content):
        """Return the lines setting ``target`` to the gauge pressure of ``content``."""
        return [f'w_oil = {_lit(self._v_b)} - {_lit(self._A0)} * {content}',
                f'{target} = {_lit(2.0 * self._c)} * {content} / (w_oil + sqrt(w_oil * w_oil + '
                f'{_lit(4.0 * self._k * self._c)} * {content} * {content})) - {_lit(P_ATM)}']

    def acting_lines(self, target, content):
        """
        Return the lines of :meth:`pressure_lines` for a content above the cavitation floor's.

        The kernel calls them only there, so D > 0, and the root divides through by D:
        with u = w/D = v_b/D - A0, p = 2 c / (u + sqrt(u^2 + 4 k c)). The same root with
        four multiplications fewer and one division more; the step forms it per volume,
        the oil law's largest cost.
        """
        return [f'u_oil = {_lit(self._v_b)} / {content} - {_lit(self._A0)}',
                f'{target} = {_lit(2.0 * self._c)} / (u_oil + sqrt(u_oil * u_oil + '
                f'{_lit(4.0 * self._k * self._c)})) - {_lit(P_ATM)}']

    def acting_modulus_lines(self, target, content, modulus):
        """
        Return :meth:`acting_lines`, and ``modulus`` set to beta_eff at that pressure.

        From the root's own terms, not :meth:`modulus`'s polynomial: with r = sqrt(u^2 +
        4 k c) and p = 2 c / (u + r), 4 k c = r^2 - u^2 makes k + c / p^2 = r / p, so
        beta_eff = v / (k + c / p^2) = (v_b / D) p / r: two products and a division.
        """
        return [f'u_oil = {_lit(self._v_b)} / {content} - {_lit(self._A0)}',
                f'r_oil = sqrt(u_oil * u_oil + {_lit(4.0 * self._k * self._c)})',
                f'p_oil = {_lit(2.0 * self._c)} / (u_oil + r_oil)',
                f'{target} = p_oil - {_lit(P_ATM)}',
                f'{modulus} = {_lit(self._v_b)} * p_oil / ({content} * r_oil)']

    def density_series(self):
        """
        Return (s1, s2): rho0/rho(P) = v(P)/v_b ~ 1 - s1 dp + s2 dp^2, dp = P - P_b.

        The Taylor series about the bias, for the discharge loss's density; exact
        derivatives of v: v' = -k - c/p^2, v'' = 2 c/p^3.
        """
        p = self.P_b + P_ATM
        v_b = self._v_b
        return (self._k + self._c / (p * p)) / v_b, self._c / (p ** 3) / v_b


def in_series_with_walls(beta, wall_compliance):
    """
    Return the modulus [Pa] of oil of modulus ``beta`` in walls of ``wall_compliance`` [1/Pa].

    Merritt's effective bulk modulus, 1/beta_e = 1/beta + c_w: a volume whose walls give
    dV/V = c_w dP holds, per unit of pressure, c_w more oil than rigid walls would. It is
    folded into the liquid's term (the Pade law's beta, the aerated law's beta_l): the
    walls then scale with the liquid's share of the volume, (1 - alpha)(1 - ...), which
    differs from 1 only where the air rules the compliance anyway, and the closed-form
    root stays. ``wall_compliance`` 0 returns ``beta`` itself, so rigid walls are the
    reference arithmetic.
    """
    if wall_compliance == 0.0:
        return beta
    return 1.0 / (1.0 / beta + wall_compliance)


def oil_law(params):
    """Return the content law of parameter set ``params`` (module text)."""
    beta = in_series_with_walls(params.bulk_modulus, params.wall_compliance)
    if params.air_fraction == 0.0:
        return PadeOil(beta, params.bias_pressure)
    if params.cavitation_pressure <= -P_ATM:
        raise ValueError(f'cavitation_pressure = {params.cavitation_pressure:g} Pa: with '
                         f'air_fraction > 0 pressures are gauge against {P_ATM:g} Pa, so the '
                         f'floor must lie above {-P_ATM:g} Pa (absolute vacuum)')
    return AeratedOil(beta, params.air_fraction, params.bias_pressure,
                      max(params.pressure_rating, params.bias_pressure))
