"""Frictional indentation (φ 45°, ψ 0, c/(ρgd) 1.25·10⁻²): felupe finite strain against felupe small strain and
the MPM (soil8, issue 6's MPM-MC vs felupe-MC gap).

Reads the felupe runs of ``benchmarks/results/soil8_indent_2026-12-14.jsonl`` (this session; explicit solver,
finite and small strain), the earlier session's small-strain explicit runs to s/d 0.04
(``frictional_felupe_2026-12-14.jsonl``) and the MPM runs (``frictional_indent_2026-12-14.jsonl``, default
block-elastic smoothing, the large 6d × 1.9d block and the 3d × 0.94d block), and prints Q/(ρgbd²) at s/d 0.01,
0.02, …, 0.1 (linear interpolation from zero at zero; ``-`` beyond a curve's end) and the window means over s/d
0.01–0.04 and 0.05–0.1, one line per curve, grouped by law and match.

Usage: ``PYTHONPATH=src python benchmarks/soil8_frictional_compare.py``
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from terramech.fe.roll.cases import window_mean

HERE = Path(__file__).with_name("results")
POINTS = np.round(np.arange(1, 11) * 0.01, 3)
WINDOWS = ((0.01, 0.04), (0.05, 0.1))


def _key(law: str, match) -> str:
    return "MC" if law == "mohr-coulomb" else f"DP {match}"


def curves() -> dict:
    """{group: [(label, s/d, Q/(ρgbd²))]}."""
    out: dict = {}
    for line in (HERE / "soil8_indent_2026-12-14.jsonl").read_text().splitlines():
        r = json.loads(line)
        if r["kind"] != "frictional" or r.get("solver") != "explicit" or not r["sinkage_ratio"]:
            continue
        label = f"felupe {r['strain']} L{r['level']} explicit {r['steps_per_increment']}"
        if not r.get("ok"):
            label += " (stopped)"
        if r.get("unbalanced"):
            label += f" (unbalanced incs {r['unbalanced']})"
        out.setdefault(_key(r["law"], r["match"]), []).append((label, r["sinkage_ratio"], r["load_ratio"]))
    for line in (HERE / "frictional_felupe_2026-12-14.jsonl").read_text().splitlines():
        r = json.loads(line)
        label = f"felupe small L{r['level']} explicit {r['steps_per_increment']} (earlier)"
        out.setdefault(_key(r["law"], r.get("options", {}).get("match", "thesis")), []).append(
            (label, r["sinkage_ratio"], r["load_ratio"]))
    for line in (HERE / "frictional_indent_2026-12-14.jsonl").read_text().splitlines():
        r = json.loads(line)
        case = r.get("case")
        if case is None or case.get("smoothing") != "block-elastic" or case["speed"] != 0.05:
            continue
        label = f"MPM {case['cells_per_diameter']} cells/d, block {case['length']:g} x {case['depth']:g} m"
        out.setdefault(_key(case["model"], case["match"]), []).append((label, r["sinkage_ratio"], r["load_ratio"]))
    return out


def main() -> None:
    print("curve".ljust(58) + " ".join(f"{p:6.2f}" for p in POINTS) + "   " +
          " ".join(f"{lo}-{hi}".rjust(9) for lo, hi in WINDOWS))
    for group, rows in curves().items():
        print(f"--- {group}")
        for label, s, q in rows:
            s, q = np.asarray(s, float), np.asarray(q, float)
            vals = np.interp(POINTS, np.r_[0.0, s], np.r_[0.0, q])
            cells = [f"{v:6.2f}" if p <= s[-1] + 1e-3 else "     -" for p, v in zip(POINTS, vals)]
            means = [f"{window_mean(s, q, lo, hi):9.3f}" if s[-1] >= hi - 1e-3 else "        -" for lo, hi in WINDOWS]
            print(label[:57].ljust(58) + " ".join(cells) + "   " + " ".join(means))


if __name__ == "__main__":
    main()
