"""Shear laws (thesis Eq 2.18, 2.30; design note §4)."""

import math

import numpy as np
import pytest

from terramech.errors import ParameterError
from terramech.laws.shear import janosi_hanamoto, shear_displacement, shear_strength


def test_shear_strength_is_mohr_coulomb():
    assert shear_strength(100e3, 5e3, math.radians(45)) == pytest.approx(105e3, rel=1e-14)
    np.testing.assert_allclose(shear_strength(np.array([0.0, 1e3]), 2e3, 0.0), [2e3, 2e3])


def test_janosi_hanamoto_rises_to_strength_and_one_modulus_gives_63_percent():
    p, c, phi, k = 50e3, 1e3, math.radians(30), 0.02
    tmax = c + p * math.tan(phi)
    assert janosi_hanamoto(0.0, p, c, phi, k) == 0.0
    assert janosi_hanamoto(k, p, c, phi, k) == pytest.approx(tmax * (1 - math.exp(-1)), rel=1e-14)
    assert janosi_hanamoto(50 * k, p, c, phi, k) == pytest.approx(tmax, rel=1e-15)
    j = np.linspace(0, 0.2, 50)
    assert np.all(np.diff(janosi_hanamoto(j, p, c, phi, k)) > 0)


def test_janosi_hanamoto_initial_slope_is_strength_over_modulus():
    p, c, phi, k = 50e3, 1e3, math.radians(30), 0.02
    j = 1e-8
    assert janosi_hanamoto(j, p, c, phi, k) / j == pytest.approx((c + p * math.tan(phi)) / k, rel=1e-6)


def test_janosi_hanamoto_is_odd_in_shear_displacement():
    j = np.linspace(-0.1, 0.1, 21)
    tau = janosi_hanamoto(j, 30e3, 1e3, 0.5, 0.01)
    np.testing.assert_allclose(tau, -tau[::-1], rtol=0, atol=1e-9)


def test_shear_displacement_of_pure_rolling_and_of_locked_wheel():
    r, th0 = 0.4, 0.5
    theta = np.linspace(-0.2, th0, 30)
    # i = 0: j = R·[(θ0 − θ) − (sin θ0 − sin θ)] ≥ 0, zero at entry
    j0 = shear_displacement(theta, th0, 0.0, r)
    assert j0[-1] == 0.0 and np.all(j0[:-1] > 0)
    # i = 1 (spinning in place): j is the arc length R·(θ0 − θ)
    np.testing.assert_allclose(shear_displacement(theta, th0, 0.999999999, r), r * (th0 - theta), atol=1e-9)
    # skid (i = −1): the soil passes faster than the rim turns, j < 0
    assert np.all(shear_displacement(theta[:-1], th0, -1.0, r) < 0)


@pytest.mark.parametrize("call, name", [
    (lambda: shear_strength(1e3, -1.0, 0.3), "cohesion"),
    (lambda: shear_strength(1e3, 1.0, 2.0), "friction_angle"),
    (lambda: janosi_hanamoto(0.01, 1e3, 1.0, 0.3, 0.0), "shear_modulus"),
    (lambda: shear_displacement(0.1, 0.3, 1.0, 0.4), "slip"),
    (lambda: shear_displacement(0.1, 0.3, 0.1, -0.4), "radius"),
])
def test_shear_bad_input_is_named(call, name):
    with pytest.raises(ParameterError) as info:
        call()
    assert info.value.name == name and info.value.allowed


from terramech.laws.shear import (kacigin_guskov, lyasko_shear_modulus, pokrovsky,  # noqa: E402
                                  towed_max_stress_angle, towed_shear_displacement, wong_hump, wong_oida)

P, C, PHI = 40e3, 2e3, math.radians(30)
TMAX = C + P * math.tan(PHI)


def test_wong_hump_peaks_at_kw_with_full_strength():
    kw = 0.01
    j = np.linspace(0, 0.1, 2001)
    tau = wong_hump(j, P, C, PHI, kw)
    assert j[np.argmax(tau)] == pytest.approx(kw, abs=1e-4)  # grid step 5e-5
    assert wong_hump(kw, P, C, PHI, kw) == pytest.approx(TMAX, rel=1e-14)
    assert wong_hump(-kw, P, C, PHI, kw) == pytest.approx(-TMAX, rel=1e-14)


def test_wong_oida_peak_at_kw_and_residual_kr():
    kw, kr = 0.01, 0.6
    assert wong_oida(kw, P, C, PHI, kw, kr) == pytest.approx(TMAX, rel=1e-14)
    assert wong_oida(1.0, P, C, PHI, kw, kr) == pytest.approx(kr * TMAX, rel=1e-10)
    j = np.linspace(-0.2, 0.2, 41)
    tau = wong_oida(j, P, C, PHI, kw, kr)
    np.testing.assert_allclose(tau, -tau[::-1], atol=1e-9)


def test_kacigin_guskov_shear_without_hump_is_tanh_to_friction():
    assert kacigin_guskov(1.0, P, 0.6, 0.0, 0.01) == pytest.approx(0.6 * P, rel=1e-12)
    # with fk > 0 the peak exceeds the residual
    j = np.linspace(0, 0.1, 500)
    tau = kacigin_guskov(j, P, 0.6, 0.5, 0.01)
    assert tau.max() > 1.05 * 0.6 * P and tau[-1] == pytest.approx(0.6 * P, rel=1e-3)


def test_pokrovsky_reduces_to_janosi_hanamoto_thesis_substitution():
    # C1 = 0, C2 = τmax, C3 = 0, C4 = 1/K0 gives Eq 2.18 (thesis §2.3.2)
    j = np.linspace(-0.05, 0.1, 16)
    np.testing.assert_allclose(pokrovsky(j, 0.0, TMAX, 0.0, 1 / 0.02), janosi_hanamoto(j, P, C, PHI, 0.02),
                               rtol=1e-13, atol=1e-9)


def test_lyasko_k0_line_and_its_range():
    assert lyasko_shear_modulus(math.radians(15)) == pytest.approx(0.0039 * 15 - 0.055, rel=1e-12)
    assert lyasko_shear_modulus(math.radians(40)) == pytest.approx(0.101, rel=1e-12)
    np.testing.assert_allclose(lyasko_shear_modulus(np.radians([20, 30])), [0.023, 0.062], rtol=1e-12)
    for bad in (14.9, 40.1, 0.0):
        with pytest.raises(ParameterError) as info:
            lyasko_shear_modulus(math.radians(bad))
        assert info.value.name == "friction_angle [deg]" and "15" in info.value.allowed and "40" in info.value.allowed


def test_towed_max_stress_angle_solves_eq_2_31():
    for phi, slip in [(0.3, -0.1), (0.6, -0.3), (0.0, -0.05)]:
        thm = towed_max_stress_angle(phi, slip)
        lhs = math.tan(math.pi / 4 - phi / 2)
        assert (math.cos(thm) - 1 / (1 - slip)) / math.sin(thm) == pytest.approx(lhs, rel=1e-12)
    assert towed_max_stress_angle(0.5, 0.0) == pytest.approx(0.0, abs=1e-12)
    assert towed_max_stress_angle(0.5, -0.3) > towed_max_stress_angle(0.5, -0.1) > 0


def test_towed_shear_displacement_is_zero_at_entry_and_at_max_stress_angle():
    th0, slip, r = 0.5, -0.2, 0.4
    thm = towed_max_stress_angle(0.5, slip)
    assert towed_shear_displacement(th0, th0, thm, slip, r) == pytest.approx(0.0, abs=1e-15)
    assert towed_shear_displacement(thm, th0, thm, slip, r) == pytest.approx(0.0, abs=1e-15)
    # continuous through θM (front and rear branches meet)
    eps = 1e-9
    assert towed_shear_displacement(thm - eps, th0, thm, slip, r) == pytest.approx(0.0, abs=1e-8)


@pytest.mark.parametrize("call, name", [
    (lambda: wong_hump(0.01, P, C, PHI, 0.0), "shear_modulus_hump"),
    (lambda: wong_oida(0.01, P, C, PHI, 0.01, 1.5), "residual_ratio"),
    (lambda: kacigin_guskov(0.01, P, 0.0, 0.1, 0.01), "fm"),
    (lambda: pokrovsky(0.01, 1.0, 1.0, 0.0, 0.0), "c4"),
    (lambda: towed_max_stress_angle(0.5, 0.1), "slip"),
    (lambda: towed_shear_displacement(0.1, 0.1, 0.2, -0.1, 0.4), "entry_angle"),
])
def test_other_shear_laws_bad_input_is_named(call, name):
    with pytest.raises(ParameterError) as info:
        call()
    assert info.value.name == name and info.value.allowed
