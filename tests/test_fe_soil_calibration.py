"""The FE → LSA calibration loop (thesis §6.2.2; design note finite-element.md case 4, semi-analytical §3).

The virtual bevameter writes a CSV that ``terramech fit lsa`` reads as it is.  The worked example
(``docs/examples/fe_calibration``) is a 3D quarter-model bevameter of the thesis plate on Wet Clay 1 with the
soil block's rigid base at the soil's Table 6.1 hardpan depth; the default tests fit the committed FE curve
(seconds), the slow test re-runs the FE model and checks that the committed curve is its output.

Why a strip is refused: LSA's rigid-plate factor ω = 0.79·(2/π)·[m·ln((1+s)/m) + ln(m+s)] grows as ln(2m)
for m = L/B → ∞ (the elastic settlement of a strip on a half-space is unbounded), so the LSA pressure at any
sinkage tends to zero: the law has no strip limit to fit a plane-strain curve with.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from terramech.cli import main
from terramech.identify import DataFileError, read_plate_curves
from terramech.laws.pressure import lsa, rigid_plate_factor
from terramech.soil import get_invariant_soil

EXAMPLE = Path(__file__).resolve().parents[1] / "docs" / "examples" / "fe_calibration"
CURVE = EXAMPLE / "bev_wet_clay1_3d.csv"
SOIL = get_invariant_soil("Wet Clay 1")


def test_lsa_has_no_strip_limit_pressure_falls_without_bound_as_the_plate_lengthens():
    b = 0.15
    m = np.array([1e2, 1e4, 1e6])
    omega = rigid_plate_factor(b, m * b)
    # ω − 0.79·(2/π)·ln(2m) → 0.79·(2/π) (design note §3 asymptote): the factor diverges logarithmically
    np.testing.assert_allclose(omega - 0.79 * 2 / np.pi * np.log(2 * m), 0.79 * 2 / np.pi, rtol=1e-3)
    p = lsa(0.01, b, m * b, SOIL.cohesion, SOIL.friction_angle, SOIL.density * 9.81, SOIL.youngs_modulus,
            SOIL.poisson_ratio, SOIL.hardpan_depth)
    assert np.all(np.diff(p) < 0)
    # 1/p = D1/Bi + D2·ω·B·ξ/(E·z): the compliance rises by the same amount for each factor 100 in L/B (equal
    # steps of ln m; 1 %: the B/L shape factors of Bi still move a little), so p → 0, no finite strip value
    steps = np.diff(1.0 / p)
    assert steps[1] == pytest.approx(steps[0], rel=0.01) and steps[0] > 0


def test_reader_refuses_a_strip_curve_and_says_why_and_what_to_run(tmp_path):
    path = tmp_path / "strip.csv"
    path.write_text("# plane-strain virtual bevameter\nsinkage_m,pressure_Pa,plate_width_m,plate_length_m\n"
                    "0.005,60000,0.15,inf\n0.01,70000,0.15,inf\n")
    with pytest.raises(DataFileError) as info:
        read_plate_curves(path)
    assert info.value.line == 3
    assert "no strip limit" in str(info.value) and "--geometry 3d" in str(info.value)


def _comment_value(key: str) -> float:
    text = CURVE.read_text()
    return float(re.search(rf"^# {re.escape(key)}: ([0-9.eE+-]+)", text, re.M).group(1))


def _fit_json() -> dict:
    out = CliRunner().invoke(main, ["fit", "lsa", str(CURVE), "--density", "2100", "--youngs-modulus", "5MPa",
                                    "--poisson", "0.4", "--json"])
    assert out.exit_code == 0, out.output
    return json.loads(out.output)["meta"]["fit"]


def test_fit_lsa_reads_the_3d_virtual_bevameter_file_as_written():
    curves = read_plate_curves(CURVE)
    assert len(curves) == 1
    c = curves[0]
    assert (c.width, c.length) == pytest.approx((0.15, 0.3048))  # the thesis plate, thesis §6.2.2
    assert np.all(np.diff(c.pressure) > 0)
    # the comment block records the FE inputs the fit is compared with
    assert _comment_value("cohesion_kPa") == pytest.approx(SOIL.cohesion / 1e3)
    assert _comment_value("block_depth_m (rigid base: LSA hardpan H)") == pytest.approx(SOIL.hardpan_depth)


def test_fit_lsa_on_the_fe_curve_finds_the_cohesion_but_cannot_separate_c_phi_h_from_one_clay_plate():
    """The calibration loop on the worked example: LSA fitted to the FE curve of a Mohr-Coulomb soil
    (c = 13.05 kPa, φ = 1°, rigid base at 0.58 m) with E and ν held at the FE values.

    Measured: c = 13.6 kPa, φ = 0 (bound), H = 0.28 m, rms 7.1 %.  Asserted: the best-fit cohesion within
    30 % of the FE input (LSA is a reconstructed closed form, design note §3, and the FE a coarse 3D mesh: the
    FE curve reaches its plateau within 1 cm, LSA's hyperbola approaches it as 1/z, so the shapes differ), the
    misfit below 10 %, and that the fit says c and φ are not identifiable: one clay plate whose pressure is
    flat beyond 1 cm fixes only the plateau c·Nc·sc/D1, not c, φ and H separately (correlation c–φ ≈ −1)."""
    fit = _fit_json()
    c = fit["parameters"]["cohesion"]["value"]
    assert c == pytest.approx(SOIL.cohesion, rel=0.3)
    assert fit["rms_relative_error"] < 0.1
    assert {"cohesion", "friction_angle"} <= set(fit["unidentifiable"])


@pytest.mark.slow
def test_committed_virtual_bevameter_curve_is_the_output_of_the_fe_model(tmp_path):
    """Re-run the worked example's FE command (3D quarter model, level 0, 490 hex20; see docs/fe-soil.md)."""
    pytest.importorskip("felupe")
    out_path = tmp_path / "bev.csv"
    res = CliRunner().invoke(main, ["fe", "plate", "--soil", "Wet Clay 1", "--geometry", "3d",
                                    "--block-depth", "0.58m", "--mesh-growth", "1.7", "--max-sinkage", "5cm", "--increments", "10",
                                    "--csv", str(out_path)])
    assert res.exit_code == 0, res.output
    new, old = read_plate_curves(out_path)[0], read_plate_curves(CURVE)[0]
    np.testing.assert_allclose(new.sinkage, old.sinkage, rtol=1e-9)
    np.testing.assert_allclose(new.pressure, old.pressure, rtol=1e-6)  # Newton tolerance 1e-8 (relative)
    assert math.isfinite(new.length)


def test_plane_strain_bevameter_csv_warns_that_lsa_cannot_fit_it(tmp_path):
    pytest.importorskip("felupe")
    path = tmp_path / "strip.csv"
    out = CliRunner().invoke(main, ["fe", "plate", "--soil", "Wet Clay 1", "--geometry", "plane-strain",
                                    "--max-sinkage", "2mm", "--increments", "1", "--csv", str(path)])
    assert out.exit_code == 0, out.output
    assert "will refuse this file" in out.output and "no strip limit" in out.output
    with pytest.raises(DataFileError, match="no strip limit"):
        read_plate_curves(path)
