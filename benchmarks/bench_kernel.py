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
import warnings
from typing import Any, Callable

import numpy as np

from terramech.soil.database import get_soil
from terramech.wheel import PneumaticTyre, RigidWheel, TreadedWheel, VoidsNotFilledWarning, solve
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


def timed(fn: Callable[[], Any], repeat: int, min_time: float = 0.05) -> tuple[float, float, float, float]:
    """(median, min, max) wall seconds and median CPU seconds per call over ``repeat`` batches of calls lasting
    >= ``min_time`` each.  The CPU time (process_time) excludes the time other processes hold the core."""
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
    wall, cpu = [], []
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        for _ in range(n):
            fn()
        wall.append((time.perf_counter() - t0) / n)
        cpu.append((time.process_time() - c0) / n)
    return statistics.median(wall), min(wall), max(wall), statistics.median(cpu)


def errors(result: Any, reference: Any) -> dict[str, float]:
    """Largest relative error of each quantity over the points of a curve.

    Drawbar pull is the difference thrust − compaction resistance and crosses zero on a slip curve, where a
    pointwise relative error means nothing: its error is relative to |thrust| + |compaction resistance| at that
    point.  Torque crosses zero near zero slip: relative to max(|T|, 1 % of max |T| over the curve).  Sinkages:
    plain relative errors.
    """
    out = {}
    for q in QUANTITIES:
        a, r = np.ravel(getattr(result, q)), np.ravel(getattr(reference, q))
        if q == "drawbar_pull":
            scale = np.abs(np.ravel(reference.thrust)) + np.abs(np.ravel(reference.compaction_resistance))
        elif q == "torque":
            scale = np.maximum(np.abs(r), 1e-2 * np.max(np.abs(r)))
        else:
            scale = np.abs(r)
        out[q] = float(np.max(np.abs(a - r) / scale))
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


def options_table() -> None:
    """The same comparison for the other model options (one soil each, thesis wheel)."""
    w = WHEELS["d0.8728 b0.215"]
    cases = [
        ("treaded h=0.03 v=0.3", TreadedWheel(w.radius, w.width, 0.03, 0.3), "Loam", {}),
        ("treaded, inner voids", TreadedWheel(w.radius, w.width, 0.03, 0.3), "Loam", {"void_geometry": "inner"}),
        ("tyre Cz=2e5 N/m", PneumaticTyre(w.radius, w.width, vertical_stiffness=2e5), "Sandy Loam", {}),
        ("plate patch", w, "Wet Clay 1", {"plate": "patch"}),
        ("no rubber friction", w, "Sand 2", {"rubber_friction": False}),
        ("Fz = W enforced", w, "Wet Clay 2", {"vertical_balance": "enforce"}),
        ("Bekker law", w, "Sandy loam 15% (LLL)", {"pressure_law": "bekker"}),
        ("Bekker, n = 0.2", w, "Sandy loam 22% (LLL)", {"pressure_law": "bekker"}),
    ]
    print(f"\nOther options (load {LOAD:g} N except as noted, 101 slips −0.5…0.9, slip angle 0.1 rad)")
    for label, wheel, sname, kw in cases:
        soil = get_soil(sname)
        load = 2000.0 if "Bekker" in label else LOAD
        try:
            ref = K.solve(wheel, soil, load, SLIPS, 0.1, accuracy=REFERENCE_ACCURACY, **kw)
        except ValueError as exc:
            print(f"{label:22s} {sname[:12]:12s} | skipped: {str(exc)[:80]}")
            continue
        e_thesis = errors(solve(wheel, soil, load, SLIPS, 0.1, **kw), ref)
        e_kernel = errors(K.solve(wheel, soil, load, SLIPS, 0.1, **kw), ref)
        print(f"{label:22s} {sname[:12]:12s} | " + " ".join(f"{e_thesis[q]:10.1e}" for q in QUANTITIES) + " | "
              + " ".join(f"{e_kernel[q]:10.1e}" for q in QUANTITIES))


def speed_table(repeat: int, quick: bool) -> None:
    wheel = WHEELS["d0.8728 b0.215"]
    soils = TIMED_SOILS[:1] if quick else TIMED_SOILS
    print(f"\nTimings, single core, {repeat} repeats: wall median [min … max] per call, CPU-time median; speed-up "
          "= thesis wall median / kernel wall median (and the same ratio of CPU medians); points/s from the wall "
          "median")
    for sname in soils:
        soil = get_soil(sname)
        pb = K.problem(wheel, soil)
        c0, t0 = time.process_time(), time.perf_counter()
        stepper = WheelStepper(wheel, soil)  # builds the static-sinkage table of the load
        built = (time.perf_counter() - t0, time.process_time() - c0)
        rooted = WheelStepper(wheel, soil, load_table=False)
        plain = WheelStepper(wheel, soil, rubber_friction=False)
        loads = LOAD * (1.0 + 0.01 * np.sin(np.arange(64)))  # changing loads: a new static sinkage every call
        check_stepper(stepper, wheel, soil, loads)

        def changing(st: WheelStepper) -> Callable[[], Any]:
            state = {"k": 0}

            def call() -> None:
                state["k"] = (state["k"] + 1) % loads.size
                st.step(loads[state["k"]], 0.2)
            return call

        rows = {
            "thesis scheme, 1 point (solve, N=1000)": lambda: solve(wheel, soil, LOAD, 0.2),
            "kernel, 1 point (kernel.solve, one-shot)": lambda: K.solve(wheel, soil, LOAD, 0.2),
            "kernel, 1 point (kernel.evaluate, problem reused)": lambda: K.evaluate(pb, LOAD, 0.2),
            "kernel, 1 point (stepper, new load each call)": changing(stepper),
            "kernel, 1 point (stepper, new load, root search)": changing(rooted),
            "kernel, 1 point (stepper, same load)": lambda: stepper.step(LOAD, 0.2),
            "kernel, 1 point (stepper, new load, no rubber fric.)": changing(plain),
            "thesis scheme, 101-point curve (solve)": lambda: solve(wheel, soil, LOAD, SLIPS),
            "kernel, 101-point curve (kernel.solve, one-shot)": lambda: K.solve(wheel, soil, LOAD, SLIPS),
            "kernel, 101-point curve (kernel.evaluate)": lambda: K.evaluate(pb, LOAD, SLIPS),
            "kernel NumPy back-end, 101-point curve": lambda: K.evaluate(pb, LOAD, SLIPS, backend="numpy"),
        }
        res = {name: timed(fn, repeat) for name, fn in rows.items()}
        print(f"\n  soil {sname}, wheel d = 0.8728 m, b = 0.215 m, load {LOAD:g} N, slip 0.2 (curve: −0.5…0.9); "
              f"stepper built in {built[0] * 1e3:.1f} ms wall, {built[1] * 1e3:.1f} ms CPU (load table: "
              f"{int(stepper.static_table[0])} panels)")
        base_point = res["thesis scheme, 1 point (solve, N=1000)"]
        base_curve = res["thesis scheme, 101-point curve (solve)"]
        print(f"  {'':52s} {'wall median [min … max] µs':>36s} {'CPU µs':>10s} {'µs/point':>9s} "
              f"{'CPU µs/pt':>9s} {'points/s':>9s} {'×wall':>7s} {'×CPU':>7s}")
        for name, (med, lo, hi, cpu) in res.items():
            base = base_curve if "curve" in name else base_point
            points = SLIPS.size if "curve" in name else 1
            per_point = med / points
            print(f"  {name:52s} {med * 1e6:11.1f} [{lo * 1e6:9.1f} … {hi * 1e6:9.1f}] {cpu * 1e6:10.1f} "
                  f"{per_point * 1e6:9.2f} {cpu / points * 1e6:9.2f} {1 / per_point:9.0f} {base[0] / med:7.1f} "
                  f"{base[3] / cpu:7.1f}")


def check_stepper(stepper: WheelStepper, wheel: Any, soil: Any, loads: np.ndarray) -> None:
    """Largest relative difference between the stepper (load table) and kernel.solve (root search) at the timed
    loads, slips −0.5…0.9: the table's sinkage is within 1e-12, the root search's within ~1e-11."""
    slips = SLIPS[::10]
    ref = K.solve(wheel, soil, loads[:, None], slips[None, :])
    worst = dict.fromkeys(QUANTITIES, 0.0)
    for k, load in enumerate(loads):
        for j, slip in enumerate(slips):
            f = stepper.step(load, slip)
            at = {q: float(np.asarray(getattr(ref, q))[k, j]) for q in QUANTITIES + ("thrust", "compaction_resistance")}
            for q in QUANTITIES:  # drawbar pull relative to |thrust| + |compaction resistance| (as errors())
                scale = abs(at["thrust"]) + abs(at["compaction_resistance"]) if q == "drawbar_pull" else abs(at[q])
                worst[q] = max(worst[q], abs(f[q] - at[q]) / scale)
    print(f"\n  stepper (load table) vs kernel.solve (root search), {loads.size} loads x {slips.size} slips: "
          + ", ".join(f"{q} {v:.1e}" for q, v in worst.items()))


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
    if not args.quick:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", VoidsNotFilledWarning)
            options_table()
    speed_table(args.repeat, args.quick)
    try:
        load = os.getloadavg()
        print(f"\nload average at the end: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    except OSError:
        pass


if __name__ == "__main__":
    main()
