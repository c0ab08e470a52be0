"""Rigid rough strip footing / punch in plane strain (design note, soil case 2; thesis ch. 3).

A rigid rough strip of width B is pushed into the soil by prescribed settlement (all footing nodes: vertical
displacement -s, horizontal 0); half model with a symmetry plane at the footing centre.  The mean pressure
q = F / (B/2) against s/B approaches the collapse pressure: (2 + π)·c for φ = 0 (Prandtl 1920) and, with
associated flow and weight, about Nc·c + ½·γ·B·Nγ (Terzaghi superposition; factors from
:func:`terramech.laws.bearing.bearing_capacity_factors`, Nγ = 2 (Nq + 1) tan φ, Vesić 1973).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import ParameterError, check_range
from . import _model
from .material import SoilModel, check_strain, felupe_material


@dataclass(frozen=True)
class FootingInput:
    """Input of :func:`run_footing` (SI units).

    Parameters
    ----------
    soil : SoilModel
        The soil (gravity from its density; 0 for a weightless Prandtl check).
    width : float
        Footing width B [m].
    max_settlement_ratio : float
        Final settlement s/B [-].
    increments : int
        Number of equal settlement increments (each may be cut back).
    refinement : int
        Mesh level 0…5: ``2**(level + 2)`` elements under the half footing (4, 8, 16, 32, …).
    domain_width, domain_depth : float
        Half width and depth of the soil block in units of B [-].
    integration : str
        ``"reduced"`` (2×2 Gauss points per 8-node quadrilateral, default) or ``"full"`` (3×3; locks under
        plastic flow: collapse loads several per cent higher), see :func:`_model.solid_field`.
    strain : str
        ``"small"`` (default) or ``"finite"`` (total-Lagrange finite strain, :func:`.material.felupe_material`).
    """

    soil: SoilModel
    width: float = 1.0
    max_settlement_ratio: float = 0.03
    increments: int = 15
    refinement: int = 1
    domain_width: float = 4.0
    domain_depth: float = 3.0
    integration: str = "reduced"
    strain: str = "small"

    def __post_init__(self) -> None:
        check_strain(self.strain, "FootingInput")
        check_range("width", self.width, 0.0, None, low_inclusive=False, unit="m")
        check_range("max_settlement_ratio", self.max_settlement_ratio, 0.0, 0.5, low_inclusive=False)
        check_range("increments", self.increments, 1, 10000, high_inclusive=True)
        _model.check_refinement(self.refinement)
        check_range("domain_width", self.domain_width, 1.0, None, low_inclusive=False)
        check_range("domain_depth", self.domain_depth, 0.5, None, low_inclusive=False)
        if self.integration not in _model.INTEGRATIONS:
            raise ParameterError("integration", self.integration, " or ".join(map(repr, _model.INTEGRATIONS)))

    @property
    def elements_under_half_footing(self) -> int:
        return 2 ** (self.refinement + 2)


@dataclass
class FootingResult(_model.RunStats):
    """Result of :func:`run_footing`.

    Attributes
    ----------
    settlement : ndarray
        Settlement s [m] after each increment.
    pressure : ndarray
        Mean footing pressure q [Pa] after each increment.
    elements, nodes, dofs, wall_time, cutbacks, fnorms
        Mesh size (8-node quadrilaterals) and solver statistics (:class:`_model.RunStats`).
    """

    settlement: np.ndarray
    pressure: np.ndarray

    @property
    def collapse_pressure(self) -> float:
        """Pressure at the last increment [Pa] (the plateau for a converged run)."""
        return float(self.pressure[-1])


def footing_mesh(inp: FootingInput):
    """Graded 8-node mesh of the half domain x ∈ [0, W], y ∈ [-D, 0] [m], fine near the footing edge."""
    b2 = inp.width / 2
    n = inp.elements_under_half_footing
    xs_in = _model.graded_line(b2, n, b2, refine_end=0.5)
    # outside the footing: start at the edge element size, grow outwards
    edge_h = xs_in[-1] - xs_in[-2]
    x_out = b2 + _model.graded_line(n * edge_h, n, inp.domain_width * inp.width - b2, growth=1.2)
    xs = np.concatenate([xs_in, x_out[1:]])
    depth_lines = _model.graded_line(b2 * 1.5, int(np.ceil(1.5 * n * 0.75)), inp.domain_depth * inp.width,
                                     growth=1.2)
    ys = -depth_lines[::-1]
    return _model.quad8_mesh(xs, ys)


def reference_pressure(soil: SoilModel, width: float) -> float:
    """Nc·c + ½·γ·B·Nγ [Pa] (Prandtl's (2 + π)·c for φ = 0); Mohr-Coulomb parameters of ``soil``."""
    from ...laws.bearing import bearing_capacity_factors

    nc, nq, ng = bearing_capacity_factors(soil.friction_angle)
    return nc * soil.cohesion + 0.5 * soil.unit_weight * width * ng


def run_footing(inp: FootingInput, progress=None) -> FootingResult:
    """Push a rigid rough strip footing into the soil; return the pressure–settlement curve.

    Raises
    ------
    ConvergenceError
        If an increment does not converge after the cutbacks.
    """
    with _model.Timer() as timer:
        mesh = footing_mesh(inp)
        region, fieldc = _model.solid_field(mesh, "plane-strain", inp.integration)
        u = fieldc[0]
        items = _model.soil_items(fieldc, inp.soil, felupe_material(inp.soil, strain=inp.strain), 1)
        x, y = mesh.points.T
        tol_x = 1e-9 * inp.width
        b2 = inp.width / 2
        under = np.flatnonzero((np.abs(y) < tol_x) & (x <= b2 + tol_x))
        foot_mask = np.zeros(mesh.npoints, dtype=bool)
        foot_mask[under] = True
        boundaries = _model.half_model_boundaries(u, mesh.points, foot_mask, "footing")
        hist, forces = _model.push_down(
            fieldc, items, boundaries, "footing_y", inp.width * inp.max_settlement_ratio, inp.increments, under, 1,
            label="strip footing",
            what_to_try="more increments (--increments), a smaller final settlement, or another mesh level",
            progress=progress)
    pressure = forces / b2
    return FootingResult(np.asarray(hist.values), pressure, **_model.run_stats(mesh, 2, timer, hist))
