"""Median surface height change behind the wheel, Δy/d over x = 1–2.5 m, of ``terramech fe roll run --out DIR``
folders (the measure of docs/fe_roll.md, "Rolling convergence, third level"; reads surface.csv and summary.json).

Usage: ``python benchmarks/results/roll8_apex/surface_median.py DIR [DIR ...]``
"""
from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import numpy as np

for folder in map(Path, sys.argv[1:]):
    with open(folder / "surface.csv", newline="") as fh:
        rows = np.array([[float(v) for v in r] for r in list(csv.reader(fh))[1:]])
    d = json.loads((folder / "summary.json").read_text())["case"]["wheel"]["diameter"]
    sel = (rows[:, 0] >= 1.0) & (rows[:, 0] <= 2.5) & np.isfinite(rows[:, 1])
    print(f"{folder}: median dy/d over x = 1-2.5 m: {np.median(rows[sel, 1]) / d:+.4f} "
          f"(max {np.max(rows[sel, 1]) / d:+.3f}, {int(sel.sum())} bins)")
