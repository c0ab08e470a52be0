"""``terramech fe tyre …``: the CalculiX tyre (design note tyre cases 1–3; thesis ch. 4).

footprint        deflection and contact area against load on a rigid plane (Figs 5.3–5.5)
modal            inflate, then the first 16 frequencies with [c, m] labels (thesis Table 4.2 layout)
identify         SLSQP identification of belt area, carcass area and C10 against Table 4.2
pressure-sweep   frequencies against inflation pressure (thesis Fig 4.6)
"""

from __future__ import annotations

import sys
from pathlib import Path

import click
import numpy as np

from ..errors import TerramechError
from ._common import Quantity, Range, emit_table, fail, output_options, save_figure


def _model(belt_area: float | None, carcass_area: float | None, c10: float | None, n_meridional: int,
           n_tread: int, sector_deg: float):
    from ..fe.tyre.model import TyreModel

    ctx = click.get_current_context(silent=True)
    align = bool(ctx.meta.get("align_zones", True)) if ctx else True
    model = TyreModel().with_mesh(n_meridional=n_meridional, n_tread=n_tread,
                                  sector_angle=float(np.radians(sector_deg)), align_zones=align)
    changes = {k: v for k, v in (("belt_area", belt_area), ("carcass_area", carcass_area), ("c10", c10))
               if v is not None}
    return model.with_materials(**changes) if changes else model


def model_options(func):
    """Options shared by the tyre commands: design variables and mesh density."""
    for opt in reversed([
        click.option("--belt-area", type=float, help="Belt rebar area [m^2] (default: thesis Table 4.2 optimised)."),
        click.option("--carcass-area", type=float, help="Carcass rebar area [m^2] (default: Table 4.2 optimised)."),
        click.option("--c10", type=Quantity("pressure"), help="Mooney-Rivlin C10 (default 1MPa)."),
        click.option("--n-meridional", type=int, default=48, show_default=True,
                     help="Elements along the carcass line, bead to bead (even)."),
        click.option("--n-tread", type=int, default=2, show_default=True, help="Element rows in the tread."),
        click.option("--sector-deg", type=float, default=2.0, show_default=True,
                     help="Cyclic sector angle [deg] (360/N)."),
        click.option("--align-zones/--no-align-zones", default=True, show_default=True, expose_value=False,
                     callback=lambda ctx, param, value: ctx.meta.__setitem__("align_zones", value),
                     help="Stations at the belt edges and the clamp radius (mesh-converged: 0.52 % max change of "
                          "the 16 frequencies between 48x2 and 96x4)."),
        click.option("--workers", type=click.IntRange(1, 2), default=1, show_default=True,
                     help="Parallel ccx jobs (at most 2 on shared machines)."),
        click.option("--run-dir", type=click.Path(file_okay=False, path_type=Path), default=Path("out/tyre"),
                     show_default=True, help="Folder for the ccx decks, logs and results."),
    ]):
        func = opt(func)
    return func


def _progress(label: str, total: int):
    def report(k: int) -> None:
        sys.stderr.write(f"\r{label}: {k}/{total} nodal diameters")
        if k >= total:
            sys.stderr.write("\n")
        sys.stderr.flush()
    return report


@click.group()
def tyre() -> None:
    """CalculiX P235/75R17 tyre: modal analysis, identification, pressure sweep (needs `ccx`)."""


@tyre.command()
@model_options
@click.option("--pressure", type=Quantity("pressure"), default="240kPa", show_default=True,
              help="Inflation pressure.")
@click.option("--diameters", type=int, default=5, show_default=True, help="Nodal diameters 0..N-1.")
@click.option("--pressure-load", type=click.Choice(["follower", "nodal"]), default="follower", show_default=True,
              help="Inflation as a follower pressure (load stiffness in the frequency step) or as fixed nodal "
                   "forces (see terramech.fe.tyre.deck).")
@click.option("--convergence", is_flag=True,
              help="Mesh convergence instead: the 16 Table 4.2 modes on n_meridional x n_tread = N/2 x T/2 (at "
                   "least 1), N x T and 2N x 2T.")
@output_options
def modal(belt_area, carcass_area, c10, n_meridional, n_tread, sector_deg, workers, run_dir, pressure, diameters,
          pressure_load, convergence, csv_path, plot_path, as_json) -> None:
    """First 16 natural frequencies of the inflated tyre, fixed spindle, with [c, m] labels."""
    from ..fe.tyre.identify import matched_frequencies, objective, table_4_2
    from ..fe.tyre.modal import modal_analysis

    if convergence:
        _convergence(belt_area, carcass_area, c10, n_meridional, n_tread, sector_deg, workers, run_dir, pressure,
                     pressure_load, csv_path, as_json)
        return
    try:
        model = _model(belt_area, carcass_area, c10, n_meridional, n_tread, sector_deg)
        res = modal_analysis(model, pressure, run_dir, diameters=range(diameters), workers=workers,
                             progress=_progress("modal", diameters), pressure_load=pressure_load)
        first = res.first(16)
        targets = table_4_2()
        matched = matched_frequencies(res, targets)
    except TerramechError as exc:
        fail(exc)
    cols = {"root": list(range(1, 17)), "frequency_Hz": [md.frequency for md in first],
            "label": [md.label for md in first], "family": [md.family for md in first],
            "table_4_2_label": [f"[{c},{m}]" for c, m in zip(targets.c, targets.m)],
            "matched_frequency_Hz": matched, "target_Hz": targets.frequency}
    emit_table(cols, csv_path=csv_path, as_json=as_json,
               meta={"pressure_Pa": pressure, "objective_Hz (thesis Eq 4.2)": round(objective(matched, targets), 3),
                     "ccx_wall_time_s": round(res.wall_time, 1), "run_dir": str(run_dir)})
    if plot_path:
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 4))
        k = np.arange(1, 17)
        ax.plot(k, matched, "o", label="this model (matched by label)")
        ax.plot(k, targets.frequency, "x", label="Wheeler et al. (2005), thesis Table 4.2")
        ax.set_xticks(k, [f"[{c},{m}]" for c, m in zip(targets.c, targets.m)], rotation=90)
        ax.set_ylabel("frequency [Hz]")
        ax.legend()
        save_figure(fig, plot_path)


def _convergence(belt_area, carcass_area, c10, n_meridional, n_tread, sector_deg, workers, run_dir, pressure,
                 pressure_load, csv_path, as_json) -> None:
    from ..fe.tyre.convergence import mesh_convergence
    from ..fe.tyre.identify import table_4_2

    meshes = ((max(n_meridional // 2 // 2 * 2, 8), max(n_tread // 2, 1)), (n_meridional, n_tread),
              (2 * n_meridional, 2 * n_tread))
    try:
        model = _model(belt_area, carcass_area, c10, n_meridional, n_tread, sector_deg)
        click.echo(f"mesh convergence on {meshes} (n_meridional, n_tread)", err=True)
        res = mesh_convergence(model, pressure, run_dir, meshes=meshes, workers=workers, pressure_load=pressure_load)
    except TerramechError as exc:
        fail(exc)
    targets = table_4_2()
    cols: dict[str, list] = {"mode": [f"f{k + 1} [{c},{m}] {f}" for k, (c, m, f) in
                                      enumerate(zip(targets.c, targets.m, targets.family))]}
    for (n_mer, n_tr), row in zip(res.meshes, res.frequencies):
        cols[f"mesh_{n_mer}x{n_tr}_Hz"] = list(row)
    cols["finest_change_percent"] = list(100 * res.finest_change)
    emit_table(cols, csv_path=csv_path, as_json=as_json, max_rows=20,
               meta={"max change between the two finest meshes [%]": round(100 * float(res.finest_change.max()), 3),
                     "ccx wall time per mesh [s]": [round(t, 1) for t in res.wall_times]})


@tyre.command()
@model_options
@click.option("--pressure", type=Quantity("pressure"), default="240kPa", show_default=True)
@click.option("--max-evaluations", type=int, default=40, show_default=True)
@output_options
def identify(belt_area, carcass_area, c10, n_meridional, n_tread, sector_deg, workers, run_dir, pressure,
             max_evaluations, csv_path, plot_path, as_json) -> None:
    """SLSQP identification of (belt area, carcass area, C10) against thesis Table 4.2 (start: its initial model)."""
    from ..fe.tyre import identify as ident

    x0 = tuple(v if v is not None else d for v, d in zip((belt_area, carcass_area, c10), ident.THESIS_INITIAL))

    def report(ev) -> None:
        click.echo(f"evaluation {ev.index + 1}: objective {ev.objective:.3f} Hz (A_belt {ev.belt_area:.4g} m2, "
                   f"A_carcass {ev.carcass_area:.4g} m2, C10 {ev.c10:.4g} Pa, {ev.wall_time:.1f} s)", err=True)

    try:
        model = _model(None, None, None, n_meridional, n_tread, sector_deg)
        res = ident.identify(model, run_dir, pressure=pressure, x0=x0, max_evaluations=max_evaluations,
                             workers=workers, progress=report)
    except TerramechError as exc:
        fail(exc)
    (run_dir / "identification.json").write_text(ident.result_json(res))
    emit_table(res.table(), csv_path=csv_path, as_json=as_json,
               meta={"message": res.message, "evaluations": len(res.history), "wall_time_s": round(res.wall_time, 1),
                     "log": str(run_dir / "evaluations.csv")}, max_rows=40)
    if plot_path:
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot([e.index + 1 for e in res.history], [e.objective for e in res.history], "o-")
        ax.axhline(8.59, ls="--", color="k", label="thesis optimum 8.59 Hz")
        ax.set_xlabel("objective evaluation")
        ax.set_ylabel("objective, thesis Eq 4.2 [Hz]")
        ax.legend()
        save_figure(fig, plot_path)


@tyre.command("pressure-sweep")
@model_options
@click.option("--pressures", type=Range(), default="100e3:300e3:50e3", show_default=True,
              help="Inflation pressures [Pa], FROM:TO:STEP.")
@output_options
def pressure_sweep(belt_area, carcass_area, c10, n_meridional, n_tread, sector_deg, workers, run_dir, pressures,
                   csv_path, plot_path, as_json) -> None:
    """Frequencies of the Table 4.2 modes against inflation pressure (thesis Fig 4.6)."""
    from ..fe.tyre.identify import matched_frequencies, table_4_2
    from ..fe.tyre.modal import modal_analysis

    targets = table_4_2()
    rows = np.unique(np.stack([targets.c, targets.m]).T, axis=0, return_index=True)[1]
    rows = sorted(set(int(r) for r in rows) | {0, 1})
    cols: dict[str, list] = {"pressure_kPa": list(np.asarray(pressures) / 1e3)}
    try:
        model = _model(belt_area, carcass_area, c10, n_meridional, n_tread, sector_deg)
        results = []
        for k, p in enumerate(pressures):
            click.echo(f"pressure {p / 1e3:g} kPa ({k + 1}/{len(pressures)})", err=True)
            res = modal_analysis(model, float(p), run_dir / f"p{p / 1e3:g}kPa", diameters=targets.diameters,
                                 workers=workers)
            results.append(matched_frequencies(res, targets))
    except TerramechError as exc:
        fail(exc)
    arr = np.array(results)
    for r in rows:
        cols[f"[{targets.c[r]},{targets.m[r]}]_{targets.family[r]}_Hz"] = list(arr[:, r])
    emit_table(cols, csv_path=csv_path, as_json=as_json, meta={"run_dir": str(run_dir)})
    if plot_path:
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 4))
        for name, values in cols.items():
            if name != "pressure_kPa":
                ax.plot(cols["pressure_kPa"], values, "o-", label=name.replace("_Hz", ""))
        ax.set_xlabel("inflation pressure [kPa]")
        ax.set_ylabel("frequency [Hz]")
        ax.legend(fontsize=7)
        save_figure(fig, plot_path)


def _floats(text: str) -> list[float]:
    try:
        return [float(v) for v in str(text).split(",") if v.strip()]
    except ValueError:
        raise click.BadParameter(f"{text!r}: expected comma-separated numbers") from None


@tyre.command()
@model_options
@click.option("--pressures", default="160e3,200e3,242e3", show_default=True,
              help="Inflation pressures [Pa], comma-separated.")
@click.option("--belt-angles", default="", help="Belt angles [deg] for the belt-angle study (e.g. 18,20,22), "
              "run at --belt-study-pressure.")
@click.option("--belt-study-pressure", type=Quantity("pressure"), default="160kPa", show_default=True)
@click.option("--travel", type=Quantity("length"), default="6cm", show_default=True,
              help="Plane travel (must reach the largest load wanted, 7 kN).")
@click.option("--increments", type=int, default=20, show_default=True)
@click.option("--n-contact", type=int, default=12, show_default=True, help="Elements in the 30° contact zone.")
@click.option("--n-rest", type=int, default=8, show_default=True, help="Elements over the rest of the half circle.")
@click.option("--reuse", is_flag=True, help="Read runs kept in --run-dir made from the same deck instead of "
              "running ccx again.")
@click.option("--data-out", type=click.Path(dir_okay=False, path_type=Path),
              help="Write the Cz(pressure, load) table here (the package ships "
                   "src/terramech/wheel/data/p235_75r17_cz.csv).")
@output_options
def footprint(belt_area, carcass_area, c10, n_meridional, n_tread, sector_deg, workers, run_dir, pressures,
              belt_angles, belt_study_pressure, travel, increments, n_contact, n_rest, reuse, data_out, csv_path,
              plot_path, as_json) -> None:
    """Footprint on a rigid plane: deflection and contact area against load (thesis Figs 5.3–5.5)."""
    from concurrent.futures import ProcessPoolExecutor

    from ..fe.tyre.footprint import FootprintJob, run_footprint, write_stiffness_table

    try:
        model = _model(belt_area, carcass_area, c10, n_meridional, n_tread, sector_deg)
        cases = [(p, None) for p in _floats(pressures)]
        cases += [(belt_study_pressure, a) for a in _floats(belt_angles)]
        jobs, folders = [], []
        for p, angle in cases:
            m = model if angle is None else model.with_materials(belt_angle=float(np.radians(angle)))
            jobs.append(FootprintJob(m, float(p), travel=travel, increments=increments, n_contact=n_contact,
                                     n_rest=n_rest))
            folders.append(str(run_dir / (f"p{p / 1e3:g}kPa" + ("" if angle is None else f"_belt{angle:g}deg"))))
        results = []
        with ProcessPoolExecutor(max_workers=workers) as pool:
            futures = [pool.submit(run_footprint, j, f, 1800.0, True, reuse) for j, f in zip(jobs, folders)]
            for k, fut in enumerate(futures):
                results.append(fut.result())
                r = results[-1]
                state = "done" if r.complete else f"STOPPED EARLY by ccx at {r.load.max():.0f} N (partial)"
                click.echo(f"footprint {k + 1}/{len(jobs)} {state} ({folders[k]}, {r.wall_time:.0f} s)", err=True)
    except TerramechError as exc:
        fail(exc)
    cols: dict[str, list] = {"pressure_kPa": [], "belt_angle_deg": [], "load_N": [], "deflection_cm": [],
                             "contact_area_cm2": [], "run_complete": []}
    for (p, angle), res, job in zip(cases, results, jobs):
        for w, d, a in zip(res.load, res.deflection, res.contact_area):
            cols["run_complete"].append(int(res.complete))
            cols["pressure_kPa"].append(p / 1e3)
            cols["belt_angle_deg"].append(float(np.degrees(job.model.materials.belt_angle)))
            cols["load_N"].append(w)
            cols["deflection_cm"].append(d * 100)
            cols["contact_area_cm2"].append(a * 1e4)
    plain = [r for (p, a), r in zip(cases, results) if a is None and r.complete]
    meta = {}
    for (p, angle), r, job in zip(cases, results, jobs):
        tag = f"{r.pressure / 1e3:g} kPa, belt ±{np.degrees(job.model.materials.belt_angle):g}°"
        for w in (3e3, 5e3, 7e3):
            if r.load.max() >= w:
                meta[f"deflection at {w / 1e3:g} kN, {tag} [cm]"] = round(r.deflection_at(w) * 100, 3)
    meta["thesis §5.2.1"] = "2.23 cm at 242 kPa, 5 kN; 2.91 cm at 200 kPa"
    if data_out is not None and plain:
        mat, sec = model.materials, model.section
        turnup = "none" if sec.turnup_radius is None else f"r {sec.turnup_radius:g} m"
        write_stiffness_table(plain, data_out, source=(
            f"terramech fe tyre footprint, CalculiX 2.20; mesh {n_meridional}x{n_tread}, {n_contact}+{n_rest} "
            f"circumferential, {increments} increments; sidewall {sec.sidewall_thickness * 1e3:g} mm, carcass "
            f"turn-up {turnup}; A_belt {mat.belt_area:.4g} m2, A_carcass {mat.carcass_area:.4g} m2, "
            f"C10 {mat.c10:.4g} Pa (long-term)"))
        click.echo(f"wrote {data_out}", err=True)
    emit_table(cols, csv_path=csv_path, as_json=as_json, meta=meta, max_rows=60)
    if plot_path:
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        for (p, angle), r in zip(cases, results):
            lab = f"{p / 1e3:g} kPa" + ("" if angle is None else f", belt ±{angle:g}°")
            axes[0].plot(r.load / 1e3, r.deflection * 100, "o-", ms=3, label=lab)
            axes[1].plot(r.load / 1e3, r.contact_area * 1e4, "o-", ms=3, label=lab)
        axes[0].plot([5], [2.23], "k*", ms=10, label="thesis: 242 kPa, 5 kN")
        axes[0].set_xlabel("vertical load [kN]")
        axes[0].set_ylabel("deflection [cm]")
        axes[1].set_xlabel("vertical load [kN]")
        axes[1].set_ylabel("contact area [cm²]")
        for ax in axes:
            ax.legend(fontsize=7)
        save_figure(fig, plot_path)
