"""Multi-pass: the soil a rear wheel meets in the front wheel's rut (thesis §6.5, Lyasko 2010c; design note §8).

[reconstructed] The correlations of thesis Eq 6.22–6.30 with the corrections of design note §12.  Lyasko's
correlations use kPa for cohesion, kN/m³ for unit weight and % for moisture; they are applied here in those units
and the result converted back to SI.  :func:`rut_soil` maps (soil, front-wheel result) to the rear wheel's soil,
so a vehicle of n axles is a loop (:func:`multipass`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import ParameterError, check_range
from ..soil import Soil
from .result import WheelResult, stack_points

#: Default compaction coefficient ``a`` of Eq 6.26 [C_b units per kN/m³]: a CALIBRATION, not a published value.
#: Chosen with :func:`calibrate_compaction` so that the thesis's Fig 6.29 case (Wheel 1, b 0.315 m, d 0.8728 m,
#: on Wet Clay 1 with 22 % moisture, 4 kN, slip 0.2, ``correlation="relative"``, ``plate="patch"``) gives a
#: rear-wheel drawbar pull of twice the front's ("almost double", thesis §6.5): a = 3.77.  In the default
#: ``segment`` plate mode no value of ``a`` reaches twice (the ratio peaks near 1.18 at a ≈ 5; a stiffer rut
#: shortens the rigid-plastic contact so much that less shear is mobilised); there a = 3.8 gives about 1.16.
DEFAULT_COMPACTION_COEFFICIENT = 3.8
CORRELATIONS = ("relative", "absolute")


def _cb_of_c0(c0_kpa: Any, mp: float) -> Any:
    """C_b of the cohesion C0 [kPa] (thesis Eq 6.25)."""
    return (c0_kpa / (1.0 + 0.37 * mp)) ** (1.0 / (0.81 + 0.0015 * mp))


def _c0_of_cb(cb: Any, mp: float) -> Any:
    """Cohesion C0 [kPa] of C_b, the exact inverse of Eq 6.25 (thesis Eq 6.27 corrected, design note §12)."""
    return (1.0 + 0.37 * mp) * cb ** (0.81 + 0.0015 * mp)


def _phi_of_cb(cb: Any, mp: float) -> Any:
    """Friction angle [deg] of C_b: min(45, max(φ1, φ2)) (thesis Eq 6.28–6.30, Eq 6.28 with ·√C_b, §12)."""
    phi1 = 45.0 * (1.0 - np.exp((0.02 * mp - 0.9) * np.sqrt(cb)))
    phi2 = 20.0 * cb ** (0.28 * math.exp(-0.03 * mp))
    return np.minimum(45.0, np.maximum(phi1, phi2))


def rut_soil(soil: Soil, front: WheelResult, *, compaction_coefficient: float = DEFAULT_COMPACTION_COEFFICIENT,
             correlation: str = "relative") -> Soil:
    """The soil in the rut of ``front`` (one operating point), for the wheel that follows (thesis Eq 6.22–6.30).

    With z the front wheel's residual rut depth (1 − kr)·z_dynamic (the exit point sits kr·z above the lowest
    point, design note §8) and b its width:

    - hardpan H1 = H0 − z (Eq 6.22); compaction depth Hp = min(H0, 2.5·b) (Eq 6.23);
    - unit weight γ1 = γ0·Hp/(Hp − z) (Eq 6.24; the density scales alike);
    - C_b = (C0/(1 + 0.37·MP))^(1/(0.81 + 0.0015·MP)) (Eq 6.25, C0 = c in kPa, MP = moisture in %);
      C_b,new = C_b + a·γ1 (Eq 6.26, γ in kN/m³);
    - ``correlation="absolute"`` (thesis literal): c = C0(C_b,new) = (1 + 0.37·MP)·C_b,new^(0.81 + 0.0015·MP)
      (Eq 6.27) and φ = min(45°, max(φ1, φ2)) of C_b,new (Eq 6.28–6.30).  For a soil whose table φ disagrees with
      the correlation this changes φ even without compaction.
    - ``correlation="relative"`` (default): the correlations give the *change* caused by the compaction,
      C_b,new = C_b + a·(γ1 − γ0); c_rear = c·C0(C_b,new)/C0(C_b), φ_rear = φ + φ(C_b,new) − φ(C_b) (design note
      §8).  Zero compaction (γ1 = γ0) leaves the soil unchanged, as the design note requires; with Eq 6.26's
      a·γ1 it would not (a·γ0 alone would change the soil), so this mode takes Eq 6.26's increment as the
      increase of unit weight.

    Parameters
    ----------
    soil : Soil
        The soil the front wheel ran on (invariant parameters; its ``moisture`` is MP).
    front : WheelResult
        The front wheel's result at ONE operating point (use ``result.point(k)``).
    compaction_coefficient : float
        Lyasko's ``a`` of Eq 6.26 [C_b units per kN/m³], ``a >= 0``; default a calibration (see
        :data:`DEFAULT_COMPACTION_COEFFICIENT`).
    correlation : {"relative", "absolute"}
        How the correlations are applied (above).

    Returns
    -------
    Soil
        The rut soil (name suffixed " rut").

    Raises
    ------
    ParameterError
        For a soil without invariant parameters, a result of several points or a bad option.
        Also if the rut reaches the compaction depth or the hardpan (no soil left to compact).
    """
    if not isinstance(soil, Soil):
        raise ParameterError("soil", type(soil).__name__, "a Soil with invariant parameters (the multi-pass "
                             "correlations of thesis §6.5 need c, φ, moisture and H)")
    if not isinstance(front, WheelResult):
        raise ParameterError("front", type(front).__name__, "a WheelResult from terramech.solve")
    if front.size != 1:
        raise ParameterError("front", f"{front.size} operating points", "one operating point: pass "
                             "front.point(k) for the k-th point")
    if correlation not in CORRELATIONS:
        raise ParameterError("correlation", correlation, f"one of {', '.join(CORRELATIONS)}")
    a = check_range("compaction_coefficient", compaction_coefficient, 0.0, None, unit="kPa per kN/m3")
    z = float(np.ravel(front.residual_rut_depth)[0])
    h0, width = soil.hardpan_depth, front.wheel.width
    hp = min(h0, 2.5 * width)
    if z >= hp or z >= h0:
        raise ParameterError("front rut depth", z, f"a rut shallower than the compaction depth Hp = {hp:.4g} m "
                             f"and the hardpan depth {h0:.4g} m (no soil would be left for the rear wheel)")
    density_ratio = hp / (hp - z)
    mp = soil.moisture
    gamma0 = soil.unit_weight / 1e3
    gamma1 = gamma0 * density_ratio
    cb = _cb_of_c0(soil.cohesion / 1e3, mp)
    if correlation == "absolute":
        cb_new = cb + a * gamma1
        cohesion = 1e3 * _c0_of_cb(cb_new, mp)
        phi_deg = float(_phi_of_cb(cb_new, mp))
    else:
        cb_new = cb + a * (gamma1 - gamma0)
        cohesion = soil.cohesion * _c0_of_cb(cb_new, mp) / _c0_of_cb(cb, mp) if cb > 0 else 1e3 * _c0_of_cb(
            cb_new, mp)
        phi_deg = math.degrees(soil.friction_angle) + float(_phi_of_cb(cb_new, mp) - _phi_of_cb(cb, mp))
    phi_deg = min(max(phi_deg, 0.0), 45.0)
    return soil.with_(cohesion=float(cohesion), friction_angle=math.radians(phi_deg),
                      density=soil.density * density_ratio, hardpan_depth=h0 - z,
                      dilation_angle=min(soil.dilation_angle, math.radians(phi_deg)),
                      name=(soil.name + " rut") if soil.name else "rut")


def multipass(wheel: Any, soil: Soil, load: float, slip: Any, slip_angle: Any = 0.0, *, passes: int = 2,
              compaction_coefficient: float = DEFAULT_COMPACTION_COEFFICIENT, correlation: str = "relative",
              **options: Any) -> list[WheelResult]:
    """Results of ``passes`` equal wheels running in one rut at the same operating points (thesis §6.5).

    Pass 1 runs on ``soil``; pass k + 1 runs, at each operating point, on :func:`rut_soil` of pass k at that
    point.  ``options`` go to :func:`terramech.solve`.  Returns one result per pass (arrays over the operating
    points; for passes after the first, ``result.soil`` holds the rut soil of each point).
    """
    from .solver import solve

    if isinstance(passes, bool) or not isinstance(passes, (int, np.integer)) or passes < 1:
        raise ParameterError("passes", passes, "an integer >= 1")
    first = solve(wheel, soil, load, slip, slip_angle, **options)
    results = [first]
    soils = [soil] * first.size
    for _ in range(1, passes):
        previous = results[-1]
        points = []
        for k in range(previous.size):
            point = previous.point(k)
            soils[k] = rut_soil(soils[k], point, compaction_coefficient=compaction_coefficient,
                                correlation=correlation)
            points.append(solve(wheel, soils[k], load, float(point.slip), float(point.slip_angle), **options))
        stacked = stack_points(points)
        results.append(_reshape(stacked, first.shape))
    return results


def _reshape(result: WheelResult, shape: tuple[int, ...]) -> WheelResult:
    from dataclasses import fields, replace

    changes = {f.name: getattr(result, f.name).reshape(shape) for f in fields(result)
               if isinstance(getattr(result, f.name), np.ndarray)}
    return replace(result, **changes)


def calibrate_compaction(wheel: Any, soil: Soil, load: float, slip: float, *, target_ratio: float = 2.0,
                         correlation: str = "relative", upper: float = 100.0, **options: Any) -> float:
    """The compaction coefficient ``a`` for which the rear wheel's drawbar pull is ``target_ratio`` × the front's.

    A bracketed root search on [0, ``upper``] at one operating point; ``options`` go to :func:`terramech.solve`.
    This is how :data:`DEFAULT_COMPACTION_COEFFICIENT` was chosen (thesis Fig 6.29: ratio about 2).

    Raises
    ------
    ConvergenceError
        If no ``a`` in the bracket reaches the target (the ratio this model reaches is bounded; in the
        ``segment`` plate mode a stiffer rut shortens the contact so much that the ratio peaks near 1.2).
    """
    from scipy.optimize import brentq

    from ..errors import ConvergenceError

    check_range("target_ratio", target_ratio, 0.0, None, low_inclusive=False, unit="-")

    def excess(a: float) -> float:
        front, rear = multipass(wheel, soil, load, slip, passes=2, compaction_coefficient=a,
                                correlation=correlation, **options)
        return float(rear.drawbar_pull) / float(front.drawbar_pull) - target_ratio

    grid = np.linspace(0.0, upper, 41)
    values = [excess(a) for a in grid]
    for lo, hi, f_lo, f_hi in zip(grid[:-1], grid[1:], values[:-1], values[1:]):
        if f_lo == 0.0:
            return float(lo)
        if f_lo * f_hi < 0.0:
            return float(brentq(excess, lo, hi, xtol=1e-6))
    raise ConvergenceError(f"no compaction coefficient in [0, {upper:g}] gives a rear/front drawbar-pull ratio of "
                           f"{target_ratio:g}; the ratio spans {min(values) + target_ratio:.3g} … "
                           f"{max(values) + target_ratio:.3g} here")
