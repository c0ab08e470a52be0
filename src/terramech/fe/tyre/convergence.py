"""Mesh convergence of the 16 Table 4.2 frequencies (design note: "a mesh-convergence option")."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from .identify import matched_frequencies, table_4_2
from .model import TyreModel
from .modal import modal_analysis


@dataclass(frozen=True)
class ConvergenceResult:
    """Matched Table 4.2 frequencies [Hz] for each mesh (rows) and the change between the two finest [-]."""

    meshes: tuple[tuple[int, int], ...]  #: (n_meridional, n_tread) per level
    frequencies: np.ndarray  #: (n_meshes, 16)
    wall_times: tuple[float, ...]  #: ccx wall time per mesh [s]

    @property
    def finest_change(self) -> np.ndarray:
        """|f_finest / f_second_finest − 1| per target row."""
        return np.abs(self.frequencies[-1] / self.frequencies[-2] - 1.0)


def mesh_convergence(model: TyreModel, pressure: float, run_dir: Path | str,
                     meshes: Sequence[tuple[int, int]] = ((24, 1), (48, 2), (96, 4)), workers: int = 1,
                     pressure_load: str = "follower") -> ConvergenceResult:
    """Run the modal analysis on each (n_meridional, n_tread) mesh and match the 16 Table 4.2 modes."""
    targets = table_4_2()
    rows, times = [], []
    for n_mer, n_tr in meshes:
        m = model.with_mesh(n_meridional=n_mer, n_tread=n_tr)
        res = modal_analysis(m, pressure, Path(run_dir) / f"mesh_{n_mer}x{n_tr}", diameters=targets.diameters,
                             workers=workers, pressure_load=pressure_load)
        rows.append(matched_frequencies(res, targets))
        times.append(res.wall_time)
    return ConvergenceResult(meshes=tuple(meshes), frequencies=np.array(rows), wall_times=tuple(times))
