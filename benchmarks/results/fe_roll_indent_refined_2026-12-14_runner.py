"""The runner of the refined-grid indentation study of docs/fe_roll.md ("Refined grids, issue 8"): one MPM run of
the cohesive thesis soil (design note case 5), its window ratio over s/d 0.01-0.05 against felupe level 2
(``felupe_cohesive_level2_2026-12-14.txt`` beside this file) and, with ``hold=T``, the load while the wheel is
held for T seconds after the push.  Results: ``fe_roll_indent_refined_2026-12-14.jsonl`` (one line per run).

Usage (one run at a time, nice, one thread)::

    OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 PYTHONPATH=src nice -n 5 python \
        benchmarks/results/fe_roll_indent_refined_2026-12-14_runner.py cells=16 sm=block vf=0.5 [half=1] \
        [smax=0.055] [flip=0.95] [hold=0.3] [out=DIR]

``vf`` = push speed ÷ the default 0.05 m/s; ``half=1`` (default) the half model (``IndentationCase.symmetric``,
the wheel centre on the symmetry plane, like felupe's half model), ``half=0`` the full 4d block; ``sm`` the
volumetric smoothing (``Controls.smoothing``).  Prints one JSON line: particles, steps, CPU and wall seconds,
load average before/after, ``w1`` = MPM ÷ felupe window mean over s/d 0.01-0.05 (push records only),
``end_push`` and ``held`` (Q/(ρgbd²) at the end of the push and at 5 times over the hold).
"""

import json
import os
import sys
import time
from pathlib import Path

import numpy as np

from terramech.fe.roll.cases import IndentationCase, run_indentation, thesis_soil, window_ratio
from terramech.fe.roll.mpm import Controls

a = dict(x.split("=") for x in sys.argv[1:])
cells = int(a.get("cells", 16))
speed = 0.05 * float(a.get("vf", 1))
sm = a.get("sm", "block")
half = a.get("half", "1") == "1"
smax = float(a.get("smax", 0.055))
flip = float(a.get("flip", 0.95))
hold = float(a.get("hold", 0))
out_dir = Path(a.get("out", "."))
tag = a.get("tag", f"c{cells}_{sm}_v{a.get('vf', '1')}_{'h' if half else 'f'}_s{smax}")
d = 0.53
la0 = os.getloadavg()[0]
t0, w0 = time.process_time(), time.perf_counter()
r = run_indentation(IndentationCase(soil=thesis_soil(model="mohr-coulomb"), length=4 * d, depth=d,
                                    max_sinkage_ratio=smax, cells_per_diameter=cells, records=int(200 * smax / 0.1),
                                    speed=speed, controls=Controls(damping=0.05, flip=flip, smoothing=sm),
                                    symmetric=half, hold_time=hold))
cpu, wall = time.process_time() - t0, time.perf_counter() - w0
np.savetxt(out_dir / f"{tag}.txt", np.c_[r.sinkage_ratio, r.load_ratio, r.time, r.kinetic_energy],
           header="s/d, Q/(rho g b d^2), time [s], soil kinetic energy [J/m]")
f = np.loadtxt(Path(__file__).with_name("felupe_cohesive_level2_2026-12-14.txt"))
push = r.time <= smax * d / speed + 1e-9
s, q = r.sinkage_ratio[push], r.load_ratio[push]
res = dict(tag=tag, particles=r.n_particles, steps=r.n_steps, cpu=round(cpu, 1), wall=round(wall, 1),
           load=[round(la0, 2), round(os.getloadavg()[0], 2)],
           w1=round(window_ratio(s, q, f[:, 0], f[:, 1], 0.01, min(0.05, s[-1])), 4))
if hold > 0:
    held = ~push
    res["end_push"] = round(float(q[-1]), 4)
    res["held"] = [round(float(np.interp(t, r.time[held], r.load_ratio[held])), 4)
                   for t in r.time[push][-1] + np.linspace(0.02, hold, 5)]
print(json.dumps(res), flush=True)
