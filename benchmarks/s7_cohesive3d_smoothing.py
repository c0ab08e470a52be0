"""3D cohesive indentation (docs/fe_roll_3d.md "Validation 2") with a chosen volumetric smoothing, against the
felupe 3D quarter-model curve of that section (issue 6, session 7: does the cell smoothing lock in 3D?).

Usage: ``PYTHONPATH=src python benchmarks/s7_cohesive3d_smoothing.py SMOOTHING [CELLS] [LATERAL]``; prints one JSON
line: the MPM curve at the felupe sinkages, the ratios and their mean over s/d 0.02-0.1.
"""
from __future__ import annotations

import json
import sys
import time
from dataclasses import replace

import numpy as np

from terramech.fe.roll.cases3d import IndentationCase3D, run_indentation_3d

#: felupe 3D quarter model, level 0, Q/(ρgbd²) at s/d 0.005 … 0.1 (docs/fe_roll_3d.md, "Validation 2").
FELUPE = np.array([1.117, 1.419, 1.950, 2.062, 2.902, 2.997, 3.033, 3.285, 3.622, 3.652,
                   3.670, 3.925, 4.374, 4.470, 4.478, 4.480, 4.479, 4.476, 4.471, 4.636])
SD = 0.005 * np.arange(1, 21)


def main(smoothing: str, cells: int = 8, lateral: int = 1) -> dict:
    cpu0 = time.process_time()
    base = IndentationCase3D(cells_per_diameter=cells, lateral_refinement=lateral)  # Validation 2's controls
    case = replace(base, controls=replace(base.controls, smoothing=smoothing))
    res = run_indentation_3d(case)
    q = np.interp(SD, res.sinkage_ratio, res.load_ratio)
    ratio = q / FELUPE
    use = SD >= 0.02 - 1e-12
    return {"smoothing": smoothing, "cells_per_diameter": cells, "lateral_refinement": lateral,
            "mpm_at_felupe_sd": [round(float(v), 3) for v in q], "ratio": [round(float(v), 3) for v in ratio],
            "mean_ratio_0.02_0.1": round(float(np.mean(ratio[use])), 4), "n_particles": res.n_particles,
            "n_steps": res.n_steps, "cpu_s": round(time.process_time() - cpu0, 1)}


if __name__ == "__main__":
    a = sys.argv[1:]
    print(json.dumps(main(a[0], *(int(v) for v in a[1:]))))
