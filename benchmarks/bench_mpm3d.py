"""Cost of the 3D MPM step (numba): particles, nodes and CPU time per step on the rolling half model.

Run: ``PYTHONPATH=src python benchmarks/bench_mpm3d.py [--cells 8] [--lateral 2] [--width 0.16] [--length 3.0]
[--half-width 0.5] [--start 0.74] [--run-time 1180] [--steps 100]``.
Builds the thesis's 3D rolling case (:class:`terramech.fe.roll.cases3d.RollingCase3D`) at the given grid, runs
``--steps`` steps after a warm-up (compilation excluded) and prints particles, nodes, CPU µs per step and per
particle-step, the time step and the projected CPU time of the full run (``--run-time`` T*, thesis 1180).  The
load average is printed because the shared machine's wall times depend on it.
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np

from terramech.constants import GRAVITY
from terramech.fe.roll.cases import RollingCase
from terramech.fe.roll.cases3d import RollingCase3D, _grid3d, rolling_controls_3d
from terramech.fe.roll.contact import ContactLaw
from terramech.fe.roll.kernels import SHAPE_CIRCLE
from terramech.fe.roll.mpm3d import MpmModel3D
from terramech.fe.roll.wheel import RigidBody


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cells", type=int, default=8)
    ap.add_argument("--lateral", type=int, default=2)
    ap.add_argument("--width", type=float, default=0.16)
    ap.add_argument("--length", type=float, default=3.0)
    ap.add_argument("--half-width", type=float, default=0.5)
    ap.add_argument("--start", type=float, default=0.74)
    ap.add_argument("--run-time", type=float, default=1180.0)
    ap.add_argument("--steps", type=int, default=100)
    args = ap.parse_args()
    protocol = RollingCase(cells_per_diameter=args.cells, length=args.length, start=args.start,
                           run_time=args.run_time)
    case = RollingCase3D(protocol, width=args.width, lateral_refinement=args.lateral, soil_half_width=args.half_width)
    pc, geo = case.protocol, case.geometry
    grid = _grid3d(pc.length, pc.depth, case.soil_half_width, geo.diameter, pc.cells_per_diameter,
                   case.lateral_refinement)
    r = geo.radius
    body = RigidBody(SHAPE_CIRCLE, np.array([r, 0.0, 0.0, 0.0]), np.array([pc.start, grid.depth + r - 0.01]),
                     mass=0.5 * case.load / GRAVITY * 10, inertia=1.0, vx=lambda t: pc.velocity, vy=None,
                     omega=None, fy=lambda t: -0.5 * case.load)
    model = MpmModel3D(grid, pc.soil, rolling_controls_3d(pc.controls), body=body, wheel=geo.shape_params(),
                       contact=ContactLaw(0.5))
    for _ in range(3):
        model.step()
    c0, w0 = time.process_time(), time.perf_counter()
    for _ in range(args.steps):
        model.step()
    cpu = (time.process_time() - c0) / args.steps
    wall = (time.perf_counter() - w0) / args.steps
    n_full = math.ceil(pc.run_time * pc.time_unit / model.dt)
    print(f"load average {os.getloadavg()[0]:.2f}; grid h = {grid.cell:.4f} m, hz = {grid.hz:.4f} m, "
          f"{model.n_particles} particles, {grid.n_nodes} nodes")
    print(f"CPU {1e3 * cpu:.2f} ms/step ({1e6 * cpu / model.n_particles:.2f} us per particle-step), "
          f"wall {1e3 * wall:.2f} ms/step; dt = {model.dt:.3e} s; full run {pc.run_time:g} T* = {n_full} steps "
          f"-> {n_full * cpu:.0f} s CPU projected")


if __name__ == "__main__":
    main()
