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
    ("0.5s", "time", 0.5), ("20 ms", "time", 0.02), ("2min", "time", 120.0),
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


@pytest.mark.parametrize("text", ["1e999", "-1e999 mm", float("nan"), float("inf"), True])
def test_non_finite_quantities_are_refused_not_passed_inside(text):
    # before: "1e999" became inf and float('nan') passed straight through as a length
    with pytest.raises(ParameterError) as info:
        parse_quantity(text, "length")
    assert info.value.name == "quantity"


def test_cli_range_expands_inclusively_and_refuses_nan_inf_and_huge_expansions():
    import click
    import numpy as np

    from terramech.cli._common import Range

    r = Range()
    np.testing.assert_allclose(r.convert("-0.5:0.5:0.25", None, None), [-0.5, -0.25, 0.0, 0.25, 0.5])
    np.testing.assert_allclose(r.convert("0.2", None, None), [0.2])
    for bad in ("nan", "0:inf:0.1", "nan:1:0.1", "0:1:1e-9", "1:0:0.1", "0:1:0"):
        with pytest.raises(click.BadParameter):
            r.convert(bad, None, None)


def test_check_range_refuses_booleans():
    # before: hardpan_depth=True passed as 1.0 m
    for flag in (True, False):
        with pytest.raises(ParameterError, match="True/False"):
            check_range("hardpan_depth", flag, 0.0, None, low_inclusive=False)
