"""The worked example behind `bash scripts/demo.sh`: soils, plate curves, wheel traction, lateral force, multi-pass.

Prints result tables and writes PNG figures with their CSV data to the output folder (default ``out/``):
a representative subset of the thesis's chapter-6 figures (`terramech figures --out DIR` draws them all).
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

import terramech as tm
from terramech.figures import generate
from terramech.wheel import multipass
from terramech.laws.plate import plate_curve
from terramech.soil import list_soils

#: the figures the demo draws (thesis numbering)
DEMO_FIGURES = ["6.5", "6.7", "6.15", "6.16", "6.18", "6.20", "6.24", "6.29"]
WHEEL_1 = tm.RigidWheel.from_diameter(0.8728, 0.315, name="Wheel 1")  # thesis §6.3.2


def plate_section() -> None:
    width, length = 0.15, 0.3048
    print(f"\n== Plate {width} x {length} m (thesis virtual bevameter, §6.2.2), LSA law, Table 6.1 soils")
    print(f"{'soil':12s} {'c kPa':>6s} {'phi':>5s} {'H m':>5s} {'p(z=2cm) kPa':>13s} {'p(z=10cm) kPa':>14s}"
          f" {'p(0.8H) kPa':>12s}")
    for record in list_soils("invariant"):
        soil = record.soil
        curve = plate_curve(soil, width, length, "lsa", points=801)
        p_at = np.interp([0.02, 0.10], curve.sinkage, curve.pressure) / 1e3
        print(f"{record.name:12s} {soil.cohesion / 1e3:6.2f} {math.degrees(soil.friction_angle):5.1f}"
              f" {soil.hardpan_depth:5.2f} {p_at[0]:13.1f} {p_at[1]:14.1f} {curve.pressure[-1] / 1e3:12.1f}")


def wheel_section() -> None:
    slips = np.array([-0.3, -0.1, 0.0, 0.05, 0.1, 0.2, 0.4, 0.6])
    for soil_name in ("Wet Clay 1", "Loam", "Sand 2"):
        soil = tm.get_soil(soil_name)
        for plate in ("segment", "patch"):
            res = tm.solve(WHEEL_1, soil, 4e3, slips, plate=plate)
            print(f"\n== {WHEEL_1.name} (d 0.8728 m, b 0.315 m), 4 kN on {soil_name}, LSA, {plate} plates;"
                  f" static sinkage {1e3 * float(res.static_sinkage.flat[0]):.1f} mm")
            print(f"{'slip':>6s} {'DP N':>8s} {'thrust N':>9s} {'Rc N':>8s} {'torque Nm':>10s} {'Fz N':>8s}"
                  f" {'z_dyn mm':>9s}")
            for k, i in enumerate(slips):
                print(f"{i:6.2f} {res.drawbar_pull[k]:8.1f} {res.thrust[k]:9.1f} {res.compaction_resistance[k]:8.1f}"
                      f" {res.torque[k]:10.1f} {res.vertical_force[k]:8.1f} {1e3 * res.dynamic_sinkage[k]:9.1f}")
    angles = np.radians([0.0, 5.0, 10.0, 20.0])
    res = tm.solve(WHEEL_1, tm.get_soil("Loam"), 4e3, 0.2, angles)
    print("\n== Lateral force, Wheel 1, 4 kN on Loam, slip 0.2 (thesis §6.3, Eq 6.10-6.18)")
    for k, a in enumerate(angles):
        print(f"slip angle {math.degrees(a):4.0f} deg: Fy = {float(np.ravel(res.lateral_force)[k]):8.1f} N"
              f" (soil {float(np.ravel(res.lateral_force_soil)[k]):7.1f}, bulldozing"
              f" {float(np.ravel(res.lateral_force_bulldozing)[k]):7.1f})")
    front, rear = multipass(WHEEL_1, tm.get_soil("Wet Clay 1"), 4e3, 0.2, passes=2, plate="patch")
    print(f"\n== Multi-pass, Wheel 1, 4 kN on Wet Clay 1, slip 0.2, patch plates (thesis §6.5):"
          f" front DP {float(front.drawbar_pull):.0f} N, rear DP {float(rear.drawbar_pull):.0f} N")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("out"), help="output folder for figures and CSV")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    print("terramech worked example: invariant soils (thesis Table 6.1) and classical terrains (Wong Table 2.3)")
    print(f"{len(list_soils('invariant'))} invariant soils, {len(list_soils('bekker'))} Bekker terrains"
          " (run `terramech soils` for the full list)")
    plate_section()
    wheel_section()
    start = time.perf_counter()
    paths = generate(args.out, DEMO_FIGURES)
    print(f"\n== Thesis figures {', '.join(DEMO_FIGURES)} ({time.perf_counter() - start:.1f} s):")
    for path in paths:
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
