"""Rigid rough strip footing (design note, soil case 2): Prandtl and Nc·c + ½γBNγ.

Default run: the coarsest mesh with the von Mises cone (Drucker-Prager tanβ = 0, d = √3·c has exactly the
plane-strain strength of Tresca, and is the cheapest law); tolerance 10 % (coarse-mesh FE collapse loads are
upper bounds, a few per cent high; the slow test shows the error falling below 3 %).
Slow: Mohr-Coulomb over three meshes, and φ = 30° associated with weight.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("felupe")

from terramech.fe.soil.footing import FootingInput, reference_pressure, run_footing  # noqa: E402
from terramech.fe.soil.material import SoilModel  # noqa: E402

C = 10e3
PRANDTL = 2 + math.pi


def _order(fnorms):
    r = [x for x in fnorms if x > 1e-11]
    return math.log(r[-1] / r[-2]) / math.log(r[-2] / r[-3])


@pytest.fixture(scope="module")
def coarse_von_mises():
    soil = SoilModel(10e6, 0.3, 0.0, law="drucker-prager", dp_cohesion=math.sqrt(3) * C)
    return run_footing(FootingInput(soil, refinement=0, increments=8))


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


@pytest.mark.slow
def test_prandtl_error_falls_with_refinement_and_is_below_3_percent():
    soil = SoilModel(10e6, 0.3, 0.0, cohesion=C)
    errors = []
    for level in (0, 1, 2):
        res = run_footing(FootingInput(soil, refinement=level, increments=10))
        errors.append(res.collapse_pressure / C / PRANDTL - 1)
    assert errors[0] > errors[1] > errors[2] > 0
    assert errors[-1] < 0.03


@pytest.mark.slow
def test_frictional_associated_footing_matches_bearing_capacity_formula():
    """φ = 30°, ψ = φ, weight: within 10 % of Nc·c + ½γBNγ (Vesić 1973 Nγ = 2 (Nq + 1) tanφ)."""
    soil = SoilModel(50e6, 0.3, 1500.0, cohesion=20e3, friction_angle=math.radians(30),
                     dilation_angle=math.radians(30))
    res = run_footing(FootingInput(soil, width=0.5, refinement=1, increments=10, max_settlement_ratio=0.05))
    assert res.collapse_pressure == pytest.approx(reference_pressure(soil, 0.5), rel=0.10)
