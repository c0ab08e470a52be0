"""Held 3D wheel on the frictional soil with a chosen volumetric smoothing (issue 6, session 7; docs/fe_roll_3d.md,
"The held wheel and the volumetric smoothing").  DP thesis match, 8 cells/d, k = 1, push to s/d 0.05, hold 0.5 s.

Usage: ``PYTHONPATH=src python benchmarks/s7_hold3d_smoothing.py SMOOTHING >> FILE.jsonl`` (block-elastic, cell,
none); prints Q at the push's end and Q held / Q at the push's end at every fourth record and at the last.
"""
from __future__ import annotations

import json
import sys
import time

from terramech.fe.soil.frictional import FrictionalIndentation3D, run_frictional_indentation_3d


def main(smoothing: str) -> dict:
    cpu0 = time.process_time()
    res = run_frictional_indentation_3d(FrictionalIndentation3D(
        model="drucker-prager", match="thesis", cells_per_diameter=8, lateral_refinement=1, max_sinkage_ratio=0.05,
        records=20, hold_time=0.5, smoothing=smoothing))
    d = res.to_dict()
    held, q_end = d["hold"]["load_ratio"], d["load_ratio"][-1]
    return {"smoothing": smoothing, "q_end_of_push": q_end,
            "held_fraction": [round(q / q_end, 4) for q in held][::4] + [round(held[-1] / q_end, 4)],
            "window_means": d["window_means"], "cpu_s": round(time.process_time() - cpu0, 1), "n_steps": d["n_steps"]}


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1])))
