"""The wheel solver: equilibrium, convergence, closed forms, vectorisation and every bad-input path (issue 3)."""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import beta

from terramech import (BekkerSoil, ConvergenceError, ParameterError, PneumaticTyre, ReeceSoil, RigidWheel, Soil,
                       SoilFailureError, TreadedWheel, get_soil, solve)
from terramech.laws.bearing import bearing_capacity_factors
from terramech.wheel.solver import dynamic_sinkage, static_vertical_force
from terramech.wheel.stress import PressureLaw

CLAY = get_soil("Wet Clay 1")
LOAM = get_soil("Loam")
WHEEL1 = RigidWheel.from_diameter(0.8728, 0.315)
SLIPS = np.array([-0.3, 0.0, 0.1, 0.3, 0.6])
FAST = dict(segments=300)  # tests not about N


# ---------------------------------------------------------------------------------------------------- equilibrium
@pytest.mark.parametrize("plate", ["segment", "patch"])
@pytest.mark.parametrize("wheel", [WHEEL1, TreadedWheel(0.4364, 0.315, 0.002, 0.3), PneumaticTyre(0.39, 0.267, 2e5)])
def test_static_solution_carries_the_load(wheel, plate):
    res = solve(wheel, LOAM, 4000.0, SLIPS, plate=plate)
    # the root search's tolerance is 1e-10·W
    np.testing.assert_allclose(res.static_vertical_force, 4000.0, rtol=1e-9)
    # and independently re-evaluated from the reported sinkage and substitute radius
    fz = static_vertical_force(res.static_sinkage.flat[0], res.substitute_radius.flat[0], wheel.width,
                               PressureLaw("lsa", LOAM), plate, 1000)
    assert float(fz) == pytest.approx(4000.0, rel=1e-9)


@pytest.mark.parametrize("plate", ["segment", "patch"])
def test_enforce_balances_the_dynamic_vertical_force(plate):
    res = solve(WHEEL1, CLAY, 4000.0, SLIPS, plate=plate, vertical_balance="enforce", **FAST)
    np.testing.assert_allclose(res.vertical_force, 4000.0, rtol=1e-9)
    assert res.options.vertical_balance == "enforce"


def test_thesis_balance_does_not_rebalance_and_uses_lyasko_sinkage():
    res = solve(WHEEL1, CLAY, 4000.0, SLIPS, **FAST)
    z_s = res.static_sinkage.flat[0]
    np.testing.assert_allclose(res.dynamic_sinkage, z_s * np.where(SLIPS > 0, (1 + SLIPS) / (1 - 0.5 * SLIPS), 1))
    assert np.ptp(res.vertical_force) > 0.05 * 4000.0  # Fz ≠ W in general (thesis §6.3, design §5.6)


def test_dynamic_sinkage_is_static_under_skid_and_grows_as_lyasko():
    np.testing.assert_allclose(dynamic_sinkage(0.01, [-0.5, 0.0, 0.5]), [0.01, 0.01, 0.01 * 1.5 / 0.75])


# ---------------------------------------------------------------------------------------------------- convergence
@pytest.mark.parametrize("soil", [LOAM, CLAY])
def test_patch_results_change_less_than_0p1_percent_when_n_doubles(soil):
    coarse = solve(WHEEL1, soil, 4000.0, SLIPS, np.radians(5.0), plate="patch", segments=500)
    fine = solve(WHEEL1, soil, 4000.0, SLIPS, np.radians(5.0), plate="patch", segments=1000)
    for name in ("drawbar_pull", "thrust", "torque", "vertical_force", "lateral_force", "static_sinkage"):
        a, b = getattr(coarse, name), getattr(fine, name)
        scale = np.max(np.abs(b))  # DP crosses zero: compare against the curve's magnitude
        assert np.max(np.abs(a - b)) < 1e-3 * scale, name


@pytest.mark.parametrize("name", ["Wet Clay 1", "Sand 2", "Loam"])
def test_segment_mode_tends_to_the_rigid_plastic_limit(name):
    # design §5.2: as N grows the segment plate B → 0, D1 → 1, the elastic term vanishes, sc, sq → 1, so
    # p → c·Nc + γ·z·Nq and Fz → 2Rb ∫ (c·Nc + γ·R(cos θ − cos θs)·Nq) cos θ dθ
    soil = get_soil(name)
    law = PressureLaw("lsa", soil)
    radius, width, z = 0.4, 0.3, 0.02
    theta_s = math.acos(1 - z / radius)
    nc, nq, _ = bearing_capacity_factors(soil.friction_angle)
    limit = 2 * radius * width * quad(lambda t: (soil.cohesion * nc + soil.unit_weight * radius * (
        math.cos(t) - math.cos(theta_s)) * nq) * math.cos(t), 0.0, theta_s)[0]
    err = [abs(float(static_vertical_force(z, radius, width, law, "segment", n)) / limit - 1)
           for n in (250, 16000)]
    assert err[1] < 3e-4 and err[1] < err[0] / 4


def test_phi_zero_segment_static_load_is_cohesive_bearing_times_contact_area():
    soil = Soil(cohesion=12e3, friction_angle=0.0, density=1800.0, youngs_modulus=5e6, poisson_ratio=0.4,
                hardpan_depth=1.0, shear_modulus=0.006)
    wheel = RigidWheel(0.265, 0.16)  # the 0.16 m × 0.53 m wheel of thesis §6.3.1
    for n, tol in ((1000, 5e-3), (16000, 5e-4)):
        res = solve(wheel, soil, 1500.0, 0.0, segments=n)
        z = float(res.static_sinkage)
        theta_s = math.acos(1 - z / wheel.radius)
        area = 2 * wheel.radius * math.sin(theta_s) * wheel.width
        # φ = 0: Nc = π + 2, Nq = 1, sc → 1 as the segment B → 0; plus the surcharge term γ·z(θ)
        weight = 2 * wheel.radius ** 2 * wheel.width * soil.unit_weight * (
            theta_s / 2 + math.sin(2 * theta_s) / 4 - math.cos(theta_s) * math.sin(theta_s))
        assert 1500.0 == pytest.approx(soil.cohesion * (math.pi + 2) * area + weight, rel=tol)


# --------------------------------------------------------------------------------------------------- Bekker closed form
def _bekker_soil(n):
    return BekkerSoil(n=n, kc=1e3, kphi=1e6, cohesion=1e3, friction_angle=0.5, shear_modulus=0.02)


def test_bekker_towed_static_sinkage_matches_eq_2_9_for_small_sinkage():
    # Eq 2.9 (n = 1 exact for a parabolic rim): z0 = [3W / ((3 − n)·b·k·√D)]^(2/(2n+1)), k = kc/b + kφ.
    # A towed wheel carries W on its front half (no rebound: kr = 0, θM = 0); the error is O(z/D).
    soil, wheel = _bekker_soil(1.0), RigidWheel(0.5, 0.3)
    k = soil.kc / wheel.width + soil.kphi
    errors = []
    for load in (200.0, 1000.0):
        z0 = (3 * load / (2 * wheel.width * k * math.sqrt(1.0))) ** (2 / 3)
        towed = solve(wheel, soil, load, 0.0, pressure_law="bekker", vertical_balance="enforce", a0=0.0,
                      a1=0.0, kr=0.0, segments=2000)
        errors.append(abs(float(towed.dynamic_sinkage) / z0 - 1))
    assert errors[0] < 2e-3 and errors[1] < 6e-3  # z/D = 0.01 and 0.03


@pytest.mark.parametrize("n", [0.5, 0.79, 1.3])
def test_bekker_static_sinkage_matches_the_small_sinkage_integral(n):
    # symmetric static contact, parabolic rim: W = b·k·√D·z^(n+½)·B(n+1, ½) (each half carries half of it;
    # Eq 2.9 replaces B(n+1, ½)/2 by (3 − n)/3, exact at n = 1 only)
    soil, wheel, load = _bekker_soil(n), RigidWheel(0.5, 0.3), 400.0
    k = soil.kc / wheel.width + soil.kphi
    z = (load / (wheel.width * k * beta(n + 1, 0.5))) ** (1 / (n + 0.5))
    res = solve(wheel, soil, load, 0.0, pressure_law="bekker", segments=4000)
    assert float(res.static_sinkage) == pytest.approx(z, rel=0.02 * z / 0.01 + 1e-3)


def test_reece_law_runs_in_the_same_solver_and_balances():
    soil = ReeceSoil(n=0.8, kc_prime=50.0, kphi_prime=500.0, cohesion=2e3, friction_angle=0.5)
    res = solve(WHEEL1, soil, 3000.0, SLIPS, pressure_law="reece", **FAST)
    assert res.options.plate == "width"
    assert float(res.static_vertical_force.flat[0]) == pytest.approx(3000.0, rel=1e-9)
    assert res.drawbar_pull[-1] > 0 > res.drawbar_pull[0]


# ------------------------------------------------------------------------------------------------------ vectorisation
def test_solve_broadcasts_slip_against_slip_angle_and_matches_pointwise():
    slips, angles = np.array([0.1, 0.3]), np.radians([[0.0], [5.0], [10.0]])
    grid = solve(WHEEL1, CLAY, 4000.0, slips, angles, **FAST)
    assert grid.shape == (3, 2) and grid.lateral_force.shape == (3, 2)
    one = solve(WHEEL1, CLAY, 4000.0, 0.3, np.radians(10.0), **FAST)
    assert float(one.drawbar_pull) == pytest.approx(grid.drawbar_pull[2, 1], rel=1e-12)
    assert float(one.lateral_force) == pytest.approx(grid.lateral_force[2, 1], rel=1e-12)
    assert grid.point((2, 1)).drawbar_pull == pytest.approx(grid.drawbar_pull[2, 1])


def test_result_reports_its_options_stresses_and_frozen_arrays():
    res = solve(WHEEL1, CLAY, 4000.0, SLIPS, plate="patch", stresses=True, **FAST)
    assert res.options.plate == "patch" and res.options.segments == 300
    st = res.stresses["slick"]
    assert st.theta.shape == (SLIPS.size, 300) and st.normal_stress.min() >= 0.0
    # the stress arrays integrate to the reported forces (one integrand, one place)
    dtheta = (res.entry_angle - res.exit_angle)[:, None] / 300
    r, b = WHEEL1.radius, WHEEL1.width
    fz = r * b * np.sum((st.normal_stress * np.cos(st.theta) + st.shear_stress * np.sin(st.theta)) * dtheta, -1)
    np.testing.assert_allclose(fz, res.vertical_force, rtol=1e-12)
    with pytest.raises(ValueError):
        res.drawbar_pull[0] = 0.0
    cols = res.columns()
    assert {"slip", "drawbar_pull_N", "torque_Nm", "sinkage_m", "vertical_force_N", "lateral_force_N"} <= set(cols)


def test_drawbar_pull_is_thrust_minus_compaction_and_angles_follow_eq_6_8():
    res = solve(WHEEL1, CLAY, 4000.0, SLIPS, **FAST)
    np.testing.assert_allclose(res.drawbar_pull, res.thrust - res.compaction_resistance)
    z, r = res.dynamic_sinkage, WHEEL1.radius
    np.testing.assert_allclose(res.entry_angle, np.arccos(1 - z / r), rtol=1e-9)
    np.testing.assert_allclose(res.max_stress_angle, (0.4 + 0.2 * SLIPS) * res.entry_angle)
    np.testing.assert_allclose(res.exit_angle, -np.arccos(1 - 0.2 * z / r), rtol=1e-9)


# ----------------------------------------------------------------------------------------------------- soil failure
def test_load_beyond_capacity_raises_with_the_largest_load():
    wheel = RigidWheel(0.265, 0.16)
    with pytest.raises(SoilFailureError) as info:
        solve(wheel, CLAY, 1e6, 0.1, **FAST)
    max_load = info.value.max_load
    assert 0 < max_load < 1e6 and "largest load" in str(info.value)
    # the reported capacity is carried (just below it the solve succeeds)
    assert float(solve(wheel, CLAY, 0.999 * max_load, 0.0, **FAST).static_sinkage) <= 0.8 * CLAY.hardpan_depth


def test_dynamic_sinkage_beyond_the_cap_raises_with_the_load_that_fits():
    shallow = LOAM.with_(hardpan_depth=0.05)
    wheel = RigidWheel(0.4, 0.2)
    z_static = 0.8 * 0.05 * 0.5  # sized so that slip 0.9 (factor 3.45) passes 0.8·H
    load = float(static_vertical_force(z_static, 0.4, 0.2, PressureLaw("lsa", shallow), "segment", 300))
    with pytest.raises(SoilFailureError, match="digs in") as info:
        solve(wheel, shallow, load, [0.0, 0.9], **FAST)
    assert info.value.max_load < load
    solve(wheel, shallow, 0.999 * info.value.max_load, [0.0, 0.9], **FAST)


def test_enforce_beyond_capacity_raises_soil_failure():
    with pytest.raises(SoilFailureError, match="enforce"):
        solve(RigidWheel(0.265, 0.16), CLAY.with_(hardpan_depth=0.03), 2000.0, [0.0, 0.5],
              vertical_balance="enforce", **FAST)


# ------------------------------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs, match", [
    (dict(load=0.0), "load"), (dict(load=-1.0), "load"), (dict(load=math.nan), "load"),
    (dict(slip=1.0), "slip"), (dict(slip=[0.1, -1.2]), "slip"), (dict(slip=math.nan), "slip"),
    (dict(slip="fast"), "slip"),
    (dict(slip_angle=math.pi / 2), "slip_angle"), (dict(slip_angle=-math.pi / 2), "slip_angle"),
    (dict(slip=[0.1, 0.2], slip_angle=[0.0, 0.1, 0.2]), "broadcast"),
    (dict(pressure_law="wong"), "pressure_law"), (dict(plate="disc"), "plate"),
    (dict(vertical_balance="exact"), "vertical_balance"), (dict(segments=1), "segments"),
    (dict(segments=10.5), "segments"), (dict(segments=True), "segments"),
    (dict(a0=-0.1), "a0"), (dict(a0=1.5), "a0"), (dict(a1=2.0), "a1"), (dict(kr=1.5), "kr"), (dict(kr=-0.1), "kr"),
    (dict(a0=0.9, a1=0.2, slip=0.8), "a0 \\+ a1"), (dict(tolerance=0.0), "tolerance"),
    (dict(tolerance=0.1), "tolerance"), (dict(lsa_a0=0.0), "lsa_a0"), (dict(void_geometry="outer"), "void_geometry"),
    (dict(rubber_friction="yes"), "rubber_friction"),
])
def test_solve_rejects_bad_input(kwargs, match):
    args = dict(wheel=WHEEL1, soil=CLAY, load=4000.0, slip=0.1)
    args.update(kwargs)
    with pytest.raises(ParameterError, match=match):
        solve(args.pop("wheel"), args.pop("soil"), args.pop("load"), args.pop("slip"), **args)


def test_solve_rejects_a_soil_that_does_not_fit_the_law_and_a_non_wheel():
    with pytest.raises(ParameterError, match="bekker"):
        solve(WHEEL1, get_soil("LETE sand (Wong)"), 4000.0, 0.1)
    with pytest.raises(ParameterError, match="BekkerSoil"):
        solve(WHEEL1, CLAY, 4000.0, 0.1, pressure_law="bekker")
    with pytest.raises(ParameterError, match="wheel"):
        solve("Wheel 1", CLAY, 4000.0, 0.1)


def test_enforce_reports_a_discontinuous_balance_as_convergence_error():
    # envelope voids take soil shear only once filled (z > h): the τ·sin θ part of Fz jumps at z = h; a load
    # inside the jump has no balanced sinkage and must not be returned as one
    from terramech.wheel.result import SolveOptions
    from terramech.wheel.solver import _combine
    from terramech.wheel.treads import surfaces

    wheel, h = TreadedWheel(0.4364, 0.315, 0.02, 0.5), 0.02
    parts = surfaces(wheel.radius, h, 0.5, LOAM.tyre_friction, "envelope")
    opts = SolveOptions(segments=300, vertical_balance="enforce")
    slip = np.array([0.5])
    fz = [float(_combine(parts, wheel.width, np.array([z]), slip, np.zeros(1), PressureLaw("lsa", LOAM),
                         opts, False)["vertical_force"][0]) for z in (h, h * (1 + 1e-9))]
    assert fz[1] > fz[0] * (1 + 1e-6)  # the jump is real (and far above the 1e-10 tolerance)
    with pytest.raises(ConvergenceError, match="vertical balance"):
        solve(wheel, LOAM, 0.5 * (fz[0] + fz[1]), 0.5, vertical_balance="enforce", **FAST)
