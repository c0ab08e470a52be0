"""Background grid and particle layout of the 3D material point method (half model).

The soil is the box ``0 <= x <= length`` (travel direction), ``0 <= y <= depth`` (vertical, surface at
``y = depth``) and ``0 <= z <= half_width`` (lateral; ``z = 0`` is the symmetry plane through the wheel's
mid-plane, the thesis's half model).  The grid covers it with ``clearance`` [m] of air above, plus two ghost
layers of nodes on every side (:data:`terramech.fe.roll.grid.GHOST`, for the quadratic B-splines).  The grid is
rectilinear: spacing ``cell`` along x and y and ``cell_z`` along z (a finer lateral spacing resolves a narrow
wheel at little cost).

Boundary conditions (design note soil case 6, thesis §3.4): base ``y <= 0`` fixed in all directions; the end
walls ``x <= 0`` and ``x >= length`` fixed in x (``side="roller"``) or in all directions (``side="fixed"``);
the symmetry plane ``z <= 0`` and the far side wall ``z >= half_width`` fixed in z (rollers; ``side="fixed"``
fixes the far side wall in all directions, never the symmetry plane).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import ParameterError, check_range
from .grid import GHOST


@dataclass(frozen=True)
class Grid3D:
    """A rectilinear 3D background grid [m] (half model, symmetry plane z = 0).

    Parameters
    ----------
    length, depth, half_width : float
        Soil block length (x), depth (y) and half width (z) [m].
    cell : float
        Grid spacing along x and y [m].
    clearance : float
        Height of the empty grid above the soil surface [m].
    side : str
        ``"roller"`` or ``"fixed"`` side walls (see the module docstring).
    cell_z : float, optional
        Grid spacing along z [m] (default ``cell``).
    """

    length: float
    depth: float
    half_width: float
    cell: float
    clearance: float
    side: str = "roller"
    cell_z: float | None = None

    def __post_init__(self) -> None:
        ctx = "Grid3D"
        for name in ("length", "depth", "half_width", "cell"):
            check_range(name, getattr(self, name), 0.0, None, low_inclusive=False, unit="m", context=ctx)
        check_range("clearance", self.clearance, 0.0, None, unit="m", context=ctx)
        if self.cell_z is not None:
            check_range("cell_z", self.cell_z, 0.0, None, low_inclusive=False, unit="m", context=ctx)
        for name, h in (("length", self.cell), ("depth", self.cell), ("half_width", self.hz)):
            ratio = getattr(self, name) / h
            if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 2:
                raise ParameterError(name, getattr(self, name), f"a multiple (>= 2) of the cell size {h:g} m", ctx)
        if self.side not in ("roller", "fixed"):
            raise ParameterError("side", self.side, "'roller' or 'fixed'", ctx)

    @property
    def hz(self) -> float:
        """Spacing along z [m]."""
        return self.cell if self.cell_z is None else self.cell_z

    @property
    def spacing(self) -> np.ndarray:
        """(hx, hy, hz) [m]."""
        return np.array([self.cell, self.cell, self.hz])

    @property
    def cells(self) -> tuple[int, int, int]:
        """Soil cells along x, y and z."""
        return (int(round(self.length / self.cell)), int(round(self.depth / self.cell)),
                int(round(self.half_width / self.hz)))

    @property
    def origin(self) -> np.ndarray:
        """Coordinates [m] of node (0, 0, 0) (a ghost node outside the soil's corner)."""
        return -GHOST * self.spacing

    @property
    def shape(self) -> tuple[int, int, int]:
        """Nodes along x, y and z, ghosts included."""
        cx, cy, cz = self.cells
        air = int(np.ceil(self.clearance / self.cell))
        return cx + 1 + 2 * GHOST, cy + air + 1 + 2 * GHOST, cz + 1 + 2 * GHOST

    @property
    def n_nodes(self) -> int:
        """Number of grid nodes."""
        nx, ny, nz = self.shape
        return nx * ny * nz

    @property
    def top(self) -> float:
        """Highest y [m] a particle may reach (the last cell below the upper ghost layers)."""
        return self.origin[1] + (self.shape[1] - 1 - GHOST) * self.cell

    def node_coordinates(self) -> np.ndarray:
        """Node coordinates [m], shape (n_nodes, 3), flat index ``(i·nny + j)·nnz + k``."""
        nnx, nny, nnz = self.shape
        i, j, k = np.meshgrid(np.arange(nnx), np.arange(nny), np.arange(nnz), indexing="ij")
        h = self.spacing
        o = self.origin
        return np.column_stack([o[0] + i.ravel() * h[0], o[1] + j.ravel() * h[1], o[2] + k.ravel() * h[2]])

    def fixity(self) -> np.ndarray:
        """Boolean (n_nodes, 3): True where a velocity component is held at zero."""
        xyz = self.node_coordinates()
        tol = 1e-9 * self.cell
        fix = np.zeros(xyz.shape, dtype=np.bool_)
        fix[xyz[:, 1] <= tol, :] = True
        ends = (xyz[:, 0] <= tol) | (xyz[:, 0] >= self.length - tol)
        fix[ends, 0] = True
        fix[xyz[:, 2] <= tol, 2] = True
        far = xyz[:, 2] >= self.half_width - tol
        fix[far, 2] = True
        if self.side == "fixed":
            fix[ends, :] = True
            fix[far, :] = True
        return fix

    def particles(self, per_cell: int = 2) -> tuple[np.ndarray, np.ndarray]:
        """Particle positions [m] (``per_cell``³ per soil cell, regularly spaced) and volumes [m³]."""
        check_range("per_cell", per_cell, 1, 4, high_inclusive=True, context="Grid3D.particles")
        k = (np.arange(per_cell) + 0.5) / per_cell
        axes = [((np.arange(n)[:, None] + k[None, :]).ravel()) * h for n, h in zip(self.cells, self.spacing)]
        xx, yy, zz = np.meshgrid(*axes, indexing="ij")
        pos = np.column_stack([xx.ravel(), yy.ravel(), zz.ravel()])
        vol = np.full(pos.shape[0], float(np.prod(self.spacing)) / per_cell ** 3)
        return pos, vol
