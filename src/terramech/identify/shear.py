"""Fits of shear stress – shear displacement laws to shear-test curves under several normal pressures.

``fit_shear(curves, model=...)`` fits one of

- ``"janosi_hanamoto"``: τ = (c + p·tanφ)·(1 − e^(−j/K)) (thesis Eq 2.18): K, and c, φ unless given;
- ``"wong_hump"``: τ = (c + p·tanφ)·(j/Kw)·e^(1 − j/Kw) (thesis Eq 2.20): Kw, and c, φ;
- ``"wong_oida"``: Wong's hump with a residual stress (thesis Eq 2.21 as corrected in design note §4): Kw, Kr,
  and c, φ.

c and φ are separable only with curves at two or more normal pressures; with one, the fit reports them as
unidentifiable (the data fix only c + p·tanφ).  Residuals are relative by default (``weighting``), points with
zero stress are left out.  The laws are those of :mod:`terramech.laws.shear`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

import numpy as np

from ..errors import ParameterError
from ..laws import shear as laws
from .core import ParameterSpec, guarded, least_squares_fit, scaled_residual
from .pressure import _override
from .readers import ShearCurve
from .result import FitResult


@dataclass(frozen=True)
class _ShearModel:
    """A shear law's own parameters (besides c and φ) and how to evaluate it."""

    params: tuple[ParameterSpec, ...]
    evaluate: Callable[..., np.ndarray]  # (j, p, c, phi, *own) -> tau


def _jh(j, p, c, phi, k):
    return laws.janosi_hanamoto(j, p, c, phi, k)


def _wong_hump(j, p, c, phi, kw):
    return laws.wong_hump(j, p, c, phi, kw)


def _wong_oida(j, p, c, phi, kw, kr):
    return laws.wong_oida(j, p, c, phi, kw, kr)


MODELS: dict[str, _ShearModel] = {
    "janosi_hanamoto": _ShearModel((ParameterSpec("shear_modulus", "m", 1e-5, 1.0, 0.01),), _jh),
    "wong_hump": _ShearModel((ParameterSpec("kw", "m", 1e-5, 1.0, 0.01),), _wong_hump),
    "wong_oida": _ShearModel((ParameterSpec("kw", "m", 1e-5, 1.0, 0.01),
                              ParameterSpec("kr", "-", 1e-3, 1.0, 0.5)), _wong_oida),
}


def _stack(curves: Sequence[ShearCurve] | ShearCurve, weighting: str):
    if isinstance(curves, ShearCurve):
        curves = [curves]
    curves = list(curves)
    if not curves:
        raise ParameterError("curves", curves, "at least one shear curve")
    js, ts, ps = [], [], []
    for cv in curves:
        keep = (cv.displacement > 0) & ((cv.shear_stress > 0) if weighting == "relative" else True)
        js.append(cv.displacement[keep])
        ts.append(cv.shear_stress[keep])
        ps.append(np.full(int(keep.sum()), cv.normal_pressure))
    j, t, p = np.concatenate(js), np.concatenate(ts), np.concatenate(ps)
    if j.size < 4:
        raise ParameterError("number of data points", j.size, "at least 4 points with j > 0 and tau > 0")
    return curves, j, t, p


def _first_guess(curves: list[ShearCurve], model: str) -> tuple[float, float, list[float]]:
    """c, φ from the peak stresses against normal pressure; the law's own parameters from the curve shapes."""
    peaks = np.array([cv.shear_stress.max() for cv in curves])
    sigma = np.array([cv.normal_pressure for cv in curves])
    if np.unique(sigma).size >= 2:
        slope, intercept = np.polyfit(sigma, peaks, 1)
        c0, phi0 = max(intercept, 0.0), math.atan(max(slope, 0.05))
    else:
        c0, phi0 = 0.1 * peaks[0], math.atan(max(0.9 * peaks[0] / max(sigma[0], 1.0), 0.05))
    own = []
    cv = curves[int(np.argmax(sigma))]
    j, t = cv.displacement, cv.shear_stress
    i_peak = int(np.argmax(t))
    if model == "janosi_hanamoto":
        above = np.flatnonzero(t >= (1 - math.exp(-1)) * t.max())
        own = [max(float(j[above[0]]), 1e-4)]
    else:
        own = [max(float(j[i_peak]), 1e-4)]
        if model == "wong_oida":
            own.append(float(np.clip(t[-1] / t.max(), 0.05, 0.95)))
    return c0, phi0, own


def fit_shear(
    curves: Sequence[ShearCurve] | ShearCurve,
    *,
    model: str = "janosi_hanamoto",
    cohesion: float | None = None,
    friction_angle: float | None = None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    weighting: str = "relative",
) -> FitResult:
    """Fit a shear stress – displacement law to curves at one or more normal pressures.

    Parameters
    ----------
    curves : ShearCurve or sequence of ShearCurve
        Shear curves (SI), one per normal pressure.
    model : str
        ``"janosi_hanamoto"`` (thesis Eq 2.18), ``"wong_hump"`` (Eq 2.20) or ``"wong_oida"`` (Eq 2.21).
    cohesion : float, optional
        c [Pa]: held fixed when given, fitted otherwise.
    friction_angle : float, optional
        φ [rad]: held fixed when given, fitted otherwise.
    bounds : mapping, optional
        ``{name: (lower, upper)}`` SI; defaults K, Kw ∈ [0.01 mm, 1 m], Kr ∈ [0.001, 1], c ∈ [0, 200 kPa],
        φ ∈ [0, 50°].
    weighting : str
        ``"relative"`` (default) or ``"absolute"``.

    Returns
    -------
    FitResult
        Names: the law's own parameters (``shear_modulus`` K; ``kw``; ``kw``, ``kr``) then ``cohesion``,
        ``friction_angle`` when fitted.
    """
    if model not in MODELS:
        raise ParameterError("model", model, f"one of {', '.join(MODELS)}")
    spec = MODELS[model]
    curves, j, t, p = _stack(curves, weighting)
    c0, phi0, own0 = _first_guess(curves, model)
    fit_c, fit_phi = cohesion is None, friction_angle is None
    specs = list(spec.params)
    if fit_c:
        specs.append(ParameterSpec("cohesion", "Pa", 0.0, 200e3, 1e4, floor=500.0))
    if fit_phi:
        specs.append(ParameterSpec("friction_angle", "rad", 0.0, math.radians(50.0), 0.5,
                                   floor=math.radians(1.0)))
    specs = _override(specs, bounds)
    fixed = {}
    if not fit_c:
        fixed["cohesion"] = float(cohesion)
    if not fit_phi:
        fixed["friction_angle"] = float(friction_angle)
    n_own = len(spec.params)

    def law(theta: np.ndarray) -> np.ndarray:
        own = theta[:n_own]
        k = n_own
        c = theta[k] if fit_c else cohesion
        k += fit_c
        phi = theta[k] if fit_phi else friction_angle
        return spec.evaluate(j, p, c, phi, *own)

    res = guarded(lambda th: scaled_residual(law(th), t, weighting), j.size)
    base = own0 + ([c0] if fit_c else []) + ([phi0] if fit_phi else [])
    starts = [base]
    # a second and third start: the law's first parameter halved and doubled
    for f in (0.5, 2.0):
        starts.append([base[0] * f] + base[1:])
    return least_squares_fit(model, specs, res, starts, fixed=fixed, relative_error=lambda th: (law(th) - t) / t)


def predict_shear(result: FitResult, displacement, normal_pressure: float) -> np.ndarray:
    """Shear stress [Pa] of a fitted shear law at ``displacement`` [m] under ``normal_pressure`` [Pa]."""
    q = result.all_params()
    if result.model not in MODELS:
        raise ParameterError("model", result.model, f"a shear fit ({', '.join(MODELS)})")
    own = [q[s.name] for s in MODELS[result.model].params]
    return MODELS[result.model].evaluate(np.asarray(displacement, float), normal_pressure, q["cohesion"],
                                         q["friction_angle"], *own)
