"""The worked example behind `bash scripts/demo.sh`: soils, plate pressure–sinkage curves and wheel traction.

Prints the tables and writes PNG figures with CSV data beside them to the output folder (default ``out/``).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from terramech.figures.plate import THESIS_PLATE, fig_6_5, fig_6_7
from terramech.laws.plate import plate_curve
from terramech.soil import list_soils


def plate_section(out: Path) -> None:
    width, length = THESIS_PLATE
    print(f"\n== Plate {width} x {length} m (thesis virtual bevameter), LSA law, Table 6.1 soils")
    print(f"{'soil':12s} {'c kPa':>6s} {'phi':>5s} {'H m':>5s} {'p(z=2cm) kPa':>13s} {'p(z=10cm) kPa':>14s}"
          f" {'p(0.8H) kPa':>12s}")
    for record in list_soils("invariant"):
        soil = record.soil
        curve = plate_curve(soil, width, length, "lsa", points=801)
        p_at = np.interp([0.02, 0.10], curve.sinkage, curve.pressure) / 1e3
        print(f"{record.name:12s} {soil.cohesion / 1e3:6.2f} {math.degrees(soil.friction_angle):5.1f}"
              f" {soil.hardpan_depth:5.2f} {p_at[0]:13.1f} {p_at[1]:14.1f} {curve.pressure[-1] / 1e3:12.1f}")
    for png, csv_path in (fig_6_5(out), fig_6_7(out)):
        print(f"wrote {png} and {csv_path}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("out"), help="output folder for figures and CSV")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    print("terramech worked example: invariant soils (thesis Table 6.1) and classical terrains (Wong Table 2.3)")
    print(f"{len(list_soils('invariant'))} invariant soils, {len(list_soils('bekker'))} Bekker terrains"
          " (run `terramech soils` for the full list)")
    plate_section(args.out)


if __name__ == "__main__":
    main()
