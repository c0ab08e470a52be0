"""Cost of one internal-force evaluation of the explicit solver's compiled kernel (terramech.fe.soil.explicit) on
the 3D quarter model's level-0 mesh (528 hex20, 27 points each; the indentation soil of thesis Fig 3.9), for
Mohr-Coulomb and rounded Mohr-Coulomb against Drucker-Prager, the baseline measured in the same run, in small and
finite strain, at two states: the geostatic start (no displacement: every point elastic, the check alone) and a
2 mm random displacement that makes most points plastic (the return).

Usage: ``PYTHONPATH=src python benchmarks/bench_explicit_force.py [REPEATS]``; prints per case the median CPU time of
one evaluation [ms] (process time: the machine's other runs do not count), its ratio to Drucker-Prager in the same
strain and state, and the share of plastic points.  A Drucker-Prager point has no eigen solve, so the ratio is what
the principal stresses of the Mohr-Coulomb check and return cost (session 10: LAPACK ``eigh`` for every 3D point →
a trigonometric elastic check and the Jacobi solve of the finite-strain kernel for the return).
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from dataclasses import replace

import numpy as np

from terramech.fe.soil import _model
from terramech.fe.soil.explicit import ExplicitSolid
from terramech.fe.soil.indentation import IndentationInput, indentation_mesh_3d, thesis_soil
from terramech.fe.soil.material import geostatic_stress, quadrature_points
from terramech.fe.soil.rounded import MCRounding


def _solid(soil, strain):
    mesh = indentation_mesh_3d(IndentationInput(soil, refinement=0, solver="explicit"))
    region, fieldc = _model.solid_field(mesh, "3d")
    depth = np.maximum(-quadrature_points(fieldc[0])[2], 0.0)
    return ExplicitSolid(region, soil, geostatic_stress(soil, depth, 2), strain=strain), fieldc[0].values.shape


def main(repeats: int = 15) -> list[dict]:
    mc = thesis_soil("frictional")
    soils = {"drucker-prager": mc.drucker_prager("thesis"), "mohr-coulomb": mc,
             "rounded MC (25°)": replace(mc, rounding=MCRounding(math.radians(25.0)))}
    rows = []
    for strain, amplitude in [(s, a) for s in ("small", "finite") for a in (0.0, 2e-3)]:
        base = None
        for name, soil in soils.items():
            solid, shape = _solid(soil, strain)
            u = amplitude * np.random.default_rng(7).standard_normal(shape)
            solid.force(u)  # compile (or load the cache)
            times = []
            for _ in range(repeats):
                t0 = time.process_time()
                solid.force(u)
                times.append(time.process_time() - t0)
            ms = 1e3 * statistics.median(times)
            base = base if base is not None else ms
            rows.append(dict(strain=strain, amplitude_m=amplitude, law=name, ms=ms, ratio=ms / base,
                             plastic=solid.plastic_points / solid.stress[0, 0].size))
            print(f"{strain:6s}  u {amplitude:5.0e} m  {name:18s}  {ms:8.1f} ms  x{ms / base:5.2f} of DP  "
                  f"plastic {rows[-1]['plastic']:.0%}", flush=True)
    return rows


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 15)
