"""Identification check on thesis Table 6.1's Sand 1 and Wet Clay 1 (issue 4 report; docs/identification.md).

1. LSA curves (thesis Eq 2.25) of the two soils for two plates, 0.15 × 0.3048 m (the thesis's virtual bevameter)
   and 0.3 × 0.6 m, 20 sinkages each from 1 cm to 0.7·H, with 2 % Gaussian noise on the pressure (seed 1), are
   written as CSV files in the virtual-bevameter format and fitted back with the LSA law (c, φ, H; then c, φ, H, E).
   The same on a shallow range (1-15 cm) shows what a short stroke cannot identify, and the 0.15 m plate alone
   (the thesis's design) what one plate size cannot.
2. The forward bridge gives the Bekker sets (n, kc, kφ) of the two soils for the thesis's 0.215 m and 0.315 m
   wheels (Fig 6.16) over the default working range, with the Chrono SCM arguments.

Run:  PYTHONPATH=src python scripts/identify_table_6_1.py [OUT_DIR]   (OUT_DIR default out/identify)
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from terramech.identify import (PlateCurve, bekker_from_soil, chrono_scm_from_soil, fit_lsa, read_plate_curves,
                                write_plate_curves)
from terramech.laws.pressure import lsa_for_soil
from terramech.soil import get_soil

PLATES = ((0.15, 0.3048), (0.3, 0.6))
WHEELS = (0.215, 0.315)
SHOW = {"cohesion": ("kPa", 1e-3), "friction_angle": ("deg", 180 / math.pi), "hardpan_depth": ("m", 1.0),
        "youngs_modulus": ("MPa", 1e-6)}


def synthetic(soil, z, seed: int | None) -> list[PlateCurve]:
    rng = None if seed is None else np.random.default_rng(seed)
    curves = []
    for b, ell in PLATES:
        p = lsa_for_soil(z, b, ell, soil)
        if rng is not None:
            p = p * (1 + 0.02 * rng.standard_normal(z.size))
        curves.append(PlateCurve(z, p, b, ell))
    return curves


def row(fit, soil) -> str:
    cells = []
    for name in fit.names:
        unit, f = SHOW[name]
        flag = " (not identified)" if name in fit.unidentifiable else ""
        cells.append(f"{name} = {fit[name] * f:.4g} ± {fit.standard_error(name) * f:.2g} {unit} "
                     f"(true {getattr(soil, name) * f:.4g}){flag}")
    return "; ".join(cells) + f"; rms rel. residual {fit.rms_relative_error:.2%}"


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for name in ("Sand 1", "Wet Clay 1"):
        soil = get_soil(name)
        print(f"## {name}: c = {soil.cohesion / 1e3:g} kPa, φ = {math.degrees(soil.friction_angle):g}°, "
              f"H = {soil.hardpan_depth:g} m, ρ = {soil.density:g} kg/m³, E = {soil.youngs_modulus / 1e6:g} MPa "
              f"(assumed), ν = {soil.poisson_ratio:g}")
        for label, z in (("1 cm .. 0.7·H", np.linspace(0.01, 0.7 * soil.hardpan_depth, 20)),
                         ("1 .. 15 cm", np.linspace(0.01, 0.15, 20))):
            path = out / f"{name.lower().replace(' ', '_')}_{'deep' if '0.7' in label else 'shallow'}.csv"
            write_plate_curves(path, synthetic(soil, z, seed=1))
            curves = read_plate_curves(path)
            for fit_e in (False, True):
                t = time.perf_counter()
                fit = fit_lsa(curves, density=soil.density, youngs_modulus=soil.youngs_modulus,
                              poisson_ratio=soil.poisson_ratio, fit_youngs_modulus=fit_e)
                dt = time.perf_counter() - t
                print(f"- {label}, {'c, φ, H, E' if fit_e else 'c, φ, H'} ({path.name}, {dt:.2f} s): "
                      f"{row(fit, soil)}")
            # the thesis's own design: the 0.15 x 0.3048 m plate alone
            fit = fit_lsa(curves[0], density=soil.density, youngs_modulus=soil.youngs_modulus,
                          poisson_ratio=soil.poisson_ratio)
            print(f"- {label}, c, φ, H, 0.15 x 0.3048 m plate only: {row(fit, soil)}")
        for b in WHEELS:
            bridge = bekker_from_soil(soil, b)
            s = bridge.soil
            scm, _ = chrono_scm_from_soil(soil, b)
            print(f"- Bekker for b = {b} m (z = {bridge.sinkage_range[0] * 1e3:.1f}..{bridge.sinkage_range[1] * 1e3:.0f}"
                  f" mm, plates {', '.join(f'{w:.3g}x{ell:.3g}' for w, ell in zip(bridge.widths, bridge.lengths))}"
                  f" m): n = {s.n:.4f}, kc = {s.kc / 1e3:.4g} kN/m^(n+1), kφ = {s.kphi / 1e3:.5g} kN/m^(n+2); "
                  f"largest deviation from LSA {bridge.max_relative_deviation:.1%}; Chrono elastic_K = "
                  f"{scm.elastic_K:.4g} Pa/m")
        print()


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out/identify"))
