"""
The oil's content law with entrained air (MODEL.md §7.3), against the formula itself.

model/oil.py derives the mixture's density from its volume per unit of liquid,
v(p) = (1 - alpha)(1 - (p - p_atm)/beta_l) + alpha p_atm/p, and inverts it in closed
form; the tests hold it to MODEL.md's beta_eff(p), written out here independently, and to
its own inverse.
"""

import numpy as np
import pytest

from hybrid_actuator_sim.model import load_preset
from hybrid_actuator_sim.model.derived import derive
from hybrid_actuator_sim.model.oil import AeratedOil, P_ATM, PadeOil, oil_law

BETA_L = 1.793e9  # Pa, Mobil DTE-20 datasheet without air (260 ksi, MODEL.md §6)
RATING = 6.895e6  # Pa, 1000 psi


def model_md_beta_eff(P, alpha, beta_l=BETA_L, n=1.0):
    """MODEL.md §7.3 as written: 1/beta_eff = [(1-a)/beta_l + a (p_atm/p)^(1/n)/(n p)] / [...]."""
    p = P + P_ATM
    air = alpha * (P_ATM / p) ** (1.0 / n)
    return ((1.0 - alpha) + air) / ((1.0 - alpha) / beta_l + air / (n * p))


@pytest.mark.parametrize('alpha', [0.002, 0.026, 0.1])
@pytest.mark.parametrize('bias', [0.0, 0.69e6, 2.0685e6])
def test_the_mixture_law_inverts_and_its_tangent_is_model_md_beta_eff(alpha, bias):
    """
    pressure(content(P)) = P from near vacuum to the rating, and -D/(dD/dP) = beta_eff.

    The tangent modulus of D = v_b / v is -v / (dv/dp) = MODEL.md's beta_eff with the
    liquid's volume (1 - alpha)(1 - (p - p_atm)/beta_l) in place of (1 - alpha): equal
    within (p - p_atm)/beta_l, 0.4 % at the rating; it is checked to 0.5 %. D is 1 at the
    bias, so rho0 stays the density at the bias.
    """
    oil = AeratedOil(BETA_L, alpha, bias, RATING)
    P = np.concatenate([np.linspace(3e3 - P_ATM, 0.0, 50), np.linspace(0.0, RATING, 50)[1:]])
    D = oil.content(P)
    assert oil.content(bias) == pytest.approx(1.0, abs=1e-15)
    assert np.all(np.diff(D) > 0)  # more oil per volume at a higher pressure
    np.testing.assert_allclose(oil.pressure(D), P, rtol=1e-12, atol=1e-6)
    dP = 1.0
    tangent = D / ((oil.content(P + dP) - oil.content(P - dP)) / (2 * dP))
    np.testing.assert_allclose(oil.modulus(P), tangent, rtol=1e-5)
    np.testing.assert_allclose(oil.modulus(P), model_md_beta_eff(P, alpha), rtol=5e-3)


def test_air_is_soft_near_vacuum_and_stiff_at_the_bias():
    """
    The §7.3 trends in numbers: 2.6 % air gives the authors' 550 MPa near 200 psi.

    Near vacuum the air's term alpha p_atm/p^2 rules the compressibility: at 3 kPa
    absolute beta_eff = v p^2 / (alpha p_atm) with v = (1 - alpha) + alpha p_atm/p = 1.85,
    6.3 kPa, so a pump's suction stroke expands the air instead of pulling the oil into
    tension. At 1.38 MPa gauge (200 psi), 550 MPa (MODEL.md §6: the authors' per-test
    fit); at the rating it nears the liquid's 1.79 GPa.
    """
    oil = AeratedOil(BETA_L, 0.026, 2.0685e6, RATING)
    c, p = 0.026 * P_ATM, 3e3
    assert oil.modulus(p - P_ATM) == pytest.approx((0.974 + c / p) * p * p / c, rel=1e-3)
    assert oil.modulus(1.379e6) == pytest.approx(550e6, rel=0.05)
    assert 0.85 * BETA_L < oil.stability_modulus < BETA_L
    # A content short of its volume is a lower absolute pressure, never below zero.
    assert oil.pressure(0.0) == pytest.approx(-P_ATM)
    assert oil.pressure(-0.1) < -P_ATM  # the caller's "ran dry" test sees it


def test_air_off_is_the_reference_models_constant_beta():
    """With air_fraction 0 the law is the Pade form of §3, and the stability bound is beta."""
    p = load_preset('pmn_pt')
    d = derive(p)
    assert isinstance(d.oil, PadeOil)
    assert d.beta == p.bulk_modulus and d.oil.modulus(1e6) == p.bulk_modulus
    y = 1e6 / p.bulk_modulus
    assert d.oil.content(1e6) == pytest.approx((2 + y) / (2 - y), rel=1e-15)


def test_with_air_the_stability_bound_is_the_largest_beta_eff_up_to_the_rating():
    """The acoustics and the step rule see beta_eff(P_rated), the stiffest the oil gets."""
    p = load_preset('pmn_pt').with_overrides(air_fraction=0.02, bulk_modulus=BETA_L,
                                             bias_pressure=2.0685e6,
                                             cavitation_pressure=3e3 - P_ATM)
    d = derive(p)
    assert d.beta == pytest.approx(model_md_beta_eff(p.pressure_rating, 0.02), rel=5e-3)
    assert d.c_wave == pytest.approx(np.sqrt(d.beta / p.oil_density))


@pytest.mark.parametrize('alpha', [0.0, 0.0126, 0.055])
def test_compliant_walls_add_their_give_in_series_with_the_oil(alpha):
    """
    Merritt's effective modulus: 1/beta_e = 1/beta_oil(P) + c_w, at every working pressure.

    A volume whose walls give dV/V = c_w dP takes c_w more oil per pascal than a rigid one,
    so the compliances add. Without air that is exact (the Pade law's beta in series). With
    air the law folds the walls into the liquid's share, (1 - alpha)(1 - ...) of the
    volume, so it is held to MODEL.md's beta_eff in series with c_w from 100 psi to the
    rating within what the law's linear liquid term costs at the rating (the first test):
    (p - p_atm)/beta' with beta' the liquid and walls in series, 1.1 % here; near vacuum
    the air rules either way. Rigid walls (0) give the law of the bare oil, field for field.
    """
    c_w = 1.0e-9  # 1/Pa: walls as soft as a 1 GPa oil
    base = load_preset('pmn_pt_hardware').with_overrides(air_fraction=alpha)
    rigid, walled = (oil_law(base.with_overrides(wall_compliance=c)) for c in (0.0, c_w))
    if alpha == 0.0:
        assert rigid == PadeOil(base.bulk_modulus, base.bias_pressure)
        assert walled.modulus(1e6) == pytest.approx(1 / (1 / base.bulk_modulus + c_w),
                                                    rel=1e-15)
        return
    assert rigid == AeratedOil(base.bulk_modulus, alpha, base.bias_pressure,
                               base.pressure_rating)
    P = np.linspace(0.6895e6, RATING, 30)
    merritt = 1.0 / (1.0 / model_md_beta_eff(P, alpha, base.bulk_modulus) + c_w)
    linear_term = (RATING - P_ATM) * (1.0 / base.bulk_modulus + c_w)
    np.testing.assert_allclose(walled.modulus(P), merritt, rtol=linear_term / (1 - linear_term))
    # The walls' give does not fall with pressure, as the air's does: beta moves less.
    lo, hi = 0.6895e6, 2.0685e6  # 100 and 300 psi
    assert (walled.modulus(hi) / walled.modulus(lo)
            < rigid.modulus(hi) / rigid.modulus(lo))


def test_a_floor_below_absolute_vacuum_is_refused_with_air():
    p = load_preset('pmn_pt')  # its floor is in the reference sets' datum, below -1 atm
    with pytest.raises(ValueError, match=r'cavitation_pressure = .*above -101325 Pa'):
        oil_law(p.with_overrides(air_fraction=0.01))


def _run_lines(lines, **scope):
    scope['sqrt'] = np.sqrt
    exec('\n'.join(lines), scope)
    return scope


@pytest.mark.parametrize('oil', [PadeOil(1.5e9, 0.0), PadeOil(1.5e9, 2.0685e6),
                                 AeratedOil(BETA_L, 0.0093, 0.6895e6, RATING),
                                 AeratedOil(BETA_L, 0.068, 2.0685e6, RATING)],
                         ids=['pade', 'pade-biased', 'air-51mm', 'air-pmn'])
def test_the_kernel_text_of_each_law_is_the_law(oil):
    """
    The text the real-time step runs gives what the law's functions give.

    content_text at P is content(P); pressure_lines (the records, any content) and
    acting_lines (the step, only above the cavitation floor's content, so D > 0: the
    aerated root divided through by D) are both pressure(D), from the floor at 3 kPa
    absolute to the rating.
    """
    P = np.concatenate([np.linspace(3e3 - P_ATM, 0.0, 40), np.linspace(0.0, RATING, 40)[1:]])
    scope = _run_lines([f'D = {oil.content_text("P")}'], P=P)
    np.testing.assert_allclose(scope['D'], oil.content(P), rtol=1e-14)
    D = oil.content(P)
    for lines in (oil.pressure_lines('E', 'D'), oil.acting_lines('E', 'D')):
        np.testing.assert_allclose(_run_lines(lines, D=D)['E'], P, rtol=1e-12, atol=1e-6)
