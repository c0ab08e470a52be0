"""Quantities with units at the edges."""

import math

import pytest

from terramech import ParameterError
from terramech.errors import check_range
from terramech.units import parse_quantity


@pytest.mark.parametrize("text, kind, expected", [
    ("0.15", "length", 0.15), ("15cm", "length", 0.15), ("150 mm", "length", 0.15), ("12in", "length", 0.3048),
    ("4kN", "force", 4000.0), ("4000", "force", 4000.0), ("200kPa", "pressure", 2e5), ("2bar", "pressure", 2e5),
    ("30deg", "angle", math.pi / 6), ("1e5N/m", "stiffness", 1e5), ("20%", "ratio", 0.2), (0.5, "length", 0.5),
])
def test_quantities_convert_to_si(text, kind, expected):
    assert parse_quantity(text, kind) == pytest.approx(expected)


def test_default_unit_applies_to_bare_numbers_only():
    assert parse_quantity("30", "angle", default_unit="deg") == pytest.approx(math.pi / 6)
    assert parse_quantity("1rad", "angle", default_unit="deg") == 1.0


@pytest.mark.parametrize("text, kind, fragment", [
    ("4kN", "length", "length unit"), ("15furlongs", "length", "one of"), ("abc", "force", "a number"),
])
def test_bad_quantities_say_what_is_accepted(text, kind, fragment):
    with pytest.raises(ParameterError, match=fragment):
        parse_quantity(text, kind)


def test_check_range_rejects_nan_infinity_and_bounds():
    assert check_range("x", 0.2, 0.0, 0.5) == 0.2
    for bad in (float("nan"), float("inf"), 0.5, -0.1):
        with pytest.raises(ParameterError, match="x"):
            check_range("x", bad, 0.0, 0.5)
