"""The 3D ``"block-cell"`` smoothing (block mean blended with the cell mean by w = ``Controls.cell_weight``)
against the two failures of session 7 (issue 6; docs/fe_roll_3d.md, "The held wheel and the volumetric
smoothing"): the creep of a held wheel on the frictional soil (block smoothing: 30 % of the load kept) and the
locking on the cohesive soil against felupe's quarter model (cell smoothing: MPM/felupe 1.349).

Usage (one JSON line each, one thread, ``nice``)::

    PYTHONPATH=src python benchmarks/s8_block_cell3d.py held W [CELLS LATERAL CFL PSI_DEG]  # DP thesis, push to 0.05, hold 0.5 s
    PYTHONPATH=src python benchmarks/s8_block_cell3d.py cohesive W [CELLS LATERAL]  # MPM / felupe over s/d 0.02-0.1
    PYTHONPATH=src python benchmarks/s8_block_cell3d.py curve W [CELLS LATERAL MODEL SPEED]  # push to s/d 0.1

W = 0 runs the block smoothing itself, W = 1 the cell smoothing, W = -1 the 2 × 2 × 1-cell block ``"block-xy"``;
W may also be a smoothing's name (``linear``, ``coarse``, …).
``--summarise FILE [FIGURE]`` prints the table (and draws the figure) of docs/fe_roll_3d.md, "The lock–creep
trade-off of the 3D smoothings".
"""
from __future__ import annotations

import json
import os
import sys
import time
from dataclasses import replace

import numpy as np

from terramech.fe.roll.cases3d import IndentationCase3D, run_indentation_3d
from terramech.fe.soil.frictional import FrictionalIndentation3D, linearity, window_means

sys.path.insert(0, os.path.dirname(__file__))
from s7_cohesive3d_smoothing import FELUPE, SD  # noqa: E402  (the felupe curve, one place)


def _smoothing(w) -> dict:
    """The ``smoothing`` (and ``cell_weight``) of the command line's W."""
    if isinstance(w, str):  # a smoothing's name
        return {"smoothing": w}
    if w < 0.0:  # W = -1: the 2 x 2 x 1-cell block
        return {"smoothing": "block-xy"}
    if w in (0.0, 1.0):
        return {"smoothing": "block" if w == 0.0 else "cell"}
    return {"smoothing": "block-cell", "cell_weight": w}


def frictional_case(w, cells: int, lateral: int, model: str = "drucker-prager", speed: float = 0.05,
                    sinkage: float = 0.1, records: int = 40, hold: float = 0.0, dilation_deg: float = 0.0,
                    cfl: float = 0.3) -> IndentationCase3D:
    """The frictional 3D indentation of docs/fe_roll_3d.md (thesis soil, thesis DP match, indentation controls;
    ``dilation_deg`` 45 makes it associated)."""
    return FrictionalIndentation3D(model=model, match="thesis", cells_per_diameter=cells, lateral_refinement=lateral,
                                   speed=speed, max_sinkage_ratio=sinkage, records=records, hold_time=hold,
                                   dilation_angle=np.radians(dilation_deg), cfl=cfl,
                                   **_smoothing(w)).indentation_case()


def held(w, cells: int = 8, lateral: int = 1, cfl: float = 0.3, dilation_deg: float = 0.0) -> dict:
    res = run_indentation_3d(frictional_case(w, cells, lateral, sinkage=0.05, records=20, hold=0.5,
                                             dilation_deg=float(dilation_deg), cfl=float(cfl)))
    push = res.time <= res.push_time
    q_end = float(res.load_ratio[push][-1])
    frac = res.load_ratio[~push] / q_end
    return {"q_end_of_push": round(q_end, 4), "held_fraction": [round(float(v), 4) for v in frac[::4]]
            + [round(float(frac[-1]), 4)], "q_held": round(float(res.load_ratio[-1]), 4), "cfl": float(cfl),
            "dilation_deg": float(dilation_deg),
            "held_time_s": [round(float(t - res.push_time), 4) for t in res.time[~push][::4]]
            + [round(float(res.time[-1] - res.push_time), 4)],
            "n_particles": res.n_particles, "n_steps": res.n_steps}


def cohesive(w: float, cells: int = 8, lateral: int = 1) -> dict:
    base = IndentationCase3D(cells_per_diameter=cells, lateral_refinement=lateral)  # Validation 2's controls
    res = run_indentation_3d(replace(base, controls=replace(base.controls, **_smoothing(w))))
    ratio = np.interp(SD, res.sinkage_ratio, res.load_ratio) / FELUPE
    return {"ratio": [round(float(v), 3) for v in ratio],
            "mean_ratio_0.02_0.1": round(float(np.mean(ratio[SD >= 0.02 - 1e-12])), 4),
            "n_particles": res.n_particles, "n_steps": res.n_steps}


def curve(w: float, cells: int = 8, lateral: int = 1, model: str = "drucker-prager", speed: float = 0.05) -> dict:
    res = run_indentation_3d(frictional_case(w, cells, lateral, model=model, speed=float(speed)))
    s, q = res.sinkage_ratio, res.load_ratio
    lin = linearity(s, q, 0.0, 0.1)
    return {"model": model, "speed": float(speed), "sinkage_ratio": [round(float(v), 5) for v in s],
            "load_ratio": [round(float(v), 4) for v in q], "window_means": window_means(s, q),
            "r2": round(lin.r_squared, 4), "slope_ratio": round(lin.slope_ratio, 3),
            "n_particles": res.n_particles, "n_steps": res.n_steps}


#: Session 7's runs of the same two checks (docs/fe_roll_3d.md, "The held wheel and the volumetric smoothing"):
#: smoothing -> (MPM / felupe cohesive mean, held fraction after 0.5 s, held Q/(ρgbd²)); ``None``: not run.
SESSION7 = {"block": (1.006, 0.30, 0.76), "cell": (1.349, 0.88, 0.88 * 8.14), "nodal": (1.434, 0.839, 0.839 * 7.92)}


def summarise(path: str, figure: str | None = None) -> list[tuple]:
    """One row per smoothing of the 8 cells/d, k = 1 scan in ``path`` (jsonl of this script) plus session 7's:
    (name, MPM/felupe cohesive mean, held fraction, held Q/(ρgbd²)); printed as a table, and with ``figure`` the
    held load against the cohesive ratio drawn to that file."""
    rows = {name: list(v) for name, v in SESSION7.items()}
    for line in open(path):
        d = json.loads(line)
        w = d["cell_weight"]
        name = w if isinstance(w, str) else ("block-xy" if w < 0 else f"block-cell {w:g}")
        row = rows.setdefault(name, [None, None, None])
        if d["mode"] == "cohesive":
            row[0] = d["mean_ratio_0.02_0.1"]
        elif d["mode"] == "held":
            row[1], row[2] = d["held_fraction"][-1], d["q_held"]
    table = sorted(((k, *v) for k, v in rows.items() if None not in v), key=lambda r: r[1])
    print("| smoothing | MPM / felupe, cohesive (s/d 0.02-0.1) | held fraction after 0.5 s | held Q/(ρgbd²) |")
    print("|---|---|---|---|")
    for name, r, f, q in table:
        print(f"| {name} | {r:.3f} | {f:.2f} | {q:.2f} |")
    if figure:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.0, 4.0))
        for name, r, f, q in table:
            ax.plot(r, q, "o", color="C0" if name.startswith("block") else "C1")
            ax.annotate(name, (r, q), textcoords="offset points", xytext=(4, -10 if name == "coarse" else 3),
                        fontsize=7)
        ax.set_xlabel("cohesive indentation: MPM / felupe (locking) [-]")
        ax.set_ylabel("frictional DP: held Q/(ρgbd²) at s/d 0.05 [-]")
        ax.set_title("3D smoothings at 8 cells/d, k = 1: the held frictional load follows the locking", fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(figure, dpi=150)
    return table


if __name__ == "__main__":
    if sys.argv[1] == "--summarise":
        summarise(sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else None)
        sys.exit(0)
    mode, w, *rest = sys.argv[1:]
    cpu0, load0 = time.process_time(), os.getloadavg()[0]
    args = [int(v) for v in rest[:2]] + rest[2:]
    try:
        w = float(w)
    except ValueError:
        pass  # a smoothing's name
    out = {"held": held, "cohesive": cohesive, "curve": curve}[mode](w, *args)
    print(json.dumps({"mode": mode, "cell_weight": w, "cells": args[0] if args else 8,
                      "lateral": args[1] if len(args) > 1 else 1, **out,
                      "cpu_s": round(time.process_time() - cpu0, 1), "load": [load0, os.getloadavg()[0]]}))
