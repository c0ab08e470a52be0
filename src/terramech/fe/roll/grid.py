"""Background grid and particle layout of the plane-strain material point method.

The soil is the rectangle ``0 <= x <= length``, ``0 <= y <= depth`` [m]; the grid covers it and ``clearance`` [m]
of air above (room for the wheel and the heap), plus two ghost layers of nodes on every side so that the
quadratic B-splines of a particle near a boundary find all their nine nodes.  Boundary conditions (thesis §3.4:
"base and outer sidewalls fully constrained"; design note: rough rigid base, roller sides): the base ``y = 0``
and the nodes below it are fixed in both directions; the side nodes ``x <= 0`` and ``x >= length`` are fixed in x
(``side="roller"``) or in both directions (``side="fixed"``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import ParameterError, check_range

GHOST = 2


@dataclass(frozen=True)
class Grid:
    """A regular background grid [m].

    Parameters
    ----------
    length, depth : float
        Soil block length and depth [m].
    cell : float
        Grid spacing h [m].
    clearance : float
        Height of the empty grid above the soil surface [m].
    side : str
        ``"roller"`` (x fixed) or ``"fixed"`` (x and y fixed) at the two side walls.
    """

    length: float
    depth: float
    cell: float
    clearance: float
    side: str = "roller"

    def __post_init__(self) -> None:
        for name in ("length", "depth", "cell"):
            check_range(name, getattr(self, name), 0.0, None, low_inclusive=False, unit="m", context="Grid")
        check_range("clearance", self.clearance, 0.0, None, unit="m", context="Grid")
        for name in ("length", "depth"):
            ratio = getattr(self, name) / self.cell
            if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 2:
                raise ParameterError(name, getattr(self, name), f"a multiple (>= 2) of the cell size {self.cell:g} m",
                                     "Grid")
        if self.side not in ("roller", "fixed"):
            raise ParameterError("side", self.side, "'roller' or 'fixed'", "Grid")

    @property
    def cells_x(self) -> int:
        """Number of soil cells along x."""
        return int(round(self.length / self.cell))

    @property
    def cells_y(self) -> int:
        """Number of soil cells along y."""
        return int(round(self.depth / self.cell))

    @property
    def origin(self) -> np.ndarray:
        """Coordinates [m] of node (0, 0) (a ghost node below and left of the soil)."""
        return np.array([-GHOST * self.cell, -GHOST * self.cell])

    @property
    def shape(self) -> tuple[int, int]:
        """Nodes along x and y, ghosts included."""
        air = int(np.ceil(self.clearance / self.cell))
        return self.cells_x + 1 + 2 * GHOST, self.cells_y + air + 1 + 2 * GHOST

    @property
    def top(self) -> float:
        """Highest y [m] a particle may reach (the last cell below the upper ghost layers)."""
        return self.origin[1] + (self.shape[1] - 1 - GHOST) * self.cell

    def node_coordinates(self) -> np.ndarray:
        """Node coordinates [m], shape (n_nodes, 2), flat index ``i·nny + j``."""
        nnx, nny = self.shape
        i, j = np.meshgrid(np.arange(nnx), np.arange(nny), indexing="ij")
        return np.column_stack([self.origin[0] + i.ravel() * self.cell, self.origin[1] + j.ravel() * self.cell])

    def fixity(self) -> np.ndarray:
        """Boolean (n_nodes, 2): True where a velocity component is held at zero."""
        xy = self.node_coordinates()
        tol = 1e-9 * self.cell
        fix = np.zeros(xy.shape, dtype=np.bool_)
        base = xy[:, 1] <= tol
        fix[base, :] = True
        sides = (xy[:, 0] <= tol) | (xy[:, 0] >= self.length - tol)
        fix[sides, 0] = True
        if self.side == "fixed":
            fix[sides, 1] = True
        return fix

    def particles(self, per_cell: int = 2) -> tuple[np.ndarray, np.ndarray]:
        """Particle positions [m] (``per_cell``² per soil cell, regularly spaced) and volumes [m³ per m]."""
        check_range("per_cell", per_cell, 1, 5, high_inclusive=True, context="Grid.particles")
        k = (np.arange(per_cell) + 0.5) / per_cell
        cx = np.arange(self.cells_x)
        cy = np.arange(self.cells_y)
        px = ((cx[:, None] + k[None, :]).ravel()) * self.cell
        py = ((cy[:, None] + k[None, :]).ravel()) * self.cell
        xx, yy = np.meshgrid(px, py, indexing="ij")
        pos = np.column_stack([xx.ravel(), yy.ravel()])
        vol = np.full(pos.shape[0], (self.cell / per_cell) ** 2)
        return pos, vol
