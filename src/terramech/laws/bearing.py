"""Bearing capacity (Terzaghi / Meyerhof / Vesić) and the static vertical stiffness of a rigid footing.

These are the plastic and elastic limits of the LSA pressure–sinkage law (design note §3) and the check of the
finite-element plate model (thesis Eq 3.1).  All functions are vectorised (NumPy broadcasting) and SI.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError
from ._checks import check, check_angle

__all__ = ["bearing_capacity_factors", "shape_factors", "bearing_capacity", "gazetas_vertical_stiffness"]

#: Largest tanφ (φ ≈ 89.71°) for which Nq = e^(π·tanφ)·tan²(π/4 + φ/2) stays well inside double precision.
_MAX_TAN = 200.0
#: Below this tanφ, Nc is its limit π + 2 (the next term, 13.2·tanφ, is then below double precision).
_SMALL_TAN = 1e-17


def _factors(phi):
    """Nc, Nq, Nγ of a (validated) friction angle [rad], scalar or array.

    Nq − 1 is evaluated as expm1(π·tanφ + 2·asinh(tanφ)) (ln tan(π/4 + φ/2) = asinh(tanφ)), so that Nc =
    (Nq − 1)/tanφ keeps full precision as φ → 0 instead of cancelling.
    """
    t = np.tan(phi)
    if np.max(t) > _MAX_TAN:
        bad = float(np.max(phi))
        limit = math.degrees(math.atan(_MAX_TAN))
        raise ParameterError("friction_angle", bad, f"friction_angle <= {limit:.2f} deg for bearing capacity factors "
                             f"(Nq = e^(π·tanφ)·… overflows; got {math.degrees(bad):g} deg)")
    nq_minus_1 = np.expm1(np.pi * t + 2.0 * np.arcsinh(t))
    nq = nq_minus_1 + 1.0
    small = t < _SMALL_TAN
    nc = np.where(small, np.pi + 2.0, nq_minus_1 / np.where(small, 1.0, t))
    ngamma = 2.0 * (nq + 1.0) * t
    if np.ndim(phi) == 0:
        return float(nc), float(nq), float(ngamma)
    return nc, nq, ngamma


def bearing_capacity_factors(friction_angle):
    """Bearing capacity factors Nc, Nq, Nγ [-] (design note §3; Prandtl–Reissner, Vesić 1973).

    Nq = e^(π·tanφ)·tan²(π/4 + φ/2),  Nc = (Nq − 1)·cotφ (π + 2 at φ = 0, the continuous limit),
    Nγ = 2·(Nq + 1)·tanφ (Vesić 1973).

    Parameters
    ----------
    friction_angle : float or array_like
        Internal friction angle φ [rad], ``0 <= φ < π/2``.

    Returns
    -------
    (Nc, Nq, Ngamma) : tuple of float or ndarray
        The three factors, each broadcast like ``friction_angle``.

    References
    ----------
    Vesić, A. S. (1973). Analysis of ultimate loads of shallow foundations. J. Soil Mech. Found. Div. ASCE 99(1).
    """
    return _factors(check_angle("friction_angle", friction_angle))


def _shape(phi, width, length, nc, nq):
    ratio = width / length
    return 1.0 + ratio * nq / nc, 1.0 + ratio * np.tan(phi), 1.0 - 0.4 * ratio


def _check_plate(width, length, context="", *, strip_ok=False):
    """Validate plate sides 0 < width <= length [m]; ``strip_ok`` lets ``length`` be ``inf`` (a strip)."""
    width = check("width", width, 0.0, None, low_inclusive=False, unit="m", context=context)
    if strip_ok and np.any(np.isposinf(length)):
        finite = np.where(np.isposinf(length), 1.0, length)
        check("length", finite, 0.0, None, low_inclusive=False, unit="m (or inf for a strip)", context=context)
        length = np.inf if np.ndim(length) == 0 else np.asarray(length, dtype=float)
    else:
        length = check("length", length, 0.0, None, low_inclusive=False, unit="m", context=context)
    if np.any(np.asarray(width) > np.asarray(length)):
        w, l_ = np.broadcast_arrays(width, length)
        k = np.flatnonzero(w > l_)[0]
        raise ParameterError("width", float(w.flat[k]),
                             f"width <= length = {float(l_.flat[k]):g} m (width is the smaller side B)", context)
    return width, length


def shape_factors(friction_angle, width, length):
    """De Beer / Vesić shape factors sc, sq, sγ [-] of a B × L footing (design note §3).

    sc = 1 + (B/L)·Nq/Nc,  sq = 1 + (B/L)·tanφ,  sγ = 1 − 0.4·B/L.

    Parameters
    ----------
    friction_angle : float or array_like
        φ [rad], ``0 <= φ < π/2``.
    width : float or array_like
        Smaller side B [m], ``0 < B <= L``.
    length : float or array_like
        Larger side L [m] (``np.inf`` for a strip).

    Returns
    -------
    (sc, sq, sgamma) : tuple of float or ndarray
    """
    phi = check_angle("friction_angle", friction_angle)
    width, length = _check_plate(width, length, strip_ok=True)
    nc, nq, _ = _factors(phi)
    return _shape(phi, width, length, nc, nq)


def bearing_capacity(cohesion, friction_angle, unit_weight, width, length, surcharge=0.0):
    """Ultimate bearing pressure q [Pa] of a B × L footing (design note §3, thesis Eq 2.25's Bi).

    q = c·Nc·sc + surcharge·Nq·sq + ½·γ·B·Nγ·sγ.

    Parameters
    ----------
    cohesion : float or array_like
        Cohesion c [Pa], ``c >= 0``.
    friction_angle : float or array_like
        φ [rad], ``0 <= φ < π/2``.
    unit_weight : float or array_like
        Unit weight γ = ρ·g [N/m³], ``γ >= 0``.
    width, length : float or array_like
        Footing sides B <= L [m] (``length = np.inf`` for a strip).
    surcharge : float or array_like
        Overburden pressure at the footing base [Pa] (γ·z for a plate sunk to z), ``>= 0``.

    Returns
    -------
    q : float or ndarray
        Ultimate bearing pressure [Pa].
    """
    c = check("cohesion", cohesion, 0.0, None, unit="Pa")
    gamma = check("unit_weight", unit_weight, 0.0, None, unit="N/m3")
    q0 = check("surcharge", surcharge, 0.0, None, unit="Pa")
    phi = check_angle("friction_angle", friction_angle)
    width, length = _check_plate(width, length, strip_ok=True)
    nc, nq, ng = _factors(phi)
    sc, sq, sg = _shape(phi, width, length, nc, nq)
    return c * nc * sc + q0 * nq * sq + 0.5 * gamma * width * ng * sg


def gazetas_vertical_stiffness(youngs_modulus, poisson_ratio, width, length):
    """Static vertical stiffness K_z [N/m] of a rigid B × L rectangular footing on an elastic half-space.

    Gazetas (1991): K_z = G·L/(1 − ν)·(0.73 + 1.54·χ^0.75), χ = B/L, G = E/(2(1 + ν)), with B, L the full sides
    (Gazetas writes 2L for the length and χ = A_b/(4L²) with half-sides).  The thesis checks its FE plate against
    this stiffness (thesis Eq 3.1, printed in the equivalent-circle form 4·G·R0/(1 − ν), R0 = sqrt(B·L/π); the two
    agree within 1 % for a square).

    Parameters
    ----------
    youngs_modulus : float or array_like
        E [Pa], ``> 0``.
    poisson_ratio : float or array_like
        ν [-], ``0 <= ν < 0.5``.
    width, length : float or array_like
        Sides B <= L [m].

    Returns
    -------
    K_z : float or ndarray
        Vertical stiffness [N/m].

    References
    ----------
    Gazetas, G. (1991). Formulas and charts for impedances of surface and embedded foundations. J. Geotech. Eng.
    ASCE 117(9), 1363–1381.
    """
    e = check("youngs_modulus", youngs_modulus, 0.0, None, low_inclusive=False, unit="Pa")
    nu = check("poisson_ratio", poisson_ratio, 0.0, 0.5, unit="-")
    width, length = _check_plate(width, length)
    g = e / (2.0 * (1.0 + nu))
    return g * length / (1.0 - nu) * (0.73 + 1.54 * (width / length) ** 0.75)
