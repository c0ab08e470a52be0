"""The trends thesis chapter 6 reports, each a test, in both plate modes (issue 3 "Done when").

Soils are thesis Table 6.1 rows: "wet clay" = Wet Clay 1 (22 % moisture), "moist loam" = Loam, "sand" = Sand 2
(Sand 1, c = 0.1 kPa, pulls less than Loam at slip 0.2; the thesis does not say which sand it used).
Wheels: Wheel 1 (b 0.315, d 0.8728 m), Wheel 3 (b 0.267, d 0.7798 m).
"""

import numpy as np
import pytest

from terramech import PneumaticTyre, RigidWheel, TreadedWheel, get_soil, solve

CLAY, LOAM, SAND = get_soil("Wet Clay 1"), get_soil("Loam"), get_soil("Sand 2")
WHEEL1 = RigidWheel.from_diameter(0.8728, 0.315)
WHEEL3 = RigidWheel.from_diameter(0.7798, 0.267)
PLATES = pytest.mark.parametrize("plate", ["segment", "patch"])
N = 300  # none of these tests is about the discretisation


def _dp(wheel, soil, load, slip, plate, **kw):
    return solve(wheel, soil, load, slip, plate=plate, segments=N, **kw).drawbar_pull


@PLATES
def test_sinkage_grows_with_slip_and_is_larger_on_wet_clay_than_moist_loam(plate):
    # Figs 6.9, 6.19 (b 0.215 m, d 0.8728 m, 4 kN)
    wheel, slips = RigidWheel.from_diameter(0.8728, 0.215), np.linspace(0.0, 0.8, 9)
    clay = solve(wheel, CLAY, 4000.0, slips, plate=plate, segments=N).dynamic_sinkage
    loam = solve(wheel, LOAM, 4000.0, slips, plate=plate, segments=N).dynamic_sinkage
    assert np.all(np.diff(clay) > 0) and np.all(np.diff(loam) > 0)
    assert np.all(clay > loam)


@PLATES
def test_drawbar_pull_crosses_zero_at_small_slip_and_levels_off(plate):
    # Fig 6.15: positive from about 5 % slip, levelling after 20 %
    slips = np.linspace(0.0, 0.8, 81)
    dp = _dp(WHEEL1, CLAY, 4000.0, slips, plate)
    assert dp[0] < 0.0
    crossing = slips[np.argmax(dp > 0)]
    assert 0.0 < crossing <= 0.1
    early = (dp[10] - dp[0]) / 0.1  # slope over 0 … 0.1
    late = (dp[80] - dp[50]) / 0.3  # slope over 0.5 … 0.8
    assert late < 0.1 * early


@PLATES
def test_heavier_load_steepens_the_drawbar_pull_curve(plate):
    # Fig 6.15: steeper, and a lower minimum (skid) drawbar pull, as the load grows
    slips = np.array([-0.6, -0.1, 0.1])
    curves = [_dp(WHEEL1, CLAY, load, slips, plate) for load in (2000.0, 4000.0, 6000.0)]
    slopes = [c[2] - c[1] for c in curves]
    assert slopes[0] < slopes[1] < slopes[2]
    assert curves[0][0] > curves[1][0] > curves[2][0]


@PLATES
def test_wider_wheel_pulls_more(plate):
    # Fig 6.16: d 0.8728 m, b 0.315 vs 0.215 m, wet clay, 4 kN
    slips = np.array([0.1, 0.2, 0.4, 0.6])
    wide = _dp(WHEEL1, CLAY, 4000.0, slips, plate)
    narrow = _dp(RigidWheel.from_diameter(0.8728, 0.215), CLAY, 4000.0, slips, plate)
    assert np.all(wide > narrow)


@PLATES
def test_traction_sand_above_loam_above_clay(plate):
    # Fig 6.18: Wheel 3, 2 kN; sand also needs less slip for positive traction
    slips = np.array([0.05, 0.1, 0.2, 0.4])
    sand, loam, clay = (_dp(WHEEL3, s, 2000.0, slips, plate) for s in (SAND, LOAM, CLAY))
    assert np.all(sand > loam) and np.all(loam > clay)


@pytest.mark.parametrize("plate, tread_height", [("segment", 0.03), ("patch", 0.01)])
def test_treaded_pulls_more_in_slip_less_in_skid_and_more_so_with_void_ratio(plate, tread_height):
    # Figs 6.23, 6.24: moist loam, 10 kN, tread 0.03 m (0.01 m in patch mode, where the sinkage is 1.4 cm and
    # 0.03 m voids would stay empty)
    slips = np.array([-0.5, -0.3, 0.2, 0.4, 0.6])
    slick = _dp(WHEEL1, LOAM, 1e4, slips, plate)
    treaded = [_dp(TreadedWheel(WHEEL1.radius, WHEEL1.width, tread_height, v), LOAM, 1e4, slips, plate)
               for v in (0.1, 0.3, 0.5)]
    for dp in treaded:
        assert np.all(dp[:2] < slick[:2]) and np.all(dp[2:] > slick[2:])
    gain = np.array([dp - slick for dp in treaded])
    assert np.all(np.diff(gain[:, 2:], axis=0) > 0) and np.all(np.diff(gain[:, :2], axis=0) < 0)


@PLATES
def test_softer_tyre_pulls_more(plate):
    # Fig 6.26: moist loam, 4 kN, Cz from rigid-like 1e7 to 1e5 N/m.  With the thesis's un-rebalanced Fz this
    # holds at low slip (measured: in segment mode the order reverses from slip 0.2, where the soft tyre's Fz
    # falls short of W); with the vertical balance enforced it holds at every positive slip.
    stiffness = (1e7, 5e5, 2e5, 1e5)

    def curves(slips, balance):
        return np.array([_dp(PneumaticTyre(WHEEL3.radius, WHEEL3.width, cz), LOAM, 4000.0, slips, plate,
                             vertical_balance=balance) for cz in stiffness])

    assert np.all(np.diff(curves(np.array([0.05, 0.1]), "thesis"), axis=0) > 0)
    assert np.all(np.diff(curves(np.array([0.05, 0.1, 0.2, 0.4, 0.6]), "enforce"), axis=0) > 0)


@PLATES
def test_lateral_force_grows_with_slip_angle_and_load(plate):
    # Figs 6.20, 6.21: Wheel 3 on clay, slip 0.2
    angles = np.radians([0.0, 5.0, 10.0, 15.0, 20.0, 30.0])
    forces = np.array([solve(WHEEL3, CLAY, load, 0.2, angles, plate=plate, segments=N).lateral_force
                       for load in (1000.0, 2000.0, 3000.0)])
    assert forces[0, 0] == 0.0
    assert np.all(np.diff(forces, axis=1) > 0) and np.all(np.diff(forces[:, 1:], axis=0) > 0)


@PLATES
def test_lateral_force_sand_above_loam_above_clay(plate):
    # Fig 6.20: Wheel 3, slip 0.2, 2 kN
    angles = np.radians([5.0, 15.0, 30.0])
    sand, loam, clay = (solve(WHEEL3, s, 2000.0, 0.2, angles, plate=plate, segments=N).lateral_force
                        for s in (SAND, LOAM, CLAY))
    assert np.all(sand > loam) and np.all(loam > clay)


def test_lateral_force_is_odd_in_slip_angle():
    res = solve(WHEEL3, CLAY, 2000.0, 0.2, np.radians([-10.0, 10.0]), segments=N)
    assert res.lateral_force[0] == pytest.approx(-res.lateral_force[1])
    assert res.lateral_force_bulldozing[1] > 0 and res.lateral_force_soil[1] > 0
