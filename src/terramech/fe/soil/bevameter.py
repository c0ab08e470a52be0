"""Virtual bevameter (thesis §6.2.2; design note, soil case 4): FE pressure–sinkage curves for identification.

A rigid rough plate (thesis: 0.15 m × 0.3048 m) is pressed into a Mohr-Coulomb soil (c, φ of thesis Table 6.1,
E and ν from the soil database, gravity) with :func:`terramech.fe.soil.plate.run_plate`.  The curve is written
in the **bevameter CSV format** that the identification tool (``terramech fit lsa``) reads:

=================  ================================================================
column             meaning
=================  ================================================================
``sinkage_m``      plate sinkage z [m] (> 0, increasing; no z = 0 row)
``pressure_Pa``    mean contact pressure p = force / (B·L) [Pa]
``plate_width_m``  plate width B [m] (the shorter side; the same on every row of one plate)
``plate_length_m`` plate length L [m] (>= B; ``inf`` for a plane-strain strip; the axisymmetric model keeps
                   B and L of the plate whose area its circle has)
=================  ================================================================

Several plates may be concatenated in one file (rows of each plate carry its size).  Lines starting with ``#``
are comments (the writer puts the soil and the model there).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...errors import ParameterError
from .material import SoilModel
from .plate import PlateInput, PlateResult, run_plate

COLUMNS = ("sinkage_m", "pressure_Pa", "plate_width_m", "plate_length_m")

#: The thesis's bevameter plate (thesis §6.2.2) [m].
THESIS_PLATE = (0.15, 0.3048)


@dataclass(frozen=True)
class BevameterInput:
    """Input of :func:`run_bevameter`.

    Parameters
    ----------
    soil : SoilModel
        The soil (use :meth:`SoilModel.from_soil` with ``terramech.soil.get_invariant_soil(name)``).
    width, length : float
        Plate sides B <= L [m] (default the thesis plate).
    max_sinkage : float
        Final sinkage [m].
    increments, refinement : int
        As :class:`PlateInput`.
    geometry : str
        ``"3d"`` (quarter model of the true rectangle) or ``"plane-strain"`` (strip of width B).  (The
        axisymmetric model is for weightless soil only, see ``_model.gravity_item``.)  Only the rectangle can be
        fitted by ``terramech fit lsa``: LSA has no strip limit (``identify.readers.STRIP_REFUSED``).
    domain : float
        Soil block depth and half size in units of L [-] (:class:`PlateInput`).  The block stands on a rigid
        base, which plays the part of LSA's hardpan: its depth ``domain·L`` is the H a fit should find.
    growth : float
        Element growth ratio of the far field (:class:`PlateInput`).
    strain : str
        ``"small"`` (default) or ``"finite"`` (:class:`PlateInput`).
    """

    soil: SoilModel
    width: float = THESIS_PLATE[0]
    length: float = THESIS_PLATE[1]
    max_sinkage: float = 0.05
    increments: int = 20
    refinement: int = 0
    geometry: str = "3d"
    domain: float = 4.0
    growth: float = 1.3
    strain: str = "small"

    @property
    def block_depth(self) -> float:
        """Depth of the soil block [m] (the rigid base: LSA's hardpan depth H)."""
        return self.domain * self.length

    def plate_input(self) -> PlateInput:
        return PlateInput(self.soil, width=self.width, length=self.length, max_sinkage=self.max_sinkage,
                          increments=self.increments, geometry=self.geometry, refinement=self.refinement,
                          domain=self.domain, growth=self.growth, strain=self.strain)


@dataclass
class BevameterResult:
    """Pressure–sinkage curve of the virtual bevameter and the plate it used."""

    sinkage: np.ndarray
    pressure: np.ndarray
    width: float
    length: float
    plate: PlateResult

    def columns(self) -> dict[str, np.ndarray]:
        """The curve in the bevameter CSV columns (:data:`COLUMNS`)."""
        n = len(self.sinkage)
        return {"sinkage_m": self.sinkage, "pressure_Pa": self.pressure,
                "plate_width_m": np.full(n, self.width), "plate_length_m": np.full(n, self.length)}


def run_bevameter(inp: BevameterInput, progress=None) -> BevameterResult:
    """Run the virtual bevameter: plate pressure–sinkage curve in the soil of ``inp``."""
    plate_inp = inp.plate_input()
    res = run_plate(plate_inp, progress=progress)
    length = inp.length if inp.geometry == "3d" else math.inf
    return BevameterResult(res.sinkage, res.pressure, inp.width, length, res)


def write_bevameter_csv(path: str | Path, results: list[BevameterResult] | BevameterResult,
                        comment: str = "") -> None:
    """Write one or several curves to ``path`` in the bevameter CSV format (module docstring)."""
    if isinstance(results, BevameterResult):
        results = [results]
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        for line in comment.splitlines():
            fh.write(f"# {line}\n")
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(COLUMNS)
        for r in results:
            cols = r.columns()
            for row in zip(*(cols[c] for c in COLUMNS)):
                writer.writerow([f"{v:.10g}" for v in row])


def read_bevameter_csv(path: str | Path) -> dict[str, np.ndarray]:
    """Read a bevameter CSV (module docstring) into arrays keyed by :data:`COLUMNS`.

    Raises
    ------
    ParameterError
        If a column is missing or a value is not a number.
    """
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(line for line in fh if not line.lstrip().startswith("#"))]
    header, body = rows[0], rows[1:]
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise ParameterError("columns", header, f"a header with {', '.join(COLUMNS)} (missing {missing})",
                             str(path))
    idx = [header.index(c) for c in COLUMNS]
    try:
        data = np.array([[float(r[i]) for i in idx] for r in body if r])
    except ValueError as exc:
        raise ParameterError("value", str(exc), "numbers in every column", str(path)) from None
    return {c: data[:, k] for k, c in enumerate(COLUMNS)}
