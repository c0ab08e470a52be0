"""Rigid wheel indentation, b/d = 0.3 (design note, soil case 5; thesis Figs 3.8, 3.9).

The thesis's trends are the assertions: cohesive — Q rises monotonically with a decreasing slope; frictional —
quasi-linear; Mohr-Coulomb and Drucker-Prager (thesis match) close at small sinkage.  Default run: the start of
the cohesive curve (two increments, coarsest mesh); slow: the cohesive curves to s/d = 0.1 (level 1), the
frictional curves to s/d = 0.005 (Newton, level 0) and to s/d = 0.1 with the explicit solver (level 0).
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("felupe")

from terramech.fe.soil.indentation import IndentationInput, run_indentation, thesis_soil  # noqa: E402


def _run(kind, law, *, ratio=0.1, increments=10, refinement=0, match="thesis"):
    soil = thesis_soil(kind, law=law, match=match)
    return run_indentation(IndentationInput(soil, max_sinkage_ratio=ratio, increments=increments,
                                            refinement=refinement))


def test_thesis_soils_have_the_stated_dimensionless_groups():
    for kind, c_ratio, phi in (("cohesive", 1.25, 0.0), ("frictional", 1.25e-2, np.radians(45))):
        s = thesis_soil(kind)
        scale = s.unit_weight * 0.53
        assert s.cohesion / scale == pytest.approx(c_ratio)
        assert s.youngs_modulus / scale == pytest.approx(1e3)
        assert s.friction_angle == pytest.approx(phi) and s.dilation_angle == 0.0


def test_cohesive_indentation_starts_stiff_and_mc_dp_agree_at_small_sinkage():
    mc = _run("cohesive", "mohr-coulomb", ratio=0.01, increments=2)
    assert np.all(mc.load_ratio > 0) and np.all(np.diff(mc.load_ratio) > 0)
    # the slope falls already: the second increment adds less than the first (local yielding, thesis §3.4)
    assert mc.load_ratio[1] < 2 * mc.load_ratio[0]
    # with the plane-strain match, Drucker-Prager (φ = 0: von Mises, d = √3·c) has exactly Tresca's plane-strain
    # strength: the two return mappings must give the same wheel load (2 %: discretisation of the two laws)
    same = _run("cohesive", "drucker-prager", ratio=0.01, increments=2, match="plane_strain_nonassociated")
    np.testing.assert_allclose(same.load_ratio, mc.load_ratio, rtol=0.02)
    # thesis match (DP d = 2c on the Mises stress): stronger by at most 2/√3 in fully plastic plane strain; the
    # thesis calls DP and MC "close" at small sinkage, here they differ by about 12 % (the bound is 15.5 %)
    thesis = _run("cohesive", "drucker-prager", ratio=0.01, increments=2)
    ratio = thesis.load_ratio / mc.load_ratio
    assert np.all((ratio >= 1.0) & (ratio < 2 / np.sqrt(3) + 0.01))


def _slopes(res):
    return np.diff(np.concatenate([[0.0], res.load_ratio])) / np.diff(np.concatenate([[0.0], res.sinkage_ratio]))


@pytest.mark.slow
@pytest.mark.parametrize("law", ["mohr-coulomb", "drucker-prager"])
def test_cohesive_curve_rises_monotonically_with_falling_slope(law):
    """Level 1 (532 quad8), 10 increments to s/d = 0.1.  Measured MC: Q/(ρgbd²) = 1.20, 1.85, 2.23, 2.58, 2.88,
    3.13, 3.39, 3.45, 3.57, 3.59 (the level-0 mesh, 187 quad8, drops 1-2 % after s/d = 0.08 as its coarse contact
    front jumps from node to node; level 1 does not)."""
    res = _run("cohesive", law, refinement=1)
    assert res.sinkage_ratio[-1] == pytest.approx(0.1)
    assert np.all(np.diff(res.load_ratio) > 0)
    slopes = _slopes(res)
    # decreasing slope: the last third of the curve is less than half as steep as the first tenth
    assert slopes[-3:].mean() < 0.5 * slopes[0]


def _explicit(kind, law, *, steps=2000, increments=20, ratio=0.1, refinement=0, match="thesis", rounding=None):
    """The explicit (dynamic relaxation) solver, level 0, 20 increments to s/d = 0.1 (docs/fe-soil.md);
    ``rounding``: a :class:`terramech.fe.soil.rounded.MCRounding` for the Mohr-Coulomb soil."""
    from dataclasses import replace

    from terramech.fe.soil.explicit import ExplicitSettings

    soil = thesis_soil(kind, law=law, match=match)
    if rounding is not None:
        soil = replace(soil, rounding=rounding)
    return run_indentation(IndentationInput(soil, max_sinkage_ratio=ratio, increments=increments,
                                            refinement=refinement, solver="explicit",
                                            explicit=ExplicitSettings(steps_per_increment=steps)))


def _line_through_origin(res):
    """Least-squares slope k of Q/(ρgbd²) = k·s/d and the coefficient of determination R² of that line."""
    s, q = res.sinkage_ratio, res.load_ratio
    k = float(s @ q / (s @ s))
    return k, 1.0 - float(((q - k * s) ** 2).sum() / ((q - q.mean()) ** 2).sum())


@pytest.mark.slow
def test_explicit_cohesive_curve_matches_implicit():
    """Cohesive MC, level 0, s/d = 0.01 … 0.1: the explicit curve (20 increments, 2000 steps each) is Newton's
    (10 increments) within 4 % at every s/d (measured: within 2.0 %, e.g. 1.158 / 1.16 at 0.01, 3.451 / 3.51 at
    0.1; 42 s CPU), each recorded state in equilibrium (out-of-balance ratio < 1e-3)."""
    implicit = _run("cohesive", "mohr-coulomb")
    explicit = _explicit("cohesive", "mohr-coulomb")
    np.testing.assert_allclose(explicit.load_ratio[1::2], implicit.load_ratio, rtol=0.04)
    assert max(explicit.explicit.ratios) < 1e-3


@pytest.mark.slow
def test_frictional_curve_is_quasi_linear():
    """Frictional soil (φ 45°, ψ 0, c = 0.0125 ρgd), Drucker-Prager, explicit solver to s/d = 0.1 (level 0):
    the thesis's quasi-linear curve (Fig 3.9).  A line through the origin fits it with R² > 0.95 (measured
    0.979, slope 306), where the cohesive curve, which bends over, gives R² < 0.9 (asserted on the explicit
    cohesive run too; measured 0.30).  The curve rises overall (last value the largest); single increments may
    dip by up to a quarter where the coarse contact front jumps a node (measured −9 % at s/d 0.065, −4 % at
    0.095)."""
    res = _explicit("frictional", "drucker-prager")
    assert res.sinkage_ratio[-1] == pytest.approx(0.1)
    k, r2 = _line_through_origin(res)
    assert r2 > 0.95
    assert res.load_ratio[-1] == res.load_ratio.max()
    assert np.all(np.diff(res.load_ratio) > -0.25 * res.load_ratio[1:])
    cohesive = _explicit("cohesive", "mohr-coulomb")
    assert _line_through_origin(cohesive)[1] < 0.9


@pytest.mark.slow
def test_frictional_explicit_curve_does_not_depend_on_the_loading_rate():
    """The quasi-static check of the explicit solver: half the loading rate (4000 instead of 2000 steps per
    increment) changes the fitted slope of the frictional DP curve by less than 10 % (measured 306 → 284,
    −7.4 %; an earlier build of the same scheme gave 304 → 293: the staircase of contact events moves with the
    rate) and the load at s/d = 0.1 by less than 10 % (32.10 → 30.39); the kinetic energy at the end of each
    ramp stays below 1e-3 of the external work (measured ≤ 2.3e-4)."""
    fast = _explicit("frictional", "drucker-prager", steps=2000)
    slow = _explicit("frictional", "drucker-prager", steps=4000)
    assert _line_through_origin(slow)[0] == pytest.approx(_line_through_origin(fast)[0], rel=0.10)
    assert slow.load_ratio[-1] == pytest.approx(fast.load_ratio[-1], rel=0.10)
    assert max(fast.explicit.kinetic_ratios + slow.explicit.kinetic_ratios) < 1e-3


@pytest.mark.slow
@pytest.mark.parametrize("law", ["mohr-coulomb", "drucker-prager"])
def test_frictional_start_is_quasi_linear_unlike_cohesive(law):
    """The part of the frictional curve that converges (s/d ≤ 0.005, level 0): the secant stiffness Q/s at the
    end keeps at least 70 % of its first value (measured MC 0.83, DP 1.03), where the cohesive curve has lost
    more than half of it by s/d = 0.05 (measured MC level 0: 0.53 at 0.05, 0.30 at 0.1)."""
    res = _run("frictional", law, ratio=0.005, increments=5)
    assert np.all(np.diff(res.load_ratio) > 0)
    secant = res.load_ratio / res.sinkage_ratio
    assert secant[-1] > 0.7 * secant[0]


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["cohesive", "frictional"])
def test_mc_and_dp_are_close_at_small_sinkage(kind):
    """First increment s/d = 0.001 (level 0).  Measured DP/MC: cohesive 1.13, frictional 1.14."""
    mc = _run(kind, "mohr-coulomb", ratio=0.005, increments=5)
    dp = _run(kind, "drucker-prager", ratio=0.005, increments=5)
    # thesis match: within the 2/√3 strength ratio of the two criteria in plane strain (see above)
    assert 0.9 < dp.load_ratio[0] / mc.load_ratio[0] < 2 / np.sqrt(3) + 0.01


@pytest.mark.slow
def test_frictional_mohr_coulomb_explicit_reaches_full_sinkage_quasi_linear_start():
    """Mohr-Coulomb on the frictional soil, explicit solver (level 0): every increment to s/d = 0.1 reaches the
    equilibrium criteria; quasi-linear to s/d = 0.045 (R² > 0.9 of a line through the origin; measured 0.971),
    beyond which the recorded loads scatter by about ±30 % around a rising trend: the mean of the second half of
    the curve is above 1.3 × that of the first (measured 6.81 / 3.70 = 1.84).  The scatter is not the loading
    rate, non-associated flow, the Mohr-Coulomb corners, MC itself or the mesh level (docs/fe-soil.md, the
    soil6 diagnosis: the same with 6000 steps, ψ = φ, the rounded surface, DP under the plane-strain match, and
    level 1), so this test pins the usable start only."""
    res = _explicit("frictional", "mohr-coulomb")
    assert res.sinkage_ratio[-1] == pytest.approx(0.1)
    start = res.sinkage_ratio <= 0.0451
    s, q = res.sinkage_ratio[start], res.load_ratio[start]
    k = s @ q / (s @ s)
    assert 1 - ((q - k * s) ** 2).sum() / ((q - q.mean()) ** 2).sum() > 0.9
    half = len(res.load_ratio) // 2
    assert res.load_ratio[half:].mean() > 1.3 * res.load_ratio[:half].mean()


@pytest.mark.slow
def test_frictional_mc_and_dp_agree_at_small_sinkage_under_the_plane_strain_match():
    """Frictional soil, explicit solver, s/d = 0.001 … 0.005 in 5 increments (level 0).

    Theory: with ψ = ψ_DP = 0 the plastic flow is isochoric, and at a yielding point in plane strain it makes
    s_z = 0; the Drucker-Prager cone is then the Mohr-Coulomb criterion with sinφ* = tanβ/√3 and
    c*·cosφ* = d/√3.  The plane-strain match (tanβ = √3·sinφ, d = √3·c·cosφ) makes φ* = φ, c* = c: the same
    plane-strain collapse loads, ratio 1; before collapse s_z ≠ 0 lets DP yield first (DP <= MC).  Asserted:
    0.85 < DP/MC < 1.05 at each s/d (measured 0.90, 0.94, 0.96, 0.91, 0.94).  The thesis match (tanβ = 2·sinφ,
    d = 2·c·cosφ; design note's choice) is the MC of φ* = 54.7°, c* = 1.41·c in plane strain, stronger: its
    DP/MC is above the plane-strain match's at every s/d (measured 1.16, 1.28, 1.46, 1.38, 1.46)."""
    kw = dict(ratio=0.005, increments=5)
    mc = _explicit("frictional", "mohr-coulomb", **kw)
    dp_ps = _explicit("frictional", "drucker-prager", match="plane_strain", **kw)
    dp_thesis = _explicit("frictional", "drucker-prager", **kw)
    ratio = dp_ps.load_ratio / mc.load_ratio
    assert np.all((ratio > 0.85) & (ratio < 1.05))
    assert np.all(dp_thesis.load_ratio > dp_ps.load_ratio)


@pytest.mark.slow
def test_rounded_mohr_coulomb_leaves_the_cohesive_curve_unchanged():
    """The rounded Mohr-Coulomb (θT = 29°; φ = 0: Tresca, no apex) on the cohesive soil, explicit solver, level 0,
    s/d to 0.05 in 10 increments: within 2 % of the sharp surface at every s/d.  The bound: ψ = 0 plane-strain
    flow is at Lode angle 0, which the rounding does not change; states off θ = 0 change by at most
    lode_bound(0, 29°) = 0.5 %; the rest is the path spread of the explicit solver (±2 % against Newton).
    Measured: rounded / sharp = 0.9933 … 1.0033 (22 800 steps, 36 s CPU against 23 s for the sharp surface)."""
    from terramech.fe.soil.rounded import MCRounding

    sharp = _explicit("cohesive", "mohr-coulomb", ratio=0.05, increments=10)
    rounded = _explicit("cohesive", "mohr-coulomb", ratio=0.05, increments=10, rounding=MCRounding())
    np.testing.assert_allclose(rounded.load_ratio, sharp.load_ratio, rtol=0.02)
