"""The one least-squares driver every fit uses: bounds, scaled parameters, several starts, honest statistics.

Each fit (``pressure.py``, ``shear.py``) only builds a residual function of the physical parameters and a list
of starting points; :func:`least_squares_fit` does the rest with :func:`scipy.optimize.least_squares` (trust
region reflective, which honours bounds) and turns the Jacobian into standard errors
(:func:`~terramech.identify.result.covariance_from_jacobian`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

import numpy as np

from ..errors import ConvergenceError, ParameterError
from .result import (MAX_RELATIVE_ERROR, FitResult, correlation_from_covariance, covariance_from_jacobian)


@dataclass(frozen=True)
class ParameterSpec:
    """One fitted parameter: its name, SI unit, search bounds and the scale the optimiser works in.

    ``floor`` is the magnitude below which the parameter's value counts as "about zero" when judging
    identifiability: the flag is raised when ``standard_error > MAX_RELATIVE_ERROR * max(|value|, floor)``.
    """

    name: str
    unit: str
    lower: float
    upper: float
    scale: float
    floor: float = 0.0

    def __post_init__(self) -> None:
        if not (self.lower < self.upper):
            raise ParameterError(f"bounds of {self.name}", (self.lower, self.upper), "lower < upper")
        if not self.scale > 0:
            raise ParameterError(f"scale of {self.name}", self.scale, "a positive number")


def least_squares_fit(
    model: str,
    specs: Sequence[ParameterSpec],
    residuals: Callable[[np.ndarray], np.ndarray],
    starts: Sequence[Sequence[float]],
    *,
    fixed: Mapping[str, float] | None = None,
    relative_error: Callable[[np.ndarray], np.ndarray] | None = None,
    max_relative_error: float = MAX_RELATIVE_ERROR,
    n_refine: int | None = None,
) -> FitResult:
    """Minimise ``Σ residuals(θ)²`` over the box of ``specs`` from every start and report the best.

    Parameters
    ----------
    model : str
        Name of the fitted law (recorded in the result).
    specs : sequence of ParameterSpec
        The fitted parameters, in the order ``residuals`` expects them.
    residuals : callable
        ``θ (SI array) -> scaled residual vector``.  It may raise :class:`~terramech.errors.TerramechError`
        for parameter sets the law refuses; the optimiser then sees a large residual there.
    starts : sequence of sequences
        Starting points (SI).  Starts outside the box are clipped into it.
    fixed : mapping, optional
        Parameters held fixed (recorded in the result).
    relative_error : callable, optional
        ``θ -> (model − data)/data`` for the ``rms_relative_error`` field; defaults to ``residuals``.
    max_relative_error : float
        Identifiability threshold (see :class:`ParameterSpec`).
    n_refine : int, optional
        Run the optimiser only from the ``n_refine`` starts with the smallest initial cost (a cheap screen of a
        large grid of starts); default: from every start.

    Raises
    ------
    ConvergenceError
        If no start gives a finite residual.
    """
    from scipy.optimize import least_squares  # imported here: `import terramech.identify` stays light

    lower = np.array([s.lower for s in specs], dtype=float)
    upper = np.array([s.upper for s in specs], dtype=float)
    scale = np.array([s.scale for s in specs], dtype=float)
    lo_x, hi_x = lower / scale, upper / scale
    finite = np.isfinite(lo_x) & np.isfinite(hi_x)
    margin = np.where(finite, 1e-6 * np.where(finite, hi_x - lo_x, 0.0), 1e-9)

    def fun(x: np.ndarray) -> np.ndarray:
        return residuals(x * scale)

    screened = []
    for start in starts:
        x0 = np.asarray(start, dtype=float) / scale
        # strictly inside the box (least_squares requires it)
        x0 = np.clip(x0, lo_x + margin, hi_x - margin)
        try:
            r0 = fun(x0)
        except ValueError:
            continue
        if np.all(np.isfinite(r0)):
            screened.append((float(r0 @ r0), x0))
    screened.sort(key=lambda t: t[0])
    if n_refine is not None:
        screened = screened[:max(1, n_refine)]
    best = None
    ends = []
    for _, x0 in screened:
        sol = least_squares(fun, x0, bounds=(lo_x, hi_x), method="trf", x_scale=1.0, xtol=1e-12, ftol=1e-12,
                            gtol=1e-12, max_nfev=400 * len(specs))
        ends.append((sol.cost, sol.x))
        if best is None or sol.cost < best.cost:
            best = sol
    if best is None:
        raise ConvergenceError(f"{model} fit: the law could not be evaluated at any of the {len(starts)} starting "
                               "points; check the data units and the fixed parameters")

    theta = best.x * scale
    r = best.fun
    jac = best.jac / scale  # d r / d θ  (SI)
    cov, condition = covariance_from_jacobian(jac, r)
    se = np.sqrt(np.where(np.isfinite(np.diag(cov)), np.abs(np.diag(cov)), np.inf))
    corr = correlation_from_covariance(cov)

    names = tuple(s.name for s in specs)
    messages: list[str] = []
    unident: list[str] = []
    for s, v, e in zip(specs, theta, se):
        if not math.isfinite(e):
            unident.append(s.name)
            messages.append(f"{s.name}: not determined by the data (its effect cannot be told apart from the "
                            "other parameters'); more varied data are needed")
        elif e > max_relative_error * max(abs(v), s.floor):
            unident.append(s.name)
            messages.append(f"{s.name}: standard error {e:.3g} {s.unit} exceeds {max_relative_error:.0%} of "
                            f"max(|value| = {abs(v):.3g}, {s.floor:.3g}) {s.unit}; the data barely constrain it")
    at_bounds = [s.name for s, x, lo, hi, t in zip(specs, best.x, lo_x, hi_x, margin)
                 if x - lo <= t or hi - x <= t]
    for name in at_bounds:
        messages.append(f"{name}: ended on a bound of the search range; its standard error is not meaningful")
    # starts that end equally well at clearly different places: several optima
    for cost, x in ends:
        if cost <= best.cost * (1 + 1e-6) + 1e-300:
            diff = np.abs(x - best.x) * scale
            if np.any((diff > 3 * se) & np.isfinite(se) & (diff > 1e-9 * np.abs(theta))):
                messages.append("several starting points reached equally good fits at different parameter "
                                "values: the optimum is not unique")
                break
    rel = relative_error(theta) if relative_error is not None else r
    return FitResult(
        model=model,
        names=names,
        values=tuple(float(v) for v in theta),
        standard_errors=tuple(float(e) for e in se),
        correlation=tuple(tuple(float(c) for c in row) for row in corr),
        units=tuple(s.unit for s in specs),
        fixed=dict(fixed or {}),
        residual_norm=float(np.linalg.norm(r)),
        rms_relative_error=float(np.sqrt(np.mean(np.asarray(rel) ** 2))),
        n_points=int(r.size),
        unidentifiable=tuple(unident),
        at_bounds=tuple(at_bounds),
        condition_number=condition,
        messages=tuple(messages),
        n_starts=len(ends),
    )


def scaled_residual(model: np.ndarray, data: np.ndarray, weighting: str) -> np.ndarray:
    """``(model − data)/s`` with ``s = |data|`` (``"relative"``) or ``s = max|data|`` (``"absolute"``)."""
    if weighting == "relative":
        return (model - data) / np.abs(data)
    if weighting == "absolute":
        return (model - data) / np.max(np.abs(data))
    raise ParameterError("weighting", weighting, "'relative' (constant relative error) or 'absolute'")


def guarded(residuals: Callable[[np.ndarray], np.ndarray], size: int, penalty: float = 1e3) -> Callable:
    """Wrap a residual function so that a parameter set the law refuses (ValueError) or a non-finite result gives
    a large, finite residual vector instead of stopping the optimiser."""

    def wrapped(theta: np.ndarray) -> np.ndarray:
        try:
            with np.errstate(all="ignore"):
                r = np.asarray(residuals(theta), dtype=float)
        except (ValueError, ZeroDivisionError, FloatingPointError, OverflowError):
            return np.full(size, penalty)
        return np.where(np.isfinite(r), r, penalty)

    return wrapped
