"""Rigid plate (design note, soil cases 3 and 4): elastic stiffness against Gazetas, virtual bevameter, CLI."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

pytest.importorskip("felupe")

from click.testing import CliRunner  # noqa: E402

from terramech.cli import main  # noqa: E402
from terramech.errors import ParameterError  # noqa: E402
from terramech.fe.soil.bevameter import (COLUMNS, BevameterInput, BevameterResult, read_bevameter_csv,  # noqa: E402
                                         run_bevameter, write_bevameter_csv)
from terramech.fe.soil.material import SoilModel  # noqa: E402
from terramech.fe.soil.plate import PlateInput, plate_stiffness  # noqa: E402
from terramech.soil import get_invariant_soil  # noqa: E402


@pytest.mark.slow
def test_elastic_plate_stiffness_within_10_percent_of_gazetas():
    """Thesis plate 0.15 × 0.3048 m, smooth, quarter model on a deep block (14 L): within 10 % of Gazetas (1991).

    The FE model is stiffer: the rigid base at finite depth and the coarse mesh both stiffen it (measured: 1.134
    rough at 8 L, 1.109 rough at 14 L, 1.076 smooth at 14 L; about 100 s with PARDISO, 78 408 dofs).
    """
    soil = SoilModel(20e6, 0.3, 1500.0, cohesion=1e3, friction_angle=math.radians(30))
    res = plate_stiffness(PlateInput(soil, geometry="3d", refinement=0, domain=14.0))
    assert res.ratio == pytest.approx(1.0, abs=0.10)
    assert res.ratio > 1.0  # displacement FE on a truncated block: stiffer than the half-space


def test_axisymmetric_rigid_circular_plate_matches_boussinesq_and_gazetas():
    """Smooth rigid circle of the thesis plate's area: K = 2·E·R/(1 - ν²) (Boussinesq/Sneddon) within 5 % and
    Gazetas's rectangle formula within 10 % (deep block 14 L; the FE block is a little stiffer)."""
    soil = SoilModel(20e6, 0.3, 1500.0, cohesion=1e3, friction_angle=math.radians(30))
    inp = PlateInput(soil, geometry="axisymmetric", refinement=2, domain=14.0)
    res = plate_stiffness(inp)
    closed_form = 2 * soil.youngs_modulus * inp.radius / (1 - soil.poisson_ratio**2)
    assert 1.0 < res.fe_stiffness / closed_form < 1.05
    assert res.ratio == pytest.approx(1.0, abs=0.10)


def test_bevameter_csv_round_trip_keeps_columns_and_plate_size(tmp_path):
    z = np.array([0.01, 0.02])
    res = BevameterResult(z, np.array([1e4, 1.5e4]), 0.15, 0.3048, plate=None)
    path = tmp_path / "bev.csv"
    write_bevameter_csv(path, [res, res], comment="soil: test\nmodel: none")
    text = path.read_text().splitlines()
    assert text[0].startswith("#") and text[2] == ",".join(COLUMNS)
    data = read_bevameter_csv(path)
    np.testing.assert_allclose(data["sinkage_m"], np.tile(z, 2))
    np.testing.assert_allclose(data["plate_length_m"], 0.3048)


def test_virtual_bevameter_rises_with_sinkage_below_bearing_capacity():
    soil = SoilModel.from_soil(get_invariant_soil("Wet Clay 1"))
    res = run_bevameter(BevameterInput(soil, geometry="plane-strain", max_sinkage=0.004, increments=2))
    assert np.all(np.diff(res.pressure) > 0) and res.pressure[0] > 0
    # a clay (φ = 1°) carries at most its strip bearing capacity (Nc(1°) = 5.4) plus a margin for the coarse mesh
    assert res.pressure[-1] < 1.2 * 5.4 * soil.cohesion
    assert res.width == 0.15 and math.isinf(res.length)


def test_axisymmetric_model_refuses_soil_with_weight():
    soil = SoilModel.from_soil(get_invariant_soil("Wet Clay 1"))
    with pytest.raises(ParameterError, match="axisymmetric"):
        run_bevameter(BevameterInput(soil, geometry="axisymmetric", max_sinkage=0.004, increments=1))


def test_cli_footing_writes_csv_and_json(tmp_path):
    runner = CliRunner()
    csv_path = tmp_path / "footing.csv"
    out = runner.invoke(main, ["fe", "footing", "--law", "dp", "--match", "plane_strain_nonassociated",
                               "--increments", "2", "--settlement-ratio", "0.005", "--csv", str(csv_path),
                               "--json"])
    assert out.exit_code == 0, out.output
    obj = json.loads(out.stdout.strip().splitlines()[-1])
    assert obj["pressure_Pa"][1] > obj["pressure_Pa"][0] > 0
    assert csv_path.read_text().splitlines()[0].startswith("settlement_m,")


def test_cli_reports_bad_input_without_traceback():
    out = CliRunner().invoke(main, ["fe", "plate", "--width", "0.4m", "--length", "0.3m"])
    assert out.exit_code == 2 and "length" in out.output
