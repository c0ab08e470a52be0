"""``terramech wheel``: columns with units, one row per operating point, CSV/JSON/plot, clean errors."""

import csv
import json

import numpy as np
import pytest
from click.testing import CliRunner

from terramech import RigidWheel, get_soil, solve
from terramech.cli import main
from terramech.wheel import VoidsNotFilledWarning

BASE = ["wheel", "--soil", "Wet Clay 1", "--diameter", "0.8728", "--width", "31.5cm", "--load", "4kN",
        "--segments", "200"]


def _run(*args):
    return CliRunner().invoke(main, [*BASE, *args])


def test_json_has_one_row_per_operating_point_and_matches_solve():
    out = _run("--slip", "0:0.4:0.1", "--slip-angle", "0:10:5", "--json")
    assert out.exit_code == 0, out.output
    data = json.loads(out.output)
    for name in ("slip", "drawbar_pull_N", "torque_Nm", "sinkage_m", "vertical_force_N", "lateral_force_N"):
        assert len(data[name]) == 5 * 3
    assert data["meta"]["plate"] == "segment"
    res = solve(RigidWheel(0.4364, 0.315), get_soil("Wet Clay 1"), 4000.0, 0.3, np.radians(5.0), segments=200)
    k = [i for i, (s, a) in enumerate(zip(data["slip"], data["slip_angle_deg"]))
         if abs(s - 0.3) < 1e-9 and abs(a - 5.0) < 1e-9][0]
    assert data["drawbar_pull_N"][k] == pytest.approx(float(res.drawbar_pull))


def test_csv_plot_and_table(tmp_path):
    csv_path, png = tmp_path / "dp.csv", tmp_path / "dp.png"
    out = _run("--slip", "-0.2:0.6:0.2", "--plate", "patch", "--csv", str(csv_path), "--plot", str(png))
    assert out.exit_code == 0, out.output
    assert "drawbar_pull_N" in out.output and "plate: patch" in out.output
    rows = list(csv.DictReader(open(csv_path)))
    assert len(rows) == 5 and float(rows[-1]["drawbar_pull_N"]) > 0 > float(rows[0]["drawbar_pull_N"])
    assert png.stat().st_size > 1000


def test_treaded_tyre_options_build_a_treaded_pneumatic_tyre():
    with pytest.warns(VoidsNotFilledWarning):  # a soft tyre hardly sinks into wet clay: 2 cm voids stay empty
        out = _run("--slip", "0.2", "--tread-height", "2cm", "--void-ratio", "0.3", "--stiffness", "2e5", "--json",
                   "--load", "8kN")
    assert out.exit_code == 0, out.output
    assert "PneumaticTyre" in json.loads(out.output)["meta"]["wheel"]
    assert "tread_height=0.02" in json.loads(out.output)["meta"]["wheel"]


def test_passes_add_a_pass_column_and_the_rear_wheel_pulls_more_on_wet_clay():
    out = _run("--slip", "0.2:0.4:0.1", "--passes", "2", "--json")
    assert out.exit_code == 0, out.output
    data = json.loads(out.output)
    assert data["pass"] == [1, 1, 1, 2, 2, 2]
    assert all(rear > front for front, rear in zip(data["drawbar_pull_N"][:3], data["drawbar_pull_N"][3:]))


def test_classical_law_is_picked_for_a_bekker_terrain():
    out = CliRunner().invoke(main, ["wheel", "--soil", "LETE sand (Wong)", "--radius", "0.4", "--width", "0.3",
                                    "--load", "3kN", "--slip", "0.2", "--segments", "200", "--json"])
    assert out.exit_code == 0, out.output
    assert json.loads(out.output)["meta"]["pressure_law"] == "bekker"


@pytest.mark.parametrize("args, message", [
    (["--slip", "1.5"], "slip"), (["--void-ratio", "0.7", "--tread-height", "0.03"], "void_ratio"),
    (["--load", "1MN"], "carries"), (["--radius", "0.4"], "exactly one"), (["--soil", "Mud"], "soil"),
])
def test_errors_are_clean_usage_errors(args, message):
    argv = list(BASE)
    if args[0] == "--soil":
        argv[argv.index("--soil") + 1] = args[1]
    else:
        argv += args
    out = CliRunner().invoke(main, argv)
    assert out.exit_code == 2 and message in out.output and "Traceback" not in out.output
