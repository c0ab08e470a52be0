"""Plane-strain MPM of the rolling-wheel workflow: back-ends, gravity column, Prandtl punch, wheel indentation and
rolling (design note "Large deformation", validation order column → punch → indentation → rolling).

Default tests are small (coarse grids, a few thousand steps); the validation at the resolution the note asks for
(punch within 5 % of 2 + π, rolling trends, two mesh levels) is marked slow.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

pytest.importorskip("numba")

from terramech.errors import ParameterError  # noqa: E402
from terramech.fe.roll.cases import (ColumnCase, IndentationCase, PunchCase, PunchResult, RollingCase,  # noqa: E402
                                     run_column, run_indentation, run_punch, run_rolling, thesis_soil,
                                     window_ratio)
from terramech.fe.roll.contact import ContactLaw  # noqa: E402
from terramech.fe.roll import kernels  # noqa: E402
from terramech.fe.roll.grid import Grid  # noqa: E402
from terramech.fe.roll.kernels import SHAPE_CIRCLE, body_sdf  # noqa: E402
from terramech.fe.roll.material import MpmSoil  # noqa: E402
from terramech.fe.roll.mpm import Controls, MpmModel  # noqa: E402
from terramech.fe.roll.wheel import RigidBody  # noqa: E402

PRANDTL = 2.0 + math.pi


def _wheel_model(backend: str, model: str, smoothing: str = "block", contact: str = "particle",
                 dilation_deg: float = 5.0, transfer: str = "flip", cohesion: float = 5e3,
                 friction_deg: float = 30.0) -> MpmModel:
    grid = Grid(length=0.8, depth=0.3, cell=0.05, clearance=0.4)
    soil = MpmSoil(density=2000.0, youngs_modulus=1e7, poisson_ratio=0.3, cohesion=cohesion,
                   friction_angle=math.radians(friction_deg), dilation_angle=math.radians(dilation_deg), model=model)
    body = RigidBody(SHAPE_CIRCLE, np.array([0.2, 0.0, 0.0, 0.0]), np.array([0.4, 0.3 + 0.2 - 0.002]), mass=50.0,
                     inertia=1.0, vx=lambda t: 0.5, vy=None, omega=None, fy=lambda t: -2e4)
    return MpmModel(grid, soil, Controls(backend=backend, smoothing=smoothing, transfer=transfer), body=body,
                    contact=ContactLaw(0.5, method=contact, reach=0.5))


@pytest.mark.parametrize("model, smoothing, contact, transfer", [
    ("drucker-prager", "block", "particle", "flip"), ("mohr-coulomb", "block", "particle", "flip"),
    ("drucker-prager", "nodal", "particle", "flip"), ("drucker-prager", "cell", "particle", "flip"),
    ("drucker-prager", "coarse", "particle", "flip"), ("drucker-prager", "none", "particle", "flip"),
    ("drucker-prager", "block-elastic", "particle", "flip"), ("mohr-coulomb", "block-elastic", "particle", "flip"),
    ("drucker-prager", "block-elastic", "grid", "flip"), ("mohr-coulomb", "block", "particle", "apic"),
    ("drucker-prager", "block-elastic", "grid", "apic"),
    ("drucker-prager", "block-elastic-apex", "particle", "flip")])
def test_numba_and_numpy_backends_give_the_same_run(model, smoothing, contact, transfer):
    """The compiled kernels and the NumPy fallback run the same operations: states agree to round-off
    (1e-9 relative after 40 steps of a loaded, rolling, yielding model; only summation round-off may differ),
    for each volumetric smoothing, both contact methods and both velocity transfers."""
    runs = []
    for backend in ("numba", "numpy"):
        m = _wheel_model(backend, model, smoothing, contact, transfer=transfer)
        touching = 0.0
        for _ in range(40):
            m.step()
            touching = max(touching, m.contact_resultant[3])
        runs.append(m)
    a, b = runs
    assert np.max(a.plastic) > 0.0  # the comparison covers plastic returns
    assert touching > 0  # ... and contact
    if transfer == "apic":
        assert np.max(np.abs(a.affine)) > 0.0
    for name in ("x", "v", "sig", "vol", "plastic", "ut", "affine"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=1e-9,
                                   atol=1e-9 * np.max(np.abs(getattr(a, name))), err_msg=name)
    np.testing.assert_allclose(a.body.centre, b.body.centre, rtol=1e-12)
    np.testing.assert_allclose(a.body.angular_velocity, b.body.angular_velocity, rtol=1e-9)


@pytest.mark.parametrize("dilation_deg", [0.0, 5.0])
def test_block_elastic_smoothing_differs_from_the_total_block_only_through_plastic_dilation(dilation_deg):
    """``"block-elastic"`` averages the elastic part of the volumetric strain rate and leaves each particle its
    plastic dilation.  Mohr-Coulomb with ψ = 0 has no plastic volume change (away from the apex, which this
    rolling, yielding model does not reach), so the two runs agree to round-off; with ψ = 5° they differ, and the
    dilatant run's particles carry a positive plastic dilation rate where they yield."""
    runs = []
    for smoothing in ("block", "block-elastic"):
        m = _wheel_model("numba", "mohr-coulomb", smoothing, dilation_deg=dilation_deg)
        for _ in range(40):
            m.step()
        runs.append(m)
    a, b = runs
    assert np.max(a.plastic) > 0.0
    diff = np.max(np.abs(a.sig - b.sig)) / np.max(np.abs(a.sig))
    if dilation_deg == 0.0:
        assert diff < 1e-9
    else:
        assert diff > 1e-6
        assert np.max(b.plastic_dilation_rate) > 0.0


def _apex_model(backend: str, model: str, smoothing: str) -> MpmModel:
    """The small rolling model on a weak frictional soil (c = 200 Pa, φ = 45°, ψ = 0) whose surface particles reach
    the tension apex p_apex = c cot φ (DP: d / tan β) within 40 steps."""
    return _wheel_model(backend, model, smoothing, dilation_deg=0.0, cohesion=200.0, friction_deg=45.0)


def _run_counting_apex(m: MpmModel, steps: int = 40) -> int:
    """Advance ``m`` by ``steps`` steps; the number of (particle, step) pairs that end a step on the apex."""
    has_apex, p_apex = kernels.apex_mean_stress(m.kind, m.mp)
    assert has_apex
    count = 0
    for _ in range(steps):
        m.step()
        count += int(np.sum(kernels._at_apex(has_apex, p_apex, m.sig[:, 0], m.sig[:, 1], m.sig[:, 2])))
    return count


@pytest.mark.parametrize("model", ["drucker-prager", "mohr-coulomb"])
def test_block_elastic_apex_backends_agree_through_apex_returns(model):
    """``"block-elastic-apex"`` takes an apex particle out of its block's elastic mean and gives it its own
    ``tr L``: the compiled and NumPy kernels run the same operations (including the apex test on the mean stress),
    so their states agree to round-off (1e-9 relative, as the other back-end test) on a run where particles do
    return to the apex (asserted, with both cones: MC's apex stress comes back through an eigenvector rotation)."""
    runs = [_apex_model(backend, model, "block-elastic-apex") for backend in ("numba", "numpy")]
    counts = [_run_counting_apex(m) for m in runs]
    assert counts[0] > 0 and counts[0] == counts[1]
    a, b = runs
    for name in ("x", "v", "sig", "vol", "plastic", "plastic_dilation_rate"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=1e-9,
                                   atol=1e-9 * np.max(np.abs(getattr(a, name))), err_msg=name)


@pytest.mark.parametrize("reaches_apex", [False, True])
def test_block_elastic_apex_differs_from_block_elastic_only_at_the_apex(reaches_apex):
    """The apex variant changes only the particles whose stress sits on the tension apex: on the default small
    model (c = 5 kPa, ψ = 5°: plastic dilation, no apex) it is block-elastic to round-off (1e-9 relative on the
    stress); on the weak soil where particles reach the apex the stresses differ (> 1e-6 relative)."""
    make = _apex_model if reaches_apex else (lambda be, model, sm: _wheel_model(be, model, sm))
    runs = [make("numba", "drucker-prager", smoothing) for smoothing in ("block-elastic", "block-elastic-apex")]
    counts = [_run_counting_apex(m) for m in runs]
    a, b = runs
    assert np.max(a.plastic) > 0.0
    diff = np.max(np.abs(a.sig - b.sig)) / np.max(np.abs(a.sig))
    if reaches_apex:
        assert min(counts) > 0
        assert diff > 1e-6
    else:
        assert counts == [0, 0]
        assert diff < 1e-9


def test_block_elastic_apex_smoothing_is_accepted_in_2d_and_refused_in_3d_and_misspelt():
    """The new name is a 2D option like the others; the 3D kernels have no such scheme and say so (their
    ψ = 0 "block-elastic" is the total-strain block); a misspelt name lists the valid ones."""
    from terramech.fe.roll.grid3d import Grid3D
    from terramech.fe.roll.mpm3d import MpmModel3D

    assert Controls(smoothing="block-elastic-apex").smoothing == "block-elastic-apex"
    with pytest.raises(ParameterError, match="block-elastic-apex"):
        Controls(smoothing="block-elastic-apx")
    grid = Grid3D(length=0.4, depth=0.2, half_width=0.2, cell=0.1, clearance=0.1)
    with pytest.raises(ParameterError, match="smoothing.*in 3D"):
        MpmModel3D(grid, thesis_soil(), Controls(smoothing="block-elastic-apex"))


def test_rolling_default_is_block_elastic_apex_in_2d_and_block_elastic_in_3d():
    """The 2D rolling runs (``RollingCase``, ``fe roll run`` / ``compare``) default to the apex variant, which
    removes block-elastic's apex ratchet (docs/fe_roll.md, roll8/roll9); the 3D rolling run (``RollingCase3D``,
    ``fe roll run3d``) has no such scheme and runs the same protocol as ``"block-elastic"`` (ψ = 0: the total-strain
    block, accepted by the 3D model), while ``run3d --smoothing block-elastic-apex`` is refused as a usage error."""
    from click.testing import CliRunner

    from terramech.cli import main
    from terramech.cli.fe_roll import roll
    from terramech.fe.roll.cases import ROLLING_SMOOTHING, ROLLING_SMOOTHING_3D
    from terramech.fe.roll.cases3d import rolling_controls_3d
    from terramech.fe.roll.grid3d import Grid3D
    from terramech.fe.roll.mpm3d import MpmModel3D

    assert ROLLING_SMOOTHING == "block-elastic-apex" and ROLLING_SMOOTHING_3D == "block-elastic"
    assert RollingCase().controls.smoothing == ROLLING_SMOOTHING
    # the cohesive thesis soil (φ = 0) has no tension apex, so its rolling runs are block-elastic's to the bit;
    # the frictional one (φ = 45°) has one
    for friction_deg, has in ((0.0, False), (45.0, True)):
        m = _wheel_model("numba", "drucker-prager", ROLLING_SMOOTHING, dilation_deg=0.0, friction_deg=friction_deg)
        assert kernels.apex_mean_stress(m.kind, m.mp)[0] is has
    options = {name: next(p for p in roll.commands[name].params if p.name == "smoothing")
               for name in ("run", "compare", "run3d")}
    assert {name: opt.default for name, opt in options.items()} == {
        "run": ROLLING_SMOOTHING, "compare": ROLLING_SMOOTHING, "run3d": ROLLING_SMOOTHING_3D}
    assert ROLLING_SMOOTHING not in options["run3d"].type.choices  # so the call below cannot start a 3D run
    ctrl3d = rolling_controls_3d(RollingCase().controls)
    assert ctrl3d.smoothing == ROLLING_SMOOTHING_3D and ctrl3d.flip == RollingCase().controls.flip
    grid = Grid3D(length=0.4, depth=0.2, half_width=0.2, cell=0.1, clearance=0.1)
    assert MpmModel3D(grid, thesis_soil(0.25, math.radians(45.0)), ctrl3d).smooth == \
        MpmModel3D(grid, thesis_soil(0.25, math.radians(45.0)), Controls(smoothing="block")).smooth
    res = CliRunner().invoke(main, ["fe", "roll", "run3d", "--smoothing", "block-elastic-apex"])
    assert res.exit_code == 2 and "block-elastic-apex" in res.output


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_a_particle_outside_the_grid_stops_the_run_with_a_convergence_error(backend):
    """A particle beyond the ghost layers (or a NaN position) raises instead of writing outside the grid."""
    from terramech.errors import ConvergenceError

    m = _wheel_model(backend, "drucker-prager")
    m.x[0, 0] = -1.0
    with pytest.raises(ConvergenceError, match="left the grid"):
        m.step()
    m.x[0, 0] = np.nan
    with pytest.raises(ConvergenceError):
        m.step()


def test_wheel_signed_distance_is_radius_offset_and_normal_is_radial():
    """Circle without lugs: d = |x − c| − R and n = (x − c)/|x − c| (exact geometry)."""
    d, nx, ny = body_sdf(SHAPE_CIRCLE, np.array([0.3, 0.0, 0.0, 0.0]), 1.0, 2.0, 0.0, 1.3, 2.4)
    assert d == pytest.approx(0.5 - 0.3)
    assert (nx, ny) == pytest.approx((0.6, 0.8))


def test_lug_protrudes_below_the_rim():
    """A lug pointing down (θ = 0) of height e: the point R + e/2 below the centre is inside the body."""
    sp = np.array([0.3, 4.0, 0.04, 0.02])
    d_in, _, _ = body_sdf(SHAPE_CIRCLE, sp, 0.0, 0.0, 0.0, 0.0, -0.32)
    d_side, _, _ = body_sdf(SHAPE_CIRCLE, sp, 0.0, 0.0, math.pi / 4, 0.0, -0.32)  # lugs turned away
    assert d_in < 0.0 < d_side


def test_gravity_column_reaches_the_k0_stress_state():
    """Elastic column loaded by gravity from zero stress settles to σyy = −ρgz and σxx/σyy = ν/(1−ν).

    σyy is compared per cell (mean of its particle rows), K0 per 2 × 2-cell smoothing block (the default
    ``smoothing="block-elastic"`` holds one elastic volumetric strain per block, so σxx varies linearly inside a
    block about the right block mean — the B-bar/P0 discretisation error), both away from the free surface and the base (the
    quadratic B-splines see the boundary there): 1.5 % on σyy, 3.5 % on K0 (measured 2.1 % low in the interior,
    3.2 % in the second block below the surface).
    The residual kinetic energy shows the column is at rest.
    """
    res = run_column(ColumnCase())
    per_cell = ColumnCase().controls.per_cell

    def cells(a):
        return a.reshape(-1, per_cell).mean(axis=1)[2:-2]

    def blocks(a):
        return a.reshape(-1, 2 * per_cell).mean(axis=1)[1:-1]

    np.testing.assert_allclose(cells(res.sigma_yy), cells(res.sigma_yy_exact), rtol=0.015)
    k0 = blocks(res.sigma_xx) / blocks(res.sigma_yy)
    np.testing.assert_allclose(k0, res.k0_exact, rtol=0.035)
    weight = 2000.0 * 9.81 * 1.0 * 0.2
    assert res.kinetic_energy < 1e-6 * weight * 1.0


def test_prandtl_punch_coarse_plateau_is_above_and_near_two_plus_pi():
    """Rough strip on φ = 0 soil, coarse grid (5 cells under the half-footing): the load levels off near the
    Prandtl pressure from above.  A coarse MPM overestimates (the B-spline smears the footing edge over about
    a cell, and the 2 × 2-cell volumetric blocks are a fifth of the footing), so the coarse check is
    2 + π <= plateau <= 1.25 (2 + π) (measured +6 %); the 5 % check at two finer levels is the slow test below."""
    res = run_punch(PunchCase(cells_per_half_width=5))
    assert PRANDTL <= res.plateau <= 1.25 * PRANDTL
    last = res.bearing_ratio[res.settlement_ratio > 0.75 * res.settlement_ratio[-1]]
    assert np.ptp(last) < 0.05 * res.plateau  # levelled off (measured 1 % over the last quarter)


def test_punch_deceleration_ramp_ends_at_rest_at_the_final_settlement():
    """The smooth stop (``stop_time``): the footing speed integrates to the final settlement s/B·B (trapezoid
    rule on 10⁵ intervals, 1e-6), is continuous where the ramp starts and is zero at its end and in the hold; a
    ramp longer than the settlement allows is refused."""
    case = PunchCase(stop_time=0.2, hold_time=0.1)
    t1 = case.constant_speed_time
    t = np.linspace(0.0, t1 + case.stop_time + case.hold_time, 100001)
    v = np.array([case.footing_speed(ti) for ti in t])
    assert np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(t)) == pytest.approx(0.04 * 1.0, rel=1e-6)
    assert case.footing_speed(t1 - 1e-9) == pytest.approx(case.footing_speed(t1 + 1e-9), rel=1e-6)
    assert case.footing_speed(t1 + case.stop_time) == 0.0
    with pytest.raises(ParameterError, match="stop_time"):
        PunchCase(stop_time=2.0)


@pytest.mark.slow
def test_prandtl_punch_plateau_converges_to_two_plus_pi_within_5_percent():
    """Two levels (10 and 20 cells under the half-footing): the constant-speed plateau (pure FLIP, 0.05 m/s)
    falls with refinement towards 2 + π and is within 5 % of it at both (measured +3.8 % and +1.5 %).  This is
    the pushed value, not a quasi-static one: the same footing held at rest loses half its load (pure FLIP) or
    creeps by 10–13 % in 0.5 s (FLIP 0.9/0.95, APIC), see the xfail test below and docs/fe_roll.md, so design
    note validation step 2 is not closed by this test."""
    coarse = run_punch(PunchCase(cells_per_half_width=10))
    fine = run_punch(PunchCase(cells_per_half_width=20))
    assert PRANDTL < fine.plateau < coarse.plateau
    assert coarse.plateau == pytest.approx(PRANDTL, rel=0.05)
    assert fine.plateau == pytest.approx(PRANDTL, rel=0.05)


@functools.lru_cache(maxsize=None)
def _held_punch(cells: int, smoothing: str) -> PunchResult:
    """The held-punch protocol of docs/fe_roll.md ("Held punch"): FLIP 0.9, 0.05 m/s to s/B = 0.04, 0.2 s
    half-cosine stop, 0.5 s at rest (cached: the slow tests share the 10-cell run)."""
    return run_punch(PunchCase(cells_per_half_width=cells, stop_time=0.2, hold_time=0.5,
                               controls=Controls(damping=0.05, flip=0.9, smoothing=smoothing)))


def _end_of_push(res: PunchResult) -> float:
    return float(res.bearing_ratio[res.time <= res.push_time + 1e-12][-1])


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="the block volumetric smoothing creeps in yielded soil at rest: held q/c "
                   "5.47 -> 5.19 in 0.5 s at 10 cells (0.95 x), still falling; docs/fe_roll.md 'Held punch'")
def test_prandtl_punch_with_block_smoothing_keeps_its_load_at_rest():
    """A rate-independent soil at rest keeps its load: the held q/c (mean over the last tenth of the hold) within
    2 % of the q/c at rest right after the stop.  With the default block smoothing it is not (measured −5 % in
    0.5 s with FLIP 0.9, the same at half and a quarter of the push speed; an elastic soil keeps its load)."""
    res = _held_punch(10, "block")
    assert res.kinetic_energy[-1] < 1e-4 * res.work[-1]  # the soil is at rest (measured 4e-6)
    assert res.held == pytest.approx(_end_of_push(res), rel=0.02)


@pytest.mark.slow
def test_prandtl_punch_with_cell_smoothing_is_quasi_static_at_rest():
    """The quasi-static protocol: with the cell volumetric smoothing the footing held at rest keeps its load
    within 2 % (measured −1.0 % at 10 cells) and the soil comes to rest (kinetic energy < 10⁻⁴ of the work;
    measured 10⁻⁸)."""
    res = _held_punch(10, "cell")
    assert res.kinetic_energy[-1] < 1e-4 * res.work[-1]
    assert res.held == pytest.approx(_end_of_push(res), rel=0.02)


@pytest.mark.slow
def test_quasi_static_prandtl_punch_converges_to_two_plus_pi_within_5_percent():
    """Design note validation step 2 on a quasi-static solution (the held q/c of the cell-smoothing protocol):
    it falls with refinement and is within 5 % of 2 + π at 20 cells per half-width, where the hold has levelled
    off (change over the last 0.3 s of the hold below 1 %).  Measured held q/c 5.526 (+7.5 %, not within 5 %)
    at 10 cells and 5.330 (+3.7 %) at 20 cells, last-0.3-s change −0.45 % (docs/fe_roll.md "Held punch")."""
    coarse, fine = _held_punch(10, "cell"), _held_punch(20, "cell")
    assert PRANDTL < fine.held < coarse.held
    assert fine.held == pytest.approx(PRANDTL, rel=0.05)
    late = fine.time >= fine.push_time + 0.2
    q = fine.bearing_ratio[late]
    assert abs(q[-1] - q[0]) < 0.01 * fine.held


def test_indentation_on_cohesive_soil_rises_with_decreasing_slope_near_the_chord_estimate():
    """Thesis Fig 3.8 trend (cohesive, φ = ψ = 0, c/(ρgd) = 1.25): Q rises monotonically with a decreasing slope
    up to s/d = 0.1.  The flat-strip estimate ((2 + π)·c + γs)·chord is a guide within 30 % at s/d = 0.1 (it
    neglects the curved contact, the heave and the elastic sinkage; the comparison with felupe is the slow
    test below)."""
    res = run_indentation(IndentationCase(cells_per_diameter=12, length=1.2, records=10))
    q, s = res.load, res.sinkage_ratio
    # rises: each fifth of the curve above the one before (single records step by ±3 %: the contact takes
    # on particles one at a time)
    fifths = q[-10:].reshape(5, -1).mean(axis=1)
    assert np.all(np.diff(fifths) > 0.0)
    half = np.argmin(np.abs(s - 0.5 * s[-1]))
    first = q[half] / s[half]
    second = (q[-1] - q[half]) / (s[-1] - s[half])
    assert second < 0.75 * first
    np.testing.assert_allclose(q[-1], res.chord_estimate[-1], rtol=0.30)


@pytest.fixture(scope="module")
def felupe_cohesive_curve():
    """felupe's plane-strain indentation curve of the same soil and wheel (level 1, 20 increments to s/d 0.1;
    about 60 s CPU): (s/d, Q/(ρgbd²))."""
    pytest.importorskip("felupe")
    from terramech.fe.soil.indentation import IndentationInput
    from terramech.fe.soil.indentation import run_indentation as felupe_indentation
    from terramech.fe.soil.indentation import thesis_soil as felupe_soil

    res = felupe_indentation(IndentationInput(felupe_soil("cohesive"), max_sinkage_ratio=0.1, increments=20,
                                              refinement=1))
    return res.sinkage_ratio, res.load_ratio


@pytest.mark.slow
@pytest.mark.parametrize("cells", [12, pytest.param(16, marks=pytest.mark.xfail(
    reason="measured 1.081 (1.063 / 1.051 at half / a quarter of the speed; 24 cells per diameter 1.078; the "
           "less-creeping cell smoothing 1.13 / 1.11 / 1.10 at 16 / 24 / 32 cells per diameter (half model), "
           "converging at first order to ~1.06): the MPM is "
           "6-8 % above the small-strain felupe curve at 16 and 24 cells per diameter, of which 4.2 % is felupe's "
           "small strain: against the finite-strain felupe curve (level 2, soil8) the same runs are 0.994 / 1.037 / "
           "1.034 at 12 / 16 / 24 cells per diameter, asserted by "
           "test_indentation_matches_the_finite_strain_felupe_curve_within_5_percent (docs/fe_roll.md, "
           "'Refined grids' and 'Against the finite-strain felupe curve')", raises=AssertionError,
    strict=False))])
def test_indentation_matches_the_felupe_curve_within_5_percent_at_small_sinkage(felupe_cohesive_curve, cells):
    """Design note validation step 3: the MPM indentation curve against felupe's for the same soil (Tresca,
    c/(ρgd) = 1.25, E/(ρgd) = 10³, ν = 0.3, geostatic K0 = ν/(1 − ν), gravity), wheel (d = 0.53 m, friction
    0.5, sinkage from first touch) and block (4d × d, fixed base, roller sides): the mean load over
    s/d = 0.01–0.05 within 5 %.  The felupe window mean moves by 0.6 % from mesh level 0 to 2, so level 1 is a
    converged reference.  A window mean, not pointwise ratios: both curves step where a particle row or a node
    enters the contact, at discretisation-dependent sinkages (pointwise MPM/felupe 0.89–1.20).  Measured:
    1.036 at 12 cells per diameter, 1.081 at 16 (xfail; no push speed or smoothing brings 16 and 24 cells per
    diameter within 5 % quasi-statically, docs/fe_roll.md "Refined grids").  felupe is small strain: with its
    geometry updated (benchmarks/fe_soil_updated_geometry.py) its window mean rises by 3.8–4.0 %.  Beyond
    s/d = 0.05 the MPM is 16–23 % above the small-strain felupe curve at every grid tried, about half of it
    felupe's small-strain error (docs/fe_roll.md); that window is not asserted."""
    d = 0.53
    res = run_indentation(IndentationCase(soil=thesis_soil(model="mohr-coulomb"), length=4 * d, depth=d,
                                          cells_per_diameter=cells, records=200))
    ratio = window_ratio(res.sinkage_ratio, res.load_ratio, *felupe_cohesive_curve, 0.01, 0.05)
    assert ratio == pytest.approx(1.0, abs=0.05)


@pytest.fixture(scope="module")
def felupe_finite_strain_curve():
    """felupe's plane-strain indentation curve with the finite-strain soil (``strain="finite"``: total Lagrange,
    rotated Kirchhoff stress, Hencky strain; level 1, 20 increments to s/d 0.1; about 80 s CPU): (s/d, Q/(ρgbd²)).
    Its window means (2.298 / 3.799 over s/d 0.01–0.05 / 0.05–0.1) are within 0.5 % of level 2's (2.287 / 3.789;
    docs/fe-soil.md "Finite strain")."""
    pytest.importorskip("felupe")
    from terramech.fe.soil.indentation import IndentationInput
    from terramech.fe.soil.indentation import run_indentation as felupe_indentation
    from terramech.fe.soil.indentation import thesis_soil as felupe_soil

    res = felupe_indentation(IndentationInput(felupe_soil("cohesive"), max_sinkage_ratio=0.1, increments=20,
                                              refinement=1, strain="finite"))
    return res.sinkage_ratio, res.load_ratio


@functools.lru_cache(maxsize=None)
def _full_block_indentation(cells: int):
    """The MPM indentation of test_indentation_matches_the_felupe_curve_within_5_percent_at_small_sinkage (full
    4d × d block, default controls and speed, to s/d 0.1): (s/d, Q/(ρgbd²))."""
    d = 0.53
    res = run_indentation(IndentationCase(soil=thesis_soil(model="mohr-coulomb"), length=4 * d, depth=d,
                                          cells_per_diameter=cells, records=200))
    return res.sinkage_ratio, res.load_ratio


@pytest.mark.slow
@pytest.mark.parametrize("cells, window", [(16, (0.01, 0.05)), (24, (0.01, 0.05)), (24, (0.05, 0.099))])
def test_indentation_matches_the_finite_strain_felupe_curve_within_5_percent(felupe_finite_strain_curve, cells,
                                                                              window):
    """Design note validation step 3 against the large-deformation reference: the MPM (a large-deformation
    method) against felupe with the finite-strain soil, same soil, wheel and block as the small-strain test
    above; window means within 5 % (the design note's criterion).  Measured against finite-strain level 2
    (level 1: about 0.5 % lower ratios): over s/d 0.01–0.05 0.994 / 1.037 / 1.034 at 12 / 16 / 24 cells per
    diameter (small strain: 1.036 / 1.081 / 1.078); over s/d 0.05–0.1 1.086 / 1.055 / 1.040 (small strain:
    1.230 / 1.195 / 1.178), so the wider window is asserted at 24 cells per diameter only (16: 5.5 % above); it
    ends at s/d 0.099 because the MPM's last record at 24 cells per diameter falls just short of 0.1 (0.099995)
    and ``window_ratio`` refuses a window past a curve's end.  Measured with the stored runs against level 1:
    1.032 / 1.029 (0.01–0.05, 16 / 24) and 1.037 (0.05–0.099, 24)."""
    ratio = window_ratio(*_full_block_indentation(cells), *felupe_finite_strain_curve, *window)
    assert ratio == pytest.approx(1.0, abs=0.05)


def test_window_ratio_of_proportional_curves_is_their_factor_and_a_window_beyond_a_curve_is_refused():
    """window_ratio compares curves sampled at different sinkages: a linear curve against its resampling ÷ 1.1
    gives 1.1 (linear interpolation is exact for it)."""
    s = np.linspace(0.001, 0.1, 50)
    q = 1.0 + 30.0 * s
    s2 = np.linspace(0.002, 0.1, 13)
    assert window_ratio(s, q, s2, (1.0 + 30.0 * s2) / 1.1, 0.01, 0.05) == pytest.approx(1.1, rel=1e-12)
    with pytest.raises(ParameterError):
        window_ratio(s, q, s2, q[:13], 0.01, 0.2)


def _held_indentation(flip: float):
    """12 cells per diameter on a small block (2d × 0.6d): push to s/d = 0.02 at 0.05 m/s, hold 0.2 s."""
    d = 0.53
    res = run_indentation(IndentationCase(soil=thesis_soil(model="mohr-coulomb"), cells_per_diameter=12,
                                          length=2 * d, depth=0.6 * d, max_sinkage_ratio=0.02, hold_time=0.2,
                                          records=20, controls=Controls(damping=0.05, flip=flip)))
    push = res.time <= 0.02 * d / 0.05 + 1e-9
    work = float(np.trapezoid(res.load[push], res.sinkage_ratio[push] * d))
    return res.load[push][-1], res.load[~push], float(np.max(res.kinetic_energy)) / work


def test_indentation_is_quasi_static_a_held_wheel_keeps_its_load():
    """With the indentation's default controls (FLIP 0.95) the soil's kinetic energy stays below 1 % of the work
    done (measured 0.2 %) and a wheel held at s/d = 0.02 keeps its load: within 10 % of the end of the push
    (which includes the rate-dependent PIC part, measured −5 %) and, after the first quarter of the hold, steady
    within 3 % (measured 1 %): no creep, so the load at a given sinkage is a static one, as felupe's is."""
    end, held, ke = _held_indentation(0.95)
    assert ke < 0.01
    assert held[-1] > 0.9 * end
    late = held[len(held) // 4:]
    assert np.ptp(late) < 0.03 * np.mean(late)


def test_pure_flip_indentation_is_not_quasi_static():
    """Why the indentation does not use the punch's pure FLIP: under the wheel contact its particle velocity noise
    grows (kinetic energy measured 17 % of the work, against ½mV² ~ 0.1 %) and the held wheel loses more than
    half its load within 0.2 s (measured: to 1 %); this made the MPM curve 12 % low at every grid."""
    end, held, ke = _held_indentation(1.0)
    assert ke > 0.05
    assert held[-1] < 0.5 * end


SMALL_ROLL = dict(cells_per_diameter=8, length=1.8, run_time=480.0, frames=2, records=200)


def test_small_towed_wheel_rolls_sinks_resists_and_bulldozes():
    """A small towed run (8 cells per diameter, 480 T* including the 180 T* load ramp): the free wheel turns
    forward, sinks, needs a positive towing force (rolling resistance), leaves a heap ahead of the contact (thesis Fig 3.14), and the
    soil's kinetic energy stays a small fraction of the work done (quasi-static)."""
    case = RollingCase(**SMALL_ROLL)
    res = run_rolling(case)
    rolling = res.time > case.load_ramp * case.time_unit
    assert res.x[-1] - case.start == pytest.approx(case.velocity * case.run_time * case.time_unit, rel=0.01)
    assert np.all(res.angular_velocity[rolling][5:] < 0.0)  # rolls forward (clockwise)
    assert res.steady.sinkage > 0.0
    assert res.steady.horizontal_force > 0.0
    assert res.heap_front > 0.0
    assert res.inertia_ratio < 0.05
    assert len(res.frames) == 2


def test_rolling_case_rejects_a_path_longer_than_the_soil():
    with pytest.raises(ParameterError):
        RollingCase(length=1.0, run_time=1180.0)


# ---------------------------------------------------------------------------------------------------------------
# slow: thesis §3.4 set-up (3.0 m × 0.5 m soil, start 0.74 m, V = 0.137 m/s, ramp 180 T*, run 1180 T*)
# ---------------------------------------------------------------------------------------------------------------
_RUNS: dict = {}


def _thesis_run(name: str, **kw):
    if name not in _RUNS:
        _RUNS[name] = run_rolling(RollingCase(frames=0, **kw))
    return _RUNS[name]


def _frictional(psi_deg: float):
    return thesis_soil(0.25, math.radians(45.0), math.radians(psi_deg))


@pytest.mark.slow
def test_less_load_gives_less_sinkage():
    """Thesis Fig 3.10/3.11 (cohesive, b/d = 0.3, plane strain here): 20 % less load (Q/(ρgbd²) 1.9 → 1.52) gives
    less peak sinkage and less mean sinkage after the load ramp."""
    high = _thesis_run("q1.9", cells_per_diameter=12)
    low = _thesis_run("q1.52", cells_per_diameter=12, load_ratio=1.52)
    assert low.peak_sinkage < high.peak_sinkage
    assert low.mean_sinkage < high.mean_sinkage


@pytest.mark.slow
def test_larger_dilation_gives_less_sinkage():
    """Thesis Fig 3.15 (φ = 45°, c/(ρgd) = 0.25, Q/(ρgbd²) = 1.9), with the default rolling controls: ψ = 0 → 10°
    lowers the steady and the peak sinkage — and the dilatant run stays a quasi-static rolling run (positive
    steady sinkage, inertia ratio below 1 %).  Measured with the block-elastic-apex default (roll9, 12 cells/d):
    steady s/d 0.0112 → 0.0018 (−84 %; both steady, window changes 1.2 % / 0.5 %), peak 0.0174 → 0.0120, F/Q
    0.120 → 0.093, ψ = 10° inertia ratio 2.3e-4, no heave (thesis: about −60 % for +10°); 86 s CPU.  With
    block-elastic it was 0.0100 → 0.0018, peak 0.0176 → 0.0121.  The total-strain block smoothing failed this
    test (the ψ = 10° soil heaved to −0.095 d, inertia ratio 0.06)."""
    psi0 = _thesis_run("psi0", cells_per_diameter=12, soil=_frictional(0.0))
    psi10 = _thesis_run("psi10", cells_per_diameter=12, soil=_frictional(10.0))
    assert psi10.inertia_ratio < 0.01
    assert 0.0 < psi10.steady.sinkage < psi0.steady.sinkage
    assert psi10.peak_sinkage < psi0.peak_sinkage


@pytest.mark.slow
def test_rolling_heaps_soil_in_front_and_stays_quasi_static():
    """Thesis Fig 3.14: the soil heaps ahead of the wheel (positive surface rise within a diameter ahead of the
    centre); the soil's kinetic energy stays below 1 % of the work done (mass scaling is harmless)."""
    res = _thesis_run("q1.9", cells_per_diameter=12)
    assert res.heap_front > 0.0
    assert res.inertia_ratio < 0.01


@pytest.mark.slow
def test_driven_wheel_keeps_its_slip_and_needs_less_towing_force():
    """A driven wheel at prescribed slip 0.2 shows that slip in the history, needs a driving torque, and needs
    less horizontal (towing) force than the towed wheel on the same soil and load."""
    towed = _thesis_run("q1.9", cells_per_diameter=12)
    driven = _thesis_run("driven", cells_per_diameter=12, mode="driven", slip=0.2)
    assert driven.steady.slip == pytest.approx(0.2, abs=1e-9)
    assert driven.mean_force < towed.mean_force
    assert np.mean(driven.torque[driven.time > 0.5 * driven.time[-1]]) < 0.0  # drives forward (clockwise)


@pytest.mark.slow
def test_rolling_mesh_levels_agree():
    """Two mesh levels (8 and 12 cells per diameter): peak sinkage and mean horizontal force agree within 30 %
    (the measured differences are reported in the design-note numbers; 30 % is the bar for 'converging' at
    these coarse levels, not a convergence proof)."""
    coarse = _thesis_run("q1.9_cpd8", cells_per_diameter=8)
    fine = _thesis_run("q1.9", cells_per_diameter=12)
    assert coarse.peak_sinkage == pytest.approx(fine.peak_sinkage, rel=0.3)
    assert coarse.mean_force == pytest.approx(fine.mean_force, rel=0.3)


def test_cli_roll_column_prints_json_with_k0(tmp_path):
    """``terramech fe roll column --json`` runs and its interior lateral stress is K0 = ν/(1−ν) times the vertical
    one (3.5 %; measured over whole 2 × 2-cell smoothing blocks — single particle rows vary about the block mean,
    see the column test above)."""
    import json

    from click.testing import CliRunner

    from terramech.cli import main

    res = CliRunner().invoke(main, ["fe", "roll", "column", "--cell", "10cm", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout.strip().splitlines()[-1])
    k0 = np.array(data["K0 [-]"])
    syy = np.array(data["sigma_yy [Pa]"])
    rows = slice(4, -4)  # rows 4…15 of 20: the three interior blocks of four particle rows
    assert np.sum(k0[rows] * syy[rows]) / np.sum(syy[rows]) == pytest.approx(0.3 / 0.7, rel=0.035)


def test_cli_roll_indent_uses_the_quasi_static_indentation_controls():
    """``terramech fe roll indent`` runs with the IndentationCase default transfer (FLIP 0.95, not the pure
    FLIP that loses the load under a held wheel) and the given mass scaling, and the soil pushes back: the load
    rises with the sinkage (first half of the records against the second, s/d 0 … 0.01 on a coarse grid)."""
    import json

    from click.testing import CliRunner

    from terramech.cli import main

    res = CliRunner().invoke(main, ["fe", "roll", "indent", "--cells-per-diameter", "6", "--sinkage", "0.01",
                                    "--mass-scaling", "3", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout.strip().splitlines()[-1])
    ctrl = data["meta"]["controls"]
    default = IndentationCase().controls
    assert ctrl["flip"] == default.flip < 1.0
    assert ctrl["transfer"] == default.transfer and ctrl["damping"] == default.damping
    assert ctrl["mass_scaling"] == 3.0
    q = np.array(data["Q [N/m]"])
    half = q.size // 2
    assert np.mean(q[half:]) > np.mean(q[:half]) > 0.0


def test_cli_roll_run_rejects_a_too_long_path():
    """A run that would leave the soil block is refused with a usage error (exit code 2), not a traceback."""
    from click.testing import CliRunner

    from terramech.cli import main

    res = CliRunner().invoke(main, ["fe", "roll", "run", "--length", "1m"])
    assert res.exit_code == 2
    assert "path inside the soil" in res.output


@pytest.mark.slow
def test_frictional_towed_run_reaches_a_steady_state_below_its_peak_at_two_mesh_levels():
    """φ = 45°, c/(ρgd) = 0.25, ψ = 0 (thesis Fig 3.13 soil): the steady-state criterion (window means of the
    sinkage within 5 %) holds within 1180 T* at 12 and at 16 cells per diameter, and the steady sinkage is below
    the transient peak (thesis Fig 3.10).  Measured with the block-elastic-apex default (roll9): s/d 0.0112 /
    0.0095 after peaks 0.0174 / 0.0148, window changes 1.2 % / 0.9 %, F/Q 0.120 / 0.107; 126 s CPU for both.
    With block-elastic the 16-cell run was not steady within 1180 T* (window change 12.3 %)."""
    fine = _thesis_run("psi0", cells_per_diameter=12, soil=_frictional(0.0))
    finer = _thesis_run("psi0_cpd16", cells_per_diameter=16, soil=_frictional(0.0))
    assert fine.steady.reached and finer.steady.reached
    assert fine.steady.sinkage < fine.peak_sinkage and finer.steady.sinkage < finer.peak_sinkage


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="with the block-elastic-apex default the frictional steady sinkage is not "
                   "mesh-converged at 12/16 cells/d: 0.0112 / 0.0095 (-15.0 %, bar 15 %); on the 2500-T* block it "
                   "keeps falling, 0.0118 / 0.0091 / 0.0074 at 12 / 16 / 24 (docs/fe_roll.md, roll8/roll9)")
def test_frictional_towed_run_reaches_a_mesh_converged_steady_state():
    """The 16-cell steady sinkage of the frictional soil (φ = 45°, c/(ρgd) = 0.25, ψ = 0) agrees with the 12-cell
    one within 15 %.  Met with block-elastic (0.0100 / 0.0102, with the apex ratchet at work: docs/fe_roll.md,
    "Block-elastic at the apex") and with the total-strain block (0.0105 / 0.0094, −10.5 %); not with the apex
    fix, the default since roll9 (0.0112 / 0.0095, −15.0 %).  8 cells (a 2 × 2-cell smoothing block is a
    quarter of the wheel) is not in the asymptotic range."""
    fine = _thesis_run("psi0", cells_per_diameter=12, soil=_frictional(0.0))
    finer = _thesis_run("psi0_cpd16", cells_per_diameter=16, soil=_frictional(0.0))
    assert finer.steady.sinkage == pytest.approx(fine.steady.sinkage, rel=0.15)


@pytest.mark.slow
def test_less_load_gives_less_steady_sinkage_on_frictional_soil():
    """Thesis Fig 3.11 trend with a steady state reached in both runs (frictional soil, where the criterion
    holds): Q/(ρgbd²) 1.9 → 1.52 lowers the steady sinkage.  Measured with the block-elastic-apex default (roll9,
    12 cells/d): s/d 0.0112 → 0.0093 (−17 % for −20 % load; window changes 1.2 % / 0.7 %), F/Q 0.120 → 0.109;
    84 s CPU.  −18 % with the total-strain block; passed with block-elastic."""
    high = _thesis_run("psi0", cells_per_diameter=12, soil=_frictional(0.0))
    low = _thesis_run("psi0_q1.52", cells_per_diameter=12, soil=_frictional(0.0), load_ratio=1.52)
    assert high.steady.reached and low.steady.reached
    assert low.steady.sinkage < high.steady.sinkage


@pytest.mark.slow
def test_light_towed_wheel_on_cohesive_soil_reaches_a_steady_state():
    """Cohesive thesis soil, Q/(ρgbd²) = 1.0 (thesis Fig 3.10's lighter loads): the steady-state criterion holds
    within 1180 T* (measured: window change 0.7 %, s/d 0.0072 after a peak of 0.0133), and the steady sinkage is
    below the transient peak (thesis Fig 3.10)."""
    res = _thesis_run("q1.0", cells_per_diameter=12, load_ratio=1.0)
    assert res.steady.reached
    assert 0.0 < res.steady.sinkage < res.peak_sinkage


@pytest.mark.slow
def test_thesis_load_on_cohesive_soil_reaches_a_steady_state_on_a_longer_block():
    """Q/(ρgbd²) = 1.9 (thesis §3.4): in plane strain the sinkage peaks, undershoots and recovers, so 1180 T* is
    too short; on a 4.5 m block over 2500 T* the criterion holds (measured: s/d 0.0110, window change 1.3 %,
    reached from about 1600 T*), below the transient peak (thesis Fig 3.10) and with a heap ahead."""
    res = _thesis_run("q1.9_long", cells_per_diameter=12, length=4.5, run_time=2500.0)
    assert res.steady.reached
    assert 0.0 < res.steady.sinkage < 0.5 * res.peak_sinkage
    assert res.heap_front > 0.0
