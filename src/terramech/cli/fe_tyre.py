"""``terramech fe tyre …``: the CalculiX tyre (design note tyre cases 1–3; thesis ch. 4).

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

    model = TyreModel().with_mesh(n_meridional=n_meridional, n_tread=n_tread, sector_angle=float(np.radians(sector_deg)))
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
@output_options
def modal(belt_area, carcass_area, c10, n_meridional, n_tread, sector_deg, workers, run_dir, pressure, diameters,
          csv_path, plot_path, as_json) -> None:
    """First 16 natural frequencies of the inflated tyre, fixed spindle, with [c, m] labels."""
    from ..fe.tyre.identify import matched_frequencies, objective, table_4_2
    from ..fe.tyre.modal import modal_analysis

    try:
        model = _model(belt_area, carcass_area, c10, n_meridional, n_tread, sector_deg)
        res = modal_analysis(model, pressure, run_dir, diameters=range(diameters), workers=workers,
                             progress=_progress("modal", diameters))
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
