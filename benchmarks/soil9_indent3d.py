"""Frictional 3D indentation runs of docs/fe_roll_3d.md, "Frictional indentation in 3D (MC against DP, thesis
match)" and "Affine transfer (APIC) in 3D" (``--transfer apic``, ``--cfl``, ``--speed``): one curve per call,
appended as one JSON line (curve, window means, linearity, mechanism extent, particles, steps, CPU / wall time,
load average) to ``--json-out``; ``--summarise FILE`` prints the table.  ``--stops 0.02,0.04,... --hold 0.5``
runs the push-and-hold staircase (docs/fe_roll_3d.md, "Push-and-hold staircase (session 8)"; each hold ends when
the mean load of the last ``--level-window`` s changes by less than ``--level-tolerance``) and adds the stops
(s/d, pushed and held load, fraction kept, hold time, levelled) and the full record history to the row.

    OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 nice -n 5 env PYTHONPATH=src python benchmarks/soil9_indent3d.py \\
        mohr-coulomb 8 --lateral 2 --json-out benchmarks/results/soil9_indent3d_2026-12-14.jsonl
"""

from __future__ import annotations

import argparse
import json
import sys


def _extras(c: dict) -> str:
    """The controls of case ``c`` that differ from the soil9 defaults, as ", key value" (the APIC transfer has no
    FLIP fraction)."""
    out = ""
    for key, default in (("transfer", "flip"), ("cfl", 0.3), ("flip", 0.95), ("speed", 0.05), ("hold_time", 0.0),
                         ("smoothing", "block-elastic"), ("stops", [])):
        if key == "flip" and c.get("transfer", "flip") == "apic":
            continue
        if c.get(key, default) != default:
            out += f", {key} {c[key]}"
    return out


def _stops(text: str) -> tuple[float, ...]:
    """``--stops 0.02,0.04`` → (0.02, 0.04)."""
    try:
        return tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"comma-separated sinkage ratios expected, got {text!r}") from None


def _print_stops(r: dict) -> None:
    """The staircase table of one result row (``to_dict()``, with stops)."""
    lin = ("–" if r["held_r_squared"] is None else
           f"R² {r['held_r_squared']:.3f}, slope ratio {r['held_slope_ratio']:.2f}")
    print(f"  stops of {_name(r['case'])}, {r['case']['cells_per_diameter']} cells/d, "
          f"k = {r['case']['lateral_refinement']} (held points, Q(0) = 0: {lin}):")
    print("  | s/d | Q pushed (on arrival) | Q held | kept | hold [s] | levelled |")
    for st in r["stops"]:
        print(f"  | {st['sinkage_ratio']:.4f} | {st['arrival_load_ratio']:.3f} | {st['held_load_ratio']:.3f} | "
              f"{st['kept']:.3f} | {st['hold_time_s']:.3f} | {'yes' if st['levelled'] else 'no'} |")


def _name(c: dict) -> str:
    return c["model"] + ("" if c["model"] == "mohr-coulomb" else f" ({c['match']})") + _extras(c)


def _summarise(path: str) -> None:
    rows = [json.loads(line) for line in open(path) if line.strip()]
    print("| run | block [m] | cells/d, k | particles / steps | CPU / wall [s] | load avg | window means "
          "0-0.02 / 0.01-0.04 / 0.05-0.1 | Q at the last record | R², slope ratio | "
          "moved > 5 % of s to (x, depth, z) [m] | held: Q after t [s] / Q at the push's end |")
    for r in rows:
        c = r["case"]
        name = _name(c)
        w = " / ".join(f"{v:.3f}" for v in r["window_means"].values())
        mv = ", ".join(f"{v:.2f}" for v in r["extent"]["moved_m"]["0.05"])
        blk = " × ".join(f"{v:.2f}" for v in r["extent"]["block_m"])
        held = "–"
        if "hold" in r and "stops" not in r:
            h = r["hold"]
            n = len(h["time_s"])
            held = ", ".join(f"{h['time_s'][i]:.2f}: {h['load_ratio'][i] / r['load_ratio'][-1]:.3f}"
                             for i in sorted({round(j * (n - 1) / 3) for j in range(4)}))
        print(f"| {name} | {blk} | {c['cells_per_diameter']}, {c['lateral_refinement']} | "
              f"{r['n_particles']} / {r['n_steps']} | {r['cpu_s']} / {r['wall_s']} | "
              f"{r['load_average'][0]:.1f}–{r['load_average'][1]:.1f} | {w} | "
              f"{r['load_ratio'][-1]:.3f} (s/d {r['sinkage_ratio'][-1]:.4f}) | "
              f"{r['r_squared']:.3f}, {r['slope_ratio']:.2f} | {mv} | {held} |")
    for r in rows:
        if "stops" in r:
            _print_stops(r)


def _plot(path: str, out: str) -> None:
    """Q/(ρgbd²)–s/d of every run in ``path`` (one line each), to ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    count = 0
    for line in open(path):
        if not line.strip():
            continue
        r = json.loads(line)
        c = r["case"]
        name = "MC" if c["model"] == "mohr-coulomb" else f"DP ({c['match']})"
        blk = "" if c["half_length"] == 1.06 else f", block {c['half_length']}×{c['depth']}×{c['half_width']} m"
        style = "-" if c["model"] == "mohr-coulomb" else "--"
        blk += _extras(c)
        label = f"{name}, {c['cells_per_diameter']} cells/d, k={c['lateral_refinement']}{blk}"
        if "stops" in r:  # the staircase: every record (pushed and held) and the held points
            h = r["history"]
            label = label.replace(f", stops {c['stops']}", ", staircase")
            ax.plot(h["sinkage_ratio"], h["load_ratio"], style, lw=0.8, color=plt.cm.tab20(count % 20), label=label)
            ax.plot([s["sinkage_ratio"] for s in r["stops"]], [s["held_load_ratio"] for s in r["stops"]], "s",
                    color=plt.cm.tab20(count % 20), label=f"{label}: held")
        else:
            ax.plot(r["sinkage_ratio"], r["load_ratio"], style, color=plt.cm.tab20(count % 20), label=label)
        count += 1
    ax.set_xlabel("s/d [-]")
    ax.set_ylabel("Q/(ρ g b d²) [-]")
    ax.set_title("3D MPM, frictional soil (φ 45°, ψ 0, c/(ρgd) 0.0125), b/d 0.3")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=130)


def shape_ratio(sinkage_ratio, diameter: float = 0.53, width: float = 0.16):
    """Q_3D / (b · Q'_ps) of the De Beer / Vesić shape estimate in docs/fe-soil.md ("3D frictional: an estimate"):
    sγ·B²·L / (c_l²·b) with c_l = 2√(s(d − s)) the chord, B = min(c_l, b), L = max(c_l, b), sγ = 1 − 0.4 B/L [-]."""
    import numpy as np

    s = np.asarray(sinkage_ratio, float) * diameter
    cl = 2.0 * np.sqrt(s * (diameter - s))
    lo, hi = np.minimum(cl, width), np.maximum(cl, width)
    return (1.0 - 0.4 * lo / hi) * lo**2 * hi / (cl**2 * width)


def _plane_strain(path: str) -> None:
    """The plane-strain large-block curves (3.2 m × 1.0 m) of ``path`` (docs/fe_roll.md): window means, Q at
    the last record, and the same times the shape estimate :func:`shape_ratio` (what a 3D wheel of b/d 0.3
    would carry by the shape alone)."""
    import numpy as np

    from terramech.fe.soil.frictional import window_means

    print("| plane strain run | cells/d | window means | Q at s/d 0.1 | × shape estimate: window means "
          "| at 0.1 |")
    for line in open(path):
        r = json.loads(line)
        c = r.get("case")
        if c is None or c["length"] != 3.2 or c.get("speed") != 0.05:
            continue
        sd, q = np.array(r["sinkage_ratio"]), np.array(r["load_ratio"])
        est = q * shape_ratio(sd, c["diameter"])
        name = "MC" if c["model"] == "mohr-coulomb" else f"DP ({c['match']})"
        w = " / ".join(f"{v:.3f}" for v in window_means(sd, q).values())
        we = " / ".join(f"{v:.3f}" for v in window_means(sd, est).values())
        print(f"| {name} | {c['cells_per_diameter']} | {w} | {q[-1]:.2f} | {we} | {est[-1]:.2f} |")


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
    ap.add_argument("--cfl", type=float, default=0.3)
    ap.add_argument("--flip", type=float, default=0.95)
    ap.add_argument("--transfer", choices=["flip", "apic"], default="flip",
                    help="grid -> particle transfer (apic: affine PIC, --flip unused)")
    ap.add_argument("--hold", type=float, default=0.0,
                    help="hold the wheel this long [s] after the push; with --stops the longest hold at each stop")
    ap.add_argument("--stops", type=_stops, default=(),
                    help="push-and-hold staircase: comma-separated s/d at which the wheel is held (e.g. 0.02,0.04)")
    ap.add_argument("--level-window", type=float, default=0.1,
                    help="level-off window [s] of each hold (and the held load's averaging window)")
    ap.add_argument("--level-tolerance", type=float, default=0.005,
                    help="a hold ends when the window mean changes by less than this fraction (0: hold the full "
                         "--hold); used with --stops only")
    ap.add_argument("--smoothing", default="block-elastic",
                    help="volumetric smoothing: block-elastic (= block at psi 0), cell or none")
    ap.add_argument("--json-out")
    ap.add_argument("--summarise")
    ap.add_argument("--plot", help="with --summarise: draw every curve of the file to this PNG")
    ap.add_argument("--plane-strain", help="print the plane-strain large-block curves of this JSONL file with the "
                                           "shape estimate")
    a = ap.parse_args(argv)
    if a.plane_strain:
        _plane_strain(a.plane_strain)
        return
    if a.summarise:
        _summarise(a.summarise)
        if a.plot:
            _plot(a.summarise, a.plot)
        return
    if a.model is None:
        ap.error("model required")
    from terramech.fe.soil.frictional import FrictionalIndentation3D, run_frictional_indentation_3d

    case = FrictionalIndentation3D(model=a.model, match=a.match, cells_per_diameter=a.cells,
                                   lateral_refinement=a.lateral, half_length=a.half_length, depth=a.depth,
                                   half_width=a.half_width, max_sinkage_ratio=a.sinkage, records=a.records,
                                   speed=a.speed, cfl=a.cfl, flip=a.flip, transfer=a.transfer,
                                   hold_time=a.hold, smoothing=a.smoothing, stops=a.stops,
                                   **({"level_window": a.level_window, "level_tolerance": a.level_tolerance}
                                      if a.stops else {}))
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
    if "hold" in out:
        print("held Q:", out["hold"]["load_ratio"])
    if "stops" in out:
        _print_stops(out)


if __name__ == "__main__":
    main()
