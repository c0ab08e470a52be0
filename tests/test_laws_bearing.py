"""Bearing capacity factors, shape factors, bearing capacity and Gazetas stiffness (design note §3, thesis Eq 3.1)."""

import math

import numpy as np
import pytest

from terramech.errors import ParameterError
from terramech.laws.bearing import (bearing_capacity, bearing_capacity_factors, gazetas_vertical_stiffness,
                                    shape_factors)

# Vesić (1973) bearing capacity factors as tabulated in Das, Principles of Foundation Engineering (Table 3.3,
# "Bearing capacity factors", Nγ = 2(Nq + 1)tanφ), printed to two decimals.
VESIC_TABLE = {  # φ [deg]: (Nc, Nq, Nγ)
    10: (8.35, 2.47, 1.22),
    20: (14.83, 6.40, 5.39),
    25: (20.72, 10.66, 10.88),
    30: (30.14, 18.40, 22.40),
    35: (46.12, 33.30, 48.03),
    40: (75.31, 64.20, 109.41),
}


def test_nc_at_zero_friction_is_prandtl_pi_plus_two():
    nc, nq, ng = bearing_capacity_factors(0.0)
    assert nc == pytest.approx(math.pi + 2.0, rel=1e-15)
    assert nq == pytest.approx(1.0, rel=1e-15)
    assert ng == 0.0


@pytest.mark.parametrize("phi", [1e-12, 1e-8, 1e-5, 1e-3])
def test_nc_tends_to_prandtl_value_along_its_series(phi):
    # (Nq − 1)/tanφ = (π + 2) + (2 + 2π + π²/2)·φ + O(φ²): no cancellation error near φ = 0, so the computed
    # value follows the series to within the O(φ²) term (bound 100·φ²) plus rounding (1e-14).
    slope = 2 + 2 * math.pi + math.pi**2 / 2
    nc = bearing_capacity_factors(phi)[0]
    assert abs(nc - (math.pi + 2 + slope * phi)) <= 100 * phi**2 + 1e-14


@pytest.mark.parametrize("phi_deg", sorted(VESIC_TABLE))
def test_factors_match_vesic_table(phi_deg):
    # Tolerance 0.006 absolute: the table is rounded to two decimals (±0.005).
    got = bearing_capacity_factors(math.radians(phi_deg))
    for value, table in zip(got, VESIC_TABLE[phi_deg]):
        assert value == pytest.approx(table, abs=0.006)


def test_factors_vectorise_like_scalars():
    phis = np.radians([0.0, 10.0, 30.0])
    arrays = bearing_capacity_factors(phis)
    for k, phi in enumerate(phis):
        for a, s in zip(arrays, bearing_capacity_factors(float(phi))):
            assert a[k] == pytest.approx(s, rel=1e-14)


def test_shape_factors_of_a_strip_are_one_and_of_a_square_follow_de_beer():
    phi = math.radians(30.0)
    assert shape_factors(phi, 1.0, np.inf) == pytest.approx((1.0, 1.0, 1.0))
    nc, nq, _ = bearing_capacity_factors(phi)
    sc, sq, sg = shape_factors(phi, 2.0, 2.0)
    assert (sc, sq, sg) == pytest.approx((1 + nq / nc, 1 + math.tan(phi), 0.6), rel=1e-14)


def test_cohesive_strip_carries_prandtl_load():
    # Undrained strip footing: q = (π + 2)·c, independent of width and unit weight (Nγ = 0 at φ = 0).
    for width in (0.1, 1.0):
        assert bearing_capacity(10e3, 0.0, 18e3, width, np.inf) == pytest.approx((math.pi + 2) * 10e3, rel=1e-14)


def test_bearing_capacity_is_the_sum_of_its_three_terms():
    c, phi, gamma, b, l, q0 = 5e3, math.radians(25), 16e3, 0.3, 0.9, 2e3
    nc, nq, ng = bearing_capacity_factors(phi)
    sc, sq, sg = shape_factors(phi, b, l)
    expected = c * nc * sc + q0 * nq * sq + 0.5 * gamma * b * ng * sg
    assert bearing_capacity(c, phi, gamma, b, l, surcharge=q0) == pytest.approx(expected, rel=1e-14)
    # each term separately (the others zeroed)
    assert bearing_capacity(0.0, phi, gamma, b, l) == pytest.approx(0.5 * gamma * b * ng * sg, rel=1e-14)


def test_gazetas_square_agrees_with_equivalent_circle_of_thesis_eq_3_1():
    # Thesis Eq 3.1 prints the equivalent-circle stiffness 4·G·R0/(1 − ν) with R0 = sqrt(B·L/π); Gazetas's
    # rectangle formula and the circle agree within 1 % for a square (Gazetas 1991 chart).
    e, nu, b = 10e6, 0.3, 0.5
    g = e / (2 * (1 + nu))
    circle = 4 * g * math.sqrt(b * b / math.pi) / (1 - nu)
    assert gazetas_vertical_stiffness(e, nu, b, b) == pytest.approx(circle, rel=0.01)


def test_gazetas_stiffness_scales_with_size_and_modulus():
    # Elastic half-space: K is homogeneous of degree one in the footing size and linear in E.
    k1 = gazetas_vertical_stiffness(10e6, 0.3, 0.2, 0.6)
    assert gazetas_vertical_stiffness(10e6, 0.3, 0.4, 1.2) == pytest.approx(2 * k1, rel=1e-14)
    assert gazetas_vertical_stiffness(30e6, 0.3, 0.2, 0.6) == pytest.approx(3 * k1, rel=1e-14)


@pytest.mark.parametrize("call, name", [
    (lambda: bearing_capacity_factors(math.radians(90.0)), "friction_angle"),
    (lambda: bearing_capacity_factors(-0.1), "friction_angle"),
    (lambda: bearing_capacity_factors(math.radians(89.8)), "friction_angle"),  # Nq would overflow
    (lambda: bearing_capacity_factors([0.1, float("nan")]), "friction_angle"),
    (lambda: shape_factors(0.3, 2.0, 1.0), "width"),
    (lambda: shape_factors(0.3, 0.0, 1.0), "width"),
    (lambda: shape_factors(0.3, 1.0, -1.0), "length"),
    (lambda: bearing_capacity(-1.0, 0.3, 1e4, 1.0, 2.0), "cohesion"),
    (lambda: bearing_capacity(1.0, 0.3, -1e4, 1.0, 2.0), "unit_weight"),
    (lambda: bearing_capacity(1.0, 0.3, 1e4, 1.0, 2.0, surcharge=-5.0), "surcharge"),
    (lambda: gazetas_vertical_stiffness(0.0, 0.3, 1.0, 2.0), "youngs_modulus"),
    (lambda: gazetas_vertical_stiffness(1e6, 0.5, 1.0, 2.0), "poisson_ratio"),
])
def test_bad_input_names_the_parameter_and_its_range(call, name):
    with pytest.raises(ParameterError) as info:
        call()
    assert info.value.name == name
    assert info.value.allowed  # the allowed range is stated
    assert name in str(info.value)
