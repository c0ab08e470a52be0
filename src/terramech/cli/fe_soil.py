"""``terramech fe plate|footing|indent``: the finite-element soil cases (felupe; extra ``fe``).

Each command runs one case of ``terramech.fe.soil`` with a progress display on stderr, prints the curve (or one
JSON object with ``--json``), and writes ``--csv`` / ``--plot`` files.  ``terramech fe plate --csv F`` writes
the bevameter CSV format (``sinkage_m,pressure_Pa,plate_width_m,plate_length_m``) that ``terramech fit lsa``
reads.
"""

from __future__ import annotations

import math

import click

from ..errors import ParameterError, TerramechError
from ._common import Quantity, emit_table, fail, output_options, save_figure, stderr_progress

_LAW = click.option("--law", type=click.Choice(["mc", "dp"]), default="mc", show_default=True,
                    help="Mohr-Coulomb or Drucker-Prager (matched to the MC parameters by --match).")
_MATCH = click.option("--match", default="thesis", show_default=True,
                      help="MC → DP match of terramech.soil.matching (thesis, triaxial_compression, plane_strain…).")
_REFINE = click.option("--refinement", type=click.IntRange(0, 5), default=0, show_default=True,
                       help="Mesh level (each level halves the element size near the load).")
_STRAIN = click.option("--strain", type=click.Choice(["small", "finite"]), default="small", show_default=True,
                       help="Small strain, or finite strain (felupe's total-Lagrange framework: Green-Lagrange "
                            "strain, 2nd Piola-Kirchhoff stress; the soil's geometry follows the deformation).")
_INCS = click.option("--increments", type=click.IntRange(1, 10000), default=20, show_default=True,
                     help="Load increments (each may be cut back automatically).")


def _law_name(law: str) -> str:
    return "mohr-coulomb" if law == "mc" else "drucker-prager"


def _soil_model(soil_name, cohesion, friction_angle, dilation_angle, youngs_modulus, poisson_ratio, density, law,
                match):
    from ..fe.soil.material import SoilModel

    if soil_name:
        from ..soil import get_invariant_soil

        base = SoilModel.from_soil(get_invariant_soil(soil_name), dilation_angle=dilation_angle or 0.0)
    else:
        base = SoilModel(youngs_modulus=youngs_modulus, poisson_ratio=poisson_ratio, density=density,
                         cohesion=cohesion, friction_angle=friction_angle, dilation_angle=dilation_angle or 0.0)
    return base.drucker_prager(match) if law == "dp" else base


def _soil_meta(soil) -> dict:
    """The FE soil's parameters in display units, for the CSV comment and JSON meta (the fit's inputs)."""
    import math

    if soil.law != "mohr-coulomb":
        return {"tan_beta": soil.tan_beta, "dp_cohesion_kPa": soil.dp_cohesion / 1e3}
    return {"cohesion_kPa": soil.cohesion / 1e3, "friction_angle_deg": math.degrees(soil.friction_angle),
            "dilation_angle_deg": math.degrees(soil.dilation_angle), "youngs_modulus_MPa": soil.youngs_modulus / 1e6,
            "poisson_ratio": soil.poisson_ratio, "density_kg_m3": soil.density}


def _plot(path, x, y, xlabel, ylabel, title):
    import matplotlib.pyplot as plt

    from ..figures._io import new_figure

    fig, ax = new_figure(title, xlabel, ylabel, size=(5, 3.6))
    ax.plot(x, y, "o-", ms=3)
    save_figure(fig, path)
    plt.close(fig)


def _soil_options(func):
    opts = [
        click.option("--soil", "soil_name", help="A soil of the database (terramech soils), e.g. 'Sand 1'."),
        click.option("--cohesion", type=Quantity("pressure", "Pa"), default="10kPa", show_default=True),
        click.option("--friction-angle", type=Quantity("angle", "deg"), default="0deg", show_default=True),
        click.option("--dilation-angle", type=Quantity("angle", "deg"), default=None,
                     help="Dilation ψ (default 0)."),
        click.option("--youngs-modulus", type=Quantity("pressure", "Pa"), default="10MPa", show_default=True),
        click.option("--poisson-ratio", type=float, default=0.3, show_default=True),
        click.option("--density", type=Quantity("density", "kg/m3"), default="0", show_default=True,
                     help="Density (0: weightless soil)."),
    ]
    for opt in reversed(opts):
        func = opt(func)
    return func


@click.command("footing")
@_soil_options
@_LAW
@_MATCH
@click.option("--width", type=Quantity("length", "m"), default="1m", show_default=True, help="Footing width B.")
@click.option("--settlement-ratio", type=float, default=0.03, show_default=True, help="Final s/B.")
@_INCS
@_REFINE
@_STRAIN
@output_options
def footing(soil_name, cohesion, friction_angle, dilation_angle, youngs_modulus, poisson_ratio, density, law,
            match, width, settlement_ratio, increments, refinement, strain, csv_path, plot_path, as_json):
    """Rigid rough strip footing (plane strain): pressure against settlement, with Nc·c + ½γBNγ."""
    try:
        from ..fe.soil.footing import FootingInput, reference_pressure, run_footing

        soil = _soil_model(soil_name, cohesion, friction_angle, dilation_angle, youngs_modulus, poisson_ratio,
                           density, law, match)
        inp = FootingInput(soil, width=width, max_settlement_ratio=settlement_ratio, increments=increments,
                           refinement=refinement, strain=strain)
        res = run_footing(inp, progress=stderr_progress(increments, "footing increments"))
        mc = _soil_model(soil_name, cohesion, friction_angle, dilation_angle, youngs_modulus, poisson_ratio,
                         density, "mc", match)
        ref = reference_pressure(mc, width)
    except TerramechError as exc:
        fail(exc)
    cols = {"settlement_m": res.settlement, "settlement_ratio": res.settlement / width,
            "pressure_Pa": res.pressure, "pressure_over_reference": res.pressure / ref}
    meta = {"law": _law_name(law), "strain": strain, "elements": res.elements, "nodes": res.nodes,
            "wall_time_s": res.wall_time,
            "cpu_time_s": res.cpu_time, "reference_pressure_Pa (Nc c + 0.5 gamma B Ngamma)": ref,
            "cutbacks": res.cutbacks, "stalled_solves": res.stalled_solves}
    emit_table(cols, csv_path=csv_path, as_json=as_json, meta=meta)
    if plot_path:
        _plot(plot_path, res.settlement / width, res.pressure / ref, "s/B", "q / (Nc c + ½γB Nγ)",
              f"strip footing, {res.elements} elements")


@click.command("plate")
@_soil_options
@_LAW
@_MATCH
@click.option("--width", type=Quantity("length", "m"), default="0.15m", show_default=True, help="Plate width B.")
@click.option("--length", type=Quantity("length", "m"), default="0.3048m", show_default=True,
              help="Plate length L >= B.")
@click.option("--max-sinkage", type=Quantity("length", "m"), default="5cm", show_default=True)
@click.option("--geometry", type=click.Choice(["3d", "plane-strain", "axisymmetric"]), default="3d",
              show_default=True, help="The true rectangle (3D quarter), a strip, or an equal-area circle "
              "(axisymmetric: weightless soil and --stiffness only).")
@click.option("--stiffness", is_flag=True, help="Only the elastic stiffness against Gazetas (thesis Eq 3.1).")
@click.option("--block-depth", type=Quantity("length", "m"), default=None,
              help="Depth (and half size) of the soil block on its rigid base, which acts as LSA's hardpan H "
                   "[default 4 L; 14 L with --stiffness].")
@click.option("--mesh-growth", type=click.FloatRange(1.0, 3.0), default=1.3, show_default=True,
              help="Element size ratio beyond the plate's edge zone (larger: coarser far field, faster).")
@_INCS
@_REFINE
@_STRAIN
@output_options
def plate(soil_name, cohesion, friction_angle, dilation_angle, youngs_modulus, poisson_ratio, density, law, match,
          width, length, max_sinkage, geometry, stiffness, block_depth, mesh_growth, increments, refinement, strain,
          csv_path, plot_path, as_json):
    """Virtual bevameter: rigid plate pressure–sinkage curve (CSV in the format 'terramech fit lsa' reads)."""
    try:
        from ..fe.soil.bevameter import BevameterInput, run_bevameter, write_bevameter_csv
        from ..fe.soil.plate import PlateInput, plate_stiffness

        soil = _soil_model(soil_name, cohesion, friction_angle, dilation_angle, youngs_modulus, poisson_ratio,
                           density, law, match)
        if block_depth is not None and not block_depth > length:
            raise ParameterError("block_depth", block_depth, f"> the plate length {length:g} m", "terramech fe plate")
        domain = None if block_depth is None else block_depth / length
        if stiffness and strain != "small":
            raise ParameterError("--strain", strain, "small with --stiffness (the elastic plate stiffness is a "
                                 "small-strain quantity)", "terramech fe plate")
        if stiffness:
            st = plate_stiffness(PlateInput(soil, width=width, length=length, geometry=geometry,
                                            refinement=refinement, domain=domain or 14.0, growth=mesh_growth))
            emit_table({"fe_stiffness_N_m": [st.fe_stiffness], "gazetas_stiffness_N_m": [st.gazetas_stiffness],
                        "ratio": [st.ratio]}, csv_path=csv_path, as_json=as_json,
                       meta={"elements": st.plate.elements, "wall_time_s": st.plate.wall_time})
            return
        inp = BevameterInput(soil, width=width, length=length, max_sinkage=max_sinkage, increments=increments,
                             refinement=refinement, geometry=geometry, domain=domain or 4.0, growth=mesh_growth,
                             strain=strain)
        res = run_bevameter(inp, progress=stderr_progress(increments, "plate increments"))
    except TerramechError as exc:
        fail(exc)
    meta = {"soil": soil.name or "custom", "law": _law_name(law), "geometry": geometry, "strain": strain,
            **_soil_meta(soil), "block_depth_m (rigid base: LSA hardpan H)": inp.domain * length,
            "refinement": refinement, "mesh_growth": mesh_growth, "increments": increments,
            "elements": res.plate.elements, "nodes": res.plate.nodes, "dofs": res.plate.dofs,
            "wall_time_s": res.plate.wall_time, "cutbacks": res.plate.cutbacks}
    emit_table(res.columns(), as_json=as_json, meta=meta)
    if csv_path is not None:
        write_bevameter_csv(csv_path, res, comment="\n".join(f"{k}: {v}" for k, v in meta.items()))
        click.echo(f"wrote {csv_path}", err=True)
        if geometry == "plane-strain":
            from ..identify.readers import STRIP_REFUSED

            click.echo(f"note: 'terramech fit lsa' will refuse this file: {STRIP_REFUSED}", err=True)
    if plot_path:
        _plot(plot_path, res.sinkage * 1e3, res.pressure / 1e3, "sinkage [mm]", "pressure [kPa]",
              f"virtual bevameter {width:g} × {length:g} m, {soil.name}")


@click.command("indent")
@click.option("--soil", "kind", type=click.Choice(["cohesive", "frictional"]), default="cohesive",
              show_default=True, help="The thesis's indentation soil (Figs 3.8, 3.9).")
@_LAW
@_MATCH
@click.option("--diameter", type=Quantity("length", "m"), default="0.53m", show_default=True)
@click.option("--width", type=Quantity("length", "m"), default="0.16m", show_default=True)
@click.option("--max-sinkage-ratio", type=float, default=0.1, show_default=True, help="Final s/d.")
@click.option("--friction", type=float, default=0.5, show_default=True, help="Wheel–soil friction.")
@click.option("--geometry", type=click.Choice(["plane-strain", "3d"]), default="plane-strain", show_default=True,
              help="Plane-strain half model, or the 3D quarter model of the wheel of width b (slow: minutes).")
@click.option("--contact-multiplier", type=float, default=10.0, show_default=True,
              help="Contact penalty scale (times the mean soil stiffness); 3 converges faster in 3D.")
@click.option("--solver", type=click.Choice(["implicit", "explicit"]), default="implicit", show_default=True,
              help="Newton with the consistent tangent, or quasi-static explicit dynamic relaxation (plane strain "
                   "and 3D; the one that reaches s/d = 0.1 on the frictional soil).")
@click.option("--explicit-steps", type=click.IntRange(1, 10**7), default=None,
              help="Explicit solver: pseudo-time steps per increment (the loading rate) "
                   "[default: ExplicitSettings].")
@click.option("--relax-tol", type=click.FloatRange(0.0, 1.0, min_open=True), default=None,
              help="Explicit solver: out-of-balance force ratio at which a held increment is in equilibrium "
                   "[default: ExplicitSettings].")
@click.option("--mass-safety", type=click.FloatRange(1.0, 100.0, min_open=True), default=None,
              help="Explicit solver: factor > 1 on the stable fictitious mass; 3 for finite strain, whose "
                   "compressed elements stiffen beyond the reference-mesh bound [default: ExplicitSettings].")
@click.option("--rounding", type=Quantity("angle", "deg"), default=None,
              help="Mohr-Coulomb with its edges and apex rounded beyond this Lode angle (e.g. 29deg; Abbo & Sloan "
                   "1995; terramech.fe.soil.rounded); explicit solver only.")
@_INCS
@_REFINE
@_STRAIN
@output_options
def indent(kind, law, match, diameter, width, max_sinkage_ratio, friction, geometry, contact_multiplier, solver,
           explicit_steps, relax_tol, mass_safety, rounding, increments, refinement, strain, csv_path, plot_path,
           as_json):
    """Rigid wheel indentation (plane strain or 3D): Q/(ρ g b d²) against s/d.

    The 3D frictional curve of docs/fe_roll_3d.md (session 10, about 15 min for DP):
    ``--soil frictional --law dp --geometry 3d --solver explicit --strain finite --mass-safety 3
    --contact-multiplier 3 --explicit-steps 2000``."""
    try:
        from dataclasses import replace

        from ..fe.soil.explicit import ExplicitSettings
        from ..fe.soil.indentation import IndentationInput, run_indentation, run_indentation_3d, thesis_soil

        soil = thesis_soil(kind, diameter=diameter, law=_law_name(law), match=match)
        if rounding is not None:
            from ..fe.soil.rounded import MCRounding

            if law != "mc":
                raise ParameterError("--rounding", rounding, "only with --law mc (it rounds the Mohr-Coulomb "
                                     "surface)")
            soil = replace(soil, rounding=MCRounding(rounding))
        settings = ExplicitSettings()
        if explicit_steps is not None:
            settings = replace(settings, steps_per_increment=explicit_steps)
        if relax_tol is not None:
            settings = replace(settings, relax_tol=relax_tol)
        if mass_safety is not None:
            settings = replace(settings, mass_safety=mass_safety)
        inp = IndentationInput(soil, diameter=diameter, width=width, max_sinkage_ratio=max_sinkage_ratio,
                               increments=increments, friction=friction, refinement=refinement,
                               contact_multiplier=contact_multiplier, solver=solver, explicit=settings,
                               strain=strain)
        run = run_indentation_3d if geometry == "3d" else run_indentation
        res = run(inp, progress=stderr_progress(increments, "indentation increments"))
    except TerramechError as exc:
        fail(exc)
    cols = {"sinkage_ratio": res.sinkage_ratio, "load_ratio": res.load_ratio, "sinkage_m": res.sinkage,
            "force_N": res.force}
    meta = {"soil": soil.name, "law": _law_name(law), "geometry": geometry, "elements": res.elements,
            "nodes": res.nodes, "dofs": res.dofs, "wall_time_s": res.wall_time, "cpu_time_s": res.cpu_time,
            "cutbacks": res.cutbacks, "stalled_solves": res.stalled_solves, "solver": solver, "strain": strain,
            "rounding_deg": None if rounding is None else math.degrees(rounding)}
    if res.explicit is not None:
        e = res.explicit
        meta.update(explicit_steps=e.steps, steps_per_increment=settings.steps_per_increment,
                    mass_safety=settings.mass_safety,
                    max_out_of_balance_ratio=max(e.ratios), max_kinetic_energy_ratio=max(e.kinetic_ratios))
    emit_table(cols, csv_path=csv_path, as_json=as_json, meta=meta)
    if plot_path:
        _plot(plot_path, res.sinkage_ratio, res.load_ratio, "s/d", "Q/(ρ g b d²)",
              f"rigid wheel indentation ({geometry}), {soil.name}, {res.elements} elements")

