"""Time the LSA law on the array sizes the wheel solver uses (design note §5: N = 1000 segments).

Run: PYTHONPATH=src python benchmarks/bench_lsa.py
"""

from __future__ import annotations

import math
import timeit

import numpy as np

from terramech.laws.pressure import _lsa_kernel, lsa, lsa_sinkage

SOIL = (2e3, math.radians(30), 15e3, 10e6, 0.3, 0.5)


def main() -> None:
    n = 1000
    z = np.linspace(0.0, 0.3, n)
    widths = np.linspace(1e-4, 1e-3, n)  # segment lengths dL of a wheel (the plate's smaller side)
    cases = {
        "lsa (validated), 1000 points": lambda: lsa(z, widths, 0.3, *SOIL),
        "lsa kernel (no checks), 1000 points": lambda: _lsa_kernel(z, widths, 0.3, *SOIL, 1.0),
        "lsa (validated), scalar": lambda: lsa(0.1, 0.1, 0.3, *SOIL),
        "lsa_sinkage, 1000 pressures": lambda: lsa_sinkage(np.linspace(0, 1e5, n), 0.1, 0.3, *SOIL),
        "lsa_sinkage, scalar": lambda: lsa_sinkage(5e4, 0.1, 0.3, *SOIL),
    }
    for name, fn in cases.items():
        number = 200
        best = min(timeit.repeat(fn, number=number, repeat=5)) / number
        print(f"{name:40s} {best * 1e6:10.1f} µs per call")


if __name__ == "__main__":
    main()
