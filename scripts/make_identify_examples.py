"""Write the synthetic test-data files of docs/identification.md (docs/examples/identify/*.csv).

Every file is generated from known parameters plus 2 % Gaussian noise (fixed seeds), so the worked examples can
show what the fits recover.  They are not measurements.

Run:  PYTHONPATH=src python scripts/make_identify_examples.py
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from terramech.identify import PlateCurve, write_plate_curves
from terramech.laws import shear
from terramech.laws.pressure import bekker_for_soil, lsa_for_soil
from terramech.soil import get_soil

OUT = Path(__file__).resolve().parent.parent / "docs" / "examples" / "identify"


def noisy(values: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    return values * (1 + 0.02 * rng.standard_normal(values.shape))


def bevameter_sand1() -> None:
    """Virtual-bevameter format (SI columns): Sand 1 of thesis Table 6.1, two plates, 0 .. 0.98 m (0.7·H)."""
    soil, rng = get_soil("Sand 1"), np.random.default_rng(1)
    z = np.linspace(0.0, 0.7 * soil.hardpan_depth, 15)
    curves = [PlateCurve(z, noisy(lsa_for_soil(z, b, ell, soil), rng), b, ell) for b, ell in ((0.15, 0.3048),
                                                                                             (0.3, 0.6))]
    write_plate_curves(OUT / "bevameter_sand1.csv", curves)


def plates_thailand_clay() -> None:
    """mm / kPa columns: Wong Table 2.3 'Clayey soil 38% (Thailand)' on plates 10, 20, 30 cm wide (L = 2·b)."""
    soil, rng = get_soil("Clayey soil 38% (Thailand)"), np.random.default_rng(2)
    z = np.linspace(0.005, 0.1, 10)
    lines = ["# synthetic: Bekker law of Wong (2001) Table 2.3 'Clayey soil 38% (Thailand)' + 2 % noise",
             "sinkage_mm,pressure_kPa,plate_width_cm,plate_length_cm"]
    for b in (0.1, 0.2, 0.3):
        p = noisy(bekker_for_soil(z, b, soil), rng)
        lines += [f"{zz * 1e3:.1f},{pp / 1e3:.3f},{b * 100:g},{b * 200:g}" for zz, pp in zip(z, p)]
    (OUT / "plates_thailand_clay.csv").write_text("\n".join(lines) + "\n")
    # the same tests with the 20 cm plate only: kc and kphi cannot be separated
    one = lines[:2] + [line for line in lines[2:] if line.split(",")[2] == "20"]
    (OUT / "plates_thailand_clay_20cm.csv").write_text("\n".join(one) + "\n")


def shear_curves(name: str, law, header: str) -> None:
    rng = np.random.default_rng(3)
    j = np.linspace(0.002, 0.12, 12)
    lines = [header, "displacement_mm,shear_stress_kPa,normal_pressure_kPa"]
    for p in (20e3, 50e3, 100e3):
        tau = noisy(law(j, p), rng)
        lines += [f"{jj * 1e3:.2f},{tt / 1e3:.4f},{p / 1e3:g}" for jj, tt in zip(j, tau)]
    (OUT / name).write_text("\n".join(lines) + "\n")


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    bevameter_sand1()
    plates_thailand_clay()
    c, phi = 5e3, math.radians(30.0)
    shear_curves("shear_janosi.csv", lambda j, p: shear.janosi_hanamoto(j, p, c, phi, 0.02),
                 "# synthetic: Janosi-Hanamoto, c = 5 kPa, phi = 30 deg, K = 20 mm, + 2 % noise")
    if hasattr(shear, "wong_oida"):
        shear_curves("shear_hump.csv", lambda j, p: shear.wong_oida(j, p, c, phi, 0.01, 0.6),
                     "# synthetic: Wong-Oida hump, c = 5 kPa, phi = 30 deg, Kw = 10 mm, Kr = 0.6, + 2 % noise")
    for f in sorted(OUT.glob("*.csv")):
        print(f"wrote {f}")


if __name__ == "__main__":
    main()
