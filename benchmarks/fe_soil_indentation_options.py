"""One plane-strain indentation run (thesis soils, level 0, 10 increments to s/d = 0.1) with the solver options
``stall_tol`` and ``viscous_ratio`` (Duvaut-Lions) of :class:`IndentationInput`; prints a JSON line with the
curve Q/(ρ·g·b·d²), element count, cutbacks, stalled solves, wall and CPU time (docs/fe-soil.md, indentation).

Usage: ``PYTHONPATH=src python benchmarks/fe_soil_indentation_options.py LAW STALL_TOL KIND [VISCOUS_RATIO]``,
e.g. ``mohr-coulomb 1e-5 frictional 10``.
"""

from __future__ import annotations

import json
import sys
import time

from terramech.errors import ConvergenceError
from terramech.fe.soil.indentation import IndentationInput, run_indentation, thesis_soil


def main(argv: list[str]) -> dict:
    law, stall_tol, kind = argv[0], float(argv[1]), argv[2]
    ratio = float(argv[3]) if len(argv) > 3 else 0.0
    wall, cpu = time.perf_counter(), time.process_time()
    inp = IndentationInput(thesis_soil(kind, law=law), max_sinkage_ratio=0.1, increments=10, refinement=0,
                           stall_tol=stall_tol, viscous_ratio=ratio)
    out: dict = dict(law=law, kind=kind, stall_tol=stall_tol, viscous_ratio=ratio)
    try:
        res = run_indentation(inp)
        out.update(ok=True, sinkage_ratio=res.sinkage_ratio.round(4).tolist(),
                   load_ratio=res.load_ratio.round(3).tolist(),
                   elements=res.elements, cutbacks=res.cutbacks, stalled=res.stalled_solves)
    except ConvergenceError as exc:
        out.update(ok=False, error=str(exc))
    out.update(wall_s=round(time.perf_counter() - wall, 1), cpu_s=round(time.process_time() - cpu, 1))
    return out


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1:])))
