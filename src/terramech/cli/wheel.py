"""``terramech wheel``: drawbar pull, torque, sinkage and lateral force of a wheel against slip (thesis ch. 6)."""

from __future__ import annotations

from pathlib import Path

import click
import numpy as np

from ..errors import TerramechError
from ..soil import BekkerSoil, ReeceSoil, get_soil
from ._common import Quantity, Range, emit_table, fail, output_options, save_figure

_LAW_OF_SOIL = {BekkerSoil: "bekker", ReeceSoil: "reece"}


@click.command()
@click.option("--soil", "soil_name", required=True, help="Soil name from `terramech soils` (e.g. 'Wet Clay 1').")
@click.option("--radius", type=Quantity("length"), help="Wheel radius (e.g. 0.4364 or 43.64cm).")
@click.option("--diameter", type=Quantity("length"), help="Wheel diameter, instead of --radius.")
@click.option("--width", type=Quantity("length"), required=True, help="Wheel width.")
@click.option("--load", type=Quantity("force"), required=True, help="Vertical load (e.g. 4kN).")
@click.option("--slip", type=Range(), default="-0.5:0.8:0.05", show_default=True,
              help="Slip ratio, a value or FROM:TO:STEP.")
@click.option("--slip-angle", type=Range(), default="0", show_default=True,
              help="Slip angle in degrees, a value or FROM:TO:STEP (every slip × every angle).")
@click.option("--tread-height", type=Quantity("length"), default=0.0, help="Tread height (with --void-ratio).")
@click.option("--void-ratio", type=float, default=0.0, help="Void ratio of the tread, 0 … 0.5.")
@click.option("--stiffness", type=Quantity("stiffness"), help="Vertical tyre stiffness Cz (N/m): a pneumatic tyre.")
@click.option("--inflation", type=Quantity("pressure"), help="Inflation pressure (80-250kPa fallback relation).")
@click.option("--passes", type=click.IntRange(min=1), default=1, show_default=True,
              help="Number of equal wheels in one rut (multi-pass, thesis §6.5).")
@click.option("--law", type=click.Choice(["lsa", "bekker", "reece"]),
              help="Pressure-sinkage law [default: lsa for invariant soils, bekker for Bekker terrains].")
@click.option("--plate", type=click.Choice(["segment", "patch", "width"]),
              help="Plate of the pressure law [default: segment for lsa, width for bekker/reece].")
@click.option("--segments", type=click.IntRange(min=2), default=1000, show_default=True)
@click.option("--balance", type=click.Choice(["thesis", "enforce"]), default="thesis", show_default=True,
              help="thesis: dynamic sinkage from Eq 6.6; enforce: solve it so that Fz = W.")
@click.option("--a0", type=float, default=0.4, show_default=True, help="θM = (a0 + a1·i)·θ0.")
@click.option("--a1", type=float, default=0.2, show_default=True)
@click.option("--kr", type=float, default=0.2, show_default=True, help="Exit-angle rebound ratio.")
@output_options
def wheel(soil_name: str, radius: float | None, diameter: float | None, width: float, load: float,
          slip: np.ndarray, slip_angle: np.ndarray, tread_height: float, void_ratio: float,
          stiffness: float | None, inflation: float | None, passes: int, law: str | None, plate: str | None,
          segments: int, balance: str, a0: float, a1: float, kr: float, csv_path: Path | None,
          plot_path: Path | None, as_json: bool) -> None:
    """Drawbar pull, torque, sinkage and lateral force of a rigid, treaded or pneumatic wheel against slip.

    One row per operating point (slip × slip angle, and per pass with --passes).  Example (thesis Fig 6.15):

        terramech wheel --soil "Wet Clay 1" --diameter 0.8728 --width 0.315 --load 4kN --slip -0.5:0.8:0.05
    """
    from ..wheel import PneumaticTyre, RigidWheel, TreadedWheel, solve
    from ..wheel.multipass import multipass

    try:
        if (radius is None) == (diameter is None):
            raise click.UsageError("give exactly one of --radius and --diameter")
        r = radius if radius is not None else 0.5 * diameter
        soil = get_soil(soil_name)
        law = law or _LAW_OF_SOIL.get(type(soil), "lsa")
        if stiffness is not None or inflation is not None:
            wheel_obj = PneumaticTyre(r, width, vertical_stiffness=stiffness, inflation_pressure=inflation,
                                      tread_height=tread_height, void_ratio=void_ratio)
        elif tread_height > 0 or void_ratio > 0:
            wheel_obj = TreadedWheel(r, width, tread_height, void_ratio)
        else:
            wheel_obj = RigidWheel(r, width)
        i, alpha = np.meshgrid(slip, np.radians(slip_angle), indexing="ij")
        options = dict(pressure_law=law, plate=plate, segments=segments, vertical_balance=balance, a0=a0, a1=a1,
                       kr=kr)
        if passes > 1:
            results = multipass(wheel_obj, soil, load, i.ravel(), alpha.ravel(), passes=passes, **options)
        else:
            results = [solve(wheel_obj, soil, load, i.ravel(), alpha.ravel(), **options)]
    except TerramechError as exc:
        fail(exc)
        return
    columns: dict[str, np.ndarray] = {}
    for k, res in enumerate(results, start=1):
        cols = res.columns()
        if passes > 1:
            cols = {"pass": np.full(res.size, k), **cols}
        for name, values in cols.items():
            columns[name] = np.concatenate([columns[name], values]) if name in columns else values
    first = results[0]
    meta = {"soil": soil_name, "wheel": repr(wheel_obj), "load_N": load, "pressure_law": first.options.pressure_law,
            "plate": first.options.plate, "segments": segments, "vertical_balance": balance,
            "static_sinkage_m": float(np.ravel(first.static_sinkage)[0])}
    emit_table(columns, csv_path=csv_path, as_json=as_json, meta=meta)
    if plot_path is not None:
        save_figure(_plot(results, slip, slip_angle, passes), plot_path)


def _plot(results: list, slip: np.ndarray, slip_angle_deg: np.ndarray, passes: int):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lateral = slip.size == 1 and slip_angle_deg.size > 1
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for k, res in enumerate(results, start=1):
        tag = f"pass {k}" if passes > 1 else ""
        shape = (slip.size, slip_angle_deg.size)
        if lateral:
            x = slip_angle_deg
            axes[0].plot(x, res.lateral_force.reshape(shape)[0], label=tag or "lateral force")
            axes[1].plot(x, res.drawbar_pull.reshape(shape)[0], label=tag or "drawbar pull")
        else:
            for j, angle in enumerate(slip_angle_deg):
                label = " ".join(filter(None, [tag, f"α = {angle:g}°" if slip_angle_deg.size > 1 else ""]))
                axes[0].plot(slip, res.drawbar_pull.reshape(shape)[:, j], label=label or None)
                axes[1].plot(slip, res.dynamic_sinkage.reshape(shape)[:, j], label=label or None)
    if lateral:
        axes[0].set(xlabel="slip angle [deg]", ylabel="lateral force [N]")
        axes[1].set(xlabel="slip angle [deg]", ylabel="drawbar pull [N]")
    else:
        axes[0].set(xlabel="slip ratio [-]", ylabel="drawbar pull [N]")
        axes[1].set(xlabel="slip ratio [-]", ylabel="dynamic sinkage [m]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend()
    fig.suptitle(f"{results[0].options.pressure_law} / {results[0].options.plate}, W = {results[0].load:g} N")
    fig.tight_layout()
    return fig

