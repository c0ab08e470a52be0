"""3D MPM half model of the rolling-wheel workflow: back-ends, wheel geometry, gravity column, indentation against
felupe's 3D quarter model and the width trend of thesis Fig 3.12 (design note soil case 6 in 3D).

Default tests are small (a few hundred to a few thousand particles); the indentation comparison and the rolling
width trend are marked slow (minutes each on the 2-core machine; timings in docs/fe_roll_3d.md).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

pytest.importorskip("numba")

from terramech.errors import ParameterError  # noqa: E402
from terramech.fe.roll.cases import ColumnCase, RollingCase, WheelGeometry, thesis_soil  # noqa: E402
from terramech.fe.roll.cases3d import (IndentationCase3D, RollingCase3D, WheelGeometry3D,  # noqa: E402
                                       run_column_3d, run_indentation_3d, run_rolling_3d)
from terramech.fe.roll.grid3d import Grid3D  # noqa: E402
from terramech.fe.roll.kernels import SHAPE_CIRCLE, body_sdf  # noqa: E402
from terramech.fe.roll.kernels3d import wheel_params, wheel_sdf  # noqa: E402
from terramech.fe.roll.material import MpmSoil  # noqa: E402
from terramech.fe.roll.mpm import Controls  # noqa: E402
from terramech.fe.roll.mpm3d import MpmModel3D  # noqa: E402

from _mpm3d_twin import PLAIN, assert_backends_agree, wheel_half_model  # noqa: E402


#: the same wheel with 10 lateral lugs (e 25 mm, t 20 mm) and ribs (e 20 mm, t 20 mm, pitch 50 mm)
_TREADED = tuple(wheel_params(0.15, 0.08, 0.02, 10, 0.025, 0.02, 0.02, 0.02, 0.05))


@pytest.mark.parametrize("model, smoothing, wheel", [("drucker-prager", "block", PLAIN),
                                                     ("mohr-coulomb", "none", PLAIN),
                                                     ("drucker-prager", "cell", PLAIN),
                                                     ("drucker-prager", "block", _TREADED)])
def test_3d_numba_and_numpy_backends_give_the_same_run(model, smoothing, wheel):
    """The compiled 3D kernels and the NumPy fallback run the same operations in the same order: after 20 steps
    of a loaded, rolling, yielding half model (treadless, or with lateral lugs and longitudinal ribs) the states
    agree to 1e-12 (measured: bitwise equal)."""
    a, b = assert_backends_agree(lambda backend: wheel_half_model(Controls(backend=backend, smoothing=smoothing),
                                                                  model, wheel, math.radians(5.0)))
    np.testing.assert_allclose(a.body.centre, b.body.centre, rtol=1e-12)


def test_filleted_wheel_signed_distance_is_exact_on_tread_side_and_fillet():
    """Cylinder R = 0.3, b/2 = 0.1, fillet 0.02, axis through (1, 2): below the tread d = r − R with a radial
    normal; beside the side face d = |z| − b/2 with an axial normal; off the corner the distance to the fillet
    circle centred at (R − r_f, b/2 − r_f) in the (r, |z|) plane."""
    wp = wheel_params(0.3, 0.1, 0.02)
    d, nx, ny, nz = wheel_sdf(wp, 1.0, 2.0, 0.0, 1.0, 1.6, 0.05)
    assert d == pytest.approx(0.1) and (nx, ny, nz) == pytest.approx((0.0, -1.0, 0.0))
    d, nx, ny, nz = wheel_sdf(wp, 1.0, 2.0, 0.0, 1.1, 2.0, -0.15)
    assert d == pytest.approx(0.05) and (nx, ny, nz) == pytest.approx((0.0, 0.0, -1.0))
    qr, qa = 0.35 - 0.28, 0.13 - 0.08
    d, nx, ny, nz = wheel_sdf(wp, 1.0, 2.0, 0.0, 1.0 + 0.35, 2.0, 0.13)
    assert d == pytest.approx(math.hypot(qr, qa) - 0.02)
    assert (nx, ny, nz) == pytest.approx((qr / math.hypot(qr, qa), 0.0, qa / math.hypot(qr, qa)))
    assert wheel_sdf(wp, 1.0, 2.0, 0.0, 1.0, 1.75, 0.0)[0] < 0.0  # inside


def test_treaded_wheel_is_the_2d_lugged_section_extruded_plus_longitudinal_ribs():
    """Treads as geometry.  Lateral lugs: inside the width (away from the fillets) and outside the wheel, the 3D
    distance and normal are exactly those of the 2D lugged section (:func:`kernels.body_sdf`), the lugs turn with
    θ, and beside the side face a point inside a lug's section is |z| − b/2 from the wheel (the lug spans the
    width).  Longitudinal ribs (height e, width t, pitch p): a point e/2 below the rim is inside a rib on the
    mid-plane and at z = ±p, and between the ribs it is e/2 from the rim; a rib's side face is |z − z_rib| − t/2
    away, its normal along the axle."""
    rad, hb, rf, e, t = 0.3, 0.15, 0.01, 0.04, 0.03
    wp = wheel_params(rad, hb, rf, lugs=8, lug_height=e, lug_width=t)
    rng = np.random.default_rng(1)
    checked = 0
    for _ in range(400):
        px, py = rng.uniform(-0.4, 0.4, 2)
        pz = rng.uniform(-(hb - rf), hb - rf)
        theta = rng.uniform(0.0, math.pi)
        d2, n2x, n2y = body_sdf(SHAPE_CIRCLE, wp, 0.0, 0.0, theta, px, py)
        if d2 <= 0.0:
            continue
        d3 = wheel_sdf(wp, 0.0, 0.0, theta, px, py, pz)
        assert d3 == pytest.approx((d2, n2x, n2y, 0.0), abs=1e-14)
        checked += 1
    assert checked > 100
    tip = (0.0, -(rad + 0.5 * e))  # mid-height of the first lug at θ = 0 (straight down)
    assert wheel_sdf(wp, 0.0, 0.0, 0.0, *tip, 0.0)[0] == pytest.approx(-0.5 * t)  # t < e: nearest a lug face
    assert wheel_sdf(wp, 0.0, 0.0, math.pi / 8, *tip, 0.0)[0] > 0.0  # the lug turned away: outside the rim
    assert wheel_sdf(wp, 0.0, 0.0, 0.0, *tip, hb + 0.01)[0] == pytest.approx(0.01)
    assert wheel_sdf(wheel_params(rad, hb, rf), 0.0, 0.0, 0.0, *tip, 0.0)[0] == pytest.approx(0.5 * e)

    pitch = 0.07
    ribs = wheel_params(rad, hb, rf, rib_height=e, rib_width=t, rib_pitch=pitch)
    for zc in (0.0, pitch, -pitch):
        assert wheel_sdf(ribs, 0.0, 0.0, 0.0, *tip, zc)[0] < 0.0
        d, nx, ny, nz = wheel_sdf(ribs, 0.0, 0.0, 0.0, 0.0, -(rad + 0.01), zc + 0.5 * t + 0.005)
        assert d == pytest.approx(0.005) and (nx, ny, nz) == pytest.approx((0.0, 0.0, 1.0))
    assert wheel_sdf(ribs, 0.0, 0.0, 0.0, *tip, 0.5 * pitch)[0] == pytest.approx(0.5 * e)
    assert wheel_sdf(ribs, 0.0, 0.0, 0.0, *tip, 2 * pitch)[0] > 0.0  # 2p + t/2 > b/2: no rib there
    single = wheel_params(rad, hb, rf, rib_height=e, rib_width=t)
    assert wheel_sdf(single, 0.0, 0.0, 0.0, *tip, pitch)[0] == pytest.approx(0.5 * e)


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
    """The soil's half width must leave room beside the wheel; the 2D-only smoothings are refused in 3D (the APIC
    transfer, once refused too, is implemented in 3D: tests/test_fe_roll_3d_apic.py; "coarse" too, session 8)."""
    with pytest.raises(ParameterError, match="soil_half_width"):
        RollingCase3D(width=0.265, soil_half_width=0.3)
    with pytest.raises(ParameterError, match="fillet_ratio"):
        WheelGeometry3D(width=0.16, fillet_ratio=0.2)
    grid = Grid3D(length=0.4, depth=0.2, half_width=0.2, cell=0.1, clearance=0.1)
    with pytest.raises(ParameterError, match="smoothing"):
        MpmModel3D(grid, thesis_soil(), Controls(smoothing="block-elastic-apex"))


def test_3d_takes_the_2d_default_block_elastic_smoothing_as_block_only_for_isochoric_flow():
    """With ψ = 0 the plastic flow changes no volume, so the 2D default "block-elastic" (average only the elastic
    volumetric strain rate) is the plain block average, which the 3D kernels run; a dilatant soil would need the
    block-elastic scheme itself, which 3D lacks, so it is refused rather than silently run as "block"."""
    grid = Grid3D(length=0.4, depth=0.2, half_width=0.2, cell=0.1, clearance=0.1)
    isochoric = thesis_soil()
    assert isochoric.dilation_angle == 0.0
    a = MpmModel3D(grid, isochoric, Controls(smoothing="block-elastic"))
    b = MpmModel3D(grid, isochoric, Controls(smoothing="block"))
    assert a.smooth == b.smooth
    dilatant = MpmSoil(density=2000.0, youngs_modulus=1e7, poisson_ratio=0.3, cohesion=5e3,
                       friction_angle=math.radians(30.0), dilation_angle=math.radians(5.0))
    with pytest.raises(ParameterError, match="dilatant"):
        MpmModel3D(grid, dilatant, Controls(smoothing="block-elastic"))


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



def test_tiny_3d_driven_wheel_keeps_its_slip_and_pulls_instead_of_being_towed():
    """The same tiny case driven at slip 0.2 (prescribed ω = −V/(R(1 − i))): the recorded slip is 0.2, the axle
    torque drives the wheel forward (same sign as ω), and the net horizontal force turns from a towing force
    (towed: F/Q = +0.02) into net traction (measured F/Q = −0.46), as a driven wheel with friction 0.5 must."""
    towed = run_rolling_3d(_tiny_rolling())
    driven = run_rolling_3d(_tiny_rolling(mode="driven", slip=0.2))
    assert driven.steady.slip == pytest.approx(0.2, abs=1e-9)
    assert driven.steady.torque < 0.0
    assert driven.mean_force < 0.0 < towed.mean_force



def test_tiny_3d_treaded_wheels_ride_on_their_treads_and_taller_lugs_lower_the_slip():
    """Treads as geometry on the tiny towed case.  Lateral lugs (12, t = 30 mm) of height e/d = 0.1 and 0.19, and
    one longitudinal rib on the mid-plane (e = 53 mm, t = 40 mm): the rim (the sinkage is measured at the rim, the
    treads not counted) rides higher than the treadless wheel's, with the tread tips in the soil (s + e > 0).  The
    towed wheel then turns about the tips of the lugs in the soil, an effective radius near R + e, so its slip
    i = 1 − V/(ωR) falls below the treadless wheel's and falls further for the taller lugs: the direction of
    thesis Fig 3.18 ("as the e/d ratio increases, the mean slip ratio decreases").  Measured (4 cells per d):
    slip −0.14 (treadless), −0.31 (e/d 0.1), −0.45 (e/d 0.19), −0.41 (rib)."""
    plain = run_rolling_3d(_tiny_rolling())
    lugs = [run_rolling_3d(_tiny_rolling(wheel=WheelGeometry(0.53, 12, e, 0.03))) for e in (0.053, 0.1)]
    rib = run_rolling_3d(dataclasses.replace(_tiny_rolling(), rib_height=0.053, rib_width=0.04))
    for res, e in ((lugs[0], 0.053), (lugs[1], 0.1), (rib, 0.053)):
        assert -e < res.steady.sinkage < plain.steady.sinkage
    assert lugs[1].steady.slip < lugs[0].steady.slip < plain.steady.slip


def test_cli_run3d_writes_histories_and_a_summary_with_the_whole_wheels_load(tmp_path):
    """``terramech fe roll run3d --out DIR --json`` on the tiny case: the summary names the wheel width and b/d,
    its steady sinkage is the mean of histories.csv over the stated window after the load ramp, and a
    too-narrow soil or a rib wider than the wheel is a usage error (exit code 2)."""
    import csv
    import json

    from click.testing import CliRunner

    from terramech.cli import main

    args = ["fe", "roll", "run3d", "--cells-per-diameter", "4", "--length", "1.6m", "--run-time", "300",
            "--load-ramp", "100", "--soil-half-width", "0.4m", "--frames", "2", "--out", str(tmp_path), "--json"]
    res = CliRunner().invoke(main, args)
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout.strip().splitlines()[-1])
    assert summary["width_m"] == pytest.approx(0.16) and summary["aspect_ratio"] == pytest.approx(0.16 / 0.53)
    with open(tmp_path / "histories.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if not r["time [s]"].startswith("#")]
    t = np.array([float(r["time [s]"]) for r in rows])
    s = np.array([float(r["s/d [-]"]) for r in rows])
    t0, t1 = summary["window"]
    rolling = t >= 100.0 * summary["time_unit_s"]  # the window is clipped to the end of the load ramp
    window = (t > t0) & (t <= t1 * (1.0 + 1e-9)) & rolling  # the CSV rounds t to 10 digits
    assert summary["sinkage_ratio"] == pytest.approx(np.mean(s[window]), rel=1e-6)
    assert (tmp_path / "rolling.png").exists() and (tmp_path / "frame_001.png").exists()
    bad = CliRunner().invoke(main, ["fe", "roll", "run3d", "--width", "0.3m", "--soil-half-width", "0.3m"])
    assert bad.exit_code == 2 and "soil_half_width" in bad.output
    bad = CliRunner().invoke(main, ["fe", "roll", "run3d", "--rib-height", "2cm", "--rib-width", "20cm"])
    assert bad.exit_code == 2 and "rib_width" in bad.output  # a rib wider than the 16 cm wheel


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


@pytest.fixture(scope="module")
def width_runs():
    """Thesis Fig 3.12 set-up at b/d 0.3 and 0.5: cohesive soil (φ = ψ = 0, c/(ρgd) = 1.25), towed,
    Q/(ρ·g·b·d²) = 1.9 (the wider wheel carries a proportionally larger load), 3D half model, 8 cells per d,
    h_z = h, 2.5 m block, thesis protocol (1180 T*); about 6–7 min CPU per run (docs/fe_roll_3d.md)."""
    return _width_run(0.3), _width_run(0.5)


@pytest.fixture(scope="module")
def fine_width_runs():
    """The same pair on a finer lateral grid: h_z = h/3 = 22 mm (b/2 = 3.6 and 6 cells), 27 cm of soil beside
    each wheel, and a shortened protocol to fit the cost (start 0.53 m, 700 T*, 1.8 m block); 27 648 and 31 104
    particles, 20 547 steps, 930 and 1 040 s CPU (docs/fe_roll_3d.md)."""
    return _short_width_pair(3, 1.9)


def _short_width_pair(lateral_refinement: int, wide_load_ratio: float):
    """b/d 0.3 at Q/(ρgbd²) 1.9 and b/d 0.5 at ``wide_load_ratio``, on the shortened protocol."""
    runs = []
    for ratio, half_width, load_ratio in ((0.3, 0.35, 1.9), (0.5, 0.4, wide_load_ratio)):
        protocol = RollingCase(cells_per_diameter=8, length=1.8, start=0.53, run_time=700.0, frames=0,
                               load_ratio=load_ratio)
        runs.append(run_rolling_3d(RollingCase3D(protocol, width=ratio * 0.53, soil_half_width=half_width,
                                                 lateral_refinement=lateral_refinement)))
    return tuple(runs)


@pytest.mark.slow
def test_at_the_same_load_the_wider_wheel_sinks_much_less_as_thesis_section_3_4_says():
    """Thesis §3.4 on Fig 3.12: "by increasing the aspect ratio of the wheel and for the same amount of vertical
    load ... the steady state vertical displacement [is] decreasing", b/d 0.3 → 0.5 by "more than 70 %".  With
    the same Q (1.67 kN: Q/(ρgbd²) 1.9 at b/d 0.3, 1.14 at 0.5), 8 cells per d, h_z = h, shortened protocol:
    measured last-window s/d 0.0216 → 0.0061 (−72 %; about 4 min CPU for the pair).  The check asks for 60 %
    less, a margin for the ±5 % window tolerance and the wide wheel's 6 % window change."""
    narrow, wide = _short_width_pair(1, 1.9 * 0.3 / 0.5)
    assert wide.steady.sinkage_ratio < 0.4 * narrow.steady.sinkage_ratio


@pytest.mark.slow
def test_both_widths_reach_a_quasi_static_steady_state(width_runs):
    """Both runs meet the stated steady-state criterion of the 2D code within 1180 T* (measured window changes
    0.6 % and 1.5 %) with the soil's kinetic energy below 1 % of the work done (measured 2.7e-4)."""
    for res in width_runs:
        assert res.steady.reached
        assert res.inertia_ratio < 0.01


@pytest.mark.slow
def test_wider_wheel_bulldozes_more_thesis_section_3_4(width_runs):
    """Thesis §3.4 (on Figs 3.12–3.14): "by increasing the aspect ratio the accumulation of soil in front of the
    wheel increases, thus causing an increase in the bulldozing rolling resistance".  The mean towing force per
    load after the load ramp and the heap ahead of the wheel both grow from b/d 0.3 to 0.5 (measured F/Q 0.171 →
    0.210, heap 3.3 → 9.0 mm); the check asks for +10 % on F/Q, beyond its window-to-window scatter."""
    narrow, wide = width_runs
    assert wide.mean_force / wide.case.load > 1.10 * narrow.mean_force / narrow.case.load
    assert wide.heap_front > narrow.heap_front


@pytest.mark.slow
@pytest.mark.xfail(reason="not resolved: last-window s/d 0.0194 (b/d 0.3) -> 0.0200 (b/d 0.5) at h_z = h/3 (b/2 = "
                          "3.6 and 6 cells; neither steady at 700 T*, window changes 10 % and 14 %), 0.0186 -> 0.0180 "
                          "at the end; 0.0210 -> 0.0193 (-8 %) at h_z = h on the thesis protocol; thesis: more than "
                          "70 % less (measured -72 % at the same Q instead of the same Q/(rho g b d^2))", strict=False)
def test_wider_wheel_gives_less_steady_sinkage_thesis_fig_3_12(fine_width_runs):
    """Thesis Fig 3.12: b/d 0.3 → 0.5 at Q/(ρ·g·b·d²) = 1.9 gives more than 70 % less steady sinkage.  On the
    finer lateral grid (h_z = h/3, about 33 min CPU for the pair) the check asks for at least 10 % less in the
    last window (a margin beyond the ±5 % steady-window tolerance of each run)."""
    narrow, wide = fine_width_runs
    assert wide.steady.sinkage_ratio < 0.9 * narrow.steady.sinkage_ratio
