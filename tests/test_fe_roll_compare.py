"""The rolling FE ↔ semi-analytical comparison (thesis Fig 6.14): the soil mapping, the free-rolling point of the
semi-analytical wheel and the ``terramech fe roll compare`` command on a tiny rolling case."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from terramech import RigidWheel, solve
from terramech.errors import ParameterError
from terramech.fe.roll.cases import thesis_soil
from terramech.fe.roll.compare import FeSteady, invariant_soil, semi_analytical_point

D, B = 0.53, 0.16


def test_invariant_soil_takes_the_fe_parameters_and_the_block_depth_as_hardpan():
    """c, φ, ψ, E, ν, ρ are carried over; H is the FE soil depth, μ the FE wheel friction, K the given value."""
    fe = thesis_soil(0.25, math.radians(45.0), math.radians(10.0))
    soil = invariant_soil(fe, 0.5, shear_modulus=0.02, tyre_friction=0.5)
    assert (soil.cohesion, soil.friction_angle, soil.dilation_angle) == (fe.cohesion, fe.friction_angle,
                                                                         fe.dilation_angle)
    assert (soil.youngs_modulus, soil.poisson_ratio, soil.density) == (fe.youngs_modulus, fe.poisson_ratio,
                                                                       fe.density)
    assert (soil.hardpan_depth, soil.shear_modulus, soil.tyre_friction) == (0.5, 0.02, 0.5)


def test_towed_semi_analytical_wheel_is_solved_at_zero_torque_and_sinks_more_under_more_load():
    """The towed point is the slip where the semi-analytical torque vanishes (a free wheel, like the FE towed
    wheel); there −DP > 0 (rolling resistance) and the sinkage is the static one (Eq 6.6 leaves i <= 0 unchanged);
    more load gives more sinkage (thesis Fig 6.14 is monotonic)."""
    soil = invariant_soil(thesis_soil(), 0.5)
    low = semi_analytical_point(soil, D, B, 1.5)
    high = semi_analytical_point(soil, D, B, 1.9)
    load = 1.9 * soil.density * 9.81 * B * D ** 2
    direct = solve(RigidWheel.from_diameter(D, B), soil, load, high.slip)
    assert abs(float(direct.torque)) < 1e-6 * load * D
    assert high.slip <= 0.0
    assert high.sinkage_ratio == pytest.approx(float(direct.dynamic_sinkage) / D, rel=1e-12)
    assert high.sinkage_ratio == pytest.approx(high.static_sinkage_ratio, rel=1e-12)
    assert high.force_ratio > 0.0
    assert low.sinkage_ratio < high.sinkage_ratio


def test_driven_semi_analytical_wheel_uses_the_prescribed_slip():
    soil = invariant_soil(thesis_soil(), 0.5)
    p = semi_analytical_point(soil, D, B, 1.9, mode="driven", slip=0.2)
    assert p.slip == 0.2
    assert p.sinkage_ratio > p.static_sinkage_ratio  # Eq 6.6: slip sinkage


def test_fe_summary_without_its_case_is_refused():
    with pytest.raises(ParameterError, match="summary.json"):
        FeSteady.from_summary({"summary": {}})


def test_cli_compare_reads_a_run_and_reports_both_sides(tmp_path):
    """``fe roll run --out`` on a tiny case, then ``fe roll compare --from``: the FE columns are the run's steady
    state and the semi-analytical columns what :func:`semi_analytical_point` gives for the mapped soil."""
    from click.testing import CliRunner

    from terramech.cli import main

    runner = CliRunner()
    out = tmp_path / "run"
    res = runner.invoke(main, ["fe", "roll", "run", "--cells-per-diameter", "6", "--length", "1.6m",
                               "--start", "0.4m", "--run-time", "400", "--frames", "0", "--out", str(out), "--json"])
    assert res.exit_code == 0, res.output
    summary = json.loads((out / "summary.json").read_text())
    fig = tmp_path / "fig614.png"
    res = runner.invoke(main, ["fe", "roll", "compare", "--from", str(out), "--json", "--plot", str(fig)])
    assert res.exit_code == 0, res.output
    table = json.loads(res.stdout.strip().splitlines()[-1])
    assert table["FE s/d [-]"][0] == pytest.approx(summary["summary"]["sinkage_ratio"], rel=1e-12)
    assert table["FE F/Q [-]"][0] == pytest.approx(summary["summary"]["force_ratio"], rel=1e-12)
    fe = FeSteady.from_summary(summary)
    expected = semi_analytical_point(invariant_soil(fe.soil, fe.depth), fe.diameter, B, fe.load_ratio)
    assert table["SA s/d [-]"][0] == pytest.approx(expected.sinkage_ratio, rel=1e-9)
    assert table["SA -DP/W [-]"][0] == pytest.approx(expected.force_ratio, rel=1e-6)
    assert table["(SA - FE)/FE [-]"][0] == pytest.approx(
        (expected.sinkage_ratio - fe.sinkage_ratio) / fe.sinkage_ratio, rel=1e-6)
    assert fig.stat().st_size > 0
    assert np.isfinite(table["SA slip [-]"][0])
