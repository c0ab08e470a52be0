"""Mohr-Coulomb ↔ Drucker-Prager matching (thesis §3.3 Eq 3.12–3.13, design note §10)."""

import math

import numpy as np
import pytest

from terramech.errors import ParameterError
from terramech.soil import get_soil
from terramech.soil.matching import (MATCHES, MAX_BETA, DruckerPrager, MohrCoulomb, alpha_k_to_dp, dp_to_alpha_k,
                                     dp_to_mc, drucker_prager_yield, mc_to_dp, mc_to_dp_for_soil,
                                     mohr_coulomb_yield)

PHIS_DEG = [0.0, 5.0, 20.0, 32.5, 45.0, 60.0, 85.0]
COHESIONS = [0.0, 1.0, 26e3]


# ------------------------------------------------------------------------------------------------ round trips
@pytest.mark.parametrize("match", sorted(MATCHES))
@pytest.mark.parametrize("phi_deg", PHIS_DEG)
@pytest.mark.parametrize("c", COHESIONS)
def test_mc_dp_mc_round_trip(match, phi_deg, c):
    phi = math.radians(phi_deg)
    dp = mc_to_dp(c, phi, match)
    mc = dp_to_mc(dp.beta, dp.d, match, dilation_angle=dp.dilation_angle)
    assert mc.friction_angle == pytest.approx(phi, abs=1e-12)
    assert mc.cohesion == pytest.approx(c, rel=1e-12, abs=1e-12)
    assert dp.to_mohr_coulomb() == mc  # the method uses the match that made the values


@pytest.mark.parametrize("match", ["thesis", "triaxial_compression", "triaxial_tension", "plane_strain"])
@pytest.mark.parametrize("psi_frac", [0.0, 0.3, 1.0])
def test_round_trip_keeps_the_dilation_angle(match, psi_frac):
    phi = math.radians(40)
    psi = psi_frac * phi
    dp = mc_to_dp(5e3, phi, match, dilation_angle=psi)
    mc = dp.to_mohr_coulomb()
    assert (mc.cohesion, mc.friction_angle, mc.dilation_angle) == pytest.approx((5e3, phi, psi), rel=1e-12,
                                                                                abs=1e-14)


@pytest.mark.parametrize("match", sorted(MATCHES))
@pytest.mark.parametrize("beta_frac", [0.0, 0.2, 0.6, 0.95])
def test_dp_mc_dp_round_trip(match, beta_frac):
    beta = beta_frac * MAX_BETA[match]
    psi_dp = beta if match == "plane_strain_associated" else 0.0
    mc = dp_to_mc(beta, 30e3, match, dilation_angle=psi_dp)
    dp = mc_to_dp(mc.cohesion, mc.friction_angle, match, dilation_angle=mc.dilation_angle)
    assert (dp.beta, dp.d) == pytest.approx((beta, 30e3), rel=1e-11, abs=1e-12)


def test_plane_strain_general_reduces_to_the_named_matches():
    phi, c = math.radians(35), 8e3
    for psi, named in [(0.0, "plane_strain_nonassociated"), (phi, "plane_strain_associated")]:
        general = mc_to_dp(c, phi, "plane_strain", dilation_angle=psi)
        special = mc_to_dp(c, phi, named)
        assert (general.beta, general.d, general.dilation_angle) == pytest.approx(
            (special.beta, special.d, special.dilation_angle), rel=1e-14, abs=1e-15)


# ---------------------------------------------------------------------------------------------- the thesis match
def test_thesis_match_is_eq_3_12_and_3_13():
    phi, c = math.radians(45), 10e3
    dp = mc_to_dp(c, phi)
    assert math.tan(dp.beta) == pytest.approx(2 * math.sin(phi), rel=1e-14)  # Eq 3.12
    assert dp.d == pytest.approx(2 * c * math.cos(phi), rel=1e-14)  # Eq 3.13
    assert dp.K == 1.0 and dp.match == "thesis"


def test_thesis_match_equates_the_volumetric_parts_of_the_yield_normals():
    # Thesis §3.3: summing Eq 3.9–3.11 (DP normal = MC normal component-wise) gives tanβ = 2·sinφ.  Check it on
    # the actual yield functions by finite differences at an arbitrary stress state (deviatoric parts sum to 0).
    phi, c = math.radians(30), 5e3
    dp = mc_to_dp(c, phi)
    sigma = np.array([-20e3, -45e3, -90e3])
    h = 1.0  # Pa; both functions are linear near this state, so central differences are exact to rounding
    grad = lambda f: np.array([(f(sigma + h * e) - f(sigma - h * e)) / (2 * h) for e in np.eye(3)])  # noqa: E731
    g_dp = grad(lambda s: drucker_prager_yield(s, dp.beta, dp.d))
    g_mc = grad(lambda s: mohr_coulomb_yield(s, c, phi))
    np.testing.assert_allclose(g_mc, [1 + math.sin(phi), 0.0, -1 + math.sin(phi)], atol=1e-9)  # Eq 3.8
    assert g_dp.sum() == pytest.approx(g_mc.sum(), rel=1e-9)


@pytest.mark.parametrize("phi_deg", [10.0, 30.0, 45.0])
def test_thesis_cone_lies_between_the_mohr_coulomb_inner_and_outer_cones(phi_deg):
    # The MC pyramid at mean pressure p spans q from the extension meridian (triaxial tension cone) to the
    # compression meridian (triaxial compression cone); the thesis cone passes between them for every p >= 0.
    phi, c = math.radians(phi_deg), 10e3
    p = np.linspace(0.0, 500e3, 11)
    q = {m: math.tan(mc_to_dp(c, phi, m).beta) * p + mc_to_dp(c, phi, m).d
         for m in ("thesis", "triaxial_tension", "triaxial_compression")}
    assert np.all(q["triaxial_tension"] < q["thesis"]) and np.all(q["thesis"] < q["triaxial_compression"])


def test_frictionless_soil_all_triaxial_matches_coincide_with_tresca_vertices():
    # φ = 0 (Tresca): the thesis, compression and tension cones are the Mises cylinder through the Tresca
    # vertices, q = 2c (uniaxial yield stress 2c); the plane-strain ones the inscribed cylinder, q = √3·c.
    c = 26e3
    for m in ("thesis", "triaxial_compression", "triaxial_tension"):
        dp = mc_to_dp(c, 0.0, m)
        assert dp.beta == 0.0 and dp.d == pytest.approx(2 * c, rel=1e-15)
    for m in ("plane_strain_associated", "plane_strain_nonassociated"):
        assert mc_to_dp(c, 0.0, m).d == pytest.approx(math.sqrt(3) * c, rel=1e-15)


# ------------------------------------------------------------------------ the standard matches as geometry
def _mc_state(sigma_major_tension, c, phi):
    """σ3 (most compressive) on the MC surface for a given σ1 (tension positive)."""
    s = math.sin(phi)
    return (sigma_major_tension * (1 + s) - 2 * c * math.cos(phi)) / (1 - s)


@pytest.mark.parametrize("phi_deg", [15.0, 30.0, 50.0])
def test_triaxial_compression_cone_passes_through_mc_compression_meridian(phi_deg):
    # Axial compression: σ1 = σ2 (confining, tension positive) > σ3 (axial), on the MC surface.
    phi, c = math.radians(phi_deg), 10e3
    dp = mc_to_dp(c, phi, "triaxial_compression")
    for conf in (0.0, -50e3, -300e3):
        state = np.array([conf, conf, _mc_state(conf, c, phi)])
        assert mohr_coulomb_yield(state, c, phi) == pytest.approx(0.0, abs=1e-7)
        assert drucker_prager_yield(state, dp.beta, dp.d) == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("phi_deg", [15.0, 30.0, 50.0])
def test_triaxial_tension_cone_passes_through_mc_extension_meridian(phi_deg):
    # Axial extension: σ1 (axial, least compressive) > σ2 = σ3 (confining), on the MC surface.
    phi, c = math.radians(phi_deg), 10e3
    dp = mc_to_dp(c, phi, "triaxial_tension")
    for axial in (0.0, -50e3, -300e3):
        s3 = _mc_state(axial, c, phi)
        state = np.array([axial, s3, s3])
        assert drucker_prager_yield(state, dp.beta, dp.d) == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("match, psi_frac", [("plane_strain_associated", 1.0), ("plane_strain_nonassociated", 0.0),
                                             ("plane_strain", 0.5)])
@pytest.mark.parametrize("phi_deg", [20.0, 35.0])
def test_plane_strain_matches_give_mc_strength_under_the_flow_constraint(match, psi_frac, phi_deg):
    # Independent of the closed forms: take an in-plane MC failure state (σ1, σ3), find the out-of-plane stress
    # σz that makes the DP plastic strain rate normal to the plane vanish (∂G/∂σz = 0, G = q − p·tanψ_DP), and
    # check that the full state lies on the DP yield surface.
    phi, c = math.radians(phi_deg), 10e3
    dp = mc_to_dp(c, phi, match, dilation_angle=None if match != "plane_strain" else psi_frac * phi)
    tpsi = math.tan(dp.dilation_angle)
    for m in (-10e3, -100e3, -400e3):  # in-plane mean (tension positive)
        tau = -m * math.sin(phi) + c * math.cos(phi)  # MC in plane: τ = σm(compr)·sinφ + c·cosφ
        q = math.sqrt(3) * tau / math.sqrt(1 - tpsi**2 / 9)
        s_z = -2.0 / 9.0 * q * tpsi
        state = np.array([m + tau, m + 1.5 * s_z, m - tau])
        # flow constraint holds: ∂q/∂σz·1 + tanψ/3 = 0 with ∂q/∂σz = 1.5·s_z/q
        dev = state - state.mean()
        q_state = math.sqrt(1.5 * np.sum(dev**2))
        assert q_state == pytest.approx(q, rel=1e-12)
        assert 1.5 * dev[1] / q_state + tpsi / 3 == pytest.approx(0.0, abs=1e-12)
        assert drucker_prager_yield(state, dp.beta, dp.d) == pytest.approx(0.0, abs=1e-6)


# ------------------------------------------------------------------------------------------ conventions, API
def test_alpha_k_form_describes_the_same_cone():
    dp = mc_to_dp(12e3, math.radians(33), "triaxial_compression")
    alpha, k = dp_to_alpha_k(dp.beta, dp.d)
    assert (dp.alpha, dp.k) == pytest.approx((alpha, k))
    assert alpha_k_to_dp(alpha, k) == pytest.approx((dp.beta, dp.d), rel=1e-14)
    # a state on the DP surface satisfies sqrt(J2) = α·I1 + k with I1 = 3p (compression positive)
    s3 = _mc_state(-40e3, 12e3, math.radians(33))
    state = np.array([-40e3, -40e3, s3])
    dev = state - state.mean()
    sqrt_j2 = math.sqrt(0.5 * np.sum(dev**2))
    assert sqrt_j2 == pytest.approx(alpha * (-3 * state.mean()) + k, rel=1e-10)


def test_compression_yield_stress_of_a_uniaxial_test():
    dp = mc_to_dp(10e3, math.radians(30), "triaxial_compression")
    sc = dp.compression_yield_stress
    # uniaxial compression is on the compression meridian: MC's unconfined strength 2c·cosφ/(1 − sinφ)
    assert sc == pytest.approx(2 * 10e3 * math.cos(math.radians(30)) / (1 - 0.5), rel=1e-12)
    assert drucker_prager_yield(np.array([0.0, 0.0, -sc]), dp.beta, dp.d) == pytest.approx(0.0, abs=1e-8)


def test_soil_conveniences_use_the_soil_values():
    soil = get_soil("Loam")
    dp = mc_to_dp_for_soil(soil)
    assert dp == mc_to_dp(soil.cohesion, soil.friction_angle, dilation_angle=soil.dilation_angle)
    assert MohrCoulomb(1e3, 0.5).to_drucker_prager("triaxial_tension") == mc_to_dp(1e3, 0.5, "triaxial_tension")


@pytest.mark.parametrize("call, name", [
    (lambda: mc_to_dp(1e3, 0.5, "cap"), "match"),
    (lambda: mc_to_dp(-1.0, 0.5), "cohesion"),
    (lambda: mc_to_dp(1e3, math.pi / 2), "friction_angle [deg]"),
    (lambda: mc_to_dp(1e3, -0.1), "friction_angle [deg]"),
    (lambda: mc_to_dp(1e3, 0.5, dilation_angle=0.6), "dilation_angle [deg]"),
    (lambda: mc_to_dp(1e3, 0.5, "plane_strain_associated", dilation_angle=0.2), "dilation_angle [deg]"),
    (lambda: mc_to_dp(1e3, 0.5, "plane_strain_nonassociated", dilation_angle=0.2), "dilation_angle [deg]"),
    (lambda: dp_to_mc(math.radians(64), 1e3, "thesis"), "beta [deg]"),
    (lambda: dp_to_mc(math.radians(72), 1e3, "triaxial_compression"), "beta [deg]"),
    (lambda: dp_to_mc(math.radians(57), 1e3, "triaxial_tension"), "beta [deg]"),
    (lambda: dp_to_mc(math.radians(57), 1e3, "plane_strain_associated"), "beta [deg]"),
    (lambda: dp_to_mc(math.radians(60), 1e3, "plane_strain_nonassociated"), "beta [deg]"),
    (lambda: dp_to_mc(math.radians(58), 1e3, "plane_strain", dilation_angle=math.radians(50)), "beta [deg]"),
    (lambda: dp_to_mc(0.5, -1.0), "d"),
    (lambda: dp_to_mc(0.5, 1e3, K=0.8), "K"),
    (lambda: dp_to_mc(0.5, 1e3, dilation_angle=0.6), "dilation_angle [deg]"),
    (lambda: DruckerPrager(0.5, 1e3, K=0.7), "K"),
    (lambda: DruckerPrager(0.5, -1.0), "d"),
    (lambda: MohrCoulomb(1e3, 0.3, dilation_angle=0.4), "dilation_angle [deg]"),
    (lambda: DruckerPrager(math.radians(75), 1e3).compression_yield_stress, "beta [deg]"),
])
def test_matching_bad_input_is_named(call, name):
    with pytest.raises(ParameterError) as info:
        call()
    assert info.value.name == name and info.value.allowed


# ------------------------------------------------------------------------------------------------------- CLI
import json  # noqa: E402

from click.testing import CliRunner  # noqa: E402

from terramech.cli import main  # noqa: E402


def _run(*args):
    return CliRunner().invoke(main, list(args))


def test_cli_mc2dp_json_matches_the_function():
    res = _run("mc2dp", "--cohesion", "10kPa", "--friction-angle", "30deg", "--json")
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    dp = mc_to_dp(10e3, math.radians(30))
    assert out["match"] == ["thesis"]
    assert out["beta_deg"][0] == pytest.approx(math.degrees(dp.beta), rel=1e-12)
    assert out["d_kPa"][0] == pytest.approx(dp.d / 1e3, rel=1e-12)
    assert "Mises" in out["meta"]["convention"]


def test_cli_mc2dp_all_lists_every_match_and_bare_angles_are_degrees():
    res = _run("mc2dp", "-c", "5000", "--phi", "25", "--match", "all", "--json")
    out = json.loads(res.output)
    assert sorted(out["match"]) == sorted(MATCHES)
    k = out["match"].index("triaxial_compression")
    assert out["beta_deg"][k] == pytest.approx(
        math.degrees(mc_to_dp(5e3, math.radians(25), "triaxial_compression").beta), rel=1e-12)


def test_cli_dp2mc_inverts_mc2dp():
    dp = mc_to_dp(8e3, math.radians(35), "plane_strain_nonassociated")
    res = _run("dp2mc", "--beta", f"{math.degrees(dp.beta)!r}deg", "--d", f"{dp.d!r}Pa", "--match",
               "plane_strain_nonassociated", "--json")
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    assert out["cohesion_kPa"][0] == pytest.approx(8.0, rel=1e-9)
    assert out["friction_angle_deg"][0] == pytest.approx(35.0, rel=1e-9)


def test_cli_dp2mc_all_skips_matches_that_refuse_beta(tmp_path):
    csv = tmp_path / "mc.csv"
    res = CliRunner().invoke(main, ["dp2mc", "--beta", "62deg", "--d", "20kPa", "--match", "all", "--csv",
                                    str(csv)])
    assert res.exit_code == 0
    assert "skipped triaxial_tension" in res.output  # reported on stderr (mixed into output by CliRunner)
    lines = csv.read_text().splitlines()
    assert lines[0].startswith("match,cohesion_kPa") and len(lines) == 3  # thesis and triaxial_compression


def test_cli_errors_name_the_parameter_and_exit_2():
    res = _run("dp2mc", "--beta", "70deg", "--d", "1kPa")
    assert res.exit_code == 2 and "beta [deg]" in res.output and "63.4" in res.output
    res = _run("mc2dp", "-c", "-1kPa", "--phi", "30")
    assert res.exit_code == 2 and "cohesion" in res.output
