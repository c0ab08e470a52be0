"""Fast wheel kernel against the thesis scheme: speed and accuracy in one run on one machine (issue 5).

Measures, single core (the process is pinned to one CPU where the OS allows):

(a) the thesis scheme as the solver implements it (``terramech.wheel.solve``: N = 1000 segments, Brent on the
    load), and
(b) the kernel at default accuracy (``terramech.wheel.kernel``), as a simulator uses it (problem built once,
    ``kernel.evaluate``; and the stepping interface), and as a one-shot ``kernel.solve`` (problem built per call),

for one operating point and for a 101-point drawbar-pull curve (slip −0.5 … 0.9), with the accuracy of each
against a converged reference (the kernel at accuracy 1e-13, which tests/test_kernel.py checks against adaptive
quadrature).  Timings are repeated; the medians, the spread (min…max over the repeats) and the speed-up ratios
of the medians are printed.  The machine may be shared: read the spread.

Run:  PYTHONPATH=src python benchmarks/bench_kernel.py [--repeat 15] [--quick]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from typing import Any, Callable

import numpy as np

from terramech.soil.database import get_soil
from terramech.wheel import RigidWheel, solve
from terramech.wheel import kernel as K
from terramech.wheel.stepping import WheelStepper

SLIPS = np.linspace(-0.5, 0.9, 101)
LOAD = 4000.0  # N (thesis §6.3: 4 kN)
WHEELS = {"d0.8728 b0.215": RigidWheel(0.4364, 0.215), "d0.8728 b0.315": RigidWheel(0.4364, 0.315)}
THESIS_SOILS = ("Sand 1", "Sand 2", "Sand 3", "Sand 4", "Loam", "Sandy Loam", "Wet Loam", "Wet Clay 1",
                "Wet Clay 2", "Wet Clay 3")
TIMED_SOILS = ("Sand 1", "Loam", "Wet Clay 1")
REFERENCE_ACCURACY = 1e-13
QUANTITIES = ("drawbar_pull", "torque", "dynamic_sinkage", "static_sinkage")


def pin_one_core() -> str:
    """Pin the process to one CPU (Linux); return a description."""
    try:
        cpu = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
        return f"pinned to CPU {cpu}"
    except (AttributeError, OSError):
        return "not pinned (no sched_setaffinity)"


def timed(fn: Callable[[], Any], repeat: int, min_time: float = 0.05) -> tuple[float, float, float]:
    """(median, min, max) seconds per call over ``repeat`` batches of calls lasting >= ``min_time`` each."""
    fn()
    n, t = 1, 0.0
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        t = time.perf_counter() - t0
        if t >= min_time:
            break
        n *= 2
    samples = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        samples.append((time.perf_counter() - t0) / n)
    return statistics.median(samples), min(samples), max(samples)


def errors(result: Any, reference: Any) -> dict[str, float]:
    """Largest relative error of each quantity over the points.

    Drawbar pull and torque cross zero on a slip curve, where a pointwise relative error means nothing: their
    error is taken relative to max(|value|, 1e-3·max|value over the curve|).
    """
    out = {}
    for q in QUANTITIES:
        a, r = np.ravel(getattr(result, q)), np.ravel(getattr(reference, q))
        floor = 1e-3 * np.max(np.abs(r))
        out[q] = float(np.max(np.abs(a - r) / np.maximum(np.abs(r), floor)))
    return out


def accuracy_table(quick: bool) -> None:
    soils = THESIS_SOILS[:3] if quick else THESIS_SOILS
    print(f"\nAccuracy against the converged reference (kernel, accuracy {REFERENCE_ACCURACY:g}); "
          f"load {LOAD:g} N, 101 slips −0.5…0.9, pressure law LSA, plate 'segment' (N = 1000 integrand)")
    print(f"{'wheel':16s} {'soil':12s} | {'thesis scheme (N = 1000)':^44s} | {'kernel (default accuracy)':^44s}")
    print(f"{'':29s} | " + " ".join(f"{q[:10]:>10s}" for q in QUANTITIES) + " | "
          + " ".join(f"{q[:10]:>10s}" for q in QUANTITIES))
    worst = {"thesis": dict.fromkeys(QUANTITIES, 0.0), "kernel": dict.fromkeys(QUANTITIES, 0.0)}
    for wname, wheel in WHEELS.items():
        for sname in soils:
            soil = get_soil(sname)
            try:
                ref = K.solve(wheel, soil, LOAD, SLIPS, accuracy=REFERENCE_ACCURACY)
            except ValueError as exc:  # e.g. the wheel digs in at 0.9 slip on this soil
                print(f"{wname:16s} {sname:12s} | skipped: {str(exc)[:80]}")
                continue
            e_thesis = errors(solve(wheel, soil, LOAD, SLIPS), ref)
            e_kernel = errors(K.solve(wheel, soil, LOAD, SLIPS), ref)
            for key, e in (("thesis", e_thesis), ("kernel", e_kernel)):
                for q in QUANTITIES:
                    worst[key][q] = max(worst[key][q], e[q])
            print(f"{wname:16s} {sname:12s} | " + " ".join(f"{e_thesis[q]:10.1e}" for q in QUANTITIES) + " | "
                  + " ".join(f"{e_kernel[q]:10.1e}" for q in QUANTITIES))
    print(f"{'worst':29s} | " + " ".join(f"{worst['thesis'][q]:10.1e}" for q in QUANTITIES) + " | "
          + " ".join(f"{worst['kernel'][q]:10.1e}" for q in QUANTITIES))


def speed_table(repeat: int, quick: bool) -> None:
    wheel = WHEELS["d0.8728 b0.215"]
    soils = TIMED_SOILS[:1] if quick else TIMED_SOILS
    print(f"\nTimings, single core, {repeat} repeats: median [min … max] per call; speed-up = thesis median / "
          "kernel median")
    for sname in soils:
        soil = get_soil(sname)
        pb = K.problem(wheel, soil)
        stepper = WheelStepper(wheel, soil)
        loads = LOAD * (1.0 + 0.01 * np.sin(np.arange(64)))  # changing loads: a new static root every call
        state = {"k": 0}

        def step_changing() -> None:
            state["k"] = (state["k"] + 1) % loads.size
            stepper.step(loads[state["k"]], 0.2)

        rows = {
            "thesis scheme, 1 point (solve, N=1000)": lambda: solve(wheel, soil, LOAD, 0.2),
            "kernel, 1 point (kernel.solve, one-shot)": lambda: K.solve(wheel, soil, LOAD, 0.2),
            "kernel, 1 point (kernel.evaluate, problem reused)": lambda: K.evaluate(pb, LOAD, 0.2),
            "kernel, 1 point (stepper, new load each call)": step_changing,
            "kernel, 1 point (stepper, same load: no root)": lambda: stepper.step(LOAD, 0.2),
            "thesis scheme, 101-point curve (solve)": lambda: solve(wheel, soil, LOAD, SLIPS),
            "kernel, 101-point curve (kernel.solve, one-shot)": lambda: K.solve(wheel, soil, LOAD, SLIPS),
            "kernel, 101-point curve (kernel.evaluate)": lambda: K.evaluate(pb, LOAD, SLIPS),
            "kernel NumPy back-end, 101-point curve": lambda: K.evaluate(pb, LOAD, SLIPS, backend="numpy"),
        }
        res = {name: timed(fn, repeat) for name, fn in rows.items()}
        print(f"\n  soil {sname}, wheel d = 0.8728 m, b = 0.215 m, load {LOAD:g} N, slip 0.2 (curve: −0.5…0.9)")
        base_point = res["thesis scheme, 1 point (solve, N=1000)"][0]
        base_curve = res["thesis scheme, 101-point curve (solve)"][0]
        for name, (med, lo, hi) in res.items():
            base = base_curve if "curve" in name else base_point
            per_point = med / (SLIPS.size if "curve" in name else 1)
            print(f"  {name:52s} {med * 1e6:11.1f} µs [{lo * 1e6:9.1f} … {hi * 1e6:9.1f}]  "
                  f"{per_point * 1e6:8.2f} µs/point  {1 / per_point:10.0f} points/s  ×{base / med:7.1f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15, help="timing repeats (median taken)")
    parser.add_argument("--quick", action="store_true", help="fewer soils (smoke run)")
    args = parser.parse_args()
    where = pin_one_core()
    try:
        load = os.getloadavg()
        load_text = f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} CPUs"
    except OSError:
        load_text = "load average unknown"
    print(f"bench_kernel: {platform.processor() or platform.machine()}, Python {platform.python_version()}, "
          f"{where}, {load_text}; kernel back-end {K._backend('auto')}, default accuracy {K.DEFAULT_ACCURACY:g} "
          f"({K.graded_rule(K.DEFAULT_ACCURACY).size} nodes per interval)")
    accuracy_table(args.quick)
    speed_table(args.repeat, args.quick)
    try:
        load = os.getloadavg()
        print(f"\nload average at the end: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    except OSError:
        pass


if __name__ == "__main__":
    main()
