"""Closed-form resistances (thesis Eq 2.7–2.13, 2.34–2.37) against numerical integration of the same law."""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from terramech.errors import ParameterError
from terramech.laws.bearing import bearing_capacity_factors
from terramech.laws.pressure import bekker
from terramech.laws.resistance import (bekker_plate_compaction_resistance, bekker_plate_sinkage,
                                       bekker_towed_sinkage, bekker_tyre_compaction_resistance,
                                       bekker_wheel_compaction_resistance, bulldozing_resistance,
                                       gee_clough_compaction_resistance, gee_clough_skid_cohesive,
                                       gee_clough_skid_frictional, hetherington_littleton_resistance,
                                       total_rolling_resistance, tyre_flexing_resistance)

# Bekker values of a sandy loam (Wong 2001 Table 2.3 order of magnitude), SI
KC, KPHI = 5.0e3, 1.2e6
QUAD_RTOL = 1e-9  # quad of a smooth power law is accurate to ~1e-12; 1e-9 leaves room for the root search


def _compaction_work(width, z0, n):
    """b·∫₀^z0 p dz: the work per unit travel of pressing a rut of depth z0, by quadrature."""
    return width * quad(lambda z: bekker(z, width, n, KC, KPHI), 0.0, z0, epsabs=0, epsrel=1e-12)[0]


@pytest.mark.parametrize("n", [0.5, 0.9, 1.3])
def test_plate_compaction_resistance_eq_2_7_is_the_compaction_work(n):
    w, b, l = 5e3, 0.3, 1.2
    z0 = bekker_plate_sinkage(w, b, l, n, KC, KPHI)
    assert bekker(z0, b, n, KC, KPHI) * b * l == pytest.approx(w, rel=1e-12)  # the plate carries the load
    assert bekker_plate_compaction_resistance(w, b, l, n, KC, KPHI) == pytest.approx(
        _compaction_work(b, z0, n), rel=QUAD_RTOL)


def _towed_sinkage_numeric(w, b, d, n):
    """Sinkage balancing W = b·∫ p(z(x)) dx over the front arc, z(x) = z0 − x²/D (Bekker's chord)."""

    def carried(z0):
        x0 = math.sqrt(d * z0)
        return b * quad(lambda x: bekker(max(z0 - x * x / d, 0.0), b, n, KC, KPHI), 0.0, x0,
                        epsabs=0, epsrel=1e-12)[0] - w

    return brentq(carried, 1e-9, 0.5 * d, xtol=1e-15, rtol=1e-13)


def test_towed_sinkage_eq_2_9_is_exact_for_linear_soil():
    # For n = 1 Bekker's replacement of B(n+1, 1/2)/2 by (3 − n)/3 is exact (both 2/3).
    w, b, d = 3e3, 0.25, 0.8
    assert bekker_towed_sinkage(w, b, d, 1.0, KC, KPHI) == pytest.approx(_towed_sinkage_numeric(w, b, d, 1.0),
                                                                        rel=1e-8)


@pytest.mark.parametrize("n", [0.3, 0.5, 0.8, 1.2, 1.5])
def test_towed_sinkage_eq_2_9_within_bekker_approximation(n):
    # Elsewhere the closed form differs from the integral of the same law by Bekker's approximation, at most 9 %
    # in sinkage for 0.1 <= n <= 1.5 (ratio of (3 − n)/3 to B(n+1, 1/2)/2, computed in the docstring's range).
    w, b, d = 3e3, 0.25, 0.8
    closed = bekker_towed_sinkage(w, b, d, n, KC, KPHI)
    numeric = _towed_sinkage_numeric(w, b, d, n)
    assert closed == pytest.approx(numeric, rel=0.09)
    assert closed != pytest.approx(numeric, rel=1e-4)  # and the approximation is visible


@pytest.mark.parametrize("n", [0.5, 1.0, 1.4])
def test_wheel_compaction_resistance_eq_2_8_is_work_to_towed_sinkage(n):
    w, b, d = 3e3, 0.25, 0.8
    z0 = bekker_towed_sinkage(w, b, d, n, KC, KPHI)
    assert bekker_wheel_compaction_resistance(w, b, d, n, KC, KPHI) == pytest.approx(
        _compaction_work(b, z0, n), rel=QUAD_RTOL)


@pytest.mark.parametrize("n", [0.6, 1.1])
def test_tyre_compaction_resistance_eq_2_13_is_work_of_flat_patch(n):
    p_gr, b = 80e3, 0.3
    z = brentq(lambda z: bekker(z, b, n, KC, KPHI) - p_gr, 0.0, 5.0, xtol=1e-16, rtol=1e-14)
    assert bekker_tyre_compaction_resistance(p_gr, b, n, KC, KPHI) == pytest.approx(_compaction_work(b, z, n),
                                                                                   rel=QUAD_RTOL)


def test_bulldozing_vanishes_without_sinkage_and_grows_with_it():
    args = (0.3, 1.0, 5e3, math.radians(30), 15e3)
    assert bulldozing_resistance(0.0, *args) == 0.0
    rb = bulldozing_resistance(np.linspace(0.0, 0.2, 11), *args)
    assert np.all(np.diff(rb) > 0)


def test_bulldozing_wedge_term_scales_with_width():
    # The l0 (rupture-distance) terms do not depend on width: differences between widths isolate the wedge term,
    # whose Kγ uses 2·Nγ/tanφ = 4·(Nq + 1) for Vesić's Nγ.
    z, d, c, phi, gamma = 0.05, 1.0, 5e3, math.radians(30), 15e3
    r1, r2, r4 = (bulldozing_resistance(z, b, d, c, phi, gamma) for b in (0.1, 0.2, 0.4))
    assert (r4 - r2) == pytest.approx(2 * (r2 - r1), rel=1e-12)
    nc, nq, _ = bearing_capacity_factors(phi)
    alpha = math.acos(1 - 2 * z / d)
    wedge = 0.1 * math.sin(alpha + phi) / (2 * math.sin(alpha) * math.cos(phi)) * (
        2 * z * c * (nc - math.tan(phi)) * math.cos(phi) ** 2 + gamma * z * z * (4 * (nq + 1) + 1) * math.cos(phi)**2)
    assert r2 - r1 == pytest.approx(wedge, rel=1e-12)


def test_flexing_resistance_needs_pressure_and_deflection():
    assert tyre_flexing_resistance(0.3, 1.0, 0.0, 0.03, 0.2) == 0.0
    rt = tyre_flexing_resistance(0.3, 1.0, 100e3, np.array([0.01, 0.02, 0.04]), 0.2)
    assert np.all(rt > 0) and np.all(np.diff(rt) > 0)
    # ε → 1 for a very hysteretic tyre: Rt tends to the ε = 1 value, independent of ke
    assert tyre_flexing_resistance(0.3, 1.0, 1e5, 0.03, 0.2, ke=1e4) == pytest.approx(
        tyre_flexing_resistance(0.3, 1.0, 1e5, 0.03, 0.2, ke=1e5), rel=1e-12)


def test_total_resistance_is_the_sum():
    assert total_rolling_resistance(100.0, 20.0, 5.0) == 125.0
    np.testing.assert_allclose(total_rolling_resistance(np.array([1.0, 2.0])), [1.0, 2.0])


def test_gee_clough_reduces_to_bekker_without_skid():
    args = (3e3, 0.25, 0.8, 0.8, KC, KPHI)
    assert gee_clough_compaction_resistance(*args, skid=0.0) == pytest.approx(
        bekker_wheel_compaction_resistance(*args), rel=1e-15)
    assert gee_clough_compaction_resistance(*args, skid=0.2) == pytest.approx(
        bekker_wheel_compaction_resistance(*args) / 1.2 ** (0.8 / 2.6), rel=1e-14)


def test_gee_clough_skid_as_printed_falls_to_zero_towards_ninety_degrees():
    # Both printed forms give a skid that decreases monotonically as θe grows and vanishes at θe → π/2.
    th = np.radians(np.linspace(10, 89, 30))
    for f in (gee_clough_skid_cohesive, gee_clough_skid_frictional):
        i = f(th)
        assert np.all(i > 0) and np.all(np.diff(i) < 0)
        assert f(math.radians(89.9)) < 1e-3


def test_hetherington_littleton_scaling_eq_2_37():
    phi, gamma = math.radians(35), 16e3
    r = hetherington_littleton_resistance(4e3, 0.3, 1.0, gamma, phi)
    _, nq, _ = bearing_capacity_factors(phi)
    assert r == pytest.approx((2 * 4e3**4 / (0.3 * 1.0 * gamma * nq)) ** (1 / 3), rel=1e-14)
    assert hetherington_littleton_resistance(8e3, 0.3, 1.0, gamma, phi) == pytest.approx(2 ** (4 / 3) * r)
    assert hetherington_littleton_resistance(4e3, 0.3, 2.0, gamma, phi) == pytest.approx(2 ** (-2 / 3) * r)
    # a denser, stronger sand resists less
    assert hetherington_littleton_resistance(4e3, 0.3, 1.0, gamma, math.radians(40)) < r


@pytest.mark.parametrize("call, name", [
    (lambda: bekker_plate_sinkage(-1.0, 0.3, 1.0, 1.0, KC, KPHI), "load"),
    (lambda: bekker_plate_sinkage(1.0, 0.3, 0.0, 1.0, KC, KPHI), "length"),
    (lambda: bekker_plate_compaction_resistance(1.0, 0.3, 1.0, 1.0, -KC, -KPHI), "kc + width*kphi"),
    (lambda: bekker_towed_sinkage(1.0, 0.3, 1.0, 3.0, KC, KPHI), "n"),
    (lambda: bekker_wheel_compaction_resistance(1.0, 0.3, 0.0, 1.0, KC, KPHI), "diameter"),
    (lambda: bekker_tyre_compaction_resistance(-1.0, 0.3, 1.0, KC, KPHI), "ground_pressure"),
    (lambda: bulldozing_resistance(0.6, 0.3, 1.0, 1e3, 0.5, 1e4), "sinkage / diameter"),
    (lambda: bulldozing_resistance(0.1, 0.3, 1.0, 1e3, 1.6, 1e4), "friction_angle"),
    (lambda: tyre_flexing_resistance(0.3, 1.0, 1e5, 0.0, 0.2), "deflection / diameter"),
    (lambda: tyre_flexing_resistance(0.3, 1.0, 1e5, 0.03, 0.2, ke=0.0), "ke"),
    (lambda: total_rolling_resistance(1.0, -1.0), "bulldozing"),
    (lambda: gee_clough_compaction_resistance(1.0, 0.3, 1.0, 1.0, KC, KPHI, skid=-0.1), "skid"),
    (lambda: gee_clough_skid_cohesive(math.pi / 2), "entry_angle"),
    (lambda: hetherington_littleton_resistance(1.0, 0.3, 1.0, 0.0, 0.5), "unit_weight"),
])
def test_resistance_bad_input_is_named(call, name):
    with pytest.raises(ParameterError) as info:
        call()
    assert info.value.name == name and info.value.allowed
