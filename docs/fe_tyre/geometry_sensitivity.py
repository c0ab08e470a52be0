"""Sensitivity of the [0,0] lateral and torsional modes (and the rotary inertia) to the section geometry.

The study behind the section-geometry decision in ``RESULTS.md`` ("Section geometry"): each variant changes one
(or two) ``TyreSection`` fields from the previous default section (no turn-up, 7.5 mm sidewall), with last
session's identified design variables (A_belt 1e-7 m², A_carcass 5.11e-7 m², C10 0.861 MPa long-term), 240 kPa,
follower inflation.  ``--quick`` (default): diameters 0 and 1 only (the [0,0] lateral and torsional, [1,1] and
[1,0] modes), a few seconds per variant; ``--full``: the 16 Table 4.2 frequencies and the objective (Eq 4.2) for
the variants that decided the geometry, ~1 min each.  One ccx job at a time unless ``--workers 2``.

Run from the repository root::

    PYTHONPATH=src nice -n 5 env OMP_NUM_THREADS=1 python docs/fe_tyre/geometry_sensitivity.py --quick \
        --csv docs/fe_tyre/geometry_sensitivity_quick.csv
"""

from __future__ import annotations

import argparse
import csv
import resource
import time

import numpy as np

from terramech.fe.tyre.geometry import TyreSection
from terramech.fe.tyre.identify import matched_frequencies, objective, table_4_2
from terramech.fe.tyre.modal import FAMILY_LATERAL, FAMILY_RADIAL, FAMILY_TORSIONAL, modal_analysis
from terramech.fe.tyre.model import TyreModel, mass_properties

#: the section used before this study (turn-up and sidewall were then not parameters / 7.5 mm)
PREVIOUS = dict(turnup_radius=None, sidewall_thickness=0.0075)
#: last session's identified design variables (docs/fe_tyre/superseded_7p5mm/identify_result.json)
IDENTIFIED = dict(belt_area=1e-7, carcass_area=5.10972e-07, c10=860904.0)

QUICK = [
    ("previous section", {}, {}),
    ("sidewall 6.0 mm", dict(sidewall_thickness=0.006), {}),
    ("sidewall 9.0 mm", dict(sidewall_thickness=0.009), {}),
    ("bead 12 mm", dict(bead_thickness=0.012), {}),
    ("bead 20 mm", dict(bead_thickness=0.020), {}),
    ("inner liner 2.0 mm", dict(inner_thickness=0.0020), {}),
    ("inner liner 3.5 mm", dict(inner_thickness=0.0035), {}),
    ("clamp r 0.230 m", dict(bead_clamp_radius=0.230), {}),
    ("clamp r 0.245 m", dict(bead_clamp_radius=0.245), {}),
    ("tread over carcass 15.5 mm", dict(tread_thickness=0.0155), {}),
    ("tread over carcass 19.5 mm", dict(tread_thickness=0.0195), {}),
    ("belt half width 75 mm", dict(belt_half_width=0.075), {}),
    ("belt half width 85 mm", dict(belt_half_width=0.085), {}),
    ("widest point r 0.308 m", dict(max_width_radius=0.308), {}),
    ("turn-up to r 0.27 m", dict(turnup_radius=0.27), {}),
    ("turn-up to r 0.29 m", dict(turnup_radius=0.29), {}),
    ("turn-up to r 0.31 m", dict(turnup_radius=0.31), {}),
    ("turn-up 0.29 m + sidewall 6.0 mm", dict(turnup_radius=0.29, sidewall_thickness=0.006), {}),
    ("C10 x 0.8", {}, dict(c10=0.8 * IDENTIFIED["c10"])),
    ("A_belt 2e-7 m2", {}, dict(belt_area=2e-7)),
    ("A_carcass 1e-6 m2", {}, dict(carcass_area=1e-6)),
]

FULL = [
    ("previous section", {}, {}),
    ("turn-up 0.29 m", dict(turnup_radius=0.29), {}),
    ("turn-up 0.29 m, C10 x 0.8", dict(turnup_radius=0.29), dict(c10=0.8 * IDENTIFIED["c10"])),
    ("turn-up 0.29 m, C10 x 0.9", dict(turnup_radius=0.29), dict(c10=0.9 * IDENTIFIED["c10"])),
    ("turn-up 0.29 m + sidewall 6 mm", dict(turnup_radius=0.29, sidewall_thickness=0.006), {}),
    ("turn-up 0.29 m + sidewall 6 mm, C10 x 0.9", dict(turnup_radius=0.29, sidewall_thickness=0.006),
     dict(c10=0.9 * IDENTIFIED["c10"])),
]


def variant_model(section_changes: dict, material_changes: dict, n_meridional: int, n_tread: int) -> TyreModel:
    """The previous section with ``section_changes``, the identified materials with ``material_changes``."""
    section = TyreSection(**{**PREVIOUS, **section_changes})
    return TyreModel(section=section).with_materials(**{**IDENTIFIED, **material_changes}).with_mesh(
        n_meridional=n_meridional, n_tread=n_tread)


def _cpu() -> float:
    """CPU time [s] of this process and its finished children (the ccx runs)."""
    child = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + child.ru_utime + child.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", action="store_true", help="all 16 frequencies and the objective")
    ap.add_argument("--quick", action="store_true", help="diameters 0 and 1 (default)")
    ap.add_argument("--n-meridional", type=int, default=48)
    ap.add_argument("--n-tread", type=int, default=2)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--run-dir", default="out/geometry_sensitivity")
    ap.add_argument("--csv", required=True)
    args = ap.parse_args()
    targets = table_4_2()
    variants = FULL if args.full else QUICK
    rows = []
    for k, (name, sec, mat) in enumerate(variants):
        model = variant_model(sec, mat, args.n_meridional, args.n_tread)
        t0, c0 = time.perf_counter(), _cpu()
        diameters = targets.diameters if args.full else (0, 1)
        res = modal_analysis(model, 240e3, f"{args.run_dir}/{'full' if args.full else 'quick'}_{k:02d}",
                             diameters=diameters, n_modes=6, workers=args.workers)
        lat, tor = res.find(0, 0, FAMILY_LATERAL).frequency, res.find(0, 0, FAMILY_TORSIONAL).frequency
        row = {"variant": name, "lateral_00_Hz": round(lat, 3), "torsional_00_Hz": round(tor, 3),
               "torsional_over_lateral": round(tor / lat, 4),
               "rotary_inertia_kgm2": round(mass_properties(model).rotary_inertia, 4)}
        if args.full:
            f = matched_frequencies(res, targets)
            dev = 100 * (f / targets.frequency - 1)
            row["objective_Hz"] = round(objective(f, targets), 3)
            row["max_abs_deviation_percent"] = round(float(np.abs(dev).max()), 2)
            for idx in range(0, 16):
                if idx < 2 or idx % 2 == 0:
                    c, m, fam = targets.c[idx], targets.m[idx], targets.family[idx]
                    row[f"dev_{c}{m}{fam[0]}_percent"] = round(float(dev[idx]), 2)
        else:
            row["pitch_11_Hz"] = round(res.find(1, 1, FAMILY_LATERAL).frequency, 3)
            row["radial_10_Hz"] = round(res.find(1, 0, FAMILY_RADIAL).frequency, 3)
        row["wall_s"] = round(time.perf_counter() - t0, 1)
        row["cpu_s"] = round(_cpu() - c0, 2)
        rows.append(row)
        print(row, flush=True)
    with open(args.csv, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
