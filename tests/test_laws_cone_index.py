"""Cone-index traction models (thesis §2.2.1, Eq 2.1, 2.2; WES numerics)."""

import math

import numpy as np
import pytest

from terramech.errors import ParameterError
from terramech.laws.cone_index import (CONE_BASE_AREA, brixius, brixius_mobility_number, cone_index,
                                       wes_clay_numeric, wes_sand_numeric, wheel_numeric, wismer_luth)

TYRE = dict(width=0.4, diameter=1.5, load=20e3)


def test_cone_index_is_force_over_wes_base_area():
    assert CONE_BASE_AREA == pytest.approx(3.23e-4)  # thesis §2.2.1: 3.23 cm²
    assert cone_index(323.0) == pytest.approx(1e6, rel=1e-12)


def test_wheel_numeric_and_wes_numerics():
    cn = wheel_numeric(1e6, **TYRE)
    assert cn == pytest.approx(1e6 * 0.4 * 1.5 / 20e3, rel=1e-14)
    # the WES clay numeric is Cn·sqrt(δ/h)/(1 + b/2d): a quarter of the deflection ratio halves it
    aspect = 1 + 0.4 / 3.0
    assert wes_clay_numeric(1e6, **TYRE, deflection=0.0625, section_height=0.25) == pytest.approx(
        0.5 * cn / aspect, rel=1e-14)
    assert wes_clay_numeric(1e6, **TYRE, deflection=0.015625, section_height=0.25) == pytest.approx(
        0.25 * cn / aspect, rel=1e-14)
    assert wes_sand_numeric(2e6, **TYRE, deflection=0.05, section_height=0.25) == pytest.approx(
        2e6 * 0.6**1.5 * 0.2 / 20e3, rel=1e-14)


def test_wismer_luth_limits():
    zero = wismer_luth(1e6, **TYRE, slip=0.0)
    assert zero.gross_traction_ratio == 0.0
    assert zero.net_traction_ratio == pytest.approx(-(1.2 / zero.wheel_numeric + 0.04), rel=1e-14)
    # very strong soil, full slip: gross traction → 0.75, resistance → 0.04
    strong = wismer_luth(1e12, **TYRE, slip=1.0)
    assert strong.gross_traction_ratio == pytest.approx(0.75, rel=1e-9)
    assert strong.net_traction_ratio == pytest.approx(0.71, rel=1e-6)
    pulls = wismer_luth(1e6, **TYRE, slip=np.linspace(0, 1, 11)).net_traction_ratio
    assert np.all(np.diff(pulls) > 0)


def test_brixius_limits_and_mobility_number():
    bn = brixius_mobility_number(1e6, **TYRE, deflection=0.03, section_height=0.3)
    assert bn == pytest.approx(30.0 * 1.5 / (1 + 3 * 0.4 / 1.5), rel=1e-14)
    zero = brixius(1e6, **TYRE, deflection=0.03, section_height=0.3, slip=0.0)
    assert zero.gross_traction_ratio == pytest.approx(0.04, rel=1e-14)  # Eq 2.2 at i = 0
    assert zero.motion_resistance_ratio == pytest.approx(1 / bn + 0.04, rel=1e-14)
    strong = brixius(1e12, **TYRE, deflection=0.03, section_height=0.3, slip=1.0)
    assert strong.gross_traction_ratio == pytest.approx(0.88 * (1 - math.exp(-7.5)) + 0.04, rel=1e-9)


@pytest.mark.parametrize("call, name", [
    (lambda: cone_index(-1.0), "penetration_force"),
    (lambda: cone_index(1.0, base_area=0.0), "base_area"),
    (lambda: wheel_numeric(1e6, 0.4, 1.5, 0.0), "load"),
    (lambda: wes_clay_numeric(1e6, 0.4, 1.5, 2e4, 0.3, 0.25), "deflection / section_height"),
    (lambda: wismer_luth(0.0, 0.4, 1.5, 2e4, 0.1), "cone_index"),
    (lambda: wismer_luth(1e6, 0.4, 1.5, 2e4, 1.5), "slip"),
    (lambda: brixius(1e6, 0.0, 1.5, 2e4, 0.03, 0.3, 0.1), "width"),
])
def test_cone_index_bad_input_is_named(call, name):
    with pytest.raises(ParameterError) as info:
        call()
    assert info.value.name == name and info.value.allowed
