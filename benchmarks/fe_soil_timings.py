"""Wall times of the finite-element soil cases (issue 6 asks for them in the design note / report).

Run: ``PYTHONPATH=src python benchmarks/fe_soil_timings.py [case ...]`` with cases ``bevameter-ps``,
``bevameter-3d``, ``indent-ps``, ``indent-3d``, ``footing``, ``footing-phi30``, ``stiffness``.  Prints one JSON line per run:
elements, degrees of
freedom, wall and CPU seconds, cutbacks and the curve.  Aims (issue 6): plane-strain curves under 1 minute, 3D
under 15 minutes, on the 2-core project machine.
"""

from __future__ import annotations

import json
import math
import sys
import time


def _report(name, res, cpu, **extra):
    out = {"case": name, "elements": res.elements, "dofs": res.dofs, "wall_s": round(res.wall_time, 1),
           "cpu_s": round(cpu, 1), "cutbacks": res.cutbacks, "newton_iterations": res.newton_iterations,
           "stalled_solves": res.stalled_solves, **extra}
    print(json.dumps(out), flush=True)


def bevameter(geometry: str) -> None:
    from terramech.fe.soil.bevameter import BevameterInput, run_bevameter
    from terramech.fe.soil.material import SoilModel
    from terramech.soil import get_invariant_soil

    table = get_invariant_soil("Wet Clay 1")
    soil = SoilModel.from_soil(table)
    # 3D: the worked example of docs/fe-soil.md (block depth = the Table 6.1 hardpan depth, 0.58 m; far-field
    # growth 1.7: 490 hex20, 7 728 dof)
    domain = table.hardpan_depth / 0.3048 if geometry == "3d" else 4.0
    t = time.process_time()
    growth = 1.7 if geometry == "3d" else 1.3
    res = run_bevameter(BevameterInput(soil, geometry=geometry, max_sinkage=0.05, increments=10, domain=domain,
                                       growth=growth))
    _report(f"bevameter-{geometry} Wet Clay 1 0.15x0.3048 m", res.plate, time.process_time() - t,
            sinkage_m=res.sinkage.round(4).tolist(), pressure_kPa=(res.pressure / 1e3).round(2).tolist())


def indentation() -> None:
    from terramech.fe.soil.indentation import IndentationInput, run_indentation, thesis_soil

    for kind in ("cohesive", "frictional"):
        for law in ("mohr-coulomb", "drucker-prager"):
            t = time.process_time()
            res = run_indentation(IndentationInput(thesis_soil(kind, law=law), refinement=1, increments=10))
            _report(f"indent-ps {kind} {law}", res, time.process_time() - t,
                    s_over_d=res.sinkage_ratio.round(3).tolist(), Q_ratio=res.load_ratio.round(3).tolist())


def indentation_3d() -> None:
    """3D quarter model, cohesive soil, MC, level 0, 20 increments to s/d = 0.1 (contact multiplier 3)."""
    from terramech.fe.soil.indentation import IndentationInput, run_indentation_3d, thesis_soil

    t = time.process_time()
    res = run_indentation_3d(IndentationInput(thesis_soil("cohesive"), refinement=0, increments=20,
                                              contact_multiplier=3.0))
    _report("indent-3d cohesive mohr-coulomb", res, time.process_time() - t,
            s_over_d=res.sinkage_ratio.round(3).tolist(), Q_ratio=res.load_ratio.round(3).tolist())


def footing() -> None:
    from terramech.fe.soil.footing import FootingInput, run_footing
    from terramech.fe.soil.material import SoilModel

    soil = SoilModel(10e6, 0.3, 0.0, cohesion=10e3)
    for level in (0, 1, 2):
        t = time.process_time()
        res = run_footing(FootingInput(soil, refinement=level, increments=10))
        _report(f"footing level {level}", res, time.process_time() - t,
                q_over_c=round(res.collapse_pressure / 10e3, 4), error=round(res.collapse_pressure / 10e3
                                                                             / (2 + math.pi) - 1, 4))


def footing_phi30() -> None:
    from terramech.fe.soil.footing import FootingInput, reference_pressure, run_footing
    from terramech.fe.soil.material import SoilModel

    phi = math.radians(30)
    soil = SoilModel(50e6, 0.3, 1500.0, cohesion=20e3, friction_angle=phi, dilation_angle=phi)
    for level in (0, 1, 2):
        t = time.process_time()
        res = run_footing(FootingInput(soil, width=0.5, refinement=level, increments=10, max_settlement_ratio=0.05))
        _report(f"footing phi=30 level {level}", res, time.process_time() - t,
                q_over_reference=round(res.collapse_pressure / reference_pressure(soil, 0.5), 4))


def stiffness() -> None:
    from terramech.fe.soil.material import SoilModel
    from terramech.fe.soil.plate import PlateInput, plate_stiffness

    soil = SoilModel(20e6, 0.3, 1500.0, cohesion=1e3, friction_angle=math.radians(30))
    t = time.process_time()
    st = plate_stiffness(PlateInput(soil, geometry="3d", refinement=0, domain=14.0))
    _report("stiffness 3d", st.plate, time.process_time() - t, fe_over_gazetas=round(st.ratio, 4))


CASES = {"bevameter-ps": lambda: bevameter("plane-strain"), "bevameter-3d": lambda: bevameter("3d"),
         "indent-ps": indentation, "indent-3d": indentation_3d, "footing": footing, "footing-phi30": footing_phi30,
         "stiffness": stiffness}

if __name__ == "__main__":
    for name in sys.argv[1:] or ["bevameter-ps", "indent-ps"]:
        CASES[name]()
