"""``terramech mc2dp`` and ``terramech dp2mc``: Mohr-Coulomb ↔ Drucker-Prager matching (thesis §3.3)."""

from __future__ import annotations

import math
from pathlib import Path

import click

from ..errors import TerramechError
from ..soil.matching import MATCHES, dp_to_mc, mc_to_dp
from ._common import Quantity, emit_table, fail

_MATCH_CHOICE = click.Choice(sorted(MATCHES) + ["all"])
_CONVENTION = ("Abaqus linear Drucker-Prager, K = 1: F = q - p*tan(beta) - d, q Mises stress, p mean pressure "
               "(compression positive); sqrt(J2) = alpha*I1 + k with I1 = 3p, alpha = tan(beta)/(3*sqrt(3)), "
               "k = d/sqrt(3)")


def _selected(match: str) -> list[str]:
    return sorted(MATCHES) if match == "all" else [match]


def _run_all(names: list[str], compute) -> list:
    """Compute each match; with several, a match that refuses the input is reported and skipped."""
    results = []
    for name in names:
        try:
            results.append((name, compute(name)))
        except TerramechError as exc:
            if len(names) == 1:
                fail(exc)
            click.echo(f"skipped {name}: {exc}", err=True)
    return results


@click.command()
@click.option("--cohesion", "-c", type=Quantity("pressure"), required=True, help="MC cohesion (10kPa; bare: Pa).")
@click.option("--friction-angle", "--phi", "friction_angle", type=Quantity("angle", "deg"), required=True,
              help="MC friction angle (30deg; bare: degrees).")
@click.option("--dilation-angle", "--psi", "dilation_angle", type=Quantity("angle", "deg"), default=None,
              help="MC dilation angle (bare: degrees); default phi for plane_strain_associated, else 0.")
@click.option("--match", "match", type=_MATCH_CHOICE, default="thesis", show_default=True,
              help="Which match (thesis Eq 3.12-3.13, or a standard one); 'all' prints every match.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object (column → values).")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path),
              help="Also write the table as CSV.")
def mc2dp(cohesion: float, friction_angle: float, dilation_angle: float | None, match: str, as_json: bool,
          csv_path: Path | None) -> None:
    """Drucker-Prager parameters (beta, d, K) matching a Mohr-Coulomb soil (c, phi)."""

    def compute(name: str):
        psi = None if name in ("plane_strain_associated", "plane_strain_nonassociated") and match == "all" \
            else dilation_angle
        return mc_to_dp(cohesion, friction_angle, name, dilation_angle=psi)

    rows = _run_all(_selected(match), compute)
    columns = {
        "match": [n for n, _ in rows],
        "beta_deg": [math.degrees(dp.beta) for _, dp in rows],
        "d_kPa": [dp.d / 1e3 for _, dp in rows],
        "K": [dp.K for _, dp in rows],
        "dilation_angle_deg": [math.degrees(dp.dilation_angle) for _, dp in rows],
        "alpha": [float(dp.alpha) for _, dp in rows],
        "k_kPa": [float(dp.k) / 1e3 for _, dp in rows],
    }
    meta = {"cohesion_kPa": cohesion / 1e3, "friction_angle_deg": round(math.degrees(friction_angle), 12),
            "convention": _CONVENTION}
    emit_table(columns, csv_path=csv_path, as_json=as_json, meta=meta)


@click.command()
@click.option("--beta", type=Quantity("angle", "deg"), required=True, help="DP friction angle (50deg; bare: deg).")
@click.option("--d", "d", type=Quantity("pressure"), required=True, help="DP cohesion d (20kPa; bare: Pa).")
@click.option("--dilation-angle", "--psi", "dilation_angle", type=Quantity("angle", "deg"), default=None,
              help="DP dilation angle (bare: degrees); default beta for plane_strain_associated, else 0.")
@click.option("--match", "match", type=_MATCH_CHOICE, default="thesis", show_default=True,
              help="Which match to invert; 'all' prints every match that admits this beta.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object (column → values).")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path),
              help="Also write the table as CSV.")
def dp2mc(beta: float, d: float, dilation_angle: float | None, match: str, as_json: bool,
          csv_path: Path | None) -> None:
    """Mohr-Coulomb parameters (c, phi, psi) of a Drucker-Prager model (beta, d), K = 1."""

    def compute(name: str):
        psi = None if name in ("plane_strain_associated", "plane_strain_nonassociated") and match == "all" \
            else dilation_angle
        return dp_to_mc(beta, d, name, dilation_angle=psi)

    rows = _run_all(_selected(match), compute)
    columns = {
        "match": [n for n, _ in rows],
        "cohesion_kPa": [mc.cohesion / 1e3 for _, mc in rows],
        "friction_angle_deg": [math.degrees(mc.friction_angle) for _, mc in rows],
        "dilation_angle_deg": [math.degrees(mc.dilation_angle) for _, mc in rows],
    }
    meta = {"beta_deg": round(math.degrees(beta), 12), "d_kPa": d / 1e3, "convention": _CONVENTION}
    emit_table(columns, csv_path=csv_path, as_json=as_json, meta=meta)
