"""Time :func:`terramech.solve` on the thesis's curves (one curve = one load, many slips, N = 1000 segments).

Run: PYTHONPATH=src python benchmarks/bench_wheel.py
"""

from __future__ import annotations

import timeit

import numpy as np

from terramech import PneumaticTyre, RigidWheel, TreadedWheel, get_soil, solve


def main() -> None:
    clay, loam = get_soil("Wet Clay 1"), get_soil("Loam")
    wheel = RigidWheel.from_diameter(0.8728, 0.315)
    slips = np.linspace(-0.5, 0.8, 131)
    cases = {
        "rigid, 131 slips, segment": lambda: solve(wheel, clay, 4000.0, slips),
        "rigid, 131 slips, patch": lambda: solve(wheel, clay, 4000.0, slips, plate="patch"),
        "rigid, 131 slips, enforce": lambda: solve(wheel, clay, 4000.0, slips, vertical_balance="enforce"),
        "treaded, 131 slips": lambda: solve(TreadedWheel(0.4364, 0.315, 0.03, 0.3), loam, 1e4, slips),
        "tyre Cz 1e5, 131 slips": lambda: solve(PneumaticTyre(0.3899, 0.267, 1e5), loam, 4000.0, slips),
        "rigid, 1 slip": lambda: solve(wheel, clay, 4000.0, 0.2),
        "rigid, 13 angles x 131 slips": lambda: solve(wheel, clay, 4000.0, slips, np.radians(
            np.arange(0.0, 31.0, 2.5))[:, None]),
    }
    for name, fn in cases.items():
        number = 5
        best = min(timeit.repeat(fn, number=number, repeat=3)) / number
        print(f"{name:38s} {best * 1e3:9.2f} ms")


if __name__ == "__main__":
    main()
