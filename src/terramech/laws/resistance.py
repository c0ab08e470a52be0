"""Closed-form resistances of plates and wheels (Bekker, Gee-Clough, Hetherington–Littleton; thesis §2.2.2, §2.3.3).

Vectorised, SI: loads and resistances [N], lengths [m], pressures [Pa].  Bekker's moduli enter as the product
``kc + b·kφ`` = b·(kc/b + kφ) (thesis Eq 2.6).
"""

from __future__ import annotations

import math

import numpy as np

from ._checks import check, check_angle
from .bearing import _factors

__all__ = [
    "bekker_plate_sinkage", "bekker_plate_compaction_resistance", "bekker_towed_sinkage",
    "bekker_wheel_compaction_resistance", "bekker_tyre_compaction_resistance", "bulldozing_resistance",
    "tyre_flexing_resistance", "total_rolling_resistance", "gee_clough_compaction_resistance",
    "gee_clough_skid_cohesive", "gee_clough_skid_frictional", "hetherington_littleton_resistance",
]


def _bekker_args(width, n, kc, kphi, context):
    b = check("width", width, 0.0, None, low_inclusive=False, unit="m", context=context)
    n = check("n", n, 0.0, None, low_inclusive=False, unit="-", context=context)
    k = check("kc + width*kphi", np.asarray(kc, float) + b * np.asarray(kphi, float), 0.0, None,
              low_inclusive=False, unit="N/m^(n+1)", context=context)
    return b, n, k


def _load(name, value, context):
    return check(name, value, 0.0, None, unit="N", context=context)


def bekker_plate_sinkage(load, width, length, n, kc, kphi):
    """Sinkage z [m] of a uniformly loaded b × l plate under Bekker's law: z = (W/(l·(kc + b·kφ)))^(1/n).

    Parameters
    ----------
    load : float or array_like
        Vertical load W [N], ``>= 0``.
    width : float or array_like
        Width b [m] (the side that enters kc/b), ``> 0``.
    length : float or array_like
        Length l [m], ``> 0``.
    n, kc, kphi : float
        Bekker's values (thesis Eq 2.6).
    """
    ctx = "bekker_plate_sinkage"
    w = _load("load", load, ctx)
    length = check("length", length, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    _, n, k = _bekker_args(width, n, kc, kphi, ctx)
    return (w / (length * k)) ** (1.0 / n)


def bekker_plate_compaction_resistance(load, width, length, n, kc, kphi):
    """Compaction resistance Rc [N] of a towed b × l plate (Bekker, thesis Eq 2.7).

    Rc = (W/l)^((n+1)/n) / ((n + 1)·(kc + b·kφ)^(1/n)), the work b·∫₀^z p dz of making a rut of depth z per unit
    travel.

    Parameters
    ----------
    load, width, length, n, kc, kphi
        As :func:`bekker_plate_sinkage`.
    """
    ctx = "bekker_plate_compaction_resistance"
    w = _load("load", load, ctx)
    length = check("length", length, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    _, n, k = _bekker_args(width, n, kc, kphi, ctx)
    return (w / length) ** ((n + 1.0) / n) / ((n + 1.0) * k ** (1.0 / n))


def _check_diameter(diameter, context):
    return check("diameter", diameter, 0.0, None, low_inclusive=False, unit="m", context=context)


def _check_wheel_exponent(n, context):
    return check("n", n, 0.0, 3.0, low_inclusive=False, unit="- (Bekker's wheel forms need n < 3)",
                 context=context)


def bekker_towed_sinkage(load, width, diameter, n, kc, kphi):
    """Sinkage z0 [m] of a towed rigid wheel (Bekker, thesis Eq 2.9).

    z0 = [3·W / ((3 − n)·(kc + b·kφ)·√D)]^(2/(2n+1)).  Bekker's closed form of the vertical balance
    W = b·∫ p dx over the front arc x² ≈ D·(z0 − z): it replaces the exact B(n + 1, 1/2)/2 by (3 − n)/3, so it is
    exact for n = 0 and n = 1 and within 9 % in sinkage for 0.1 <= n <= 1.5 (8.5 % at n = 1.5).

    Parameters
    ----------
    load : float or array_like
        Vertical load W [N], ``>= 0``.
    width : float or array_like
        Wheel width b [m], ``> 0``.
    diameter : float or array_like
        Wheel diameter D [m], ``> 0``.
    n, kc, kphi : float
        Bekker's values, ``0 < n < 3``.
    """
    ctx = "bekker_towed_sinkage"
    w = _load("load", load, ctx)
    d = _check_diameter(diameter, ctx)
    n = _check_wheel_exponent(n, ctx)
    _, n, k = _bekker_args(width, n, kc, kphi, ctx)
    return (3.0 * w / ((3.0 - n) * k * np.sqrt(d))) ** (2.0 / (2.0 * n + 1.0))


def bekker_wheel_compaction_resistance(load, width, diameter, n, kc, kphi):
    """Compaction resistance Rc [N] of a towed rigid wheel (Bekker, thesis Eq 2.8).

    Rc = (3W/√D)^((2n+2)/(2n+1)) / [(3 − n)^((2n+2)/(2n+1))·(n + 1)·(kc + b·kφ)^(1/(2n+1))]
    = (kc + b·kφ)·z0^(n+1)/(n + 1) with z0 of :func:`bekker_towed_sinkage`.

    Parameters
    ----------
    load, width, diameter, n, kc, kphi
        As :func:`bekker_towed_sinkage`.
    """
    ctx = "bekker_wheel_compaction_resistance"
    w = _load("load", load, ctx)
    d = _check_diameter(diameter, ctx)
    n = _check_wheel_exponent(n, ctx)
    _, n, k = _bekker_args(width, n, kc, kphi, ctx)
    e = (2.0 * n + 2.0) / (2.0 * n + 1.0)
    return (3.0 * w / np.sqrt(d)) ** e / ((3.0 - n) ** e * (n + 1.0) * k ** (1.0 / (2.0 * n + 1.0)))


def bekker_tyre_compaction_resistance(ground_pressure, width, n, kc, kphi):
    """Compaction resistance Rc [N] of a pneumatic tyre with a flat contact patch (Bekker, thesis Eq 2.13).

    Rc = b·p_gr^((n+1)/n) / ((n + 1)·(kc/b + kφ)^(1/n)): the flat patch at ground pressure p_gr sinks
    z = (p_gr/(kc/b + kφ))^(1/n).

    Parameters
    ----------
    ground_pressure : float or array_like
        Average ground pressure p_gr [Pa] (inflation plus carcass), ``>= 0``.
    width : float or array_like
        Tyre width b [m], ``> 0``.
    n, kc, kphi : float
        Bekker's values.
    """
    ctx = "bekker_tyre_compaction_resistance"
    p = check("ground_pressure", ground_pressure, 0.0, None, unit="Pa", context=ctx)
    b, n, k = _bekker_args(width, n, kc, kphi, ctx)
    return b * p ** ((n + 1.0) / n) / ((n + 1.0) * (k / b) ** (1.0 / n))


def bulldozing_resistance(sinkage, width, diameter, cohesion, friction_angle, unit_weight):
    """Bulldozing resistance Rb [N] of a wheel pushing soil ahead (Bekker 1960, thesis Eq 2.10).

    Rb = b·sin(α + φ)/(2·sin α·cos φ)·(2·z·c·Kc + γ·z²·Kγ) + l0³·γ·(π/2 − φ)/3 + c·π·l0²/180
    + c·l0²·tan(π/4 + φ/2),

    with α = acos(1 − 2z/D) the entry angle of the soil wedge, l0 = z·tan²(π/4 − φ/2) the distance of the rupture
    line, Kc = (Nc − tanφ)·cos²φ, Kγ = (2·Nγ/tanφ + 1)·cos²φ (Nc, Nγ of
    :func:`~terramech.laws.bearing.bearing_capacity_factors`; 2·Nγ/tanφ = 4·(Nq + 1), finite at φ = 0).  The
    printed second term π·l0³·γ·(90 − φ°)/540 is written with φ in radians; the third, c·π·l0²/180, is kept as
    printed in the thesis (after Bekker 1960; not checked against the original).

    Parameters
    ----------
    sinkage : float or array_like
        Sinkage z [m], ``0 <= z <= D/2`` (above the axle).
    width : float or array_like
        Wheel width b [m], ``> 0``.
    diameter : float or array_like
        Wheel diameter D [m], ``> 0``.
    cohesion : float
        c [Pa], ``>= 0``.
    friction_angle : float
        φ [rad], ``0 <= φ < π/2``.
    unit_weight : float
        γ = ρ·g [N/m³], ``>= 0``.
    """
    ctx = "bulldozing_resistance"
    d = _check_diameter(diameter, ctx)
    z = check("sinkage / diameter", np.asarray(sinkage, float) / d, 0.0, 0.5, high_inclusive=True,
              unit="- (sinkage at most the wheel radius)", context=ctx) * d
    b = check("width", width, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    c = check("cohesion", cohesion, 0.0, None, unit="Pa", context=ctx)
    phi = float(check_angle("friction_angle", friction_angle, context=ctx))
    gamma = check("unit_weight", unit_weight, 0.0, None, unit="N/m3", context=ctx)
    nc, nq, _ = _factors(phi)
    cos2 = math.cos(phi) ** 2
    kc_ = (nc - math.tan(phi)) * cos2
    kg_ = (4.0 * (nq + 1.0) + 1.0) * cos2
    alpha = np.arccos(1.0 - 2.0 * z / d)
    l0 = z * math.tan(math.pi / 4 - phi / 2) ** 2
    with np.errstate(invalid="ignore", divide="ignore"):
        wedge = np.where(z > 0, b * np.sin(alpha + phi) / (2.0 * np.sin(alpha) * math.cos(phi)), 0.0)
    return (wedge * (2.0 * z * c * kc_ + gamma * z * z * kg_) + l0**3 * gamma * (math.pi / 2 - phi) / 3.0
            + c * math.pi * l0**2 / 180.0 + c * l0**2 * math.tan(math.pi / 4 + phi / 2))


def tyre_flexing_resistance(width, diameter, ground_pressure, deflection, section_height, ke=15.0):
    """Resistance Rt [N] from the hysteresis of a flexing tyre (Bekker & Semonin 1975, thesis Eq 2.11).

    Rt = 3.581·b·D²·p_gr·ε·(0.0349·α − sin 2α) / (α·(D − 2δ)), with α = acos((D − 2δ)/D) in degrees (so
    0.0349·α = 2·α_rad) and ε = 1 − e^(−ke·δ/h).

    Parameters
    ----------
    width : float or array_like
        Tyre width b [m], ``> 0``.
    diameter : float or array_like
        Tyre diameter D [m], ``> 0``.
    ground_pressure : float or array_like
        p_gr [Pa], ``>= 0``.
    deflection : float or array_like
        Tyre deflection δ [m], ``0 < δ < D/2``.
    section_height : float or array_like
        Section height h [m], ``> 0``.
    ke : float
        Bekker & Semonin's coefficient [-] (15 for bias-ply tyres), ``> 0``.
    """
    ctx = "tyre_flexing_resistance"
    b = check("width", width, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    d = _check_diameter(diameter, ctx)
    p = check("ground_pressure", ground_pressure, 0.0, None, unit="Pa", context=ctx)
    delta = check("deflection / diameter", np.asarray(deflection, float) / d, 0.0, 0.5, low_inclusive=False,
                  unit="-", context=ctx) * d
    h = check("section_height", section_height, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    ke = check("ke", ke, 0.0, None, low_inclusive=False, unit="-", context=ctx)
    alpha_deg = np.degrees(np.arccos((d - 2.0 * delta) / d))
    eps = -np.expm1(-ke * delta / h)
    return 3.581 * b * d**2 * p * eps * (0.0349 * alpha_deg - np.sin(np.radians(2.0 * alpha_deg))) / (
        alpha_deg * (d - 2.0 * delta))


def total_rolling_resistance(compaction, bulldozing=0.0, flexing=0.0):
    """Total rolling resistance R_tot = Rc + Rb + Rt [N] (thesis Eq 2.12); each term ``>= 0``."""
    ctx = "total_rolling_resistance"
    return (check("compaction", compaction, 0.0, None, unit="N", context=ctx)
            + check("bulldozing", bulldozing, 0.0, None, unit="N", context=ctx)
            + check("flexing", flexing, 0.0, None, unit="N", context=ctx))


def gee_clough_compaction_resistance(load, width, diameter, n, kc, kphi, skid):
    """Gee-Clough's compaction resistance of a towed wheel with skid [N], as printed in thesis Eq 2.34.

    Rc = Rc_Bekker(2.8) / (1 + i)^(n/(2n+1)), where i is the skid of :func:`gee_clough_skid_cohesive` or
    :func:`gee_clough_skid_frictional` (as printed those are positive; read as the skid magnitude
    i_s = V/(ω·R) − 1 = −i of design note §1).  The thesis states no sign convention and Gee-Clough (1976) could
    not be checked: the direction of the correction (here Rc decreases as the skid magnitude grows) is therefore
    unverified.

    Parameters
    ----------
    load, width, diameter, n, kc, kphi
        As :func:`bekker_wheel_compaction_resistance`.
    skid : float or array_like
        Gee-Clough's skid i [-], ``0 <= i < 1``.
    """
    i = check("skid", skid, 0.0, 1.0, unit="- (Gee-Clough's skid magnitude)",
              context="gee_clough_compaction_resistance")
    n = _check_wheel_exponent(n, "gee_clough_compaction_resistance")
    rc = bekker_wheel_compaction_resistance(load, width, diameter, n, kc, kphi)
    return rc / (1.0 + i) ** (n / (2.0 * n + 1.0))


def _entry_angle(theta, context):
    return check("entry_angle", theta, 0.0, math.pi / 2, low_inclusive=False, unit="rad", context=context)


def gee_clough_skid_cohesive(entry_angle):
    """Skid (slip) of a towed rigid wheel on a purely cohesive soil, as printed in thesis Eq 2.35 (Gee-Clough).

    i = [π²/8 − (θe/2)·(π − θe)] / [(π/2 − θe)·cos θe − (1 − sin θe)] − 1.

    Parameters
    ----------
    entry_angle : float or array_like
        θe [rad], ``0 < θe < π/2``.
    """
    th = _entry_angle(entry_angle, "gee_clough_skid_cohesive")
    return (np.pi**2 / 8 - 0.5 * th * (np.pi - th)) / ((np.pi / 2 - th) * np.cos(th) - (1.0 - np.sin(th))) - 1.0


def gee_clough_skid_frictional(entry_angle):
    """Skid (slip) of a towed rigid wheel on a purely frictional soil, as printed in thesis Eq 2.36 (Gee-Clough).

    i = {sin θe·[π²/8 + 1 − (θe/2)·(π − θe)] − 1} / {sin θe·[(π/2 − θe)·cos θe + (3/2)·sin θe − 1] − 1/2} − 1.

    Parameters
    ----------
    entry_angle : float or array_like
        θe [rad], ``0 < θe < π/2``.
    """
    th = _entry_angle(entry_angle, "gee_clough_skid_frictional")
    s = np.sin(th)
    num = s * (np.pi**2 / 8 + 1.0 - 0.5 * th * (np.pi - th)) - 1.0
    den = s * ((np.pi / 2 - th) * np.cos(th) + 1.5 * s - 1.0) - 0.5
    return num / den - 1.0


def hetherington_littleton_resistance(load, width, diameter, unit_weight, friction_angle):
    """Rolling resistance Rc [N] of a towed rigid wheel on granular soil (Hetherington & Littleton 1978,
    thesis Eq 2.37).

    Rc = (2·W⁴ / (b·D²·γ·Nq))^(1/3), Nq of :func:`~terramech.laws.bearing.bearing_capacity_factors`.

    Parameters
    ----------
    load : float or array_like
        W [N], ``>= 0``.
    width, diameter : float or array_like
        b, D [m], ``> 0``.
    unit_weight : float
        γ [N/m³], ``> 0``.
    friction_angle : float
        φ [rad], ``0 <= φ < π/2``.
    """
    ctx = "hetherington_littleton_resistance"
    w = _load("load", load, ctx)
    b = check("width", width, 0.0, None, low_inclusive=False, unit="m", context=ctx)
    d = _check_diameter(diameter, ctx)
    gamma = check("unit_weight", unit_weight, 0.0, None, low_inclusive=False, unit="N/m3", context=ctx)
    _, nq, _ = _factors(check_angle("friction_angle", friction_angle, context=ctx))
    return np.cbrt(2.0 * w**4 / (b * d * d * gamma * nq))
