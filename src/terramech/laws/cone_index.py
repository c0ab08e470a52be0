"""Cone-index (empirical) traction models: WES numerics, Wismer–Luth, Brixius (thesis §2.2.1, Eq 2.1, 2.2).

The cone index CI [Pa] is the penetration force of the WES cone penetrometer (30° circular cone, base area
3.23 cm², thesis §2.2.1) divided by its base area.  These models predict ratios of forces to the wheel load from
CI and the tyre's size; they are dimensionless, so any consistent units work, and SI is used here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._checks import check

__all__ = ["CONE_BASE_AREA", "cone_index", "wheel_numeric", "wes_clay_numeric", "wes_sand_numeric",
           "wismer_luth", "WismerLuthResult", "brixius_mobility_number", "brixius", "BrixiusResult"]

#: Base area [m²] of the standard WES cone (thesis §2.2.1: 3.23 cm²).
CONE_BASE_AREA = 3.23e-4


def cone_index(penetration_force, base_area=CONE_BASE_AREA):
    """Cone index CI [Pa] = penetration force / cone base area (thesis §2.2.1).

    Parameters
    ----------
    penetration_force : float or array_like
        Force [N] to push the cone, ``>= 0``.
    base_area : float
        Cone base area [m²], ``> 0`` (default the WES cone, 3.23 cm²).
    """
    f = check("penetration_force", penetration_force, 0.0, None, unit="N", context="cone_index")
    a = check("base_area", base_area, 0.0, None, low_inclusive=False, unit="m2", context="cone_index")
    return f / a


def _wheel(cone_index_, width, diameter, load, context, ci_name="cone_index", ci_unit="Pa"):
    ci = check(ci_name, cone_index_, 0.0, None, unit=ci_unit, context=context)
    b = check("width", width, 0.0, None, low_inclusive=False, unit="m", context=context)
    d = check("diameter", diameter, 0.0, None, low_inclusive=False, unit="m", context=context)
    w = check("load", load, 0.0, None, low_inclusive=False, unit="N", context=context)
    return ci, b, d, w


def _deflection_ratio(deflection, section_height, context):
    h = check("section_height", section_height, 0.0, None, low_inclusive=False, unit="m", context=context)
    return check("deflection / section_height", np.asarray(deflection, float) / h, 0.0, 1.0,
                 low_inclusive=False, unit="-", context=context)


def wheel_numeric(cone_index, width, diameter, load):
    """Wheel numeric Cn = CI·b·d/W [-] (Wismer & Luth 1973; thesis Eq 2.1).

    Parameters
    ----------
    cone_index : float or array_like
        CI [Pa], ``>= 0``.
    width, diameter : float or array_like
        Tyre width b and diameter d [m], ``> 0``.
    load : float or array_like
        Wheel load W [N], ``> 0``.
    """
    ci, b, d, w = _wheel(cone_index, width, diameter, load, "wheel_numeric")
    return ci * b * d / w


def wes_clay_numeric(cone_index, width, diameter, load, deflection, section_height):
    """WES clay–tyre numeric Nc = (CI·b·d/W)·sqrt(δ/h)/(1 + b/(2d)) [-] (Turnage 1972, WES method).

    Parameters
    ----------
    cone_index, width, diameter, load
        As :func:`wheel_numeric`.
    deflection : float or array_like
        Tyre deflection δ [m], ``0 < δ < h``.
    section_height : float or array_like
        Tyre section height h [m], ``> 0``.
    """
    ctx = "wes_clay_numeric"
    ci, b, d, w = _wheel(cone_index, width, diameter, load, ctx)
    ratio = _deflection_ratio(deflection, section_height, ctx)
    return ci * b * d / w * np.sqrt(ratio) / (1.0 + b / (2.0 * d))


def wes_sand_numeric(cone_index_gradient, width, diameter, load, deflection, section_height):
    """WES sand–tyre numeric Ns = G·(b·d)^(3/2)·(δ/h)/W [-] (Turnage 1972, WES method).

    Parameters
    ----------
    cone_index_gradient : float or array_like
        Penetration resistance gradient G [Pa/m], ``>= 0``.
    width, diameter, load, deflection, section_height
        As :func:`wes_clay_numeric`.
    """
    ctx = "wes_sand_numeric"
    g, b, d, w = _wheel(cone_index_gradient, width, diameter, load, ctx, "cone_index_gradient", "Pa/m")
    ratio = _deflection_ratio(deflection, section_height, ctx)
    return g * (b * d) ** 1.5 * ratio / w


@dataclass(frozen=True)
class WismerLuthResult:
    """Wismer–Luth ratios to the wheel load W [-]."""

    wheel_numeric: float | np.ndarray  #: Cn = CI·b·d/W
    gross_traction_ratio: float | np.ndarray  #: 0.75·(1 − e^(−0.3·Cn·i))
    motion_resistance_ratio: float | np.ndarray  #: 1.2/Cn + 0.04
    net_traction_ratio: float | np.ndarray  #: P/W = gross − resistance


def _slip(slip, context):
    return check("slip", slip, 0.0, 1.0, high_inclusive=True, unit="- (driving slip)", context=context)


def wismer_luth(cone_index, width, diameter, load, slip):
    """Wismer & Luth's drawbar pull of a driven tyre, P/W = 0.75·(1 − e^(−0.3·Cn·i)) − (1.2/Cn + 0.04)
    (thesis Eq 2.1).

    The thesis prints the two terms as a product; its text calls the first the gross traction and the second
    the resistance, and the net pull is their difference (Wismer & Luth 1973).

    Parameters
    ----------
    cone_index, width, diameter, load
        As :func:`wheel_numeric`; ``cone_index > 0``.
    slip : float or array_like
        Slip i [-], ``0 <= i <= 1``.

    Returns
    -------
    WismerLuthResult
    """
    ctx = "wismer_luth"
    check("cone_index", cone_index, 0.0, None, low_inclusive=False, unit="Pa", context=ctx)
    cn = wheel_numeric(cone_index, width, diameter, load)
    i = _slip(slip, ctx)
    gross = 0.75 * -np.expm1(-0.3 * cn * i)
    resist = 1.2 / cn + 0.04
    return WismerLuthResult(cn, gross, resist, gross - resist)


def brixius_mobility_number(cone_index, width, diameter, load, deflection, section_height):
    """Brixius mobility number Bn = (CI·b·d/W)·(1 + 5·δ/h)/(1 + 3·b/d) [-] (Brixius 1987).

    Parameters
    ----------
    cone_index, width, diameter, load, deflection, section_height
        As :func:`wes_clay_numeric`.
    """
    ctx = "brixius_mobility_number"
    ci, b, d, w = _wheel(cone_index, width, diameter, load, ctx)
    ratio = _deflection_ratio(deflection, section_height, ctx)
    return ci * b * d / w * (1.0 + 5.0 * ratio) / (1.0 + 3.0 * b / d)


@dataclass(frozen=True)
class BrixiusResult:
    """Brixius (1987) ratios [-]: torque ratio Q/(r·W) and forces over the wheel load W."""

    mobility_number: float | np.ndarray  #: Bn
    gross_traction_ratio: float | np.ndarray  #: GT/W = Q/(r·W) (thesis Eq 2.2)
    motion_resistance_ratio: float | np.ndarray  #: MR/W = 1/Bn + 0.04 + 0.5·i/sqrt(Bn)
    net_traction_ratio: float | np.ndarray  #: NT/W = GT/W − MR/W


def brixius(cone_index, width, diameter, load, deflection, section_height, slip):
    """Brixius's traction model (Brixius 1987; thesis Eq 2.2).

    Q/(r·W) = 0.88·(1 − e^(−0.1·Bn))·(1 − e^(−7.5·i)) + 0.04 (gross traction, thesis Eq 2.2),
    MR/W = 1/Bn + 0.04 + 0.5·i/sqrt(Bn) (motion resistance), NT/W = Q/(r·W) − MR/W.

    Parameters
    ----------
    cone_index, width, diameter, load, deflection, section_height
        As :func:`brixius_mobility_number`; ``cone_index > 0``.
    slip : float or array_like
        Slip i [-], ``0 <= i <= 1``.

    Returns
    -------
    BrixiusResult
    """
    ctx = "brixius"
    check("cone_index", cone_index, 0.0, None, low_inclusive=False, unit="Pa", context=ctx)
    bn = brixius_mobility_number(cone_index, width, diameter, load, deflection, section_height)
    i = _slip(slip, ctx)
    gross = 0.88 * -np.expm1(-0.1 * bn) * -np.expm1(-7.5 * i) + 0.04
    resist = 1.0 / bn + 0.04 + 0.5 * i / np.sqrt(bn)
    return BrixiusResult(bn, gross, resist, gross - resist)
