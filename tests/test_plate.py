"""Plate pressure–sinkage curves (thesis §6.2.2, Fig 6.5) and the `terramech plate` command."""

import json

import numpy as np
import pytest
from click.testing import CliRunner

from terramech import ParameterError, get_soil
from terramech.cli import main
from terramech.laws.plate import plate_curve
from terramech.soil import list_soils

PLATE = (0.15, 0.3048)


def _sinkage_at(soil, pressure):
    curve = plate_curve(soil, *PLATE, points=4001)
    assert pressure < curve.pressure[-1], f"{soil.name} cannot carry {pressure} Pa below 0.8 H"
    return float(np.interp(pressure, curve.pressure, curve.sinkage))


def test_fig_6_5_order_wet_clays_sink_most_then_sands_then_loam():
    """Thesis Fig 6.5 text: at equal pressure clays sink most, loams least, sands in between.

    Compared as group medians at 100 kPa (Sand 3, a thin stiff layer with H = 0.25 m and c = 2.4 kPa, sinks less
    than the loam on its own, so a member-by-member ordering would not hold for it)."""
    groups = {"clay": [], "sand": [], "loam": []}
    for record in list_soils("invariant"):
        key = "clay" if "Clay" in record.name else "sand" if record.name.startswith("Sand ") else \
            "loam" if record.name == "Loam" else None
        if key:
            groups[key].append(_sinkage_at(record.soil, 100e3))
    med = {k: np.median(v) for k, v in groups.items()}
    assert med["clay"] > med["sand"] > med["loam"]


def test_curve_is_monotonic_and_stops_at_0p8_hardpan_depth():
    soil = get_soil("Sand 1")
    curve = plate_curve(soil, 0.3048, 0.15)  # sides are sorted: B = 0.15
    assert (curve.width, curve.length) == PLATE
    assert curve.sinkage[-1] == pytest.approx(0.8 * soil.hardpan_depth)
    assert np.all(np.diff(curve.pressure) > 0) and curve.pressure[0] == 0.0


def test_plate_curve_rejects_wrong_soil_kind_law_and_sinkage():
    with pytest.raises(ParameterError, match="BekkerSoil"):
        plate_curve(get_soil("Sand 1"), *PLATE, law="bekker")
    with pytest.raises(ParameterError, match="law"):
        plate_curve(get_soil("Sand 1"), *PLATE, law="magic")
    with pytest.raises(ParameterError, match="max_sinkage"):
        plate_curve(get_soil("Sand 1"), *PLATE, max_sinkage=1.2)  # 0.8 H = 1.12 m
    with pytest.raises(ParameterError, match="width"):
        plate_curve(get_soil("Sand 1"), -0.1, 0.3)


def test_cli_plate_json_keys_carry_units_and_curve_is_monotonic():
    result = CliRunner().invoke(main, ["plate", "--soil", "Sand 1", "--width", "0.15", "--length", "0.3048",
                                       "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert set(data) == {"sinkage_m", "pressure_Pa"}
    assert np.all(np.diff(data["pressure_Pa"]) > 0) and np.all(np.diff(data["sinkage_m"]) > 0)


def test_cli_plate_accepts_units_and_writes_csv_and_plot(tmp_path):
    csv_path, png = tmp_path / "p.csv", tmp_path / "p.png"
    result = CliRunner().invoke(main, ["plate", "--soil", "dry sand (lll)", "--width", "15cm", "--length", "12in",
                                       "--law", "bekker", "--csv", str(csv_path), "--plot", str(png)])
    assert result.exit_code == 0, result.output
    assert csv_path.read_text().splitlines()[0] == "sinkage_m,pressure_Pa"
    assert png.stat().st_size > 1000


def test_cli_plate_bad_input_is_a_clean_error():
    runner = CliRunner()
    for args, fragment in ((["--soil", "Sand 9"], "did you mean"), (["--soil", "Sand 1", "--width", "4kN"], "length")):
        full = ["plate", "--width", "0.15", "--length", "0.3", *args]
        result = runner.invoke(main, full)
        assert result.exit_code == 2 and fragment in result.output


def test_cli_soils_lists_every_soil():
    result = CliRunner().invoke(main, ["soils", "--json"])
    assert result.exit_code == 0
    assert len(json.loads(result.output)["name"]) == len(list_soils())
