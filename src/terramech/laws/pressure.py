"""Plate pressure–sinkage laws p(z; B, L) of thesis chapter 2 (design note §3).

One vectorised function per published law, SI units throughout: sinkage ``z`` [m], plate width ``width`` (the
smaller side B) [m], pressure [Pa].  The invariant law of the thesis is Lyasko's LSA (:func:`lsa`, thesis
Eq 2.25 as reconstructed in design note §3); the classical size-dependent laws (Bekker, Reece, ...) are kept so
that users can compare models on the same wheel.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ..errors import ConvergenceError, ParameterError, SoilFailureError, check_range
from ..soil.parameters import BekkerSoil, ReeceSoil, Soil
from ._checks import check, check_angle
from .bearing import _check_plate, _factors

#: Sinkages down to −1e-12 m are taken as rounding noise of a caller's geometry (e.g. R·(cos θ − cos θ0) at the
#: entry angle) and evaluated as z = 0; anything more negative is refused.
SINKAGE_ROUNDING = 1e-12

__all__ = [
    "SINKAGE_ROUNDING", "rigid_plate_factor", "lsa", "lsa_sinkage", "lsa_for_soil", "lsa_sinkage_for_soil",
    "bekker", "bekker_for_soil", "reece", "reece_for_soil",
]


# ----------------------------------------------------------------------------------------------------------- LSA
def _omega(width, length):
    m = length / width
    s = np.sqrt(1.0 + m * m)
    return 0.79 * (2.0 / np.pi) * (m * np.log((1.0 + s) / m) + np.log(m + s))


def rigid_plate_factor(width, length):
    """Settlement influence factor ω [-] of a rigid rectangular plate (design note §3) [reconstructed].

    ω = 0.79·(2/π)·[m·ln((1 + s)/m) + ln(m + s)],  m = L/B,  s = sqrt(1 + m²):
    the centre settlement factor of a flexible rectangle (Steinbrenner / Timoshenko–Goodier) times the
    rigid-to-flexible ratio 0.79 (π/4 for a circle).  The elastic settlement of the plate is
    z = p·B·ω·(1 − ν²)/E.  ω depends on the aspect ratio only; a square gives 0.79·(4/π)·asinh(1) ≈ 0.887 and a
    long strip 0.79·(2/π)·(1 + ln 2m) + O(m⁻²).

    Parameters
    ----------
    width : float or array_like
        Smaller side B [m], ``0 < B <= L``.
    length : float or array_like
        Larger side L [m].

    Returns
    -------
    omega : float or ndarray
        ω [-].
    """
    width, length = _check_plate(width, length)
    return _omega(width, length)


def _check_soil(*args):
    """Validate the LSA soil values (cached for hashable scalars: the wheel solver passes the same soil often)."""
    try:
        return _check_soil_cached(*args)
    except TypeError:  # unhashable (array) arguments: validate without the cache
        return _validate_soil(*args)


def _validate_soil(cohesion, friction_angle, unit_weight, youngs_modulus, poisson_ratio, hardpan_depth, a0,
                   context):
    c = check_range("cohesion", cohesion, 0.0, None, unit="Pa", context=context)
    phi = float(check_angle("friction_angle", friction_angle, context=context))
    gamma = check_range("unit_weight", unit_weight, 0.0, None, unit="N/m3", context=context)
    e = check_range("youngs_modulus", youngs_modulus, 0.0, None, low_inclusive=False, unit="Pa", context=context)
    nu = check_range("poisson_ratio", poisson_ratio, 0.0, 0.5, unit="-", context=context)
    h = check_range("hardpan_depth", hardpan_depth, 0.0, None, low_inclusive=False, unit="m", context=context)
    a0 = check_range("a0", a0, 0.0, None, low_inclusive=False, unit="-", context=context)
    if c == 0.0 and (phi == 0.0 or gamma == 0.0):
        raise ParameterError("cohesion", c, "cohesion > 0, or friction_angle > 0 with unit_weight > 0 (a soil "
                             "with neither has no bearing capacity at the surface)", context)
    return c, phi, gamma, e, nu, h, a0


_check_soil_cached = lru_cache(maxsize=64)(_validate_soil)


@lru_cache(maxsize=64)
def _lsa_constants(c: float, phi: float, gamma: float, e: float, nu: float) -> tuple[float, ...]:
    """Soil constants of the LSA law (computed once per soil, not per point)."""
    nc, nq, ng = _factors(phi)
    return (c * nc, c * nq, gamma * nq, gamma * nq * math.tan(phi), 0.5 * gamma * ng,
            0.79 * (2.0 / math.pi) * (1.0 - nu * nu) / e)


def _lsa_kernel(z, width, length, c, phi, gamma, e, nu, h, a0):
    """LSA pressure [Pa] of validated inputs (soil values are floats, z/width/length broadcast).

    Written as p = (π/2)·E·z·Bi / (A1·E·z + A2·Ω·B·ξ·Bi) with A1 = atan(π(H−z)/(2B)), A2 = atan((H−z)/(A0·B)),
    Ω = m·asinh(1/m) + asinh(m) (= m·ln((1+s)/m) + ln(m+s)), i.e. design note §3 with the factors 2/π and 0.79
    folded in, so that p(0) = 0 exactly and the cost is ~30 array operations.
    """
    k_c, k_cr, k_z, k_zr, k_b, k_el = _lsa_constants(c, phi, gamma, e, nu)
    ratio = width / length
    # Bi = c·Nc·sc + γ·z·Nq·sq + ½·γ·B·Nγ·sγ,  sc = 1 + r·Nq/Nc, sq = 1 + r·tanφ, sγ = 1 − 0.4·r
    bi = (k_c + k_cr * ratio) + (k_z + k_zr * ratio) * z + (k_b - 0.4 * k_b * ratio) * width
    depth_ratio = (h - z) / width
    a1 = np.arctan((0.5 * np.pi) * depth_ratio)
    a2 = np.arctan(depth_ratio / a0)
    omega_w = (np.arcsinh(ratio) / ratio + np.arcsinh(1.0 / ratio)) * width  # Ω·B (m = 1/ratio)
    ez = z / k_el  # E·z / (0.79·(2/π)·ξ): the elastic constants folded into one
    return (0.5 * np.pi) * ez * bi / (a1 * ez + a2 * omega_w * bi)


def lsa(z, width, length, cohesion, friction_angle, unit_weight, youngs_modulus, poisson_ratio, hardpan_depth,
        a0=1.0):
    """Lyasko's LSA pressure–sinkage law p(z) [Pa] (thesis Eq 2.25, design note §3) [reconstructed].

    p = 1 / ( D1/Bi + D2·ω·B·ξ/(E·z) ),  0 <= z < H, with

    - D1 = (2/π)·atan(π·(H − z)/(2B)) (the hardpan raises the plastic limit as the layer thins),
    - D2 = (2/π)·atan((H − z)/(A0·B)) (finite-layer reduction of the elastic settlement),
    - ω = :func:`rigid_plate_factor`, ξ = 1 − ν²,
    - Bi = c·Nc·sc + γ·z·Nq·sq + ½·γ·B·Nγ·sγ (:func:`~terramech.laws.bearing.bearing_capacity` with the
      surcharge γ·z).

    Limits: small z gives the elastic plate settlement, slope dp/dz = E/(D2·ω·B·ξ); a deep layer tends to the
    bearing capacity Bi; p → ∞ as z → H (the plate lands on the hardpan).  p(0) = 0 exactly.

    Plate length: a longer plate of the same width reaches a deep sinkage at a lower pressure (thesis Fig 6.7:
    sq and sc fall with B/L, ω grows).  At sinkages below about B/2 in a frictional soil the order reverses,
    because Vesić's sγ = 1 − 0.4·B/L makes the ½·γ·B·Nγ term of a square smaller than a strip's; this is a
    property of the reconstructed shape factors of design note §3.

    This is the hot function of the wheel solver: all arguments broadcast (typically ``z`` and ``width`` are
    arrays of the wheel's segments, the soil values scalars) and the cost is a dozen NumPy operations.

    Parameters
    ----------
    z : float or array_like
        Sinkage [m], ``0 <= z < H``.
    width : float or array_like
        Smaller plate side B [m], ``0 < B <= L``.
    length : float or array_like
        Larger plate side L [m].
    cohesion : float
        c [Pa], ``>= 0``.
    friction_angle : float
        φ [rad], ``0 <= φ < π/2``.
    unit_weight : float
        γ = ρ·g [N/m³], ``>= 0``.
    youngs_modulus : float
        E [Pa], ``> 0``.
    poisson_ratio : float
        ν [-], ``0 <= ν < 0.5``.
    hardpan_depth : float
        Thickness H [m] of the deformable layer, ``> 0``.
    a0 : float
        Lyasko's A0 [-] of D2, ``> 0`` (default 1, design note §3).

    Returns
    -------
    p : float or ndarray
        Plate pressure [Pa].

    Raises
    ------
    ParameterError
        If ``z`` is outside ``[0, H)`` or a parameter is outside its range.
    """
    ctx = "lsa"
    c, phi, gamma, e, nu, h, a0 = _check_soil(cohesion, friction_angle, unit_weight, youngs_modulus,
                                              poisson_ratio, hardpan_depth, a0, ctx)
    z = _check_sinkage(z, ctx, h)
    width, length = _check_plate(width, length, ctx)
    return _lsa_kernel(z, width, length, c, phi, gamma, e, nu, h, a0)


def lsa_sinkage(pressure, width, length, cohesion, friction_angle, unit_weight, youngs_modulus, poisson_ratio,
                hardpan_depth, a0=1.0, z_max=None):
    """Sinkage z [m] of a plate under a given pressure: the inverse of :func:`lsa` (design note §3).

    p(z) of the LSA law increases monotonically on (0, H), so the root is bracketed on [0, z_max]: for an array,
    every element at once by a safeguarded regula falsi (Illinois steps, every fourth step a bisection) to a
    relative residual of 1e-13 in pressure or a relative bracket of 1e-15; for a scalar by
    :func:`scipy.optimize.brentq` (rtol 1e-15).

    Parameters
    ----------
    pressure : float or array_like
        Plate pressure [Pa], ``>= 0``.
    width, length, cohesion, friction_angle, unit_weight, youngs_modulus, poisson_ratio, hardpan_depth, a0
        As :func:`lsa` (broadcast with ``pressure``).
    z_max : float, optional
        Largest admissible sinkage [m], ``0 < z_max < H``; default 0.8·H (thesis §6.2.2).

    Returns
    -------
    z : float or ndarray
        Sinkage [m], broadcast shape of the inputs.

    Raises
    ------
    SoilFailureError
        If a pressure exceeds p(z_max); its ``max_load`` is p(z_max) [Pa] (an array if ``width``/``length`` are).
    """
    ctx = "lsa_sinkage"
    c, phi, gamma, e, nu, h, a0 = _check_soil(cohesion, friction_angle, unit_weight, youngs_modulus,
                                              poisson_ratio, hardpan_depth, a0, ctx)
    z_max = 0.8 * h if z_max is None else check_range("z_max", z_max, 0.0, h, low_inclusive=False,
                                                      unit="m (below the hardpan depth H)", context=ctx)
    p = check("pressure", pressure, 0.0, None, unit="Pa", context=ctx)
    width, length = _check_plate(width, length, ctx)
    # Contiguous copies of the broadcast shape: NumPy is ~3x slower on stride-0 broadcast views, so width and
    # length stay as given (the kernel broadcasts them) and only the target and its limit are expanded.
    shape = np.broadcast_shapes(np.shape(p), np.shape(width), np.shape(length))
    p = np.array(np.broadcast_to(p, shape), dtype=float)
    p_max = np.array(np.broadcast_to(_lsa_kernel(z_max, width, length, c, phi, gamma, e, nu, h, a0), shape))
    if np.any(p > p_max):
        k = int(np.flatnonzero(p > p_max)[0])
        max_load = float(p_max) if p_max.ndim == 0 else p_max
        raise SoilFailureError(
            f"lsa_sinkage: pressure {float(p.flat[k]):.6g} Pa exceeds what the soil carries before the sinkage "
            f"limit z_max = {z_max:.6g} m (p(z_max) = {float(p_max.flat[k]):.6g} Pa)", max_load)
    def kernel(zz):
        return _lsa_kernel(zz, width, length, c, phi, gamma, e, nu, h, a0)

    if p.ndim == 0:  # one plate: scipy's Brent on Python floats is cheaper than the array loop
        target = float(p)
        if target == 0.0:
            return 0.0
        if target == float(p_max):
            return z_max
        from scipy.optimize import brentq  # here, so that importing the laws stays light (~1 s for scipy.optimize)

        return brentq(lambda zz: float(kernel(zz)) - target, 0.0, z_max, xtol=1e-300, rtol=1e-15)
    return _monotone_root(kernel, p, z_max, p_max)


def _monotone_root(func, target, x_max, f_max, max_iter=400):
    """x in [0, x_max] with func(x) = target for an increasing func with func(0) = 0, element-wise.

    Illinois regula falsi with a bisection every fourth step (so the bracket at least halves every four steps
    and convergence is guaranteed); ``f_max`` = func(x_max) >= target.  Elements with target 0 return 0.
    """
    lo = np.zeros(target.shape)
    hi = np.full(target.shape, float(x_max))
    f_lo = -target
    f_hi = f_max - target
    side = np.zeros(target.shape, dtype=np.int8)  # which end moved last: -1 lo, +1 hi
    x = hi.copy()
    done = (target == 0.0) | (f_hi == 0.0)
    x[target == 0.0] = 0.0
    tol_f = 1e-13 * target
    tol_x = 1e-15
    for it in range(max_iter):
        if done.all():
            return x
        denom = f_hi - f_lo
        with np.errstate(invalid="ignore", divide="ignore"):
            secant = hi - f_hi * (hi - lo) / denom
        mid = 0.5 * (lo + hi)
        use_mid = (it % 4 == 3) | ~(secant > lo) | ~(secant < hi)
        trial = np.where(use_mid, mid, secant)
        f = func(trial) - target
        above = f > 0.0
        # Illinois: when the same end is kept twice, halve its function value so the other end moves next time
        f_lo = np.where(above & (side == 1), 0.5 * f_lo, f_lo)
        f_hi = np.where(~above & (side == -1), 0.5 * f_hi, f_hi)
        hi = np.where(above, trial, hi)
        f_hi = np.where(above, f, f_hi)
        lo = np.where(above, lo, trial)
        f_lo = np.where(above, f_lo, f)
        side = np.where(above, 1, -1).astype(np.int8)
        x = np.where(done, x, trial)
        done |= (np.abs(f) <= tol_f) | (hi - lo <= tol_x * hi)
    raise ConvergenceError(f"lsa_sinkage: root search did not converge in {max_iter} steps")


def lsa_for_soil(z, width, length, soil: Soil, a0=1.0):
    """:func:`lsa` with the parameters of a :class:`~terramech.soil.Soil` (unit weight ρ·g)."""
    return lsa(z, width, length, soil.cohesion, soil.friction_angle, soil.unit_weight, soil.youngs_modulus,
               soil.poisson_ratio, soil.hardpan_depth, a0)


def lsa_sinkage_for_soil(pressure, width, length, soil: Soil, a0=1.0, z_max=None):
    """:func:`lsa_sinkage` with the parameters of a :class:`~terramech.soil.Soil`; default z_max = 0.8·H."""
    return lsa_sinkage(pressure, width, length, soil.cohesion, soil.friction_angle, soil.unit_weight,
                       soil.youngs_modulus, soil.poisson_ratio, soil.hardpan_depth, a0, z_max)


# ------------------------------------------------------------------------------------------ classical power laws
def _check_sinkage(z, context, hardpan_depth=None):
    """Sinkage [m] in [0, H) (or [0, ∞)); values down to −SINKAGE_ROUNDING are rounding noise and become 0."""
    unit = "m" if hardpan_depth is None else "m (sinkage below the hardpan depth H)"
    z = check("z", z, -SINKAGE_ROUNDING, hardpan_depth, unit=unit, context=context)
    if np.ndim(z):
        return np.maximum(z, 0.0) if z.min() < 0.0 else z
    return max(z, 0.0)


def _check_exponent(n, context):
    return check("n", n, 0.0, None, low_inclusive=False, unit="-", context=context)


def bekker(z, width, n, kc, kphi):
    """Bekker's pressure–sinkage law p = (kc/b + kφ)·zⁿ [Pa] (thesis Eq 2.6).

    Parameters
    ----------
    z : float or array_like
        Sinkage [m], ``>= 0``.
    width : float or array_like
        Smaller plate side (wheel width) b [m], ``> 0``.
    n : float
        Sinkage exponent [-], ``> 0``.
    kc : float
        Cohesive modulus [N/m^(n+1)].
    kphi : float
        Frictional modulus [N/m^(n+2)].

    Returns
    -------
    p : float or ndarray
        Pressure [Pa].

    Raises
    ------
    ParameterError
        If ``z < 0``, ``b <= 0``, ``n <= 0`` or ``kc/b + kφ <= 0``.
    """
    ctx = "bekker"
    z = _check_sinkage(z, ctx)
    b = check("width", width, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    n = _check_exponent(n, ctx)
    k = check("kc/width + kphi", np.asarray(kc, float) / b + np.asarray(kphi, float), 0.0, None,
              low_inclusive=False, unit="N/m^(n+2)", context=ctx)
    return k * z**n


def bekker_for_soil(z, width, soil: BekkerSoil):
    """:func:`bekker` with the values of a :class:`~terramech.soil.BekkerSoil`."""
    return bekker(z, width, soil.n, soil.kc, soil.kphi)


def reece(z, width, n, kc_prime, kphi_prime, cohesion, unit_weight):
    """Reece's dimensionless-moduli law p = (c·k'c + γ·b·k'φ)·(z/b)ⁿ [Pa] (thesis Eq 2.14/2.15).

    The thesis prints this form as Eq 2.15 ("Reece model II") and the form with dimensional moduli
    (k1 + k2·b)·(z/b)ⁿ as Eq 2.14; :func:`reece_k1k2` is the latter.  Both are the same law with k1 = c·k'c,
    k2 = γ·k'φ.

    Parameters
    ----------
    z : float or array_like
        Sinkage [m], ``>= 0``.
    width : float or array_like
        Smaller plate side b [m], ``> 0``.
    n : float
        Sinkage exponent [-], ``> 0``.
    kc_prime, kphi_prime : float
        Dimensionless moduli k'c, k'φ [-].
    cohesion : float
        c [Pa], ``>= 0``.
    unit_weight : float
        γ = ρ·g [N/m³], ``>= 0``.

    Returns
    -------
    p : float or ndarray
        Pressure [Pa].
    """
    ctx = "reece"
    c = check("cohesion", cohesion, 0.0, None, unit="Pa", context=ctx)
    gamma = check("unit_weight", unit_weight, 0.0, None, unit="N/m3", context=ctx)
    b = check("width", width, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    return _reece(z, b, n, c * np.asarray(kc_prime, float), gamma * np.asarray(kphi_prime, float), ctx)


def reece_k1k2(z, width, n, k1, k2):
    """Reece's law with dimensional moduli p = (k1 + k2·b)·(z/b)ⁿ [Pa] (thesis Eq 2.14).

    Parameters
    ----------
    z : float or array_like
        Sinkage [m], ``>= 0``.
    width : float or array_like
        b [m], ``> 0``.
    n : float
        Exponent [-], ``> 0``.
    k1 : float
        Cohesive modulus [Pa].
    k2 : float
        Frictional modulus [Pa/m]; ``k1 + k2·b > 0``.

    Returns
    -------
    p : float or ndarray
        Pressure [Pa].
    """
    return _reece(z, width, n, k1, k2, "reece_k1k2")


def _reece(z, width, n, k1, k2, context):
    z = _check_sinkage(z, context)
    b = check("width", width, 0.0, None, low_inclusive=False, unit="m", context=context)
    n = _check_exponent(n, context)
    k = np.asarray(k1, float) + np.asarray(k2, float) * b
    k = check("k1 + k2*width (c*kc' + gamma*b*kphi')", k, 0.0, None, low_inclusive=False, unit="Pa",
              context=context)
    return k * (z / b) ** n


def reece_for_soil(z, width, soil: ReeceSoil):
    """:func:`reece` with the values of a :class:`~terramech.soil.ReeceSoil` (unit weight ρ·g)."""
    return reece(z, width, soil.n, soil.kc_prime, soil.kphi_prime, soil.cohesion, soil.unit_weight)


# ----------------------------------------------------------------------------------- the other chapter-2 laws
def _power(z, modulus, n, context, modulus_name="k", modulus_unit="N/m^(n+2)"):
    z = _check_sinkage(z, context)
    n = _check_exponent(n, context)
    k = check(modulus_name, modulus, 0.0, None, low_inclusive=False, unit=modulus_unit, context=context)
    return k * z**n


def goriatchkin(z, k, n):
    """Goriatchkin's power law p = k·zⁿ [Pa] (thesis Eq 2.4).

    Parameters
    ----------
    z : float or array_like
        Sinkage [m], ``>= 0``.
    k : float
        Modulus of deformation [N/m^(n+2)], ``> 0``.
    n : float
        Exponent [-], ``> 0``.
    """
    return _power(z, k, n, "goriatchkin")


def bernstein(z, k):
    """Bernstein's law p = k·z^0.5 [Pa] (thesis Eq 2.3): :func:`goriatchkin` with n = 0.5; k [N/m^2.5]."""
    return _power(z, k, 0.5, "bernstein", modulus_unit="N/m^2.5")


def evans(z, width, q_max, a):
    """Evans's exponential law q = q_max·(1 − e^(−a·z/(2b))) [Pa] (thesis Eq 2.5).

    Parameters
    ----------
    z : float or array_like
        Sinkage [m], ``>= 0``.
    width : float or array_like
        Plate width b [m], ``> 0``.
    q_max : float
        Limiting pressure [Pa], ``> 0``.
    a : float
        Dimensionless rate constant [-], ``> 0``.
    """
    ctx = "evans"
    z = _check_sinkage(z, ctx)
    b = check("width", width, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    q_max = check("q_max", q_max, 0.0, None, low_inclusive=False, unit="Pa", context=ctx)
    a = check("a", a, 0.0, None, low_inclusive=False, unit="-", context=ctx)
    return q_max * -np.expm1(-a * z / (2.0 * b))


def youssef_ali(z, width, n, k1, k2, a, beta):
    """Youssef & Ali's law p = (K1 + a·B·K2)·βⁿ·(z/B)ⁿ [Pa] (thesis Eq 2.16).

    Parameters
    ----------
    z : float or array_like
        Sinkage [m], ``>= 0``.
    width : float or array_like
        Plate width B [m], ``> 0``.
    n : float
        Exponent [-], ``> 0``.
    k1 : float
        Shear value K1 [Pa].
    k2 : float
        Shear value K2 [Pa/m]; ``K1 + a·B·K2 > 0``.
    a, beta : float
        Dimensionless geometric constants [-], ``beta > 0``.
    """
    ctx = "youssef_ali"
    beta = check("beta", beta, 0.0, None, low_inclusive=False, unit="-", context=ctx)
    b = check("width", width, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    k = check("k1 + a*width*k2", np.asarray(k1, float) + np.asarray(a, float) * b * np.asarray(k2, float), 0.0,
              None, low_inclusive=False, unit="Pa", context=ctx)
    n = _check_exponent(n, ctx)
    z = _check_sinkage(z, ctx)
    return k * (beta * z / b) ** n


def wong_muskeg(z, kp, mm, plate_diameter):
    """Wong's law for organic terrain (muskeg) on a mat: p = kp·z + 4·mm·z²/D [Pa] (thesis Eq 2.17).

    Parameters
    ----------
    z : float or array_like
        Sinkage [m], ``>= 0``.
    kp : float
        Stiffness of the mat (peat) [Pa/m], ``>= 0``.
    mm : float
        Strength parameter of the surface mat [Pa/m], ``>= 0``.
    plate_diameter : float or array_like
        Diameter D of the (circular) plate [m], ``> 0``; for a rectangle use the hydraulic diameter 4·A/perimeter.
    """
    ctx = "wong_muskeg"
    z = _check_sinkage(z, ctx)
    kp = check("kp", kp, 0.0, None, unit="Pa/m", context=ctx)
    mm = check("mm", mm, 0.0, None, unit="Pa/m", context=ctx)
    d = check("plate_diameter", plate_diameter, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    return kp * z + 4.0 * mm * z * z / d


def kacigin_guskov(z, bearing_pressure, kz):
    """Kacigin & Guskov's hyperbolic law p = Bi·tanh(kz·z/Bi) [Pa] (thesis Eq 2.22, z = (Bi/kz)·artanh(p/Bi)).

    Parameters
    ----------
    z : float or array_like
        Sinkage [m], ``>= 0``.
    bearing_pressure : float
        Bearing capacity Bi [Pa] (the asymptote), ``> 0``.
    kz : float
        Initial stiffness [Pa/m] (dp/dz at z = 0), ``> 0``.
    """
    ctx = "kacigin_guskov"
    z = _check_sinkage(z, ctx)
    bi = check("bearing_pressure", bearing_pressure, 0.0, None, low_inclusive=False, unit="Pa", context=ctx)
    kz = check("kz", kz, 0.0, None, low_inclusive=False, unit="Pa/m", context=ctx)
    return bi * np.tanh(kz * z / bi)


def ageikin(z, width, youngs_modulus, bearing_pressure, a0, j_factor, q1):
    """Ageikin's law p = 2·E·B_H·z / (2·E·z + π·B_H·A0·B·J·Q1) [Pa] (thesis Eq 2.24).

    J is the coefficient of Ageikin's stress distribution σz = J·p/(1 + (z/(A0·B))²) (thesis Eq 2.23) and Q1 a
    further dimensionless coefficient of his paper; the thesis defines neither, so both are inputs.

    Parameters
    ----------
    z : float or array_like
        Sinkage [m], ``>= 0``.
    width : float or array_like
        Smaller plate side B [m], ``> 0``.
    youngs_modulus : float
        E [Pa], ``> 0``.
    bearing_pressure : float
        Bearing capacity B_H [Pa] (the asymptote), ``> 0``.
    a0, j_factor, q1 : float
        Ageikin's A0, J, Q1 [-], each ``> 0``.
    """
    ctx = "ageikin"
    z = _check_sinkage(z, ctx)
    b = check("width", width, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    e = check("youngs_modulus", youngs_modulus, 0.0, None, low_inclusive=False, unit="Pa", context=ctx)
    bh = check("bearing_pressure", bearing_pressure, 0.0, None, low_inclusive=False, unit="Pa", context=ctx)
    a0 = check("a0", a0, 0.0, None, low_inclusive=False, unit="-", context=ctx)
    jf = check("j_factor", j_factor, 0.0, None, low_inclusive=False, unit="-", context=ctx)
    q1 = check("q1", q1, 0.0, None, low_inclusive=False, unit="-", context=ctx)
    return 2.0 * e * bh * z / (2.0 * e * z + np.pi * bh * a0 * b * jf * q1)


def ding(z, ks, n0, n1, slip):
    """Ding et al.'s slip-dependent power law p = Ks·z^N, N = n0 + n1·i [Pa] (thesis Eq 2.39).

    Parameters
    ----------
    z : float or array_like
        Sinkage [m], ``>= 0``.
    ks : float
        Modulus Ks [N/m^(N+2)], ``> 0``.
    n0, n1 : float
        Exponent at zero slip [-] and its slip coefficient [-]; ``N = n0 + n1·i > 0``.
    slip : float or array_like
        Slip ratio i [-], ``-1 <= i < 1``.
    """
    ctx = "ding"
    i = check("slip", slip, -1.0, 1.0, unit="-", context=ctx)
    n = check("n0 + n1*slip", np.asarray(n0, float) + np.asarray(n1, float) * i, 0.0, None, low_inclusive=False,
              unit="-", context=ctx)
    return _power(z, ks, n, ctx, modulus_name="ks", modulus_unit="N/m^(N+2)")


def meirion_griffith_spenko(z, diameter, k_hat, n_hat, m_hat):
    """Meirion-Griffith & Spenko's small-wheel law p = k̂·z^n̂·D^m̂ [Pa] (thesis Eq 2.40).

    Parameters
    ----------
    z : float or array_like
        Sinkage [m], ``>= 0``.
    diameter : float or array_like
        Wheel diameter D [m], ``> 0``.
    k_hat : float
        Modulus k̂ [N/m^(n̂+m̂+2)], ``> 0``.
    n_hat : float
        Sinkage exponent n̂ [-], ``> 0``.
    m_hat : float
        Diameter exponent m̂ [-].
    """
    ctx = "meirion_griffith_spenko"
    d = check("diameter", diameter, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    m_hat = check("m_hat", m_hat, None, None, unit="-", context=ctx)
    return _power(z, k_hat, n_hat, ctx, modulus_name="k_hat", modulus_unit="N/m^(n+m+2)") * d**m_hat


def meirion_griffith_spenko_width(z, diameter, width, k_hat, n_hat, m_hat, a):
    """Meirion-Griffith & Spenko's width-dependent law p = k̂·z^n̂·D^m̂·a^(D/b) [Pa] (thesis Eq 2.42).

    The exponent of ``a`` is garbled in the thesis OCR ("a^{Q D/b}"); it is read here as D/b, the ratio of
    diameter to width, and kept a plain multiplicative term so that it can be changed when the 2014 paper is
    checked.  Along a wheel rim use z = r·(cos θ − cos θ0).

    Parameters
    ----------
    z, diameter, k_hat, n_hat, m_hat
        As :func:`meirion_griffith_spenko`.
    width : float or array_like
        Wheel width b [m], ``> 0``.
    a : float
        Width coefficient a [-], ``> 0``.
    """
    ctx = "meirion_griffith_spenko_width"
    b = check("width", width, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    a = check("a", a, 0.0, None, low_inclusive=False, unit="-", context=ctx)
    d = check("diameter", diameter, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    return meirion_griffith_spenko(z, d, k_hat, n_hat, m_hat) * a ** (d / b)


__all__ += ["reece_k1k2", "goriatchkin", "bernstein", "evans", "youssef_ali", "wong_muskeg", "kacigin_guskov",
            "ageikin", "ding", "meirion_griffith_spenko", "meirion_griffith_spenko_width"]


# ---------------------------------------------------------------------------------------------- dispatch
#: Plate laws that take a soil object: name → (function of (z, width, length, soil), soil type it needs).
PLATE_LAWS = {
    "lsa": (lambda z, width, length, soil: lsa_for_soil(z, width, length, soil), Soil),
    "bekker": (lambda z, width, length, soil: bekker_for_soil(z, width, soil), BekkerSoil),
    "reece": (lambda z, width, length, soil: reece_for_soil(z, width, soil), ReeceSoil),
}


def plate_pressure(z, width, length, soil, law: str = "lsa"):
    """Pressure [Pa] of a B × L plate at sinkage z under the named law (pvlib-style ``model=`` dispatch).

    ``lsa`` (thesis Eq 2.25) needs a :class:`~terramech.soil.Soil`; ``bekker`` (Eq 2.6) a
    :class:`~terramech.soil.BekkerSoil` and ``reece`` (Eq 2.14/2.15) a :class:`~terramech.soil.ReeceSoil`;
    the classical laws use only the smaller side ``width`` (they are blind to the length, thesis §6.2).

    Raises
    ------
    ParameterError
        For an unknown law or a soil of the wrong kind for it.
    """
    try:
        func, kind = PLATE_LAWS[law]
    except KeyError:
        raise ParameterError("law", law, "one of " + ", ".join(repr(k) for k in PLATE_LAWS), "plate_pressure") \
            from None
    if not isinstance(soil, kind):
        raise ParameterError("soil", type(soil).__name__, f"a {kind.__name__} for law {law!r}", "plate_pressure")
    if law != "lsa":
        _check_plate(width, length, "plate_pressure")
    return func(z, width, length, soil)


__all__ += ["PLATE_LAWS", "plate_pressure"]
