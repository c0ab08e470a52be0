"""``terramech fit lsa|bekker|reece|shear FILE...`` and ``terramech fit bridge SOIL``: soil parameter identification.

Thin commands over :mod:`terramech.identify`: read the CSV files (units in the header), fit, print the parameter
table (values and standard errors in kPa, degrees, mm ...; ``--json`` for the full result with the correlation
matrix) and draw data against the fitted curves (``--plot F``).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Callable, Sequence

import click
import numpy as np

from ..errors import TerramechError
from ._common import Quantity, emit_table, fail, output_options, save_figure

#: parameter name -> (display unit, factor from SI to that unit)
_DISPLAY: dict[str, tuple[str, float]] = {
    "cohesion": ("kPa", 1e-3), "friction_angle": ("deg", 180.0 / math.pi), "hardpan_depth": ("m", 1.0),
    "youngs_modulus": ("MPa", 1e-6), "unit_weight": ("kN/m3", 1e-3), "poisson_ratio": ("-", 1.0),
    "a0": ("-", 1.0), "n": ("-", 1.0), "kc": ("kN/m^(n+1)", 1e-3), "kphi": ("kN/m^(n+2)", 1e-3),
    "kc_prime": ("-", 1.0), "kphi_prime": ("-", 1.0), "shear_modulus": ("mm", 1e3), "kw": ("mm", 1e3),
    "kr": ("-", 1.0),
}


#: parameter name -> (kind, default unit) for --bound values
_KINDS: dict[str, tuple[str, str | None]] = {
    "cohesion": ("pressure", None), "friction_angle": ("angle", "deg"), "hardpan_depth": ("length", None),
    "youngs_modulus": ("pressure", None), "shear_modulus": ("length", None), "kw": ("length", None),
}


def _parse_bounds(texts: Sequence[str]) -> dict[str, tuple[float, float]] | None:
    """``["hardpan_depth=0.3:2", "friction_angle=20:40"]`` → SI bounds (angles in degrees unless a unit is given;
    pressures and lengths may carry units, other parameters are plain SI numbers)."""
    from ..errors import ParameterError
    from ..units import parse_quantity

    bounds = {}
    for text in texts:
        name, _, rng = text.partition("=")
        lo, _, hi = rng.partition(":")
        if not name or not lo or not hi:
            raise ParameterError("--bound", text, "NAME=LOWER:UPPER, e.g. hardpan_depth=0.3:2 or cohesion=0:20kPa")
        kind, unit = _KINDS.get(name.strip(), ("ratio", None))
        bounds[name.strip()] = (parse_quantity(lo, kind, unit), parse_quantity(hi, kind, unit))
    return bounds or None


def _display(name: str, value: float) -> tuple[float, str]:
    unit, factor = _DISPLAY.get(name, ("SI", 1.0))
    return value * factor, unit


def _report(result, *, csv_path: Path | None, as_json: bool, extra: dict[str, Any] | None = None) -> None:
    cols: dict[str, list] = {"parameter": [], "value": [], "std_error": [], "unit": [], "identified": []}
    for name, v, e in zip(result.names, result.values, result.standard_errors):
        dv, unit = _display(name, v)
        de, _ = _display(name, e)
        cols["parameter"].append(name)
        cols["value"].append(dv)
        cols["std_error"].append(de)
        cols["unit"].append(unit)
        cols["identified"].append("no" if name in result.unidentifiable else "yes")
    if as_json:
        emit_table(cols, csv_path=csv_path, as_json=True, meta={"fit": result.to_dict(), **(extra or {})})
        return
    meta = {"model": result.model}
    for k, v in result.fixed.items():
        dv, unit = _display(k, v)
        meta[f"fixed {k}"] = f"{dv:.6g} {unit}"
    meta["points"] = result.n_points
    meta["residual norm (scaled)"] = f"{result.residual_norm:.4g}"
    meta["rms relative error"] = f"{result.rms_relative_error:.3%}"
    meta["identifiable"] = "yes" if result.identifiable else "NO: " + ", ".join(result.unidentifiable)
    emit_table(cols, csv_path=csv_path, meta=meta)
    names = list(result.names)
    click.echo("correlation:")
    click.echo(" " * 16 + "".join(f"{n[:10]:>11s}" for n in names))
    for n, row in zip(names, result.correlation):
        click.echo(f"{n[:15]:>15s} " + "".join(f"{x:11.3f}" if math.isfinite(x) else f"{'-':>11s}" for x in row))
    for m in result.messages:
        click.echo(f"note: {m}")


def _plot(path: Path, curves: Sequence, predict: Callable, x_attr: str, y_attr: str, x_label: str, y_label: str,
          title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for i, c in enumerate(curves):
        x, y = getattr(c, x_attr), getattr(c, y_attr)
        color = f"C{i % 10}"
        ax.plot(x * 1e3, y / 1e3, "o", ms=4, color=color, label=c.label)
        xx = x.max() * np.linspace(0.0, 1.0, 301)[1:] ** 2  # dense near zero, where LSA is elastic
        ax.plot(xx * 1e3, predict(c, xx) / 1e3, "-", color=color, label="fitted law" if i == 0 else None)
    ax.set_xlabel(x_label)
    ax.set_ylabel(y_label)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    save_figure(fig, path)
    plt.close(fig)


def _plate_curves(files: Sequence[Path], width: float | None, length: float | None):
    from ..identify import read_plate_curves

    curves = []
    for f in files:
        curves.extend(read_plate_curves(f, width=width, length=length))
    return curves


def _bound_option(func: Callable) -> Callable:
    return click.option("--bound", "bound_texts", multiple=True, metavar="NAME=LO:HI",
                        help="Search range of a fitted parameter, e.g. hardpan_depth=0.3:2, friction_angle=20:40 "
                             "(degrees), cohesion=0:20kPa; repeatable.")(func)


def _plate_command(func: Callable) -> Callable:
    func = output_options(func)
    func = _bound_option(func)
    func = click.option("--weighting", type=click.Choice(["relative", "absolute"]), default="relative",
                        show_default=True, help="Residuals relative to each reading, or to the largest.")(func)
    func = click.option("--length", type=Quantity("length"), default=None,
                        help="Plate length for files without a plate_length column (e.g. 30.48cm).")(func)
    func = click.option("--width", type=Quantity("length"), default=None,
                        help="Plate width for files without a plate_width column (e.g. 15cm).")(func)
    func = click.argument("files", nargs=-1, required=True,
                          type=click.Path(exists=True, dir_okay=False, path_type=Path))(func)
    return func


def _finish_plate(result, curves, csv_path, plot_path, as_json) -> None:
    from ..identify import predict_pressure

    _report(result, csv_path=csv_path, as_json=as_json)
    if plot_path is not None:
        _plot(plot_path, curves, lambda c, z: predict_pressure(result, z, c.width, c.length, c.shape), "sinkage",
              "pressure", "sinkage [mm]", "pressure [kPa]", f"{result.model} fit")


@click.group()
def fit() -> None:
    """Fit soil parameters to plate-load (bevameter) and shear test curves (CSV with units in the header).

    Plate files: sinkage_<unit>,pressure_<unit>[,plate_width_<unit>,plate_length_<unit>], e.g.
    sinkage_mm,pressure_kPa,plate_width_m,plate_length_m.  Shear files:
    displacement_<unit>,shear_stress_<unit>,normal_pressure_<unit>.  See docs/identification.md.
    """


@fit.command("lsa")
@_plate_command
@click.option("--density", type=Quantity("density"), required=True, help="Bulk density (e.g. 1442 or 1.442g/cm3).")
@click.option("--youngs-modulus", "youngs_modulus", type=Quantity("pressure"), required=True,
              help="Young's modulus E (fixed; the start value with --fit-youngs-modulus), e.g. 20MPa.")
@click.option("--poisson", type=float, default=0.3, show_default=True, help="Poisson's ratio.")
@click.option("--fit-youngs-modulus", is_flag=True, help="Fit E as well as c, phi, H.")
@click.option("--a0", type=float, default=1.0, show_default=True, help="Lyasko's A0 of the LSA law.")
def fit_lsa_cmd(files, width, length, weighting, bound_texts, csv_path, plot_path, as_json, density,
                youngs_modulus, poisson, fit_youngs_modulus, a0) -> None:
    """LSA law (thesis Eq 2.25): cohesion, friction angle, hardpan depth [, E] from one or more plate curves."""
    from ..identify import fit_lsa

    try:
        curves = _plate_curves(files, width, length)
        result = fit_lsa(curves, density=density, youngs_modulus=youngs_modulus, poisson_ratio=poisson,
                         fit_youngs_modulus=fit_youngs_modulus, a0=a0, weighting=weighting,
                         bounds=_parse_bounds(bound_texts))
    except TerramechError as exc:
        fail(exc)
    _finish_plate(result, curves, csv_path, plot_path, as_json)


@fit.command("bekker")
@_plate_command
def fit_bekker_cmd(files, width, length, weighting, bound_texts, csv_path, plot_path, as_json) -> None:
    """Bekker law (thesis Eq 2.6): n, kc, kphi from curves of two or more plate widths."""
    from ..identify import fit_bekker

    try:
        curves = _plate_curves(files, width, length)
        result = fit_bekker(curves, weighting=weighting, bounds=_parse_bounds(bound_texts))
    except TerramechError as exc:
        fail(exc)
    _finish_plate(result, curves, csv_path, plot_path, as_json)


@fit.command("reece")
@_plate_command
@click.option("--cohesion", type=Quantity("pressure"), required=True, help="Soil cohesion (e.g. 13kPa).")
@click.option("--density", type=Quantity("density"), required=True, help="Bulk density (e.g. 2100).")
def fit_reece_cmd(files, width, length, weighting, bound_texts, csv_path, plot_path, as_json, cohesion,
                  density) -> None:
    """Reece law (thesis Eq 2.14/2.15): n, k'c, k'phi from curves of two or more plate widths."""
    from ..identify import fit_reece

    try:
        curves = _plate_curves(files, width, length)
        result = fit_reece(curves, cohesion=cohesion, density=density, weighting=weighting,
                           bounds=_parse_bounds(bound_texts))
    except TerramechError as exc:
        fail(exc)
    _finish_plate(result, curves, csv_path, plot_path, as_json)


@fit.command("shear")
@click.argument("files", nargs=-1, required=True, type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option("--model", type=click.Choice(["janosi-hanamoto", "wong-hump", "wong-oida"]),
              default="janosi-hanamoto", show_default=True, help="Shear law (thesis Eq 2.18, 2.20, 2.21).")
@click.option("--cohesion", type=Quantity("pressure"), default=None, help="Hold c fixed (else fitted).")
@click.option("--friction-angle", "friction_angle", type=Quantity("angle", "deg"), default=None,
              help="Hold phi fixed (else fitted), degrees unless a unit is given.")
@click.option("--normal-pressure", "normal_pressure", type=Quantity("pressure"), default=None,
              help="Normal pressure for a file without a normal_pressure column.")
@click.option("--weighting", type=click.Choice(["relative", "absolute"]), default="relative", show_default=True)
@_bound_option
@output_options
def fit_shear_cmd(files, model, cohesion, friction_angle, normal_pressure, weighting, bound_texts, csv_path,
                  plot_path, as_json) -> None:
    """Shear law: K (Janosi-Hanamoto) or Kw [, Kr] (Wong), and c, phi from curves under several normal pressures."""
    from ..identify import fit_shear, predict_shear, read_shear_curves

    try:
        curves = []
        for f in files:
            curves.extend(read_shear_curves(f, normal_pressure=normal_pressure))
        result = fit_shear(curves, model=model.replace("-", "_"), cohesion=cohesion, friction_angle=friction_angle,
                           weighting=weighting, bounds=_parse_bounds(bound_texts))
    except TerramechError as exc:
        fail(exc)
    _report(result, csv_path=csv_path, as_json=as_json)
    if plot_path is not None:
        _plot(plot_path, curves, lambda c, j: predict_shear(result, j, c.normal_pressure), "displacement",
              "shear_stress", "shear displacement [mm]", "shear stress [kPa]", f"{result.model} fit")


@fit.command("bridge")
@click.argument("soil_name", metavar="SOIL")
@click.option("--width", type=Quantity("length"), required=True, help="Contact (wheel) width, e.g. 0.215 or 21.5cm.")
@click.option("--length", type=Quantity("length"), default=None,
              help="Contact length (LSA plate's long side); default width x 0.3048/0.15.")
@click.option("--to", "target", type=click.Choice(["bekker", "reece", "chrono"]), default="bekker",
              show_default=True, help="Parameter set to produce (chrono: SCMTerrain::SetSoilParameters).")
@click.option("--zmin", type=Quantity("length"), default=None, help="Working sinkage range start (default 2% b).")
@click.option("--zmax", type=Quantity("length"), default=None,
              help="Working sinkage range end (default min(40% b, H/2)).")
@click.option("--patch-length", "patch_length", type=Quantity("length"), default=None,
              help="Chrono only: typical contact-patch length; corrects Kphi for SCM's b = 2*area/perimeter.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def fit_bridge_cmd(soil_name, width, length, target, zmin, zmax, patch_length, as_json) -> None:
    """Classical parameter set (Bekker, Reece, Chrono SCM) equivalent to an invariant soil of the database."""
    import json

    from ..identify import bekker_from_soil, chrono_scm_from_soil, default_sinkage_range, reece_from_soil
    from ..soil import get_invariant_soil
    from ._common import to_jsonable

    try:
        soil = get_invariant_soil(soil_name)
        lo, hi = default_sinkage_range(width, soil.hardpan_depth)
        z_range = (zmin if zmin is not None else lo, zmax if zmax is not None else hi)
        chrono = None
        if target == "chrono":
            chrono, bridge = chrono_scm_from_soil(soil, width, length, sinkage_range=z_range,
                                                  patch_length=patch_length)
        elif target == "bekker":
            bridge = bekker_from_soil(soil, width, length, sinkage_range=z_range)
        else:
            bridge = reece_from_soil(soil, width, length, sinkage_range=z_range)
    except TerramechError as exc:
        fail(exc)
    info = {"soil": soil.name, "width_m": width, "plate_widths_m": bridge.widths, "plate_lengths_m": bridge.lengths,
            "sinkage_range_m": bridge.sinkage_range, "max_relative_deviation": bridge.max_relative_deviation}
    if as_json:
        obj = {**info, "fit": bridge.fit.to_dict()}
        if chrono is not None:
            obj["chrono_scm"] = chrono.to_dict()
        click.echo(json.dumps(to_jsonable(obj)))
        return
    click.echo(f"# {soil.name}: {bridge.fit.model} law fitted to LSA curves of plates "
               + ", ".join(f"{b:.4g} x {ell:.4g} m" for b, ell in zip(bridge.widths, bridge.lengths))
               + f" over z = {bridge.sinkage_range[0]:.4g}..{bridge.sinkage_range[1]:.4g} m; largest deviation "
               f"{bridge.max_relative_deviation:.1%}")
    for name, v in bridge.fit.params.items():
        dv, unit = _display(name, v)
        click.echo(f"{name:>12s} = {dv:.6g} {unit}")
    if chrono is not None:
        click.echo(chrono.cpp())
        for note in chrono.notes:
            click.echo(f"note: {note}")
