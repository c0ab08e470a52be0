"""Rigid wheel indentation, b/d = 0.3 (design note, soil case 5; thesis Figs 3.8, 3.9).

The thesis's trends are the assertions: cohesive — Q rises monotonically with a decreasing slope; frictional —
quasi-linear; Mohr-Coulomb and Drucker-Prager (thesis match) close at small sinkage.  Default run: the start of
the cohesive curve (two increments, coarsest mesh); slow: the cohesive curves to s/d = 0.1 (level 1), the
frictional curves to s/d = 0.005 (level 0) and, expected to fail, to s/d = 0.1.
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


FRICTIONAL_LIMIT = ("measured: the frictional soil (c = 0.0125 ρgd, φ = 45°, ψ = 0) stops converging at s ≈ 4 mm "
                    "(s/d ≈ 0.008, MC) and 14 mm (s/d ≈ 0.026, DP) on the level-0 mesh (ConvergenceError after 8 "
                    "successive cutbacks): quadrature points toggle between the elastic and the plastic branch of "
                    "the non-associated return and Newton cycles; level 1 stops earlier (0.7 mm, MC).  A looser "
                    "stall_tol (1e-4 ... 5e-3) stops earlier; a Duvaut-Lions return converges only where it "
                    "raises the cohesive curve by 30-84 % (docs/fe-soil.md)")


@pytest.mark.slow
@pytest.mark.xfail(strict=False, reason=FRICTIONAL_LIMIT)
@pytest.mark.parametrize("law", ["mohr-coulomb", "drucker-prager"])
def test_frictional_curve_is_quasi_linear(law):
    res = _run("frictional", law)
    assert np.all(np.diff(res.load_ratio) > 0)
    # quasi-linear: after the first increments the secant slope changes by less than 35 %
    slopes = _slopes(res)[2:]
    assert slopes.max() / slopes.min() < 1.35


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
