"""Frictional rigid-wheel indentation by the plane-strain MPM to s/d 0.1 (issue 6; docs/fe_roll.md, section
"Frictional indentation to s/d 0.1").

Soil of design note case 5 (φ 45°, ψ 0, c/(ρgd) 1.25e-2, E/(ρgd) 10³), wheel d 0.53 m, friction 0.5, the
IndentationCase controls (FLIP 0.95), :func:`terramech.fe.soil.frictional.run_frictional_indentation`.

    PYTHONPATH=src python scripts/fe_roll_frictional_indent.py mohr-coulomb 12
    PYTHONPATH=src python scripts/fe_roll_frictional_indent.py drucker-prager 16 --match thesis --speed 0.025 \
        --json-out benchmarks/results/frictional_indent.jsonl

prints Q/(ρ·g·b·d²) against s/d, the linearity (R², slope ratio of the halves), particles, steps, CPU and wall
time and the load average; ``--json-out`` appends the same as one JSON line.  ``--length 3.2 --depth 1.0``: a
larger soil block (the default 1.6 m × 0.5 m confines the φ = 45° mechanism).  ``MODEL 5 --punch 30``: the
collapse check instead (rough strip on weightless c–φ soil, MC and plane-strain-matched DP should agree).
``--summarise FILE`` prints the tables of docs/fe_roll.md from a ``--json-out`` file.
"""
from __future__ import annotations

import argparse
import json
import sys

from terramech.fe.soil.frictional import FrictionalIndentation, run_frictional_indentation
from terramech.soil.matching import MATCHES


def summarise(path: str) -> None:
    """Print, for every curve in a ``--json-out`` file, Q at s/d 0.02/0.05/0.08/0.1, the window means over s/d
    0-0.02, 0.01-0.04, 0.05-0.1, R² and slope ratio, particles, steps, CPU/wall; then MC/DP window ratios of
    the runs that share grid, speed, smoothing and block (the tables of docs/fe_roll.md)."""
    import numpy as np

    from terramech.fe.roll.cases import window_ratio

    windows = ((0.0, 0.02), (0.01, 0.04), (0.05, 0.0999))
    runs = {}
    with open(path) as fh:
        for line in fh:
            d = json.loads(line)
            if d.get("punch"):
                print(f"punch {d['model']} phi {d['friction_angle_deg']:g} deg, {d['cells_per_half_width']} cells: "
                      f"plateau q/c {d['plateau']:.2f}, CPU {d['cpu_s']} s")
                continue
            c = d["case"]
            law = "MC" if c["model"] == "mohr-coulomb" else f"DP {c['match']}"
            setting = (c["cells_per_diameter"], c["speed"], c.get("smoothing", "block-elastic"),
                       c.get("length", 1.6), c.get("depth", 0.5))
            runs[(law, setting)] = d  # a repeated run replaces the earlier one
    for (law, setting), d in runs.items():
        s, q = np.array(d["sinkage_ratio"]), np.array(d["load_ratio"])
        at = np.interp([0.02, 0.05, 0.08, 0.1], s, q)
        means = [np.mean(np.interp(np.linspace(lo, hi, 401), np.r_[0.0, s], np.r_[0.0, q])) for lo, hi in windows]
        print(f"{law:16s} {setting}: Q {' / '.join(f'{v:.2f}' for v in at)}; means "
              f"{' / '.join(f'{v:.2f}' for v in means)}; R² {d['r_squared']:.3f}, slope ratio "
              f"{d['slope_ratio']:.2f}; {d['n_particles']} particles, {d['n_steps']} steps, CPU {d['cpu_s']} s, "
              f"wall {d['wall_s']} s")
    for (law, setting), d in runs.items():
        if law != "MC":
            continue
        for other, e in runs.items():
            if other[1] == setting and other[0] != "MC":
                r = [window_ratio(np.array(d["sinkage_ratio"]), np.array(d["load_ratio"]),
                                  np.array(e["sinkage_ratio"]), np.array(e["load_ratio"]), lo, hi)
                     for lo, hi in windows]
                print(f"MC / {other[0]} {setting}: {' / '.join(f'{v:.3f}' for v in r)}")


def main(argv=None) -> dict:
    if argv and argv[0] == "--summarise":
        return summarise(argv[1])
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", choices=("mohr-coulomb", "drucker-prager"))
    parser.add_argument("cells", type=int, nargs="?", default=12, help="cells per diameter (default 12)")
    parser.add_argument("--match", default="plane_strain", choices=sorted(MATCHES), help="DP match (default "
                        "plane_strain, the MPM's own)")
    parser.add_argument("--speed", type=float, default=0.05, help="wheel speed [m/s] (default 0.05)")
    parser.add_argument("--records", type=int, default=40)
    parser.add_argument("--length", type=float, default=1.6, help="soil block length [m] (default 1.6)")
    parser.add_argument("--depth", type=float, default=0.5, help="soil block depth [m] (default 0.5)")
    parser.add_argument("--smoothing", default="block-elastic", help="MPM volumetric smoothing (diagnosis)")
    parser.add_argument("--max-sinkage", type=float, default=0.1, help="final s/d (default 0.1)")
    parser.add_argument("--json-out", default=None, help="append the result as one JSON line to this file")
    parser.add_argument("--punch", type=float, default=None, metavar="PHI_DEG",
                        help="instead: the collapse check, a rough strip (B = 1 m, CELLS per half-width) on "
                        "weightless c-phi soil (c 10 kPa, phi PHI_DEG, psi 0, E 50 MPa) to s/B 0.05 (FLIP 0.95): "
                        "MC and the plane-strain-matched DP have the same collapse load in theory")
    args = parser.parse_args(argv)
    if args.punch is not None:
        return punch(args)
    case = FrictionalIndentation(model=args.model, match=args.match, cells_per_diameter=args.cells,
                                 speed=args.speed, records=args.records, max_sinkage_ratio=args.max_sinkage,
                                 smoothing=args.smoothing, length=args.length, depth=args.depth)
    res = run_frictional_indentation(case)
    out = res.to_dict()
    print(f"{args.model} ({args.match if args.model == 'drucker-prager' else 'MC'}), {args.cells} cells/d, "
          f"speed {args.speed} m/s, {args.smoothing}, block {args.length} x {args.depth} m: {res.n_particles} "
          f"particles, {res.n_steps} steps, CPU {res.cpu_time:.1f} s, "
          f"wall {res.wall_time:.1f} s, load average {res.load_average[0]:.2f} -> {res.load_average[1]:.2f}")
    print(f"R^2 of a line over s/d 0-{args.max_sinkage:g}: {res.linearity.r_squared:.4f}; slope ratio of the "
          f"halves: {res.linearity.slope_ratio:.3f}")
    print("s/d       Q/(rho g b d^2)")
    for s, q in zip(res.sinkage_ratio, res.load_ratio):
        print(f"{s:.4f}    {q:.3f}")
    if args.json_out:
        with open(args.json_out, "a") as fh:
            fh.write(json.dumps(out) + "\n")
    return out


def punch(args) -> dict:
    """Plateau q/c of the frictional punch (a diagnostic of the MC/DP ratio at collapse)."""
    import math
    import os
    import time

    from terramech.fe.roll.cases import PunchCase, run_punch
    from terramech.fe.roll.material import MpmSoil
    from terramech.fe.roll.mpm import Controls

    soil = MpmSoil(density=2000.0, youngs_modulus=5e7, poisson_ratio=0.3, cohesion=1e4,
                   friction_angle=math.radians(args.punch), model=args.model)
    load0, cpu = os.getloadavg()[0], time.process_time()
    res = run_punch(PunchCase(cells_per_half_width=args.cells, soil=soil, max_settlement_ratio=0.05,
                              controls=Controls(damping=0.05, flip=0.95), records=args.records))
    out = {"punch": True, "model": args.model, "friction_angle_deg": args.punch, "cells_per_half_width": args.cells,
           "settlement_ratio": [round(float(v), 5) for v in res.settlement_ratio],
           "bearing_ratio": [round(float(v), 3) for v in res.bearing_ratio], "plateau": res.plateau,
           "n_particles": res.n_particles, "n_steps": res.n_steps, "cpu_s": round(time.process_time() - cpu, 1),
           "wall_s": round(res.wall_time, 1), "load_average": (load0, os.getloadavg()[0])}
    print(json.dumps(out))
    if args.json_out:
        with open(args.json_out, "a") as fh:
            fh.write(json.dumps(out) + "\n")
    return out


if __name__ == "__main__":
    main(sys.argv[1:])
