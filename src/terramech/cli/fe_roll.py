"""``terramech fe roll …``: the plane-strain material point method for a rigid wheel on elastoplastic soil.

Sub-commands follow the design note's validation order: ``column`` (gravity, K0), ``punch`` (Prandtl),
``indent`` (wheel indentation), then ``run`` (rolling, thesis §3.4) and ``compare`` (the rolling steady state
beside the semi-analytical model, thesis Fig 6.14).  Quantities may carry units ("53cm",
"10deg"); the soil is given in the thesis's dimensionless groups (c/(ρgd), E/(ρgd)).
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

import click
import numpy as np

from ._common import Quantity, emit_table, fail, save_figure, stderr_progress, to_jsonable, write_csv


def _progress(label: str):
    report = stderr_progress(1000, label)
    return lambda frac: report(int(round(1000 * frac)))


def _soil_options(func, mass_scaling: float = 10.0):
    func = click.option("--model", type=click.Choice(["drucker-prager", "mohr-coulomb"]), default="drucker-prager",
                        show_default=True, help="Yield criterion (DP matched to MC in plane strain).")(func)
    func = click.option("--stiffness-ratio", type=float, default=1e3, show_default=True,
                        help="E/(rho g d).")(func)
    func = click.option("--dilation-angle", type=Quantity("angle", "deg"), default="0deg", show_default=True,
                        help="Dilation angle psi.")(func)
    func = click.option("--friction-angle", type=Quantity("angle", "deg"), default="0deg", show_default=True,
                        help="Friction angle phi.")(func)
    func = click.option("--cohesion-ratio", type=float, default=1.25, show_default=True,
                        help="c/(rho g d).")(func)
    func = click.option("--diameter", type=Quantity("length", "m"), default="0.53m", show_default=True,
                        help="Wheel diameter d.")(func)
    func = click.option("--cells-per-diameter", type=int, default=16, show_default=True,
                        help="Grid resolution h = d / N.")(func)
    func = click.option("--mass-scaling", type=float, default=mass_scaling, show_default=True,
                        help="Factor on inertial masses (quasi-static; the inertia ratio is reported).")(func)
    return func


@click.group()
def roll() -> None:
    """Rolling rigid wheel on elastoplastic soil: plane-strain explicit MPM (column, punch, indent, run, compare)."""


#: ``--smoothing`` choices of the rolling commands, the default first: 2D ``run`` / ``compare`` (default
#: ``fe.roll.cases.ROLLING_SMOOTHING``) and 3D ``run3d`` (default ``fe.roll.cases.ROLLING_SMOOTHING_3D``; the 3D
#: model has no apex variant, so ``run3d`` refuses that name).
_SMOOTHINGS = ("block-elastic-apex", "block-elastic", "block", "nodal", "cell", "coarse", "none")
_SMOOTHINGS_3D = _SMOOTHINGS[1:]


def _protocol_options(func, smoothings=_SMOOTHINGS):
    """The rolling protocol options shared by ``run``, ``compare`` and ``run3d`` (thesis §3.4 defaults);
    ``smoothings``: the ``--smoothing`` choices, the default first."""
    for opt in reversed([
        click.option("--mode", type=click.Choice(["towed", "driven"]), default="towed", show_default=True),
        click.option("--slip", type=float, default=0.2, show_default=True,
                     help="Driven wheel: slip 1 − V/(omega R)."),
        click.option("--velocity", type=float, default=0.137, show_default=True, help="Forward speed V [m/s]."),
        click.option("--length", type=Quantity("length", "m"), default="3m", show_default=True,
                     help="Soil length."),
        click.option("--depth", type=Quantity("length", "m"), default="0.5m", show_default=True,
                     help="Soil depth."),
        click.option("--start", type=Quantity("length", "m"), default="0.74m", show_default=True,
                     help="Initial wheel x."),
        click.option("--run-time", type=float, default=1180.0, show_default=True,
                     help="Rolling time in d sqrt(rho/E)."),
        click.option("--load-ramp", type=float, default=180.0, show_default=True,
                     help="Load ramp in d sqrt(rho/E)."),
        click.option("--side", type=click.Choice(["roller", "fixed"]), default="roller", show_default=True,
                     help="Side walls (thesis §3.4: fixed)."),
        click.option("--gravity-time", type=float, default=0.0, show_default=True,
                     help="Gravity ramp before rolling in d sqrt(rho/E) (thesis 60; 0: geostatic start)."),
        click.option("--smoothing", type=click.Choice(list(smoothings)), default=smoothings[0], show_default=True,
                     help="Volumetric strain smoothing (see docs/fe_roll.md)."),
    ]):
        func = opt(func)
    return func


def _rolling_case(model, stiffness_ratio, dilation_angle, friction_angle, cohesion_ratio, diameter,
                  cells_per_diameter, mass_scaling, mode, slip, velocity, length, depth, start, run_time, load_ramp,
                  side, gravity_time, smoothing, load_ratio=1.9, lugs=0, lug_height=0.0, lug_width=0.0,
                  frames=6, contact_penalty=1.0):
    from ..fe.roll.cases import RollingCase, WheelGeometry, rolling_controls, thesis_soil

    soil = thesis_soil(cohesion_ratio, friction_angle, dilation_angle, diameter=diameter,
                       stiffness_ratio=stiffness_ratio, model=model)
    return RollingCase(wheel=WheelGeometry(diameter, lugs, lug_height, lug_width), soil=soil,
                       load_ratio=load_ratio, mode=mode, slip=slip if mode == "driven" else 0.0,
                       velocity=velocity, length=length, depth=depth, start=start, load_ramp=load_ramp,
                       run_time=run_time, cells_per_diameter=cells_per_diameter,
                       controls=rolling_controls(mass_scaling, smoothing), frames=frames, side=side,
                       gravity_time=gravity_time, contact_penalty=contact_penalty)


@roll.command("run")
@_soil_options
@_protocol_options
@click.option("--load-ratio", type=float, default=1.9, show_default=True, help="Q/(rho g b d^2).")
@click.option("--lugs", type=int, default=0, show_default=True, help="Number of lateral treads.")
@click.option("--lug-height", type=Quantity("length", "m"), default="0m", help="Tread height e.")
@click.option("--lug-width", type=Quantity("length", "m"), default="0m", help="Tread width t.")
@click.option("--frames", type=int, default=6, show_default=True, help="Deformed-soil snapshots to draw.")
@click.option("--contact-penalty", type=float, default=1.0, show_default=True,
              help="Normal contact penalty factor (penetration q h / (penalty M); 0 < penalty <= 10).")
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="Folder for histories.csv, summary.json, figures and frames.")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path), help="Histories as CSV.")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as one JSON object.")
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False, path_type=Path),
              help="Sinkage / force / profile figure.")
def run_cmd(model, stiffness_ratio, dilation_angle, friction_angle, cohesion_ratio, diameter, cells_per_diameter,
            mass_scaling, mode, slip, velocity, length, depth, start, run_time, load_ramp, side, gravity_time,
            smoothing, load_ratio, lugs, lug_height, lug_width, frames, contact_penalty, out_dir, csv_path,
            as_json, plot_path) -> None:
    """Roll a rigid wheel under a constant load (design note soil case 6); towed or driven."""
    from ..errors import TerramechError
    from ..fe.roll.cases import run_rolling

    try:
        case = _rolling_case(model, stiffness_ratio, dilation_angle, friction_angle, cohesion_ratio, diameter,
                             cells_per_diameter, mass_scaling, mode, slip, velocity, length, depth, start, run_time,
                             load_ramp, side, gravity_time, smoothing, load_ratio, lugs, lug_height, lug_width,
                             frames, contact_penalty)
        res = run_rolling(case, progress=_progress("roll"))
    except TerramechError as exc:
        fail(exc)
    summary = res.summary()
    if summary["resolution_warning"]:
        click.echo(f"warning: {summary['resolution_warning']}", err=True)
    cols = res.histories()
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
        write_csv(out_dir / "histories.csv", cols)
        write_csv(out_dir / "surface.csv", {"x [m]": res.surface_x, "dy [m]": res.surface_dy})
        (out_dir / "summary.json").write_text(json.dumps(to_jsonable({"summary": summary,
                                                                        "case": _case_dict(case)}), indent=1))
        save_figure(history_figure(res), out_dir / "rolling.png")
        for k, frame in enumerate(res.frames):
            save_figure(frame_figure(res, frame), out_dir / f"frame_{k:03d}.png")
    if plot_path is not None:
        save_figure(history_figure(res), plot_path)
    if as_json:
        click.echo(json.dumps(to_jsonable(summary)))
        if csv_path is not None:
            write_csv(csv_path, cols)
        return
    emit_table(cols, csv_path=csv_path, meta=summary, max_rows=20)


@roll.command("compare")
@_soil_options
@_protocol_options
@click.option("--load-ratios", default="1.0,1.45,1.9", show_default=True,
              help="Comma-separated Q/(rho g b d^2) values, one FE run each.")
@click.option("--width", type=Quantity("length", "m"), default="16cm", show_default=True,
              help="Wheel width b of the semi-analytical wheel (the MPM is plane strain).")
@click.option("--shear-modulus", type=Quantity("length", "m"), default="6mm", show_default=True,
              help="Shear deformation modulus K of the mapped soil (thesis Table 6.1 wet clays: 6 mm).")
@click.option("--from", "from_files", type=click.Path(exists=True, dir_okay=True, path_type=Path), multiple=True,
              help="Read FE steady states from 'run --out' folders (or their summary.json) instead of running.")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path), help="Table as CSV.")
@click.option("--json", "as_json", is_flag=True, help="Print the table as one JSON object.")
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False, path_type=Path),
              help="Q/(rho g b d^2) against steady s/d, FE and semi-analytical (thesis Fig 6.14).")
def compare_cmd(model, stiffness_ratio, dilation_angle, friction_angle, cohesion_ratio, diameter,
                cells_per_diameter, mass_scaling, mode, slip, velocity, length, depth, start, run_time, load_ramp,
                side, gravity_time, smoothing, load_ratios, width, shear_modulus, from_files, csv_path, as_json,
                plot_path) -> None:
    """Rolling FE steady state beside the semi-analytical model on the same wheel and soil (thesis Fig 6.14).

    Runs the MPM at each load ratio (or reads 'run --out' results with --from), maps the FE soil to invariant
    parameters (c, phi, E, nu, rho as they are; H = soil depth; mu = wheel friction; K = --shear-modulus) and
    solves the semi-analytical wheel at zero torque (towed) or at the FE slip (driven).
    """
    from ..errors import ParameterError, TerramechError
    from ..fe.roll.compare import (ComparisonCase, FeSteady, compare_semi_analytical, comparison_figure,
                                   run_comparison)

    try:
        if from_files:
            points = []
            for path in from_files:
                path = path / "summary.json" if path.is_dir() else path
                points.append(FeSteady.from_summary(json.loads(path.read_text())))
            res = compare_semi_analytical(points, width, shear_modulus)
        else:
            try:
                ratios = tuple(float(v) for v in load_ratios.split(",") if v.strip())
            except ValueError:
                raise ParameterError("--load-ratios", load_ratios, "comma-separated numbers, e.g. 1.0,1.45,1.9")
            template = _rolling_case(model, stiffness_ratio, dilation_angle, friction_angle, cohesion_ratio,
                                     diameter, cells_per_diameter, mass_scaling, mode, slip, velocity, length,
                                     depth, start, run_time, load_ramp, side, gravity_time, smoothing, frames=0)
            res = run_comparison(ComparisonCase(template, ratios, width, shear_modulus),
                                 progress=_progress("compare"))
    except TerramechError as exc:
        fail(exc)
    if plot_path is not None:
        save_figure(comparison_figure(res), plot_path)
    meta = {"soil (semi-analytical)": res.soil.to_dict(), "width_m": res.width}
    if res.fe_runs:
        meta.update(fe_particles=[r.n_particles for r in res.fe_runs],
                    fe_wall_time_s=[r.wall_time for r in res.fe_runs])
    emit_table(res.columns(), csv_path=csv_path, as_json=as_json, meta=meta)


def _case_dict(case) -> dict:
    from dataclasses import asdict

    return asdict(case)


def curve_figure(x, y, xlabel: str, ylabel: str, label: str, style: str = "-"):
    """One labelled curve ``y(x)`` on new axes (with legend): ``(fig, ax)`` for callers to add to and save."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    ax.plot(x, y, style, ms=3, label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend()
    return fig, ax


def history_figure(res):
    """Sinkage, horizontal force and the final surface profile of a rolling run."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = res.case.wheel.diameter
    tu = res.time_unit
    fig, ax = plt.subplots(3, 1, figsize=(7, 8))
    ax[0].plot(res.time / tu, res.sinkage / d)
    w0, w1 = res.steady.window
    ax[0].axvspan(w0 / tu, w1 / tu, color="0.9", label=f"steady window (reached: {res.steady.reached})")
    ax[0].set_ylabel("s/d [-]")
    ax[0].legend()
    ax[1].plot(res.time / tu, res.horizontal_force / res.case.load)
    ax[1].set_ylabel("F_x / Q [-]")
    ax[1].set_xlabel("t / (d sqrt(rho/E)) [-]")
    ax[2].plot(res.surface_x, res.surface_dy / d)
    ax[2].axvline(res.x[-1], color="k", lw=0.5)
    ax[2].set_xlabel("x [m]")
    ax[2].set_ylabel("surface change / d [-]")
    fig.tight_layout()
    return fig


def frame_figure(res, frame):
    """The deformed soil (particles coloured by accumulated plastic multiplier) and the wheel."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 3))
    sc = ax.scatter(frame["x"], frame["y"], c=np.log10(frame["plastic"] + 1e-6), s=1.0, cmap="viridis")
    fig.colorbar(sc, ax=ax, label="log10 plastic multiplier")
    wheel = plt.Circle(frame["wheel"], res.case.wheel.radius, fill=False, color="r")
    ax.add_patch(wheel)
    ax.set_aspect("equal")
    ax.set_title(f"t = {frame['time']:.3f} s")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    fig.tight_layout()
    return fig


@roll.command("punch")
@click.option("--cells", type=int, default=10, show_default=True, help="Cells under the half-footing.")
@click.option("--settlement", type=float, default=0.04, show_default=True, help="Final s/B.")
@click.option("--model", type=click.Choice(["drucker-prager", "mohr-coulomb"]), default="drucker-prager",
              show_default=True)
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--json", "as_json", is_flag=True)
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False, path_type=Path))
def punch_cmd(cells, settlement, model, csv_path, as_json, plot_path) -> None:
    """Prandtl punch check: rough strip on phi = 0 soil, plateau against 2 + pi."""
    from ..fe.roll.cases import PunchCase, run_punch
    from ..fe.roll.material import MpmSoil

    soil = MpmSoil(density=2000.0, youngs_modulus=1e7, poisson_ratio=0.3, cohesion=1e4, model=model)
    res = run_punch(PunchCase(cells_per_half_width=cells, max_settlement_ratio=settlement, soil=soil),
                    progress=_progress("punch"))
    meta = {"plateau q/c": res.plateau, "2+pi": res.prandtl, "error": res.plateau / res.prandtl - 1.0,
            "particles": res.n_particles, "steps": res.n_steps, "wall_time_s": res.wall_time}
    if plot_path is not None:
        fig, ax = curve_figure(res.settlement_ratio, res.bearing_ratio, "s/B [-]", "q/c [-]", "MPM")
        ax.axhline(res.prandtl, color="k", ls="--", label="2 + pi")
        ax.legend()
        save_figure(fig, plot_path)
    emit_table({"s/B [-]": res.settlement_ratio, "q/c [-]": res.bearing_ratio}, csv_path=csv_path,
               as_json=as_json, meta=meta)


@roll.command("column")
@click.option("--cell", type=Quantity("length", "m"), default="5cm", show_default=True)
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--json", "as_json", is_flag=True)
def column_cmd(cell, csv_path, as_json) -> None:
    """Elastic column under gravity: sigma_yy against -rho g z and K0 = nu/(1-nu)."""
    from ..fe.roll.cases import ColumnCase, run_column

    res = run_column(ColumnCase(cell=cell), progress=_progress("column"))
    emit_table({"z [m]": res.depth_below_surface, "sigma_yy [Pa]": res.sigma_yy,
                "sigma_yy exact [Pa]": res.sigma_yy_exact, "K0 [-]": res.sigma_xx / res.sigma_yy},
               csv_path=csv_path, as_json=as_json,
               meta={"K0 exact": res.k0_exact, "particles": res.n_particles, "wall_time_s": res.wall_time})


@roll.command("indent")
@(lambda func: _soil_options(func, mass_scaling=1.0))
@click.option("--dp-match", default="plane_strain", show_default=True,
              help="Drucker-Prager match to MC: plane_strain (the MPM's own) or thesis (Eq 3.12-3.13), or any "
                   "terramech.soil.matching match.")
@click.option("--sinkage", type=float, default=0.1, show_default=True, help="Final s/d.")
@click.option("--speed", type=float, default=0.05, show_default=True, help="Wheel speed [m/s].")
@click.option("--records", type=int, default=60, show_default=True, help="Records over the push.")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--json", "as_json", is_flag=True)
def indent_cmd(model, stiffness_ratio, dilation_angle, friction_angle, cohesion_ratio, diameter,
               cells_per_diameter, mass_scaling, dp_match, sinkage, speed, records, csv_path, as_json) -> None:
    """Rigid wheel indentation (design note case 5, plane strain): Q/(rho g b d^2) against s/d.

    Numerical controls: the IndentationCase default (FLIP 0.95, local damping 0.05, no mass scaling; pure FLIP
    is not quasi-static under the wheel, docs/fe_roll.md) with the given mass scaling.  The frictional thesis
    curve (Fig 3.9, to s/d 0.1): --model mohr-coulomb --friction-angle 45deg --cohesion-ratio 0.0125
    --cells-per-diameter 12 (docs/fe_roll.md, "Frictional indentation to s/d 0.1").
    """
    import dataclasses

    from ..errors import TerramechError
    from ..fe.roll.cases import INDENTATION_CONTROLS, IndentationCase, WheelGeometry, run_indentation
    from ..fe.soil.frictional import linearity, mpm_soil, soil_summary

    try:
        soil = mpm_soil(model, dp_match, cohesion_ratio, friction_angle, dilation_angle, diameter=diameter,
                        stiffness_ratio=stiffness_ratio)
        controls = dataclasses.replace(INDENTATION_CONTROLS, mass_scaling=mass_scaling)
        res = run_indentation(IndentationCase(wheel=WheelGeometry(diameter), soil=soil,
                                              cells_per_diameter=cells_per_diameter, max_sinkage_ratio=sinkage,
                                              length=3.0 * diameter, controls=controls, speed=speed,
                                              records=records),
                              progress=_progress("indent"))
    except TerramechError as exc:
        fail(exc)
    try:
        lin = linearity(res.sinkage_ratio, res.load_ratio, 0.0, float(res.sinkage_ratio[-1]))
        straight = {"r_squared": lin.r_squared, "slope_ratio": lin.slope_ratio}
    except TerramechError:  # too few records or no rise over the first half: nothing to measure
        straight = {"r_squared": None, "slope_ratio": None}
    emit_table({"s/d [-]": res.sinkage_ratio, "Q/(rho g b d^2) [-]": res.load_ratio, "Q [N/m]": res.load,
                "chord estimate [N/m]": res.chord_estimate}, csv_path=csv_path, as_json=as_json,
               meta={"particles": res.n_particles, "steps": res.n_steps, "wall_time_s": res.wall_time,
                     "controls": dataclasses.asdict(controls),
                     "soil": {**soil_summary(soil), "dp_match": dp_match if model == "drucker-prager" else None},
                     **straight})


@roll.command("run3d")
@_soil_options
@functools.partial(_protocol_options, smoothings=_SMOOTHINGS_3D)
@click.option("--load-ratio", type=float, default=1.9, show_default=True, help="Q/(rho g b d^2), b the full width.")
@click.option("--width", type=Quantity("length", "m"), default="16cm", show_default=True, help="Wheel width b.")
@click.option("--fillet-ratio", type=float, default=0.05, show_default=True, help="Edge-fillet radius / d.")
@click.option("--soil-half-width", type=Quantity("length", "m"), default="0.5m", show_default=True,
              help="Half width of the soil block (half model about the wheel mid-plane).")
@click.option("--lateral-refinement", type=int, default=1, show_default=True,
              help="Grid spacing along the axle h/k.")
@click.option("--dp-match", default="plane_strain", show_default=True,
              help="Drucker-Prager match to MC (plane_strain as the 2D MPM, or thesis).")
@click.option("--frames", type=int, default=4, show_default=True, help="Mid-plane snapshots to draw.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="Folder for histories.csv, surface.csv, summary.json and figures.")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as one JSON object.")
@click.option("--lugs", type=int, default=0, show_default=True, help="Number of lateral treads across the width.")
@click.option("--lug-height", type=Quantity("length", "m"), default="0m", help="Lateral tread height e.")
@click.option("--lug-width", type=Quantity("length", "m"), default="0m", help="Lateral tread width t.")
@click.option("--rib-height", type=Quantity("length", "m"), default="0m", help="Longitudinal tread height e.")
@click.option("--rib-width", type=Quantity("length", "m"), default="0m", help="Longitudinal tread width t.")
@click.option("--rib-pitch", type=Quantity("length", "m"), default="0m",
              help="Longitudinal tread spacing along the axle (0: one rib on the mid-plane).")
def run3d_cmd(model, stiffness_ratio, dilation_angle, friction_angle, cohesion_ratio, diameter, cells_per_diameter,
              mass_scaling, mode, slip, velocity, length, depth, start, run_time, load_ramp, side, gravity_time,
              smoothing, load_ratio, width, fillet_ratio, soil_half_width, lateral_refinement, dp_match, frames,
              out_dir, as_json, lugs, lug_height, lug_width, rib_height, rib_width, rib_pitch) -> None:
    """Roll a rigid wheel of width b in 3D (half model, explicit MPM; thesis Figs 3.12-3.13); towed or driven."""
    from ..errors import TerramechError
    from ..fe.roll.cases3d import RollingCase3D, run_rolling_3d, summary_json

    try:
        protocol = _rolling_case(model, stiffness_ratio, dilation_angle, friction_angle, cohesion_ratio, diameter,
                                 cells_per_diameter, mass_scaling, mode, slip, velocity, length, depth, start,
                                 run_time, load_ramp, side, gravity_time, smoothing, load_ratio, lugs=lugs,
                                 lug_height=lug_height, lug_width=lug_width, frames=frames)
        case = RollingCase3D(protocol, width=width, fillet_ratio=fillet_ratio, soil_half_width=soil_half_width,
                             lateral_refinement=lateral_refinement, dp_match=dp_match, rib_height=rib_height,
                             rib_width=rib_width, rib_pitch=rib_pitch)
        res = run_rolling_3d(case, progress=_progress("roll3d"))
    except TerramechError as exc:
        fail(exc)
    summary = summary_json(res)
    cols = res.histories()
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
        write_csv(out_dir / "histories.csv", cols)
        write_csv(out_dir / "surface.csv", {"x [m]": res.surface_x, "dy [m]": res.surface_dy})
        (out_dir / "summary.json").write_text(json.dumps(to_jsonable({"summary": summary}), indent=1))
        save_figure(history_figure(res), out_dir / "rolling.png")
        for k, frame in enumerate(res.frames):
            mid = frame["z"] <= width / 2
            save_figure(frame_figure(res, {**frame, "x": frame["x"][mid], "y": frame["y"][mid],
                                           "plastic": frame["plastic"][mid]}), out_dir / f"frame_{k:03d}.png")
    if as_json:
        click.echo(json.dumps(to_jsonable(summary)))
        return
    emit_table(cols, csv_path=None, meta=summary, max_rows=20)


class _SinkageList(click.ParamType):
    """``0.02,0.04,0.06`` → (0.02, 0.04, 0.06) (sinkage ratios s/d; "" → ())."""

    name = "s/d list"

    def convert(self, value, param, ctx):
        if isinstance(value, tuple):
            return value
        try:
            return tuple(float(v) for v in str(value).split(",") if v.strip())
        except ValueError:
            self.fail(f"comma-separated sinkage ratios expected, got {value!r}", param, ctx)


@roll.command("indent3d")
@click.option("--model", type=click.Choice(["mohr-coulomb", "drucker-prager"]), default="mohr-coulomb",
              show_default=True, help="Yield criterion.")
@click.option("--dp-match", default="thesis", show_default=True,
              help="Drucker-Prager match to MC: thesis (Eq 3.12-3.13) or plane_strain, or any "
                   "terramech.soil.matching match.")
@click.option("--friction-angle", type=Quantity("angle", "deg"), default="45deg", show_default=True,
              help="Friction angle phi.")
@click.option("--cohesion-ratio", type=float, default=0.0125, show_default=True, help="c/(rho g d).")
@click.option("--dilation-angle", type=Quantity("angle", "deg"), default="0deg", show_default=True,
              help="Dilation angle psi (the 3D kernels take psi = 0 only with the default smoothing).")
@click.option("--stiffness-ratio", type=float, default=1e3, show_default=True, help="E/(rho g d).")
@click.option("--diameter", type=Quantity("length", "m"), default="0.53m", show_default=True,
              help="Wheel diameter d.")
@click.option("--width", type=Quantity("length", "m"), default="16cm", show_default=True, help="Wheel width b.")
@click.option("--cells-per-diameter", type=int, default=8, show_default=True, help="Grid h = d / N (x and y).")
@click.option("--lateral-refinement", type=int, default=2, show_default=True, help="Grid spacing along the axle h/k.")
@click.option("--half-length", type=Quantity("length", "m"), default="1.06m", show_default=True,
              help="Soil block from the axle plane (quarter model).")
@click.option("--depth", type=Quantity("length", "m"), default="0.53m", show_default=True, help="Soil depth.")
@click.option("--half-width", type=Quantity("length", "m"), default="0.53m", show_default=True,
              help="Soil block from the wheel's mid-plane.")
@click.option("--sinkage", type=float, default=0.1, show_default=True, help="Final s/d.")
@click.option("--speed", type=float, default=0.05, show_default=True, help="Wheel speed [m/s].")
@click.option("--records", type=int, default=40, show_default=True, help="Records over the push.")
@click.option("--friction", type=float, default=0.5, show_default=True, help="Wheel-soil friction.")
@click.option("--transfer", type=click.Choice(["flip", "apic"]), default="flip", show_default=True,
              help="Grid-particle transfer: the FLIP 0.95 blend, or affine PIC (APIC). The load depends on the time "
                   "step and the speed with both (docs/fe_roll_3d.md).")
@click.option("--smoothing", type=click.Choice(["block-elastic", "block", "block-xy", "block-cell", "cell", "nodal",
                                               "linear", "coarse", "none"]), default="block-elastic",
              show_default=True, help="Volumetric smoothing of the 3D MPM (block-elastic is the block for psi = 0; "
                                      "the lock-creep trade-off of each: docs/fe_roll_3d.md).")
@click.option("--cell-weight", type=float, default=0.0, show_default=True,
              help="Weight of the cell mean in --smoothing block-cell (0 < w <= 1).")
@click.option("--stops", type=_SinkageList(), default="",
              help="Push-and-hold staircase: comma-separated s/d at which the wheel is held (e.g. 0.02,0.04,0.06), "
                   "increasing, in (0, --sinkage].")
@click.option("--hold-time", type=Quantity("time", "s"), default="0s", show_default=True,
              help="Longest hold at each stop (without --stops: one hold after the push).")
@click.option("--level-window", type=Quantity("time", "s"), default="0.1s", show_default=True,
              help="Level-off window of a hold (and the window the held load is averaged over).")
@click.option("--level-tolerance", type=float, default=0.005, show_default=True,
              help="A hold at a stop ends when the mean load of the last window differs from that of the window "
                   "before by less than this fraction (0: hold the full --hold-time).")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path),
              help="The curve (with --stops: every record, time, s/d, load, kinetic energy, stop index).")
@click.option("--json", "as_json", is_flag=True)
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False, path_type=Path),
              help="Q/(rho g b d^2) against s/d (with --stops: the pushed curve and the held points).")
def indent3d_cmd(model, dp_match, friction_angle, cohesion_ratio, dilation_angle, stiffness_ratio, diameter, width,
                 cells_per_diameter, lateral_refinement, half_length, depth, half_width, sinkage, speed, records,
                 friction, transfer, smoothing, cell_weight, stops, hold_time, level_window, level_tolerance,
                 csv_path, as_json, plot_path) -> None:
    """Rigid wheel of width b pressed into the soil in 3D (quarter model, explicit MPM; design note case 5).

    Defaults: the thesis's frictional soil (Fig 3.9: phi 45deg, psi 0, c/(rho g d) 0.0125), b/d 0.3, to s/d 0.1,
    with the plane-strain indentation controls (FLIP 0.95, damping 0.05, no mass scaling; --transfer apic: the
    affine transfer instead of the FLIP blend).  Measured curves, costs and what holds: docs/fe_roll_3d.md,
    "Frictional indentation in 3D (MC against DP, thesis match)" and "Affine transfer (APIC) in 3D".

    --stops S1,S2,... --hold-time T: the push-and-hold staircase (docs/fe_roll_3d.md, "Push-and-hold staircase
    (session 8)"): the wheel stops at each s/d, is held until the load levels off (--level-window,
    --level-tolerance) or for T, then pushed on; the table lists each stop's pushed (arrival) and held load,
    the fraction kept, the hold time and whether it levelled off.
    """
    from ..errors import TerramechError
    from ..fe.soil.frictional import FrictionalIndentation3D, run_frictional_indentation_3d

    try:
        case = FrictionalIndentation3D(model=model, match=dp_match, cells_per_diameter=cells_per_diameter,
                                       lateral_refinement=lateral_refinement, speed=speed,
                                       max_sinkage_ratio=sinkage, records=records, cohesion_ratio=cohesion_ratio,
                                       friction_angle=friction_angle, dilation_angle=dilation_angle,
                                       diameter=diameter, stiffness_ratio=stiffness_ratio, width=width,
                                       friction=friction, half_length=half_length, depth=depth,
                                       half_width=half_width, transfer=transfer, hold_time=hold_time,
                                       stops=stops, smoothing=smoothing, cell_weight=cell_weight,
                                       **({"level_window": level_window, "level_tolerance": level_tolerance}
                                          if stops else {}))
        res = run_frictional_indentation_3d(case, progress=_progress("indent3d"))
    except TerramechError as exc:
        fail(exc)
    summary = res.to_dict()
    meta = {k: summary[k] for k in ("soil", "n_particles", "n_steps", "cell_m", "wall_s", "cpu_s", "load_average",
                                    "window_means", "r_squared", "slope_ratio", "extent")}
    if plot_path is not None:
        label = model if model == "mohr-coulomb" else f"{model} ({dp_match} match)"
        fig, ax = curve_figure(res.sinkage_ratio, res.load_ratio, "s/d [-]", "Q/(rho g b d^2) [-]",
                               f"{label}, pushed", "o-")
        if res.stops:
            ax.plot(*res.held_curve(), "s", color="k", label="held (end of each hold)")
            ax.legend()
        save_figure(fig, plot_path)
    if not stops:
        emit_table({"s/d [-]": res.sinkage_ratio, "Q/(rho g b d^2) [-]": res.load_ratio}, csv_path=csv_path,
                   as_json=as_json, meta=meta)
        return
    h = res.history
    if csv_path is not None:
        write_csv(csv_path, {"time [s]": h["time_s"], "s/d [-]": h["sinkage_ratio"],
                             "Q/(rho g b d^2) [-]": h["load_ratio"], "kinetic_energy [J]": h["kinetic_energy_j"],
                             "stop [-]": h["stop"]})
    meta.update(held_r_squared=summary["held_r_squared"], held_slope_ratio=summary["held_slope_ratio"])
    if as_json:  # the pushed curve too (in the text table it would be one very long line)
        meta["pushed"] = {"s/d [-]": summary["sinkage_ratio"], "Q/(rho g b d^2) [-]": summary["load_ratio"]}
    st = res.stops
    emit_table({"s/d [-]": [s.sinkage_ratio for s in st], "Q pushed [-]": [s.arrival_load_ratio for s in st],
                "Q held [-]": [s.held_load_ratio for s in st], "kept [-]": [s.kept for s in st],
                "hold [s]": [s.hold_time for s in st], "levelled": np.array([s.levelled for s in st])},
               as_json=as_json, meta=meta)
