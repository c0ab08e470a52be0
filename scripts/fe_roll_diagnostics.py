"""Reproduce the MPM validation numbers of docs/fe_roll.md (Prandtl punch variants, indentation against felupe).

Usage (one heavy run at a time; nice and single-threaded on the shared machine)::

    export OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 PYTHONPATH=src
    nice -n 5 python scripts/fe_roll_diagnostics.py punch --cells 10 --flip 1.0 --smoothing block
    nice -n 5 python scripts/fe_roll_diagnostics.py punch --cells 10 --flip 0.95 --smoothing block --stiff 1e8
    nice -n 5 python scripts/fe_roll_diagnostics.py indent --cells 12

Prints the plateau (punch) or Q/(ρgbd²) at s/d = 0.01 … 0.1 and its ratio to the felupe curve (indentation), with
particle counts, steps and CPU time.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from terramech.fe.roll.cases import IndentationCase, PunchCase, run_indentation, run_punch, thesis_soil
from terramech.fe.roll.material import MpmSoil
from terramech.fe.roll.mpm import Controls

#: felupe, plane strain, cohesive thesis soil, MC, refinement 1 (532 quad8; docs/fe_roll.md), s/d = 0.01 … 0.1.
FELUPE_COHESIVE = np.array([1.20, 1.87, 2.26, 2.62, 2.93, 3.13, 3.39, 3.45, 3.57, 3.59])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", choices=["punch", "indent"])
    ap.add_argument("--cells", type=int, default=10, help="cells per half-footing (punch) or per diameter")
    ap.add_argument("--flip", type=float, default=1.0)
    ap.add_argument("--smoothing", default="block")
    ap.add_argument("--damping", type=float, default=0.05)
    ap.add_argument("--per-cell", type=int, default=2)
    ap.add_argument("--speed", type=float, default=0.05, help="m/s")
    ap.add_argument("--stiff", type=float, default=None, help="punch: Young's modulus [Pa] (settle to s/B 0.01)")
    a = ap.parse_args()
    ctrl = Controls(damping=a.damping, flip=a.flip, smoothing=a.smoothing, per_cell=a.per_cell)
    t0 = time.process_time()
    if a.case == "punch":
        kw = {}
        if a.stiff is not None:
            kw = dict(soil=MpmSoil(density=2000.0, youngs_modulus=a.stiff, poisson_ratio=0.3, cohesion=1e4,
                                   model="drucker-prager"), max_settlement_ratio=0.01)
        r = run_punch(PunchCase(cells_per_half_width=a.cells, controls=ctrl, speed=a.speed, **kw))
        print(f"plateau q/c = {r.plateau:.3f} ({100 * (r.plateau / r.prandtl - 1):+.1f} %), particles "
              f"{r.n_particles}, steps {r.n_steps}, CPU {time.process_time() - t0:.1f} s, wall {r.wall_time:.1f} s")
        return
    d = 0.53
    r = run_indentation(IndentationCase(soil=thesis_soil(model="mohr-coulomb"), length=4 * d, depth=d,
                                        cells_per_diameter=a.cells, records=100, speed=a.speed, controls=ctrl))
    q = np.interp(np.arange(1, 11) * 0.01, r.sinkage_ratio, r.load_ratio)
    print(f"particles {r.n_particles}, steps {r.n_steps}, CPU {time.process_time() - t0:.1f} s, "
          f"wall {r.wall_time:.1f} s")
    print("s/d        ", " ".join(f"{s:5.2f}" for s in np.arange(1, 11) * 0.01))
    print("MPM        ", " ".join(f"{v:5.2f}" for v in q))
    print("MPM/felupe ", " ".join(f"{v:5.2f}" for v in q / FELUPE_COHESIVE))


if __name__ == "__main__":
    main()
