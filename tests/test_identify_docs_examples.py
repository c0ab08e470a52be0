"""The worked examples of docs/identification.md run on their data files and recover the generating values.

The files in docs/examples/identify/ come from scripts/make_identify_examples.py (known parameters + 2 % noise);
each check allows four reported standard errors.
"""

import json
import math
from pathlib import Path

import pytest
from click.testing import CliRunner

from terramech.cli import main
from terramech.soil import get_soil

EXAMPLES = Path(__file__).resolve().parent.parent / "docs" / "examples" / "identify"
SAND1, CLAY = get_soil("Sand 1"), get_soil("Clayey soil 38% (Thailand)")


def _fit(*args):
    res = CliRunner().invoke(main, ["fit", *map(str, args), "--json"])
    assert res.exit_code == 0, res.output
    return json.loads(res.output)["meta"]["fit"]


@pytest.mark.parametrize("args,truth", [
    (("lsa", EXAMPLES / "bevameter_sand1.csv", "--density", "1442", "--youngs-modulus", "20MPa"),
     {"cohesion": SAND1.cohesion, "friction_angle": SAND1.friction_angle, "hardpan_depth": SAND1.hardpan_depth}),
    (("bekker", EXAMPLES / "plates_thailand_clay.csv"), {"n": CLAY.n, "kc": CLAY.kc, "kphi": CLAY.kphi}),
    (("shear", EXAMPLES / "shear_janosi.csv"),
     {"shear_modulus": 0.02, "cohesion": 5e3, "friction_angle": math.radians(30)}),
    (("shear", EXAMPLES / "shear_hump.csv", "--model", "wong-oida"),
     {"kw": 0.01, "kr": 0.6, "cohesion": 5e3, "friction_angle": math.radians(30)}),
])
def test_documented_example_recovers_its_generating_parameters(args, truth):
    fit = _fit(*args)
    assert fit["identifiable"]
    for name, value in truth.items():
        p = fit["parameters"][name]
        assert abs(p["value"] - value) <= 4 * p["standard_error"], name


def test_documented_single_width_example_is_reported_unidentifiable():
    fit = _fit("bekker", EXAMPLES / "plates_thailand_clay_20cm.csv")
    assert set(fit["unidentifiable"]) == {"kc", "kphi"}
    assert fit["parameters"]["kc"]["standard_error"] is None  # infinite → null in JSON
