"""Frictional rigid-wheel indentation to s/d = 0.1 by the plane-strain MPM (design note soil case 5, issue 6;
docs/fe_roll.md, "Frictional indentation to s/d 0.1").

Soil: φ = 45°, ψ = 0, c/(ρgd) = 1.25·10⁻², E/(ρgd) = 10³ (thesis §3.3, Fig 3.9).  Default tests: the matches the
MPM soil is built with; at a point, through the MPM's stress update, the plane-strain limit that makes MC and the
plane-strain-matched DP equal at collapse and the pressure-rising shear path on which they are not; the
linearity measure; the CLI.  The 12 cells/d curves (about 45 s CPU) are marked slow.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")

from terramech.errors import ParameterError  # noqa: E402
from terramech.fe.roll.material import stress_update  # noqa: E402
from terramech.fe.soil.frictional import (FrictionalIndentation, linearity, mpm_soil,  # noqa: E402
                                          run_frictional_indentation)

from _stress_paths import hold_lateral_stress  # noqa: E402

PHI = math.radians(45.0)


def test_mpm_drucker_prager_soil_carries_the_cone_of_the_requested_match():
    """The MPM builds its DP cone with the plane-strain match; :func:`mpm_soil` passes another match as the
    Mohr-Coulomb soil whose plane-strain cone is that match's.  Thesis Eq 3.12–3.13: tanβ = 2 sinφ,
    d = 2c cosφ; plane strain, ψ = 0: tanβ = √3 sinφ, d = √3 c cosφ (to rounding, 1e-12)."""
    mc = mpm_soil("mohr-coulomb")
    c = mc.cohesion
    assert c == pytest.approx(1.25e-2 * 2000.0 * 9.81 * 0.53, rel=1e-3)
    kind, ps = mpm_soil("drucker-prager", "plane_strain").material_vector()
    np.testing.assert_allclose(ps[2:], [math.sqrt(3) * math.sin(PHI), math.sqrt(3) * c * math.cos(PHI), 0.0],
                               rtol=1e-12)
    thesis = mpm_soil("drucker-prager", "thesis")
    np.testing.assert_allclose(thesis.material_vector()[1][2:], [2 * math.sin(PHI), 2 * c * math.cos(PHI), 0.0],
                               rtol=1e-12, atol=1e-12)
    # the plane-strain Mohr-Coulomb that the thesis-match cone is (docs/fe-soil.md): φ* = 54.7°, c* = 1.41 c
    assert math.degrees(thesis.friction_angle) == pytest.approx(54.7356, abs=1e-3)
    assert thesis.cohesion / c == pytest.approx(1.4142, rel=1e-3)
    with pytest.raises(ParameterError, match="match"):
        mpm_soil("drucker-prager", "no-such-match")
    # triaxial compression at φ = 45°: tanβ = 1.85 > √3, a cone no plane-strain MC soil is
    with pytest.raises(ParameterError, match="plane-strain MPM"):
        mpm_soil("drucker-prager", "triaxial_compression")


def _plane_strain_compression(soil, steps: int = 120, strain_step: float = -5e-5):
    """σyy [Pa] along a plane-strain compression (ε̇zz = 0) at constant σxx = −428.6 Pa from the K0 state
    σyy = −1 kPa, σxx = σzz = K0·σyy (the MPM's geostatic start), through the MPM's own stress update."""
    kind, mp = soil.material_vector()
    sig = np.array([-1000.0 * soil.k0, -1000.0, -1000.0 * soil.k0, 0.0])
    out = []
    for _ in range(steps):
        def trial(dx):
            s = sig.copy()
            stress_update(kind, mp, np.array([dx, strain_step, 0.0, 0.0]), s)
            return s

        sig = hold_lateral_stress(trial, sig[0])  # Δσxx = 0
        out.append(sig[1])
    return np.array(out)


def test_plane_strain_matched_dp_and_mc_reach_the_same_plane_strain_limit_at_a_point():
    """Why the plane-strain match is the one under which the two laws are comparable: with ψ = ψ_DP = 0 a
    yielding DP point in plane strain drifts to s_z = 0, where its cone is the Mohr-Coulomb criterion of
    sinφ* = tanβ/√3, c* cosφ* = d/√3 — φ* = φ, c* = c for the plane-strain match.  Along a plane-strain
    compression at constant σxx = σ3 both reach σ1 = Kp·σ3 + 2c√Kp, Kp = (1 + sinφ)/(1 − sinφ) (within 0.1 %);
    DP gets there later (it yields first while s_z ≠ 0: below 95 % of the limit after 5·10⁻⁴ strain).  The
    thesis-match cone reaches the limit of φ* = 54.7°, c* = 1.41 c instead (73 % stronger here)."""
    sigma3 = 1000.0 * 0.3 / 0.7
    mc_soil, dp_soil, th_soil = mpm_soil("mohr-coulomb"), mpm_soil("drucker-prager"), mpm_soil("drucker-prager",
                                                                                             "thesis")

    def limit(soil):
        kp = (1 + math.sin(soil.friction_angle)) / (1 - math.sin(soil.friction_angle))
        return kp * sigma3 + 2 * soil.cohesion * math.sqrt(kp)

    mc, dp, th = (-_plane_strain_compression(s) for s in (mc_soil, dp_soil, th_soil))
    assert mc[-1] == pytest.approx(limit(mc_soil), rel=1e-3)
    assert dp[-1] == pytest.approx(limit(mc_soil), rel=1e-3)
    assert dp[9] < 0.95 * mc[9]
    assert th[-1] == pytest.approx(limit(th_soil), rel=1e-3)
    assert th[-1] / mc[-1] > 1.6


def _strain_path(soil, lateral: float, steps: int = 3000, strain_step: float = -1e-5):
    """Stresses (σxx, σyy, σzz, σxy) [Pa] along the plane-strain strain path Δεyy = strain_step,
    Δεxx = lateral·strain_step (Δεzz = 0) from the K0 state at σyy = −1 kPa, by the MPM's stress update."""
    kind, mp = soil.material_vector()
    sig = np.array([-1000.0 * soil.k0, -1000.0, -1000.0 * soil.k0, 0.0])
    out = np.empty((steps, 4))
    for k in range(steps):
        stress_update(kind, mp, np.array([lateral * strain_step, strain_step, 0.0, 0.0]), sig)
        out[k] = sig
    return out


@pytest.mark.parametrize("lateral, low, high", [(-0.9, 1.12, 1.19), (-0.5, 1.14, 1.21)])
def test_plane_strain_matched_dp_stays_below_mc_while_the_pressure_keeps_rising(lateral, low, high):
    """The plane-strain match makes the two laws equal only where the stress is stationary (collapse).  On a
    shearing path that keeps compressing the soil (Δεxx = −0.9 / −0.5 × Δεyy: plastic shear plus a continuing
    elastic volume loss, the pressure rising as under the sinking wheel) both have the same 3D mean stress
    (ψ = 0: the same elastic volume change), but they split it differently: MC's plastic flow has no
    out-of-plane part, so σzz follows elasticity and stays off the in-plane mean (s_z ≈ 0.28 of the in-plane
    deviator, measured), and the in-plane mean — what the frictional strength of both depends on in plane
    strain — is higher; DP's flow drives s_z towards 0 (0.03 / 0.17).  So MC carries more in-plane deviator
    σyy − σxx: MC/DP = 1.154 / 1.175 (measured from 1 % to 12 % strain; asserted at 3 %), while at constant σ3
    (the test above) both reach the same limit.  The frictional indentation is such a contained,
    pressure-rising flow (Q ∝ s, no collapse).  On the cohesive soil (φ = 0, c/(ρgd) = 1.25) the strength does
    not depend on the mean stress and the same paths give MC/DP = 1.000 / 1.018 (asserted within 3 %)."""
    mc = _strain_path(mpm_soil("mohr-coulomb"), lateral)
    dp = _strain_path(mpm_soil("drucker-prager"), lateral)
    ratio = (mc[:, 0] - mc[:, 1]) / (dp[:, 0] - dp[:, 1])
    assert low < ratio[-1] < high
    assert abs(ratio[-1] - ratio[len(ratio) // 3]) < 0.01  # sustained, not a transient
    np.testing.assert_allclose(mc[-1, :3].sum(), dp[-1, :3].sum(), rtol=1e-6)  # the same 3D mean stress

    def split(o):  # s_z / in-plane deviator and in-plane mean stress [Pa]
        mean = 0.5 * (o[-1, 0] + o[-1, 1])
        return (o[-1, 2] - mean) / (o[-1, 0] - o[-1, 1]), mean

    (mc_sz, mc_mean), (dp_sz, dp_mean) = split(mc), split(dp)
    assert abs(mc_sz) > 0.2 and abs(dp_sz) < abs(mc_sz)
    assert mc_mean / dp_mean > 1.05
    mc0 = _strain_path(mpm_soil("mohr-coulomb", cohesion_ratio=1.25, friction_angle=0.0), lateral)
    dp0 = _strain_path(mpm_soil("drucker-prager", cohesion_ratio=1.25, friction_angle=0.0), lateral)
    assert (mc0[-1, 0] - mc0[-1, 1]) / (dp0[-1, 0] - dp0[-1, 1]) == pytest.approx(1.0, abs=0.03)


def test_linearity_of_a_line_is_exact_and_a_bending_curve_has_a_falling_slope_ratio():
    """The linearity measure on closed forms: Q = k·s gives R² = 1 and slope ratio 1; Q = √s (the shape of a
    curve whose slope falls, like the cohesive one) gives (1 − √½)/√½ = 0.414 over [0, 0.1]."""
    s = np.linspace(0.0025, 0.1, 40)
    line = linearity(s, 3.0 * s)
    assert line.r_squared == pytest.approx(1.0, abs=1e-12)
    assert line.slope_ratio == pytest.approx(1.0, rel=1e-9)
    root = linearity(s, np.sqrt(s))
    assert root.slope_ratio == pytest.approx((1 - math.sqrt(0.5)) / math.sqrt(0.5), rel=1e-6)
    assert root.r_squared < line.r_squared
    with pytest.raises(ParameterError, match="window"):
        linearity(s, s, 0.0, 0.2)


def test_frictional_indentation_input_rejects_bad_values():
    """Bad input is refused with the name of the parameter."""
    with pytest.raises(ParameterError, match="smoothing"):
        FrictionalIndentation(smoothing="blocky")
    with pytest.raises(ParameterError, match="speed"):
        FrictionalIndentation(speed=0.0)
    with pytest.raises(ParameterError, match="model"):
        FrictionalIndentation(model="tresca")


def _cli_indent(*args):
    import json

    from click.testing import CliRunner

    from terramech.cli import main

    res = CliRunner().invoke(main, ["fe", "roll", "indent", "--friction-angle", "45deg", "--cohesion-ratio",
                                    "0.0125", "--cells-per-diameter", "6", "--sinkage", "0.02", "--records", "8",
                                    "--json", *args])
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout.strip().splitlines()[-1])


def test_cli_roll_indent_runs_the_frictional_mohr_coulomb_and_the_thesis_match_dp():
    """``terramech fe roll indent`` runs the frictional soil with either law and DP match, without mass scaling
    (the validated indentation controls): the thesis-match DP is the plane-strain MC of φ* = 54.7°; the load
    rises with the sinkage (second half of the records above the first, coarse grid, s/d 0 … 0.02) and the
    linearity of the curve is reported."""
    mc = _cli_indent("--model", "mohr-coulomb")
    assert mc["meta"]["controls"]["mass_scaling"] == 1.0
    assert mc["meta"]["soil"]["model"] == "mohr-coulomb"
    assert mc["meta"]["soil"]["friction_angle_deg"] == pytest.approx(45.0)
    q = np.array(mc["Q/(rho g b d^2) [-]"])
    assert np.mean(q[4:]) > np.mean(q[:4]) > 0.0
    assert mc["meta"]["r_squared"] is not None
    dp = _cli_indent("--model", "drucker-prager", "--dp-match", "thesis")
    assert dp["meta"]["soil"]["friction_angle_deg"] == pytest.approx(54.7356, abs=1e-3)
    assert dp["meta"]["soil"]["dp_match"] == "thesis"


def test_cli_roll_indent_refuses_an_unknown_match():
    """An unknown --dp-match is a usage error (exit code 2) naming the matches, not a traceback."""
    from click.testing import CliRunner

    from terramech.cli import main

    res = CliRunner().invoke(main, ["fe", "roll", "indent", "--model", "drucker-prager", "--dp-match", "nope",
                                    "--cells-per-diameter", "6", "--sinkage", "0.01"])
    assert res.exit_code == 2
    assert "thesis" in res.output


# ------------------------------------------------------------------------------------------------ the MPM curves
@pytest.fixture(scope="module")
def curves_12():
    """The frictional curves at 12 cells/d, s/d 0 … 0.1, 40 records (about 33 s CPU for MC, 6 s for each DP)."""
    return {key: run_frictional_indentation(FrictionalIndentation(model=model, match=match, cells_per_diameter=12))
            for key, model, match in [("mc", "mohr-coulomb", "plane_strain"), ("dp", "drucker-prager", "plane_strain"),
                                      ("dp_thesis", "drucker-prager", "thesis")]}


@pytest.mark.slow
@pytest.mark.parametrize("key", ["mc", "dp", "dp_thesis"])
def test_frictional_mpm_curve_rises_quasi_linearly_to_s_d_0_1(curves_12, key):
    """Thesis §3.3 (Fig 3.9): on the frictional soil "the vertical force varies in a quasi-linear way with
    sinkage", where the cohesive one rises with a falling slope.  Criterion: the slope of the second half of
    s/d 0 … 0.1 over that of the first (:func:`linearity`) lies between 0.75 — a straight line's 1 less a
    quarter for the MPM's contact staircase; the cohesive MPM curve is below 0.75 (tests/test_fe_roll_mpm.py)
    and a √s curve gives 0.41 — and 1.83, the s^1.5 of a pure surcharge term (a plane-strain frictional
    wheel carries ½γℓ²Nγ ∝ s plus γsℓNq ∝ s^1.5, ℓ the chord).  R² of a straight line does not separate the
    shapes (0.967 for √s), so it only guards against scatter: > 0.95.  And the load rises: each fifth of the
    records above the one before.  Measured at 12 cells/d: slope ratio MC 1.29, DP 1.29, DP thesis match
    1.67; R² 0.985, 0.991, 0.983 (docs/fe_roll.md, "Frictional indentation to s/d 0.1")."""
    res = curves_12[key]
    assert res.sinkage_ratio[-1] == pytest.approx(0.1, abs=1e-3)
    assert 0.75 < res.linearity.slope_ratio < 1.83
    assert res.linearity.r_squared > 0.95
    fifths = res.load_ratio[: 40].reshape(5, -1).mean(axis=1)
    assert np.all(np.diff(fifths) > 0.0)


@pytest.mark.slow
def test_mc_and_dp_stay_within_the_plane_strain_match_band_and_the_thesis_match_dp_is_far_stronger(curves_12):
    """"MC and DP close at small sinkage" (thesis §3.3; design note case 5), in plane strain at 12 cells/d.

    Under the plane-strain match (the one under which the two laws have the same collapse load: the frictional
    punch plateaus agree within 2 %, docs/fe_roll.md) the MPM's MC/DP, window means over s/d 0–0.02 and
    0.05–0.1 (:func:`~terramech.fe.roll.cases.window_ratio`), lies in [1.0, 1.3]: DP never above MC, and below
    it by about the 15–18 % that the two laws differ by on a shearing path with rising pressure (the point test
    above) — measured 1.18 and 1.25 (16 / 24 cells/d: 1.25 / 1.23 and 1.16 / 1.34).  felupe, which resolves
    the small sinkage the MPM does not (MPM/felupe 0.5–0.8 over s/d 0–0.02), has MC/DP 0.98–1.03 over
    s/d 0–0.04 under this match (level 0, benchmarks/results/frictional_felupe_2026-12-14.jsonl; the slow test
    in tests/test_fe_soil_indentation.py asserts 0.85–1.05 at s/d 0.001–0.005).  Under the thesis match the
    DP cone is the plane-strain MC of φ* = 54.7°: MC/DP over s/d 0.05–0.1 is below 0.75 (measured 0.68; 0.60
    at 16 cells/d), on its way to the 1/1.73 of the collapse limit; its apparent closeness at s/d <= 0.02 in
    the MPM (0.84) is the unresolved contact (felupe: 0.68 there)."""
    from terramech.fe.roll.cases import window_ratio

    def ratio(a, b, low, high):
        ra, rb = curves_12[a], curves_12[b]
        return window_ratio(ra.sinkage_ratio, ra.load_ratio, rb.sinkage_ratio, rb.load_ratio, low, high)

    for low, high in ((0.0, 0.02), (0.05, 0.0999)):
        assert 1.0 <= ratio("mc", "dp", low, high) <= 1.3
    assert ratio("mc", "dp_thesis", 0.05, 0.0999) < 0.75


@pytest.mark.slow
def test_on_a_large_block_the_frictional_curves_are_quasi_linear_and_keep_the_mc_dp_band():
    """The default 1.6 m × 0.5 m block confines the φ = 45° mechanism (it reaches about 6 chords from the
    wheel): on a 3.2 m × 1.0 m block the curves are 13–30 % lower, and the drops that the small block shows
    beyond s/d ≈ 0.07 on finer grids are gone (docs/fe_roll.md).  There, at 12 cells/d (6 624 particles; about
    100 s CPU for MC, 35 s for DP): quasi-linear to s/d 0.1 by the criterion above (measured slope ratio MC 1.44,
    DP 1.29; 16 cells/d: 1.53, 1.47, within 3 % of the 12-cell load at s/d 0.1), and MC/DP over s/d 0–0.02
    and 0.05–0.1 in the plane-strain-match band [1.0, 1.3] (measured 1.17, 1.25; 16 cells/d 1.19, 1.29)."""
    from terramech.fe.roll.cases import window_ratio

    big = {model: run_frictional_indentation(FrictionalIndentation(model=model, cells_per_diameter=12,
                                                                   length=3.2, depth=1.0))
           for model in ("mohr-coulomb", "drucker-prager")}
    for res in big.values():
        assert 0.75 < res.linearity.slope_ratio < 1.83
        assert res.linearity.r_squared > 0.95
    mc, dp = big["mohr-coulomb"], big["drucker-prager"]
    for low, high in ((0.0, 0.02), (0.05, 0.0999)):
        assert 1.0 <= window_ratio(mc.sinkage_ratio, mc.load_ratio, dp.sinkage_ratio, dp.load_ratio, low,
                                   high) <= 1.3
