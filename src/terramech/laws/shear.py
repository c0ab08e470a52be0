"""Shear stress – shear displacement laws τ(j, p) of thesis chapter 2 (design note §4).

Vectorised, SI: shear displacement ``j`` [m], normal pressure [Pa], stresses [Pa].  Every law is odd in ``j``
(τ = sign(j)·f(|j|)), so a skidding wheel (j < 0) shears the other way, as design note §4 asks.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from ._checks import check, check_angle

__all__ = ["shear_strength", "janosi_hanamoto", "wong_hump", "wong_oida", "kacigin_guskov", "pokrovsky",
           "lyasko_shear_modulus", "shear_displacement", "towed_max_stress_angle", "towed_shear_displacement"]

#: Friction-angle range [deg] of Lyasko's K0 correlation (thesis Eq 2.19).
LYASKO_K0_RANGE_DEG = (15.0, 40.0)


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


def _odd(j, shape):
    """sign(j)·shape(|j|) as float or array (every shear law here is odd in j, design note §4)."""
    j = np.asarray(j, dtype=float)
    out = np.sign(j) * shape(np.abs(j))
    return float(out) if np.ndim(out) == 0 else out


def wong_hump(j, pressure, cohesion, friction_angle, shear_modulus_hump):
    """Wong's "hump" law τ = τmax·(j/Kw)·e^(1 − j/Kw) [Pa] (thesis Eq 2.20), odd in j.

    The peak τmax = c + p·tanφ is reached at j = Kw; beyond it the stress decays to zero.

    Parameters
    ----------
    j : float or array_like
        Shear displacement [m].
    pressure, cohesion, friction_angle
        As :func:`janosi_hanamoto`.
    shear_modulus_hump : float
        Kw [m], the displacement at the peak, ``> 0``.
    """
    kw = _shear_modulus("shear_modulus_hump", shear_modulus_hump, "wong_hump")
    tmax = shear_strength(pressure, cohesion, friction_angle)
    return _odd(j, lambda a: tmax * (a / kw) * np.exp(1.0 - a / kw))


def wong_oida(j, pressure, cohesion, friction_angle, shear_modulus_hump, residual_ratio):
    """Wong–Oida law: a peak τmax at j = Kw that falls to the residual Kr·τmax [Pa] (thesis Eq 2.21).

    τ = τmax·Kr·{1 + [1/(Kr·(1 − 1/e)) − 1]·e^(1 − j/Kw)}·(1 − e^(−j/Kw)), odd in j; this is the form of design
    note §4 (the thesis OCR swaps the exponents).

    Parameters
    ----------
    j, pressure, cohesion, friction_angle
        As :func:`janosi_hanamoto`.
    shear_modulus_hump : float
        Kw [m], the displacement at the peak, ``> 0``.
    residual_ratio : float
        Kr = τ_residual/τmax [-], ``0 < Kr <= 1``.
    """
    ctx = "wong_oida"
    kw = _shear_modulus("shear_modulus_hump", shear_modulus_hump, ctx)
    kr = check("residual_ratio", residual_ratio, 0.0, 1.0, low_inclusive=False, high_inclusive=True, unit="-",
               context=ctx)
    tmax = shear_strength(pressure, cohesion, friction_angle)
    amp = 1.0 / (kr * (1.0 - np.exp(-1.0))) - 1.0
    return _odd(j, lambda a: tmax * kr * (1.0 + amp * np.exp(1.0 - a / kw)) * -np.expm1(-a / kw))


def kacigin_guskov(j, pressure, fm, fk, k_tau):
    """Kacigin & Guskov's shear law τ = fm·p·[1 + fk/cosh(j/kτ)]·tanh(j/kτ) [Pa] (thesis Eq 2.26), odd in j.

    Parameters
    ----------
    j : float or array_like
        Shear displacement [m].
    pressure : float or array_like
        Normal pressure p [Pa].
    fm : float
        Residual friction coefficient [-], ``> 0``.
    fk : float
        Peak excess coefficient [-], ``>= 0`` (0: no hump).
    k_tau : float
        Shear modulus kτ [m], ``> 0``.
    """
    ctx = "kacigin_guskov"
    fm = check("fm", fm, 0.0, None, low_inclusive=False, unit="-", context=ctx)
    fk = check("fk", fk, 0.0, None, unit="-", context=ctx)
    kt = _shear_modulus("k_tau", k_tau, ctx)
    p = np.asarray(pressure, dtype=float)
    return _odd(j, lambda a: fm * p * (1.0 + fk / np.cosh(a / kt)) * np.tanh(a / kt))


def pokrovsky(j, c1, c2, c3, c4):
    """Pokrovsky / Vasil'ev law τ = [C1·e^(−C3·j) + C2]·[1 − e^(−C4·j)] [Pa] (thesis Eq 2.27), odd in j.

    C1 = 0, C2 = τmax, C4 = 1/K gives Janosi–Hanamoto (Eq 2.18).

    Parameters
    ----------
    j : float or array_like
        Shear displacement [m].
    c1 : float or array_like
        Peak excess C1L [Pa].
    c2 : float or array_like
        Residual strength C2L [Pa].
    c3 : float
        Decay rate of the peak C3L [1/m], ``>= 0``.
    c4 : float
        Rise rate C4L [1/m], ``> 0``.
    """
    ctx = "pokrovsky"
    c3 = check("c3", c3, 0.0, None, unit="1/m", context=ctx)
    c4 = check("c4", c4, 0.0, None, low_inclusive=False, unit="1/m", context=ctx)
    c1 = np.asarray(c1, dtype=float)
    c2 = np.asarray(c2, dtype=float)
    return _odd(j, lambda a: (c1 * np.exp(-c3 * a) + c2) * -np.expm1(-c4 * a))


def lyasko_shear_modulus(friction_angle):
    """Lyasko's estimate of the shear deformation modulus K0 = 0.0039·φ[deg] − 0.055 [m] (thesis Eq 2.19).

    Stated for 15° <= φ <= 40° only (K0 = 3.5 mm ... 101 mm); outside that range it is refused.

    Parameters
    ----------
    friction_angle : float or array_like
        φ [rad].

    Returns
    -------
    K0 : float or ndarray
        Shear deformation modulus [m].

    Raises
    ------
    ParameterError
        If φ is outside 15°–40°.
    """
    lo, hi = LYASKO_K0_RANGE_DEG
    deg = np.degrees(np.asarray(friction_angle, dtype=float))
    # 1e-9 deg of slack so that math.radians(15) (= 14.999999999999998 deg back) is accepted
    deg = check("friction_angle [deg]", deg if deg.ndim else float(deg), lo - 1e-9, hi + 1e-9,
                high_inclusive=True,
                unit="deg (range of Lyasko's correlation, thesis Eq 2.19)", context="lyasko_shear_modulus")
    return 0.0039 * deg - 0.055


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


def _skid(slip, context):
    return check("slip", slip, -1.0, 0.0, high_inclusive=True, unit="- (towed wheel: skid, slip <= 0)",
                 context=context)


def towed_max_stress_angle(friction_angle, slip):
    """Angle θM [rad] of the largest radial stress under a towed rigid wheel (Wong–Reece 1967b, thesis Eq 2.31).

    tan(45° − φ/2) = (cos θM − 1/(1 + i_s))/sin θM, with the thesis's skid i_s = V/(ω·R) − 1 = −i in the slip
    convention of design note §1, so 1 + i_s = 1 − i.  Solved in closed form:
    θM = acos(cos δ/(1 − i)) − δ, δ = π/4 − φ/2.  θM = 0 at zero slip and moves forward as the skid grows.

    Parameters
    ----------
    friction_angle : float or array_like
        φ [rad], ``0 <= φ < π/2``.
    slip : float or array_like
        Slip ratio i [-] of the towed wheel, ``-1 <= i <= 0`` (skid).

    Returns
    -------
    theta_m : float or ndarray
        θM [rad], ``>= 0``.
    """
    phi = check_angle("friction_angle", friction_angle, context="towed_max_stress_angle")
    i = _skid(slip, "towed_max_stress_angle")
    delta = np.pi / 4 - 0.5 * np.asarray(phi)
    out = np.arccos(np.cos(delta) / (1.0 - i)) - delta
    return float(out) if np.ndim(out) == 0 else out


def towed_shear_displacement(theta, entry_angle, max_stress_angle, slip, radius):
    """Shear displacement j(θ) [m] under a towed rigid wheel (Wong–Reece 1967b, thesis Eq 2.32, 2.33).

    With 1 + i_s = 1 − i (see :func:`towed_max_stress_angle`):

    - front, θM <= θ <= θ0:  j = R·{(θ0 − θ)·[1 + K_U·(1 − i)] − (1 − i)·(sin θ0 − sin θ)},
      K_U = [(1 − i)·(sin θ0 − sin θM)/(θ0 − θM) − 1]/(1 − i)  (Eq 2.33), so that j(θ0) = j(θM) = 0;
    - rear, θ < θM:  j = R·[(θM − θ) − (1 − i)·(sin θM − sin θ)].

    Parameters
    ----------
    theta : float or array_like
        Angle [rad] (design note §1).
    entry_angle : float
        θ0 [rad], ``> θM``.
    max_stress_angle : float
        θM [rad] (:func:`towed_max_stress_angle`).
    slip : float
        Slip ratio i [-], ``-1 <= i <= 0``.
    radius : float
        R [m], ``> 0``.
    """
    ctx = "towed_shear_displacement"
    r = check("radius", radius, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    i = _skid(slip, ctx)
    th0 = float(entry_angle)
    thm = float(max_stress_angle)
    if not th0 > thm:
        raise ParameterError("entry_angle", th0, f"entry_angle > max_stress_angle = {thm:g} rad", ctx)
    f = 1.0 - i
    k_u = (f * (np.sin(th0) - np.sin(thm)) / (th0 - thm) - 1.0) / f
    theta = np.asarray(theta, dtype=float)
    front = r * ((th0 - theta) * (1.0 + k_u * f) - f * (np.sin(th0) - np.sin(theta)))
    rear = r * ((thm - theta) - f * (np.sin(thm) - np.sin(theta)))
    j = np.where(theta >= thm, front, rear)
    return float(j) if j.ndim == 0 else j
