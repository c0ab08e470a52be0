"""The result of a parameter fit, and the statistics behind its standard errors.

A fit minimises the sum of squared *scaled* residuals ``r_i = (model_i - data_i) / s_i`` (``s_i`` is the data
value itself for ``weighting="relative"``: a constant relative measurement error).  Around the optimum the
linearised model gives the usual least-squares covariance (e.g. Seber & Wild, *Nonlinear Regression*, §2.1):

    Cov(θ) = σ̂² · (JᵀJ)⁻¹,     σ̂² = Σ r_i² / (m − k)

with ``J`` the Jacobian of the scaled residuals, ``m`` points and ``k`` fitted parameters.  The inverse is taken
through the singular value decomposition of the column-normalised Jacobian, so a rank-deficient problem (two
parameters the data cannot tell apart) gives infinite standard errors instead of a confident number.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np

#: relative singular value of the column-normalised Jacobian below which a direction counts as not determined
RANK_TOLERANCE = 1e-8
#: a parameter whose standard error exceeds this fraction of max(|value|, floor) is flagged as not identified
MAX_RELATIVE_ERROR = 0.5


@dataclass(frozen=True)
class FitResult:
    """Fitted parameters with their uncertainty.

    Parameters
    ----------
    model : str
        The law that was fitted (``"lsa"``, ``"bekker"``, ``"reece"``, ``"janosi_hanamoto"``, ``"wong_hump"``,
        ``"wong_oida"``).
    names : tuple of str
        Fitted parameter names, in the law's argument names (``"cohesion"``, ``"friction_angle"``...).
    values : tuple of float
        Best estimates, SI units (see ``units``).
    standard_errors : tuple of float
        One-sigma standard errors from the Jacobian, SI; ``inf`` where the data do not determine the parameter.
    correlation : tuple of tuple of float
        Correlation matrix of the estimates (NaN rows/columns for undetermined parameters).
    units : tuple of str
        SI unit of each parameter.
    fixed : dict
        Parameters held fixed during the fit (SI), e.g. ``{"unit_weight": 14146.0}``.
    residual_norm : float
        Euclidean norm of the scaled residual vector at the optimum (dimensionless for relative weighting).
    rms_relative_error : float
        Root-mean-square of (model − data)/data over all points [-].
    n_points : int
        Number of data points used.
    unidentifiable : tuple of str
        Parameters the data cannot identify: infinite standard error (rank-deficient Jacobian) or a standard error
        larger than ``MAX_RELATIVE_ERROR`` times max(|value|, floor).  Their values are not to be trusted.
    at_bounds : tuple of str
        Parameters that ended on a bound of the search box (their standard error is not meaningful).
    condition_number : float
        Condition number of the column-normalised Jacobian.
    messages : tuple of str
        Plain-language notes (which parameters are not identified and why, bound hits, disagreeing starts).
    n_starts : int
        Number of starting points tried; the result is the best.
    """

    model: str
    names: tuple[str, ...]
    values: tuple[float, ...]
    standard_errors: tuple[float, ...]
    correlation: tuple[tuple[float, ...], ...]
    units: tuple[str, ...]
    fixed: Mapping[str, float] = field(default_factory=dict)
    residual_norm: float = math.nan
    rms_relative_error: float = math.nan
    n_points: int = 0
    unidentifiable: tuple[str, ...] = ()
    at_bounds: tuple[str, ...] = ()
    condition_number: float = math.nan
    messages: tuple[str, ...] = ()
    n_starts: int = 1

    @property
    def identifiable(self) -> bool:
        """True when every fitted parameter is determined by the data."""
        return not self.unidentifiable

    @property
    def params(self) -> dict[str, float]:
        """Fitted values by name (SI)."""
        return dict(zip(self.names, self.values))

    @property
    def errors(self) -> dict[str, float]:
        """Standard errors by name (SI)."""
        return dict(zip(self.names, self.standard_errors))

    def __getitem__(self, name: str) -> float:
        return self.params[name]

    def standard_error(self, name: str) -> float:
        """The one-sigma standard error of ``name`` (SI)."""
        return self.errors[name]

    def all_params(self) -> dict[str, float]:
        """Fitted and fixed parameters together (SI): the arguments of the law."""
        return {**dict(self.fixed), **self.params}

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form for JSON (non-finite numbers become ``None``)."""

        def clean(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        return {
            "model": self.model,
            "parameters": {n: {"value": clean(v), "standard_error": clean(s), "unit": u,
                               "identifiable": n not in self.unidentifiable, "at_bound": n in self.at_bounds}
                           for n, v, s, u in zip(self.names, self.values, self.standard_errors, self.units)},
            "correlation": [[clean(x) for x in row] for row in self.correlation],
            "fixed": {k: float(v) for k, v in self.fixed.items()},
            "residual_norm": clean(self.residual_norm),
            "rms_relative_error": clean(self.rms_relative_error),
            "n_points": self.n_points,
            "identifiable": self.identifiable,
            "unidentifiable": list(self.unidentifiable),
            "at_bounds": list(self.at_bounds),
            "condition_number": clean(self.condition_number),
            "messages": list(self.messages),
            "n_starts": self.n_starts,
        }


def covariance_from_jacobian(jac: np.ndarray, residuals: np.ndarray) -> tuple[np.ndarray, float]:
    """Covariance of the estimates from the Jacobian of the scaled residuals (linearised least squares).

    Parameters
    ----------
    jac : (m, k) array
        Jacobian of the scaled residuals with respect to the parameters (in the units the covariance is wanted).
    residuals : (m,) array
        Scaled residuals at the optimum.

    Returns
    -------
    cov : (k, k) array
        σ̂²·(JᵀJ)⁺; rows and columns of parameters that lie in the (numerical) null space of ``J`` are ``inf``.
    condition : float
        Condition number of the column-normalised Jacobian (``inf`` when rank-deficient).
    """
    jac = np.asarray(jac, dtype=float)
    m, k = jac.shape
    dof = m - k
    sigma2 = float(residuals @ residuals) / dof if dof > 0 else math.inf
    norms = np.linalg.norm(jac, axis=0)
    safe = np.where(norms > 0, norms, 1.0)
    jn = jac / safe
    _, s, vt = np.linalg.svd(jn, full_matrices=False)
    if s.size == 0 or s[0] == 0:
        return np.full((k, k), np.inf), math.inf
    keep = s > RANK_TOLERANCE * s[0]
    condition = float(s[0] / s[-1]) if keep.all() else math.inf
    v = vt.T
    cov_n = (v[:, keep] / s[keep] ** 2) @ v[:, keep].T
    cov = cov_n / np.outer(safe, safe) * sigma2
    # a parameter touched by a dropped direction (or with a zero column) is undetermined
    if not keep.all():
        null = np.abs(v[:, ~keep]).max(axis=1) > 1e-6
    else:
        null = np.zeros(k, dtype=bool)
    null |= norms == 0
    cov[null, :] = np.inf
    cov[:, null] = np.inf
    return cov, condition


def correlation_from_covariance(cov: np.ndarray) -> np.ndarray:
    """Correlation matrix; NaN where a variance is infinite or zero."""
    d = np.sqrt(np.diag(cov))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(d, d)
    bad = ~np.isfinite(d) | (d == 0)
    corr[bad, :] = np.nan
    corr[:, bad] = np.nan
    np.fill_diagonal(corr, np.where(bad, np.nan, 1.0))
    return corr


def coverage_rates(truth, fits) -> tuple[float, float]:
    """Share of (fit, parameter) pairs whose truth lies within one and within two standard errors.

    For a simulation study: fit many synthetic data sets drawn from parameters ``truth`` (same order as each
    fit's ``names``); honest standard errors give about 0.683 and 0.954 (Gaussian errors, linearised model).
    """
    truth = np.asarray(truth, dtype=float)
    d = np.array([np.abs(np.asarray(f.values) - truth) / np.asarray(f.standard_errors) for f in fits])
    return float(np.mean(d <= 1.0)), float(np.mean(d <= 2.0))
