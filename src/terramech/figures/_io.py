"""The project's figure style (Agg backend: figures are written to files, never shown)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def new_figure(title: str, xlabel: str, ylabel: str, size: tuple[float, float] = (6.4, 4.4)):
    """A figure and axes with the project's labelling (title, axis labels with units, grid)."""
    fig, ax = plt.subplots(figsize=size)
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    return fig, ax
