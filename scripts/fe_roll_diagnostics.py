"""Reproduce the MPM validation numbers of docs/fe_roll.md (Prandtl punch variants, indentation against felupe).

Usage (one heavy run at a time; nice and single-threaded on the shared machine)::

    export OMP_NUM_THREADS=1 NUMBA_NUM_THREADS=1 PYTHONPATH=src
    nice -n 5 python scripts/fe_roll_diagnostics.py punch --cells 10 --flip 1.0 --smoothing block
    nice -n 5 python scripts/fe_roll_diagnostics.py punch --cells 10 --flip 0.95 --smoothing block --stiff 1e8
    nice -n 5 python scripts/fe_roll_diagnostics.py punch --flip 0.9 --smoothing cell --stop-time 0.2 --hold 0.5
    nice -n 5 python scripts/fe_roll_diagnostics.py indent --cells 12
    nice -n 5 python scripts/fe_roll_diagnostics.py roll --cells 12 --psi 10 [--smoothing nodal]
    nice -n 5 python scripts/fe_roll_diagnostics.py felupe --level 2 --increments 20 --raw felupe_l2.txt
    nice -n 5 python scripts/fe_roll_diagnostics.py hold --cells 12 --flip 1.0 [--transfer apic] [--elastic]
    nice -n 5 python scripts/fe_roll_diagnostics.py hold --cells 8 [--smoothing cell]

Prints the plateau (punch) or Q/(ρgbd²) at s/d = 0.01 … 0.1 and its ratio to the felupe curve (indentation), with
particle counts, steps and CPU time.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time

import numpy as np

from terramech.fe.roll.cases import (IndentationCase, PunchCase, RollingCase, rolling_controls, run_indentation,
                                     run_punch, run_rolling, thesis_soil)
from terramech.fe.roll.contact import ContactLaw
from terramech.fe.roll.material import MpmSoil
from terramech.fe.roll.mpm import Controls

#: felupe, plane strain, cohesive thesis soil, MC, refinement 1 (532 quad8; docs/fe_roll.md), s/d = 0.01 … 0.1.
FELUPE_COHESIVE = np.array([1.20, 1.87, 2.26, 2.62, 2.93, 3.13, 3.39, 3.45, 3.57, 3.59])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", choices=["punch", "indent", "roll", "felupe", "hold"])
    ap.add_argument("--cells", type=int, default=10, help="cells per half-footing (punch) or per diameter")
    ap.add_argument("--flip", type=float, default=None,
                    help="FLIP fraction (default: the case's, 1.0 for the punch, 0.95 for indent and hold)")
    ap.add_argument("--transfer", default="flip", choices=["flip", "apic"], help="grid-to-particle transfer")
    ap.add_argument("--smoothing", default=None, help="default: the case's default controls")
    ap.add_argument("--damping", type=float, default=0.05)
    ap.add_argument("--per-cell", type=int, default=2)
    ap.add_argument("--speed", type=float, default=0.05, help="m/s")
    ap.add_argument("--stiff", type=float, default=None, help="punch: Young's modulus [Pa] (settle to s/B 0.01)")
    ap.add_argument("--offset", type=float, default=0.0, help="indent: wheel centre off the middle node [cells]")
    ap.add_argument("--samples", type=int, default=1, help="indent: contact samples per particle face")
    ap.add_argument("--contact", default="particle", choices=["particle", "grid"], help="indent: contact method")
    ap.add_argument("--reach", type=float, default=0.0, help="indent, grid contact: reach [cells]")
    ap.add_argument("--friction", type=float, default=0.5, help="indent: wheel friction")
    ap.add_argument("--psi", type=float, default=0.0, help="roll: dilation angle [deg] (φ = 45°, c/(ρgd) = 0.25)")
    ap.add_argument("--load-ratio", type=float, default=1.9, help="roll: Q/(ρgbd²)")
    ap.add_argument("--length", type=float, default=3.0, help="roll: soil block length [m]")
    ap.add_argument("--run-time", type=float, default=1180.0, help="roll: run time [T*]")
    ap.add_argument("--symmetric", action="store_true", help="indent: half model (symmetry plane x = 0)")
    ap.add_argument("--raw", default=None, help="indent, felupe: write the whole curve to this text file")
    ap.add_argument("--elastic", action="store_true",
                    help="indent, felupe: elastic soil (MPM model 'elastic'; felupe: cohesion x 1e4), same E, ν, ρ")
    ap.add_argument("--max-sinkage", type=float, default=0.1, help="indent, felupe: final s/d")
    ap.add_argument("--hold", type=float, default=0.0, help="punch: hold the footing this long [s] after the push")
    ap.add_argument("--stop-time", type=float, default=0.0,
                    help="punch: half-cosine deceleration of the footing to rest over this time [s] (0: abrupt)")
    ap.add_argument("--hold-sinkage", type=float, default=0.02, help="hold: s/d at which the wheel is held")
    ap.add_argument("--level", type=int, default=1, help="felupe: mesh refinement level")
    ap.add_argument("--increments", type=int, default=20, help="felupe: sinkage increments to s/d 0.1")
    ap.add_argument("--solver", default="implicit", choices=["implicit", "explicit"], help="felupe: solver")
    a = ap.parse_args()
    t0 = time.process_time()
    if a.case == "felupe":
        felupe_reference(a.level, a.increments, a.solver, a.raw, a.elastic, a.max_sinkage)
        return
    if a.case == "hold":
        hold(a)
        return
    if a.case == "roll":
        rc = {} if a.smoothing is None else {"controls": rolling_controls(smoothing=a.smoothing)}
        r = run_rolling(RollingCase(cells_per_diameter=a.cells, load_ratio=a.load_ratio, frames=0, length=a.length,
                                    run_time=a.run_time,
                                    soil=thesis_soil(0.25, math.radians(45.0), math.radians(a.psi)), **rc))
        st = r.steady
        print(f"psi {a.psi:g} deg, smoothing {r.case.controls.smoothing}: steady {st.reached} (change "
              f"{100 * st.relative_change:.1f} %), s/d {st.sinkage_ratio:.4f}, peak {r.peak_sinkage / 0.53:.4f}, "
              f"F/Q {st.force_ratio:.3f}, slip {st.slip:.2f}, heap {r.heap_front:.3f} m, inertia ratio "
              f"{r.inertia_ratio:.1e}; particles {r.n_particles}, steps {r.n_steps}, "
              f"CPU {time.process_time() - t0:.1f} s, wall {r.wall_time:.1f} s")
        return
    ctrl = Controls(damping=a.damping, flip=(1.0 if a.case == "punch" else 0.95) if a.flip is None else a.flip,
                    smoothing=a.smoothing or "block", per_cell=a.per_cell, transfer=a.transfer)
    if a.case == "punch":
        kw = {}
        if a.stiff is not None:
            kw = dict(soil=MpmSoil(density=2000.0, youngs_modulus=a.stiff, poisson_ratio=0.3, cohesion=1e4,
                                   model="drucker-prager"), max_settlement_ratio=0.01)
        r = run_punch(PunchCase(cells_per_half_width=a.cells, controls=ctrl, speed=a.speed, hold_time=a.hold,
                                stop_time=a.stop_time, **kw))
        push = r.time <= r.push_time + 1e-12
        ke_push = float(np.max(r.kinetic_energy[push]))
        print(f"plateau q/c = {r.plateau:.3f} ({100 * (r.plateau / r.prandtl - 1):+.1f} %), particles "
              f"{r.n_particles}, steps {r.n_steps}, CPU {time.process_time() - t0:.1f} s, wall {r.wall_time:.1f} s")
        work = r.work[push][-1]
        print(f"push: max soil KE {ke_push:.3g} J/m, work {work:.4g} J/m, KE/work {ke_push / work:.2e}, q/c at rest "
              f"after the stop {r.bearing_ratio[push][-1]:.3f}")
        if a.hold > 0:
            held = r.time > r.push_time + 1e-12
            print(f"held q/c (last tenth of the hold) {r.held:.3f} = {r.held / r.plateau:.3f} x plateau; "
                  f"max KE in the hold {np.max(r.kinetic_energy[held]):.3g} J/m, at the end {r.kinetic_energy[-1]:.3g}")
            print("held footing, q/c every 0.1 s:", " ".join(
                f"{np.interp(t, r.time[held], r.bearing_ratio[held]):.3f}"
                for t in r.push_time + np.arange(0.0, a.hold + 1e-9, 0.1)))
        return
    d = 0.53
    r = run_indentation(IndentationCase(soil=thesis_soil(model="elastic" if a.elastic else "mohr-coulomb"),
                                        length=4 * d, depth=d, max_sinkage_ratio=a.max_sinkage,
                                        cells_per_diameter=a.cells, records=200, speed=a.speed, controls=ctrl,
                                        grid_offset=a.offset, symmetric=a.symmetric,
                                        contact=ContactLaw(a.friction, samples=a.samples, method=a.contact,
                                                           reach=a.reach)))
    sd = np.arange(1, 11) * 0.1 * a.max_sinkage
    q = np.interp(sd, r.sinkage_ratio, r.load_ratio)
    print(f"particles {r.n_particles}, steps {r.n_steps}, CPU {time.process_time() - t0:.1f} s, "
          f"wall {r.wall_time:.1f} s")
    print("s/d        ", " ".join(f"{s:5.3f}" for s in sd))
    print("MPM        ", " ".join(f"{v:5.3f}" for v in q))
    if not a.elastic and a.max_sinkage == 0.1:
        print("MPM/felupe ", " ".join(f"{v:5.2f}" for v in q / FELUPE_COHESIVE))
    if a.raw:
        np.savetxt(a.raw, np.c_[r.sinkage_ratio, r.load_ratio], header="s/d Q/(rho g b d^2)")


def felupe_reference(level: int, increments: int, solver: str, raw: str | None, elastic: bool = False,
                     max_sinkage: float = 0.1) -> None:
    """The felupe indentation curve of the cohesive thesis soil (Mohr-Coulomb, plane strain) at one mesh level
    (read-only use of :mod:`terramech.fe.soil.indentation`): Q/(ρgbd²) at s/d = 0.01 … 0.1 and the ratio to the
    level-1 values the MPM is compared with (``FELUPE_COHESIVE``)."""
    from terramech.fe.soil.indentation import IndentationInput, run_indentation as felupe_indentation
    from terramech.fe.soil.indentation import thesis_soil as felupe_soil

    t0 = time.process_time()
    soil = felupe_soil("cohesive")
    if elastic:
        soil = dataclasses.replace(soil, cohesion=1e4 * soil.cohesion)
    r = felupe_indentation(IndentationInput(soil, max_sinkage_ratio=max_sinkage, increments=increments,
                                            refinement=level, solver=solver))
    s = np.r_[0.0, r.sinkage_ratio]
    q = np.interp(np.arange(1, 11) * 0.1 * max_sinkage, s, np.r_[0.0, r.load_ratio])
    print(f"felupe level {level} ({solver}, {increments} increments): {r.elements} quad8, {r.nodes} nodes, "
          f"CPU {time.process_time() - t0:.1f} s, wall {r.wall_time:.1f} s")
    print("s/d        ", " ".join(f"{v:5.3f}" for v in np.arange(1, 11) * 0.1 * max_sinkage))
    print("felupe     ", " ".join(f"{v:5.3f}" for v in q))
    if not elastic and max_sinkage == 0.1:
        print("÷ level 1  ", " ".join(f"{v:5.3f}" for v in q / FELUPE_COHESIVE))
    if raw:
        np.savetxt(raw, np.c_[r.sinkage_ratio, r.load_ratio], header="s/d Q/(rho g b d^2)")


def hold(a) -> None:
    """Push the wheel at ``--speed`` to s/d = ``--hold-sinkage`` (default 0.02), then hold it for 0.6 s:
    a quasi-static model keeps its load (a few per cent of relaxation at most) and its soil kinetic energy stays
    of the order of ½·m·V² of the soil moving with the wheel (~0.1 J/m here)."""
    from terramech.constants import GRAVITY
    from terramech.fe.roll.cases import WheelGeometry, _wheel_grid
    from terramech.fe.roll.kernels import SHAPE_CIRCLE
    from terramech.fe.roll.mpm import MpmModel
    from terramech.fe.roll.wheel import RigidBody

    d, v = 0.53, a.speed
    s_hold = a.hold_sinkage * d
    t_hold = s_hold / v
    soil = thesis_soil(model="elastic" if a.elastic else "mohr-coulomb")
    grid = _wheel_grid(4 * d, d, d, a.cells)
    wheel = WheelGeometry(d)
    body = RigidBody(SHAPE_CIRCLE, wheel.shape_params(), np.array([0.5 * grid.length, grid.depth + wheel.radius]),
                     mass=1.0, inertia=1.0, vx=lambda t: 0.0, vy=lambda t: -v if t < t_hold else 0.0,
                     omega=lambda t: 0.0)
    ctrl = Controls(damping=a.damping, flip=0.95 if a.flip is None else a.flip, smoothing=a.smoothing or "block",
                    per_cell=a.per_cell, transfer=a.transfer)
    model = MpmModel(grid, soil, ctrl, body=body, contact=ContactLaw(a.friction), initial_stress="geostatic")
    rgd2 = soil.density * GRAVITY * d * d
    t0 = time.process_time()
    n = int((t_hold + 0.6) / model.dt)
    every = n // 20
    acc, na = 0.0, 0
    # the chord column counts whole particles (±h/4 each): it is within about ±h/2 of the true contact width
    print("t [s]   s/d     Q/(rho g d^2)  soil KE [J/m]  contact chord / 2√(s(d − s))")
    for k in range(n):
        model.step()
        acc += model.contact_resultant[1]
        na += 1
        if (k + 1) % every == 0:
            s = grid.depth + wheel.radius - body.centre[1]
            xs = model.x[np.any(model.fpart != 0.0, axis=1), 0]
            # particles in contact span their centres; each covers half a particle spacing beyond its centre
            chord = np.ptp(xs) + math.sqrt(float(np.median(model.vol))) if xs.size else 0.0
            print(f"{model.time:.3f}  {s / d:.4f}  {acc / na / rgd2:8.3f}       {model.kinetic_energy:8.3g}"
                  f"       {chord / (2 * math.sqrt(s * (d - s))):.3f}")
            acc, na = 0.0, 0
    print(f"particles {model.n_particles}, steps {n}, CPU {time.process_time() - t0:.1f} s")


if __name__ == "__main__":
    main()
