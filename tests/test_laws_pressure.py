"""Plate pressure–sinkage laws (thesis Eq 2.6, 2.14/2.15, 2.25; design note §3)."""

import math

import numpy as np
import pytest

from terramech.errors import ParameterError, SoilFailureError
from terramech.laws.bearing import bearing_capacity
from terramech.laws.pressure import (bekker, bekker_for_soil, lsa, lsa_for_soil, lsa_sinkage, lsa_sinkage_for_soil,
                                     reece, reece_for_soil, reece_k1k2, rigid_plate_factor)
from terramech.soil import BekkerSoil, ReeceSoil, Soil, get_soil

# A frictional-cohesive soil (SI): c, φ, γ, E, ν, H
SOIL = dict(cohesion=2e3, friction_angle=math.radians(30), unit_weight=15e3, youngs_modulus=10e6,
            poisson_ratio=0.3, hardpan_depth=0.5)


def _lsa(z, b, l, **over):
    return lsa(z, b, l, **{**SOIL, **over})


# ---------------------------------------------------------------------------------------------------- omega
def test_omega_of_a_square_is_the_closed_form():
    # m = 1: ω = 0.79·(2/π)·2·ln(1 + √2) = 0.79·(4/π)·asinh(1)
    assert rigid_plate_factor(0.3, 0.3) == pytest.approx(0.79 * 4 / math.pi * math.asinh(1.0), rel=1e-14)


@pytest.mark.parametrize("m", [50.0, 200.0, 1000.0])
def test_omega_of_long_strips_tends_to_log_asymptote(m):
    # m → ∞: ω = 0.79·(2/π)·(1 + ln 2m) + O(1/m²); tolerance 1/m² (the neglected term is 1/(4m²)·0.5).
    asym = 0.79 * 2 / math.pi * (1 + math.log(2 * m))
    assert rigid_plate_factor(1.0, m) == pytest.approx(asym, abs=1.0 / m**2)


def test_omega_depends_on_aspect_ratio_only_and_grows_with_it():
    assert rigid_plate_factor(0.1, 0.3) == pytest.approx(rigid_plate_factor(1.0, 3.0), rel=1e-14)
    w = rigid_plate_factor(1.0, np.array([1.0, 2.0, 5.0, 10.0]))
    assert np.all(np.diff(w) > 0)


# ---------------------------------------------------------------------------------------------------------- LSA
def test_lsa_is_zero_at_zero_sinkage_without_warning():
    p = _lsa(np.array([0.0, 1e-3]), 0.1, 0.3)
    assert p[0] == 0.0 and p[1] > 0.0
    assert _lsa(0.0, 0.1, 0.3) == 0.0


def test_rounding_level_negative_sinkage_counts_as_zero():
    # a wheel's R·(cos θ − cos θ0) can come out at −1e-17 at the entry angle: that is z = 0, not an error
    np.testing.assert_array_equal(_lsa(np.array([-1e-17, -1e-12, 0.0]), 0.1, 0.3), [0.0, 0.0, 0.0])
    assert bekker(-1e-16, 0.1, 0.5, 1e3, 1e5) == 0.0


def test_lsa_small_sinkage_slope_is_the_elastic_plate_settlement():
    b, l = 0.1, 0.3
    d2 = 2 / math.pi * math.atan(SOIL["hardpan_depth"] / b)
    slope = SOIL["youngs_modulus"] / (d2 * rigid_plate_factor(b, l) * b * (1 - SOIL["poisson_ratio"] ** 2))
    z = 1e-9  # p(z)/z − slope = O(z): relative error ~ z·slope/Bi ≈ 1e-5
    assert _lsa(z, b, l) / z == pytest.approx(slope, rel=1e-4)


def test_lsa_deep_layer_tends_to_bearing_capacity():
    # H ≫ B and E → large: D1, D2 → 1 and the elastic term vanishes, so p → Bi(z) (surcharge γ·z).
    b, l, z = 0.1, 0.2, 0.05
    p = _lsa(z, b, l, hardpan_depth=1e3, youngs_modulus=1e13)
    bi = bearing_capacity(SOIL["cohesion"], SOIL["friction_angle"], SOIL["unit_weight"], b, l,
                          surcharge=SOIL["unit_weight"] * z)
    # remaining departure: 1 − D1 ≈ 2B/(π²·H/2)... ≈ 1e-4, elastic term ≈ ω·B·Bi/(E·z) ≈ 1e-9
    assert p == pytest.approx(bi, rel=3e-4)


def test_lsa_grows_without_bound_as_plate_reaches_hardpan():
    h = SOIL["hardpan_depth"]
    z = h * (1 - np.logspace(-1, -9, 9))
    p = _lsa(z, 0.1, 0.3)
    assert np.all(np.diff(p) > 0)
    assert p[-1] > 1e4 * p[0]


def test_lsa_increases_monotonically_with_sinkage():
    p = _lsa(np.linspace(0, 0.49, 500), 0.1, 0.3)
    assert np.all(np.diff(p) > 0)


def test_longer_plate_reaches_given_sinkage_at_lower_pressure_fig_6_7():
    # Thesis Fig 6.7 (frictional sand, LSA): "by increasing the length of the rectangular plate the state of
    # maximum vertical penetration is reached at lower pressures"; Bekker's law sees only the smaller side, so
    # its curves of the same plates coincide.  (At sinkages below about B/2 the reconstructed law orders the
    # other way for sand: Vesić's sγ = 1 − 0.4·B/L makes the γ·B term of a square smaller than a strip's.)
    soil = get_soil("Sand 1")
    z = np.linspace(0.05, soil.max_plate_sinkage, 40)  # from B/2 to the thesis's z_max = 0.8·H
    lengths = [0.1, 0.2, 0.4, 0.8]
    curves = [lsa_for_soil(z, 0.1, length, soil) for length in lengths]
    for shorter, longer in zip(curves, curves[1:]):
        assert np.all(longer < shorter)
    assert curves[-1][-1] < 0.9 * curves[0][-1]  # a visible difference, not rounding
    bekker_curves = [bekker(z, min(0.1, length), 1.1, 1e3, 1e6) for length in lengths]
    for other in bekker_curves[1:]:
        np.testing.assert_array_equal(other, bekker_curves[0])


def test_lsa_broadcasts_over_segments():
    z = np.linspace(0.0, 0.2, 7)
    widths = np.linspace(0.01, 0.1, 7)
    p = _lsa(z, widths, 0.3)
    for k in range(7):
        assert p[k] == pytest.approx(_lsa(float(z[k]), float(widths[k]), 0.3), rel=1e-14)


def test_lsa_for_soil_uses_density_times_gravity():
    soil = Soil(cohesion=2e3, friction_angle=math.radians(30), density=15e3 / 9.81, youngs_modulus=10e6,
                poisson_ratio=0.3, hardpan_depth=0.5, shear_modulus=0.01)
    assert lsa_for_soil(0.05, 0.1, 0.3, soil) == pytest.approx(_lsa(0.05, 0.1, 0.3), rel=1e-14)


@pytest.mark.parametrize("z, name", [(0.5, "z"), (0.6, "z"), (-1e-3, "z"), (-2e-12, "z"),
                                     (np.array([0.1, 0.5]), "z")])
def test_lsa_refuses_sinkage_outside_zero_to_hardpan(z, name):
    with pytest.raises(ParameterError) as info:
        _lsa(z, 0.1, 0.3)
    assert info.value.name == name and "0.5" in info.value.allowed


@pytest.mark.parametrize("over, name", [
    (dict(cohesion=-1.0), "cohesion"), (dict(friction_angle=math.pi / 2), "friction_angle"),
    (dict(unit_weight=-1.0), "unit_weight"), (dict(youngs_modulus=0.0), "youngs_modulus"),
    (dict(poisson_ratio=0.5), "poisson_ratio"), (dict(hardpan_depth=0.0), "hardpan_depth"),
    (dict(a0=0.0), "a0"), (dict(cohesion=0.0, friction_angle=0.0), "cohesion"),
])
def test_lsa_bad_parameters_are_named(over, name):
    with pytest.raises(ParameterError) as info:
        _lsa(0.1, 0.1, 0.3, **over)
    assert info.value.name == name and info.value.allowed


def test_lsa_refuses_width_larger_than_length():
    with pytest.raises(ParameterError) as info:
        _lsa(0.1, 0.4, 0.3)
    assert info.value.name == "width" and "length" in info.value.allowed


def test_lsa_sinkage_inverts_lsa():
    b, l = 0.1, 0.3
    z = np.array([1e-4, 0.01, 0.1, 0.3])
    p = _lsa(z, b, l)
    got = lsa_sinkage(p, b, l, **SOIL)
    np.testing.assert_allclose(got, z, rtol=1e-12)  # bisection to double precision of z_max
    assert lsa_sinkage(0.0, b, l, **SOIL) == 0.0
    assert isinstance(lsa_sinkage(float(p[1]), b, l, **SOIL), float)


def test_lsa_sinkage_beyond_limit_reports_max_load():
    b, l = 0.1, 0.3
    p_max = _lsa(0.8 * SOIL["hardpan_depth"], b, l)
    with pytest.raises(SoilFailureError) as info:
        lsa_sinkage(1.01 * p_max, b, l, **SOIL)
    assert info.value.max_load == pytest.approx(p_max, rel=1e-14)
    with pytest.raises(SoilFailureError) as info:
        lsa_sinkage(p_max * 0.5, b, l, **SOIL, z_max=0.1)
    assert info.value.max_load == pytest.approx(_lsa(0.1, b, l), rel=1e-14)


@pytest.mark.parametrize("kw, name", [(dict(pressure=-1.0), "pressure"), (dict(z_max=0.5), "z_max"),
                                      (dict(z_max=0.0), "z_max")])
def test_lsa_sinkage_bad_input_is_named(kw, name):
    args = {"pressure": 1e4, "z_max": None, **kw}
    with pytest.raises(ParameterError) as info:
        lsa_sinkage(args["pressure"], 0.1, 0.3, **SOIL, z_max=args["z_max"])
    assert info.value.name == name


@pytest.mark.parametrize("name", ["Sand 1", "Sand 3", "Loam", "Wet Clay 1"])
@pytest.mark.parametrize("b, l", [(0.005, 0.3), (0.1, 0.1), (0.3, 2.0)])
def test_lsa_sinkage_recovers_sinkage_over_the_whole_range(name, b, l):
    # From 1e-9·z_max (elastic) to z_max (next to the plastic limit / hardpan), array and scalar paths;
    # tolerance 1e-11 relative: the searches stop at a 1e-13 pressure residual or a 1e-15 relative bracket.
    soil = get_soil(name)
    z = soil.max_plate_sinkage * np.concatenate([np.logspace(-9, -0.0001, 60), [1.0]])
    p = lsa_for_soil(z, b, l, soil)
    np.testing.assert_allclose(lsa_sinkage_for_soil(p, b, l, soil), z, rtol=1e-11)
    for k in (0, 30, 60):
        assert lsa_sinkage_for_soil(float(p[k]), b, l, soil) == pytest.approx(z[k], rel=1e-11)


def test_lsa_sinkage_for_soil_round_trip():
    soil = get_soil("Wet Clay 1")
    p = lsa_for_soil(0.07, 0.05, 0.5, soil)
    assert lsa_sinkage_for_soil(p, 0.05, 0.5, soil) == pytest.approx(0.07, rel=1e-12)


# ------------------------------------------------------------------------------------------------ Bekker, Reece
def test_bekker_is_the_power_law_with_width_dependent_modulus():
    z = np.array([0.0, 0.01, 0.05])
    p = bekker(z, 0.2, 0.8, 2e3, 5e5)
    np.testing.assert_allclose(p, (2e3 / 0.2 + 5e5) * z**0.8, rtol=1e-14)
    # cohesive modulus: a wider plate sinks more easily; a purely frictional one does not care (thesis §2.2.2)
    assert bekker(0.05, 0.4, 0.8, 2e3, 5e5) < bekker(0.05, 0.2, 0.8, 2e3, 5e5)
    assert bekker(0.05, 0.4, 0.8, 0.0, 5e5) == bekker(0.05, 0.2, 0.8, 0.0, 5e5)


def test_bekker_for_soil_reads_the_soil():
    soil = BekkerSoil(n=1.1, kc=0.99e3, kphi=1528.43e3, cohesion=1.04e3, friction_angle=math.radians(28))
    assert bekker_for_soil(0.03, 0.1, soil) == pytest.approx(bekker(0.03, 0.1, 1.1, 0.99e3, 1528.43e3), rel=1e-15)


def test_reece_dimensionless_and_dimensional_forms_agree():
    c, gamma, kc, kphi, n, b = 1e3, 15e3, 10.0, 400.0, 0.7, 0.15
    z = np.linspace(0, 0.1, 5)
    np.testing.assert_allclose(reece(z, b, n, kc, kphi, c, gamma), reece_k1k2(z, b, n, c * kc, gamma * kphi),
                               rtol=1e-14)
    # sand (c = 0): pressure at equal z/b grows linearly with b (thesis §2.2.2)
    assert reece(0.2, 0.2, n, kc, kphi, 0.0, gamma) == pytest.approx(2 * reece(0.1, 0.1, n, kc, kphi, 0.0, gamma))


def test_reece_for_soil_uses_unit_weight():
    soil = ReeceSoil(n=0.5, kc_prime=5.0, kphi_prime=100.0, cohesion=2e3, friction_angle=0.4, density=1600.0)
    assert reece_for_soil(0.04, 0.1, soil) == pytest.approx(reece(0.04, 0.1, 0.5, 5.0, 100.0, 2e3, 1600 * 9.81))


@pytest.mark.parametrize("call, name", [
    (lambda: bekker(-0.01, 0.1, 1.0, 1e3, 1e5), "z"),
    (lambda: bekker(0.01, 0.0, 1.0, 1e3, 1e5), "width"),
    (lambda: bekker(0.01, 0.1, 0.0, 1e3, 1e5), "n"),
    (lambda: bekker(0.01, 0.1, 1.0, -1e3, -1e5), "kc/width + kphi"),
    (lambda: reece(0.01, 0.1, 1.0, 1.0, 1.0, -5.0, 1e4), "cohesion"),
    (lambda: reece(0.01, 0.1, 1.0, 1.0, 1.0, 5.0, -1e4), "unit_weight"),
    (lambda: reece(0.01, 0.1, 1.0, 0.0, 0.0, 5.0, 1e4), "k1 + k2*width (c*kc' + gamma*b*kphi')"),
    (lambda: reece_k1k2(0.01, 0.1, -1.0, 1.0, 1.0), "n"),
])
def test_power_law_bad_input_is_named(call, name):
    with pytest.raises(ParameterError) as info:
        call()
    assert info.value.name == name and info.value.allowed


# ------------------------------------------------------------------------------------ other chapter-2 laws
from terramech.laws.pressure import (ageikin, bernstein, ding, evans, goriatchkin, kacigin_guskov,  # noqa: E402
                                     meirion_griffith_spenko, meirion_griffith_spenko_width, wong_muskeg,
                                     youssef_ali)


def test_bernstein_is_goriatchkin_with_half_power():
    z = np.linspace(0, 0.1, 6)
    np.testing.assert_allclose(bernstein(z, 3e5), goriatchkin(z, 3e5, 0.5), rtol=1e-15)
    assert goriatchkin(0.04, 1e5, 0.5) == pytest.approx(1e5 * 0.2, rel=1e-14)


def test_evans_saturates_at_q_max_with_initial_slope():
    assert evans(0.0, 0.2, 1e5, 3.0) == 0.0
    assert evans(10.0, 0.2, 1e5, 3.0) == pytest.approx(1e5, rel=1e-12)
    z = 1e-7  # dq/dz(0) = q_max·a/(2b)
    assert evans(z, 0.2, 1e5, 3.0) / z == pytest.approx(1e5 * 3.0 / 0.4, rel=1e-6)


def test_youssef_ali_reduces_to_reece_for_unit_constants():
    # a = β = 1: (K1 + B·K2)·(z/B)ⁿ, Reece's dimensional form (Eq 2.14)
    z = np.linspace(0, 0.1, 5)
    np.testing.assert_allclose(youssef_ali(z, 0.2, 0.8, 2e3, 3e4, 1.0, 1.0), reece_k1k2(z, 0.2, 0.8, 2e3, 3e4),
                               rtol=1e-14)


def test_wong_muskeg_mat_term_is_quadratic_and_smaller_for_larger_plates():
    assert wong_muskeg(0.1, 0.0, 1e4, 0.5) == pytest.approx(4 * 1e4 * 0.01 / 0.5, rel=1e-14)
    assert wong_muskeg(0.1, 2e5, 1e4, 1.0) < wong_muskeg(0.1, 2e5, 1e4, 0.5)


def test_kacigin_guskov_inverts_its_printed_sinkage_form_eq_2_22():
    bi, kz = 2e5, 4e6
    p = np.array([1e3, 5e4, 1.9e5])
    z = bi / kz * np.arctanh(p / bi)  # thesis Eq 2.22 as printed
    np.testing.assert_allclose(kacigin_guskov(z, bi, kz), p, rtol=1e-12)


def test_ageikin_hyperbola_limits():
    # small z: slope 2E/(π·A0·B·J·Q1); large z: the bearing pressure B_H
    e, bh, b = 10e6, 2e5, 0.2
    z = 1e-9
    assert ageikin(z, b, e, bh, 1.0, 0.8, 1.2) / z == pytest.approx(2 * e / (math.pi * b * 0.8 * 1.2), rel=1e-6)
    assert ageikin(1e6, b, e, bh, 1.0, 0.8, 1.2) == pytest.approx(bh, rel=1e-6)


def test_ding_exponent_grows_with_slip():
    # N = n0 + n1·i: at zero slip the plain power law; for z < 1 m a larger exponent gives a lower pressure
    assert ding(0.05, 1e6, 1.0, 0.5, 0.0) == pytest.approx(goriatchkin(0.05, 1e6, 1.0), rel=1e-15)
    assert ding(0.05, 1e6, 1.0, 0.5, 0.6) == pytest.approx(1e6 * 0.05**1.3, rel=1e-14)


def test_meirion_griffith_spenko_diameter_power():
    p1 = meirion_griffith_spenko(0.01, 0.2, 1e6, 1.0, -0.5)
    assert meirion_griffith_spenko(0.01, 0.8, 1e6, 1.0, -0.5) == pytest.approx(p1 / 2, rel=1e-14)
    assert meirion_griffith_spenko_width(0.01, 0.2, 0.1, 1e6, 1.0, -0.5, 1.0) == pytest.approx(p1, rel=1e-15)


@pytest.mark.parametrize("call, name", [
    (lambda: goriatchkin(0.1, 0.0, 0.5), "k"),
    (lambda: bernstein(-0.1, 1e5), "z"),
    (lambda: evans(0.1, 0.2, 1e5, 0.0), "a"),
    (lambda: youssef_ali(0.1, 0.2, 1.0, 1e3, 1e4, 1.0, 0.0), "beta"),
    (lambda: wong_muskeg(0.1, 1e5, -1.0, 0.5), "mm"),
    (lambda: kacigin_guskov(0.1, 0.0, 1e6), "bearing_pressure"),
    (lambda: ageikin(0.1, 0.2, 1e7, 1e5, 1.0, 0.0, 1.0), "j_factor"),
    (lambda: ding(0.1, 1e5, 0.2, -0.5, 0.5), "n0 + n1*slip"),
    (lambda: ding(0.1, 1e5, 1.0, 0.5, 1.0), "slip"),
    (lambda: meirion_griffith_spenko(0.1, 0.0, 1e6, 1.0, 0.5), "diameter"),
    (lambda: meirion_griffith_spenko_width(0.1, 0.2, 0.1, 1e6, 1.0, 0.5, 0.0), "a"),
])
def test_other_laws_bad_input_is_named(call, name):
    with pytest.raises(ParameterError) as info:
        call()
    assert info.value.name == name and info.value.allowed


# ---------------------------------------------------------------------------------------------- dispatch
from terramech.laws.pressure import PLATE_LAWS, plate_pressure  # noqa: E402


def test_plate_pressure_dispatches_to_each_law():
    z = np.array([0.0, 0.02, 0.05])
    soil = get_soil("Sand 1")
    np.testing.assert_array_equal(plate_pressure(z, 0.1, 0.3, soil), lsa_for_soil(z, 0.1, 0.3, soil))
    bek = BekkerSoil(n=1.1, kc=0.99e3, kphi=1528.43e3, cohesion=1.04e3, friction_angle=math.radians(28))
    np.testing.assert_array_equal(plate_pressure(z, 0.1, 0.3, bek, "bekker"), bekker_for_soil(z, 0.1, bek))
    ree = ReeceSoil(n=0.5, kc_prime=5.0, kphi_prime=100.0, cohesion=2e3, friction_angle=0.4)
    np.testing.assert_array_equal(plate_pressure(z, 0.1, 0.3, ree, "reece"), reece_for_soil(z, 0.1, ree))
    assert set(PLATE_LAWS) == {"lsa", "bekker", "reece"}


@pytest.mark.parametrize("args, name", [
    ((0.01, 0.1, 0.3, get_soil("Sand 1"), "wong"), "law"),
    ((0.01, 0.1, 0.3, get_soil("Sand 1"), "bekker"), "soil"),
    ((0.01, 0.4, 0.3, BekkerSoil(n=1.0, kc=1e3, kphi=1e6, cohesion=0.0, friction_angle=0.5), "bekker"), "width"),
])
def test_plate_pressure_refuses_unknown_law_and_wrong_soil(args, name):
    with pytest.raises(ParameterError) as info:
        plate_pressure(*args)
    assert info.value.name == name


def test_lsa_sinkage_array_beyond_limit_reports_max_load_per_plate():
    widths = np.array([0.05, 0.1])
    p_max = _lsa(0.8 * SOIL["hardpan_depth"], widths, 0.3)
    with pytest.raises(SoilFailureError) as info:
        lsa_sinkage(np.array([0.5, 1.5]) * p_max, widths, 0.3, **SOIL)
    np.testing.assert_allclose(info.value.max_load, p_max, rtol=1e-14)


@pytest.mark.parametrize("z, width, name", [
    (np.array([0.1, np.nan]), 0.1, "z"),
    (0.1, np.array([0.1, np.inf]), "width"),
    (0.1, np.array([0.1, 0.31]), "width"),
    (np.array([[0.1], [0.2]]), np.array([0.05, -0.1]), "width"),
])
def test_lsa_array_checks_name_the_first_bad_element(z, width, name):
    with pytest.raises(ParameterError) as info:
        _lsa(z, width, 0.3)
    assert info.value.name == name
