"""Bridges between invariant (LSA) soils and Bekker / Reece sets, and the Project Chrono SCM export."""

import math
import re

import numpy as np
import pytest

from terramech.errors import ParameterError
from terramech.identify import (bekker_from_soil, chrono_scm_from_soil, chrono_scm_parameters, predict_pressure,
                                reece_from_soil, soil_from_bekker)
from terramech.identify.chrono import SCM_ARGUMENTS, scm_effective_width
from terramech.laws.pressure import lsa_for_soil, rigid_plate_factor
from terramech.soil import BekkerSoil, ReeceSoil, get_soil

WHEEL_WIDTHS = (0.215, 0.315)  # the thesis's wheels (Fig 6.16)


@pytest.mark.parametrize("name", ["Sand 1", "Wet Clay 1"])
@pytest.mark.parametrize("width", WHEEL_WIDTHS)
def test_bekker_bridge_follows_lsa_over_the_working_range(name, width):
    soil = get_soil(name)
    bridge = bekker_from_soil(soil, width)
    assert isinstance(bridge.soil, BekkerSoil)
    assert (bridge.soil.cohesion, bridge.soil.friction_angle) == (soil.cohesion, soil.friction_angle)
    z = np.linspace(*bridge.sinkage_range, 40)
    length = bridge.lengths[1]
    dev = np.abs(predict_pressure(bridge.fit, z, width, length) / lsa_for_soil(z, width, length, soil) - 1)
    # the reported deviation bounds the nominal plate (denser z than the fit used: allow 10 % of it on top)
    assert dev.max() <= 1.1 * bridge.max_relative_deviation
    # a power law follows LSA to within 25 % over 2-40 % of the width for these soils (measured 11-20 %)
    assert bridge.max_relative_deviation < 0.25


def test_bekker_bridge_carries_the_lsa_width_trend_to_an_unfitted_width():
    soil = get_soil("Wet Clay 1")
    bridge = bekker_from_soil(soil, 0.215)
    b = 0.215 * 1.1  # between the fitted plate widths 0.8 b, b and 1.25 b
    ell = b * bridge.lengths[1] / bridge.widths[1]
    z = np.linspace(*bridge.sinkage_range, 20)
    dev = np.abs(predict_pressure(bridge.fit, z, b, ell) / lsa_for_soil(z, b, ell, soil) - 1)
    assert dev.max() <= 1.2 * bridge.max_relative_deviation


def test_reece_bridge_uses_the_soil_cohesion_and_unit_weight():
    soil = get_soil("Wet Clay 1")
    bridge = reece_from_soil(soil, 0.315)
    assert isinstance(bridge.soil, ReeceSoil)
    assert bridge.fit.fixed["cohesion"] == soil.cohesion
    assert bridge.fit.fixed["unit_weight"] == pytest.approx(soil.unit_weight)
    # Reece and Bekker are the same power law in z at one width: same exponent
    assert bridge.soil.n == pytest.approx(bekker_from_soil(soil, 0.315).soil.n, abs=1e-3)


def test_reverse_bridge_gives_an_lsa_soil_that_reproduces_the_bekker_curves():
    # a Wong Table 2.3 terrain → invariant LSA soil over plates 0.1, 0.2, 0.3 m and 1-8 cm sinkage, E fitted
    bekker = get_soil("Clayey soil 38% (Thailand)")
    bridge = soil_from_bekker(bekker, [0.1, 0.2, 0.3], sinkage_range=(0.01, 0.08), youngs_modulus=10e6,
                              fit_youngs_modulus=True)
    soil = bridge.soil
    assert soil.density == bekker.density and soil.shear_modulus == bekker.shear_modulus
    z = np.linspace(0.01, 0.08, 15)
    for b in (0.1, 0.3):
        p_lsa = lsa_for_soil(z, b, b * bridge.lengths[0] / bridge.widths[0], soil)
        p_bekker = (bekker.kc / b + bekker.kphi) * z**bekker.n
        assert np.max(np.abs(p_lsa / p_bekker - 1)) <= 1.05 * bridge.max_relative_deviation
    # LSA is not a power law: the match is approximate (measured 22 %; with E held at 10 MPa it is 46 %)
    assert bridge.max_relative_deviation < 0.3


def test_forward_then_reverse_bridge_returns_to_the_lsa_curve():
    # Wet Clay 1 → Bekker (b = 0.315 m) → LSA again on the same plates: the LSA curve comes back to within the
    # sum of the two bridges' deviations
    soil = get_soil("Wet Clay 1")
    forward = bekker_from_soil(soil, 0.315)
    back = soil_from_bekker(forward.soil, forward.widths, forward.lengths, sinkage_range=forward.sinkage_range,
                            youngs_modulus=soil.youngs_modulus, poisson_ratio=soil.poisson_ratio)
    z = np.linspace(*forward.sinkage_range, 20)
    b, ell = forward.widths[1], forward.lengths[1]
    dev = np.abs(lsa_for_soil(z, b, ell, back.soil) / lsa_for_soil(z, b, ell, soil) - 1)
    assert dev.max() <= forward.max_relative_deviation + back.max_relative_deviation


def test_reverse_bridge_needs_two_widths_and_forward_bridge_respects_the_sinkage_limit():
    bekker = get_soil("Dry sand (LLL)")
    with pytest.raises(ParameterError, match="two different plate widths"):
        soil_from_bekker(bekker, [0.2, 0.2], sinkage_range=(0.01, 0.05), youngs_modulus=1e7)
    with pytest.raises(ParameterError, match="0.8"):
        bekker_from_soil(get_soil("Sand 3"), 0.3, sinkage_range=(0.01, 0.21))  # H = 0.25 m


# ---------------------------------------------------------------------------------------------------- Chrono
def test_chrono_arguments_are_in_set_soil_parameters_order_and_units():
    b = get_soil("Dry sand (LLL)")
    scm = chrono_scm_parameters(b, elastic_stiffness=4e8, damping=3e4)
    # SCMTerrain::SetSoilParameters(Bekker_Kphi, Bekker_Kc, Bekker_n, Mohr_cohesion, Mohr_friction [deg],
    #                               Janosi_shear [m], elastic_K [Pa/m], damping_R [Pa s/m])
    assert scm.arguments() == pytest.approx((b.kphi, b.kc, b.n, b.cohesion, math.degrees(b.friction_angle),
                                             b.shear_modulus, 4e8, 3e4))
    assert SCM_ARGUMENTS[0] == "Bekker_Kphi" and SCM_ARGUMENTS[4] == "Mohr_friction"
    numbers = [float(x) for x in re.findall(r"^\s+([-+0-9.e]+),?\s+//", scm.cpp(), flags=re.M)]
    assert numbers == pytest.approx(scm.arguments(), rel=1e-5)


def test_chrono_elastic_stiffness_is_the_elastic_slope_of_lsa():
    soil = get_soil("Wet Clay 1")
    scm, bridge = chrono_scm_from_soil(soil, 0.215)
    b, ell = 0.215, bridge.lengths[1]
    # small-sinkage limit of thesis Eq 2.25: dp/dz = E/(D2·ω·B·(1 − ν²)), D2 = (2/π)·atan(H/(A0·B)), A0 = 1
    d2 = 2 / math.pi * math.atan(soil.hardpan_depth / b)
    expected = soil.youngs_modulus / (d2 * rigid_plate_factor(b, ell) * b * (1 - soil.poisson_ratio**2))
    assert scm.elastic_K == pytest.approx(expected, rel=1e-5)
    assert scm.Bekker_n == bridge.soil.n and scm.Mohr_cohesion == soil.cohesion
    assert scm.elastic_K > scm.Bekker_Kphi


def test_chrono_export_warns_when_elastic_stiffness_is_below_kphi():
    scm = chrono_scm_parameters(get_soil("Dry sand (LLL)"), elastic_stiffness=1e5)
    assert any("elastic_K" in n for n in scm.notes)
    with pytest.raises(ParameterError):
        chrono_scm_parameters(get_soil("Dry sand (LLL)"), elastic_stiffness=-1.0)


def test_patch_length_correction_makes_scm_pressure_equal_bekker_on_that_patch():
    b = get_soil("Clayey soil 38% (Thailand)")
    w, ell, z = 0.3, 0.25, 0.05
    scm = chrono_scm_parameters(b, elastic_stiffness=1e9, patch_length=ell)
    b_scm = scm_effective_width(w, ell)  # SCM: 1/b = perimeter/(2·area)
    assert 1 / b_scm == pytest.approx(2 * (w + ell) / (2 * w * ell))
    p_scm = (scm.Bekker_Kc / b_scm + scm.Bekker_Kphi) * z**scm.Bekker_n
    assert p_scm == pytest.approx((b.kc / w + b.kphi) * z**b.n, rel=1e-12)
    # without the correction SCM overestimates by kc/ℓ·zⁿ (kc > 0 here)
    plain = chrono_scm_parameters(b, elastic_stiffness=1e9)
    assert (plain.Bekker_Kc / b_scm + plain.Bekker_Kphi) * z**b.n > p_scm
