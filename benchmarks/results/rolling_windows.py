"""Window means of a ``terramech fe roll run --out DIR`` result: s/d, F/Q and slip per steady-state window.

The steady-state criterion of ``terramech.fe.roll.cases.steady_state`` (docs/fe_roll.md, "Steady-state
criterion") compares only the *sinkage* means of the last two windows (window = ``steady_window`` · d / V, a
travel of d/2).  This reads the histories a run wrote and prints the same two window means for the towing force
ratio F/Q and the slip as well, and the means over every earlier window back to the end of the load ramp, so
that the convergence of F/Q (issue 8) can be judged from its drift, not only from its last value.

Usage::

    python benchmarks/results/rolling_windows.py DIR [DIR ...]

``DIR`` holds ``histories.csv`` and ``summary.json`` (``terramech fe roll run --out DIR``).  The load Q [N/m] is
taken as the summary's ``horizontal_force / force_ratio``, i.e. the run's own load.
"""
from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import numpy as np


def read_run(folder: Path) -> tuple[dict[str, np.ndarray], dict]:
    """Columns of ``histories.csv`` (as float arrays, keyed by header) and the parsed ``summary.json``."""
    with open(folder / "histories.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    cols = {name: np.array([float(r[k]) for r in rows[1:]]) for k, name in enumerate(rows[0])}
    return cols, json.loads((folder / "summary.json").read_text())


def window_means(folder: Path) -> dict:
    """Means of s/d [-], F/Q [-] and slip [-] over consecutive steady-state windows, last window first.

    Windows are counted back from the end of the run, each ``steady_window · d / V`` [s] long (the criterion's
    window), down to the end of the load ramp.  Relative changes are |last − previous| / |last| (the sinkage
    change uses the criterion's floor of 1 % of d).
    """
    cols, data = read_run(folder)
    summ, case = data["summary"], data["case"]
    d = case["wheel"]["diameter"]
    window = case["steady_window"] * d / case["velocity"]
    t = cols["time [s]"]
    t_load = case["load_ramp"] * summ["time_unit_s"]
    load = summ["horizontal_force"] / summ["force_ratio"]
    out = []
    t_end = float(t[-1])
    while t_end - window >= t_load - 1e-12:
        sel = (t > t_end - window) & (t <= t_end)
        out.append({"window_s": (t_end - window, t_end),
                    "s/d": float(np.mean(cols["s/d [-]"][sel])),
                    "F/Q": float(np.mean(cols["horizontal_force [N/m]"][sel])) / load,
                    "slip": float(np.nanmean(cols["slip [-]"][sel]))})
        t_end -= window
    last, prev = out[0], out[1]
    change = {"s/d": abs(last["s/d"] - prev["s/d"]) / max(abs(last["s/d"]), 0.01),
              "F/Q": abs(last["F/Q"] - prev["F/Q"]) / abs(last["F/Q"]),
              "slip (absolute)": abs(last["slip"] - prev["slip"])}
    return {"windows": out, "change": change, "summary": summ, "smoothing": case["controls"]["smoothing"],
            "cells_per_diameter": case["cells_per_diameter"], "time_unit_s": summ["time_unit_s"]}


def main(argv: list[str]) -> None:
    for name in argv:
        w = window_means(Path(name))
        s = w["summary"]
        print(f"{name}: {w['cells_per_diameter']} cells/d, smoothing {w['smoothing']}, particles "
              f"{s['n_particles']}, steps {s['n_steps']}, steady {s['reached']} (criterion change "
              f"{100 * s['relative_change']:.1f} %), peak s/d {s['peak_sinkage_ratio']:.4f}, inertia ratio "
              f"{s['inertia_ratio']:.1e}, heap {s['heap_front_m']:.3f} m, wall {s['wall_time_s']:.0f} s")
        c = w["change"]
        print(f"  last-window change: s/d {100 * c['s/d']:.1f} %, F/Q {100 * c['F/Q']:.1f} %, "
              f"slip {c['slip (absolute)']:.3f} (absolute)")
        print("  window end [T*]   s/d      F/Q     slip   (last window first)")
        for win in w["windows"]:
            print(f"  {win['window_s'][1] / w['time_unit_s']:8.0f}      {win['s/d']:.4f}   {win['F/Q']:.3f}   "
                  f"{win['slip']:+.3f}")


if __name__ == "__main__":
    main(sys.argv[1:])
