"""The semi-analytical wheel solver (thesis §6.3–6.4, design note §5–§7).

Steps (thesis Fig 6.11): static sinkage by a bracketed root search on Fz(z) = W (solved once per load, it does
not depend on slip); dynamic sinkage from Lyasko's Eq 6.6 (or, with ``vertical_balance="enforce"``, solved so that
Fz = W at every operating point); the angles of Eq 6.8; the two-zone stresses of Eq 6.7; the forces of Eq 6.9 and
the Wong–Reece set; the lateral force of Eq 6.10–6.18.  All per-slip work is vectorised over the operating points
(arrays of shape (points, N)).  The stress distributions themselves live in :mod:`terramech.wheel.stress`.
"""

from __future__ import annotations

import math
import warnings
from typing import Any, Callable

import numpy as np
from scipy.optimize import brentq

from ..errors import ConvergenceError, ParameterError, SoilFailureError, check_range
from ..soil import BekkerSoil, ReeceSoil, Soil
from . import stress as st
from .geometry import PneumaticTyre, RigidWheel, TreadedWheel, tread_of
from .lateral import bulldozing_force
from .pneumatic import substitute_radius
from .result import SolveOptions, StressDistribution, WheelResult
from .treads import VOID_GEOMETRIES, Surface, VoidsNotFilledWarning, surface_contact, surfaces

PLATE_MODES = ("segment", "patch", "width")
VERTICAL_BALANCES = ("thesis", "enforce")
_DEFAULT_PLATE = {"lsa": "segment", "bekker": "width", "reece": "width"}
_FORCES = st.INTEGRANDS
#: Smallest sinkage of the root brackets, relative to the radius.
_Z_FLOOR = 1e-12


# ------------------------------------------------------------------------------------------- kinematics (Eq 6.6, 6.8)
def dynamic_sinkage(static_sinkage: Any, slip: Any) -> np.ndarray:
    """Dynamic (total) sinkage z [m] from the static one (Lyasko 2010d, thesis Eq 6.6).

    z = z_static·(1 + i)/(1 − 0.5·i) for i ≥ 0.  The thesis gives no rule for skid (i < 0): there z = z_static
    (design note §5.3, §12).
    """
    i = np.asarray(slip, dtype=float)
    factor = np.where(i > 0.0, (1.0 + i) / (1.0 - 0.5 * np.maximum(i, 0.0)), 1.0)
    return np.asarray(static_sinkage, dtype=float) * factor


def contact_angles(sinkage: Any, slip: Any, radius: Any, a0: float = 0.4, a1: float = 0.2,
                   kr: float = 0.2) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Entry, maximum-stress and exit angles (θ0, θM, θr) [rad] (thesis Eq 6.8, design note §5.4).

    θ0 = acos(1 − z/R); θM = (a0 + a1·i)·θ0; θr = −acos(1 − kr·z/R).
    """
    theta0 = st.contact_angle(sinkage, radius)
    theta_m = (a0 + a1 * np.asarray(slip, dtype=float)) * theta0
    theta_r = -st.contact_angle(kr * np.asarray(sinkage, dtype=float), radius)
    return theta0, theta_m, theta_r


# ------------------------------------------------------------------------------------------------------- quadrature
def _grid(theta_lo: np.ndarray, theta_hi: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Segment edges (…, n+1), mid angles (…, n) and widths (…, 1) of n equal segments of θ_lo … θ_hi."""
    t = np.linspace(0.0, 1.0, n + 1)
    lo, hi = np.asarray(theta_lo, dtype=float)[..., None], np.asarray(theta_hi, dtype=float)[..., None]
    edges = lo + (hi - lo) * t
    return edges, 0.5 * (edges[..., 1:] + edges[..., :-1]), (hi - lo) / n


def _plate(mode: str, edges: np.ndarray, theta0: np.ndarray, theta_r: np.ndarray, radius: Any,
           width: float) -> tuple[np.ndarray, np.ndarray]:
    """Plate sides (B, L) [m] for the pressure law in each plate mode (design note §5.2)."""
    if mode == "segment":
        return st.plate_sides(st.segment_length(edges[..., :-1], edges[..., 1:], radius), width)
    patch = st.patch_length(theta0, theta_r, radius)[..., None]
    if mode == "patch":
        return st.plate_sides(patch, width)
    return np.full_like(patch, width), np.maximum(patch, width)


# ---------------------------------------------------------------------------------------------------- static (Eq 6.4)
def static_vertical_force(sinkage: Any, radius: Any, width: float, law: st.PressureLaw, plate: str = "segment",
                          segments: int = 1000) -> np.ndarray:
    """Vertical soil reaction Fz [N] of a rigid circle pressed in statically to ``sinkage`` (thesis Eq 6.4).

    Fz = 2·R·b·∫₀^θs p(θ)·cos θ dθ with the static local sinkage R·(cos θ − cos θs) (thesis Eq 6.3) and the
    plate law at each segment; ``segments`` N segments on 0 … θs (the distribution is symmetric).  Vectorised
    over ``sinkage`` (and ``radius``, for the substitute circle of a tyre).
    """
    z = np.asarray(sinkage, dtype=float)
    radius = np.asarray(radius, dtype=float)
    theta_s = st.contact_angle(z, radius)
    edges, mid, dtheta = _grid(np.zeros_like(theta_s), theta_s, segments)
    r = radius[..., None] if radius.ndim else radius
    ts = theta_s[..., None]
    b_side, l_side = _plate(plate, edges, theta_s, -theta_s, r, width)
    sigma = st.normal_stress(mid, ts, 0.0, -ts, r, b_side, l_side, law)
    f = st.force_integrands(mid, sigma, 0.0, 0.0)["vertical_force"]
    return 2.0 * radius * width * np.sum(f * dtheta, axis=-1)


# ------------------------------------------------------------------------------------------- one loaded rigid surface
def surface_forces(radius: float, width: float, sinkage: np.ndarray, slip: np.ndarray, slip_angle: np.ndarray,
                   law: st.PressureLaw, options: SolveOptions, friction_cap: float | np.ndarray | None = None,
                   keep_stresses: bool = False) -> dict[str, Any]:
    """Forces [N, N·m] and angles of one rigid circle at the given dynamic sinkages (design note §5.4–§5.7).

    ``sinkage``, ``slip`` and ``slip_angle`` are 1-D arrays of the operating points.  Returns a dict with the
    force names of :data:`terramech.wheel.stress.INTEGRANDS`, the angles ``entry_angle``, ``max_stress_angle``,
    ``exit_angle`` and, with ``keep_stresses``, a :class:`StressDistribution`.  Points with zero sinkage (no
    contact) give zero forces.  ``friction_cap`` is μ (or one μ per point, ``inf`` for none) or ``None``.
    """
    n_pts, n = sinkage.shape[0], options.segments
    out: dict[str, Any] = {k: np.zeros(n_pts) for k in _FORCES}
    theta0, theta_m, theta_r = contact_angles(sinkage, slip, radius, options.a0, options.a1, options.kr)
    out.update(entry_angle=theta0, max_stress_angle=theta_m, exit_angle=theta_r)
    stresses = [np.zeros((n_pts, n)) for _ in range(4)]
    touch = sinkage > 0.0
    if touch.any():
        t0, tm, tr = theta0[touch, None], theta_m[touch, None], theta_r[touch, None]
        i, alpha = slip[touch, None], slip_angle[touch, None]
        edges, mid, dtheta = _grid(tr[:, 0], t0[:, 0], n)
        b_side, l_side = _plate(options.plate, edges, t0[:, 0], tr[:, 0], radius, width)
        sigma = st.normal_stress(mid, t0, tm, tr, radius, b_side, l_side, law)
        jx = st.longitudinal_shear_displacement(mid, t0, i, radius)
        jy = st.lateral_shear_displacement(mid, t0, i, alpha, radius)
        c, phi, kx, ky = shear_parameters(law.soil)
        cap = friction_cap if np.ndim(friction_cap) == 0 else np.asarray(friction_cap)[touch, None]
        tau_x, tau_y = st.shear_stress(sigma, jx, jy, c, phi, kx, ky, cap)
        integrands = st.force_integrands(mid, sigma, tau_x, tau_y)
        for name in _FORCES:
            scale = radius * width * (radius if name == "torque" else 1.0)
            out[name][touch] = scale * np.sum(integrands[name] * dtheta, axis=-1)
        for k, a in enumerate((mid, sigma, tau_x, tau_y)):
            stresses[k][touch] = a
    if keep_stresses:
        out["stresses"] = StressDistribution(*stresses)
    return out


def wheel_surfaces(wheel: RigidWheel | TreadedWheel | PneumaticTyre, soil: Soil | BekkerSoil | ReeceSoil,
                   options: SolveOptions, radius: Any) -> tuple[Surface, ...]:
    """The loaded surfaces of a wheel (:func:`terramech.wheel.treads.surfaces`, thesis §6.3.3, design note §6).

    ``radius`` [m] is the outer circle's radius (the substitute radius R* of a tyre).  The rubber surfaces' shear
    is capped by the soil's ``tyre_friction`` μ [-] when ``options.rubber_friction`` is set and the soil has one
    (thesis §6.3); otherwise they take soil shear.
    """
    tread_height, void_ratio = tread_of(wheel)
    mu = getattr(soil, "tyre_friction", None) if options.rubber_friction else None
    return surfaces(radius, tread_height, void_ratio, mu, options.void_geometry)


def shear_parameters(soil: Soil | BekkerSoil | ReeceSoil) -> tuple[float, float, float, float]:
    """Shear parameters of a soil for the Janosi–Hanamoto law (thesis Eq 2.18, 6.12, 6.18; design note §5.7).

    Returns
    -------
    tuple of float
        (cohesion c [Pa], friction angle φ [rad], longitudinal shear modulus Kx [m], lateral shear modulus Ky [m]).
        Classical (Bekker, Reece) soils have one shear modulus: Ky = Kx.
    """
    ky = soil.lateral_shear_modulus if isinstance(soil, Soil) else soil.shear_modulus
    return soil.cohesion, soil.friction_angle, soil.shear_modulus, ky


# ------------------------------------------------------------------------------------------------------ the solver
def solve(
    wheel: RigidWheel | TreadedWheel | PneumaticTyre,
    soil: Soil | BekkerSoil | ReeceSoil,
    load: float,
    slip: Any,
    slip_angle: Any = 0.0,
    *,
    pressure_law: str = "lsa",
    plate: str | None = None,
    segments: int = 1000,
    a0: float = 0.4,
    a1: float = 0.2,
    kr: float = 0.2,
    vertical_balance: str = "thesis",
    rubber_friction: bool = True,
    void_geometry: str = "envelope",
    lsa_a0: float = 1.0,
    tolerance: float = 1e-10,
    stresses: bool = False,
) -> WheelResult:
    """Drawbar pull, torque, sinkage and lateral force of a wheel on soil (thesis §6.3–6.4, design note §5–§7).

    Vectorised over ``slip`` and ``slip_angle`` (broadcast against each other).  The static sinkage is solved once
    (it does not depend on slip); everything per operating point is computed on arrays.

    Parameters
    ----------
    wheel : RigidWheel, TreadedWheel or PneumaticTyre
        The wheel (SI units).  A treaded wheel is the Harnisch split of design note §6; a tyre is solved on its
        substitute circle (design note §7).
    soil : Soil, BekkerSoil or ReeceSoil
        The soil; its type must match ``pressure_law``.
    load : float
        Vertical load W [N], ``W > 0``.
    slip : float or array_like
        Slip ratio i [-], ``-1 <= i < 1`` (negative: skid).
    slip_angle : float or array_like
        Slip angle α [rad], ``|α| < π/2``.
    pressure_law : {"lsa", "bekker", "reece"}
        Plate pressure–sinkage law: Lyasko's LSA with invariant parameters (thesis) or the classical Bekker
        (Eq 2.6) / Reece (Eq 2.14) laws, i.e. the Wong–Reece wheel model.
    plate : {"segment", "patch", "width"}, optional
        Plate given to the pressure law (design note §5.2): ``"segment"`` (each segment a plate of its length ×
        the width; thesis), ``"patch"`` (the contact patch, keeps the elastic term) or ``"width"`` (B = wheel
        width, the classical Bekker choice).  Default: ``"segment"`` for LSA, ``"width"`` for Bekker/Reece.
    segments : int
        Number of segments N over each integration range (thesis: ≥ 1000).
    a0, a1 : float
        θM = (a0 + a1·i)·θ0 (thesis Eq 6.8; 0.4, 0.2).  ``0 <= a0 + a1·i <= 1`` at every slip.
    kr : float
        Exit-angle rebound ratio, θr = −acos(1 − kr·z/R) (thesis Eq 6.8; 0.2), ``0 <= kr <= 1``.
    vertical_balance : {"thesis", "enforce"}
        ``"thesis"``: dynamic sinkage from Eq 6.6, Fz reported but not re-balanced (thesis).  ``"enforce"``:
        the dynamic sinkage is solved so that Fz = W at every operating point (design note §5.6).
    rubber_friction : bool
        Limit the shear on the wheel's rubber surfaces (slick surface, tread blocks) to μ·σ with the soil's
        ``tyre_friction`` μ (thesis §6.3: the lower of soil shear and rubber friction).  ``False``: soil shear
        everywhere (a steel wheel; the classical Wong–Reece model).  Soils without μ (Bekker, Reece) use soil
        shear.
    void_geometry : {"envelope", "inner"}
        Treaded wheels: the voids' soil shears on the tread-tip envelope (radius R, sinkage z; default) or on the
        inner circle (radius R − h, sinkage z − h, design note §6 literally); see :mod:`terramech.wheel.treads`.
    lsa_a0 : float
        The LSA law's finite-layer constant A0 (design note §3; 1).
    tolerance : float
        Relative tolerance |Fz − W|/W of the root searches.
    stresses : bool
        Also return the stress distributions σ(θ), τx(θ), τy(θ) per surface.

    Returns
    -------
    WheelResult

    Raises
    ------
    ParameterError
        For any input outside its range (the message says the allowed range).
    SoilFailureError
        If the soil cannot carry the load on this wheel (no equilibrium below the maximum sinkage, 0.8·H for
        LSA, the radius for every law) or the dynamic sinkage at some slip passes that maximum; ``max_load`` is
        the largest load [N] the soil carries for this wheel (at the requested slips).
    ConvergenceError
        If a root search misses the tolerance.
    """
    options = solve_options(pressure_law, plate, segments, a0, a1, kr, vertical_balance, rubber_friction,
                       void_geometry, lsa_a0, tolerance)
    law = st.PressureLaw(options.pressure_law, soil, options.lsa_a0)
    if not isinstance(wheel, (RigidWheel, TreadedWheel, PneumaticTyre)):
        raise ParameterError("wheel", type(wheel).__name__, "a RigidWheel, TreadedWheel or PneumaticTyre")
    load = check_range("load", load, 0.0, None, low_inclusive=False, unit="N")
    slip_arr, angle_arr = operating_points(slip, slip_angle, options)
    shape = slip_arr.shape
    i, alpha = slip_arr.ravel(), angle_arr.ravel()

    deflection = wheel.deflection(load) if isinstance(wheel, PneumaticTyre) else 0.0
    z_cap = min(law.max_sinkage, wheel.radius)
    z_static, radius = _static_sinkage(wheel, load, deflection, law, options, z_cap)
    fz_static = float(static_vertical_force(z_static, radius, wheel.width, law, options.plate, options.segments))
    tread_height, void_ratio = tread_of(wheel)
    parts = wheel_surfaces(wheel, soil, options, radius)

    def evaluate(z_outer: np.ndarray, keep: bool = False, where: np.ndarray | None = None) -> dict[str, Any]:
        if where is None:
            return _combine(parts, wheel.width, z_outer, i, alpha, law, options, keep)
        return _combine(parts, wheel.width, z_outer, i[where], alpha[where], law, options, keep)

    if options.vertical_balance == "thesis":
        z_dyn = dynamic_sinkage(z_static, i)
        if np.any(z_dyn > z_cap):
            worst = float(i[np.argmax(z_dyn)])
            z_allowed = z_cap / float(dynamic_sinkage(1.0, worst))
            max_load = max_static_load(wheel, z_allowed, law, options)
            raise SoilFailureError(
                f"at slip {worst:g} the dynamic sinkage {float(z_dyn.max()):.4g} m (Eq 6.6) passes the largest "
                f"allowed sinkage {z_cap:.4g} m ({sinkage_cap_words(law, wheel)}): the wheel digs in; the soil carries "
                f"at most {max_load:.6g} N on this wheel at these slips", max_load)
    else:
        z_dyn = _balance_dynamic(evaluate, load, i.size, wheel.radius, z_cap, options, law, wheel)

    res = evaluate(z_dyn, keep=stresses)
    voids_filled = z_dyn > tread_height if void_ratio > 0 else np.ones(z_dyn.shape, dtype=bool)
    if void_ratio > 0 and not voids_filled.all():
        bad = i[~voids_filled]
        warnings.warn(
            f"the dynamic sinkage is at most the tread height {tread_height:g} m at slip {bad.min():g}…"
            f"{bad.max():g}: the voids are not filled with soil and take no soil shear there (thesis §6.3.3 warns "
            "that such results may be invalid)", VoidsNotFilledWarning, stacklevel=2)
    c, phi, _, _ = shear_parameters(soil)
    bulldozing = bulldozing_force(z_dyn, wheel.width, alpha, c, phi, soil.unit_weight)

    def shaped(a: np.ndarray) -> np.ndarray:
        return np.asarray(a, dtype=float).reshape(shape)

    def constant(value: float) -> np.ndarray:
        return np.full(shape, float(value))

    return WheelResult(
        slip=shaped(i), slip_angle=shaped(alpha),
        drawbar_pull=shaped(res["thrust"] - res["compaction_resistance"]),
        thrust=shaped(res["thrust"]), compaction_resistance=shaped(res["compaction_resistance"]),
        torque=shaped(res["torque"]), vertical_force=shaped(res["vertical_force"]),
        lateral_force=shaped(res["lateral_force_soil"] + bulldozing),
        lateral_force_soil=shaped(res["lateral_force_soil"]), lateral_force_bulldozing=shaped(bulldozing),
        dynamic_sinkage=shaped(z_dyn), entry_angle=shaped(res["entry_angle"]),
        exit_angle=shaped(res["exit_angle"]), max_stress_angle=shaped(res["max_stress_angle"]),
        voids_filled=voids_filled.reshape(shape), static_sinkage=constant(z_static),
        static_vertical_force=constant(fz_static), substitute_radius=constant(radius), load=load,
        tyre_deflection=deflection, options=options, wheel=wheel, soil=soil,
        stresses={k: _shape_stress(v, shape) for k, v in res["stresses"].items()} if stresses else None,
    )


def _shape_stress(d: StressDistribution, shape: tuple[int, ...]) -> StressDistribution:
    return StressDistribution(*(a.reshape(shape + a.shape[-1:]) for a in (
        d.theta, d.normal_stress, d.shear_stress, d.lateral_shear_stress)))


def _combine(parts: tuple[Surface, ...], width: float, z_outer: np.ndarray, slip: np.ndarray,
             slip_angle: np.ndarray, law: st.PressureLaw, options: SolveOptions, keep: bool) -> dict[str, Any]:
    """Weighted sum of the surfaces' forces (thesis §6.3.3); angles are those of the outer surface."""
    total: dict[str, Any] = {k: np.zeros(z_outer.shape) for k in _FORCES}
    total["stresses"] = {}
    for k, part in enumerate(parts):
        z, cap = surface_contact(part, z_outer)
        res = surface_forces(part.radius, width, z, slip, slip_angle, law, options, cap, keep)
        for name in _FORCES:
            total[name] += part.weight * res[name]
        if k == 0:
            for name in ("entry_angle", "max_stress_angle", "exit_angle"):
                total[name] = res[name]
        if keep:
            total["stresses"][part.name] = res["stresses"]
    return total


# ----------------------------------------------------------------------------------------------------- root searches
def _radius_function(wheel: RigidWheel | TreadedWheel | PneumaticTyre, deflection: float
                     ) -> Callable[[Any], Any]:
    if isinstance(wheel, PneumaticTyre) and deflection > 0.0:
        return lambda z: substitute_radius(wheel.radius, deflection, z)
    return lambda z: wheel.radius * np.ones_like(np.asarray(z, dtype=float))


def _static_sinkage(wheel: Any, load: float, deflection: float, law: st.PressureLaw, options: SolveOptions,
                    z_cap: float) -> tuple[float, float]:
    """Static sinkage z [m] with Fz(z) = W (thesis Eq 6.4, bisection there; Brent here) and the solved radius."""
    radius_of = _radius_function(wheel, deflection)

    def residual(z: float) -> float:
        return float(static_vertical_force(z, radius_of(z), wheel.width, law, options.plate,
                                           options.segments)) - load

    top = residual(z_cap)
    if top < 0.0:
        max_load = max_static_load(wheel, z_cap, law, options)
        raise SoilFailureError(
            f"the soil cannot carry {load:.6g} N on this wheel: at the largest allowed sinkage {z_cap:.4g} m "
            f"({sinkage_cap_words(law, wheel)}) it carries {top + load:.6g} N; the largest load it carries for this "
            f"wheel is {max_load:.6g} N", max_load)
    z = brentq(residual, _Z_FLOOR * wheel.radius, z_cap, xtol=1e-15 * wheel.radius, rtol=4 * np.finfo(float).eps,
               maxiter=200)
    if abs(residual(z)) > options.tolerance * load:
        raise ConvergenceError(f"static sinkage search ended at z = {z:.6g} m with Fz − W = {residual(z):.3g} N, "
                               f"above the tolerance {options.tolerance:g}·W")
    return float(z), float(radius_of(z))


def max_static_load(wheel: Any, z_allowed: float, law: st.PressureLaw, options: SolveOptions) -> float:
    """Largest static load W [N] the soil carries with the wheel sunk ``z_allowed`` [m] (thesis Eq 6.4).

    The static vertical force Fz at sinkage ``z_allowed`` [m]; for a :class:`PneumaticTyre` the fixed point
    W = Fz(z; δ(W)) with the deflection δ = W/Cz [m] of that load (thesis Eq 6.19–6.20).  This is the ``max_load``
    of the :class:`~terramech.errors.SoilFailureError` raised when the soil cannot carry a load.
    """
    def carried(load: float) -> float:
        deflection = wheel.deflection(load) if isinstance(wheel, PneumaticTyre) else 0.0
        radius = _radius_function(wheel, deflection)(z_allowed)
        return float(static_vertical_force(z_allowed, radius, wheel.width, law, options.plate, options.segments))

    load = carried(0.0)
    for _ in range(100):  # fixed point W = Fz(z; δ(W)) for a tyre; one pass for a rigid wheel
        new = carried(load)
        if abs(new - load) <= 1e-9 * new:
            return new
        load = new
    return load


def _balance_dynamic(evaluate: Callable[..., dict[str, Any]], load: float, n_pts: int, radius: float,
                     z_cap: float, options: SolveOptions, law: st.PressureLaw, wheel: Any) -> np.ndarray:
    """Dynamic sinkage with Fz = W at every point.

    A bracketed regula falsi with the Illinois modification, vectorised over the operating points (each
    iteration evaluates only the points not yet converged); it keeps the bracket, so it cannot leave (0, z_cap].
    """
    lo = np.full(n_pts, _Z_FLOOR * radius)
    hi = np.full(n_pts, z_cap)
    f_hi = evaluate(hi)["vertical_force"] - load
    if np.any(f_hi < 0.0):
        max_load = float((f_hi + load).min())
        raise SoilFailureError(
            f"with vertical_balance='enforce' the soil carries at most {max_load:.6g} N on this wheel at these "
            f"slips (sinkage {z_cap:.4g} m, {sinkage_cap_words(law, wheel)}); asked {load:.6g} N", max_load)
    f_lo = evaluate(lo)["vertical_force"] - load
    tol = options.tolerance * load
    z = hi.copy()
    excess = f_hi.copy()
    active = np.abs(excess) > tol
    side = np.zeros(n_pts, dtype=int)  # which end was kept last time (Illinois halving)
    for _ in range(200):
        if not active.any():
            break
        a, b, fa, fb = lo[active], hi[active], f_lo[active], f_hi[active]
        trial = b - fb * (b - a) / (fb - fa)
        narrow = (hi[active] - lo[active]) <= 1e-15 * radius
        bad = ~np.isfinite(trial) | (trial <= a) | (trial >= b)
        trial = np.where(bad, 0.5 * (a + b), trial)
        f = evaluate(trial, where=active)["vertical_force"] - load
        idx = np.flatnonzero(active)
        z[idx], excess[idx] = trial, f
        below = f < 0.0
        # replace the end with the same sign; halve the other end's value if it was kept twice (Illinois)
        keep_hi = below
        f_hi[idx] = np.where(keep_hi & (side[idx] == 1), 0.5 * f_hi[idx], f_hi[idx])
        f_lo[idx] = np.where(~keep_hi & (side[idx] == -1), 0.5 * f_lo[idx], f_lo[idx])
        lo[idx] = np.where(below, trial, lo[idx])
        f_lo[idx] = np.where(below, f, f_lo[idx])
        hi[idx] = np.where(below, hi[idx], trial)
        f_hi[idx] = np.where(below, f_hi[idx], f)
        side[idx] = np.where(below, 1, -1)
        active[idx] = (np.abs(f) > tol) & ~narrow
    unmet = np.abs(excess) > tol
    if not unmet.any():
        return z
    raise ConvergenceError(f"vertical balance not reached: largest |Fz − W| = {np.abs(excess).max():.3g} N "
                           f"(tolerance {tol:.3g} N); the vertical force may not grow with sinkage here")


def sinkage_cap_words(law: st.PressureLaw, wheel: Any) -> str:
    """Why the largest allowed sinkage [m] is what it is, in words for error messages.

    ``min(law.max_sinkage, wheel.radius)``: 0.8 × the hardpan depth H for LSA (thesis §6.2.2) when that is below
    the wheel radius R [m], otherwise the radius.
    """
    if law.name == "lsa" and law.max_sinkage < wheel.radius:
        return "0.8 × the hardpan depth, thesis §6.2.2"
    return "the wheel radius"


# ------------------------------------------------------------------------------------------------------- validation
def solve_options(pressure_law: str, plate: str | None, segments: int, a0: float, a1: float, kr: float,
                  vertical_balance: str, rubber_friction: bool, void_geometry: str, lsa_a0: float,
                  tolerance: float) -> SolveOptions:
    """Validated model options of :func:`solve` (arguments and units as there) as a :class:`SolveOptions`.

    ``plate=None`` picks the law's default plate mode (``"segment"`` for LSA, ``"width"`` for Bekker/Reece,
    design note §5.2).  ``segments`` is an integer N ≥ 2, ``a0`` ∈ [0, 1], ``a1`` ∈ [−1, 1], ``kr`` ∈ [0, 1] [-],
    ``lsa_a0`` > 0 [-], ``tolerance`` ∈ (0, 1e-3] (relative, of |Fz − W|/W).

    Raises
    ------
    ParameterError
        For a value outside its range or an unknown choice (the message names the allowed ones).
    """
    if pressure_law not in st.PRESSURE_LAWS:
        raise ParameterError("pressure_law", pressure_law, f"one of {', '.join(st.PRESSURE_LAWS)}")
    plate = _DEFAULT_PLATE[pressure_law] if plate is None else plate
    if plate not in PLATE_MODES:
        raise ParameterError("plate", plate, f"one of {', '.join(PLATE_MODES)}")
    if vertical_balance not in VERTICAL_BALANCES:
        raise ParameterError("vertical_balance", vertical_balance, f"one of {', '.join(VERTICAL_BALANCES)}")
    if void_geometry not in VOID_GEOMETRIES:
        raise ParameterError("void_geometry", void_geometry, f"one of {', '.join(VOID_GEOMETRIES)}")
    if not isinstance(rubber_friction, (bool, np.bool_)):
        raise ParameterError("rubber_friction", rubber_friction, "True or False")
    if isinstance(segments, bool) or not isinstance(segments, (int, np.integer)) or segments < 2:
        raise ParameterError("segments", segments, "an integer >= 2 (the thesis uses 1000)")
    check_range("a0", a0, 0.0, 1.0, high_inclusive=True, unit="-")
    check_range("a1", a1, -1.0, 1.0, high_inclusive=True, unit="-")
    check_range("kr", kr, 0.0, 1.0, high_inclusive=True, unit="-")
    check_range("tolerance", tolerance, 0.0, 1e-3, low_inclusive=False, high_inclusive=True, unit="-")
    check_range("lsa_a0", lsa_a0, 0.0, None, low_inclusive=False, unit="-")
    return SolveOptions(pressure_law, plate, int(segments), float(a0), float(a1), float(kr), vertical_balance,
                        bool(rubber_friction), void_geometry, float(lsa_a0), float(tolerance))


def _check_array(name: str, value: Any, low: float, high: float, high_inclusive: bool, unit: str) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "a number or an array of numbers") from None
    bad = ~np.isfinite(arr) | (arr < low) | ((arr >= high) if not high_inclusive else (arr > high))
    if bad.any():
        check_range(name, arr[bad].flat[0], low, high, high_inclusive=high_inclusive, unit=unit)
    return arr


def operating_points(slip: Any, slip_angle: Any, options: SolveOptions) -> tuple[np.ndarray, np.ndarray]:
    """Validated, broadcast operating points: (slip ratio i [-], slip angle α [rad]) as new float arrays.

    ``-1 <= i < 1``, ``|α| < π/2``, and ``0 <= a0 + a1·i <= 1`` (θM between 0 and θ0, thesis Eq 6.8) at every
    slip; ``slip`` and ``slip_angle`` must broadcast together.

    Raises
    ------
    ParameterError
        For a value outside its range or shapes that do not broadcast.
    """
    i = _check_array("slip", slip, -1.0, 1.0, False, "-")
    alpha = _check_array("slip_angle", slip_angle, -math.pi / 2, math.pi / 2, False, "rad")
    if np.any(alpha == -math.pi / 2):
        check_range("slip_angle", -math.pi / 2, -math.pi / 2, math.pi / 2, low_inclusive=False, unit="rad")
    try:
        i, alpha = np.broadcast_arrays(i, alpha)
    except ValueError:
        raise ParameterError("slip, slip_angle", (i.shape, alpha.shape), "shapes that broadcast together") from None
    ratio = options.a0 + options.a1 * i
    if np.any((ratio < 0.0) | (ratio > 1.0)):
        bad = float(i[(ratio < 0.0) | (ratio > 1.0)].flat[0])
        raise ParameterError("a0 + a1·slip", options.a0 + options.a1 * bad,
                             f"0 <= a0 + a1·i <= 1 at every slip (θM between 0 and θ0); fails at slip {bad:g}")
    return np.array(i, dtype=float), np.array(alpha, dtype=float)
