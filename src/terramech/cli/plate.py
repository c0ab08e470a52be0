"""``terramech plate``: pressure–sinkage curve of a rectangular plate."""

from __future__ import annotations

from pathlib import Path

import click

from ..errors import TerramechError
from ..laws.plate import PLATE_LAWS, plate_curve
from ..soil import get_soil
from ._common import Quantity, emit_table, fail, output_options, save_figure


@click.command()
@click.option("--soil", "soil_name", required=True, help="Soil name from `terramech soils` (e.g. \"Sand 1\").")
@click.option("--width", required=True, type=Quantity("length"), help="Plate width B, e.g. 0.15 or 15cm.")
@click.option("--length", required=True, type=Quantity("length"), help="Plate length L, e.g. 0.3048 or 12in.")
@click.option("--law", type=click.Choice(sorted(PLATE_LAWS)), default="lsa", show_default=True,
              help="Pressure–sinkage law (LSA needs an invariant soil, bekker a Bekker soil).")
@click.option("--points", type=click.IntRange(2, 100000), default=101, show_default=True)
@click.option("--max-sinkage", type=Quantity("length"), default=None,
              help="Largest sinkage (default 0.8·H for LSA, the plate width for the classical laws).")
@output_options
def plate(soil_name: str, width: float, length: float, law: str, points: int, max_sinkage: float | None,
          csv_path: Path | None, plot_path: Path | None, as_json: bool) -> None:
    """Pressure–sinkage curve of a WIDTH × LENGTH plate on a soil (thesis §6.2.2, Figs 6.5 and 6.7)."""
    try:
        soil = get_soil(soil_name)
        curve = plate_curve(soil, width, length, law, points=points, max_sinkage=max_sinkage)
    except TerramechError as exc:
        fail(exc)
    emit_table(curve.columns(), csv_path=csv_path, as_json=as_json,
               meta=None if as_json else {"soil": soil.name, "plate_m": f"{curve.width:g} x {curve.length:g}",
                                          "law": law})
    if plot_path is not None:
        from ..figures._io import new_figure

        fig, ax = new_figure(f"{law.upper()} plate {curve.width:g} × {curve.length:g} m on {soil.name}",
                             "pressure p [kPa]", "sinkage z [m]")
        ax.plot(curve.pressure / 1e3, curve.sinkage)
        ax.invert_yaxis()
        save_figure(fig, plot_path)
