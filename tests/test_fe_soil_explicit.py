"""The explicit quasi-static solver (terramech.fe.soil.explicit; dynamic relaxation with local damping).

Default run: the internal force against felupe's assembly (elastic and plastic, MC and DP), the compiled kernel
against the NumPy path, the stability bound of the fictitious mass, equilibrium of the geostatic start, and
the start of the cohesive indentation curve against the implicit (Newton) solution.  Slow: the curves.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("felupe")

from terramech.errors import ParameterError  # noqa: E402
from terramech.fe.soil import _model  # noqa: E402
from terramech.fe.soil.explicit import ExplicitSettings, ExplicitSolid  # noqa: E402
from terramech.fe.soil.indentation import (IndentationInput, indentation_mesh, run_indentation,  # noqa: E402
                                           thesis_soil)
from terramech.fe.soil.material import felupe_material, geostatic_stress, quadrature_points  # noqa: E402

from _fe_soil_meshes import small_soil_mesh  # noqa: E402


def _body(kind, law, geometry="plane-strain"):
    """The level-0 indentation soil body: felupe items and an ExplicitSolid with the same geostatic stress."""
    soil = thesis_soil(kind, law=law)
    mesh, axis = small_soil_mesh(soil, geometry)
    region, fieldc = _model.solid_field(mesh, geometry)
    items = _model.soil_items(fieldc, soil, felupe_material(soil), axis)
    depth = np.maximum(-quadrature_points(fieldc[0])[axis], 0.0)
    return fieldc, items, ExplicitSolid(region, soil, geostatic_stress(soil, depth, axis))


@pytest.mark.parametrize("kind,law", [("cohesive", "mohr-coulomb"), ("frictional", "mohr-coulomb"),
                                      ("frictional", "drucker-prager")])
@pytest.mark.parametrize("amplitude", [1e-6, 3e-3])
def test_internal_force_equals_felupe_assembly(kind, law, amplitude):
    """The same return mapping from the same geostatic stress: the explicit body's force equals felupe's
    SolidBody residual to round-off, elastic (1 µm) and plastic (3 mm random displacements: most points yield;
    exercises the closed-form plane-strain principal stresses of the Mohr-Coulomb path)."""
    fieldc, items, solid = _body(kind, law)
    u = amplitude * np.random.default_rng(3).standard_normal(fieldc[0].values.shape)
    fieldc[0].values[:] = u
    reference = items[0].assemble.vector(field=fieldc).toarray().ravel()
    force = solid.force(u)
    assert np.abs(force - reference).max() < 1e-10 * np.abs(reference).max()
    if amplitude > 1e-4:
        assert solid.plastic_points > 0.5 * solid.stress[0, 0].size


@pytest.mark.parametrize("law", ["mohr-coulomb", "drucker-prager"])
@pytest.mark.parametrize("geometry", ["plane-strain", "3d"])
def test_compiled_kernel_equals_numpy_path(law, geometry):
    """numba kernel and NumPy einsum path: same stress and force (plastic state, 1e-12 relative)."""
    pytest.importorskip("numba")
    fieldc, _, solid = _body("frictional", law, geometry)
    u = 3e-3 * np.random.default_rng(5).standard_normal(fieldc[0].values.shape)
    f1 = solid.force(u)
    s1 = solid.trial_stress.copy()
    f2 = solid.force(u, compiled=False)
    assert np.abs(f1 - f2).max() < 1e-12 * np.abs(f2).max()
    assert np.abs(s1 - solid.trial_stress).max() < 1e-12 * np.abs(s1).max()


def test_gershgorin_mass_makes_unit_step_stable():
    """Central differences with Δt = 1 are stable when the largest eigenvalue of M⁻¹K is below 4/(1 + α)
    (local damping scales forces by up to 1 + α): the mass (1 + α)/4·Σ|K_ij| × 1.25 keeps it below
    4/(1.25 (1 + α)), by Gershgorin's theorem; checked on the elastic stiffness of the free dof."""
    import felupe as fem
    from scipy.sparse import diags
    from scipy.sparse.linalg import eigsh

    fieldc, _, solid = _body("cohesive", "mohr-coulomb")
    soil = thesis_soil("cohesive")
    K = fem.SolidBody(fem.LinearElastic(E=soil.youngs_modulus, nu=soil.poisson_ratio),
                      fieldc).assemble.matrix().tocsr()
    x, y = fieldc[0].region.mesh.points.T
    fixed = np.zeros((len(x), 2), dtype=bool)
    fixed[np.isclose(x, 0) | np.isclose(x, x.max()), 0] = True
    fixed[np.isclose(y, y.min())] = True
    free = ~fixed.ravel()
    alpha = ExplicitSettings().damping
    m = 1.25 * 0.25 * (1 + alpha) * solid.gershgorin_mass()[free]
    d = diags(1 / np.sqrt(m))
    lam = eigsh(d @ K[free][:, free] @ d, k=1, which="LA", return_eigenvectors=False)[0]
    assert lam < 4 / (1.25 * (1 + alpha)) * (1 + 1e-9)
    assert lam > 0.25 * 4 / (1.25 * (1 + alpha))  # and the bound is not wastefully loose (within a factor 4)


def test_explicit_settings_and_solver_are_validated():
    with pytest.raises(ParameterError, match="damping"):
        ExplicitSettings(damping=1.0)
    with pytest.raises(ParameterError, match="solver"):
        IndentationInput(thesis_soil("cohesive"), solver="dynamic")
    with pytest.raises(ParameterError, match="viscous_ratio"):
        IndentationInput(thesis_soil("cohesive"), solver="explicit", viscous_ratio=1.0)


def _explicit(kind, law, *, ratio, increments, steps, refinement=0, relax_tol=1e-3, **kw):
    soil = thesis_soil(kind, law=law)
    settings = ExplicitSettings(steps_per_increment=steps, relax_tol=relax_tol)
    return run_indentation(IndentationInput(soil, max_sinkage_ratio=ratio, increments=increments,
                                            refinement=refinement, solver="explicit", explicit=settings, **kw))


def test_explicit_cohesive_start_matches_implicit():
    """Cohesive soil, level 0, s/d = 0.01 in two increments: the explicit (dynamic relaxation) wheel load is
    that of Newton's solution within 3 % (measured −0.9 % with 2500 steps per increment; the remainder falls
    with the loading rate: −2.6 % at 500, −1.3 % at 1000) and in equilibrium (out-of-balance ratio below 1e-3,
    kinetic energy below 1e-3 of the work)."""
    implicit = run_indentation(IndentationInput(thesis_soil("cohesive"), max_sinkage_ratio=0.01, increments=2,
                                                refinement=0))
    explicit = _explicit("cohesive", "mohr-coulomb", ratio=0.01, increments=2, steps=2500)
    assert explicit.load_ratio[-1] == pytest.approx(implicit.load_ratio[-1], rel=0.03)
    assert max(explicit.explicit.ratios) < 1e-3
    assert max(explicit.explicit.kinetic_ratios) < 1e-3


def test_cli_indent_explicit_reports_the_equilibrium_measures():
    """``terramech fe indent --solver explicit``: one short increment (s/d = 0.002) of the cohesive soil; the JSON
    carries the curve and the explicit solver's equilibrium measures, and the wheel load is positive; the
    ``--mass-safety`` given reaches the solver's settings, and one at or below 1 (an unstable mass) is refused."""
    import json

    from click.testing import CliRunner

    from terramech.cli import main

    res = CliRunner().invoke(main, ["fe", "indent", "--soil", "cohesive", "--solver", "explicit",
                                    "--max-sinkage-ratio", "0.002", "--increments", "1", "--explicit-steps",
                                    "1000", "--mass-safety", "2", "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)
    assert out["meta"]["solver"] == "explicit"
    assert out["meta"]["mass_safety"] == 2.0
    assert out["meta"]["max_out_of_balance_ratio"] < 1e-3
    assert out["load_ratio"][0] > 0
    bad = CliRunner().invoke(main, ["fe", "indent", "--solver", "explicit", "--mass-safety", "1"])
    assert bad.exit_code == 2 and "--mass-safety" in bad.output


@pytest.mark.parametrize("friction", [0.0, 0.5])
def test_contact_force_equals_felupe_over_accepted_states(friction):
    """CylinderContactForce against felupe's ContactRigidCylinder vector over 6 accepted states: the wheel goes
    down 1 mm per state and sideways ±30 mm, so that points come into contact (interpolated first contact),
    stick and slide (Coulomb limit); same force to 1e-9 relative in every state."""
    import felupe as fem

    from terramech.fe.soil.explicit import CylinderContactForce

    soil = thesis_soil("cohesive")
    mesh = indentation_mesh(IndentationInput(soil, refinement=0))
    x, y = mesh.points.T.copy()
    top = np.flatnonzero((np.abs(y) < 1e-9) & (x <= 0.24))
    mesh.update(points=np.vstack([mesh.points, [0.0, 0.265]]))
    region, fieldc = _model.solid_field(mesh, "plane-strain")
    items = _model.soil_items(fieldc, soil, felupe_material(soil), 1)
    contact = fem.ContactRigidCylinder(fieldc, points=top, centerpoint=mesh.npoints - 1, radius=0.265,
                                       friction=friction, multiplier=10.0, items=[items[0]],
                                       multiplier_update="once")
    ours = CylinderContactForce(contact)
    u = fieldc[0].values
    rng = np.random.default_rng(7)
    slid = 0
    for k in range(1, 7):
        u[:-1] += 2e-4 * rng.standard_normal(u[:-1].shape)
        u[-1] = [3e-2 * (-1) ** k, -1e-3 * k]
        reference = contact.assemble.vector().toarray().ravel()
        force = ours.force(u)
        assert np.abs(force - reference).max() <= 1e-9 * np.abs(reference).max()
        slid += int(contact.results.slip.sum())
        contact.results.update_statevars()
        ours.accept()
    assert contact.results.statevars["active"].sum() >= 3
    if friction:
        assert slid > 0  # the Coulomb limit was reached somewhere


# ------------------------------------------------------------------------ the kernel's principal-stress helpers
def test_sorting_network_orders_every_permutation_and_ties_descending():
    """``explicit._descending`` (the kernel's replacement for argsort): for every order of three values, with
    and without ties, the values come out descending and ``sorted[k] = v[order[k]]`` with ``order`` a permutation."""
    from itertools import permutations

    from terramech.fe.soil.explicit import _descending

    for values in ([3.0, -1.0, 2.0], [1.0, 1.0, -4.0], [0.5, 2.0, 2.0], [7.0, 7.0, 7.0]):
        for v in permutations(values):
            out, order = _descending(*v)
            assert sorted(order) == [0, 1, 2]
            np.testing.assert_array_equal(out, np.asarray(v)[order])
            assert out[0] >= out[1] >= out[2]


@pytest.mark.parametrize("case", ["random", "repeated_major", "repeated_minor", "hydrostatic", "zero"])
def test_trigonometric_extreme_principal_stresses_equal_the_eigen_solve(case):
    """``explicit._extreme_principal_3d`` (the 3D Mohr-Coulomb elastic check): σ1 and σ3 equal NumPy's
    eigenvalues within 10⁻⁸ of the returned scale (|mean stress| + the deviatoric size) where two eigenvalues
    meet (the acos round-off its docstring states; the check's margin is 100 times that), 10⁻¹² of it for
    distinct eigenvalues; and the scale is at least a third of the largest |eigenvalue|."""
    from terramech.fe.soil.explicit import _extreme_principal_3d

    rng = np.random.default_rng(11)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    a = {"random": (lambda m: 1e4 * (m + m.T))(rng.normal(size=(3, 3))),
         "repeated_major": q @ np.diag([-2e3, -2e3, -9e3]) @ q.T,
         "repeated_minor": q @ np.diag([-1e3, -5e3, -5e3]) @ q.T,
         "hydrostatic": -3e3 * np.eye(3),
         "zero": np.zeros((3, 3))}[case]
    s1, s3, scale = _extreme_principal_3d(a)
    w = np.linalg.eigvalsh(a)
    tol = (1e-12 if case == "random" else 1e-8) * max(scale, 1.0)
    assert abs(s1 - w[-1]) <= tol and abs(s3 - w[0]) <= tol
    assert scale >= abs(w).max() / 3.0


def test_3d_mohr_coulomb_elastic_check_never_passes_a_yielding_point_and_passes_clearly_elastic_ones():
    """The kernel's 3D Mohr-Coulomb check (``explicit._elastic``, kind 1) skips the return for the points it
    calls elastic, so it must never call a point elastic that the return mapping would change: over 20 000
    random trial stresses around the frictional soil's yield surface (f from about -1 to +1 times the stress
    size), none it passes has f > 0 (:func:`.plasticity.mc_yield`), and it passes every point with f below
    -10⁻⁵ of the stress size (the margin is 10⁻⁶); and points 10⁻⁹ of the stress outside the surface, where the
    trigonometric round-off is largest relative to f, are not passed."""
    import math

    from terramech.fe.soil.explicit import _elastic
    from terramech.fe.soil.plasticity import mc_yield

    soil = thesis_soil("frictional")
    sin_phi, c = math.sin(soil.friction_angle), soil.cohesion
    rng = np.random.default_rng(13)
    passed_yielding = missed_elastic = 0
    for _ in range(20000):
        m = rng.normal(size=(3, 3))
        trial = 2e3 * (m + m.T) - 4e3 * abs(rng.normal()) * np.eye(3)
        f = mc_yield(trial, sin_phi, c)
        size = np.abs(np.linalg.eigvalsh(trial)).max() + c
        ok = _elastic(1, 3, trial, sin_phi, c, 0.0)
        passed_yielding += bool(ok and f > 0.0)
        missed_elastic += bool(not ok and f < -1e-5 * size)
    assert passed_yielding == 0 and missed_elastic == 0
    # just outside the surface (f = +10⁻⁹ of the stress size, rotated principal stresses, equal σ1 = σ2 too)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    for s3, s2_share in ((-8e3, 0.3), (-2e4, 1.0), (-5e2, 0.0)):
        s1 = (2.0 * c * math.cos(soil.friction_angle) + s3 * (1.0 - sin_phi)) / (1.0 + sin_phi) + 1e-9 * abs(s3)
        trial = q @ np.diag([s1, s3 + s2_share * (s1 - s3), s3]) @ q.T
        assert mc_yield(trial, sin_phi, c) > 0.0
        assert not _elastic(1, 3, trial, sin_phi, c, 0.0)
