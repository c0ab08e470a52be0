"""3D MPM half model of the rolling-wheel workflow: back-ends, wheel geometry, gravity column, indentation against
felupe's 3D quarter model and the width trend of thesis Fig 3.12 (design note soil case 6 in 3D).

Default tests are small (a few hundred to a few thousand particles); the indentation comparison and the rolling
width trend are marked slow (minutes each on the 2-core machine; timings in docs/fe_roll_3d.md).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")

from terramech.errors import ParameterError  # noqa: E402
from terramech.fe.roll.cases import ColumnCase, RollingCase, thesis_soil  # noqa: E402
from terramech.fe.roll.cases3d import (IndentationCase3D, RollingCase3D, WheelGeometry3D,  # noqa: E402
                                       run_column_3d, run_indentation_3d, run_rolling_3d)
from terramech.fe.roll.contact import ContactLaw  # noqa: E402
from terramech.fe.roll.grid3d import Grid3D  # noqa: E402
from terramech.fe.roll.kernels import SHAPE_CIRCLE  # noqa: E402
from terramech.fe.roll.kernels3d import wheel_sdf  # noqa: E402
from terramech.fe.roll.material import MpmSoil  # noqa: E402
from terramech.fe.roll.mpm import Controls  # noqa: E402
from terramech.fe.roll.mpm3d import MpmModel3D  # noqa: E402
from terramech.fe.roll.wheel import RigidBody  # noqa: E402


def _wheel_model(backend: str, model: str, smoothing: str) -> MpmModel3D:
    grid = Grid3D(length=0.5, depth=0.2, half_width=0.15, cell=0.05, clearance=0.3)
    soil = MpmSoil(density=2000.0, youngs_modulus=1e7, poisson_ratio=0.3, cohesion=5e3,
                   friction_angle=math.radians(30.0), dilation_angle=math.radians(5.0), model=model)
    body = RigidBody(SHAPE_CIRCLE, np.array([0.15, 0.0, 0.0, 0.0]), np.array([0.25, 0.2 + 0.15 - 0.004]),
                     mass=50.0, inertia=1.0, vx=lambda t: 0.5, vy=None, omega=None, fy=lambda t: -2e4)
    return MpmModel3D(grid, soil, Controls(backend=backend, smoothing=smoothing), body=body,
                      wheel=np.array([0.15, 0.08, 0.02]), contact=ContactLaw(0.5))


@pytest.mark.parametrize("model, smoothing", [("drucker-prager", "block"), ("mohr-coulomb", "none"),
                                              ("drucker-prager", "cell")])
def test_3d_numba_and_numpy_backends_give_the_same_run(model, smoothing):
    """The compiled 3D kernels and the NumPy fallback run the same operations in the same order: after 20 steps
    of a loaded, rolling, yielding half model the states agree to 1e-12 (measured: bitwise equal)."""
    runs = []
    for backend in ("numba", "numpy"):
        m = _wheel_model(backend, model, smoothing)
        touching = 0.0
        for _ in range(20):
            m.step()
            touching = max(touching, m.contact_resultant[3])
        runs.append(m)
    a, b = runs
    assert np.max(a.plastic) > 0.0 and touching > 0  # covers plastic returns and contact
    for name in ("x", "v", "sig", "vol", "plastic", "ut"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=1e-12,
                                   atol=1e-12 * np.max(np.abs(getattr(a, name))), err_msg=name)
    np.testing.assert_allclose(a.body.centre, b.body.centre, rtol=1e-12)


def test_filleted_wheel_signed_distance_is_exact_on_tread_side_and_fillet():
    """Cylinder R = 0.3, b/2 = 0.1, fillet 0.02, axis through (1, 2): below the tread d = r − R with a radial
    normal; beside the side face d = |z| − b/2 with an axial normal; off the corner the distance to the fillet
    circle centred at (R − r_f, b/2 − r_f) in the (r, |z|) plane."""
    wp = np.array([0.3, 0.1, 0.02])
    d, nx, ny, nz = wheel_sdf(wp, 1.0, 2.0, 1.0, 1.6, 0.05)
    assert d == pytest.approx(0.1) and (nx, ny, nz) == pytest.approx((0.0, -1.0, 0.0))
    d, nx, ny, nz = wheel_sdf(wp, 1.0, 2.0, 1.1, 2.0, -0.15)
    assert d == pytest.approx(0.05) and (nx, ny, nz) == pytest.approx((0.0, 0.0, -1.0))
    qr, qa = 0.35 - 0.28, 0.13 - 0.08
    d, nx, ny, nz = wheel_sdf(wp, 1.0, 2.0, 1.0 + 0.35, 2.0, 0.13)
    assert d == pytest.approx(math.hypot(qr, qa) - 0.02)
    assert (nx, ny, nz) == pytest.approx((qr / math.hypot(qr, qa), 0.0, qa / math.hypot(qr, qa)))
    assert wheel_sdf(wp, 1.0, 2.0, 1.0, 1.75, 0.0)[0] < 0.0  # inside


def test_3d_gravity_column_reaches_the_k0_stress_state_in_both_lateral_directions():
    """Elastic column (0.4 × 1 × 0.4 m, h = 0.1 m, rollers on all sides) loaded by gravity from zero: σyy = −ρgz per
    cell and σxx/σyy = σzz/σyy = ν/(1 − ν) per 2 × 2 × 2-cell smoothing block, away from the surface and the base
    (as the 2D test: the block smoothing holds one dilatation per block).  Tolerances 1.5 % on σyy (measured
    within 1.3 %) and 3.5 % on K0 (measured 2.1 % low, the 2D value); without smoothing K0 is within 1.5 % per row
    (measured 0.8 % in the interior, 1.0 % in the rows next to the surface and the base)."""
    case = ColumnCase(cell=0.1, width=0.4, periods=20.0)
    res = run_column_3d(case)

    def cells(a):
        return a.reshape(-1, 2).mean(axis=1)[2:-2]

    def blocks(a):
        return a.reshape(-1, 4).mean(axis=1)[1:-1]

    np.testing.assert_allclose(cells(res.sigma_yy), cells(res.sigma_yy_exact), rtol=0.015)
    for lateral in (res.sigma_xx, res.sigma_zz):
        np.testing.assert_allclose(blocks(lateral) / blocks(res.sigma_yy), res.k0_exact, rtol=0.035)
    plain = run_column_3d(ColumnCase(cell=0.1, width=0.4, periods=20.0, controls=Controls(damping=0.2,
                                                                                            smoothing="none")))
    np.testing.assert_allclose((plain.sigma_xx / plain.sigma_yy)[1:-1], plain.k0_exact, rtol=0.015)
    assert res.kinetic_energy < 1e-6 * 2000.0 * 9.81 * 0.4 * 1.0 * 0.4 * 1.0


def test_3d_rolling_case_rejects_a_soil_too_narrow_for_the_wheel_and_unknown_smoothing():
    """The soil's half width must leave room beside the wheel; the 2D-only smoothings are refused in 3D."""
    with pytest.raises(ParameterError, match="soil_half_width"):
        RollingCase3D(width=0.265, soil_half_width=0.3)
    with pytest.raises(ParameterError, match="fillet_ratio"):
        WheelGeometry3D(width=0.16, fillet_ratio=0.2)
    grid = Grid3D(length=0.4, depth=0.2, half_width=0.2, cell=0.1, clearance=0.1)
    with pytest.raises(ParameterError, match="smoothing"):
        MpmModel3D(grid, thesis_soil(), Controls(smoothing="nodal"))


def _tiny_rolling(**kw) -> RollingCase3D:
    protocol = RollingCase(cells_per_diameter=4, length=1.6, run_time=300.0, load_ramp=100.0, records=100,
                           frames=0, **kw)
    return RollingCase3D(protocol, width=0.16, soil_half_width=0.4, lateral_refinement=1)


def test_tiny_3d_towed_wheel_carries_its_load_rolls_forward_and_resists():
    """A coarse 3D half model (4 cells per d, 1 152 particles, 300 T*): after the load ramp the soil carries
    the whole wheel's load (mean vertical reaction = Q within 10 %: the half model's reaction doubled, with the
    wheel's inertia and damping still acting), the towed wheel turns forward (ω < 0), sinks, needs a positive
    towing force, and the soil's kinetic energy stays below 1 % of the work done (quasi-static)."""
    res = run_rolling_3d(_tiny_rolling())
    after = res.time >= res.case.protocol.load_ramp * res.time_unit
    assert np.mean(res.vertical_force[after]) == pytest.approx(res.case.load, rel=0.10)
    assert np.all(res.angular_velocity[after] < 0.0)
    assert res.steady.sinkage > 0.0 and res.mean_force > 0.0
    assert res.inertia_ratio < 0.01


# ----------------------------------------------------------------------------------------------------------------
# slow: validation against felupe and the width trend (docs/fe_roll_3d.md has the measured numbers)
# ----------------------------------------------------------------------------------------------------------------
@pytest.mark.slow
def test_3d_indentation_follows_the_felupe_quarter_model():
    """Same soil (thesis cohesive, Drucker-Prager with the thesis match, ρ = 1700 kg/m³), same wheel (d = 0.53 m,
    b/d = 0.3, friction 0.5), same quarter model (2d × d × d): the MPM at 8 cells per d (h = 66 mm, 8 192
    particles) against felupe level 0 (528 hex20).  Both curves are staircases on these coarse grids (each
    advances the contact one node / particle row at a time), so the check is on the curve as a whole: the mean
    MPM/felupe ratio over s/d 0.02–0.1 within 10 % of 1 and every point within 35 % (measured: see
    docs/fe_roll_3d.md)."""
    pytest.importorskip("felupe")
    from terramech.fe.soil.indentation import IndentationInput, thesis_soil as fe_thesis_soil
    from terramech.fe.soil.indentation import run_indentation_3d as felupe_indentation_3d

    fe = felupe_indentation_3d(IndentationInput(fe_thesis_soil("cohesive", law="drucker-prager"),
                                                max_sinkage_ratio=0.1, increments=20, refinement=0,
                                                contact_multiplier=3.0))
    mpm = run_indentation_3d(IndentationCase3D(cells_per_diameter=8, lateral_refinement=1))
    s = fe.sinkage_ratio
    sel = s >= 0.02 - 1e-9
    ratio = np.interp(s[sel], mpm.sinkage_ratio, mpm.load_ratio) / fe.load_ratio[sel]
    assert np.mean(ratio) == pytest.approx(1.0, abs=0.10)
    assert np.all(np.abs(ratio - 1.0) < 0.35)


def _width_run(aspect_ratio: float):
    protocol = RollingCase(cells_per_diameter=8, length=2.5, frames=0)
    return run_rolling_3d(RollingCase3D(protocol, width=aspect_ratio * 0.53, lateral_refinement=1))


@pytest.mark.slow
def test_wider_wheel_gives_less_steady_sinkage_thesis_fig_3_12():
    """Thesis Fig 3.12: cohesive soil (φ = ψ = 0, c/(ρgd) = 1.25), towed, Q/(ρ·g·b·d²) = 1.9 (the wider wheel carries
    a proportionally larger load): b/d 0.3 → 0.5 gives less steady sinkage (thesis: more than 70 % less).  3D
    half model, 8 cells per d, 2.5 m block, thesis protocol (1180 T*); both runs must reach the steady state by
    the 2D criterion, and the wider wheel must sink at least 10 % less (beyond the ±5 % window tolerance of
    each run).  About 6 min CPU per run (docs/fe_roll_3d.md)."""
    narrow, wide = _width_run(0.3), _width_run(0.5)
    assert narrow.steady.reached and wide.steady.reached
    assert wide.steady.sinkage_ratio < 0.9 * narrow.steady.sinkage_ratio
    for res in (narrow, wide):
        assert res.inertia_ratio < 0.01
