"""Rigid rough plate pressed into the soil: elastic stiffness (soil case 3) and pressure–sinkage (case 4).

The plate (B × L, B <= L) is a set of surface nodes with prescribed displacement (vertical -z, horizontal 0:
rough and rigid).  Three geometries:

- ``"3d"``: quarter model (symmetry planes x = 0 and y = 0), 20-node hexahedra, the true rectangle;
- ``"axisymmetric"``: a circular plate of the same area (radius sqrt(B·L/π)), 8-node quadrilaterals;
- ``"plane-strain"``: a strip of width B (L → ∞), 8-node quadrilaterals (cheapest; stiffer soil response).

Pressure = vertical force / plate area.  Elastic stiffness is compared with Gazetas (1991) through
:func:`terramech.laws.bearing.gazetas_vertical_stiffness` (thesis Eq 3.1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import ParameterError, check_range
from . import _model
from .material import SoilModel, check_strain, felupe_material


@dataclass(frozen=True)
class PlateInput:
    """Input of :func:`run_plate` (SI units).

    Parameters
    ----------
    soil : SoilModel
        The soil (gravity from its density).
    width, length : float
        Plate sides B <= L [m] (thesis bevameter plate: 0.15 × 0.3048 m).
    max_sinkage : float
        Final sinkage [m].
    increments : int
        Equal sinkage increments (each may be cut back).
    geometry : str
        ``"3d"``, ``"axisymmetric"`` or ``"plane-strain"``.
    refinement : int
        Mesh level 0…5: ``2**(level + 1)`` elements across the half width B/2.
    domain : float
        Soil block half-size and depth in units of L [-].
    elastic : bool
        Linear elastic soil (for the stiffness check) instead of the plastic law.
    rough : bool
        Rough plate (horizontal displacement of the contact nodes held at zero) or smooth (free).
    growth : float
        Ratio of successive element sizes beyond the plate's edge zone [-] (1.3; larger: a coarser far field,
        fewer unknowns: 1.7 gives 490 instead of 1 200 hex20 for the thesis plate on a 0.58 m block).
    strain : str
        Plastic soil only: ``"small"`` (default) or ``"finite"`` (total-Lagrange finite strain,
        :func:`.material.felupe_material`).  The elastic stiffness check is small strain.
    """

    soil: SoilModel
    width: float = 0.15
    length: float = 0.3048
    max_sinkage: float = 0.05
    increments: int = 20
    geometry: str = "3d"
    refinement: int = 1
    domain: float = 4.0
    elastic: bool = False
    rough: bool = True
    growth: float = 1.3
    strain: str = "small"

    def __post_init__(self) -> None:
        check_strain(self.strain, "PlateInput")
        if self.elastic and self.strain != "small":
            raise ParameterError("strain", self.strain, "'small' with elastic=True (the plate stiffness is a "
                                 "small-strain quantity)", "PlateInput")
        check_range("width", self.width, 0.0, None, low_inclusive=False, unit="m")
        check_range("length", self.length, self.width, None, unit="m", context="plate (B <= L)")
        check_range("max_sinkage", self.max_sinkage, 0.0, None, low_inclusive=False, unit="m")
        check_range("increments", self.increments, 1, 10000, high_inclusive=True)
        _model.check_refinement(self.refinement)
        check_range("domain", self.domain, 1.0, None, low_inclusive=False)
        check_range("growth", self.growth, 1.0, 3.0, high_inclusive=True)
        if self.geometry not in _model.GEOMETRIES:
            raise ParameterError("geometry", self.geometry, " or ".join(map(repr, _model.GEOMETRIES)))

    @property
    def radius(self) -> float:
        """Radius of the circular plate of equal area [m] (axisymmetric model)."""
        return (self.width * self.length / np.pi) ** 0.5

    @property
    def area(self) -> float:
        """Loaded area [m²] of the modelled plate (per unit length for plane strain: B)."""
        return self.width if self.geometry == "plane-strain" else self.width * self.length


@dataclass
class PlateResult(_model.RunStats):
    """Result of :func:`run_plate`.

    Attributes
    ----------
    sinkage : ndarray
        Plate sinkage [m] after each increment.
    pressure : ndarray
        Mean contact pressure [Pa] (force / area).
    force : ndarray
        Vertical force on the whole plate [N] (per metre of strip in plane strain).
    elements, nodes, dofs, wall_time, cutbacks, fnorms
        Mesh size of the modelled part and solver statistics (:class:`_model.RunStats`).
    """

    sinkage: np.ndarray
    pressure: np.ndarray
    force: np.ndarray

    @property
    def initial_stiffness(self) -> float:
        """Force / sinkage of the first increment [N/m] (whole plate)."""
        return float(self.force[0] / self.sinkage[0])


def _lines(half: float, n: int, total: float, growth: float = 1.3) -> np.ndarray:
    """Fine zone [0, half] with n elements refined towards the plate edge, then a zone of edge-sized elements
    of the same extent, then growing elements to ``total``."""
    inner = _model.graded_line(half, n, half, refine_end=0.5)
    edge_h = inner[-1] - inner[-2]
    outer = half + _model.graded_line(max(n // 2, 1) * edge_h, max(n // 2, 1), total - half, growth=growth)
    return np.concatenate([inner, outer[1:]])


def plate_mesh(inp: PlateInput):
    """The mesh of the modelled part; the plate is on z = 0 (3D) or y = 0 (2D) starting at the origin."""
    n = 2 ** (inp.refinement + 1)
    total = inp.domain * inp.length
    half = inp.radius if inp.geometry == "axisymmetric" else inp.width / 2
    xs = _lines(half, n, total, inp.growth)
    depth = -_lines(half, n, total, inp.growth)[::-1]
    if inp.geometry == "axisymmetric":  # felupe: x axial (vertical), y radial
        return _model.quad8_mesh(depth, xs)
    if inp.geometry != "3d":
        return _model.quad8_mesh(xs, depth)
    ny = max(int(round(n * inp.length / inp.width)), n)
    ys = _lines(inp.length / 2, ny, total, inp.growth)
    return _model.hex20_mesh(xs, ys, depth)


def run_plate(inp: PlateInput, progress=None) -> PlateResult:
    """Press the rigid plate into the soil; return the pressure–sinkage curve.

    Raises
    ------
    ConvergenceError
        If an increment does not converge after the cutbacks (the message names it and what to try).
    """
    import felupe as fem

    with _model.Timer() as timer:
        mesh = plate_mesh(inp)
        dim = 3 if inp.geometry == "3d" else 2
        vert = {"3d": 2, "plane-strain": 1, "axisymmetric": 0}[inp.geometry]
        lateral = {"3d": (0, 1), "plane-strain": (0,), "axisymmetric": (1,)}[inp.geometry]
        region, fieldc = _model.solid_field(mesh, inp.geometry)
        u = fieldc[0]
        soil = inp.soil
        if inp.elastic:
            umat = fem.LinearElastic(E=soil.youngs_modulus, nu=soil.poisson_ratio)
        else:
            umat = felupe_material(soil, strain=inp.strain)
        items = _model.soil_items(fieldc, soil, umat, vert, gravity=not inp.elastic)
        pts = mesh.points
        tol = 1e-9 * inp.length
        on_plate = np.abs(pts[:, vert]) < tol
        half_sides = {"3d": (inp.width / 2, inp.length / 2), "plane-strain": (inp.width / 2,),
                      "axisymmetric": (inp.radius,)}[inp.geometry]
        for k, h in zip(lateral, half_sides):
            on_plate &= pts[:, k] <= h + tol
        plate_nodes = np.flatnonzero(on_plate)

        def only(k: int) -> tuple:
            return tuple(i != k for i in range(dim))

        boundaries = {"bottom": fem.Boundary(u, mask=np.abs(pts[:, vert] - pts[:, vert].min()) < tol)}
        for k in lateral:  # symmetry plane / axis at 0, roller at the far side
            at0 = np.abs(pts[:, k]) < tol
            far = np.abs(pts[:, k] - pts[:, k].max()) < tol
            boundaries[f"sym_{k}"] = fem.Boundary(u, mask=at0, skip=only(k))
            boundaries[f"side_{k}"] = fem.Boundary(u, mask=far, skip=only(k))
            if inp.rough:
                boundaries[f"plate_{k}"] = fem.Boundary(u, mask=on_plate, skip=only(k))
        boundaries["plate"] = fem.Boundary(u, mask=on_plate, skip=only(vert))
        # whole plate: quarter model × 4, half strip × 2; felupe's axisymmetric forces are already over 2π
        factor = {"3d": 4.0, "plane-strain": 2.0, "axisymmetric": 1.0}[inp.geometry]
        hist, force = _model.push_down(
            fieldc, items, boundaries, "plate", inp.max_sinkage, inp.increments, plate_nodes, vert, factor,
            label=f"rigid plate ({inp.geometry})",
            what_to_try="more increments, a smaller final sinkage, or another mesh level",
            progress=progress)
    return PlateResult(np.asarray(hist.values), force / inp.area, force,
                       **_model.run_stats(mesh, dim, timer, hist))


@dataclass
class StiffnessResult:
    """Elastic plate stiffness from the FE model and from Gazetas (1991)."""

    fe_stiffness: float
    gazetas_stiffness: float
    plate: PlateResult

    @property
    def ratio(self) -> float:
        """FE / Gazetas [-]."""
        return self.fe_stiffness / self.gazetas_stiffness


def plate_stiffness(inp: PlateInput, progress=None) -> StiffnessResult:
    """Elastic vertical stiffness [N/m] of the rigid plate (one small increment) against Gazetas (thesis Eq 3.1).

    The plate input is used with ``elastic=True``, a smooth plate (Gazetas's solutions are for relaxed,
    frictionless contact) and one increment of 1e-4·B.
    """
    from dataclasses import replace

    from ...laws.bearing import gazetas_vertical_stiffness

    run = run_plate(replace(inp, elastic=True, rough=False, increments=1, max_sinkage=1e-4 * inp.width),
                    progress=progress)
    kz = float(gazetas_vertical_stiffness(inp.soil.youngs_modulus, inp.soil.poisson_ratio, inp.width, inp.length))
    return StiffnessResult(run.initial_stiffness, kz, run)
