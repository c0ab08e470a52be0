"""Issue 8: the rolling wheel's steady sinkage against the grid (docs/fe_roll.md, "Steady sinkage resolved by the
grid").

At the thesis's load the plane-strain wheel sinks less than one particle spacing at every affordable grid (the
stored runs: 0.1–0.26 cells at 12–32 cells/d), because at ψ = 0 the plastic flow is isochoric and the area the rut
would miss must stand in the heap: a steady state leaves almost no rut.  The default tests check both on a small
coarse run; the slow test checks the grid convergence of a case whose steady sinkage is resolved (a soft soil,
E/(ρgd) = 50).
"""
from __future__ import annotations

import numpy as np
import pytest

from terramech.errors import ParameterError
from terramech.fe.roll.cases import RollingCase, run_rolling, sinkage_resolution, thesis_soil

#: The small towed run of the default rolling tests (tests/test_fe_roll_mpm.py: 8 cells/d, 480 T*), thesis soil.
SMALL = dict(cells_per_diameter=8, length=1.8, run_time=480.0, frames=0, records=200)
#: A soft soil, E/(ρgd) = 50 (thesis 1000): T* is √20 times longer, so 180 T* are 0.81 m of travel (load ramp
#: 60 T*, 0.27 m).
SOFT_SMALL = dict(cells_per_diameter=8, length=2.1, run_time=180.0, load_ramp=60.0, frames=0, records=200,
                  soil=thesis_soil(stiffness_ratio=50.0))

_RUNS: dict = {}


def _run(name: str, **kw):
    if name not in _RUNS:
        _RUNS[name] = run_rolling(RollingCase(**kw))
    return _RUNS[name]


def test_summary_reports_the_sinkage_in_cells_and_warns_below_one_particle_spacing():
    """The thesis load on the coarse grid sinks the wheel less than one particle spacing (h/2; measured 0.26 cells
    at 8 cells/d, 480 T*) and the summary says so; the soft soil (E/(ρgd) = 50) sinks it more than one spacing
    (measured 1.14 spacings at 8 cells/d, 180 T*, not yet steady) and the summary does not warn.  The reported ratios are the
    sinkage over the run's own cell (exactly)."""
    thesis, soft = _run("thesis", **SMALL), _run("soft", **SOFT_SMALL)
    for res in (thesis, soft):
        s = res.summary()
        assert s["sinkage_cells"] == pytest.approx(res.steady.sinkage / res.cell, rel=1e-12)
        assert s["sinkage_spacings"] == pytest.approx(2.0 * s["sinkage_cells"], rel=1e-12)  # 2 × 2 per cell
    assert thesis.summary()["sinkage_spacings"] < 1.0
    assert "not resolved" in thesis.summary()["resolution_warning"]
    assert soft.summary()["sinkage_spacings"] > 1.0
    assert soft.summary()["resolution_warning"] is None
    assert sinkage_resolution(0.05, 0.04, 2)["resolution_warning"] is None  # 2.5 spacings


def test_rut_area_of_isochoric_plane_strain_rolling_stands_in_the_heap():
    """At ψ = 0 the plastic flow keeps the volume and the elastic volume change is small, so the surface's area
    balance closes: ∫Δy dx over the block (heap ahead + rut behind) is within 15 % of the rut's area (measured
    5.5 %; the rest is the elastic compression under the loaded wheel).  This is why a plane-strain steady state
    (no growing heap) leaves almost no rut and the thesis case's steady sinkage is a fraction of a cell."""
    res = _run("thesis", **SMALL)
    width = float(np.median(np.diff(res.surface_x)))
    dy = res.surface_dy[np.isfinite(res.surface_dy)]
    heap, rut = np.sum(dy[dy > 0]) * width, np.sum(dy[dy < 0]) * width
    assert rut < 0.0 < heap
    assert abs(heap + rut) < 0.15 * abs(rut)



def test_cli_run_reports_the_sinkage_in_cells_and_prints_the_warning_to_stderr(tmp_path):
    """``terramech fe roll run --json --out DIR`` on the small thesis run: the JSON summary carries s/h and the
    warning (measured 0.52 particle spacings), the warning goes to stderr (not into the JSON on stdout), and
    ``--contact-penalty`` reaches the case written to summary.json."""
    import json

    from click.testing import CliRunner

    from terramech.cli import main

    args = ["fe", "roll", "run", "--cells-per-diameter", "8", "--length", "1.8m", "--run-time", "480",
            "--frames", "0", "--contact-penalty", "4", "--out", str(tmp_path), "--json"]
    res = CliRunner().invoke(main, args)
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout.strip().splitlines()[-1])
    assert summary["sinkage_cells"] == pytest.approx(summary["sinkage"] / summary["cell_m"], rel=1e-12)
    assert summary["sinkage_spacings"] < 1.0 and summary["resolution_warning"]
    assert "warning: steady sinkage" in res.stderr and "warning: steady sinkage" not in res.stdout
    assert json.loads((tmp_path / "summary.json").read_text())["case"]["contact_penalty"] == 4.0


def test_rolling_case_rejects_a_contact_penalty_outside_the_stable_range():
    """The contact penalty factor must be in (0, 10] (``ContactLaw``; stable under the soil's Courant limit)."""
    for bad in (0.0, -1.0, 20.0):
        with pytest.raises(ParameterError, match="penalty"):
            RollingCase(contact_penalty=bad)


#: The resolved case of the slow test (docs/fe_roll.md, "Steady sinkage resolved by the grid"): the thesis's cohesive
#: soil and load on a soft soil E/(ρgd) = 50, 5 m block, 680 T* (3.06 m of travel; steady from ~330 T*).
SOFT = dict(length=5.0, run_time=680.0, frames=0, soil=thesis_soil(stiffness_ratio=50.0))


@pytest.mark.slow
def test_resolved_steady_sinkage_and_towing_force_converge_at_two_grid_levels():
    """Issue 8 "results converge with mesh refinement (two levels)" for a case whose steady sinkage is resolved
    (1.5 / 1.9 particle spacings at 12 / 16 cells/d): both runs meet the steady criterion and sink more than one
    particle spacing, s/d agrees within 5 % and F/Q within 15 %.  Measured (roll10, four levels 12 / 16 / 24 / 32
    cells/d): s/d 0.0610 / 0.0595 / 0.0571 / 0.0584 (−2.4, −4.1, +2.3 %), F/Q 0.162 / 0.150 / 0.143 / 0.163
    (−8.0, −4.3, +14 %), all steady (window changes 0.2–0.5 %); 12 + 16 cells/d 113 s CPU.  The bars: 5 % is the
    steady-state tolerance, twice the measured 12/16 change of s/d and above every step between neighbouring
    levels (largest 4.1 %); F/Q is not monotonic and its four values span 14 % (0.143–0.163), so 15 % is the bar
    that every pair of levels meets, not a convergence order."""
    coarse = _run("soft12", cells_per_diameter=12, **SOFT)
    fine = _run("soft16", cells_per_diameter=16, **SOFT)
    for res in (coarse, fine):
        assert res.steady.reached
        assert res.summary()["sinkage_spacings"] > 1.0
    assert fine.steady.sinkage_ratio == pytest.approx(coarse.steady.sinkage_ratio, rel=0.05)
    assert fine.steady.force_ratio == pytest.approx(coarse.steady.force_ratio, rel=0.15)
