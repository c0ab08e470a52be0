"""Grid convergence of the frictional rolling steady state (issue 8, roll9): observed order and Richardson estimate.

Reads ``summary.json`` of ``terramech fe roll run --out DIR`` folders (one per grid level, any order) and, for
s/d, F/Q and slip, prints the sequence, the changes between levels and, for every three consecutive levels, the
observed order p of ``f(h) = f0 + C h^p`` (h = d / cells, solved exactly from the three values; the grid ratios
need not be equal), the extrapolated f0 and Roache's grid convergence index of the finest of the three,
GCI = 1.25 |f1 − f2| / (r^p − 1) / |f1| (r = h2 / h1), the usual uncertainty band of f1 for three grids.  Where
the two changes differ in sign (oscillation) or p falls outside 0.1–8 no order is given.  It also prints the
extrapolation from the two finest levels at fixed p = 1 and p = 2 (the spread says how much f0 hangs on p).

Usage::

    python benchmarks/results/roll9_c32_apex/convergence.py DIR [DIR ...]
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from scipy.optimize import brentq

QUANTITIES = (("s/d", "sinkage_ratio"), ("F/Q", "force_ratio"), ("slip", "slip"))
SAFETY = 1.25  # Roache's factor of safety for a three-grid study


def observed_order(h: tuple[float, float, float], f: tuple[float, float, float]) -> float | None:
    """Order p with ``(f3 − f2) / (f2 − f1) = (h3^p − h2^p) / (h2^p − h1^p)``, h1 < h2 < h3; None if none in
    0.1–8 (oscillating or non-asymptotic values)."""
    d21, d32 = f[1] - f[0], f[2] - f[1]
    if d21 == 0.0 or d32 / d21 <= 0.0:
        return None
    ratio = d32 / d21

    def g(p: float) -> float:
        return (h[2] ** p - h[1] ** p) / (h[1] ** p - h[0] ** p) - ratio

    lo, hi = 0.1, 8.0
    if g(lo) * g(hi) > 0.0:
        return None
    return brentq(g, lo, hi, xtol=1e-10)


def main(argv: list[str]) -> None:
    runs = []
    for name in argv:
        data = json.loads((Path(name) / "summary.json").read_text())
        runs.append((data["case"]["cells_per_diameter"], data["summary"], data["case"]["controls"]["smoothing"]))
    runs.sort(key=lambda r: r[0])
    print("cells/d: " + " / ".join(str(r[0]) for r in runs) + "  (smoothing " + ", ".join(sorted({r[2] for r in runs}))
          + ")")
    for label, key in QUANTITIES:
        vals = [r[1][key] for r in runs]
        cells = [r[0] for r in runs]
        print(f"\n{label}: " + " / ".join(f"{v:.4f}" for v in vals))
        steps = (f"{cells[k]}->{cells[k + 1]} {100 * (vals[k + 1] - vals[k]) / abs(vals[k]):+.1f} %"
                 for k in range(len(vals) - 1))
        print("  changes: " + ", ".join(steps))
        for k in range(len(vals) - 2):
            h = tuple(1.0 / c for c in reversed(cells[k:k + 3]))  # fine to coarse: h1 < h2 < h3
            f = tuple(reversed(vals[k:k + 3]))
            p = observed_order(h, f)
            trip = f"{cells[k]}/{cells[k + 1]}/{cells[k + 2]}"
            if p is None:
                print(f"  {trip}: no observed order (changes {f[1] - f[0]:+.4f}, {f[2] - f[1]:+.4f})")
                continue
            r = h[1] / h[0]
            c = (f[1] - f[0]) / (h[1] ** p - h[0] ** p)
            f0 = f[0] - c * h[0] ** p
            gci = SAFETY * abs(f[0] - f[1]) / (r ** p - 1.0) / abs(f[0])
            print(f"  {trip}: observed order p = {p:.2f}, Richardson f0 = {f0:.4f}, GCI(finest) = {100 * gci:.1f} % "
                  f"(f = {f[0]:.4f} ± {gci * abs(f[0]):.4f})")
        r = cells[-1] / cells[-2]
        for p in (1.0, 2.0):
            f0 = vals[-1] + (vals[-1] - vals[-2]) / (r ** p - 1.0)
            print(f"  two finest, fixed p = {p:g}: f0 = {f0:.4f}")


if __name__ == "__main__":
    main(sys.argv[1:])
