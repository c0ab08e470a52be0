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
