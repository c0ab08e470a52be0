"""Is the rolling wheel's steady sinkage resolved by the grid?  (issue 8, session roll10)

For each ``terramech fe roll run --out DIR`` folder this prints the steady (last-window) sinkage s in units of the
cell h = d / N and of the particle spacing h/2 (2 × 2 particles per cell, ``Controls.per_cell``), the length of
the geometric front contact chord l = √(2Rs − s²) in cells (how many cells carry the contact), the penalty
penetration of the particle contact q·h/(penalty·M) (``fe.roll.contact``: M the P-wave modulus, penalty 1 in
the rolling runs) for the mean pressure over that chord q = Q'/l (an upper estimate of the mean contact
pressure: the real contact also has a rear part), the scatter of the sinkage inside the last window, and the
median, standard deviation and range of the final surface height change (``surface.csv``: highest particle per
cell-wide bin plus half a spacing) of the undisturbed soil ahead of the wheel (x from the final wheel centre
+ 1.5 d to the end wall − 2 h) and of the rut behind it (x from start + d to the final centre − d), all in cells,
and the soil area balance of the surface: ∫Δy dx ahead of and behind the final wheel centre, in units of h·d
(a rut one cell deep over one diameter is −1).  Plastic flow at ψ = 0 is isochoric and the elastic volume change
is small, so in plane strain the area the rut misses must stand in the heap: a steady state (no growing heap)
leaves no rut, whatever the grid.

With ``--runs`` it prints instead, per run, the particles, steps, the steady criterion (last-window change),
s/d, F/Q, slip (last window), peak s/d, CPU (user + system) and wall time of the ``/usr/bin/time -v`` log
``time.txt`` and the load averages of ``uptime.txt`` (before / after; ``benchmarks/roll10_run.sh`` writes both).

Usage::

    python benchmarks/roll10_resolution.py [--runs] DIR [DIR ...]          # a Markdown table on stdout
"""
from __future__ import annotations

import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent / "results"))
from rolling_windows import read_run  # noqa: E402  (the histories / summary reader of rolling_windows.py)

GRAVITY = 9.81


def surface(folder: Path) -> tuple[np.ndarray, np.ndarray]:
    """Bin centre x [m] and surface height change Δy [m] of ``surface.csv``."""
    with open(folder / "surface.csv", newline="") as fh:
        rows = np.array([[float(v) for v in r] for r in list(csv.reader(fh))[1:]])
    return rows[:, 0], rows[:, 1]


def stats(values: np.ndarray, scale: float) -> tuple[float, float, float]:
    """Median, standard deviation and range (max − min) of the finite ``values`` divided by ``scale`` (NaN where
    there are none: a block too short for an undisturbed stretch)."""
    v = values[np.isfinite(values)] / scale
    if v.size == 0:
        return math.nan, math.nan, math.nan
    return float(np.median(v)), float(np.std(v)), float(np.ptp(v))


def resolution(folder: Path) -> dict:
    """The resolution measures of one run (see the module docstring); lengths in cells unless named."""
    cols, data = read_run(folder)
    summ, case = data["summary"], data["case"]
    soil = case["soil"]
    d = case["wheel"]["diameter"]
    r = 0.5 * d
    h = summ["cell_m"]
    spacing = h / case["controls"]["per_cell"]
    s = summ["sinkage"]
    load = case["load_ratio"] * soil["density"] * GRAVITY * d * d
    e, nu = soil["youngs_modulus"], soil["poisson_ratio"]
    p_wave = e * (1 - nu) / ((1 + nu) * (1 - 2 * nu))
    chord = math.sqrt(max(2 * r * s - s * s, 0.0))
    pressure = load / chord if chord > 0 else math.inf
    t = cols["time [s]"]
    w0, w1 = summ["window"]
    last = (t > w0) & (t <= w1)
    sx, sdy = surface(folder)
    x_end = float(cols["x [m]"][-1])
    ahead = (sx > x_end + 1.5 * d) & (sx < case["length"] - 2 * h)
    rut = (sx > case["start"] + d) & (sx < x_end - d)
    width = float(np.median(np.diff(sx)))
    fin = np.isfinite(sdy)
    area = {"ahead": float(np.sum(sdy[fin & (sx > x_end)])) * width / (h * d),
            "behind": float(np.sum(sdy[fin & (sx <= x_end)])) * width / (h * d)}
    return {"run": str(folder), "area": area, "cells/d": case["cells_per_diameter"], "c/(rho g d)":
            soil["cohesion"] / (soil["density"] * GRAVITY * d), "phi [deg]": math.degrees(soil["friction_angle"]),
            "Q/(rho g d^2)": case["load_ratio"], "steady": summ["reached"], "s/d": summ["sinkage_ratio"],
            "s/h": s / h, "s/spacing": s / spacing, "chord/h": chord / h, "pressure_kPa": pressure / 1e3,
            "penetration/h": pressure / p_wave,  # q·h/M divided by h
            "s_std_last/h": float(np.std(cols["sinkage [m]"][last])) / h,
            "ahead": stats(sdy[ahead], h), "rut": stats(sdy[rut], h), "n_ahead": int(ahead.sum()),
            "n_rut": int(rut.sum())}


def time_log(folder: Path) -> tuple[float, str, str]:
    """CPU time (user + system) [s] and wall time of ``time.txt`` (``/usr/bin/time -v``), and the 1-minute load
    averages of ``uptime.txt`` ("before / after"); NaN / "?" where a file is missing."""
    cpu, wall, load = math.nan, "?", "?"
    if (folder / "time.txt").exists():
        lines = (folder / "time.txt").read_text().splitlines()
        get = {ln.split(": ")[0].strip(): ln.split(": ")[-1].strip() for ln in lines if ": " in ln}
        cpu = float(get["User time (seconds)"]) + float(get["System time (seconds)"])
        wall = get["Elapsed (wall clock) time (h:mm:ss or m:ss)"]
    if (folder / "uptime.txt").exists():
        load = " / ".join(ln.split("load average:")[1].split(",")[0].strip()
                          for ln in (folder / "uptime.txt").read_text().splitlines() if "load average:" in ln)
    return cpu, wall, load


def runs_table(argv: list[str]) -> None:
    """The ``--runs`` table (module docstring)."""
    print("| run | cells/d | particles | steps | steady (change) | s/d | F/Q | slip | peak s/d | CPU [s] | wall | "
          "load average before / after |")
    print("|" + "---|" * 12)
    for name in argv:
        _, data = read_run(Path(name))
        sm, case = data["summary"], data["case"]
        cpu, wall, load = time_log(Path(name))
        print(f"| {Path(name).name} | {case['cells_per_diameter']} | {sm['n_particles']} | {sm['n_steps']} | "
              f"{'yes' if sm['reached'] else 'no'} ({100 * sm['relative_change']:.1f} %) | {sm['sinkage_ratio']:.4f} | "
              f"{sm['force_ratio']:.4f} | {sm['slip']:.3f} | {sm['peak_sinkage_ratio']:.4f} | {cpu:.0f} | {wall} | "
              f"{load} |")


def main(argv: list[str]) -> None:
    if argv and argv[0] == "--runs":
        runs_table(argv[1:])
        return
    print("| run | cells/d | c/(ρgd) | φ | Q/(ρgd²) | steady | s/d | s/h | s/(h/2) | front chord/h | q over chord "
          "[kPa] | penalty penetration/h | s std in last window /h | undisturbed Δy/h: median, std, range (bins) "
          "| rut Δy/h: median, std, range (bins) | ∫Δy dx/(h d) ahead, behind |")
    print("|" + "---|" * 16)
    for name in argv:
        m = resolution(Path(name))
        a, b = m["ahead"], m["rut"]
        print(f"| {Path(name).name} | {m['cells/d']} | {m['c/(rho g d)']:.2f} | {m['phi [deg]']:.0f}° | "
              f"{m['Q/(rho g d^2)']:g} | {'yes' if m['steady'] else 'no'} | {m['s/d']:.4f} | {m['s/h']:.3f} | "
              f"{m['s/spacing']:.3f} | {m['chord/h']:.2f} | {m['pressure_kPa']:.0f} | {m['penetration/h']:.4f} | "
              f"{m['s_std_last/h']:.3f} | {a[0]:+.3f}, {a[1]:.3f}, {a[2]:.3f} ({m['n_ahead']}) | "
              f"{b[0]:+.3f}, {b[1]:.3f}, {b[2]:.3f} ({m['n_rut']}) | {m['area']['ahead']:+.2f}, "
              f"{m['area']['behind']:+.2f} |")


if __name__ == "__main__":
    main(sys.argv[1:])
