"""MPM ÷ felupe (small and finite strain) window means of the cohesive indentation (soil8, issue 8 step 3).

Reads the MPM curves of the earlier sessions, copied to ``benchmarks/results/soil8_mpm_curves/``:

- ``roll6_*_s0.055.txt`` / ``roll6_*_hold.txt``: the refined-grid runs of docs/fe_roll.md "Refined grids" (one
  line each in ``fe_roll_indent_refined_2026-12-14.jsonl``; half model unless ``_f_``, push to s/d 0.055, columns
  s/d, Q/(ρgbd²), time, kinetic energy; for ``hold`` runs only the push part is used);
- ``roll4_m*.txt``: the full-block runs to s/d 0.1 of docs/fe_roll.md "Indentation against felupe" (12/16/24
  cells/d, FLIP 0.95 / 0.99 / APIC, speeds; columns s/d, Q/(ρgbd²)),

and the felupe curves of ``benchmarks/results/soil8_indent_2026-12-14.jsonl`` (this session's runs, finite and
small strain by level) and, for small strain level 2 (not rerun), ``felupe_cohesive_level2_2026-12-14.txt`` of
the earlier session.  Prints one table line per MPM run: the window means over s/d 0.01–0.05 and 0.05–0.1 (where the run
reaches them) ÷ the felupe means, and as a check of the reading the refined runs' ``w1`` of the jsonl
(MPM ÷ small-strain level 2 over 0.01–0.05).  ``--json FILE`` also writes all ratios.

Usage: ``PYTHONPATH=src python benchmarks/soil8_mpm_vs_finite.py [--level 2] [--json out.json]``
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from terramech.fe.roll.cases import window_mean

HERE = Path(__file__).with_name("results")
WINDOWS = ((0.01, 0.05), (0.05, 0.1))


def felupe_curves() -> dict:
    """{(strain, level): (s/d, Q/(ρgbd²))} of the cohesive Mohr-Coulomb Newton runs (the last of each wins)."""
    out = {}
    for line in (HERE / "soil8_indent_2026-12-14.jsonl").read_text().splitlines():
        r = json.loads(line)
        if (r["kind"] == "cohesive" and r["law"] == "mohr-coulomb" and r.get("ok") and r["smax"] >= 0.1 - 1e-9
                and r.get("solver", "implicit") == "implicit"):
            out[(r["strain"], r["level"])] = (np.asarray(r["sinkage_ratio"]), np.asarray(r["load_ratio"]))
    f = np.loadtxt(HERE / "felupe_cohesive_level2_2026-12-14.txt")  # small strain level 2, not rerun here
    out.setdefault(("small", 2), (f[:, 0], f[:, 1]))
    return out


def mpm_curves() -> dict:
    """{name: (s/d, Q/(ρgbd²))} of the MPM runs (push part only)."""
    out = {}
    for path in sorted((HERE / "soil8_mpm_curves").glob("*.txt")):
        a = np.loadtxt(path)
        s, q = a[:, 0], a[:, 1]
        if a.shape[1] >= 3 and path.stem.endswith("_hold"):  # push to s/d 0.055 at the run's speed, then hold
            push = np.r_[True, np.diff(s) > 0]
            end = np.argmax(~push) if not push.all() else len(s)
            s, q = s[:end], q[:end]
        out[path.stem] = (s, q)
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--level", type=int, default=2)
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    fel = felupe_curves()
    refined = {json.loads(x)["tag"]: json.loads(x) for x in
               (HERE / "fe_roll_indent_refined_2026-12-14.jsonl").read_text().splitlines()}
    refs = [k for k in (("finite", a.level), ("small", a.level)) if k in fel]
    means = {k: [window_mean(*fel[k], lo, hi) for lo, hi in WINDOWS] for k in refs}
    print("felupe window means (s/d 0.01-0.05, 0.05-0.1):",
          {f"{k[0]} L{k[1]}": [round(v, 4) for v in m] for k, m in means.items()})
    rows = {}
    head = "run".ljust(34) + " ".join(f"{k[0][:6]}L{k[1]} {lo}-{hi}".rjust(17) for k in refs for lo, hi in WINDOWS)
    print(head + "   jsonl w1")
    for name, (s, q) in mpm_curves().items():
        ratios = {}
        for k in refs:
            for (lo, hi), m in zip(WINDOWS, means[k]):
                if s[-1] >= hi - 1e-4:
                    ratios[f"{k[0]}_L{k[1]}_{lo}_{hi}"] = window_mean(s, q, lo, min(hi, s[-1])) / m
        tag = name.removeprefix("roll6_")
        w1 = refined.get(tag, {}).get("w1")
        rows[name] = dict(ratios, jsonl_w1=w1)
        cells = []
        for k in refs:
            for lo, hi in WINDOWS:
                v = ratios.get(f"{k[0]}_L{k[1]}_{lo}_{hi}")
                cells.append(("-" if v is None else f"{v:.3f}").rjust(17))
        print(name.ljust(34) + " ".join(cells) + f"   {w1 if w1 is not None else ''}")
    if a.json:
        Path(a.json).write_text(json.dumps(dict(felupe_means={f"{k[0]}_L{k[1]}": m for k, m in means.items()},
                                                ratios=rows), indent=1))


if __name__ == "__main__":
    main()
