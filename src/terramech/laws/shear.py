"""Shear stress – shear displacement laws τ(j, p) of thesis chapter 2 (design note §4).

Vectorised, SI: shear displacement ``j`` [m], normal pressure [Pa], stresses [Pa].  Every law is odd in ``j``
(τ = sign(j)·f(|j|)), so a skidding wheel (j < 0) shears the other way, as design note §4 asks.
"""

from __future__ import annotations

import numpy as np

from ._checks import check, check_angle

__all__ = ["shear_strength", "janosi_hanamoto", "shear_displacement"]


def shear_strength(pressure, cohesion, friction_angle):
    """Mohr-Coulomb shear strength τmax = c + p·tanφ [Pa] (thesis Eq 2.18, first bracket).

    Parameters
    ----------
    pressure : float or array_like
        Normal pressure p [Pa] (compression positive).
    cohesion : float or array_like
        c [Pa], ``>= 0``.
    friction_angle : float or array_like
        φ [rad], ``0 <= φ < π/2``.

    Returns
    -------
    tau_max : float or ndarray
        [Pa].
    """
    c = check("cohesion", cohesion, 0.0, None, unit="Pa", context="shear_strength")
    phi = check_angle("friction_angle", friction_angle, context="shear_strength")
    return c + np.asarray(pressure, dtype=float) * np.tan(phi) if np.ndim(pressure) else c + float(
        pressure) * np.tan(phi)


def _shear_modulus(name, value, context):
    return check(name, value, 0.0, None, low_inclusive=False, unit="m", context=context)


def janosi_hanamoto(j, pressure, cohesion, friction_angle, shear_modulus):
    """Janosi–Hanamoto shear law τ = sign(j)·τmax·(1 − e^(−|j|/K)) [Pa] (thesis Eq 2.18).

    Parameters
    ----------
    j : float or array_like
        Shear displacement [m] (negative under skid).
    pressure : float or array_like
        Normal pressure p [Pa].
    cohesion : float
        c [Pa], ``>= 0``.
    friction_angle : float
        φ [rad], ``0 <= φ < π/2``.
    shear_modulus : float
        Shear deformation modulus K [m], ``> 0``.

    Returns
    -------
    tau : float or ndarray
        Shear stress [Pa], odd in ``j``.
    """
    k = _shear_modulus("shear_modulus", shear_modulus, "janosi_hanamoto")
    j = np.asarray(j, dtype=float)
    tau = shear_strength(pressure, cohesion, friction_angle) * np.sign(j) * -np.expm1(-np.abs(j) / k)
    return float(tau) if np.ndim(tau) == 0 else tau


def shear_displacement(theta, entry_angle, slip, radius):
    """Shear displacement j(θ) [m] along a driven rigid wheel (Wong–Reece, thesis Eq 2.30).

    j = R·[(θ0 − θ) − (1 − i)·(sin θ0 − sin θ)].

    Parameters
    ----------
    theta : float or array_like
        Angle from the vertical through the axle [rad], positive towards the direction of travel (design §1).
    entry_angle : float or array_like
        Entry angle θ0 [rad].
    slip : float or array_like
        Slip ratio i [-], ``-1 <= i < 1`` (negative under skid).
    radius : float or array_like
        Wheel radius R [m], ``> 0``.

    Returns
    -------
    j : float or ndarray
        Shear displacement [m].
    """
    r = check("radius", radius, 0.0, None, low_inclusive=False, unit="m", context="shear_displacement")
    i = check("slip", slip, -1.0, 1.0, unit="-", context="shear_displacement")
    theta = np.asarray(theta, dtype=float)
    theta0 = np.asarray(entry_angle, dtype=float)
    j = r * ((theta0 - theta) - (1.0 - i) * (np.sin(theta0) - np.sin(theta)))
    return float(j) if np.ndim(j) == 0 else j
