"""Frictional 3D indentation runs of docs/fe_roll_3d.md, "Frictional indentation in 3D (MC against DP, thesis
match)": one curve per call, appended as one JSON line (curve, window means, linearity, mechanism extent,
particles, steps, CPU / wall time, load average) to ``--json-out``; ``--summarise FILE`` prints the table.

    OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 nice -n 5 env PYTHONPATH=src python benchmarks/soil9_indent3d.py \\
        mohr-coulomb 8 --lateral 2 --json-out benchmarks/results/soil9_indent3d_2026-12-14.jsonl
"""

from __future__ import annotations

import argparse
import json
import sys


def _summarise(path: str) -> None:
    rows = [json.loads(line) for line in open(path) if line.strip()]
    print("| run | block [m] | cells/d, k | particles / steps | CPU / wall [s] | load avg | window means "
          "0-0.02 / 0.01-0.04 / 0.05-0.1 | Q at the last record | R², slope ratio | moved > 5 % of s to (x, depth, z) [m] |")
    for r in rows:
        c = r["case"]
        name = c["model"] + ("" if c["model"] == "mohr-coulomb" else f" ({c['match']})")
        w = " / ".join(f"{v:.3f}" for v in r["window_means"].values())
        mv = ", ".join(f"{v:.2f}" for v in r["extent"]["moved_m"]["0.05"])
        blk = " × ".join(f"{v:.2f}" for v in r["extent"]["block_m"])
        print(f"| {name} | {blk} | {c['cells_per_diameter']}, {c['lateral_refinement']} | "
              f"{r['n_particles']} / {r['n_steps']} | {r['cpu_s']} / {r['wall_s']} | "
              f"{r['load_average'][0]:.1f}–{r['load_average'][1]:.1f} | {w} | "
              f"{r['load_ratio'][-1]:.3f} (s/d {r['sinkage_ratio'][-1]:.4f}) | "
              f"{r['r_squared']:.3f}, {r['slope_ratio']:.2f} | {mv} |")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("model", nargs="?", choices=["mohr-coulomb", "drucker-prager"])
    ap.add_argument("cells", nargs="?", type=int, default=8)
    ap.add_argument("--lateral", type=int, default=2)
    ap.add_argument("--match", default="thesis")
    ap.add_argument("--half-length", type=float, default=1.06)
    ap.add_argument("--depth", type=float, default=0.53)
    ap.add_argument("--half-width", type=float, default=0.53)
    ap.add_argument("--sinkage", type=float, default=0.1)
    ap.add_argument("--records", type=int, default=40)
    ap.add_argument("--speed", type=float, default=0.05)
    ap.add_argument("--json-out")
    ap.add_argument("--summarise")
    a = ap.parse_args(argv)
    if a.summarise:
        _summarise(a.summarise)
        return
    if a.model is None:
        ap.error("model required")
    from terramech.fe.soil.frictional import FrictionalIndentation3D, run_frictional_indentation_3d

    case = FrictionalIndentation3D(model=a.model, match=a.match, cells_per_diameter=a.cells,
                                   lateral_refinement=a.lateral, half_length=a.half_length, depth=a.depth,
                                   half_width=a.half_width, max_sinkage_ratio=a.sinkage, records=a.records,
                                   speed=a.speed)
    last = [-1]

    def progress(frac):
        pct = int(100 * frac)
        if pct // 10 != last[0]:
            last[0] = pct // 10
            print(f"{pct}%", file=sys.stderr, flush=True)

    res = run_frictional_indentation_3d(case, progress=progress)
    out = res.to_dict()
    line = json.dumps(out)
    if a.json_out:
        with open(a.json_out, "a") as fh:
            fh.write(line + "\n")
    print(json.dumps({k: out[k] for k in ("window_means", "r_squared", "slope_ratio", "n_particles", "n_steps",
                                          "cpu_s", "wall_s", "load_average", "extent")}))
    print("Q:", out["load_ratio"])


if __name__ == "__main__":
    main()
