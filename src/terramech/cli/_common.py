"""Shared pieces of the commands: quantities with units, and table output as text, CSV, JSON and figures."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import click
import numpy as np

from ..errors import TerramechError
from ..tables import to_jsonable, write_csv  # noqa: F401  (re-exported for the commands)
from ..units import parse_quantity


class Quantity(click.ParamType):
    """A click parameter that accepts ``0.15``, ``15cm``, ``4kN``, ``30deg`` and returns SI floats."""

    def __init__(self, kind: str, default_unit: str | None = None) -> None:
        self.kind, self.default_unit = kind, default_unit
        self.name = kind

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> float:
        if isinstance(value, float):
            return value
        try:
            return parse_quantity(value, self.kind, self.default_unit)
        except TerramechError as exc:
            self.fail(str(exc), param, ctx)


class Range(click.ParamType):
    """``FROM:TO:STEP`` (inclusive of TO within rounding) or a single value, as a NumPy array."""

    name = "range"

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> np.ndarray:
        if isinstance(value, np.ndarray):
            return value
        parts = str(value).split(":")
        try:
            nums = [float(p) for p in parts]
        except ValueError:
            self.fail(f"{value!r} is not a number or FROM:TO:STEP", param, ctx)
        if len(nums) == 1:
            return np.array(nums)
        if len(nums) != 3 or nums[2] == 0 or (nums[1] - nums[0]) / nums[2] < 0:
            self.fail(f"{value!r}: expected FROM:TO:STEP with a step that goes from FROM towards TO", param, ctx)
        start, stop, step = nums
        count = int(np.floor((stop - start) / step + 1e-9)) + 1
        return start + step * np.arange(count)


def output_options(func: Callable) -> Callable:
    """Add ``--csv F``, ``--plot F`` and ``--json`` to a command."""
    func = click.option("--json", "as_json", is_flag=True, help="Print one JSON object (column → values).")(func)
    func = click.option("--plot", "plot_path", type=click.Path(dir_okay=False, path_type=Path),
                        help="Write a figure (PNG, PDF, SVG by extension).")(func)
    func = click.option("--csv", "csv_path", type=click.Path(dir_okay=False, path_type=Path),
                        help="Write the table as CSV (header = column names with units).")(func)
    return func


def emit_table(
    columns: Mapping[str, Sequence[float]],
    *,
    csv_path: Path | None = None,
    as_json: bool = False,
    meta: Mapping[str, Any] | None = None,
    max_rows: int = 25,
) -> None:
    """Print a table (or JSON) to stdout and write CSV if asked.

    ``--json`` prints exactly one JSON object whose keys are the column names; ``meta`` (soil, options) goes
    under the key ``"meta"`` when given.
    """
    if csv_path is not None:
        write_csv(csv_path, columns)
    if as_json:
        obj = {k: to_jsonable(np.asarray(v)) for k, v in columns.items()}
        if meta:
            obj["meta"] = to_jsonable(dict(meta))
        click.echo(json.dumps(obj))
        return
    if meta:
        for k, v in meta.items():
            click.echo(f"# {k}: {v}")
    names = list(columns)
    arrays = [np.asarray(columns[n]) for n in names]
    widths = [max(len(n), 12) for n in names]
    click.echo("  ".join(n.rjust(w) for n, w in zip(names, widths)))
    count = len(arrays[0]) if arrays else 0
    index = range(count) if count <= max_rows else list(range(max_rows // 2)) + [-1] + list(
        range(count - max_rows // 2, count))
    for i in index:
        if i == -1:
            click.echo("  ".join("...".rjust(w) for w in widths))
            continue
        cells = [(f"{a[i]:.6g}" if np.issubdtype(a.dtype, np.number) else str(a[i])) for a in arrays]
        click.echo("  ".join(c.rjust(w) for c, w in zip(cells, widths)))
    if csv_path is not None:
        click.echo(f"wrote {csv_path}", err=True)


def fail(exc: Exception) -> None:
    """Turn a terramech error into a clean command-line error (exit code 2, no traceback)."""
    raise click.UsageError(str(exc))


def save_figure(fig: Any, path: Path) -> None:
    """Save a matplotlib figure, creating the folder, and say where it went."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=150, bbox_inches="tight")
    click.echo(f"wrote {path}", err=True)


def stderr_progress(total: int, label: str) -> Callable[[int], None]:
    """A tiny progress callback printing ``label: k/total`` to stderr (used by long runs)."""

    def report(k: int) -> None:
        sys.stderr.write(f"\r{label}: {k}/{total}")
        if k >= total:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return report
