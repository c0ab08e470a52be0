"""``terramech soils``: list the soil database."""

from __future__ import annotations

import math

import click

from ..soil import Soil, list_soils
from ._common import emit_table


@click.command()
@click.option("--kind", type=click.Choice(["invariant", "bekker"]), help="Only one kind of soil.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")
def soils(kind: str | None, as_json: bool) -> None:
    """List the built-in soils (thesis Table 6.1 invariant soils, Wong Table 2.3 Bekker terrains)."""
    rows = list_soils(kind)
    cols: dict[str, list] = {"name": [], "kind": [], "cohesion_kPa": [], "friction_angle_deg": [],
                             "density_kg_m3": [], "hardpan_depth_m": [], "n": [], "kc_kN_m": [], "kphi_kN_m": [],
                             "source": [], "note": []}
    nan = float("nan") if not as_json else None
    for r in rows:
        s = r.soil
        cols["name"].append(r.name)
        cols["kind"].append(r.kind)
        cols["cohesion_kPa"].append(s.cohesion / 1e3)
        cols["friction_angle_deg"].append(round(math.degrees(s.friction_angle), 3))
        cols["density_kg_m3"].append(s.density)
        invariant = isinstance(s, Soil)
        cols["hardpan_depth_m"].append(s.hardpan_depth if invariant else nan)
        cols["n"].append(nan if invariant else s.n)
        cols["kc_kN_m"].append(nan if invariant else s.kc / 1e3)
        cols["kphi_kN_m"].append(nan if invariant else s.kphi / 1e3)
        cols["source"].append(r.source)
        cols["note"].append(r.note)
    if as_json:
        emit_table(cols, as_json=True)
        return
    header = f"{'name':32s} {'kind':9s} {'c kPa':>7s} {'phi deg':>7s} {'rho':>6s} {'H m':>5s} {'n':>5s} " \
             f"{'kc':>8s} {'kphi':>8s}  note"
    click.echo(header)
    for i, name in enumerate(cols["name"]):
        def fmt(key: str, spec: str) -> str:
            v = cols[key][i]
            return format(v, spec) if not (isinstance(v, float) and math.isnan(v)) else " " * len(format(0.0, spec))
        click.echo(f"{name:32s} {cols['kind'][i]:9s} {fmt('cohesion_kPa', '7.2f')} {fmt('friction_angle_deg', '7.1f')}"
                   f" {fmt('density_kg_m3', '6.0f')} {fmt('hardpan_depth_m', '5.2f')} {fmt('n', '5.2f')}"
                   f" {fmt('kc_kN_m', '8.2f')} {fmt('kphi_kN_m', '8.1f')}  {cols['note'][i]}")
    click.echo("\nkc in kN/m^(n+1), kphi in kN/m^(n+2); sources: thesis Table 6.1, Wong (2001) Table 2.3.")
