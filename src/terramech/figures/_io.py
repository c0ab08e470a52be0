"""Writing a figure: a PNG with a CSV of the plotted data beside it."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..tables import write_csv  # noqa: E402


def new_figure(title: str, xlabel: str, ylabel: str, size: tuple[float, float] = (6.4, 4.4)):
    """A figure and axes with the project's labelling (title, axis labels with units, grid)."""
    fig, ax = plt.subplots(figsize=size)
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    return fig, ax


def save(fig, columns: Mapping[str, Sequence[float]], out_dir: Path, name: str) -> tuple[Path, Path]:
    """Save ``fig`` as ``out_dir/name.png`` and ``columns`` as ``out_dir/name.csv``; close the figure."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    png, csv_path = out_dir / f"{name}.png", out_dir / f"{name}.csv"
    fig.savefig(png, dpi=150, bbox_inches="tight")
    plt.close(fig)
    write_csv(csv_path, columns)
    return png, csv_path
