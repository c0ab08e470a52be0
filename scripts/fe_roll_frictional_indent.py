"""Frictional rigid-wheel indentation by the plane-strain MPM (a first look for issue 6, not a validated result).

The felupe model's frictional Mohr-Coulomb curve is usable only to s/d ~0.045 (the soil escapes around the rim,
docs/fe-soil.md); the MPM follows large deformation.  Soil of design note case 5 (φ 45°, ψ 0,
c/(ρgd) 1.25e-2, E/(ρgd) 10³), wheel d 0.53 m, friction 0.5, the IndentationCase defaults (FLIP 0.95).  The MPM
Drucker-Prager cone is the plane-strain match (not the thesis match of case 5).

    PYTHONPATH=src python scripts/fe_roll_frictional_indent.py mohr-coulomb 12

prints Q/(ρ·g·b·d²) against s/d, particles, steps and CPU time.
"""
from __future__ import annotations

import argparse
import math
import time

from terramech.fe.roll.cases import IndentationCase, run_indentation, thesis_soil


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", choices=("mohr-coulomb", "drucker-prager"))
    parser.add_argument("cells", type=int, nargs="?", default=12, help="cells per diameter (default 12)")
    parser.add_argument("--records", type=int, default=20)
    args = parser.parse_args()
    soil = thesis_soil(cohesion_ratio=1.25e-2, friction_angle=math.radians(45.0), model=args.model)
    cpu = time.process_time()
    res = run_indentation(IndentationCase(soil=soil, cells_per_diameter=args.cells, records=args.records))
    cpu = time.process_time() - cpu
    print(f"{args.model}, {args.cells} cells/d: {res.n_particles} particles, {res.n_steps} steps, "
          f"CPU {cpu:.1f} s, wall {res.wall_time:.1f} s")
    print("s/d       Q/(rho g b d^2)")
    for s, q in zip(res.sinkage_ratio, res.load_ratio):
        print(f"{s:.4f}    {q:.3f}")


if __name__ == "__main__":
    main()
