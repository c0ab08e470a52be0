"""Multi-pass: the rut soil of thesis Eq 6.22–6.30 (design note §8) and the rear wheel on wet clay (Fig 6.29)."""

import math

import numpy as np
import pytest

from terramech import ParameterError, RigidWheel, get_soil, solve
from terramech.wheel.multipass import (DEFAULT_COMPACTION_COEFFICIENT, _c0_of_cb, _cb_of_c0, _phi_of_cb,
                                       multipass, rut_soil)

CLAY = get_soil("Wet Clay 1")
WHEEL1 = RigidWheel.from_diameter(0.8728, 0.315)
N = 300


def _front(**kw):
    return solve(WHEEL1, CLAY, 4000.0, 0.2, segments=N, **kw)


def test_rut_soil_follows_eq_6_22_to_6_24():
    front = _front()
    rut = float(front.residual_rut_depth)
    assert rut == pytest.approx(0.8 * float(front.dynamic_sinkage))
    soil = rut_soil(CLAY, front)
    hp = min(CLAY.hardpan_depth, 2.5 * WHEEL1.width)
    assert soil.hardpan_depth == pytest.approx(CLAY.hardpan_depth - rut)
    assert soil.density == pytest.approx(CLAY.density * hp / (hp - rut))


def test_correlation_inverse_is_exact():
    # Eq 6.27 corrected to (1 + 0.37·MP): the exact inverse of Eq 6.25
    for mp in (2.3, 22.0, 31.0):
        np.testing.assert_allclose(_c0_of_cb(_cb_of_c0(np.array([0.1, 13.05, 20.5]), mp), mp), [0.1, 13.05, 20.5])


def test_friction_angle_correlation_rises_with_compaction():
    # Eq 6.28 with ·√C_b (design §12): φ must rise as the soil densifies
    cb = np.linspace(0.5, 5.0, 10)
    assert np.all(np.diff(_phi_of_cb(cb, 22.0)) > 0)


def test_relative_mode_leaves_an_uncompacted_soil_unchanged():
    front = _front(kr=1.0)  # exit at the lowest point: no residual rut
    soil = rut_soil(CLAY, front, compaction_coefficient=5.0)
    assert soil.cohesion == pytest.approx(CLAY.cohesion) and soil.friction_angle == pytest.approx(
        CLAY.friction_angle) and soil.density == pytest.approx(CLAY.density)


def test_compaction_raises_cohesion_and_friction_and_more_with_a():
    front = _front()
    soils = [rut_soil(CLAY, front, compaction_coefficient=a) for a in (1.0, 4.0)]
    assert CLAY.cohesion < soils[0].cohesion < soils[1].cohesion
    assert CLAY.friction_angle < soils[0].friction_angle < soils[1].friction_angle


def test_absolute_mode_uses_the_correlation_values():
    front, a = _front(), 1.0
    soil = rut_soil(CLAY, front, compaction_coefficient=a, correlation="absolute")
    hp = min(CLAY.hardpan_depth, 2.5 * WHEEL1.width)
    rut = float(front.residual_rut_depth)
    gamma1 = CLAY.unit_weight / 1e3 * hp / (hp - rut)
    cb_new = _cb_of_c0(CLAY.cohesion / 1e3, CLAY.moisture) + a * gamma1
    assert soil.cohesion == pytest.approx(1e3 * _c0_of_cb(cb_new, CLAY.moisture))
    assert math.degrees(soil.friction_angle) == pytest.approx(float(_phi_of_cb(cb_new, CLAY.moisture)))


@pytest.mark.parametrize("plate", ["segment", "patch"])
def test_rear_wheel_pulls_more_than_front_on_wet_clay(plate):
    # Fig 6.29: 4 kN, slip 0.2; calibrated (patch mode) to "almost double"
    front, rear = multipass(WHEEL1, CLAY, 4000.0, 0.2, passes=2, plate=plate)
    ratio = float(rear.drawbar_pull) / float(front.drawbar_pull)
    assert ratio > 1.1
    assert float(rear.dynamic_sinkage) < float(front.dynamic_sinkage)  # thesis §6.5: the rear sinks less
    if plate == "patch":
        assert ratio == pytest.approx(2.0, abs=0.02)  # DEFAULT_COMPACTION_COEFFICIENT is this calibration
    assert DEFAULT_COMPACTION_COEFFICIENT > 0


def test_multipass_is_a_loop_over_passes_and_points():
    slips = np.array([0.1, 0.3])
    results = multipass(WHEEL1, CLAY, 4000.0, slips, passes=3, segments=N)
    assert len(results) == 3 and all(r.shape == (2,) for r in results)
    by_hand = solve(WHEEL1, rut_soil(CLAY, results[0].point(1)), 4000.0, 0.3, segments=N)
    assert results[1].drawbar_pull[1] == pytest.approx(float(by_hand.drawbar_pull))
    assert isinstance(results[1].soil, tuple) and len(results[1].soil) == 2


def test_rut_soil_rejects_bad_input():
    front = _front()
    with pytest.raises(ParameterError, match="invariant"):
        rut_soil(get_soil("LETE sand (Wong)"), front)
    with pytest.raises(ParameterError, match="one operating point"):
        rut_soil(CLAY, solve(WHEEL1, CLAY, 4000.0, [0.1, 0.2], segments=N))
    with pytest.raises(ParameterError, match="WheelResult"):
        rut_soil(CLAY, {"drawbar_pull": 1.0})
    with pytest.raises(ParameterError, match="correlation"):
        rut_soil(CLAY, front, correlation="linear")
    with pytest.raises(ParameterError, match="compaction_coefficient"):
        rut_soil(CLAY, front, compaction_coefficient=-1.0)
    with pytest.raises(ParameterError, match="rut"):
        rut_soil(CLAY.with_(hardpan_depth=0.01), front)
    with pytest.raises(ParameterError, match="passes"):
        multipass(WHEEL1, CLAY, 4000.0, 0.2, passes=0)
