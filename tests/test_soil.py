"""The soil descriptions and the soil database."""

import math

import pytest

from terramech import BekkerSoil, ParameterError, ReeceSoil, Soil, get_soil, list_soils
from terramech.soil import get_invariant_soil, get_record

VALID = dict(cohesion=1e3, friction_angle=math.radians(30), density=1500.0, youngs_modulus=10e6,
             poisson_ratio=0.3, hardpan_depth=0.5, shear_modulus=0.01, tyre_friction=0.6)


@pytest.mark.parametrize("name, value, fragment", [
    ("cohesion", -1.0, "cohesion"),
    ("friction_angle", math.radians(90), "friction_angle"),
    ("friction_angle", -0.1, "friction_angle"),
    ("density", 0.0, "density"),
    ("youngs_modulus", -5.0, "youngs_modulus"),
    ("poisson_ratio", 0.5, "poisson_ratio"),
    ("poisson_ratio", -0.1, "poisson_ratio"),
    ("hardpan_depth", 0.0, "hardpan_depth"),
    ("shear_modulus", 0.0, "shear_modulus"),
    ("tyre_friction", 0.0, "tyre_friction"),
    ("moisture", 120.0, "moisture"),
    ("dilation_angle", math.radians(40), "dilation_angle"),
    ("cohesion", float("nan"), "cohesion"),
    ("density", "heavy", "density"),
])
def test_invalid_soil_parameter_is_named_with_its_range(name, value, fragment):
    with pytest.raises(ParameterError) as info:
        Soil(**{**VALID, name: value})
    message = str(info.value)
    assert fragment in message and "expected" in message


def test_valid_soil_derived_quantities():
    soil = Soil(**VALID)
    assert soil.unit_weight == pytest.approx(1500 * 9.81)
    assert soil.max_plate_sinkage == pytest.approx(0.4)
    assert soil.lateral_shear_modulus == soil.shear_modulus
    assert soil.with_(shear_modulus_lateral=0.02).lateral_shear_modulus == 0.02


def test_bekker_and_reece_validation():
    with pytest.raises(ParameterError, match="n"):
        BekkerSoil(n=0.0, kc=1e3, kphi=1e6, cohesion=1e3, friction_angle=0.5)
    with pytest.raises(ParameterError, match="kc, kphi"):
        BekkerSoil(n=1.0, kc=-1.0, kphi=0.0, cohesion=1e3, friction_angle=0.5)
    with pytest.raises(ParameterError, match="n"):
        ReeceSoil(n=3.0, kc_prime=1.0, kphi_prime=100.0, cohesion=1e3, friction_angle=0.5)


def test_database_holds_all_ten_thesis_soils_with_table_values():
    invariant = list_soils("invariant")
    assert len(invariant) == 10
    sand1 = get_soil("Sand 1")  # Table 6.1: c 0.1 kPa, phi 32.5 deg, K 25 mm, mew 0.8, H 1.4 m, rho 1442
    assert sand1.cohesion == pytest.approx(100.0)
    assert math.degrees(sand1.friction_angle) == pytest.approx(32.5)
    assert sand1.shear_modulus == pytest.approx(0.025)
    assert (sand1.tyre_friction, sand1.hardpan_depth, sand1.density) == (0.8, 1.4, 1442.0)
    clay = get_soil("wet clay 1")  # Table 6.1: c 13.05 kPa, phi 1 deg, H 0.58 m, rho 2100, w 22 %
    assert clay.cohesion == pytest.approx(13050.0) and clay.moisture == 22.0


def test_every_row_has_a_source_and_assumptions_are_flagged():
    for record in list_soils():
        assert record.source
    assert all("assumed" in r.note for r in list_soils("invariant"))
    assert any("UNVERIFIED" in r.note for r in list_soils("bekker"))


def test_lookup_is_case_and_space_insensitive_and_suggests_on_a_miss():
    assert get_soil("SANDY-LOAM").name == "Sandy Loam"
    with pytest.raises(ParameterError, match="did you mean 'Wet Clay 1'"):
        get_soil("wet clai 1")
    with pytest.raises(ParameterError, match="terramech soils"):
        get_record("zzzzzzzz")


def test_bekker_rows_are_converted_to_si():
    dry = get_soil("Dry sand (LLL)")  # Wong Table 2.3: n 1.1, kc 0.99 kN/m^(n+1), kphi 1528.43 kN/m^(n+2)
    assert isinstance(dry, BekkerSoil)
    assert dry.kc == pytest.approx(990.0) and dry.kphi == pytest.approx(1528430.0) and dry.n == 1.1
    with pytest.raises(ParameterError, match="invariant parameters"):
        get_invariant_soil("Dry sand (LLL)")
