"""The rounded Mohr-Coulomb surface (terramech.fe.soil.rounded; after Abbo & Sloan 1995), explicit solver only.

Point checks: the gradient equals finite differences; with no apex rounding the surface is Mohr-Coulomb itself
between the Lode transition angles; the failure stress of isochoric triaxial compression, triaxial extension and
plane-strain paths (ψ = 0: the mean stress stays fixed, so the failure point is on a known Lode angle) equals
the closed form of the rounded surface and differs from Mohr-Coulomb by less than the stated bound.  The
explicit kernel (numba) equals its NumPy path for the rounded law.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from terramech.errors import ParameterError
from terramech.fe.soil import rounded
from terramech.fe.soil.material import SoilModel
from terramech.fe.soil.plasticity import mc_return, mc_yield

from _fe_soil_meshes import small_soil_mesh

PHI = math.radians(30.0)
SIN_PHI = math.sin(PHI)
COHESION = 10e3
K, G = 30e6, 12e6
THETA_T = math.radians(29.0)
P0 = -50e3  # mean stress of the paths [Pa], tension positive


def _apex(fraction=0.05):
    return rounded.MCRounding(THETA_T, fraction).apex(SIN_PHI, COHESION)


def test_gradient_equals_finite_differences():
    """∂F/∂σ_i of the rounded surface (both Lode zones, with and without apex rounding, F and the ψ = 0
    potential) against central differences: 1e-6 of the stress-free gradient scale (step 1e-3 Pa)."""
    rng = np.random.default_rng(2)
    h = 1e-3
    worst = 0.0
    for _ in range(400):
        sig = rng.normal(size=3) * 3e4 - 2e4
        for sin_a, coh, apex in ((SIN_PHI, COHESION, _apex()), (SIN_PHI, COHESION, 0.0), (0.0, 0.0, _apex())):
            _, grad = rounded._surface(sig, sin_a, coh, THETA_T, apex, True)
            fd = [(rounded._surface(sig + h * e, sin_a, coh, THETA_T, apex, False)[0]
                   - rounded._surface(sig - h * e, sin_a, coh, THETA_T, apex, False)[0]) / (2 * h) for e in np.eye(3)]
            worst = max(worst, float(np.max(np.abs(np.array(fd) - grad))))
    assert worst < 1e-6


def test_without_apex_rounding_the_surface_is_mohr_coulomb_between_the_transition_angles():
    """a = 0 and |θ| <= θT: F equals half the Mohr-Coulomb function (1e-9 relative); beyond θT it is larger
    (the rounded surface lies inside the hexagon)."""
    rng = np.random.default_rng(4)
    inside = beyond = 0
    for _ in range(2000):
        sig = np.diag(rng.normal(size=3) * 3e4 - 2e4)
        f_r = rounded.rounded_yield(sig, SIN_PHI, COHESION, THETA_T, 0.0)
        f_mc = 0.5 * mc_yield(sig, SIN_PHI, COHESION)
        s = np.diag(sig) - np.trace(sig) / 3
        j2, j3 = 0.5 * s @ s, np.prod(s)
        theta = math.asin(np.clip(-1.5 * math.sqrt(3) * j3 / j2**1.5, -1, 1)) / 3
        if abs(theta) <= THETA_T:
            assert f_r == pytest.approx(f_mc, rel=1e-9, abs=1e-9 * COHESION)
            inside += 1
        else:
            assert f_r >= f_mc - 1e-9 * COHESION
            beyond += 1
    assert inside > 100 and beyond > 10


def _isochoric_failure(direction, return_fn, steps=60, size=2e-4):
    """Drive the strain e·direction (traceless) in ``steps`` equal increments from the hydrostatic stress P0;
    return the final deviatoric radius σ̄ = sqrt(J2) [Pa] and mean stress [Pa] (ψ = 0: p stays P0)."""
    stress = P0 * np.eye(3)
    de = np.diag(direction) * size
    for _ in range(steps):
        trial = stress + 2 * G * de + (K - 2 * G / 3) * np.trace(de) * np.eye(3)
        stress, _ = return_fn(trial)
    p = np.trace(stress) / 3
    s = stress - p * np.eye(3)
    return math.sqrt(0.5 * np.sum(s * s)), p


# (path, strain direction, Lode angle of the failure state): θ = +30° is σ1 = σ2 (triaxial compression)
PATHS = [("triaxial compression", (0.5, 0.5, -1.0), math.pi / 6),
         ("triaxial extension", (1.0, -0.5, -0.5), -math.pi / 6),
         ("plane strain", (1.0, 0.0, -1.0), 0.0)]


@pytest.mark.parametrize("name,direction,theta", PATHS)
def test_failure_stress_changes_by_less_than_the_stated_bound(name, direction, theta):
    """ψ = 0 isochoric paths keep p = P0 and reach failure at the Lode angle of the path.  Mohr-Coulomb's
    failure radius is (c·cosφ - p·sinφ)/K_MC(θ) (1e-9); the rounded one is that times :func:`radius_ratio`
    (1e-8); and |1 - ratio| is within the stated bound lode_bound + apex term (plane strain: the apex term only,
    θ = 0 is not rounded)."""
    apex = _apex()
    mc = _isochoric_failure(direction, lambda t: mc_return(t, K, G, SIN_PHI, COHESION, 0.0))
    rd = _isochoric_failure(direction, lambda t: rounded.rounded_return(t, K, G, SIN_PHI, COHESION, 0.0, THETA_T,
                                                                          apex))
    assert mc[1] == pytest.approx(P0, rel=1e-12) and rd[1] == pytest.approx(P0, rel=1e-10)
    k_mc = math.cos(theta) - math.sin(theta) * SIN_PHI / math.sqrt(3)
    x = COHESION * math.cos(PHI) - P0 * SIN_PHI
    assert mc[0] == pytest.approx(x / k_mc, rel=1e-9)
    ratio = rounded.radius_ratio(P0, theta, SIN_PHI, COHESION, THETA_T, apex)
    assert rd[0] / mc[0] == pytest.approx(ratio, rel=1e-8)
    apex_term = 1 - math.sqrt(1 - (apex * SIN_PHI / x) ** 2)
    bound = apex_term + (rounded.lode_bound(SIN_PHI, THETA_T) if theta != 0.0 else 0.0)
    assert 0.0 <= 1.0 - rd[0] / mc[0] <= bound * (1 + 1e-9)
    if theta == math.pi / 6:  # the bound is reached in triaxial compression (0.9 % at φ = 30°, θT = 29°)
        assert 1.0 - rd[0] / mc[0] > 0.5 * bound


def test_return_beyond_the_tip_goes_to_the_tip():
    """A tensile hydrostatic trial beyond the rounded tip (c·cotφ - a) returns to the tip for ψ = 0."""
    apex = _apex()
    tip = COHESION / math.tan(PHI) - apex
    stress, dlam = rounded.rounded_return((tip + 5e3) * np.eye(3) + np.diag([1e3, 0, -1e3]), K, G, SIN_PHI,
                                          COHESION, 0.0, THETA_T, apex)
    assert np.allclose(stress, tip * np.eye(3), rtol=1e-12)
    assert dlam > 0


def test_rounding_is_validated_and_refused_by_newton():
    with pytest.raises(ParameterError):
        rounded.MCRounding(math.radians(30.0))
    with pytest.raises(ParameterError):
        rounded.MCRounding(apex_fraction=1.0)
    base = dict(youngs_modulus=1e7, poisson_ratio=0.3, density=1700.0, cohesion=1e3, friction_angle=PHI)
    with pytest.raises(ParameterError):
        SoilModel(youngs_modulus=1e7, poisson_ratio=0.3, density=1700.0, law="drucker-prager", tan_beta=1.0,
                  dp_cohesion=1e3, rounding=rounded.MCRounding())
    soil = SoilModel(**base, rounding=rounded.MCRounding())
    assert soil.drucker_prager().rounding is None
    assert soil.explicit_strength()[0] == 2
    pytest.importorskip("felupe")
    from terramech.fe.soil.indentation import IndentationInput
    from terramech.fe.soil.material import felupe_material
    with pytest.raises(ParameterError, match="explicit"):
        felupe_material(soil)
    with pytest.raises(ParameterError, match="explicit"):
        IndentationInput(soil)


@pytest.mark.parametrize("geometry", ["plane-strain", "3d"])
def test_compiled_kernel_equals_numpy_path_for_the_rounded_law(geometry):
    """The explicit body's numba kernel (closed-form plane-strain principal stresses in 2D) and the NumPy path
    give the same stress and force for the rounded frictional soil in a plastic state (1e-9 relative: the
    cutting-plane iterations stop at 1e-10 of the stress scale), and the rounded force differs from the sharp
    Mohr-Coulomb one by a little (the surfaces differ near the edges)."""
    pytest.importorskip("numba")
    pytest.importorskip("felupe")
    from dataclasses import replace

    from terramech.fe.soil import _model
    from terramech.fe.soil.explicit import ExplicitSolid
    from terramech.fe.soil.indentation import thesis_soil
    from terramech.fe.soil.material import geostatic_stress, quadrature_points

    sharp = thesis_soil("frictional")
    soil = replace(sharp, rounding=rounded.MCRounding())
    mesh, axis = small_soil_mesh(sharp, geometry)
    region, fieldc = _model.solid_field(mesh, geometry)
    stress0 = geostatic_stress(soil, np.maximum(-quadrature_points(fieldc[0])[axis], 0.0), axis)
    solid = ExplicitSolid(region, soil, stress0)
    u = 1e-4 * np.random.default_rng(5).standard_normal(fieldc[0].values.shape)
    f1 = solid.force(u)
    s1 = solid.trial_stress.copy()
    assert solid.plastic_points > 0.2 * s1[0, 0].size
    f2 = solid.force(u, compiled=False)
    assert np.abs(f1 - f2).max() < 1e-9 * np.abs(f2).max()
    assert np.abs(s1 - solid.trial_stress).max() < 1e-9 * np.abs(s1).max()
    f_sharp = ExplicitSolid(region, sharp, stress0).force(u)
    change = np.abs(f1 - f_sharp).max() / np.abs(f_sharp).max()
    assert 0.0 < change < 0.1


def test_cli_indent_rounding_runs_explicit_and_is_refused_elsewhere():
    """``terramech fe indent --rounding 29deg``: with the explicit solver one short increment of the frictional
    soil gives a positive load within 10 % of the sharp surface's (s/d = 0.001: mostly elastic, and the rounding
    moves the strength by at most 1.1 % at φ = 45°) and reports θT; with Newton, or with --law dp, a clear
    error (exit code 2 or 1, the message names what to use)."""
    pytest.importorskip("felupe")
    import json

    from click.testing import CliRunner

    from terramech.cli import main

    args = ["fe", "indent", "--soil", "frictional", "--solver", "explicit", "--max-sinkage-ratio", "0.001",
            "--increments", "1", "--explicit-steps", "1000", "--json"]
    runner = CliRunner()
    rounded_run = runner.invoke(main, args + ["--rounding", "29deg"])
    assert rounded_run.exit_code == 0, rounded_run.output
    out = json.loads(rounded_run.stdout)
    assert out["meta"]["rounding_deg"] == pytest.approx(29.0)
    sharp = json.loads(runner.invoke(main, args).stdout)
    assert out["load_ratio"][0] == pytest.approx(sharp["load_ratio"][0], rel=0.10)
    implicit = runner.invoke(main, ["fe", "indent", "--soil", "frictional", "--rounding", "29deg",
                                    "--max-sinkage-ratio", "0.001", "--increments", "1"])
    assert implicit.exit_code != 0 and "explicit" in implicit.output
    dp = runner.invoke(main, args + ["--rounding", "29deg", "--law", "dp"])
    assert dp.exit_code != 0 and "--law mc" in dp.output


@pytest.mark.parametrize("sin_psi", [0.0, SIN_PHI])
def test_cutting_plane_return_converges_without_the_tip_fallback(sin_psi):
    """Compressive trial stresses up to 5 × |p| of deviatoric overshoot: every plastic return converges by the
    cutting-plane iterations (no fallback to the tip, which only a trial beyond the tip may take) in at most 20
    iterations (measured on the thesis frictional soil: mean 2.1–2.7, at most 5), and ends on the surface
    (|F| within the iteration tolerance, 1e-10 of the trial's stress scale)."""
    apex = _apex()
    rng = np.random.default_rng(7)
    plastic = 0
    for _ in range(2000):
        p = -rng.uniform(0.0, 2e5)
        dev = rng.normal(size=3) * abs(p) * rng.uniform(0.0, 5.0)
        trial = p + dev - dev.mean()
        sig, dlam, iterations = rounded.rounded_return_principal(trial, K, G, SIN_PHI, COHESION, sin_psi, THETA_T,
                                                                  apex)
        if dlam > 0:
            plastic += 1
            assert 0 < iterations <= 20
            # the iterations stop at |F| <= 1e-10 of the trial's stress scale
            scale = np.abs(trial).sum() + COHESION
            assert abs(rounded.rounded_yield(np.diag(sig), SIN_PHI, COHESION, THETA_T, apex)) <= 1e-10 * scale
    assert plastic > 500
