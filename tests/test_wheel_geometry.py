"""Wheels: validation of every size, tread and tyre parameter (issue 3, item 1)."""

import math

import pytest

from terramech import ParameterError, PneumaticTyre, RigidWheel, TreadedWheel
from terramech.wheel import stiffness_from_inflation


def test_wheels_hold_their_sizes_in_si():
    w = RigidWheel.from_diameter(0.8728, 0.315)
    assert w.radius == pytest.approx(0.4364) and w.diameter == pytest.approx(0.8728)
    t = TreadedWheel(0.4, 0.3, 0.03, 0.3)
    assert (t.tread_height, t.void_ratio) == (0.03, 0.3)
    assert PneumaticTyre(0.4, 0.3, 2e5).deflection(4000.0) == pytest.approx(0.02)


@pytest.mark.parametrize("radius, width", [(0.0, 0.3), (-0.4, 0.3), (0.4, 0.0), (math.nan, 0.3), (0.4, "wide")])
def test_rigid_wheel_rejects_non_positive_sizes(radius, width):
    with pytest.raises(ParameterError):
        RigidWheel(radius, width)


def test_from_diameter_rejects_a_non_positive_diameter():
    with pytest.raises(ParameterError, match="diameter"):
        RigidWheel.from_diameter(0.0, 0.3)


@pytest.mark.parametrize("h, v, what", [(0.0, 0.3, "tread_height"), (0.4, 0.3, "tread_height"),
                                        (0.5, 0.3, "tread_height"), (0.03, 0.0, "void_ratio"),
                                        (0.03, 0.51, "void_ratio"), (0.03, -0.1, "void_ratio")])
def test_treaded_wheel_rejects_bad_tread(h, v, what):
    with pytest.raises(ParameterError, match=what):
        TreadedWheel(0.4, 0.3, h, v)


def test_void_ratio_half_is_the_largest_allowed():
    assert TreadedWheel(0.4, 0.3, 0.03, 0.5).void_ratio == 0.5


def test_tyre_needs_exactly_one_of_stiffness_and_inflation():
    with pytest.raises(ParameterError, match="exactly one"):
        PneumaticTyre(0.4, 0.3)
    with pytest.raises(ParameterError, match="exactly one"):
        PneumaticTyre(0.4, 0.3, vertical_stiffness=2e5, inflation_pressure=150e3)


def test_tyre_rejects_non_positive_stiffness_and_half_a_tread():
    with pytest.raises(ParameterError, match="vertical_stiffness"):
        PneumaticTyre(0.4, 0.3, vertical_stiffness=0.0)
    with pytest.raises(ParameterError, match="both zero"):
        PneumaticTyre(0.4, 0.3, 2e5, tread_height=0.02)


def test_inflation_fallback_spans_the_thesis_range_and_refuses_outside():
    # thesis §6.4: Cz 1e5 … 5e5 N/m for about 80 … 250 kPa
    assert stiffness_from_inflation(80e3) == pytest.approx(1e5)
    assert stiffness_from_inflation(250e3) == pytest.approx(5e5)
    assert PneumaticTyre(0.4, 0.3, inflation_pressure=165e3).stiffness == pytest.approx(3e5)
    for p in (50e3, 300e3):
        with pytest.raises(ParameterError, match="inflation_pressure"):
            PneumaticTyre(0.4, 0.3, inflation_pressure=p)
