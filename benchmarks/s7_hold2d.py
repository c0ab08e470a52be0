"""Held wheel on the frictional soil in plane strain (issue 6, session 7): push to s/d 0.05 at the indentation
controls, hold 0.5 s, and report Q/(ρgbd²) along the hold as a fraction of Q at the end of the push.

The 3D quarter model loses 60-80 % of its load in such a hold (docs/fe_roll_3d.md, "Affine transfer (APIC) in
3D"); this is the same check on the plane-strain model whose curves docs/fe_roll.md reports.

Usage: ``PYTHONPATH=src python benchmarks/s7_hold2d.py MODEL MATCH CELLS [SPEED [HOLD [DILATION_DEG]]] >> FILE.jsonl``
(session 8: DILATION_DEG = 45 gives the associated soil, whose held load a stable (Drucker) material keeps)
"""
from __future__ import annotations

import json
import os
import sys
import time

import numpy as np

from terramech.fe.roll.cases import INDENTATION_CONTROLS, IndentationCase, run_indentation
from terramech.fe.soil.frictional import mpm_soil


def main(model: str, match: str, cells: int, speed: float = 0.05, hold: float = 0.5,
         dilation_deg: float = 0.0) -> dict:
    soil = mpm_soil(model, match, dilation_angle=np.radians(dilation_deg))
    load0, cpu0 = os.getloadavg()[0], time.process_time()
    res = run_indentation(IndentationCase(soil=soil, cells_per_diameter=cells, max_sinkage_ratio=0.05, speed=speed,
                                          records=20, controls=INDENTATION_CONTROLS, hold_time=hold))
    t_push = 0.05 * 0.53 / speed
    cut = t_push * (1.0 + 0.5 / 20)  # half a record interval past the push (records are t_push/20 apart)
    push, held = res.time <= cut, res.time > cut
    q_end = float(res.load_ratio[push][-1])
    out = {"model": model, "match": match, "cells_per_diameter": cells, "speed": speed, "hold_s": hold,
           "dilation_deg": dilation_deg,
           "q_end_of_push": round(q_end, 4),
           "held_time_s": [round(float(t - t_push), 4) for t in res.time[held]],
           "held_fraction": [round(float(q / q_end), 4) for q in res.load_ratio[held]],
           "push_curve": [[round(float(s), 5), round(float(q), 4)]
                          for s, q in zip(res.sinkage_ratio[push], res.load_ratio[push])],
           "n_particles": res.n_particles, "n_steps": res.n_steps, "cpu_s": round(time.process_time() - cpu0, 1),
           "wall_s": round(res.wall_time, 1), "load_average": (load0, os.getloadavg()[0])}
    return out


if __name__ == "__main__":
    args = sys.argv[1:]
    print(json.dumps(main(args[0], args[1], int(args[2]), *(float(a) for a in args[3:]))))
