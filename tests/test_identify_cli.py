"""``terramech fit ...``: tables, JSON, figures and clean errors for bad files."""

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from terramech.cli import main
from terramech.identify import PlateCurve, ShearCurve, write_plate_curves, write_shear_curves
from terramech.laws.pressure import bekker_for_soil, lsa_for_soil
from terramech.laws.shear import janosi_hanamoto
from terramech.soil import get_soil


@pytest.fixture()
def sand_file(tmp_path):
    soil = get_soil("Sand 1")
    z = np.linspace(0.0, 0.8, 9)
    rng = np.random.default_rng(0)
    curves = [PlateCurve(z, lsa_for_soil(z, b, ell, soil) * (1 + 0.02 * rng.standard_normal(9)), b, ell)
              for b, ell in ((0.15, 0.3048), (0.3, 0.6))]
    path = tmp_path / "sand1.csv"
    write_plate_curves(path, curves)
    return path


def _run(*args):
    return CliRunner().invoke(main, [str(a) for a in args])


def test_fit_lsa_prints_the_parameter_table_in_table_units(sand_file):
    res = _run("fit", "lsa", sand_file, "--density", "1442", "--youngs-modulus", "20MPa")
    assert res.exit_code == 0, res.output
    row = next(line for line in res.output.splitlines() if line.strip().startswith("friction_angle"))
    assert float(row.split()[1]) == pytest.approx(32.5, abs=0.5)  # degrees, Table 6.1 Sand 1
    assert "correlation:" in res.output and "identifiable: yes" in res.output


def test_fit_lsa_json_is_one_object_with_standard_errors(sand_file):
    res = _run("fit", "lsa", sand_file, "--density", "1442", "--youngs-modulus", "20MPa", "--json")
    obj = json.loads(res.output)
    params = obj["meta"]["fit"]["parameters"]
    assert params["hardpan_depth"]["value"] == pytest.approx(1.4, rel=0.1)
    assert params["cohesion"]["standard_error"] > 0
    assert len(obj["meta"]["fit"]["correlation"]) == 3


def test_fit_bekker_plot_and_single_width_warning(tmp_path):
    soil = get_soil("Dry sand (LLL)")
    z = np.linspace(0.01, 0.1, 8)
    path = tmp_path / "one.csv"
    path.write_text("sinkage_mm,pressure_kPa\n" + "".join(f"{1e3 * a},{1e-3 * p}\n" for a, p in
                                                           zip(z, bekker_for_soil(z, 0.2, soil))))
    res = _run("fit", "bekker", path, "--width", "20cm", "--length", "40cm", "--plot", tmp_path / "f.png")
    assert res.exit_code == 0, res.output
    assert (tmp_path / "f.png").stat().st_size > 1000
    assert "identifiable: NO: kc, kphi" in res.output and "two plate widths" in res.output


def test_fit_shear_recovers_k_in_millimetres(tmp_path):
    j = np.linspace(0.002, 0.1, 10)
    curves = [ShearCurve(j, janosi_hanamoto(j, p, 2e3, math.radians(30), 0.015), p) for p in (20e3, 60e3)]
    write_shear_curves(tmp_path / "s.csv", curves)
    res = _run("fit", "shear", tmp_path / "s.csv", "--json")
    params = json.loads(res.output)["meta"]["fit"]["parameters"]
    assert params["shear_modulus"]["value"] == pytest.approx(0.015, rel=1e-4)


def test_bad_file_gives_a_usage_error_naming_the_line(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("sinkage_mm,pressure_kPa,plate_width_m,plate_length_m\n1,10,0.1,0.2\n2,nan,0.1,0.2\n")
    res = _run("fit", "bekker", path)
    assert res.exit_code == 2
    assert "line 3" in res.output and "Traceback" not in res.output


def test_fit_bridge_prints_the_chrono_call():
    res = _run("fit", "bridge", "Wet Clay 1", "--width", "21.5cm", "--to", "chrono")
    assert res.exit_code == 0, res.output
    assert "SetSoilParameters(" in res.output and "Mohr_friction [deg]" in res.output


def test_bound_option_confines_the_search(sand_file):
    # H forced into [2, 3] m although the data say 1.4 m: the fit ends on the bound and says so
    res = _run("fit", "lsa", sand_file, "--density", "1442", "--youngs-modulus", "20MPa", "--json",
               "--bound", "hardpan_depth=2:3", "--bound", "friction_angle=20:40")
    fit = json.loads(res.output)["meta"]["fit"]
    assert fit["parameters"]["hardpan_depth"]["value"] == pytest.approx(2.0, rel=1e-6)
    assert "hardpan_depth" in fit["at_bounds"]
    bad = _run("fit", "lsa", sand_file, "--density", "1442", "--youngs-modulus", "20MPa", "--bound", "nothing=1:2")
    assert bad.exit_code == 2 and "bounds" in bad.output
