"""The 3D frictional indentation curves of issue 6 side by side (sessions 9 and 10; docs/fe_roll_3d.md, "Bracketing
the 3D frictional curve" and "The 3D frictional curves with finite strain"): the MPM quarter model with the creeping ``block`` smoothing and the locking ``cell`` smoothing
at 8, 12 and 16 cells/d, and felupe's quarter model (explicit dynamic relaxation, every increment a static
equilibrium) on mesh levels 0 and 1.

Usage::

    PYTHONPATH=src python benchmarks/s9_frictional3d_bracket.py [FIGURE.png]

prints, for each curve, Q/(ρgbd²) at s/d 0.02 / 0.05 / 0.1, the window means, the slope ratio of the two halves
of s/d 0-0.1 (``frictional.linearity``), the held load at the end of a hold where there is one, and the largest
drop from one record to the next (felupe's increment-to-increment scatter); then felupe's finite-strain level 1 ÷
level 0 over common windows (session 10); with FIGURE draws the DP and MC panels.  Only the result files named in ``SOURCES`` are read; nothing is run.
"""
from __future__ import annotations

import json
import os
import sys

import numpy as np

from terramech.fe.soil.frictional import linearity, window_means

HERE = os.path.join(os.path.dirname(__file__), "results")

#: (label, file, selector) for each curve: the selector picks one JSON line of the file.
SOURCES = [
    ("MPM block 8", "soil9_indent3d_2026-12-14.jsonl", dict(cells=8, lateral=1, smoothing="block-elastic")),
    ("MPM block 16", "s8_16cells/dp16_k1_hold.jsonl", dict(cells=16)),
    ("MPM block 16", "s8_16cells/mc16_k1_hold.jsonl", dict(cells=16)),
    ("MPM cell 8", "s7_smooth3d/smooth3d_2026-12-14.jsonl", dict(cells=8, lateral=1, smoothing="cell")),
    ("MPM cell 12", "s7_smooth3d/smooth3d_2026-12-14.jsonl", dict(cells=12, lateral=1, smoothing="cell")),
    ("MPM cell 16", "s9_16cells/dp16_k1_cell_hold.jsonl", dict(cells=16)),
    ("MPM cell 16", "s9_16cells/mc16_k1_cell_hold.jsonl", dict(cells=16)),
    ("felupe level 0", "s9_16cells/felupe3d.jsonl", dict(level=0, strain="small", steps=2000)),
    ("felupe level 0, half rate", "s9_16cells/felupe3d_rate.jsonl", dict(level=0, strain="small", steps=4000)),
    ("felupe level 0, mass safety 3", "s9_16cells/felupe3d_rate.jsonl",
     dict(level=0, strain="small", steps=2000, mass_safety="3")),
    ("felupe level 1", "s9_16cells/felupe3d.jsonl", dict(level=1, strain="small", steps=4000)),
    ("felupe level 0, finite strain", "s9_16cells/felupe3d.jsonl",
     dict(level=0, strain="finite", steps=2000, mass_safety="3")),
    # session 10: MC with finite strain (levels 0 and 1), DP with finite strain on level 1, and the small-strain
    # mass-safety check left open in session 9
    ("felupe level 0, finite strain", "s10/felupe3d_finite.jsonl",
     dict(level=0, strain="finite", steps=2000, mass_safety="3")),
    ("felupe level 1, finite strain", "s10/felupe3d_finite.jsonl",
     dict(level=1, strain="finite", steps=2000, mass_safety="3")),
    ("felupe level 0, mass safety 3", "s10/felupe3d_small_mass3.jsonl",
     dict(level=0, strain="small", steps=2000, mass_safety="3")),
]
MODELS = ("drucker-prager", "mohr-coulomb")
#: rows of the table that are checks of another row (loading rate, mass scaling), left out of the figure
CHECKS = ("half rate", "mass safety 3")
POINTS = (0.02, 0.05, 0.1)


def _matches(line: dict, model: str, sel: dict) -> bool:
    if "case" in line:  # an MPM run (benchmarks/soil9_indent3d.py)
        c = line["case"]
        return (c["model"] == model and c["speed"] == 0.05 and c.get("cfl", 0.3) == 0.3
                and c.get("flip", 0.95) == 0.95 and c["max_sinkage_ratio"] == 0.1 and c["match"] == "thesis"
                and c.get("half_length", 1.06) == 1.06 and not c.get("stops")
                and c["cells_per_diameter"] == sel["cells"] and c["lateral_refinement"] == sel.get("lateral", 1)
                and c.get("smoothing", "block-elastic") == sel.get("smoothing", c.get("smoothing", "block-elastic"))
                and c.get("transfer", "flip") == "flip")
    # a felupe run (benchmarks/fe_soil_explicit.py ... 3d)
    return (line.get("law") == model and line.get("geometry") == "3d" and line.get("ok")
            and line.get("level") == sel["level"] and not line.get("options", {}).get("max_sd")
            and line.get("options", {}).get("strain", "small") == sel["strain"]
            and line.get("steps_per_increment") == sel["steps"]
            and line.get("options", {}).get("mass_safety") == sel.get("mass_safety"))


def curves() -> list[dict]:
    """Every curve of ``SOURCES`` that is on disk: label, model, s/d, Q, held load (or None), CPU seconds."""
    out = []
    for label, name, sel in SOURCES:
        path = os.path.join(HERE, name)
        if not os.path.exists(path):
            continue
        with open(path) as fh:
            lines = [json.loads(t) for t in fh if t.strip()]
        for model in MODELS:
            hit = [ln for ln in lines if _matches(ln, model, sel)]
            if not hit:
                continue
            ln = hit[-1]
            s = np.asarray(ln["sinkage_ratio"], float)
            q = np.asarray(ln["load_ratio"], float)
            if s[0] > 0.0:  # felupe records start at the first increment
                s, q = np.r_[0.0, s], np.r_[0.0, q]
            hold = ln.get("hold")
            out.append(dict(label=label, model=model, s=s, q=q, cpu_s=ln.get("cpu_s"),
                            held=(hold["load_ratio"][-1], hold["time_s"][-1]) if hold else None))
    return out


def table(rows: list[dict]) -> str:
    head = ("| model | curve | Q at s/d 0.02 / 0.05 / 0.1 | windows 0-0.02 / 0.01-0.04 / 0.05-0.1 | slope ratio "
            "| largest drop between records | held Q (after s) | CPU [s] |")
    lines = [head, "|" + "---|" * 8]
    for r in rows:
        s, q = r["s"], r["q"]
        pts = " / ".join(f"{np.interp(p, s, q):.3f}" for p in POINTS)
        win = " / ".join(f"{v:.3f}" for v in window_means(s, q).values())
        lin = linearity(s, q)
        drop = float(np.max(-np.diff(q) / np.maximum(q[:-1], 1e-12))) if len(q) > 2 else 0.0
        held = f"{r['held'][0]:.2f} ({r['held'][1]:.2f})" if r["held"] else "-"
        lines.append(f"| {r['model']} | {r['label']} | {pts} | {win} | {lin.slope_ratio:.2f} | "
                     f"{max(drop, 0.0) * 100:.0f} % | {held} | {r['cpu_s'] if r['cpu_s'] is not None else '-'} |")
    return "\n".join(lines)


def figure(rows: list[dict], path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), sharex=True)
    styles = {"MPM block": "-", "MPM cell": "--", "felupe": "-o"}
    for ax, model in zip(axes, MODELS):
        for r in (r for r in rows if r["model"] == model and not r["label"].endswith(CHECKS)):
            style = next(v for k, v in styles.items() if r["label"].startswith(k))
            ax.plot(r["s"], r["q"], style, ms=3, lw=1.2, label=r["label"])
            if r["held"]:
                ax.plot([r["s"][-1]], [r["held"][0]], "v", ms=6, color=ax.lines[-1].get_color())
        ax.set_title(f"{model}, thesis soil (φ 45°, ψ 0), b/d 0.3")
        ax.set_xlabel("s/d [-]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("Q/(ρ g b d²) [-]")
    fig.text(0.5, 0.005, "▼: the load after the hold at s/d 0.1 (MPM)", ha="center", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)


#: felupe finite-strain runs on levels 0 and 1 (session 10): (model, level-0 file, level-1 file); the MC level-1
#: run stops at s/d 0.06 (``max_sd=0.06``, 12 increments) to fit the session
LEVEL_PAIRS = [("drucker-prager", "s9_16cells/felupe3d.jsonl", "s10/felupe3d_finite.jsonl"),
               ("mohr-coulomb", "s10/felupe3d_finite.jsonl", "s10/felupe3d_finite_mc_l1_06.jsonl")]
LEVEL_WINDOWS = ((0.0, 0.02), (0.01, 0.04), (0.04, 0.06), (0.05, 0.1))


def level_table() -> str:
    """felupe finite strain, level 1 ÷ level 0: window means over ``LEVEL_WINDOWS`` that both curves reach."""
    def finite(name, model, level):
        path = os.path.join(HERE, name)
        if not os.path.exists(path):
            return None
        with open(path) as fh:
            hit = [ln for ln in map(json.loads, filter(str.strip, fh)) if ln.get("law") == model
                   and ln.get("level") == level and ln.get("ok") and ln["options"].get("strain") == "finite"]
        return (np.r_[0.0, hit[-1]["sinkage_ratio"]], np.r_[0.0, hit[-1]["load_ratio"]]) if hit else None

    lines = ["| model | window | level 0 | level 1 | level 1 ÷ 0 |", "|---|---|---|---|---|"]
    for model, f0, f1 in LEVEL_PAIRS:
        c0, c1 = finite(f0, model, 0), finite(f1, model, 1)
        if c0 is None or c1 is None:
            continue
        m0, m1 = window_means(*c0, LEVEL_WINDOWS), window_means(*c1, LEVEL_WINDOWS)
        for key in m1:
            lines.append(f"| {model} | {key} | {m0[key]:.3f} | {m1[key]:.3f} | {m1[key] / m0[key]:.3f} |")
    return "\n".join(lines)


def main(argv: list[str]) -> None:
    rows = curves()
    print(table(rows))
    print()
    print(level_table())
    if argv:
        figure(rows, argv[0])
        print("figure:", argv[0])


if __name__ == "__main__":
    main(sys.argv[1:])
