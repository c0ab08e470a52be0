"""Frictional rigid-wheel indentation in 3D by the MPM: Mohr-Coulomb against Drucker-Prager (thesis match)
(design note soil case 5, issue 6; docs/fe_roll_3d.md, "Frictional indentation in 3D (MC against DP, thesis
match)").

Soil: φ = 45°, ψ = 0, c/(ρgd) = 1.25·10⁻², E/(ρgd) = 10³ (thesis §3.3, Fig 3.9); wheel d = 0.53 m, b/d = 0.3,
friction 0.5.  Default tests: why the order of MC and the thesis-match DP flips from plane strain to 3D, at a
point through the 3D MPM's own stress update; the window measure; input checks; the ``indent3d`` command on a
tiny grid.  The 3D curves (minutes of CPU) are marked slow.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

pytest.importorskip("numba")

from terramech.errors import ParameterError  # noqa: E402
from terramech.fe.roll.material3d import material_vector_3d, stress_update_3d  # noqa: E402
from terramech.fe.soil.frictional import (FrictionalIndentation3D, run_frictional_indentation_3d,  # noqa: E402
                                          window_means)
from terramech.soil.matching import dp_to_mc, mc_to_dp  # noqa: E402

from _stress_paths import hold_lateral_stress  # noqa: E402


def _triaxial_compression(soil, dp_match, steps=400, strain_step=-2e-5):
    """σyy [Pa] along a triaxial compression (σxx = σzz held at their K0 value, σyy = −1 kPa at the start: the
    MPM's geostatic state) through the 3D MPM's stress update (Newton on the lateral strain Δεxx = Δεzz)."""
    kind, mp = material_vector_3d(soil, dp_match)
    sig = np.array([-1000.0 * soil.k0, -1000.0, -1000.0 * soil.k0, 0.0, 0.0, 0.0])

    def trial(dx):
        s = sig.copy()
        stress_update_3d(kind, mp, np.array([dx, strain_step, dx, 0.0, 0.0, 0.0]), s)
        return s

    for _ in range(steps):
        sig = hold_lateral_stress(trial, sig[0])
    return sig


def test_thesis_match_dp_is_weaker_than_mc_in_triaxial_compression_where_3d_stress_states_go():
    """Why MC can lie above the thesis-match DP in 3D (thesis Fig 3.9: "the MC failure criterion seems to
    overestimate") while it lies below it in plane strain (docs/fe_roll.md: the thesis cone is the plane-strain MC
    of φ* = 54.7°).  In triaxial compression (σ2 = σ3, the stress state under a narrow footing's centre line)
    the thesis cone tanβ = 2 sinφ, d = 2c cosφ is the Mohr-Coulomb of tanβ = 6 sinφ'/(3 − sinφ'): φ' = 34.9°,
    c' = 0.698 c at φ = 45° (docs/fe-soil.md).  Through the 3D MPM's own stress update, at constant σ3 from the
    K0 state, both laws reach σ1 = Kp σ3 + 2c√Kp of their own (φ, c) within 0.1 %, so MC/DP = 1.63 here.
    Also checked: the summary of the 3D case reports that φ'."""
    case = FrictionalIndentation3D(model="drucker-prager", match="thesis")
    soil_dp, soil_mc = case.soil, FrictionalIndentation3D().soil
    dp = mc_to_dp(soil_dp.cohesion, soil_dp.friction_angle, "thesis")
    tc = dp_to_mc(dp.beta, dp.d, "triaxial_compression")
    assert math.degrees(tc.friction_angle) == pytest.approx(34.906, abs=1e-3)
    assert tc.cohesion / soil_dp.cohesion == pytest.approx(0.698, abs=1e-3)
    assert case.soil_summary()["triaxial_compression_phi_deg"] == pytest.approx(math.degrees(tc.friction_angle))
    sigma3 = 1000.0 * soil_mc.k0

    def limit(c, phi):
        kp = (1 + math.sin(phi)) / (1 - math.sin(phi))
        return kp * sigma3 + 2 * c * math.sqrt(kp)

    mc = -_triaxial_compression(soil_mc, "thesis")
    th = -_triaxial_compression(soil_dp, "thesis")
    np.testing.assert_allclose([mc[0], mc[2], th[0], th[2]], sigma3, rtol=1e-6)  # σ3 held
    assert mc[1] == pytest.approx(limit(soil_mc.cohesion, soil_mc.friction_angle), rel=1e-3)
    assert th[1] == pytest.approx(limit(tc.cohesion, tc.friction_angle), rel=1e-3)
    assert mc[1] / th[1] == pytest.approx(1.63, abs=0.01)


def test_window_means_of_a_straight_line_are_its_midpoint_values():
    """:func:`window_means` on a closed form: Q = k·s has the mean k·(low + high)/2 over [low, high] (exact
    for linear interpolation); windows past the last record are left out, not extrapolated."""
    s = np.linspace(0.0025, 0.1, 40)
    means = window_means(s, 7.0 * s)
    assert list(means) == ["0-0.02", "0.01-0.04", "0.05-0.1"]
    np.testing.assert_allclose(list(means.values()), [0.07, 0.175, 0.525], rtol=1e-9)
    assert list(window_means(s[:15], 7.0 * s[:15])) == ["0-0.02"]


def test_frictional_3d_indentation_input_rejects_bad_values():
    """Bad input is refused with the name of the parameter and what is allowed."""
    with pytest.raises(ParameterError, match="match"):
        FrictionalIndentation3D(match="no-such-match")
    with pytest.raises(ParameterError, match="half_width"):
        FrictionalIndentation3D(half_width=0.3)  # < b/2 + d/2: no room for the soil pushed sideways
    with pytest.raises(ParameterError, match="lateral_refinement"):
        FrictionalIndentation3D(lateral_refinement=5)
    with pytest.raises(ParameterError, match="model"):
        FrictionalIndentation3D(model="tresca")
    with pytest.raises(ParameterError, match="transfer"):
        FrictionalIndentation3D(transfer="pic")
    with pytest.raises(ParameterError, match="hold_time"):
        FrictionalIndentation3D(hold_time=-0.1)


def _cli(*args):
    from click.testing import CliRunner

    from terramech.cli import main

    return CliRunner().invoke(main, ["fe", "roll", "indent3d", "--cells-per-diameter", "4", "--lateral-refinement",
                                     "1", "--sinkage", "0.02", "--records", "8", *args])


def test_cli_roll_indent3d_runs_the_thesis_match_dp_on_a_tiny_grid(tmp_path):
    """``terramech fe roll indent3d`` (4 cells/d, 1 024 particles, s/d 0 … 0.02, about 1 s CPU once compiled):
    the load of the whole wheel rises with the sinkage (last quarter of the records above the first), the
    summary reports the soil run (thesis match: the triaxial-compression MC φ' = 34.9°), the window mean of
    the printed curve, the counts and the mechanism's extent inside the block; the CSV holds the same curve;
    a plot is written; a bad match is a usage error (exit code 2)."""
    csv = tmp_path / "curve.csv"
    res = _cli("--model", "drucker-prager", "--json", "--csv", str(csv), "--plot", str(tmp_path / "q.png"))
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout.strip().splitlines()[-1])
    s, q = np.array(out["s/d [-]"]), np.array(out["Q/(rho g b d^2) [-]"])
    assert s[-1] == pytest.approx(0.02, rel=0.01)
    assert np.mean(q[-2:]) > np.mean(q[:2]) >= 0.0
    meta = out["meta"]
    assert meta["soil"]["dp_match"] == "thesis"
    assert meta["soil"]["triaxial_compression_phi_deg"] == pytest.approx(34.906, abs=1e-3)
    assert meta["window_means"]["0-0.02"] == pytest.approx(window_means(s, q)["0-0.02"], rel=1e-3)
    assert meta["n_particles"] == 16 * 8 * 8  # 1.06 × 0.53 × 0.53 m at h = h_z = d/4, 2³ per cell
    for reach in meta["extent"]["moved_m"].values():
        assert all(0.0 <= r <= b for r, b in zip(reach, meta["extent"]["block_m"]))
    table = np.genfromtxt(csv, delimiter=",", names=True)
    np.testing.assert_allclose(table[table.dtype.names[1]], q, rtol=1e-4, atol=1e-4)
    assert (tmp_path / "q.png").exists()
    bad = _cli("--model", "drucker-prager", "--dp-match", "nope")
    assert bad.exit_code == 2
    assert "thesis" in bad.output


_TINY = dict(model="drucker-prager", cells_per_diameter=4, lateral_refinement=1, max_sinkage_ratio=0.02, records=8)


def test_cli_roll_indent3d_transfer_apic_runs_the_affine_transfer():
    """``--transfer apic`` reaches the model: the command's curve is that of
    ``FrictionalIndentation3D(transfer="apic")`` on the same tiny grid (to the printed 4 decimals), and the load
    rises with the sinkage."""
    res = _cli("--model", "drucker-prager", "--transfer", "apic", "--json")
    assert res.exit_code == 0, res.output
    q = np.array(json.loads(res.stdout.strip().splitlines()[-1])["Q/(rho g b d^2) [-]"])
    api = run_frictional_indentation_3d(FrictionalIndentation3D(transfer="apic", **_TINY))
    np.testing.assert_allclose(q, api.load_ratio, rtol=0.0, atol=1e-4 + 1e-4 * np.max(np.abs(q)))
    assert np.mean(q[-2:]) > np.mean(q[:2]) >= 0.0


def test_cli_roll_indent3d_smoothing_and_cell_weight_reach_the_model():
    """``--smoothing block-cell --cell-weight 0.2`` runs the library's ``FrictionalIndentation3D(smoothing=
    "block-cell", cell_weight=0.2)`` curve (to the printed 4 decimals), which differs from the default block
    smoothing's (else the options prove nothing); a weight with a smoothing it does not act on is refused when
    the input is built, naming the smoothing that would take it."""
    res = _cli("--model", "drucker-prager", "--smoothing", "block-cell", "--cell-weight", "0.2", "--json")
    assert res.exit_code == 0, res.output
    q = np.array(json.loads(res.stdout.strip().splitlines()[-1])["Q/(rho g b d^2) [-]"])
    lib = run_frictional_indentation_3d(FrictionalIndentation3D(smoothing="block-cell", cell_weight=0.2, **_TINY))
    np.testing.assert_allclose(q, lib.load_ratio, rtol=0.0, atol=1e-4 + 1e-4 * np.max(np.abs(q)))
    block = run_frictional_indentation_3d(FrictionalIndentation3D(**_TINY))
    assert np.max(np.abs(lib.load_ratio - block.load_ratio)) > 1e-3 * np.max(np.abs(block.load_ratio))
    with pytest.raises(ParameterError, match="block-cell"):
        FrictionalIndentation3D(cell_weight=0.2)


def test_a_hold_leaves_the_push_unchanged_and_records_the_held_wheel():
    """With ``hold_time`` the wheel stops at the final sinkage: the result's curve, window means and linearity
    are the push's, bit for bit those of a run without a hold, and the hold's records follow (as many per second
    as the push's, over the hold time) with a positive load."""
    push = run_frictional_indentation_3d(FrictionalIndentation3D(**_TINY))
    held = run_frictional_indentation_3d(FrictionalIndentation3D(hold_time=0.1, **_TINY))
    np.testing.assert_array_equal(held.sinkage_ratio, push.sinkage_ratio)
    np.testing.assert_array_equal(held.load_ratio, push.load_ratio)
    assert held.window_means == push.window_means and held.linearity == push.linearity
    t = held.hold["time_s"]
    spacing = 0.02 * 0.53 / 0.05 / 8  # push time / records [s]
    assert t[-1] == pytest.approx(0.1, rel=0.01)  # to the step (Δt 0.5 ms here)
    assert t.size >= round(0.1 / spacing) and np.all((np.diff(t) > 0.0) & (np.diff(t) < 1.01 * spacing))
    assert np.all(held.hold["load_ratio"] > 0.0)
    assert "hold" in held.to_dict() and "hold" not in push.to_dict()


# ------------------------------------------------------------------------------------------------ the 3D curves
def _ratio(a, b, low, high):
    from terramech.fe.roll.cases import window_ratio

    return window_ratio(a.sinkage_ratio, a.load_ratio, b.sinkage_ratio, b.load_ratio, low, high)


@pytest.fixture(scope="module", params=["flip", "apic"])
def curves_k1(request):
    """MC and the thesis-match DP at the cheapest setting that shows the MC/DP order: 8 cells/d, h_z = h
    (lateral refinement 1), the 1.06 × 0.53 × 0.53 m quarter block, s/d 0 … 0.1, 40 records (8 192 particles,
    4 462 steps), with the FLIP 0.95 blend (measured 149 s CPU for MC, 66 s for DP) and with the affine
    transfer (139 s, 66 s)."""
    return {key: run_frictional_indentation_3d(FrictionalIndentation3D(model=model, match="thesis",
                                                                       cells_per_diameter=8, lateral_refinement=1,
                                                                       transfer=request.param))
            for key, model in (("mc", "mohr-coulomb"), ("dp_thesis", "drucker-prager"))}


@pytest.mark.slow
def test_in_3d_mc_lies_above_the_thesis_match_dp_and_close_to_it_at_small_sinkage(curves_k1):
    """Thesis §3.3 (Fig 3.9, 3D wheel b/d 0.3, frictional soil): "the MC failure criterion seems to overestimate
    the expected results", and "for small values of vertical displacements there is good agreement" between MC
    and DP.  In plane strain the thesis-match DP is the far stronger law (MC/DP 0.79–0.92 on the large block,
    docs/fe_roll.md); in 3D the order is the thesis's (the point test above: in triaxial compression the thesis
    cone is the MC of φ' = 34.9°).

    Window means (:func:`~terramech.fe.roll.cases.window_ratio`), measured MC/DP at 8 cells/d:
    h_z = h: 1.10 / 1.10 / 1.08 over s/d 0–0.02 / 0.01–0.04 / 0.05–0.1; h_z = h/2: 1.19 / 1.25 / 1.60.
    h_z = h with half the time step (cfl 0.15): 1.10 / 1.14 / 1.08; with the affine transfer (APIC, h_z = h):
    1.12 / 1.10 / 1.12; but with pure FLIP (FLIP 1.0, where both curves lose load between s/d 0.015 and 0.04)
    1.03 / 0.90 / 1.25: the order is that of the FLIP 0.95 and APIC controls (run with both here).
    Asserted on the cheap grid: MC above DP in every window (> 1.0: the order, which both grids and both time
    steps show; the size of the excess is not converged, it grew by 0.5 from h_z = h to h/2 over 0.05–0.1) and,
    at small sinkage (0–0.02), within 1.3: the h/2 value (1.19) plus the change that refinement made (+0.09)
    again.  The load level itself depends on the FLIP fraction and, with both transfers, on V/Δt
    (docs/fe_roll_3d.md, "Affine transfer (APIC) in 3D"); this test is about the order of the two laws under the
    same numerics."""
    mc, dp = curves_k1["mc"], curves_k1["dp_thesis"]
    for low, high in ((0.0, 0.02), (0.01, 0.04), (0.05, 0.0999)):
        assert _ratio(mc, dp, low, high) > 1.0
    assert _ratio(mc, dp, 0.0, 0.02) < 1.3


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="measured: on the resolved lateral grids the 3D curve steepens (slope "
                   "ratio 1.94 at h_z = h/2, 1.90 at h/3), beyond the 1.83 of a surcharge-dominated s^1.5; "
                   "quasi-linear (0.88) only at h_z = h, where b/2 is 1.2 cells (docs/fe_roll_3d.md)")
def test_3d_thesis_match_dp_rises_quasi_linearly_on_a_lateral_grid_that_resolves_the_wheel():
    """Thesis §3.3: on the frictional soil "the vertical force varies in a quasi-linear way with sinkage".  The
    criterion of tests/test_fe_frictional_indent.py: slope ratio of the two halves of s/d 0 … 0.1
    (:func:`linearity`) in (0.75, 1.83) — a straight line's 1 less a quarter for the contact staircase, up to
    the s^1.5 of a pure surcharge term — R² > 0.95 against scatter.  Run at 8 cells/d with h_z = h/2 (b/2 = 2.4
    cells; 16 384 particles, 8 924 steps, 265 s CPU).  Measured: slope ratio 1.94, R² 0.973 (h_z = h/3: 1.90;
    on a 1.59 × 0.8 × 0.8 m block at h/2: 1.81, inside the band by 0.02; h_z = h: 0.88, but that grid does not
    resolve the wheel's half width and its load over s/d 0.05–0.1 is 44 % below the h/2 one).  So the 3D curve
    is convex, at or beyond the surcharge bound: the thesis's "quasi-linear" is not shown.  Note also that the
    load level depends on the FLIP fraction and Δt by factors of 2–3 (docs/fe_roll_3d.md); the affine transfer
    (APIC) does not remove that (its curve depends on V/Δt as much) and is convex as well: slope ratio 1.90 at
    h_z = h, 2.17 at h/2 (docs/fe_roll_3d.md, "Affine transfer (APIC) in 3D")."""
    res = run_frictional_indentation_3d(FrictionalIndentation3D(model="drucker-prager", match="thesis",
                                                                cells_per_diameter=8, lateral_refinement=2))
    assert res.linearity.r_squared > 0.95
    assert 0.75 < res.linearity.slope_ratio < 1.83


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="measured: a 3D wheel held at s/d 0.05 keeps 19 % (APIC) / 30 % (FLIP 0.95) "
                   "of its push load after 0.5 s, still falling (docs/fe_roll_3d.md, 'Affine transfer (APIC) in 3D')")
def test_3d_wheel_held_at_a_fixed_sinkage_keeps_its_load():
    """A quasi-static soil holds a wheel that stops: after the push to s/d 0.05 (DP thesis match, k = 1, APIC,
    the controls' speed) the wheel is held for 0.5 s, and the load over the last tenth of the hold should stay
    within 10 % of the load at the push's end (the 10 % allows the relaxation of an elastic overshoot; 2D
    plane-strain runs lost 5 % with the block smoothing, docs/fe_roll.md "Held punch").  Measured (8 192
    particles, 4 336 steps, 82 s CPU): 0.82 after 0.024 s, 0.42 after 0.1 s, 0.19 after 0.5 s, still falling
    2.8 % per 0.026 s; with FLIP 0.95 0.78 / 0.49 / 0.30.  So most of the pushed load is rate-borne (it depends
    on V/Δt as well, the docs' section) and the soil under a still wheel keeps flowing."""
    res = run_frictional_indentation_3d(FrictionalIndentation3D(model="drucker-prager", match="thesis",
                                                                cells_per_diameter=8, lateral_refinement=1,
                                                                max_sinkage_ratio=0.05, records=20, hold_time=0.5,
                                                                transfer="apic"))
    t, q = res.hold["time_s"], res.hold["load_ratio"]
    assert np.mean(q[t >= 0.45]) > 0.9 * res.load_ratio[-1]
