"""Rigid rough strip footing (design note, soil case 2): Prandtl and Nc·c + ½γBNγ.

Default run: the coarsest mesh with the von Mises cone (Drucker-Prager tanβ = 0, d = √3·c has exactly the
plane-strain strength of Tresca, and is the cheapest law); tolerance 10 % (coarse-mesh FE collapse loads are
upper bounds, a few per cent high; the slow test shows the error falling below 3 %); reduced against full
integration (locking) and the absence of a propagating hourglass mode of the reduced-integrated quad8.
Slow: Mohr-Coulomb over three meshes, and φ = 30° associated with weight.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("felupe")

from terramech.fe.soil import _model  # noqa: E402
from terramech.fe.soil.footing import FootingInput, footing_mesh, reference_pressure, run_footing  # noqa: E402
from terramech.fe.soil.material import SoilModel  # noqa: E402

C = 10e3
PRANDTL = 2 + math.pi


def _order(fnorms):
    r = [x for x in fnorms if x > 1e-11]
    return math.log(r[-1] / r[-2]) / math.log(r[-2] / r[-3])


VON_MISES = SoilModel(10e6, 0.3, 0.0, law="drucker-prager", dp_cohesion=math.sqrt(3) * C)


@pytest.fixture(scope="module")
def coarse_von_mises():
    return run_footing(FootingInput(VON_MISES, refinement=0, increments=8))


def test_coarse_strip_footing_on_cohesive_soil_approaches_prandtl(coarse_von_mises):
    q = coarse_von_mises.pressure / C
    assert np.all(np.diff(q) > 0)  # monotonic loading curve
    assert q[-1] == pytest.approx(PRANDTL, rel=0.10)
    assert q[-1] > PRANDTL * 0.99  # a displacement FE collapse load is not below the exact one (upper bound)
    assert (q[-1] - q[-2]) / q[-1] < 0.02  # close to the plateau at s/B = 0.03


def test_footing_newton_converges_quadratically(coarse_von_mises):
    """The consistent tangent: the last iterations of the plastic increments converge with order ~2."""
    long_runs = [f for f in coarse_von_mises.fnorms if len([x for x in f if x > 1e-11]) >= 4]
    assert long_runs
    orders = [_order(f) for f in long_runs]
    assert np.median(orders) > 1.6


def test_full_integration_locks_and_reduced_integration_does_not(coarse_von_mises):
    """3×3 Gauss points over-stiffen isochoric plastic flow: a higher collapse load on the same mesh (measured
    level 0: q/c = 5.713 full against 5.527 reduced, +3.4 %; level 1 Mohr-Coulomb: 5.469 against 5.369)."""
    full = run_footing(FootingInput(VON_MISES, refinement=0, increments=8, integration="full"))
    assert full.pressure[-1] > 1.025 * coarse_von_mises.pressure[-1]


def _stiffness(mesh, integration):
    import felupe as fem

    region, fieldc = _model.solid_field(mesh, "plane-strain", integration)
    solid = fem.SolidBody(fem.LinearElastic(E=1.0, nu=0.3), fieldc)
    return fieldc, solid.assemble.matrix().toarray()


def test_reduced_integration_has_one_hourglass_mode_per_element_that_the_mesh_suppresses():
    """A single reduced-integrated quad8 has 4 zero-energy modes (3 rigid + 1 hourglass; full integration: 3);
    the supported footing mesh of level 0 has none (the hourglass mode does not propagate)."""
    import felupe as fem

    one = fem.mesh.Grid(np.array([0.0, 1.0]), np.array([0.0, 1.0])).convert(order=2)
    for integration, zero_modes in (("reduced", 4), ("full", 3)):
        _, k = _stiffness(one, integration)
        w = np.linalg.eigvalsh(k)
        assert np.sum(w < 1e-10 * w.max()) == zero_modes
    inp = FootingInput(VON_MISES, refinement=0)
    mesh = footing_mesh(inp)
    fieldc, k = _stiffness(mesh, "reduced")
    u = fieldc[0]
    x, y = mesh.points.T
    mask = (np.abs(y) < 1e-9) & (x <= 0.5 + 1e-9)
    boundaries = _model.half_model_boundaries(u, mesh.points, mask, "footing")
    dof0, dof1 = fem.dof.partition(fieldc, boundaries)
    w = np.linalg.eigvalsh(k[np.ix_(dof1, dof1)])
    assert w.min() > 1e-6 * w.max()  # no mechanism; condition number measured about 1e4


@pytest.mark.slow
def test_prandtl_error_falls_with_refinement_and_is_below_3_percent():
    """Measured (Mohr-Coulomb, s/B = 0.03): q/c = 5.536 / 5.369 / 5.267 (+7.7 / +4.4 / +2.4 %) on levels 0 / 1 / 2."""
    soil = SoilModel(10e6, 0.3, 0.0, cohesion=C)
    errors = []
    for level in (0, 1, 2):
        res = run_footing(FootingInput(soil, refinement=level, increments=10))
        errors.append(res.collapse_pressure / C / PRANDTL - 1)
    assert errors[0] > errors[1] > errors[2] > 0
    assert errors[-1] < 0.03


@pytest.mark.slow
def test_frictional_associated_footing_matches_bearing_capacity_formula():
    """φ = 30°, ψ = φ, weight: within 10 % of Nc·c + ½γBNγ (Vesić 1973 Nγ = 2 (Nq + 1) tanφ).  Measured
    q / (Nc·c + ½γBNγ) = 1.109 / 1.074 / 1.052 on levels 0 / 1 / 2 (the FE collapse load is an upper bound and
    the superposition of Nc and Nγ is conservative)."""
    soil = SoilModel(50e6, 0.3, 1500.0, cohesion=20e3, friction_angle=math.radians(30),
                     dilation_angle=math.radians(30))
    res = run_footing(FootingInput(soil, width=0.5, refinement=1, increments=10, max_settlement_ratio=0.05))
    assert res.collapse_pressure == pytest.approx(reference_pressure(soil, 0.5), rel=0.10)
