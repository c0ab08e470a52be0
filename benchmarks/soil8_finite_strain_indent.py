"""Plane-strain felupe indentation, small or finite strain (soil8, issue 6 / issue 8 validation step 3).

One run of ``run_indentation(IndentationInput(thesis_soil(KIND, law=LAW, match=MATCH), max_sinkage_ratio=SMAX,
increments=N, refinement=LEVEL, strain=STRAIN, solver=SOLVER))`` (Newton by default; ``solver=explicit``: the
explicit dynamic relaxation with ``ExplicitSettings(steps_per_increment=STEPS, strict=False)``, so that an
increment that does not reach equilibrium is recorded with its out-of-balance ratio instead of stopping the run),
printed as one JSON line: the curve
Q/(ρgbd²) at each s/d reached, the window means over s/d 0.01–0.05 and 0.05–0.1 (``fe.roll.cases.window_mean``,
where the curve reaches them), elements / nodes / dof, cutbacks, stalled solves, Newton iterations, wall and CPU
seconds and the load average before / after.  A run that stops with a ConvergenceError still reports the
increments it converged (``stopped``: the message).

Usage (one run at a time, nice, one thread)::

    OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 MKL_NUM_THREADS=1 PYTHONPATH=src nice -n 5 python \
        benchmarks/soil8_finite_strain_indent.py kind=cohesive law=mohr-coulomb level=1 strain=finite \
        [match=thesis] [increments=20] [smax=0.1] [solver=explicit] [steps=2000] [mass_safety=1.25] \
        >> benchmarks/results/soil8_indent_2026-12-14.jsonl
"""

from __future__ import annotations

import json
import os
import sys
import time

import numpy as np

from terramech.errors import ConvergenceError
from terramech.fe.roll.cases import window_mean
from terramech.fe.soil import _model
from terramech.fe.soil import explicit
from terramech.fe.soil.explicit import ExplicitHistory, ExplicitSettings
from terramech.fe.soil.indentation import IndentationInput, indentation_mesh, run_indentation, thesis_soil

WINDOWS = ((0.01, 0.05), (0.05, 0.1))


def main(argv: list[str]) -> dict:
    a = dict(x.split("=", 1) for x in argv)
    kind, law = a.get("kind", "cohesive"), a.get("law", "mohr-coulomb")
    match, level, strain = a.get("match", "thesis"), int(a.get("level", 0)), a.get("strain", "finite")
    increments, smax = int(a.get("increments", 20)), float(a.get("smax", 0.1))
    solver, steps = a.get("solver", "implicit"), int(a.get("steps", 2000))
    mass = float(a.get("mass_safety", ExplicitSettings().mass_safety))
    inp = IndentationInput(thesis_soil(kind, law=law, match=match), max_sinkage_ratio=smax, increments=increments,
                           refinement=level, strain=strain, solver=solver,
                           explicit=ExplicitSettings(steps_per_increment=steps, strict=False, mass_safety=mass))
    # the force of each converged increment, also for a run that stops early: push_down records 2·b·reaction
    reactions: list = []
    original = _model.reaction

    def reaction(*args, **kwargs):
        value = original(*args, **kwargs)
        reactions.append(value)
        return value

    _model.reaction = reaction
    histories: list = []  # the explicit solver's history, kept for a run that stops early

    class History(explicit.ExplicitHistory):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            histories.append(self)

    explicit.ExplicitHistory = History
    out = dict(kind=kind, law=law, match=match if law == "drucker-prager" else None, level=level, strain=strain,
               solver=solver, steps_per_increment=steps if solver == "explicit" else None,
               mass_safety=mass if solver == "explicit" else None, increments=increments, smax=smax, load_before=round(os.getloadavg()[0], 2))
    mesh = indentation_mesh(inp)
    out.update(elements=mesh.ncells, nodes=mesh.npoints + 1, dofs=2 * (mesh.npoints + 1))
    t0, w0 = time.process_time(), time.perf_counter()
    try:
        res = run_indentation(inp)
        s, q = res.sinkage_ratio, res.load_ratio
        if res.explicit is not None:
            e = res.explicit
            out.update(ok=True, steps=e.steps, ratios=[float(f"{v:.3g}") for v in e.ratios],
                       kinetic_ratios=[float(f"{v:.3g}") for v in e.kinetic_ratios],
                       relax_steps=list(map(int, e.relax_steps)),
                       unbalanced=[int(k) + 1 for k, n in enumerate(e.relax_steps)
                                   if n >= inp.explicit.max_relax_steps])
        else:
            out.update(ok=True, cutbacks=res.cutbacks, stalled=res.stalled_solves, newton=res.newton_iterations)
    except ConvergenceError as exc:
        soil = inp.soil
        forces = 2.0 * inp.width * np.asarray(histories[-1].forces if histories else reactions)
        q = forces / (soil.unit_weight * inp.width * inp.diameter**2)
        s = smax * np.arange(1, len(q) + 1) / increments
        out.update(ok=False, stopped=str(exc))
        if histories:
            out.update(steps=histories[-1].steps, relax_steps=list(map(int, histories[-1].relax_steps)))
    finally:
        _model.reaction = original
        explicit.ExplicitHistory = ExplicitHistory
    out.update(cpu_s=round(time.process_time() - t0, 1), wall_s=round(time.perf_counter() - w0, 1),
               load_after=round(os.getloadavg()[0], 2), sinkage_ratio=[round(float(v), 5) for v in s],
               load_ratio=[round(float(v), 4) for v in q])
    for lo, hi in WINDOWS:
        if len(s) and s[-1] >= hi - 1e-9:
            out[f"mean_{lo}_{hi}"] = round(window_mean(s, q, lo, hi), 4)
    return out


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1:])), flush=True)
