"""``terramech figures``: regenerate the analytic figures of thesis chapter 6 (PNG with CSV beside each)."""

from __future__ import annotations

from pathlib import Path

import click

from ..errors import TerramechError
from ._common import fail


@click.command()
@click.option("--out", "out_dir", type=click.Path(file_okay=False, path_type=Path), default=Path("out/figures"),
              show_default=True, help="Folder for fig_6_15.png, fig_6_15.csv, ...")
@click.option("--only", help="Comma-separated figure numbers (e.g. 6.15,6.29); default: all.")
@click.option("--plate", type=click.Choice(["segment", "patch"]), default="segment", show_default=True,
              help="Plate mode of the wheel model (design note §5.2).")
@click.option("--segments", type=click.IntRange(min=2), default=1000, show_default=True)
def figures(out_dir: Path, only: str | None, plate: str, segments: int) -> None:
    """Regenerate thesis Figs 6.5-6.7, 6.9, 6.15-6.21, 6.23, 6.24, 6.26, 6.27, 6.29 as PNG + CSV."""
    from ..figures import FIGURES, generate

    numbers = [n.strip() for n in only.split(",")] if only else list(FIGURES)
    try:
        paths = generate(out_dir, numbers, plate=plate, segments=segments)
    except TerramechError as exc:
        fail(exc)
        return
    for path in paths:
        click.echo(str(path))
