"""Vertical stiffness tables of real tyres for :class:`~terramech.wheel.geometry.PneumaticTyre` (thesis §6.4,
Eq 6.20; design note semi-analytical §7: "a tyre-specific relation Cz(pressure, load) from the FE footprint").

A table is a CSV data file (``wheel/data/<tyre>_cz.csv``) with the columns ``tyre, pressure_Pa, load_N,
deflection_m, cz_N_per_m, source``: the deflection of the tyre on a rigid plane against the vertical load for a few
inflation pressures, with where each row came from.  The P235/75R17 table is written by the FE footprint
(``terramech fe tyre footprint --data-out``, :func:`terramech.fe.tyre.footprint.write_stiffness_table`); this
module only reads data files, so the wheel model needs no FE code or solver.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import ParameterError

#: tyres with a table shipped in the package: name → data file (relative to this package)
TABLES = {"P235/75R17": "data/p235_75r17_cz.csv"}
#: columns of a table file, in order
COLUMNS = ("tyre", "pressure_Pa", "load_N", "deflection_m", "cz_N_per_m", "source")


@dataclass(frozen=True)
class StiffnessTable:
    """Deflection [m] against load [N] for several inflation pressures [Pa] of one tyre."""

    pressure: np.ndarray  #: (n_p,) [Pa], ascending
    load: np.ndarray  #: (n_w,) common load grid [N], ascending
    deflection: np.ndarray  #: (n_p, n_w) [m]
    tyre: str = ""
    source: str = field(default="")  #: provenance of the rows (and the file's comment lines)


def read_stiffness_table(table: str | Path = "P235/75R17") -> StiffnessTable:
    """Read a Cz table: a tyre name of :data:`TABLES` (a package data file) or the path of a CSV file."""
    if str(table) in TABLES:
        text = resources.files(__package__).joinpath(TABLES[str(table)]).read_text()
    elif Path(table).is_file():
        text = Path(table).read_text()
    else:
        raise ParameterError("table", str(table), f"a tyre of {sorted(TABLES)} or an existing CSV file")
    lines = [ln for ln in text.splitlines() if ln.strip()]
    rows = list(csv.DictReader(ln for ln in lines if not ln.startswith("#")))
    if not rows or any(col not in rows[0] for col in COLUMNS[1:4]):
        raise ParameterError("table", str(table), f"a CSV file with the columns {', '.join(COLUMNS)}")
    p = np.array([float(r["pressure_Pa"]) for r in rows])
    w = np.array([float(r["load_N"]) for r in rows])
    d = np.array([float(r["deflection_m"]) for r in rows])
    pressures, loads = np.unique(p), np.unique(w)
    grid = np.full((len(pressures), len(loads)), np.nan)
    grid[np.searchsorted(pressures, p), np.searchsorted(loads, w)] = d
    if np.isnan(grid).any():
        raise ParameterError("stiffness table", str(table), "every pressure given at every load of the grid")
    if not np.all(grid > 0):
        raise ParameterError("deflection_m", str(table), "> 0 at every row")
    sources = sorted({r.get("source", "") for r in rows} - {""})
    comments = [ln.lstrip("# ") for ln in lines if ln.startswith("#")]
    return StiffnessTable(pressure=pressures, load=loads, deflection=grid, tyre=rows[0].get("tyre", ""),
                          source="; ".join(sources + comments))


def vertical_stiffness(inflation_pressure_Pa, load_N, table: StiffnessTable | str | Path = "P235/75R17"):
    """Secant vertical stiffness Cz = W/δ [N/m] at an inflation pressure [Pa] and load [N] (thesis Eq 6.20).

    Bilinear interpolation of the deflection in (pressure, load) over the table, then Cz = W/δ; vectorised over
    both arguments.  Outside the table's pressure or load range a ParameterError names the range covered (no
    extrapolation).
    """
    table = table if isinstance(table, StiffnessTable) else read_stiffness_table(table)
    p = np.asarray(inflation_pressure_Pa, dtype=float)
    w = np.asarray(load_N, dtype=float)
    if np.any(p < table.pressure[0]) or np.any(p > table.pressure[-1]):
        raise ParameterError("inflation_pressure_Pa", p, f"within {table.pressure[0]:g}..{table.pressure[-1]:g} Pa "
                             f"(the {table.tyre or 'tyre'} stiffness table)")
    if np.any(w < table.load[0]) or np.any(w > table.load[-1]):
        raise ParameterError("load_N", w, f"within {table.load[0]:g}..{table.load[-1]:g} N "
                             f"(the {table.tyre or 'tyre'} stiffness table)")
    pb, wb = np.broadcast_arrays(p, w)
    iw = np.clip(np.searchsorted(table.load, wb, side="right") - 1, 0, len(table.load) - 2)
    tw = (wb - table.load[iw]) / (table.load[iw + 1] - table.load[iw])
    n_p = len(table.pressure)
    ip = np.clip(np.searchsorted(table.pressure, pb, side="right") - 1, 0, max(n_p - 2, 0))
    tp = (pb - table.pressure[ip]) / (table.pressure[ip + 1] - table.pressure[ip]) if n_p > 1 else np.zeros(pb.shape)
    d_at = lambda i: (1 - tw) * table.deflection[i, iw] + tw * table.deflection[i, iw + 1]  # noqa: E731
    d = (1 - tp) * d_at(ip) + tp * d_at(np.minimum(ip + 1, n_p - 1))
    return wb / d
