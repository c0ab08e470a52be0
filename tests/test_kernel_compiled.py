"""The compiled copies in terramech.wheel._compiled equal their originals in stress.py (one integrand, one place).

Each compiled scalar function is evaluated on random inputs and compared with the NumPy function of
:mod:`terramech.wheel.stress` (or the law / kinematics module) it copies; agreement to rounding (rtol 1e-12) is
what "the kernel compiles the stress functions but does not re-derive them" means in a test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")

from terramech.soil import ReeceSoil  # noqa: E402
from terramech.soil.database import get_soil  # noqa: E402
from terramech.wheel import RigidWheel, TreadedWheel  # noqa: E402
from terramech.wheel import _compiled as C  # noqa: E402
from terramech.wheel import kernel as K  # noqa: E402
from terramech.wheel import stress as st  # noqa: E402
from terramech.wheel.lateral import bulldozing_force  # noqa: E402
from terramech.wheel.pneumatic import substitute_radius  # noqa: E402
from terramech.wheel.solver import dynamic_sinkage  # noqa: E402
from terramech.wheel.treads import surface_contact, surfaces  # noqa: E402

RNG = np.random.default_rng(5)
N = 200


def close(a, b, rtol=1e-12):
    return abs(a - b) <= rtol * max(abs(a), abs(b)) + 1e-300


def test_contact_angle_and_local_sinkage_equal_stress_py():
    for _ in range(N):
        r = RNG.uniform(0.1, 1.0)
        z = RNG.uniform(0, 0.5) * r
        assert close(C.contact_angle(z, r), float(st.contact_angle(z, r)))
        t0 = float(st.contact_angle(z, r))
        tm = RNG.uniform(0, 1) * t0
        tr = -RNG.uniform(0, 1) * t0
        th = RNG.uniform(tr, t0)
        ref = float(st.local_sinkage(th, t0, tm, tr, r))
        assert close(C.local_sinkage(th, t0, tm, tr, r), ref, 1e-10)
        assert close(C.local_sinkage_hoisted(th, math.sin(0.5 * t0) ** 2, t0, tm, tr, r), ref, 1e-10)


@pytest.mark.parametrize("law, soil", [("lsa", get_soil("Loam")), ("lsa", get_soil("Wet Clay 1")),
                                       ("bekker", get_soil("Dry sand (LLL)")),
                                       ("reece", ReeceSoil(0.8, 20.0, 700.0, 1e3, 0.5, 0.02, 1600.0))])
def test_pressure_laws_equal_stress_py(law, soil):
    pb = K.problem(RigidWheel(0.4, 0.2), soil, pressure_law=law, plate="patch")
    p = C.parameters(pb)
    pl = st.PressureLaw(law, soil)
    for _ in range(N):
        z = RNG.uniform(0, 0.5) * pb.z_cap
        b = 10 ** RNG.uniform(-5, -0.5)
        length = b * 10 ** RNG.uniform(0, 3)
        assert close(C.pressure(C.LAW_IDS[law], z, b, length, p), float(pl(z, b, length)), 1e-11)


def test_lsa_fast_paths_equal_the_library_functions_on_both_sides_of_their_thresholds():
    """atan_large (series of atan(1/x) above 1e3) and rigid_plate_factor (series of asinh(r)/r + asinh(1/r)
    below r = 1e-2), the two shortcuts of the compiled LSA law, to rounding (rtol 1e-15)."""
    xs = np.concatenate((10 ** RNG.uniform(-2, 6, N), C.LARGE_ATAN * np.array([1 - 1e-12, 1 + 1e-12])))
    for x in xs:
        assert close(C.atan_large(x), math.atan(x), 1e-15)
    rs = np.concatenate((10 ** RNG.uniform(-6, 0, N), C.SMALL_RATIO * np.array([1 - 1e-12, 1 + 1e-12])))
    for r in rs:
        assert close(C.rigid_plate_factor(r), math.asinh(r) / r + math.asinh(1.0 / r), 2e-15)
    soil = get_soil("Wet Clay 1")
    p = C.parameters(K.problem(RigidWheel(0.4, 0.2), soil))  # segment plates: both shortcuts taken
    for _ in range(N):
        z, b = RNG.uniform(0, 0.5) * 0.8 * soil.hardpan_depth, 10 ** RNG.uniform(-5, -3.5)
        assert close(C.pressure(0, z, b, 0.2, p), float(st.PressureLaw("lsa", soil)(z, b, 0.2)), 1e-13)


def test_compiled_table_sinkage_equals_the_kernels():
    pb = K.problem(RigidWheel(0.4364, 0.215), get_soil("Sandy Loam"))
    table = K.static_table(pb)
    u0, u1 = table[2], table[2] + table[0] * table[3]
    loads = np.exp(np.concatenate((RNG.uniform(u0 - 0.5, u1 + 0.5, N), [u0, u1])))
    ref = K.table_sinkage(table, loads)
    for k, w in enumerate(loads):
        z = C.table_sinkage(table, w)
        assert (z == -1.0 and ref[k] == -1.0) or close(z, ref[k], 1e-14)
    assert (ref == -1.0).any() and (ref > 0).any()
    assert C.table_sinkage(C.NO_TABLE, 3000.0) == -1.0


def test_plate_sides_equal_the_kernels_segment_and_patch_plates():
    for _ in range(N):
        r, width = RNG.uniform(0.2, 0.8), RNG.uniform(0.1, 0.4)
        t0, tr = RNG.uniform(0.05, 1.0), -RNG.uniform(0.0, 0.5)
        th, step = RNG.uniform(tr, t0), (t0 - tr) / 1000
        for mode, mid in C.PLATE_IDS.items():
            b_ref, l_ref = (float(np.ravel(a)[0])
                            for a in K.plate_at(mode, np.array([th]), step, t0, tr, r, width))
            b, length = C.plate(mid, th, step, t0, tr, r, width)
            assert close(b, b_ref, 1e-9) and close(length, l_ref, 1e-12)
        b, length = C.segment_plate(math.cos(th), math.sin(0.5 * step), r, width)
        b_ref, _ = (float(np.ravel(a)[0]) for a in K.plate_at("segment", np.array([th]), step, t0, tr, r,
                                                               width))
        assert close(b, b_ref, 1e-9)  # the solver's sin difference cancels: ~1e-13 relative of rounding
        patch = r * (math.sin(t0) - math.sin(tr))
        for mode, mid in C.PLATE_IDS.items():
            b_ref, l_ref = C.plate(mid, th, step, t0, tr, r, width)
            b, length = C.plate_hoisted(mid, math.cos(th), math.sin(0.5 * step), patch, r, width)
            assert close(b, b_ref, 1e-9) and close(length, l_ref, 1e-12)


def test_shear_bulldozing_and_kinematics_equal_their_originals():
    for _ in range(N):
        sigma, c, phi = RNG.uniform(0, 2e5), RNG.uniform(0, 2e4), RNG.uniform(0, 0.7)
        jx, jy, kx, ky = RNG.normal(0, 0.05), RNG.normal(0, 0.02), RNG.uniform(0.005, 0.03), RNG.uniform(0.005, 0.03)
        cap = RNG.choice([None, RNG.uniform(0.3, 0.9)])
        tx, ty = (float(a) for a in st.shear_stress(sigma, jx, jy, c, phi, kx, ky, cap))
        gx, gy = C.shear(sigma, jx, jy, c, math.tan(phi), kx, ky, -1.0 if cap is None else cap)
        assert close(gx, tx) and close(gy, ty)
        z, b, alpha, gamma = RNG.uniform(0, 0.2), RNG.uniform(0.1, 0.4), RNG.uniform(-1.5, 1.5), RNG.uniform(1e4, 2e4)
        assert close(C.bulldozing(z, b, alpha, c, phi, gamma), float(bulldozing_force(z, b, alpha, c, phi, gamma)))
        i = RNG.uniform(-1, 0.99)
        assert close(C.dynamic_factor(i) * z, float(dynamic_sinkage(z, i)))
        r, d = RNG.uniform(0.2, 0.8), RNG.uniform(0, 0.05)
        assert close(C.substitute(r, d, z + 1e-3), float(substitute_radius(r, d, z + 1e-3)))


def test_compiled_surface_contact_equals_treads_py_for_every_surface_kind():
    # slick, blocks + envelope voids, blocks + inner voids; with and without rubber friction; sinkages on both
    # sides of the tread height (filled and unfilled voids) and at it
    h, r = 0.02, 0.3
    kinds = [surfaces(r, 0.0, 0.0, mu) for mu in (None, 0.6)]
    kinds += [surfaces(r, h, v, mu, g) for v in (0.2, 0.5) for mu in (None, 0.6) for g in ("envelope", "inner")]
    z_outer = np.concatenate((RNG.uniform(0.0, 3 * h, N), [0.0, h, np.nextafter(h, 1.0)]))
    checked = set()
    for parts in kinds:
        for part in parts:
            z_ref, cap_ref = surface_contact(part, z_outer)
            cap_ref = np.broadcast_to(np.inf if cap_ref is None else np.asarray(cap_ref, dtype=float), z_ref.shape)
            q = C.part_parameters(part, r)
            for k, zo in enumerate(z_outer):
                z, cap = C.surface_contact(zo, q[2], q[3], q[4], q[5])
                assert z == z_ref[k]  # the same arithmetic: exact
                assert (cap < 0.0 and cap_ref[k] == np.inf) or cap == cap_ref[k]
                checked.add((part.name, z == 0.0, cap < 0.0))
    # every branch was reached: voids filled and not, with and without contact and cap
    assert {("voids", True, True), ("voids", False, True), ("voids", False, False)} <= checked


def test_compiled_table_guess_equals_the_kernels_guess_from_table():
    # the static-sinkage start value, inside the table (quadratic), below it (first segment) and above it
    pb = K.problem(RigidWheel(0.4, 0.2), get_soil("Loam"))
    ln_f = pb.guess_table[1]
    loads = np.exp(np.concatenate((RNG.uniform(ln_f[0] - 2.0, ln_f[-1] + 1.0, N), ln_f)))
    z_ref, slope_ref = K.guess_from_table(pb.guess_table, loads)
    for k, w in enumerate(loads):
        z, slope = C._table_guess(pb.guess_table, w)
        assert close(z, z_ref[k]) and close(slope, slope_ref[k])
    assert (loads < np.exp(ln_f[0])).any() and (loads > np.exp(ln_f[-1])).any()


def test_compiled_surface_forces_equal_the_numpy_kernel_with_kinks():
    """The compiled loop and the NumPy back-end integrate the same stresses on the same split intervals."""
    soil = get_soil("Sandy Loam")
    pb = K.problem(TreadedWheel(0.4364, 0.215, 0.03, 0.3), soil)
    p = C.parameters(pb)
    acc, scratch = np.zeros(5), C.scratch_for(pb.rule)
    for slip, alpha in ((-0.5, 0.0), (-0.1, 0.2), (0.3, 0.0), (0.9, -0.4)):
        for cap in (None, soil.tyre_friction):
            ref = K.surface_forces_numpy(0.4364, 0.215, np.array([0.05]), np.array([slip]), np.array([alpha]),
                                         pb.law, pb.options, cap, pb.rule)
            C.surface(0.4364, 0.05, slip, alpha, -1.0 if cap is None else cap, p, pb.rule.x, pb.rule.w,
                      pb.rule.panels, acc, scratch)
            for k, name in enumerate(C.OUT[:5]):
                assert close(acc[k], float(ref[name][0]), 1e-11), (name, slip, alpha, cap)


def test_vector_pass_polynomials_equal_the_library_functions_on_their_ranges():
    """The polynomial sin, cos, ln, expm1 and atan of the vector node pass (no libm call, so that LLVM vectorises
    the loop) to rounding on the ranges _fast_constants admits: |θ| <= π/2; u >= 0 (both branches of expm1 and
    the clamp); ln on |x − 1|/(x + 1) <= LOG_Y_MAX; atan(1/y) for y <= 1/VECTOR_ATAN.  sin, cos and ln to 2 ulp
    (4.5e-16; 2.3e-16 before kernel6): the series in Estrin's form round a little differently from Horner's."""
    for x in np.concatenate((RNG.uniform(-np.pi / 2, np.pi / 2, N), [0.0, np.pi / 2, -np.pi / 2])):
        assert abs(C.poly_sin(x) - math.sin(x)) <= 4.5e-16 and abs(C.poly_cos(x) - math.cos(x)) <= 4.5e-16
    for u in np.concatenate((10 ** RNG.uniform(-12, 1.8, N), [0.0, 0.5 - 1e-15, 0.5, C.EXP_CLAMP, 100.0])):
        assert close(C.poly_expm1_neg(u), math.expm1(-u), 2e-15)  # (kernel7: doublings, 9e-16 seen; was 2e-14)
    for u in np.concatenate((RNG.uniform(0.0, C.EXP_U_MAX, N), [0.0, 1e-12, C.EXP_U_MAX])):
        assert close(C.poly_exp(u), math.exp(u), 1.5e-14)  # 16 ulp: four squarings (7e-15 seen)
    y_max = C.LOG_Y_MAX
    for x in np.concatenate((RNG.uniform((1 - y_max) / (1 + y_max), (1 + y_max) / (1 - y_max), N), [1.0])):
        assert abs(C.poly_log(x) - math.log(x)) <= 4.5e-16 * max(1.0, abs(math.log(x))) + 1e-300  # 2 ulp
    for y in np.concatenate((10 ** RNG.uniform(-8, -1, N), [1.0 / C.VECTOR_ATAN])):
        assert close(C.poly_atan_large(y), math.atan(1.0 / y), 1e-15)


@pytest.mark.parametrize("accuracy", [1e-4, 1e-5, K.SINH_MIN_ACCURACY])
def test_sinh_panels_stay_inside_the_range_of_the_polynomial_exp(accuracy):
    """The split pieces of a sinh panel map u to θ by poly_exp (_sinh_map, kernel7), valid for u <= EXP_U_MAX:
    the largest u of any sinh panel of the rule, asinh(s_far/d), must lie inside."""
    panels = K.graded_rule(accuracy).panels
    n_max = (panels.shape[1] - 5) // 2
    rows = np.isfinite(panels[:, 0]) & (panels[:, 4 + 2 * n_max] > 0.0)
    assert rows.any()
    u_far = np.arcsinh((1.0 - panels[rows, 0]) / panels[rows, 4 + 2 * n_max])
    assert np.all(u_far <= C.EXP_U_MAX)


@pytest.mark.parametrize("soil_name", ["Sand 1", "Loam", "Wet Clay 1"])
def test_vector_node_pass_equals_the_scalar_node(soil_name):
    """_eval_nodes through the vector pass (LSA, segment plates) and through the scalar _node give the same
    weighted integrands (rtol 1e-13 of each row's largest value) and switches (1e-11: unweighted, so the node
    nearest θ0, where the local sinkage is ~1e-6 m and carries the rounding of a difference of equal squares,
    counts fully; only their signs and zeros are used) at the rule's nodes and weights, in both intervals, with
    and without the friction cap, at slips and slip angles across the range; at the interval's ends (sampled
    for the switches only; the local sinkage there is rounding noise, ~1e-17 m) the switches have the same
    signs.  The sums _eval_nodes returns (kernel8) are those of the weighted integrands it wrote."""
    pb = K.problem(RigidWheel(0.4364, 0.215), get_soil(soil_name))
    p = C.parameters(pb)
    cap_n = C.node_capacity(pb.rule.size, 8)
    th, wt, o_fast, o_slow = np.zeros(cap_n), np.zeros(cap_n), np.zeros((C.NODE_COLS, cap_n)), \
        np.zeros((C.NODE_COLS, cap_n))
    radius, admitted = pb.wheel.radius, 0
    for slip, alpha, z in ((-0.5, 0.0, 0.02), (-0.05, 0.1, 0.05), (0.3, 0.0, 0.08), (0.9, -0.3, 0.04)):
        t0, tm, tr = C.contact_angles(z, radius, slip, p)
        step = (math.sin(0.5 * (t0 - tr) / p[C.P_SEGMENTS]), math.sin(0.5 * t0) ** 2,
                radius * (math.sin(t0) - math.sin(tr)))
        for lo, hi, front in ((tr, tm, False), (tm, t0, True)):
            fast = C._fast_constants(lo, hi, radius, t0, z, step[0], p)
            admitted += fast[0]
            m = pb.rule.size + 2
            for cap in (-1.0, get_soil(soil_name).tyre_friction):
                th[:m - 2] = lo + (hi - lo) * pb.rule.x if front else hi - (hi - lo) * pb.rule.x
                th[m - 2:m], wt[:m - 2], wt[m - 2:m] = (lo, hi), (hi - lo) * pb.rule.w, 0.0
                args = (radius, t0, tm, tr, slip, math.tan(alpha), cap, step, math.sin(t0), p)
                sum_fast = np.array(C._eval_nodes(th, wt, o_fast, m, fast, front, *args))
                sum_slow = np.array(C._eval_nodes(th, wt, o_slow, m, (False, 0.0, 0.0), front, *args))
                # kernel8: the sums returned by the node loop are those of the buffer (the ends weigh 0), 1e-13 of
                # the largest |integrand| sum (the vector loop's reduction may be reordered)
                for o_buf, total in ((o_fast, sum_fast), (o_slow, sum_slow)):
                    sums = o_buf[:5, :m - 2].sum(axis=1)
                    assert np.all(np.abs(total - sums) <= 1e-13 * np.abs(o_buf[:5, :m - 2]).sum(axis=1) + 1e-300)
                for row in range(C.NODE_COLS):
                    scale = np.max(np.abs(o_slow[row, :m - 2])) + 1e-300
                    rtol = 1e-13 if row < 5 else 1e-11
                    assert np.max(np.abs(o_fast[row, :m - 2] - o_slow[row, :m - 2])) <= rtol * scale, \
                        (row, slip, front)
                # kernel8: the kink search's scalar switch takes the vector pass's polynomial formulas where the
                # interval admits them: the same switches as the scalar node's (1e-11 of the row's largest value)
                if fast[0] and cap >= 0.0:
                    for row, kind in ((5, 0), (6, 1)):
                        scale = np.max(np.abs(o_slow[row, :m - 2])) + 1e-300
                        poly = [C._switch(kind, t, *args, fast) for t in th[:m - 2:3]]
                        assert np.max(np.abs(np.array(poly) - o_slow[row, :m - 2:3])) <= 1e-11 * scale, (kind, slip)
                ends = m - 1 if front else m  # θ0 is not sampled (both switches vanish there)
                assert np.array_equal(np.sign(o_fast[5:, m - 2:ends]), np.sign(o_slow[5:, m - 2:ends]))
    assert admitted >= 6  # the thesis wheel and soils take the vector pass (one high-slip case may not)
