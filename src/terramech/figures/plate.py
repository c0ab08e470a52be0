"""Plate pressure–sinkage figures of thesis §6.2.2: Fig 6.5 (soils) and Fig 6.7 (plate sizes)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..laws.plate import plate_curve
from ..soil import get_invariant_soil, list_soils
from ._io import new_figure, save

#: the plate of the thesis's virtual bevameter (§6.2.2) [m]
THESIS_PLATE = (0.15, 0.3048)


def fig_6_5(out_dir: Path, width: float = THESIS_PLATE[0], length: float = THESIS_PLATE[1], points: int = 101):
    """Thesis Fig 6.5: LSA pressure–sinkage curves of the thesis plate on every Table 6.1 soil, up to 0.8·H."""
    fig, ax = new_figure(f"Fig 6.5: LSA plate {width:g} × {length:g} m on the Table 6.1 soils",
                         "pressure p [kPa]", "sinkage z [m]")
    columns: dict[str, np.ndarray] = {}
    for record in list_soils("invariant"):
        curve = plate_curve(record.soil, width, length, "lsa", points=points)
        ax.plot(curve.pressure / 1e3, curve.sinkage, label=record.name)
        key = record.name.lower().replace(" ", "_")
        columns[f"{key}_sinkage_m"] = curve.sinkage
        columns[f"{key}_pressure_Pa"] = curve.pressure
    ax.invert_yaxis()
    ax.legend(fontsize=7, ncol=2)
    return save(fig, columns, out_dir, "fig_6_5_plate_soils")


def fig_6_7(out_dir: Path, soil_name: str = "Sand 1", width: float = 0.15,
            lengths: tuple[float, ...] = (0.15, 0.3048, 0.6, 1.2), points: int = 101):
    """Thesis Fig 6.7: LSA curves of plates of one width and growing length on a frictional sand."""
    soil = get_invariant_soil(soil_name)
    fig, ax = new_figure(f"Fig 6.7: LSA plates of width {width:g} m on {soil.name}", "pressure p [kPa]",
                         "sinkage z [m]")
    columns: dict[str, np.ndarray] = {}
    for length in lengths:
        curve = plate_curve(soil, width, length, "lsa", points=points)
        ax.plot(curve.pressure / 1e3, curve.sinkage, label=f"{width:g} × {length:g} m")
        columns[f"L{length:g}_sinkage_m"] = curve.sinkage
        columns[f"L{length:g}_pressure_Pa"] = curve.pressure
    ax.invert_yaxis()
    ax.legend(fontsize=8)
    return save(fig, columns, out_dir, "fig_6_7_plate_sizes")
