"""Compiled (numba) back-end of the fast kernel (optional extra ``fast``; issue 5).

Scalar, allocation-free copies of the functions of :mod:`terramech.wheel.stress` (and of the pressure laws and
the kinematics they call), compiled by numba, and the per-operating-point flow of :mod:`terramech.wheel.kernel`
(static sinkage root, dynamic sinkage, surfaces, bulldozing).  The formulas are NOT defined here: each function
names the original it compiles, and ``tests/test_kernel_compiled.py`` checks every one against that original on
random inputs (to rounding), so that :mod:`~terramech.wheel.stress` stays the one place of the model.

Without numba, :data:`AVAILABLE` is False and the kernel uses its NumPy back-end (same numbers).

Speed (docs/kernel.md): for the LSA law with ``segment`` plates (the thesis setting) the nodes of an interval are
evaluated in one loop without libm calls (:func:`_nodes_fast`: polynomial sin, cos, ln, expm1, atan, equal to
the library functions to rounding on the ranges :func:`_fast_constants` admits), which LLVM vectorises; and
along a batch the kinks are followed from one operating point to the next (:func:`_kink_hint`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

try:
    import numba

    AVAILABLE = True
except ImportError:  # pragma: no cover - exercised where numba is absent
    numba = None
    AVAILABLE = False

LAW_IDS = {"lsa": 0, "bekker": 1, "reece": 2}
PLATE_IDS = {"segment": 0, "patch": 1, "width": 2}
BALANCE_IDS = {"thesis": 0, "enforce": 1}

# Layout of the parameter vector P (one float64 array per problem).
(P_LAW, P_PLATE, P_SEGMENTS, P_A0, P_A1, P_KR, P_BALANCE, P_RADIUS, P_WIDTH, P_STIFFNESS, P_ZCAP, P_C, P_PHI, P_KX,
 P_KY, P_GAMMA, P_NPARTS, P_TANPHI) = range(18)
P_PARTS = 18  # per part (PART_SIZE): weight, radius offset R − r, sinkage offset, friction cap, fill depth,
# cap where not filled (caps < 0: none; unfilled cap < −1.5: no contact where not filled), see treads.Surface
PART_SIZE = 6
P_LAWPAR = P_PARTS + 2 * PART_SIZE  # LSA: k_c, k_cr, k_z, k_zr, k_b, k_el, H, A0; Bekker: n, kc, kphi; Reece: n, k1, k2
P_SIZE = P_LAWPAR + 8

# Outputs per point (columns of the output array).
OUT = ("thrust", "compaction_resistance", "vertical_force", "torque", "lateral_force_soil", "entry_angle",
       "max_stress_angle", "exit_angle", "dynamic_sinkage", "static_sinkage", "substitute_radius",
       "lateral_force_bulldozing", "static_vertical_force", "status")
O = {name: k for k, name in enumerate(OUT)}
N_OUT = len(OUT)
#: status codes
OK, FAIL_STATIC, FAIL_DIG_IN, FAIL_ENFORCE, FAIL_CONVERGENCE = 0, 1, 2, 3, 4
_Z_FLOOR = 1e-12  # as kernel._Z_FLOOR
ROOT_RTOL = 1e-11  # as kernel.ROOT_RTOL
DYNAMIC_ROOT_RTOL = 1e-13  # as kernel.DYNAMIC_ROOT_RTOL
JUMP_TOL = 1e-8  # as kernel.JUMP_TOL


def _no_nrt_option() -> dict:
    """numba's (underscored, long-standing) option that compiles a function without the NRT reference counting,
    or nothing where this numba does not know it (the kernel is then only slower, results are the same)."""
    if not AVAILABLE:
        return {}
    try:
        from numba.core.cpu import CPUTargetOptions
    except ImportError:
        return {}
    return {"_nrt": False} if hasattr(CPUTargetOptions, "_nrt") else {}


_NO_NRT = _no_nrt_option()


def _njit(fn):
    """numba.njit without the reference-count runtime (NRT): the compiled functions allocate nothing (their
    arrays are the caller's and views of them, alive for the whole call), so the atomic reference counts numba
    keeps for every array argument and view of a non-inlined call are not needed.  kernel7: this alone made
    ``wheel_forces`` ×1.4 and the curve ×1.35–1.5 faster (docs/kernel.md).  :func:`_njit_nrt` for the one
    function that allocates (:func:`batch`)."""
    return numba.njit(cache=True, error_model="numpy", **_NO_NRT)(fn) if AVAILABLE else fn


def _njit_nrt(fn):
    """:func:`_njit` with the NRT (a function that allocates arrays: :func:`batch`)."""
    return numba.njit(cache=True, error_model="numpy")(fn) if AVAILABLE else fn


def _inline(fn):
    """:func:`_njit`, inlined into its callers at the Numba IR level (the per-node helpers: a call costs as much
    as their arithmetic, and LLVM does not inline across numba functions)."""
    return numba.njit(cache=True, error_model="numpy", inline="always", **_NO_NRT)(fn) if AVAILABLE else fn


def _njit_vector(fn):
    """:func:`_njit` with fastmath (the vector node pass, :func:`_nodes_fast`, and :func:`_sinh_map`): fused
    multiply-adds (kernel5), and since kernel8 all of LLVM's fast-math flags (reassociation, reciprocals,
    approximate reciprocals and functions, no NaN/inf: its inputs are finite, and the one division that can
    be 0/0, τ/u at u = 0, is selected away) — wheel_forces x1.02-1.04 in a one-process A/B, the curves within
    ~1e-13 of the contract-only build (tests: the vector pass against the scalar node, back-ends to 1e-12)."""
    return numba.njit(cache=True, error_model="numpy", fastmath=True, **_NO_NRT)(fn) if AVAILABLE else fn


# ---------------------------------------------------------------------------- compiled copies of stress.py
@_njit
def contact_angle(z, radius):
    """:func:`terramech.wheel.stress.contact_angle`."""
    q = z / (2.0 * radius)
    q = min(max(q, 0.0), 0.5)
    return 2.0 * math.asin(math.sqrt(q))


@_njit
def local_sinkage_hoisted(theta, sin2_half_theta0, theta0, theta_m, theta_r, radius):
    """:func:`local_sinkage` with sin²(θ0/2) computed once per contact."""
    span = theta_m - theta_r
    safe_span = span if span > 0.0 else 1.0
    if theta >= theta_m:
        angle = theta
    else:
        angle = theta0 - (theta - theta_r) / safe_span * (theta0 - theta_m)
    return max(2.0 * radius * (sin2_half_theta0 - math.sin(0.5 * angle) ** 2), 0.0)


@_njit
def local_sinkage(theta, theta0, theta_m, theta_r, radius):
    """:func:`terramech.wheel.stress.local_sinkage`."""
    return local_sinkage_hoisted(theta, math.sin(0.5 * theta0) ** 2, theta0, theta_m, theta_r, radius)


@_inline
def segment_plate(cos_theta, sin_half_step, radius, width):
    """(B, L) of the segment centred on θ: R·(sin(θ + Δ/2) − sin(θ − Δ/2)) = 2R·cos θ·sin(Δ/2)."""
    length = max(2.0 * radius * cos_theta * sin_half_step, 2.2250738585072014e-308)
    return min(length, width), max(length, width)


@_inline
def plate_hoisted(mode, cos_theta, sin_half_step, patch, radius, width):
    """:func:`plate` with the segment's sin(Δ/2) and the patch length ℓ [m] computed once per contact."""
    if mode == 0:
        return segment_plate(cos_theta, sin_half_step, radius, width)
    if mode == 1:
        return min(patch, width), max(patch, width)
    return width, max(patch, width)


_HALF_PI = 0.5 * math.pi
SMALL_RATIO = 1e-2  # B/L below which Ω·B comes from its series (truncation ~r⁸/30 < 4e-18)
LARGE_ATAN = 1e3  # atan(x) = π/2 − atan(1/x) by its series above this (truncation x⁻⁹/9 < 1e-27)


@_inline
def atan_large(x):
    """math.atan(x), for x > LARGE_ATAN as π/2 − (y − y³/3 + y⁵/5 − y⁷/7), y = 1/x (exact to rounding).

    In ``segment`` mode the LSA law's depth ratios (H − z)/B are ~10³…10⁴ (B ~ 0.1 mm): no libm call there.
    """
    if x > LARGE_ATAN:
        y = 1.0 / x
        y2 = y * y
        return _HALF_PI - y * (1.0 - y2 * (1.0 / 3.0 - y2 * (0.2 - y2 * (1.0 / 7.0))))
    return math.atan(x)


@_inline
def rigid_plate_factor(ratio):
    """Ω/B-free part asinh(r)/r + asinh(1/r) of the LSA law (``laws.pressure._lsa_kernel``), r = B/L.

    Below SMALL_RATIO (``segment`` plates: r ~ 5e-4) by the series 1 + ln(2/r) + r²/12 − 3r⁴/160 + 5r⁶/672:
    one logarithm instead of two asinh (same value to rounding).
    """
    if ratio < SMALL_RATIO:
        r2 = ratio * ratio
        return 1.0 + math.log(2.0 / ratio) + r2 * (1.0 / 12.0 - r2 * (3.0 / 160.0 - r2 * (5.0 / 672.0)))
    return math.asinh(ratio) / ratio + math.asinh(1.0 / ratio)


@_inline
def pressure(law, z, plate_b, plate_l, p):
    """:class:`terramech.wheel.stress.PressureLaw` (LSA: ``laws.pressure._lsa_kernel``; Bekker; Reece).

    LSA written with one division for both depth ratios, :func:`atan_large` and :func:`rigid_plate_factor`
    (the same numbers to rounding: ``tests/test_kernel_compiled.py``).
    """
    k = P_LAWPAR
    if law == 0:
        k_c, k_cr, k_z, k_zr, k_b, k_el, h, a0 = p[k], p[k + 1], p[k + 2], p[k + 3], p[k + 4], p[k + 5], \
            p[k + 6], p[k + 7]
        ratio = plate_b / plate_l
        bi = (k_c + k_cr * ratio) + (k_z + k_zr * ratio) * z + (k_b - 0.4 * k_b * ratio) * plate_b
        depth_ratio = (h - z) / plate_b
        a1 = atan_large(_HALF_PI * depth_ratio)
        a2 = atan_large(depth_ratio / a0)
        omega_w = rigid_plate_factor(ratio) * plate_b
        ez = z / k_el
        return _HALF_PI * ez * bi / (a1 * ez + a2 * omega_w * bi)
    n, k1, k2 = p[k], p[k + 1], p[k + 2]
    if law == 1:
        return (k1 / plate_b + k2) * z ** n
    return (k1 + k2 * plate_b) * (z / plate_b) ** n


@_njit
def plate(mode, theta, step, theta0, theta_r, radius, width):
    """(B, L) of :func:`terramech.wheel.kernel.plate_at` (``stress.segment_length`` / ``patch_length``)."""
    if mode == 0:
        half = 0.5 * step
        length = max(radius * (math.sin(theta + half) - math.sin(theta - half)), 2.2250738585072014e-308)
    else:
        length = radius * (math.sin(theta0) - math.sin(theta_r))
        if mode == 2:
            return width, max(length, width)
    return min(length, width), max(length, width)


@_njit
def shear(sigma, jx, jy, c, tan_phi, kx, ky, cap):
    """:func:`terramech.wheel.stress.shear_stress` (Janosi–Hanamoto, combined slip); ``cap < 0``: none."""
    ux = jx / kx
    uy = jy / ky
    u = math.hypot(ux, uy)
    if u == 0.0:
        return 0.0, 0.0
    tau = (c + sigma * tan_phi) * -math.expm1(-u)
    if cap >= 0.0:
        tau = min(tau, cap * sigma)
    return tau * ux / u, tau * uy / u


@_njit
def bulldozing(z, width, alpha, c, phi, gamma):
    """:func:`terramech.wheel.lateral.bulldozing_force`."""
    n_phi = math.tan(0.25 * math.pi + 0.5 * phi) ** 2
    per_width = 0.5 * gamma * z * z * n_phi + 2.0 * c * z * math.sqrt(n_phi)
    s = math.sin(alpha)
    sign = 1.0 if alpha > 0 else (-1.0 if alpha < 0 else 0.0)
    return 2.0 * width * per_width * s * s * sign


@_njit
def dynamic_factor(slip):
    """z_dynamic / z_static of :func:`terramech.wheel.solver.dynamic_sinkage` (thesis Eq 6.6)."""
    return (1.0 + slip) / (1.0 - 0.5 * slip) if slip > 0.0 else 1.0


@_njit
def substitute(radius, deflection, z):
    """:func:`terramech.wheel.pneumatic.substitute_radius` (δ = 0: the radius)."""
    if deflection <= 0.0:
        return radius
    ratio = deflection / z
    return radius * (math.sqrt(1.0 + ratio) + math.sqrt(ratio)) ** 2


# ------------------------------------------------------------------------------------------- integrals
@_njit
def static_force(z, radius, p, x, w):
    """Static Fz [N] (thesis Eq 6.4) by the graded rule: ``kernel.static_force_numpy`` for one sinkage."""
    law, mode, width = int(p[P_LAW]), int(p[P_PLATE]), p[P_WIDTH]
    ts = contact_angle(z, radius)
    sin_half_step = math.sin(0.5 * ts / p[P_SEGMENTS])
    s0 = math.sin(0.5 * ts) ** 2
    patch = 2.0 * radius * math.sin(ts)
    total = 0.0
    for k in range(x.shape[0]):
        theta = ts * x[k]
        cos_th = math.cos(theta)
        b_side, l_side = plate_hoisted(mode, cos_th, sin_half_step, patch, radius, width)
        sigma = pressure(law, local_sinkage_hoisted(theta, s0, ts, 0.0, -ts, radius), b_side, l_side, p)
        total += w[k] * sigma * cos_th
    return 2.0 * radius * width * ts * total


KINK_RTOL = 1e-7  # as kernel.KINK_RTOL
KINK_FLOOR = 1e-15  # as kernel.KINK_FLOOR
KINK_ITER = 60  # as kernel.KINK_ITER
KINK_MAX = 4  # as kernel.KINK_MAX
SINH_THIN_U = 0.1  # as kernel.SINH_THIN_U
SINH_THIN_NODES = 2  # as kernel.SINH_THIN_NODES
SCRATCH_ROWS = 2 * KINK_MAX + 3  # rows of the work array of surface() / wheel_forces(); then one per rule node
# (the per-panel sums of a split panel) and the node buffers and kink track of node_buffers()


@_inline
def _node(theta, radius, t0, tm, tr, slip, tan_a, cap, step, sin_t0, p):
    """σ, τx, τy, the two kink switches (jx; τ_soil − μσ), sin θ, cos θ at θ (``kernel._Stresses.at`` and
    ``switches``).  ``step`` is (sin(Δ/2) of the segment, sin²(θ0/2), the patch length).

    The same formulas as the originals, with the per-node transcendental calls cut to sin θ, cos θ (front zone:
    sin²(θ/2) = sin²θ / (2(1 + cos θ))), one sine in the rear zone, the LSA law's one logarithm
    (:func:`pressure`) and one expm1: the friction cap limits the magnitude τ before it is split into x and y.
    """
    sin_half_step, s0, patch = step
    width = p[P_WIDTH]
    sin_th, cos_th = math.sin(theta), math.cos(theta)
    mode = int(p[P_PLATE])
    b_side, l_side = plate_hoisted(mode, cos_th, sin_half_step, patch, radius, width)
    if theta >= tm:  # local_sinkage_hoisted, front zone
        half = sin_th * sin_th / (2.0 * (1.0 + cos_th))
    else:
        span = tm - tr
        half = math.sin(0.5 * (t0 - (theta - tr) / (span if span > 0.0 else 1.0) * (t0 - tm))) ** 2
    sigma = pressure(int(p[P_LAW]), max(2.0 * radius * (s0 - half), 0.0), b_side, l_side, p)
    jx = radius * ((t0 - theta) - (1.0 - slip) * (sin_t0 - sin_th))
    jy = radius * (1.0 - slip) * (t0 - theta) * tan_a
    ux = jx / p[P_KX]
    uy = jy / p[P_KY]
    u = abs(ux) if uy == 0.0 else math.hypot(ux, uy)  # shear(): hypot(x, 0) = |x| exactly
    tau = 0.0 if u == 0.0 else (p[P_C] + sigma * p[P_TANPHI]) * -math.expm1(-u)
    sw_cap = 1.0
    if cap >= 0.0:
        limit = cap * sigma
        sw_cap = tau - limit
        if tau > limit:
            tau = limit
    if u == 0.0:
        return sigma, 0.0, 0.0, jx, sw_cap, sin_th, cos_th
    return sigma, tau * ux / u, tau * uy / u, jx, sw_cap, sin_th, cos_th


@_inline
def _sign(v):
    return 1.0 if v > 0.0 else (-1.0 if v < 0.0 else 0.0)


@_inline
def _switch(kind, theta, radius, t0, tm, tr, slip, tan_a, cap, step, sin_t0, p, fast):
    """Kink switch ``kind`` at θ: 0 the shear displacement jx (one sine), 1 τ_soil − μσ (a whole node).  Where
    ``fast`` (:func:`_fast_constants` of the interval) admits the vector pass, by its polynomial formulas
    (:func:`_fast_stresses`: no libm call, and the same function as the scan's samples; kernel8), else by the
    scalar :func:`_node`."""
    if fast[0]:
        if kind == 0:
            return radius * ((t0 - theta) - (1.0 - slip) * (sin_t0 - poly_sin(theta)))
        span = tm - tr
        sigma, tau, _, _, _, _, _, _ = _fast_stresses(
            theta, theta >= tm, radius, t0, tr, (t0 - tm) / (span if span > 0.0 else 1.0), slip, tan_a, step[0],
            step[1], sin_t0, fast[1], fast[2], _fast_params(p))
        return tau - cap * sigma
    if kind == 0:
        return radius * ((t0 - theta) - (1.0 - slip) * (sin_t0 - math.sin(theta)))
    return _node(theta, radius, t0, tm, tr, slip, tan_a, cap, step, sin_t0, p)[4]


@_inline
def _integrands(wk, sigma, tx, ty, sin_th, cos_th):
    """``wk`` × :func:`terramech.wheel.stress.force_integrands` (thrust, compaction, Fz, torque, lateral)."""
    return wk * tx * cos_th, wk * sigma * sin_th, wk * (sigma * cos_th + tx * sin_th), wk * tx, wk * ty * cos_th


@_inline
def _scan_kinks(jx, sw_cap, prev_jx, prev_cap, prev_theta, theta, found, n_k):
    """Record the sign changes of the two switches between the previous sample and θ in ``found`` (rows
    [θ before, θ, kind, switch before, switch at θ]); returns the new count."""
    for kind in range(2):
        now, before = (jx, prev_jx) if kind == 0 else (sw_cap, prev_cap)
        if _sign(now) * _sign(before) < 0.0 and n_k < found.shape[0]:
            found[n_k, 0], found[n_k, 1], found[n_k, 2] = prev_theta, theta, kind
            found[n_k, 3], found[n_k, 4] = before, now
            n_k += 1
    return n_k


# ------------------------------------------------------------------ vector node pass (LSA, segment plates)
# Polynomials instead of libm calls, so that LLVM vectorises the node loop (numba's SVML vector maths is not
# available): Taylor series, truncated where the next term is below 1e-17 on the ranges the fast path admits
# (:func:`_fast_constants` checks them per interval; elsewhere the scalar :func:`_node` runs).
_SIN = tuple((-1.0) ** k / math.factorial(2 * k + 1) for k in range(12))  # x, x³, …, x²³: |x| <= π/2
_COS = tuple((-1.0) ** k / math.factorial(2 * k) for k in range(13))  # 1, x², …, x²⁴
_EXPM1 = tuple((-1.0) ** (k + 1) / math.factorial(k + 1) for k in range(12))  # expm1(−v), 0 <= v <= 40/256
_LOG = tuple(2.0 / (2 * k + 1) for k in range(16))  # ln x = 2 atanh(y), y = (x − 1)/(x + 1), |y| <= 0.35
_ATAN = tuple((-1.0) ** k / (2 * k + 1) for k in range(8))  # atan x = π/2 − atan(y), y = 1/x <= 1/VECTOR_ATAN
EXP_DOUBLINGS = 8  # expm1(−u) from expm1(−u/256) by expm1(2x) = expm1(x)·(expm1(x) + 2) (kernel7)
EXP_CLAMP = 40.0  # e^(−40) = 4e-18: expm1(−u) = −1 to rounding above
LOG_Y_MAX = 0.35  # |y| of the ln-series (truncation |y|³²/33 < 1e-16)
VECTOR_ATAN = 10.0  # smallest depth ratio of the vector pass' atan series (truncation y¹⁷/17 < 1e-18)
LANES = 4  # the node buffer is padded to a multiple of this (the vector width LLVM compiles the loop to)
NODE_COLS = 7  # the five weighted force integrands, jx, τ_soil − μσ


@_inline
def _b8(c0, c1, c2, c3, c4, c5, c6, c7, y, y2, y4):
    """c0 + c1·y + … + c7·y⁷ by Estrin's scheme: a dependency chain of three multiply-adds instead of Horner's
    seven, so that the vector node loop is not bound by the latency of its series (kernel6)."""
    return (c0 + c1 * y + (c2 + c3 * y) * y2) + (c4 + c5 * y + (c6 + c7 * y) * y2) * y4


@_inline
def _powers(y):
    """(y, y², y⁴, y⁸, y¹⁶): the powers the series in Estrin's form (:func:`_b8`) take."""
    y2 = y * y
    y4 = y2 * y2
    y8 = y4 * y4
    return y, y2, y4, y8, y8 * y8


@_inline
def poly_sin(x):
    """sin x for |x| <= π/2 (Taylor to x²³: error < 2e-18)."""
    y, y2, y4, y8, _ = _powers(x * x)
    c = _SIN
    return x * (_b8(c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], y, y2, y4)
                + (c[8] + c[9] * y + (c[10] + c[11] * y) * y2) * y8)


@_inline
def poly_cos(x):
    """cos x for |x| <= π/2 (Taylor to x²⁴: error < 1e-19)."""
    y, y2, y4, y8, _ = _powers(x * x)
    c = _COS
    return _b8(c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], y, y2, y4) \
        + (c[8] + c[9] * y + (c[10] + c[11] * y) * y2 + c[12] * y4) * y8


@_inline
def poly_expm1_neg(u):
    """expm1(−u) for u >= 0 (clamped at EXP_CLAMP): m = expm1(−u/256) by its Taylor series (to v¹², truncation
    < 3e-18 relative), then EXP_DOUBLINGS doublings expm1(2x) = m·(m + 2), which keep the relative error (no
    cancellation: m + 2 >= 1), a few ulp.  kernel7: one series and eight multiply-adds instead of kernel5's two
    series (e^(−u/64) and expm1(−u), 17 + 15 terms), six squarings and a select; no branch (relative error
    < 2e-15 on the test's range)."""
    v = min(u, EXP_CLAMP) * (1.0 / 256.0)
    v1, v2, v4, v8, _ = _powers(v)
    f = _EXPM1
    m = v * (_b8(f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], v1, v2, v4)
             + (f[8] + f[9] * v1 + (f[10] + f[11] * v1) * v2) * v8)
    for _ in range(EXP_DOUBLINGS):
        m = m * (m + 2.0)
    return m


@_inline
def poly_log(x):
    """ln x for |x − 1|/(x + 1) <= LOG_Y_MAX (atanh series to y³¹)."""
    y = (x - 1.0) / (x + 1.0)
    z, z2, z4, z8, _ = _powers(y * y)
    c = _LOG
    return y * (_b8(c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], z, z2, z4)
                + _b8(c[8], c[9], c[10], c[11], c[12], c[13], c[14], c[15], z, z2, z4) * z8)


@_inline
def poly_atan_large(y):
    """atan(1/y) for 0 < y <= 1/VECTOR_ATAN: π/2 − (y − y³/3 + … − y¹⁵/15) (atan_large to rounding)."""
    z, z2, z4, _, _ = _powers(y * y)
    c = _ATAN
    return _HALF_PI - y * _b8(c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], z, z2, z4)


@_inline
def _fast_constants(lo, hi, radius, t0, z, sin_half_step, p):
    """Whether the vector pass may run on [lo, hi] (θ [rad]), and its constants (ln(L/(R·sin(Δ/2)·c)), 1/c).

    It reproduces :func:`_node` for the LSA law with ``segment`` plates where, on the whole interval, the plate
    ratio B/L is below SMALL_RATIO (the series branch of :func:`rigid_plate_factor`), the depth ratios are above
    VECTOR_ATAN (:func:`poly_atan_large`), and cos θ/c stays within the ln-series' range, c = √(cos_min·cos_max).
    """
    if p[P_LAW] != 0.0 or p[P_PLATE] != 0.0 or not hi > lo:
        return False, 0.0, 0.0
    c_max = 1.0 if lo <= 0.0 <= hi else math.cos(min(abs(lo), abs(hi)))
    c_min = math.cos(max(abs(lo), abs(hi)))
    if not c_min > 0.0:
        return False, 0.0, 0.0
    c_mid = math.sqrt(c_min * c_max)
    y = (c_max - c_mid) / (c_max + c_mid)
    b_max = 2.0 * radius * c_max * sin_half_step
    k = P_LAWPAR
    depth = (p[k + 6] - z) / b_max  # local sinkage <= z
    ok = (y <= LOG_Y_MAX and b_max < SMALL_RATIO * p[P_WIDTH] and b_max > 0.0
          and min(_HALF_PI, 1.0 / p[k + 7]) * depth > VECTOR_ATAN)
    return ok, math.log(p[P_WIDTH] / (radius * sin_half_step * c_mid)), 1.0 / c_mid


@_inline
def _fast_params(p):
    """The soil constants :func:`_fast_stresses` takes: (k_c, k_cr, k_z, k_zr, k_b, 1/k_el, H, A0 of the LSA law,
    1/width, 1/K_x, 1/K_y, c, tan φ)."""
    k = P_LAWPAR
    return (p[k], p[k + 1], p[k + 2], p[k + 3], p[k + 4], 1.0 / p[k + 5], p[k + 6], p[k + 7], 1.0 / p[P_WIDTH],
            1.0 / p[P_KX], 1.0 / p[P_KY], p[P_C], p[P_TANPHI])


@_inline
def _fast_stresses(theta, front, radius, t0, tr, rear_q, slip, tan_a, sin_half_step, s0, sin_t0, ln_const,
                   inv_cmid, c):
    """σ, the soil's shear strength τ_soil (before the friction cap), ux, uy, u = |(ux, uy)|, jx, sin θ, cos θ at θ
    by :func:`_node`'s formulas with polynomial sin, cos, ln, expm1 and atan (no libm call, no branch): the
    vector pass's node (:func:`_nodes_fast`) and its scalar switch (:func:`_switch`, kernel8).  ``front``: θ in
    [θM, θ0]; ``rear_q`` = (θ0 − θM)/(θM − θr); ``c``: :func:`_fast_params`."""
    k_c, k_cr, k_z, k_zr, k_b, inv_kel, h, a0, inv_width, inv_kx, inv_ky, c_soil, tan_phi = c
    two_r = 2.0 * radius
    sin_th, cos_th = poly_sin(theta), poly_cos(theta)
    if front:
        half = sin_th * sin_th / (2.0 * (1.0 + cos_th))
    else:
        sh = poly_sin(0.5 * (t0 - (theta - tr) * rear_q))
        half = sh * sh
    z = max(two_r * (s0 - half), 0.0)
    b = two_r * cos_th * sin_half_step  # segment_plate: B < L = width (checked)
    ratio = b * inv_width
    bi = (k_c + k_cr * ratio) + (k_z + k_zr * ratio) * z + (k_b - 0.4 * k_b * ratio) * b
    y = b / (h - z)  # 1/depth ratio
    a1, a2 = poly_atan_large(y * (1.0 / _HALF_PI)), poly_atan_large(y * a0)
    r2 = ratio * ratio  # rigid_plate_factor's series, ln(2/r) = ln(L/(R sin(Δ/2) c)) − ln(cos θ/c)
    factor = 1.0 + (ln_const - poly_log(cos_th * inv_cmid)) + r2 * (1.0 / 12.0 - r2 * (3.0 / 160.0 - r2 * (
        5.0 / 672.0)))
    ez = z * inv_kel
    sigma = _HALF_PI * ez * bi / (a1 * ez + a2 * (factor * b) * bi)
    jx = radius * ((t0 - theta) - (1.0 - slip) * (sin_t0 - sin_th))
    jy = radius * (1.0 - slip) * (t0 - theta) * tan_a
    ux, uy = jx * inv_kx, jy * inv_ky
    u = math.sqrt(ux * ux + uy * uy)
    tau = (c_soil + sigma * tan_phi) * -poly_expm1_neg(u)
    return sigma, tau, ux, uy, u, jx, sin_th, cos_th


@_njit_vector
def _nodes_fast(th, wt, o, m, front, radius, t0, tm, tr, slip, tan_a, cap, sin_half_step, s0, sin_t0, ln_const,
                inv_cmid, p):
    """:func:`_eval_nodes` for the LSA law with ``segment`` plates (where :func:`_fast_constants` admits it):
    :func:`_node`'s formulas with polynomial sin, cos, ln and expm1 and no branch per node, so that the loop is
    vectorised.  ``front``: the interval [θM, θ0] (else [θr, θM]).  Returns the sums of the five weighted
    integrands over the m nodes (kernel8: accumulated in the vectorised loop, a reduction LLVM may reorder)."""
    c = _fast_params(p)
    span = tm - tr
    rear_q = (t0 - tm) / (span if span > 0.0 else 1.0)
    capped = cap >= 0.0
    s_0 = s_1 = s_2 = s_3 = s_4 = 0.0
    for j in range(m):
        sigma, tau, ux, uy, u, jx, sin_th, cos_th = _fast_stresses(th[j], front, radius, t0, tr, rear_q, slip, tan_a,
                                                                   sin_half_step, s0, sin_t0, ln_const, inv_cmid, c)
        limit = cap * sigma
        sw_cap = tau - limit if capped else 1.0
        tau = min(tau, limit) if capped else tau
        per_u = tau / u if u > 0.0 else 0.0
        f_0, f_1, f_2, f_3, f_4 = _integrands(wt[j], sigma, per_u * ux, per_u * uy, sin_th, cos_th)
        o[0, j], o[1, j], o[2, j], o[3, j], o[4, j] = f_0, f_1, f_2, f_3, f_4
        s_0 += f_0
        s_1 += f_1
        s_2 += f_2
        s_3 += f_3
        s_4 += f_4
        o[5, j], o[6, j] = jx, sw_cap
    return s_0, s_1, s_2, s_3, s_4


@_inline
def _eval_nodes(th, wt, o, m, fast, front, radius, t0, tm, tr, slip, tan_a, cap, step, sin_t0, p):
    """The nodes θ = th[0:m] with weights wt[0:m] into the node buffer ``o``: rows 0–4 the weighted force
    integrands (:func:`_integrands` of :func:`_node`), 5 and 6 the kink switches jx and τ_soil − μσ.  The vector
    pass where ``fast`` = (admitted, ln constant, 1/c) of :func:`_fast_constants` admits it (th, wt padded to a
    multiple of LANES), else the scalar node.  Returns the sums of the five weighted integrands over the nodes
    (kernel8: summed in the node loop; the padding and the end samples have weight 0)."""
    if fast[0]:
        m_pad = (m + LANES - 1) // LANES * LANES
        for j in range(m, m_pad):
            th[j], wt[j] = th[m - 1], 0.0
        return _nodes_fast(th, wt, o, m_pad, front, radius, t0, tm, tr, slip, tan_a, cap, step[0], step[1], sin_t0,
                           fast[1], fast[2], p)
    s_0 = s_1 = s_2 = s_3 = s_4 = 0.0
    for j in range(m):
        sigma, tx, ty, jx, sw_cap, sin_th, cos_th = _node(th[j], radius, t0, tm, tr, slip, tan_a, cap, step, sin_t0,
                                                          p)
        f_0, f_1, f_2, f_3, f_4 = _integrands(wt[j], sigma, tx, ty, sin_th, cos_th)
        o[0, j], o[1, j], o[2, j], o[3, j], o[4, j] = f_0, f_1, f_2, f_3, f_4
        s_0 += f_0
        s_1 += f_1
        s_2 += f_2
        s_3 += f_3
        s_4 += f_4
        o[5, j], o[6, j] = jx, sw_cap
    return s_0, s_1, s_2, s_3, s_4


@_njit
def node_capacity(n_rule, n_panel):
    """Entries of the node buffer: a rule and its lo end sample, or the pieces of one split panel (at most
    KINK_MAX kinks in it), padded to LANES."""
    m = max(n_rule + 1, (KINK_MAX + 1) * n_panel)
    return (m + LANES - 1) // LANES * LANES


#: Kink tracking: per surface (2), interval (2) and switch kind (2), the first kink's position (fraction of its
#: interval) at the last three operating points that had one there: [count, x, slip, x before, slip before,
#: x before that, slip before that] (kernel7: three, for the quadratic hint).
TRACK_FIELDS = 7
TRACK_SIZE = 2 * 2 * 2 * TRACK_FIELDS


@_njit
def node_buffers(scratch, n_rule, n_panel):
    """Views of the scratch array (:func:`scratch_for`) after its first SCRATCH_ROWS + n_rule rows: the node
    angles θ, weights, the NODE_COLS × width outputs, and the kink track (TRACK_SIZE), one row each (plain row
    slices: a reshape of a flat view, as before kernel6, cost ~0.25 µs per surface)."""
    b = SCRATCH_ROWS + n_rule
    return scratch[b], scratch[b + 1], scratch[b + 2:b + 2 + NODE_COLS], scratch[b + 2 + NODE_COLS]


@_njit
def scratch_rows(n_rule, n_panel):
    """Rows of the scratch array for a rule of n_rule nodes, panels of at most n_panel nodes: the work rows,
    one per rule node (the per-panel sums of a split panel), θ, weights, NODE_COLS outputs, the kink track."""
    return SCRATCH_ROWS + n_rule + 3 + NODE_COLS


@_njit
def scratch_width(n_rule, n_panel):
    """Columns of the scratch array: the node capacity, at least TRACK_SIZE and 5."""
    return max(node_capacity(n_rule, n_panel), TRACK_SIZE, 5)


KINK_HINT_SLIP = 1e-3  # slip difference of the last two tracked points below which the hint is not extrapolated


@_inline
def _kink_hint(track, base, slip):
    """Predicted position (fraction of the interval) of the first kink of a kind: the tracked positions
    extrapolated in slip, quadratically through the last three (kernel7; linearly through two, as before, where
    the third is missing or its slip within KINK_HINT_SLIP of the next), or the last one; −1 without a tracked
    kink."""
    count = track[base]
    if count < 1.0:
        return -1.0
    x1, i1, x0, i0 = track[base + 1], track[base + 2], track[base + 3], track[base + 4]
    if count < 2.0 or abs(i1 - i0) < KINK_HINT_SLIP:
        return x1
    linear = x1 + (x1 - x0) * (slip - i1) / (i1 - i0)
    xm, im = track[base + 5], track[base + 6]
    if count < 3.0 or abs(i0 - im) < KINK_HINT_SLIP or abs(i1 - im) < KINK_HINT_SLIP:
        return linear
    d1 = (x1 - x0) / (i1 - i0)  # Newton's divided differences
    d2 = (d1 - (x0 - xm) / (i0 - im)) / (i1 - im)
    return linear + d2 * (slip - i1) * (slip - i0)


KINK_HINT_STEP = 1e-4  # second probe of a hinted kink search: this fraction of its distance from the graded end
KINK_HINT_ITER = 8
KINK_SECANT_SAFETY = 0.1  # a secant iterate is taken when its estimated error is below this fraction of KINK_RTOL


@_inline
def _hinted_kink(kind, c, a, fa, b, fb, end, tol_floor, radius, t0, tm, tr, slip, tan_a, cap, step, sin_t0, p,
                 fast):
    """Kink (sign change of switch ``kind``) in [a, b] from a predicted position c: secant iterations from c and
    a probe KINK_HINT_STEP·|c − end| beyond it, kept inside the shrinking bracket (a regula falsi step where the
    secant leaves it); converged when a step is below KINK_RTOL·|θ − end| (superlinear: the error is then far
    below it), or when the error estimated from the last steps is below KINK_SECANT_SAFETY of that (kernel6).
    Returns (θ, True), or (b, False) if it did not converge (the caller runs Illinois on [a, b])."""
    b_given = b
    x0 = c
    f0 = _switch(kind, x0, radius, t0, tm, tr, slip, tan_a, cap, step, sin_t0, p, fast)
    if f0 == 0.0:
        return x0, True
    if _sign(f0) == _sign(fa):
        a, fa = x0, f0
    else:
        b, fb = x0, f0
    h = KINK_HINT_STEP * abs(x0 - end)
    x1 = x0 + h if b > x0 else x0 - h  # toward the side that holds the sign change
    x1 = min(max(x1, a), b)
    xm = math.nan  # the iterate before x0 (none yet)
    for _ in range(KINK_HINT_ITER):
        f1 = _switch(kind, x1, radius, t0, tm, tr, slip, tan_a, cap, step, sin_t0, p, fast)
        if f1 == 0.0:
            return x1, True
        if _sign(f1) == _sign(fa):
            a, fa = x1, f1
        else:
            b, fb = x1, f1
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0) if f1 != f0 else 0.5 * (a + b)
        if not a < x2 < b:
            x2 = b - fb * (b - a) / (fb - fa)
        tol = max(KINK_RTOL * abs(x2 - end), tol_floor)
        step_now = abs(x2 - x1)
        if step_now <= tol:
            return x2, True
        # superlinear convergence (kernel6): e_new = K·e1·e0 with K from the last step, ≈ step²/|x1 − xm|;
        # accepted at a tenth of the tolerance without evaluating the switch there (one evaluation fewer)
        if step_now * step_now <= KINK_SECANT_SAFETY * tol * abs(x1 - xm) and step_now < abs(x1 - x0):
            return x2, True
        xm, x0, f0, x1 = x0, x1, f1, x2
    return b_given, False


@_inline
def _track(track, base, x, slip):
    """Record the first kink of a kind at this operating point (x < 0: none)."""
    if x < 0.0:
        track[base] = 0.0
        return
    count = track[base]
    if count >= 1.0 and track[base + 2] != slip:
        track[base + 5], track[base + 6] = track[base + 3], track[base + 4]
        track[base + 3], track[base + 4] = track[base + 1], track[base + 2]
        track[base] = min(count + 1.0, 3.0)
    elif count < 1.0:
        track[base] = 1.0
    track[base + 1], track[base + 2] = x, slip


_EXP = tuple(1.0 / math.factorial(k) for k in range(18))  # e^y, 0 <= y <= EXP_U_MAX / 16
EXP_U_SQUARINGS = 4  # e^u = (e^(u/16))^16
EXP_U_MAX = 8.0  # largest u of a sinh panel: asinh(σ/SINH_SCALE) = asinh(500) = 6.9 (truncation y¹⁸/18! < 1e-18)


@_inline
def poly_exp(u):
    """e^u for 0 <= u <= EXP_U_MAX: (Taylor series of e^(u/16) to y¹⁷)^16 (relative error a few 1e-15)."""
    y1, y2, y4, y8, y16 = _powers(u * (1.0 / 16.0))
    c = _EXP
    e = _b8(c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], y1, y2, y4) \
        + _b8(c[8], c[9], c[10], c[11], c[12], c[13], c[14], c[15], y1, y2, y4) * y8 + (c[16] + c[17] * y1) * y16
    for _ in range(EXP_U_SQUARINGS):
        e = e * e
    return e


@_njit_vector
def _sinh_map(th, wt, m, end, signed_scale):
    """The pieces of a split sinh panel (kernel._sinh_nodes): u in th[0:m] and the Gauss weights in u in
    wt[0:m] become θ = end + signed_scale·sinh(u) and the weights |signed_scale|·cosh(u)·w (signed_scale =
    ∓ interval length × SINH_SCALE·…).  One vectorised pass with :func:`poly_exp` instead of one libm exp per node
    (kernel7)."""
    mag = abs(signed_scale)
    for j in range(m):
        e = poly_exp(th[j])
        inv = 1.0 / e
        th[j] = end + signed_scale * (0.5 * (e - inv))
        wt[j] = wt[j] * (mag * (0.5 * (e + inv)))


@_inline
def _interval(lo, hi, toward_hi, radius, t0, tm, tr, slip, tan_a, cap, step, sin_t0, p, x, w, panels, sums,
              work, contrib, nodes, slot, hi_jx, hi_cap):
    """Integrals over [lo, hi] into ``sums`` (``kernel._interval``): graded rule, and the Gauss panels that
    contain a kink replaced by Gauss rules of the same order on their pieces.  ``work`` (2·KINK_MAX+1, 5) and
    ``contrib`` (>= panels, 5) are scratch: the scan's sum per panel, so that a split panel's is taken off;
    ``nodes`` = (θ, weights, outputs) of :func:`node_buffers`.  The rule's nodes and the interval's ends (the
    switches are sampled there too, except at θ0, the hi end of the front interval, where both vanish:
    kernel._kinks) are evaluated in one pass of :func:`_eval_nodes`.

    A kink is located by Illinois iterations from the scan's bracket, to KINK_RTOL of its distance from the
    graded end (as ``kernel._kinks``); the first of each kind starts instead from its position predicted by the
    track (``nodes[3]`` at ``slot``: the previous operating points', :func:`_kink_hint`), by
    :func:`_hinted_kink` (about three switch evaluations instead of seven to nine).  The rear interval's switches
    at θM come from the front interval's end sample (``hi_jx``, ``hi_cap``: the front interval runs first);
    returns the switches at ``lo``."""
    th, wt, o, track = nodes
    length = hi - lo
    n = x.shape[0]
    found = work[:2 * KINK_MAX]
    z = 2.0 * radius * step[1]  # the circle's sinkage, R(1 − cos θ0)
    fast = _fast_constants(lo, hi, radius, t0, z, step[0], p)
    for kk in range(n):
        th[kk] = lo + length * x[kk] if toward_hi else hi - length * x[kk]
        wt[kk] = length * w[kk]
    th[n], wt[n] = lo, 0.0
    sums[0], sums[1], sums[2], sums[3], sums[4] = _eval_nodes(th, wt, o, n + 1, fast, toward_hi, radius, t0, tm, tr,
                                                              slip, tan_a, cap, step, sin_t0, p)
    n_k = 0
    lo_jx, lo_cap = o[5, n], o[6, n]
    prev_jx, prev_cap, prev_theta = lo_jx, lo_cap, lo
    for j in range(n + (0 if toward_hi else 1)):  # θ ascending in both orientations; then θ = hi (rear)
        if j < n:
            kk = j if toward_hi else n - 1 - j
            jx, sw_cap, theta = o[5, kk], o[6, kk], th[kk]
        else:
            jx, sw_cap, theta = hi_jx, hi_cap, hi
        if (jx > 0.0) != (prev_jx > 0.0) or (sw_cap > 0.0) != (prev_cap > 0.0):
            n_k = _scan_kinks(jx, sw_cap, prev_jx, prev_cap, prev_theta, theta, found, n_k)
        prev_jx, prev_cap, prev_theta = jx, sw_cap, theta
    hinted_0 = hinted_1 = False  # the first kink of each kind takes the track's hint
    x_first_0 = x_first_1 = -1.0
    end = hi if toward_hi else lo  # the graded end (s = 0)
    tol_floor = KINK_FLOOR * length
    for j in range(n_k):  # Illinois on the switch function (kernel._kinks), from the scan's values
        a, b, kind = found[j, 0], found[j, 1], int(found[j, 2])
        fa, fb = found[j, 3], found[j, 4]
        located = False
        first = not (hinted_1 if kind == 1 else hinted_0)
        if first:
            if kind == 1:
                hinted_1 = True
            else:
                hinted_0 = True
            hint = _kink_hint(track, slot + kind * TRACK_FIELDS, slip)
            c = lo + length * hint
            if hint >= 0.0 and a < c < b:
                b, located = _hinted_kink(kind, c, a, fa, b, fb, end, tol_floor, radius, t0, tm, tr, slip, tan_a,
                                          cap, step, sin_t0, p, fast)
        for _ in range(0 if located else KINK_ITER):  # (a hinted search that did not converge: from its bracket)
            c = b - fb * (b - a) / (fb - fa)
            fc = _switch(kind, c, radius, t0, tm, tr, slip, tan_a, cap, step, sin_t0, p, fast)
            if _sign(fc) == _sign(fb):
                fa = 0.5 * fa
            else:
                a, fa = b, fb
            b, fb = c, fc
            if abs(b - a) <= max(KINK_RTOL * abs(b - end), tol_floor) or fc == 0.0:
                break
        found[j, 0] = b
        if first:
            if kind == 1:
                x_first_1 = (b - lo) / length
            else:
                x_first_0 = (b - lo) / length
    _track(track, slot, x_first_0, slip)
    _track(track, slot + TRACK_FIELDS, x_first_1, slip)
    if n_k == 0:
        return lo_jx, lo_cap
    for j in range(1, n_k):  # sort the kinks in θ and keep the first KINK_MAX (as the NumPy back-end)
        v = found[j, 0]
        m = j - 1
        while m >= 0 and found[m, 0] > v:
            found[m + 1, 0] = found[m, 0]
            m -= 1
        found[m + 1, 0] = v
    n_k = min(n_k, KINK_MAX)
    for j in range(n_k):  # panel of each kink
        xk = (found[j, 0] - lo) / length if toward_hi else (hi - found[j, 0]) / length
        q = 0
        while q + 1 < panels.shape[0] and panels[q + 1, 0] <= xk:
            q += 1
        found[j, 1] = q
        if j == 0 or int(found[j - 1, 1]) != q:  # the panel's scan sum, before the pieces overwrite the buffer
            first, size = int(panels[q, 2]), int(panels[q, 3])
            for k in range(5):
                total = 0.0
                for kk in range(first, first + size):
                    total += o[k, kk]
                contrib[q, k] = total
    n_max = (panels.shape[1] - 5) // 2
    j = 0
    while j < n_k:  # one group of kinks per panel: its pieces' nodes in one pass of _eval_nodes
        q = int(found[j, 1])
        j_end = j
        while j_end + 1 < n_k and int(found[j_end + 1, 1]) == q:
            j_end += 1
        x_lo, x_hi, size = panels[q, 0], panels[q, 1], int(panels[q, 3])
        for k in range(5):  # drop the panel's scan contribution
            sums[k] -= contrib[q, k]
        p_lo = lo + length * x_lo if toward_hi else hi - length * x_hi
        p_hi = lo + length * x_hi if toward_hi else hi - length * x_lo
        scale = panels[q, 4 + 2 * n_max]  # > 0: a sinh panel (kernel._sinh_nodes)
        left = p_lo
        m_nodes = 0
        u_a = u_b = 0.0
        if scale > 0.0:
            u_a = math.asinh(abs(p_lo - end) / length / scale)
        for m in range(j, j_end + 2):
            right = found[m, 0] if m <= j_end else p_hi
            piece = right - left
            g, order = q, size
            if scale > 0.0:
                u_b = math.asinh(abs(right - end) / length / scale)
                order = SINH_THIN_NODES if max(u_a, u_b) <= SINH_THIN_U else size  # kernel._piece_orders
                g = panels.shape[0] - n_max + order - 1  # the Gauss rows of kernel.Rule.panels
            for i in range(order):
                if scale > 0.0:  # u and the Gauss weight in u; mapped to θ by _sinh_map below
                    th[m_nodes] = u_b + (u_a - u_b) * panels[g, 4 + i]
                    wt[m_nodes] = abs(u_a - u_b) * panels[g, 4 + n_max + i]
                else:
                    th[m_nodes] = left + piece * panels[g, 4 + i]
                    wt[m_nodes] = piece * panels[g, 4 + n_max + i]
                m_nodes += 1
            left = right
            if scale > 0.0:
                u_a = u_b
        if scale > 0.0:
            _sinh_map(th, wt, m_nodes, end, -length * scale if toward_hi else length * scale)
        piece_sums = _eval_nodes(th, wt, o, m_nodes, fast, toward_hi, radius, t0, tm, tr, slip, tan_a, cap, step,
                                 sin_t0, p)
        for k in range(5):
            sums[k] += piece_sums[k]
        j = j_end + 1
    return lo_jx, lo_cap


@_njit
def contact_angles(z, radius, slip, p):
    """(θ0, θM, θr) of a rigid circle sunk z at slip i (:func:`terramech.wheel.solver.contact_angles`)."""
    t0 = contact_angle(z, radius)
    return t0, (p[P_A0] + p[P_A1] * slip) * t0, -contact_angle(p[P_KR] * z, radius)


@_njit
def outer_angles(radius, z_outer, slip, p):
    """The angles :func:`wheel_forces` reports: those of the wheel's first (outer) surface."""
    q = P_PARTS
    z, _ = surface_contact(z_outer, p[q + 2], p[q + 3], p[q + 4], p[q + 5])
    return contact_angles(z, radius - p[q + 1], slip, p)


@_inline
def surface(radius, z, slip, alpha, cap, p, x, w, panels, acc, scratch, part=0):
    """The five force integrals of one rigid circle into ``acc`` (``kernel.surface_forces_numpy``).

    ``scratch``: the work array of :func:`scratch_for`.  Returns (θ0, θM, θr).
    """
    t0, tm, tr = contact_angles(z, radius, slip, p)
    for k in range(5):
        acc[k] = 0.0
    if z <= 0.0:
        return t0, tm, tr
    # kernel8: sin²(θ0/2) = q and sin θ0 = 2·√(q(1 − q)) for θ0 = 2·asin(√q) (contact_angle's q), no tan(0): three
    # libm calls fewer per surface
    q = min(max(z / (2.0 * radius), 0.0), 0.5)
    sin_t0, tan_a = 2.0 * math.sqrt(q * (1.0 - q)), (0.0 if alpha == 0.0 else math.tan(alpha))
    patch = 0.0 if p[P_PLATE] == 0.0 else radius * (sin_t0 - math.sin(tr))  # (segment plates need no patch)
    step = (math.sin(0.5 * (t0 - tr) / p[P_SEGMENTS]), q, patch)
    sums = scratch[2 * KINK_MAX + 1]
    work = scratch[:2 * KINK_MAX + 1]
    contrib = scratch[SCRATCH_ROWS:]
    nodes = node_buffers(scratch, x.shape[0], (panels.shape[1] - 5) // 2)
    m_jx = m_cap = 0.0  # the switches at θM: sampled by the front interval (its lo end), used by the rear one
    for zone in range(1, -1, -1):
        lo, hi = (tr, tm) if zone == 0 else (tm, t0)
        m_jx, m_cap = _interval(lo, hi, zone == 1, radius, t0, tm, tr, slip, tan_a, cap, step, sin_t0, p, x, w,
                                panels, sums, work, contrib, nodes, (2 * part + zone) * 2 * TRACK_FIELDS, m_jx, m_cap)
        for k in range(5):
            acc[k] += sums[k]
    rb = radius * p[P_WIDTH]
    for k in range(5):
        acc[k] *= rb
    acc[3] *= radius
    return t0, tm, tr


@_njit
def surface_contact(z_outer, z_off, cap, fill, unfilled):
    """:func:`terramech.wheel.treads.surface_contact` on one point, parameters as :func:`part_parameters`.

    Returns (sinkage [m], friction cap μ, < 0: none).
    """
    z = max(z_outer - z_off, 0.0)
    if fill > 0.0 and not z_outer > fill:  # voids not filled (treads.Surface.fill_depth)
        if unfilled < -1.5:
            z = 0.0
        cap = unfilled if unfilled >= 0.0 else -1.0
    return z, cap


@_njit
def wheel_forces(radius, z_outer, slip, alpha, p, x, w, panels, acc, scratch):
    """Weighted sum over the surfaces (``kernel._combine_numpy``) into ``acc[0:5]``; angles of the outer one."""
    tmp = scratch[2 * KINK_MAX + 2]
    for k in range(5):
        acc[k] = 0.0
    t0 = tm = tr = 0.0
    for part in range(int(p[P_NPARTS])):
        q = P_PARTS + PART_SIZE * part
        weight, r_off, z_off, cap, fill, unfilled = p[q], p[q + 1], p[q + 2], p[q + 3], p[q + 4], p[q + 5]
        z, cap = surface_contact(z_outer, z_off, cap, fill, unfilled)
        a, b, c = surface(radius - r_off, z, slip, alpha, cap, p, x, w, panels, tmp, scratch, part)
        if part == 0:
            t0, tm, tr = a, b, c
        for k in range(5):
            acc[k] += weight * tmp[k]
    return t0, tm, tr


# ----------------------------------------------------------------------------------------------- roots
@_njit
def _static_residual(u, load, deflection, p, x, w):
    z = math.exp(u)
    return math.log(static_force(z, substitute(p[P_RADIUS], deflection, z), p, x, w)) - math.log(load)


@_njit
def _dynamic_residual(u, load, radius, slip, alpha, p, x, w, panels, acc, scratch):
    wheel_forces(radius, math.exp(u), slip, alpha, p, x, w, panels, acc, scratch)
    return math.log(acc[2]) - math.log(load)


@_njit
def _secant(kind, load, deflection, radius, slip, alpha, guess, slope0, p, x, w, panels, acc, scratch):
    """Safeguarded secant on ln F(ln z) in [z_floor, z_cap] (``kernel.solve_sinkage`` for one point).

    ``kind`` 0: static force, 1: dynamic vertical force.  Returns (z, ln F(z) − ln W, the last secant slope
    d ln F/d ln z or ``slope0``), z = −1 without convergence.  The last evaluation is at the returned z (kind 1:
    ``acc`` holds the wheel forces there).
    """
    lo = math.log(_Z_FLOOR * p[P_RADIUS])
    hi = math.log(p[P_ZCAP])
    tol = math.log1p(ROOT_RTOL if kind == 0 else DYNAMIC_ROOT_RTOL)
    u = min(max(math.log(guess), lo), hi)
    u_prev = g_prev = math.nan
    width_before = hi - lo
    for it in range(100):
        if kind == 0:
            g = _static_residual(u, load, deflection, p, x, w)
        else:
            g = _dynamic_residual(u, load, radius, slip, alpha, p, x, w, panels, acc, scratch)
        if g < 0.0:
            lo = u
        else:
            hi = u
        du, dg = u - u_prev, g - g_prev
        secant = math.isfinite(du) and du != 0.0 and dg * du > 0.0
        slope = dg / du if secant else slope0
        if abs(g) <= tol or hi - lo <= tol:
            if abs(g) > JUMP_TOL:  # the bracket collapsed onto a jump of F over W: no root
                return -1.0, g, slope
            return math.exp(u), g, slope
        new = u - g / slope
        bad = not (lo < new < hi)
        if it % 3 == 2:
            if hi - lo > 0.5 * width_before:
                bad = True
            width_before = hi - lo
        u_prev, g_prev = u, g
        u = 0.5 * (lo + hi) if bad else new
    return -1.0, 0.0, slope0


@_njit
def _table_guess(table, load):
    """``kernel.guess_from_table`` for one load: (start value [m], slope)."""
    lf = math.log(load)
    n = table.shape[1]
    ln_z, ln_f = table[0], table[1]
    k = np.searchsorted(ln_f, lf)
    m = min(max(k, 1), n - 2)
    x0, x1, x2 = ln_f[m - 1], ln_f[m], ln_f[m + 1]
    y0, y1, y2 = ln_z[m - 1], ln_z[m], ln_z[m + 1]
    d0, d1, d2 = lf - x0, lf - x1, lf - x2
    y = (y0 * d1 * d2 / ((x0 - x1) * (x0 - x2)) + y1 * d0 * d2 / ((x1 - x0) * (x1 - x2))
         + y2 * d0 * d1 / ((x2 - x0) * (x2 - x1)))
    dy = (y0 * (d1 + d2) / ((x0 - x1) * (x0 - x2)) + y1 * (d0 + d2) / ((x1 - x0) * (x1 - x2))
          + y2 * (d0 + d1) / ((x2 - x0) * (x2 - x1)))
    lin = (ln_z[1] - ln_z[0]) / (ln_f[1] - ln_f[0])
    if k == 0:
        y = ln_z[0] + d0 * lin
    if k == 0 or not dy > 0.0:
        dy = lin
    return math.exp(y), 1.0 / dy


@_njit
def table_sinkage(ztab, load):
    """``kernel.table_sinkage`` for one load: the static sinkage [m] of a ``kernel.static_table``; −1 outside its
    range or for an empty table."""
    if ztab.shape[0] == 0:
        return -1.0
    n_pan, degree, u0, h = int(ztab[0]), int(ztab[1]), ztab[2], ztab[3]
    xu = (math.log(load) - u0) / h
    if not (xu >= 0.0 and xu <= n_pan):
        return -1.0
    k = min(max(int(math.floor(xu)), 0), n_pan - 1)
    t = 2.0 * (xu - k) - 1.0
    base = TABLE_HEAD + k * (degree + 1)
    b1 = b2 = 0.0
    for j in range(degree, 0, -1):
        b1, b2 = 2.0 * t * b1 - b2 + ztab[base + j], b1
    return math.exp(t * b1 - b2 + ztab[base])


TABLE_HEAD = 4  # as kernel._TABLE_HEAD


# ------------------------------------------------------------------------------------------ one point
@_njit
def point(load, slip, alpha, z_static_known, guess, guess_load, dyn_guess, dyn_slope, p, x, w, panels, table,
          ztab, out, acc, scratch):
    """The whole kernel flow for one operating point, into ``out`` (columns :data:`OUT`).

    ``z_static_known > 0`` skips the static root (same load as the previous point); ``guess > 0`` warm-starts
    it: the static sinkage under ``guess_load`` (> 0; the neighbouring operating point's), scaled to this load with
    the table's slope, z·(W/W_guess)^(1/slope), or as given (``guess_load <= 0``).  Without a guess the start
    value comes from ``table`` (``kernel.guess_from_table``).  A load inside the range of ``ztab`` (a
    ``kernel.static_table``, or an empty array) takes its static sinkage, no root search, and the load as the
    static force.  Under ``vertical_balance="enforce"`` the dynamic sinkage search starts from ``dyn_guess`` [m]
    with the slope ``dyn_slope`` (d ln Fz/d ln z) where they are > 0 (warm start: the neighbouring operating
    points'), else from Eq 6.6 with slope 1.  ``out[status]`` is 0, or a FAIL_* code (the caller raises the
    error with the NumPy back-end's message).  Returns the dynamic search's last slope (0 under "thesis").
    """
    out[O_STATUS] = OK
    radius0 = p[P_RADIUS]
    deflection = load / p[P_STIFFNESS] if p[P_STIFFNESS] > 0.0 else 0.0
    z_cap = p[P_ZCAP]
    fz_static = 0.0
    z_tab = -1.0 if z_static_known > 0.0 else table_sinkage(ztab, load)
    if z_static_known > 0.0:
        z_s = z_static_known
    elif z_tab > 0.0:
        z_s, fz_static = z_tab, load
    else:
        top = math.exp(table[1, table.shape[1] - 1])
        if deflection > 0.0:
            top = static_force(z_cap, substitute(radius0, deflection, z_cap), p, x, w)
        if top < load:
            out[O_STATUS] = FAIL_STATIC
            return 0.0
        start, slope = _table_guess(table, load)
        if guess > 0.0:
            start = guess if guess_load <= 0.0 else guess * math.exp((math.log(load) - math.log(guess_load)) / slope)
        z_s, g_s, _ = _secant(0, load, deflection, radius0, slip, alpha, start, slope, p, x, w, panels, acc,
                              scratch)
        fz_static = math.exp(g_s + math.log(load))  # the static force at z_s, from the last root evaluation
        if z_s < 0.0:
            out[O_STATUS] = FAIL_CONVERGENCE
            return 0.0
    radius = substitute(radius0, deflection, z_s)
    dyn_last = 0.0
    if p[P_BALANCE] == 0.0:
        z_dyn = z_s * dynamic_factor(slip)
        if z_dyn > z_cap:
            out[O_STATUS] = FAIL_DIG_IN
            return 0.0
        t0, tm, tr = wheel_forces(radius, z_dyn, slip, alpha, p, x, w, panels, acc, scratch)
    else:  # Fz = W; the load-carrying check (Fz(z_cap) >= W) only where the search fails
        start = min(z_s * dynamic_factor(slip), z_cap) if not dyn_guess > 0.0 else min(dyn_guess, z_cap)
        z_dyn, _, dyn_last = _secant(1, load, deflection, radius, slip, alpha, start,
                                     dyn_slope if dyn_slope > 0.0 else 1.0, p, x, w, panels, acc, scratch)
        if z_dyn < 0.0:
            wheel_forces(radius, z_cap, slip, alpha, p, x, w, panels, acc, scratch)
            out[O_STATUS] = FAIL_ENFORCE if acc[2] < load else FAIL_CONVERGENCE
            return 0.0
        t0, tm, tr = outer_angles(radius, z_dyn, slip, p)  # acc: the forces of the search's last evaluation
    for k in range(5):
        out[k] = acc[k]
    out[O_T0], out[O_TM], out[O_TR] = t0, tm, tr
    out[O_ZDYN] = z_dyn
    out[O_BULL] = 0.0 if alpha == 0.0 else bulldozing(z_dyn, p[P_WIDTH], alpha, p[P_C], p[P_PHI], p[P_GAMMA])
    if z_static_known <= 0.0:
        out[O_FZS] = fz_static
    elif z_static_known != out[O_ZS] or out[O_RADIUS] != radius:
        out[O_FZS] = static_force(z_s, radius, p, x, w)
    out[O_ZS], out[O_RADIUS] = z_s, radius
    return dyn_last


@_njit
def at_sinkage(z, slip, alpha, deflection, p, x, w, panels, out, acc, scratch):
    """Forces at a given dynamic sinkage z [m] (no root search), into ``out`` (columns :data:`OUT`).

    The circle is the wheel's (a tyre's substitute circle R*(δ, z), δ the given deflection).  The static columns
    are left unchanged.
    """
    out[O_STATUS] = OK
    radius = substitute(p[P_RADIUS], deflection, z)
    t0, tm, tr = wheel_forces(radius, z, slip, alpha, p, x, w, panels, acc, scratch)
    for k in range(5):
        out[k] = acc[k]
    out[O_T0], out[O_TM], out[O_TR] = t0, tm, tr
    out[O_ZDYN], out[O_RADIUS] = z, radius
    out[O_BULL] = bulldozing(z, p[P_WIDTH], alpha, p[P_C], p[P_PHI], p[P_GAMMA])


@_njit_nrt
def batch(load, slip, alpha, guess, p, x, w, panels, table, ztab, out):
    """:func:`point` for every operating point; the static sinkage of equal consecutive loads is reused, and
    warm-starts the next search otherwise (unless ``guess`` gives start values; an empty array: none).  Under
    ``enforce`` the dynamic sinkage search of a point with the previous point's load and slip angle starts from
    the neighbours' sinkage, extrapolated linearly in (slip, ln z) from the two previous points, with the
    previous search's slope.  Allocates the work arrays and runs :func:`_batch_loop`."""
    n_panel = (panels.shape[1] - 5) // 2
    scratch = np.zeros((scratch_rows(x.shape[0], n_panel), scratch_width(x.shape[0], n_panel)))
    return _batch_loop(load, slip, alpha, guess, p, x, w, panels, table, ztab, out, np.zeros(5), scratch)


@_njit
def _batch_loop(load, slip, alpha, guess, p, x, w, panels, table, ztab, out, acc, scratch):
    """:func:`batch` after its allocations (compiled without the NRT, as everything below it: kernel7)."""
    prev_load, prev_z = -1.0, -1.0
    run = 0  # consecutive points of the same load and slip angle before this one
    dyn_slope = -1.0
    for k in range(load.shape[0]):
        same = k > 0 and load[k] == load[k - 1] and alpha[k] == alpha[k - 1]
        run = run + 1 if same else 0
        dyn_guess = -1.0
        if run >= 1 and p[P_BALANCE] != 0.0:  # (the start of the enforce search only)
            dyn_guess = out[k - 1, O_ZDYN]
            if run >= 2 and slip[k - 1] != slip[k - 2]:
                z1, z0 = out[k - 1, O_ZDYN], out[k - 2, O_ZDYN]
                dyn_guess = z1 * math.exp((math.log(z1) - math.log(z0)) * (slip[k] - slip[k - 1])
                                          / (slip[k - 1] - slip[k - 2]))
        elif run == 0:
            dyn_slope = -1.0
        known = prev_z if load[k] == prev_load else -1.0
        if known > 0.0:  # same static state as the previous row: point() keeps its static force
            out[k, O_ZS], out[k, O_RADIUS], out[k, O_FZS] = out[k - 1, O_ZS], out[k - 1, O_RADIUS], \
                out[k - 1, O_FZS]
        if guess.shape[0] > 0 and guess[k] > 0.0:  # (an empty guess: none; kernel7)
            start, start_load = guess[k], -1.0
        else:  # the neighbouring (previous) operating point's static sinkage
            start, start_load = prev_z, prev_load
        dyn_slope = point(load[k], slip[k], alpha[k], known, start, start_load, dyn_guess, dyn_slope, p, x, w,
                          panels, table, ztab, out[k], acc, scratch)
        if out[k, O_STATUS] != OK:
            return k
        prev_load, prev_z = load[k], out[k, O_ZS]
    return -1


O_STATUS, O_T0, O_TM, O_TR = O["status"], O["entry_angle"], O["max_stress_angle"], O["exit_angle"]
O_ZDYN, O_ZS, O_RADIUS, O_BULL, O_FZS = (O["dynamic_sinkage"], O["static_sinkage"], O["substitute_radius"],
                                         O["lateral_force_bulldozing"], O["static_vertical_force"])

#: Columns of :func:`curve`'s output: :data:`OUT` (status included, where :func:`point` writes it), then the
#: WheelResult columns the Python side used to compute (kernel8), so that every result array is a view of one
#: compiled output.
CURVE_OUT = OUT + ("drawbar_pull", "lateral_force", "slip", "slip_angle")
N_CURVE = len(CURVE_OUT)
O_DP, O_LF, O_SLIP, O_ALPHA = N_OUT, N_OUT + 1, N_OUT + 2, N_OUT + 3
INVALID = -2  # curve(): an operating point outside the ranges kernel._points accepts


@_njit_nrt
def curve(load, slip, alpha, p, x, w, panels, table, ztab, out):
    """:func:`batch` for one load W [N] > 0 and one slip angle α [rad] over the slips i [-] of a 1-D array
    (kernel8: ``kernel.evaluate``'s common case without its Python).  Checks the ranges ``kernel._points``
    accepts first (W finite and > 0, |α| < π/2, −1 <= i < 1, 0 <= a0 + a1·i <= 1; NaN fails them) and returns
    INVALID without evaluating anything if one fails (the caller then takes the generic path, which raises the
    error naming it); else :func:`batch`'s return value.  ``out`` (points × N_CURVE) receives :func:`point`'s
    columns and drawbar pull (thrust − compaction resistance), the lateral force (soil + bulldozing), slip and
    slip angle: the same operations as ``kernel._result``, so the same numbers bitwise."""
    n = slip.shape[0]
    if not (load > 0.0 and load < math.inf and -_HALF_PI < alpha < _HALF_PI):
        return INVALID
    a0, a1 = p[P_A0], p[P_A1]
    for k in range(n):
        r = a0 + a1 * slip[k]
        if not (-1.0 <= slip[k] < 1.0 and 0.0 <= r <= 1.0):
            return INVALID
    n_panel = (panels.shape[1] - 5) // 2
    scratch = np.zeros((scratch_rows(x.shape[0], n_panel), scratch_width(x.shape[0], n_panel)))
    bad = _batch_loop(np.full(n, load), slip, np.full(n, alpha), np.zeros(0), p, x, w, panels, table, ztab, out,
                      np.zeros(5), scratch)
    if bad < 0:
        for k in range(n):
            out[k, O_DP] = out[k, 0] - out[k, 1]
            out[k, O_LF] = out[k, 4] + out[k, O_BULL]
            out[k, O_SLIP], out[k, O_ALPHA] = slip[k], alpha
    return bad


# ----------------------------------------------------------------------------------------------- Python side
def scratch_for(rule: Any) -> np.ndarray:
    """The work array :func:`surface` and the functions above it need for a quadrature rule."""
    n_panel = (rule.panels.shape[1] - 5) // 2
    return np.zeros((scratch_rows(rule.size, n_panel), scratch_width(rule.size, n_panel)))


def part_parameters(part: Any, radius: float) -> tuple[float, ...]:
    """The PART_SIZE entries of P for one :class:`terramech.wheel.treads.Surface` of a wheel of radius [m].

    (weight [-], radius offset R − r [m], sinkage offset [m], friction cap μ (−1: none), fill depth [m],
    cap where not filled (−1: soil shear, −2: no contact)).
    """
    return (part.weight, radius - part.radius, part.sinkage_offset,
            -1.0 if part.friction_cap is None else part.friction_cap, part.fill_depth,
            -2.0 if part.unfilled_cap is None else part.unfilled_cap)


def parameters(pb: Any) -> np.ndarray:
    """The parameter vector P of a :class:`terramech.wheel.kernel.Problem` (layout ``P_*`` above)."""
    from ..laws.pressure import _lsa_constants
    from . import solver as _solver
    from .geometry import PneumaticTyre
    from .kernel import surfaces_of

    opt, soil, wheel = pb.options, pb.soil, pb.wheel
    p = np.zeros(P_SIZE)
    p[P_LAW], p[P_PLATE], p[P_SEGMENTS] = LAW_IDS[opt.pressure_law], PLATE_IDS[opt.plate], opt.segments
    p[P_A0], p[P_A1], p[P_KR], p[P_BALANCE] = opt.a0, opt.a1, opt.kr, BALANCE_IDS[opt.vertical_balance]
    p[P_RADIUS], p[P_WIDTH] = wheel.radius, wheel.width
    p[P_STIFFNESS] = wheel.stiffness if isinstance(wheel, PneumaticTyre) else 0.0
    p[P_ZCAP] = pb.z_cap
    p[P_C], p[P_PHI], p[P_KX], p[P_KY] = _solver.shear_parameters(soil)
    p[P_GAMMA] = soil.unit_weight
    p[P_TANPHI] = math.tan(soil.friction_angle)
    parts = surfaces_of(pb, wheel.radius)
    p[P_NPARTS] = len(parts)
    for k, part in enumerate(parts):
        q = P_PARTS + PART_SIZE * k
        p[q:q + PART_SIZE] = part_parameters(part, wheel.radius)
    k = P_LAWPAR
    if opt.pressure_law == "lsa":
        p[k:k + 6] = _lsa_constants(soil.cohesion, soil.friction_angle, soil.unit_weight, soil.youngs_modulus,
                                    soil.poisson_ratio)
        p[k + 6], p[k + 7] = soil.hardpan_depth, opt.lsa_a0
    elif opt.pressure_law == "bekker":
        p[k:k + 3] = soil.n, soil.kc, soil.kphi
    else:
        p[k:k + 3] = soil.n, soil.cohesion * soil.kc_prime, soil.unit_weight * soil.kphi_prime
    p.setflags(write=False)
    return p


NO_TABLE = np.zeros(0)  # an empty static-sinkage table: root search


@_njit
def extremes(a):
    """(min, max) of a non-empty 1-D float array in one pass; (NaN, NaN) if it holds a NaN (kernel7:
    ``kernel._points``' range check, ~0.3 µs instead of ~4.5 µs for NumPy's two reductions)."""
    lo = hi = a[0]
    for k in range(a.shape[0]):
        v = a[k]
        if v != v:
            return math.nan, math.nan
        if v < lo:
            lo = v
        elif v > hi:
            hi = v
    return lo, hi


def evaluate(pb: Any, load: np.ndarray, slip: np.ndarray, alpha: np.ndarray, warm_start: Any,
             static_table: Any = None) -> dict[str, Any]:
    """Batch evaluation with the compiled loop; the arrays :func:`terramech.wheel.kernel.evaluate` needs.

    On a failure (soil cannot carry the load, digging in, no convergence) the NumPy back-end is run on the
    failing point, so that the error raised is exactly the NumPy back-end's.
    """
    guess = NO_TABLE if warm_start is None else \
        np.ascontiguousarray(np.broadcast_to(np.asarray(warm_start, dtype=float), load.shape))
    out = np.empty((load.size, N_OUT))
    bad = batch(load, slip, alpha, guess, pb_parameters(pb), pb.rule.x, pb.rule.w, pb.rule.panels,
                pb.guess_table, NO_TABLE if static_table is None else static_table, out)
    if bad >= 0:
        from .kernel import _evaluate_numpy

        _evaluate_numpy(pb, load[bad:bad + 1], slip[bad:bad + 1], alpha[bad:bad + 1], None, static_table)
        from ..errors import ConvergenceError

        raise ConvergenceError(f"compiled kernel failed at operating point {bad} (status "
                               f"{int(out[bad, O_STATUS])}) where the NumPy back-end succeeds")
    out.setflags(write=False)  # its column views are then read-only too (the WheelResult's arrays)
    return dict(zip(OUT[:-1], out.T))


_PARAMS: dict[int, tuple[Any, np.ndarray]] = {}


def pb_parameters(pb: Any) -> np.ndarray:
    """:func:`parameters`, cached per problem object (problems are immutable)."""
    hit = _PARAMS.get(id(pb))
    if hit is not None and hit[0] is pb:
        return hit[1]
    p = parameters(pb)
    if len(_PARAMS) > 64:
        _PARAMS.clear()
    _PARAMS[id(pb)] = (pb, p)
    return p
