"""Time one explicit MPM step (numba back-end) per particle on the rolling-wheel model (design note case 6).

Run: PYTHONPATH=src python benchmarks/bench_mpm.py
Target (2-core machine, unloaded): well under 1 µs per particle and step for Drucker-Prager soil with the wheel in
contact, so that the thesis run at 12 cells per diameter (about 3 000 particles, 17 000 steps) takes about a
minute.
"""

from __future__ import annotations

import time

from terramech.fe.roll.cases import RollingCase, WheelGeometry, _wheel_grid
from terramech.fe.roll.contact import ContactLaw
from terramech.fe.roll.kernels import SHAPE_CIRCLE
from terramech.fe.roll.mpm import MpmModel
from terramech.fe.roll.wheel import RigidBody

import numpy as np


def main() -> None:
    for cpd in (8, 12, 16):
        case = RollingCase(cells_per_diameter=cpd)
        grid = _wheel_grid(case.length, case.depth, case.wheel.diameter, cpd)
        body = RigidBody(SHAPE_CIRCLE, WheelGeometry().shape_params(), np.array([case.start, grid.depth + 0.26]),
                         mass=1e4, inertia=10.0, vx=lambda t: case.velocity, vy=None, omega=None,
                         fy=lambda t: -case.load)
        model = MpmModel(grid, case.soil, case.controls, body=body, contact=ContactLaw())
        for _ in range(20):  # compile and settle
            model.step()
        n = 300
        t0 = time.perf_counter()
        for _ in range(n):
            model.step()
        dt = (time.perf_counter() - t0) / n
        print(f"{cpd:3d} cells/d: {model.n_particles:6d} particles, {dt * 1e3:7.3f} ms/step, "
              f"{dt / model.n_particles * 1e9:7.1f} ns per particle-step")


if __name__ == "__main__":
    main()
