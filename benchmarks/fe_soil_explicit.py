"""One plane-strain indentation curve with the explicit quasi-static solver (thesis soils, b/d = 0.3, to s/d = 0.1);
prints a JSON line (and a progress line per increment on stderr): Q/(ρ·g·b·d²) at each increment, the out-of-balance ratio and kinetic-energy fraction reached,
steps, element count, wall and CPU time and the load average (docs/fe-soil.md, explicit solver).

Usage: ``PYTHONPATH=src python benchmarks/fe_soil_explicit.py KIND LAW [STEPS_PER_INCREMENT] [INCREMENTS] [LEVEL]
[SOLVER] [GEOMETRY] [key=value ...]``, e.g. ``frictional drucker-prager 2000 20 0``; SOLVER ``implicit`` runs Newton
on the same input; GEOMETRY ``3d`` runs the 3D quarter model (contact multiplier 3, as its other runs).  Options:
``match=NAME`` (MC → DP match, default thesis), ``dilation=DEG`` (MC dilation angle ψ instead of the thesis's 0),
``rounding=DEG`` (rounded Mohr-Coulomb with that Lode transition angle θT, :mod:`terramech.fe.soil.rounded`),
``max_sd=X`` (final s/d, default 0.1), ``contact=X`` (contact multiplier), ``friction=X`` (wheel–soil
friction, default 0.5), ``max_relax=N`` (ExplicitSettings.max_relax_steps), ``mass_safety=X`` (ExplicitSettings.mass_safety, default
1.25), ``strain=small|finite`` (IndentationInput.strain), ``length=X`` / ``depth=X`` (soil block half length and
depth in wheel diameters, default 2 and 1).
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from dataclasses import replace

from terramech.errors import ConvergenceError
from terramech.fe.soil.explicit import ExplicitSettings
from terramech.fe.soil.indentation import IndentationInput, run_indentation, run_indentation_3d, thesis_soil


def main(argv: list[str]) -> dict:
    options = dict(a.split("=", 1) for a in argv if "=" in a)
    argv = [a for a in argv if "=" not in a]
    kind, law = argv[0], argv[1]
    steps = int(argv[2]) if len(argv) > 2 else 2000
    increments = int(argv[3]) if len(argv) > 3 else 20
    level = int(argv[4]) if len(argv) > 4 else 0
    solver = argv[5] if len(argv) > 5 else "explicit"
    geometry = argv[6] if len(argv) > 6 else "plane-strain"
    wall, cpu = time.perf_counter(), time.process_time()
    soil = thesis_soil(kind)
    if "dilation" in options:
        soil = replace(soil, dilation_angle=math.radians(float(options["dilation"])))
    if law == "drucker-prager":
        soil = soil.drucker_prager(options.get("match", "thesis"))
    elif "rounding" in options:
        from terramech.fe.soil.rounded import MCRounding

        soil = replace(soil, rounding=MCRounding(math.radians(float(options["rounding"]))))
    contact = float(options.get("contact", 3.0 if geometry == "3d" else 10.0))
    inp = IndentationInput(soil, max_sinkage_ratio=float(options.get("max_sd", 0.1)), increments=increments,
                           refinement=level, solver=solver, contact_multiplier=contact,
                           friction=float(options.get("friction", 0.5)),
                           domain_length=float(options.get("length", 2.0)) * 0.53,
                           domain_depth=float(options.get("depth", 1.0)) * 0.53,
                           strain=options.get("strain", "small"),
                           explicit=ExplicitSettings(steps_per_increment=steps, strict=False,
                                                     max_relax_steps=int(options.get("max_relax", 20000)),
                                                     mass_safety=float(options.get("mass_safety", 1.25))))
    out: dict = dict(kind=kind, law=law, solver=solver, steps_per_increment=steps, increments=increments,
                     level=level, geometry=geometry, options=options, load_before=os.getloadavg()[0])
    try:
        def progress(k: int) -> None:  # one line a finished increment on stderr: long 3D runs show their pace
            print(f"increment {k}/{increments}: CPU {time.process_time() - cpu:.0f} s, "
                  f"wall {time.perf_counter() - wall:.0f} s", file=sys.stderr, flush=True)

        res = (run_indentation_3d if geometry == "3d" else run_indentation)(inp, progress=progress)
        out.update(ok=True, sinkage_ratio=res.sinkage_ratio.round(4).tolist(),
                   load_ratio=res.load_ratio.round(4).tolist(), elements=res.elements, dofs=res.dofs)
        if res.explicit is not None:
            e = res.explicit
            out.update(out_of_balance=[float(f"{r:.2e}") for r in e.ratios],
                       kinetic_ratio=[float(f"{r:.2e}") for r in e.kinetic_ratios], relax_steps=e.relax_steps,
                       steps=e.steps)
        else:
            out.update(cutbacks=res.cutbacks)
    except ConvergenceError as exc:
        out.update(ok=False, error=str(exc))
    out.update(wall_s=round(time.perf_counter() - wall, 1), cpu_s=round(time.process_time() - cpu, 1),
               load_after=os.getloadavg()[0])
    return out


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1:])), flush=True)
