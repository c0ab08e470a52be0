"""Diagnostic (not a product feature): the plane-strain explicit indentation with the soil's geometry updated
during the run, to test whether the frictional Mohr-Coulomb curve's breakdown beyond s/d ≈ 0.045 comes from the
small-strain soil (docs/fe-soil.md, the soil6 diagnosis).

Every ``every`` accepted explicit steps the shape-function gradients and integration weights of
:class:`terramech.fe.soil.explicit.ExplicitSolid` are recomputed on the current node positions X + u (a crude
updated-Lagrangian scheme: the strain increment of a step is the symmetric gradient of its displacement
increment on the current configuration; the Cauchy stress is carried without a rotation correction; the body
force stays that of the reference configuration).  The run stops when an element inverts (a zero or negative
integration weight) and prints the curve up to there.  The wheel, contact and loading are those of
``benchmarks/fe_soil_explicit.py`` (level 0, 20 increments, 2000 steps per increment).

Usage: ``PYTHONPATH=src python benchmarks/fe_soil_updated_geometry.py LAW FRICTION [every=50] [dilation=DEG]
[match=NAME] [kind=frictional|cohesive] [level=0] [steps=2000]``, e.g. ``mohr-coulomb 0.5`` (the frictional
thesis soil of docs/fe-soil.md) or ``mohr-coulomb 0.5 kind=cohesive`` (design note case 5, the soil of the MPM
indentation comparison, docs/fe_roll.md); ``every=0`` never updates the geometry: the same explicit run on the
small-strain soil, the like-for-like baseline of an updated run.  Prints one JSON line (Q/(ρgbd²) at each
recorded s/d, the window means over s/d 0.01–0.05 and 0.05–0.1 when the curve reaches them, the element
inversion if any, wall and CPU time, load average).
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from dataclasses import replace

import numpy as np

from terramech.fe.roll.cases import window_mean
from terramech.fe.soil import explicit as ex
from terramech.fe.soil.explicit import ExplicitSettings
from terramech.fe.soil.indentation import IndentationInput, run_indentation, thesis_soil


def current_geometry(region, points: np.ndarray):
    """Shape-function gradients (nbasis, dim, nq, ncells) [1/m] and integration weights (nq, ncells) [m² per
    metre in plane strain] of the region's cells on the node positions ``points`` [m]."""
    dhdr = region.dhdr[..., 0] if region.dhdr.ndim == 4 else region.dhdr
    jac = np.einsum("cai,ajq->qcij", points[region.mesh.cells], dhdr)
    dhdx = np.einsum("ajq,qckj->akqc", dhdr, np.linalg.inv(jac).transpose(0, 1, 3, 2))
    return np.ascontiguousarray(dhdx), np.ascontiguousarray(np.linalg.det(jac) * region.quadrature.weights[:, None])


class _Inverted(RuntimeError):
    pass


def main(argv: list[str]) -> dict:
    options = dict(a.split("=", 1) for a in argv if "=" in a)
    law, friction = [a for a in argv if "=" not in a][:2]
    every = int(options.get("every", 50))
    histories: list = []

    class History(ex.ExplicitHistory):  # keeps a handle on the history, so a stopped run still reports
        def __init__(self, *a, **k):
            super().__init__(*a, **k)
            histories.append(self)

    class Solid(ex.ExplicitSolid):
        def __init__(self, region, soil, stress):
            super().__init__(region, soil, stress)
            self._region, self._reference, self._accepted = region, np.array(region.mesh.points, float), 0

        def accept(self) -> None:
            super().accept()
            self._accepted += 1
            if every and self._accepted % every == 0:
                dhdx, dv = current_geometry(self._region, self._reference + self.u)
                if np.any(dv <= 0):
                    raise _Inverted(f"an element inverted after {self._accepted} steps")
                self.dhdX, self.dV = dhdx, dv

    import terramech.fe.soil.indentation as indentation

    saved = ex.ExplicitHistory, indentation.ExplicitSolid
    ex.ExplicitHistory, indentation.ExplicitSolid = History, Solid
    soil = thesis_soil(options.get("kind", "frictional"))
    if "dilation" in options:
        soil = replace(soil, dilation_angle=math.radians(float(options["dilation"])))
    if law == "drucker-prager":
        soil = soil.drucker_prager(options.get("match", "thesis"))
    inp = IndentationInput(soil, max_sinkage_ratio=0.1, increments=20, refinement=int(options.get("level", 0)),
                           solver="explicit", friction=float(friction),
                           explicit=ExplicitSettings(steps_per_increment=int(options.get("steps", 2000)),
                                                     strict=False))
    out: dict = dict(law=law, friction=float(friction), every=every, options=options,
                     load_before=os.getloadavg()[0])
    wall, cpu = time.perf_counter(), time.process_time()
    try:
        run_indentation(inp)
    except _Inverted as exc:
        out["stopped"] = str(exc)
    finally:
        ex.ExplicitHistory, indentation.ExplicitSolid = saved
    hist = histories[-1]
    scale = soil.unit_weight * inp.width * inp.diameter**2
    out.update(sinkage_ratio=[round(v / inp.diameter, 4) for v in hist.values],
               load_ratio=[round(2 * inp.width * f / scale, 3) for f in hist.forces], steps=hist.steps,
               wall_s=round(time.perf_counter() - wall, 1), cpu_s=round(time.process_time() - cpu, 1),
               load_after=os.getloadavg()[0])
    for low, high in ((0.01, 0.05), (0.05, 0.1)):
        if out["sinkage_ratio"] and max(out["sinkage_ratio"]) >= high - 1e-9:
            out[f"mean_{low:g}_{high:g}"] = round(window_mean(out["sinkage_ratio"], out["load_ratio"], low, high), 4)
    return out


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1:])), flush=True)
