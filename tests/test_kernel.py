"""The fast wheel kernel (issue 5): quadrature, agreement with the thesis scheme, back-ends, batches, errors.

Tolerances: the kernel's target is 1e-4 relative on drawbar pull, torque and sinkage.  The thesis scheme itself
(midpoint sums over N segments) has a first-order error ~0.2/N relative (boundary layer of the pressure law at
the ends of the contact: 1.5e-4 at N = 1000 on the thesis clays), so kernel and solver are compared at a larger
N of the same scheme (the kernel integrates the integrand of that N), where the solver's own error is < 3e-5;
where a quantity is small (torque near zero slip) that error can still reach 2e-4 of it, so the comparison
allows, besides 1e-4, the solver's own error estimated as |solver(N) − solver(N/2)|.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as hs
from scipy.integrate import quad_vec

from terramech.errors import ConvergenceError, ParameterError, SoilFailureError
from terramech.soil import ReeceSoil
from terramech.soil.database import get_soil
from terramech.wheel import PneumaticTyre, RigidWheel, TreadedWheel, solve
from terramech.wheel import kernel as K
from terramech.wheel import stress as st
from terramech.wheel.result import SolveOptions
from terramech.wheel.solver import contact_angles

WHEEL = RigidWheel(0.4364, 0.215)  # thesis wheel, d = 0.8728 m
REECE = ReeceSoil(n=0.8, kc_prime=20.0, kphi_prime=700.0, cohesion=1e3, friction_angle=math.radians(30),
                  shear_modulus=0.02, density=1600.0, name="test sand (Reece)")


def rel(a, b, scale=None):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.max(np.abs(a - b) / (np.abs(b) if scale is None else scale))


# ------------------------------------------------------------------------------------------------- quadrature
@pytest.mark.parametrize("accuracy", [1e-5, 1e-7])
def test_graded_rule_is_exact_for_polynomials_and_resolves_an_end_point_singularity(accuracy):
    rule = K.graded_rule(accuracy)
    assert np.all(np.diff(rule.x) > 0) and 0 < rule.x[0] and rule.x[-1] < 1
    # geometric grading (accuracy < SINH_MIN_ACCURACY): every panel has >= 2 Gauss nodes, exact for cubics; the
    # sinh end panels (Gauss in u = asinh(s/d)) integrate cubics to 1 % of the accuracy target (3e-8 at 1e-5)
    exact = accuracy < K.SINH_MIN_ACCURACY
    for k in range(4):
        assert abs(rule.w @ rule.x ** k - 1 / (k + 1)) < (1e-13 if exact else 1e-2 * accuracy)
    # (1 − x)^0.1: Bekker's z^n at the end of the contact (n = 0.11 for heavy clay); exact 1/1.1
    assert abs(rule.w @ (1 - rule.x) ** 0.1 - 1 / 1.1) < 1e-5
    # s/(s + d), s = 1 − x, pole 1e-6 of the interval beyond its end: the shape of the LSA law at small local
    # sinkage (elastic p ∝ z below z ~ d, plastic above); exact 1 − d·ln(1 + 1/d)
    for d in (1e-3, 1e-6, 1e-9):
        s = 1 - rule.x
        assert abs(rule.w @ (s / (s + d)) - (1 - d * math.log1p(1 / d))) < 1e-5


def test_graded_rule_refuses_an_accuracy_out_of_range():
    with pytest.raises(ParameterError, match="accuracy"):
        K.graded_rule(0.5)


@pytest.mark.parametrize("law, soil_name, plate, cap", [("lsa", "Loam", "segment", None),
                                                         ("lsa", "Wet Clay 1", "patch", 0.5),
                                                         ("bekker", "Dry sand (LLL)", "width", 0.5)])
def test_converged_reference_matches_adaptive_quadrature_of_the_stress_functions(law, soil_name, plate, cap):
    """The kernel at accuracy 1e-13 (the benchmark's reference) against scipy's adaptive quad on stress.py."""
    soil = get_soil(soil_name)
    pl = st.PressureLaw(law, soil)
    opt = SolveOptions(law, plate, 1000)
    radius, width, z, i, alpha = 0.4364, 0.215, 0.04, -0.2, 0.1
    ref = K.surface_forces_numpy(radius, width, np.array([z]), np.array([i]), np.array([alpha]), pl, opt, cap,
                                 K.graded_rule(1e-13))
    t0, tm, tr = (float(a) for a in contact_angles(z, i, radius))
    c, phi = soil.cohesion, soil.friction_angle

    names = ("vertical_force", "torque", "thrust", "compaction_resistance", "lateral_force_soil")

    def integrand(theta: float) -> np.ndarray:
        th = np.array([theta])
        b_side, l_side = K.plate_at(plate, th, (t0 - tr) / 1000, t0, tr, radius, width)
        sigma = st.normal_stress(th, t0, tm, tr, radius, b_side, l_side, pl)
        jx = st.longitudinal_shear_displacement(th, t0, i, radius)
        jy = st.lateral_shear_displacement(th, t0, i, alpha, radius)
        tx, ty = st.shear_stress(sigma, jx, jy, c, phi, soil.shear_modulus, soil.shear_modulus, cap)
        f = st.force_integrands(th, sigma, tx, ty)
        return np.array([f[name][0] for name in names])

    # breakpoints: θM, geometric towards both ends, and a grid (kinks of the cap and of the shear reversal)
    pts = sorted({tm, *np.linspace(tr, t0, 21)[1:-1], *(tr + (tm - tr) * 10.0 ** -np.arange(1, 10)),
                  *(t0 - (t0 - tm) * 10.0 ** -np.arange(1, 10))})
    q, _ = quad_vec(integrand, tr, t0, epsabs=0, epsrel=1e-11, points=pts, limit=2000)
    for name, value in zip(names, q):
        value *= radius * width * (radius if name == "torque" else 1.0)
        assert abs(ref[name][0] - value) <= 1e-9 * abs(value), name


def test_kernel_integrates_the_integrand_the_n_segment_scheme_samples():
    """solver(N) − kernel(segments=N) is the midpoint rule's error of the SAME integrand: it falls like 1/N."""
    soil = get_soil("Wet Clay 1")
    diffs = []
    for n in (500, 2000):
        r = solve(WHEEL, soil, 3000.0, 0.2, segments=n)
        k = K.solve(WHEEL, soil, 3000.0, 0.2, segments=n, accuracy=1e-10)
        diffs.append(abs(float(k.static_sinkage) / float(r.static_sinkage) - 1))
    assert diffs[1] < diffs[0] / 3  # first order: ratio 4 expected
    assert diffs[1] < 1e-4


# ---------------------------------------------------------------------------------- agreement with the solver
def _soil(kind: str):
    return {"lsa-sand": get_soil("Sand 2"), "lsa-loam": get_soil("Sandy Loam"), "lsa-clay": get_soil("Wet Clay 2"),
            "bekker": get_soil("Sandy loam 15% (LLL)"), "reece": REECE}[kind]


@pytest.mark.filterwarnings("ignore::terramech.wheel.VoidsNotFilledWarning")
@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(soil_kind=hs.sampled_from(["lsa-sand", "lsa-loam", "lsa-clay", "bekker", "reece"]),
       plate=hs.sampled_from([None, "segment", "patch"]),
       wheel_kind=hs.sampled_from(["rigid", "treaded", "tyre"]),
       balance=hs.sampled_from(["thesis", "thesis", "enforce"]),
       load=hs.floats(1000.0, 4000.0),
       slip=hs.floats(-0.5, 0.9),
       slip_angle=hs.sampled_from([0.0, 0.0, 0.1, -0.3]),
       width=hs.floats(0.15, 0.35),
       rubber=hs.booleans(),
       voids=hs.sampled_from(["envelope", "inner"]))
def test_kernel_agrees_with_the_thesis_scheme_over_random_valid_inputs(soil_kind, plate, wheel_kind, balance,
                                                                        load, slip, slip_angle, width, rubber,
                                                                        voids):
    soil = _soil(soil_kind)
    law = soil_kind.split("-")[0]
    wheel = {"rigid": RigidWheel(0.4364, width), "treaded": TreadedWheel(0.4364, width, 0.02, 0.3),
             "tyre": PneumaticTyre(0.4364, width, vertical_stiffness=3e5)}[wheel_kind]
    n = 8000 if balance == "thesis" else 4000  # the scheme's own error ~0.2/N relative (module docstring)
    kw = dict(pressure_law=law, plate=plate, segments=n, vertical_balance=balance, rubber_friction=rubber,
              void_geometry=voids)
    try:
        ref = solve(wheel, soil, load, slip, slip_angle, **kw)
    except SoilFailureError:
        with pytest.raises(SoilFailureError):
            K.solve(wheel, soil, load, slip, slip_angle, **kw)
        return
    except ConvergenceError:  # the solver's balance found no root (Fz jumps where treaded voids fill)
        with pytest.raises(ConvergenceError):
            K.solve(wheel, soil, load, slip, slip_angle, **kw)
        return
    got = K.solve(wheel, soil, load, slip, slip_angle, **kw)
    half = {}

    def solver_error(name: str) -> float:
        """The scheme's own discretisation error, estimated as |solver(N) − solver(N/2)| (first order)."""
        if not half:
            half["res"] = solve(wheel, soil, load, slip, slip_angle, **dict(kw, segments=n // 2))
        return abs(float(getattr(ref, name)) - float(getattr(half["res"], name)))

    def agree(name: str, scale: float) -> None:
        diff = abs(float(getattr(got, name)) - float(getattr(ref, name)))
        assert diff <= 1e-4 * scale or diff <= 1e-4 * scale + solver_error(name), name

    force_scale = float(abs(ref.thrust) + abs(ref.compaction_resistance))
    agree("drawbar_pull", force_scale)
    agree("torque", max(abs(float(ref.torque)), wheel.radius * force_scale))
    for name in ("static_sinkage", "dynamic_sinkage", "vertical_force"):
        agree(name, abs(float(getattr(ref, name))))
    if slip_angle:
        agree("lateral_force", abs(float(ref.lateral_force)) + 1e-3 * force_scale)


# ------------------------------------------------------------------------------------------- back-ends, batches
CASES = [
    (WHEEL, "Loam", {}),
    (WHEEL, "Loam", {"rubber_friction": False}),
    (TreadedWheel(0.4364, 0.215, 0.03, 0.3), "Sandy Loam", {"void_geometry": "inner"}),
    (RigidWheel(0.4364, 0.315), "Sand 1", {"plate": "patch"}),
    (TreadedWheel(0.4364, 0.215, 0.03, 0.3), "Sandy Loam", {}),
    (PneumaticTyre(0.4364, 0.215, vertical_stiffness=2e5), "Loam", {}),
    (WHEEL, "Wet Clay 1", {"vertical_balance": "enforce"}),
    (WHEEL, "Dry sand (LLL)", {"pressure_law": "bekker"}),
]


@pytest.mark.parametrize("wheel, soil_name, kw", CASES)
def test_numpy_and_numba_back_ends_give_the_same_results(wheel, soil_name, kw):
    pytest.importorskip("numba")
    soil = get_soil(soil_name)
    slips = np.linspace(-0.5, 0.9, 15)
    a = K.solve(wheel, soil, 3000.0, slips, 0.2, backend="numpy", **kw)
    b = K.solve(wheel, soil, 3000.0, slips, 0.2, backend="numba", **kw)
    for name in ("drawbar_pull", "torque", "vertical_force", "lateral_force", "dynamic_sinkage", "static_sinkage",
                 "entry_angle", "exit_angle", "static_vertical_force", "substitute_radius"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.allclose(x, y, rtol=1e-12, atol=1e-12 * np.max(np.abs(x))), name


def test_batch_over_loads_equals_one_load_at_a_time():
    soil = get_soil("Sandy Loam")
    loads, slips = np.array([1500.0, 3000.0, 4500.0]), np.array([0.1, -0.3, 0.6])
    batch = K.solve(WHEEL, soil, loads, slips)
    assert batch.load.shape == (3,)
    for k in range(3):
        one = K.solve(WHEEL, soil, loads[k], slips[k])
        assert rel(batch.drawbar_pull[k], one.drawbar_pull) < 1e-10
        assert rel(batch.static_sinkage[k], one.static_sinkage) < 1e-10


def test_heavier_load_sinks_deeper_and_static_force_balances_the_load():
    soil = get_soil("Loam")
    res = K.solve(WHEEL, soil, np.array([1000.0, 2000.0, 4000.0]), 0.2)
    assert np.all(np.diff(res.static_sinkage) > 0)
    assert np.allclose(res.static_vertical_force, res.load, rtol=1e-9)


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_warm_start_does_not_change_the_result(backend):
    if backend == "numba":
        pytest.importorskip("numba")
    soil = get_soil("Wet Loam")
    cold = K.solve(WHEEL, soil, 2500.0, 0.3, backend=backend)
    for guess in (1e-6, float(cold.static_sinkage) * 1.3, 0.2):
        warm = K.solve(WHEEL, soil, 2500.0, 0.3, backend=backend, warm_start=guess)
        assert rel(warm.static_sinkage, cold.static_sinkage) < 1e-10  # root tolerance 1e-11 on Fz


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_kernel_raises_the_solvers_errors(backend):
    if backend == "numba":
        pytest.importorskip("numba")
    soil = get_soil("Wet Clay 1")
    with pytest.raises(SoilFailureError) as too_heavy:
        K.solve(WHEEL, soil, 1e6, 0.2, backend=backend)
    assert 0 < too_heavy.value.max_load < 1e6
    with pytest.raises(SoilFailureError, match="digs in"):
        K.solve(RigidWheel(0.3, 0.15), get_soil("Sand 1"), 4000.0, 0.9, backend=backend)
    with pytest.raises(ParameterError, match="backend"):
        K.solve(WHEEL, soil, 1000.0, 0.2, backend="fortran")
    with pytest.raises(ParameterError, match="load"):
        K.solve(WHEEL, soil, -1.0, 0.2, backend=backend)
    with pytest.raises(ParameterError, match="slip"):
        K.solve(WHEEL, soil, 1000.0, 1.2, backend=backend)


def test_batch_over_soils_equals_one_soil_at_a_time():
    soils = [get_soil("Loam"), get_soil("Wet Clay 1"), get_soil("Loam")]
    slips = np.array([[0.1], [0.5]])  # broadcast: 2 slips × 3 soils
    batch = K.solve(WHEEL, soils, 3000.0, slips)
    assert batch.shape == (2, 3) and batch.soil[1] == soils[1]
    for r in range(2):
        for c in range(3):
            one = K.solve(WHEEL, soils[c], 3000.0, float(slips[r, 0]))
            assert rel(batch.drawbar_pull[r, c], one.drawbar_pull) < 1e-10
            assert rel(batch.dynamic_sinkage[r, c], one.dynamic_sinkage) < 1e-10
    # the same soil twice: one problem, one batch (equal to ~1e-13, not bitwise: the second point starts its kink
    # search from the first's kink, docs/kernel.md "Following")
    assert rel(batch.drawbar_pull[0, 2], batch.drawbar_pull[0, 0]) < 1e-12


@pytest.mark.parametrize("slip", [-0.318, 0.27])
def test_friction_cap_kink_between_theta_m_and_the_first_node_is_split(slip):
    """Loam, 4 kN: the rubber friction cap takes over just in front of θM, before the front interval's first
    Gauss node; the switch is sampled at θM too, so the kink is found and the default accuracy holds there
    (missed, the error was 2e-5 on drawbar pull; elsewhere on the curve it is < 1e-6)."""
    soil = get_soil("Loam")
    ref = K.solve(WHEEL, soil, 4000.0, slip, accuracy=1e-13)
    z = float(ref.dynamic_sinkage)
    t0, tm, tr = (float(a) for a in contact_angles(z, slip, WHEEL.radius))
    pb = K.problem(WHEEL, soil)
    fields = K._Stresses(np.array([[WHEEL.radius]]), WHEEL.width, *(np.array([[v]]) for v in (t0, tm, tr, slip, 0.0)),
                         pb.law, pb.options, soil.tyre_friction)
    first = tm + (t0 - tm) * pb.rule.x[0]  # the front interval's first node
    cap_switch = fields.switches(np.array([[tm, first]]))[1, 0]
    assert cap_switch[0] * cap_switch[1] < 0  # the kink this test is about lies in that gap
    for backend in ("numpy", "auto"):  # auto: numba where installed
        res = K.solve(WHEEL, soil, 4000.0, slip, backend=backend)
        scale = abs(float(ref.thrust)) + abs(float(ref.compaction_resistance))
        assert abs(float(res.drawbar_pull - ref.drawbar_pull)) < 2e-6 * scale
        assert rel(res.torque, ref.torque) < 2e-6


@pytest.mark.parametrize("wheel, soil_name", [(WHEEL, "Loam"), (RigidWheel(0.4364, 0.315), "Wet Clay 1"),
                                              (PneumaticTyre(0.4364, 0.215, vertical_stiffness=2e5), "Sandy Loam")])
def test_static_table_reproduces_the_root_search_of_the_static_sinkage(wheel, soil_name):
    """kernel.static_table: ln z_s(ln W) by Chebyshev panels, built to 1e-12 against the root search; at random
    loads in its range it agrees with the root search run to 1e-14, and outside the range it defers (−1)."""
    pb = K.problem(wheel, get_soil(soil_name))
    table = K.static_table(pb)
    n_pan, u0, h = int(table[0]), table[2], table[3]
    assert n_pan >= 8 and np.exp(u0) < 500.0 and np.exp(u0 + n_pan * h) > 1e4  # light … heavy loads covered
    loads = np.exp(np.random.default_rng(3).uniform(u0, u0 + n_pan * h, 200))
    z_root = K._static_numpy(pb, loads, None, K.TABLE_ROOT_RTOL)[0]
    assert rel(K.table_sinkage(table, loads), z_root) < 3e-12  # 1e-12 at the check points, 3x between them
    assert np.all(np.diff(K.table_sinkage(table, np.sort(loads))) > 0)  # monotone: heavier sinks deeper
    outside = np.exp([u0 - 0.1, u0 + n_pan * h + 0.1])
    assert np.all(K.table_sinkage(table, outside) == -1.0)
    res = K.solve(wheel, get_soil(soil_name), np.concatenate((loads[:5], outside[:1])), 0.2)
    tab = K.evaluate(pb, np.concatenate((loads[:5], outside[:1])), 0.2, static_table=table)
    assert rel(tab.static_sinkage, res.static_sinkage) < 2e-10  # the root search's own 1e-11 on Fz / slope
    assert rel(tab.drawbar_pull, res.drawbar_pull, np.abs(res.thrust) + np.abs(res.compaction_resistance)) < 1e-9


@pytest.mark.parametrize("backend", ["numpy", "auto"])
def test_enforced_balance_curve_warm_started_from_neighbours_equals_points_solved_alone(backend):
    """Under vertical_balance="enforce" the compiled loop starts each slip's sinkage search from its neighbours'
    (extrapolated in slip); the curve must equal every point solved on its own (cold start from Eq 6.6), to the
    dynamic root tolerance 1e-13 on Fz (the sinkage to ~1e-13 / (d ln Fz/d ln z))."""
    soil = get_soil("Wet Clay 2")
    slips = np.linspace(-0.5, 0.9, 29)
    curve = K.solve(WHEEL, soil, 3500.0, slips, 0.1, vertical_balance="enforce", backend=backend)
    assert np.allclose(curve.vertical_force, 3500.0, rtol=1e-12)  # Fz = W at every slip
    for k in (0, 7, 15, 28):
        one = K.solve(WHEEL, soil, 3500.0, slips[k], 0.1, vertical_balance="enforce", backend=backend)
        for name in ("dynamic_sinkage", "torque", "thrust", "compaction_resistance", "lateral_force"):
            assert rel(np.asarray(getattr(curve, name))[k], getattr(one, name)) < 1e-11, (name, k)


@pytest.mark.parametrize("soil_name", ["Sand 1", "Loam"])
def test_kink_followed_along_a_curve_gives_the_points_solved_alone(soil_name):
    """The compiled loop starts each slip's kink search (rubber friction cap, shear reversal) from the kink of
    the neighbouring slips; the kinks are located to 1e-7 of their distance from the graded end either way, so
    the curve equals every point solved on its own (no neighbour) to ~1e-13 (asserted 1e-11), and equals the
    NumPy back-end (Illinois from the scan's bracket) to 1e-12."""
    pytest.importorskip("numba")
    pb = K.problem(WHEEL, get_soil(soil_name))
    slips = np.linspace(-0.5, 0.9, 57)
    curve = K.evaluate(pb, 4000.0, slips, backend="numba")
    other = K.evaluate(pb, 4000.0, slips, backend="numpy")
    for k in range(0, slips.size, 4):
        one = K.evaluate(pb, 4000.0, slips[k], backend="numba")
        for name in ("thrust", "compaction_resistance", "torque", "vertical_force"):
            value = float(np.asarray(getattr(curve, name))[k])
            assert rel(value, getattr(one, name)) < 1e-11, (name, k)
            assert rel(value, np.asarray(getattr(other, name))[k]) < 1e-12, (name, k)


@pytest.mark.parametrize("backend", ["numpy", "numba"])
@pytest.mark.parametrize("load, slip", [(4000.0, 0.2), (4000.0, np.linspace(-0.5, 0.9, 7)),
                                        (np.array([[3e3], [4e3]]), np.array([0.1, 0.4, 0.8]))])
def test_kernel_result_equals_the_wheel_result_constructor(backend, load, slip):
    """kernel.evaluate builds its WheelResult without the dataclass's __post_init__ walk (kernel._new_result):
    it must be the object WheelResult(**fields) builds — equal fields, shapes, types, the same read-only arrays
    (a WheelResult is immutable), defaults for the fields not given — for scalar, 1-D and 2-D batches."""
    if backend == "numba":
        pytest.importorskip("numba")
    from dataclasses import fields as dc_fields

    from terramech.wheel.result import WheelResult

    res = K.evaluate(K.problem(WHEEL, get_soil("Loam")), load, slip, backend=backend)
    ref = WheelResult(**{f.name: getattr(res, f.name) for f in dc_fields(WheelResult)})
    assert res.shape == np.broadcast_shapes(np.shape(load), np.shape(slip))
    for f in dc_fields(WheelResult):
        x, y = getattr(res, f.name), getattr(ref, f.name)
        assert type(x) is type(y), f.name
        if isinstance(x, np.ndarray):
            assert x.shape == res.shape and x.dtype == y.dtype and np.array_equal(x, y), f.name
            assert not x.flags.writeable, f.name
            with pytest.raises(ValueError):
                x[...] = 0
        else:
            assert x == y or x is y, f.name
    assert res.stresses is None
    with pytest.raises(AttributeError):
        res.torque = None


@pytest.mark.parametrize("soil_name", ["Sand 1", "Sand 4", "Sandy Loam"])
def test_thin_cap_layer_piece_with_two_nodes_equals_the_full_panel_rule(soil_name, monkeypatch):
    """On sand the rubber-friction cap takes over in a layer 1e-9…3e-5 of the interval next to θr at every slip;
    the piece of the sinh panel inside it gets SINH_THIN_NODES = 2 Gauss nodes instead of the panel's 6
    (kernel._piece_orders).  The integrand is nearly linear there and the piece is worth <= ~3e-5 of the integral,
    so 2-node Gauss (error <= ~1e-4 of the piece) must give the curve of the panel's nodes on every piece to 1e-8
    of each force's scale (3e-9 seen on Sandy Loam's thrust), far below the 1e-4 target.  NumPy back-end: its
    rule is read at run time; the compiled one is checked against it to 1e-12 elsewhere."""
    pb = K.problem(WHEEL, get_soil(soil_name))
    slips = np.linspace(-0.5, 0.9, 29)
    thin = K.evaluate(pb, 4000.0, slips, backend="numpy")
    monkeypatch.setattr(K, "SINH_THIN_U", -1.0)  # every piece: the panel's nodes
    full = K.evaluate(pb, 4000.0, slips, backend="numpy")
    for name in ("thrust", "compaction_resistance", "torque", "vertical_force", "dynamic_sinkage"):
        x, y = getattr(thin, name), getattr(full, name)
        assert np.max(np.abs(x - y)) <= 1e-8 * np.max(np.abs(y)), name
    assert not np.array_equal(thin.thrust, full.thrust)  # the thin rule was used


def _same_result(a, b):
    """Whether two WheelResults are the same: equal types, bitwise equal arrays of equal shape and dtype, all
    read-only."""
    from dataclasses import fields as dc_fields

    for f in dc_fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        assert type(x) is type(y), f.name
        if isinstance(x, np.ndarray):
            assert x.shape == y.shape and x.dtype == y.dtype and np.array_equal(x, y), f.name
            assert not x.flags.writeable, f.name
        else:
            assert x == y or x is y, f.name


@pytest.mark.parametrize("wheel, soil_name, slip_angle, options", [
    (WHEEL, "Loam", 0.0, {}),
    (WHEEL, "Sand 1", 0.05, {}),
    (PneumaticTyre(0.4364, 0.215, vertical_stiffness=2e5), "Sandy Loam", 0.0, {}),
    (WHEEL, "Wet Clay 2", 0.1, {"vertical_balance": "enforce"}),
    (WHEEL, "Sandy loam 15% (LLL)", 0.0, {"pressure_law": "bekker"}),
])
@pytest.mark.parametrize("with_table", [False, True])
def test_curve_fast_path_gives_the_generic_path_result_bitwise(wheel, soil_name, slip_angle, options, with_table,
                                                               monkeypatch):
    """kernel8: kernel.evaluate with a scalar load and slip angle and a 1-D float array of slips runs the compiled
    kernel._evaluate_curve (range checks and the derived columns in _compiled.curve, the result's arrays views of
    its one output); the same operating points as a list take the generic path (_points, _compiled.evaluate,
    _result).  Both must give the same WheelResult bitwise — and the fast path must really be taken."""
    pytest.importorskip("numba")
    pb = K.problem(wheel, get_soil(soil_name), **options)
    table = K.static_table(pb) if with_table else None
    load = 2000.0 if options.get("pressure_law") == "bekker" else 4000.0
    slips = np.linspace(-0.5, 0.9, 15)
    generic = K.evaluate(pb, load, list(slips), slip_angle, static_table=table)

    def refuse(*args, **kwargs):
        raise AssertionError("the fast path fell back to the generic one")

    monkeypatch.setattr(K, "_points", refuse)
    fast = K.evaluate(pb, load, slips, slip_angle, static_table=table)
    _same_result(fast, generic)
    assert fast.shape == (15,) and type(fast.load) is float and fast.voids_filled.all()
    assert fast.tyre_deflection == (load / wheel.stiffness if isinstance(wheel, PneumaticTyre) else 0.0)
    # the result does not alias the caller's array
    assert not np.shares_memory(fast.slip, slips)
    # integer load / slip angle (converted to float, as the generic path does) and read-only slips (generic path)
    _same_result(K.evaluate(pb, int(load), slips, int(slip_angle) if slip_angle == 0.0 else slip_angle,
                            static_table=table), generic)
    monkeypatch.undo()
    read_only = slips.copy()
    read_only.setflags(write=False)
    _same_result(K.evaluate(pb, load, read_only, slip_angle, static_table=table), generic)


@pytest.mark.parametrize("load, slips, slip_angle, kwargs, error, match", [
    (4000.0, [0.1, 1.0], 0.0, {}, ParameterError, "slip"),
    (4000.0, [0.1, math.nan], 0.0, {}, ParameterError, "slip"),
    (4000.0, [-1.2, 0.1], 0.0, {}, ParameterError, "slip"),
    (-1.0, [0.1, 0.2], 0.0, {}, ParameterError, "load"),
    (math.nan, [0.1, 0.2], 0.0, {}, ParameterError, "load"),
    (math.inf, [0.1, 0.2], 0.0, {}, ParameterError, "load"),
    (4000.0, [0.1, 0.2], 1.6, {}, ParameterError, "slip_angle"),
    (4000.0, [0.1, 0.8], 0.0, {"a0": 0.9, "a1": 0.2}, ParameterError, "a0 \\+ a1"),
    (1e6, [0.1, 0.2], 0.0, {}, SoilFailureError, "cannot carry"),
])
def test_curve_fast_path_raises_the_generic_paths_errors(load, slips, slip_angle, kwargs, error, match):
    """Input the compiled range check of the fast path refuses (or a point where its loop fails) goes through the
    generic path: the same error, the same message, as the same points given as a list."""
    pytest.importorskip("numba")
    pb = K.problem(WHEEL, get_soil("Wet Clay 1"), **kwargs)
    with pytest.raises(error, match=match) as generic:
        K.evaluate(pb, load, slips, slip_angle)
    with pytest.raises(error, match=match) as fast:
        K.evaluate(pb, load, np.array(slips), slip_angle)
    assert str(fast.value) == str(generic.value)


def test_curve_fast_path_digging_in_raises_the_generic_error():
    """A curve whose dynamic sinkage passes the cap at high slip (thesis Eq 6.6) fails in the compiled loop: the
    fast path hands it to the generic path, which raises SoilFailureError 'digs in' as before."""
    pytest.importorskip("numba")
    pb = K.problem(RigidWheel(0.3, 0.15), get_soil("Sand 1"))
    with pytest.raises(SoilFailureError, match="digs in") as fast:
        K.evaluate(pb, 4000.0, np.linspace(0.0, 0.9, 10))
    with pytest.raises(SoilFailureError, match="digs in") as generic:
        K.evaluate(pb, 4000.0, list(np.linspace(0.0, 0.9, 10)))
    assert str(fast.value) == str(generic.value)
