"""Fits of pressure–sinkage laws to plate-load (bevameter) curves: LSA, Bekker, Reece.

All three minimise the scaled residuals ``(p_model − p_data)/p_data`` (``weighting="relative"``, the default:
a bevameter's error is roughly a constant fraction of the reading) or ``(p_model − p_data)/max p``
(``"absolute"``) over every point of every curve, with :func:`~terramech.identify.core.least_squares_fit`.
Points with zero pressure (the origin) carry no information and are left out.

References: thesis §6.2.2 (LSA fitted to virtual bevameter curves, Table 6.1), thesis Eq 2.25 (LSA), Eq 2.6
(Bekker), Eq 2.14/2.15 (Reece); design note §3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Mapping, Sequence

import numpy as np

from ..constants import GRAVITY
from ..errors import ParameterError
from ..laws import pressure as laws
from .core import ParameterSpec, guarded, least_squares_fit, scaled_residual
from .readers import PlateCurve
from .result import FitResult


@dataclass(frozen=True)
class _Stack:
    """All points of several curves in flat arrays (zero-pressure points removed)."""

    z: np.ndarray
    p: np.ndarray
    width: np.ndarray   # smaller side B [m]
    length: np.ndarray  # larger side L [m]
    bekker_width: np.ndarray
    n_widths: int


def _stack(curves: Sequence[PlateCurve] | PlateCurve, weighting: str, need_rectangle: bool = False) -> _Stack:
    if isinstance(curves, PlateCurve):
        curves = [curves]
    curves = list(curves)
    if not curves:
        raise ParameterError("curves", curves, "at least one plate curve")
    zs, ps, bs, ls, bws = [], [], [], [], []
    for c in curves:
        if need_rectangle and c.shape != "rectangle":
            raise ParameterError("plate shape", c.shape, f"a rectangular plate (the LSA law is written for "
                                 f"rectangles; curve {c.label!r})")
        keep = c.pressure > 0 if weighting == "relative" else np.ones(c.pressure.size, dtype=bool)
        keep &= c.sinkage > 0
        zs.append(c.sinkage[keep])
        ps.append(c.pressure[keep])
        for arr, v in ((bs, c.width), (ls, c.length), (bws, c.bekker_width)):
            arr.append(np.full(int(keep.sum()), v))
    z = np.concatenate(zs)
    if z.size < 4:
        raise ParameterError("number of data points", z.size, "at least 4 points with z > 0 and p > 0")
    bw = np.concatenate(bws)
    return _Stack(z, np.concatenate(ps), np.concatenate(bs), np.concatenate(ls), bw,
                  len(np.unique(np.round(bw, 12))))


def _override(specs: list[ParameterSpec], bounds: Mapping[str, tuple[float, float]] | None) -> list[ParameterSpec]:
    if not bounds:
        return specs
    names = {s.name for s in specs}
    unknown = set(bounds) - names
    if unknown:
        raise ParameterError("bounds", sorted(unknown), f"bounds for the fitted parameters {sorted(names)}")
    return [ParameterSpec(s.name, s.unit, float(bounds[s.name][0]), float(bounds[s.name][1]), s.scale, s.floor)
            if s.name in bounds else s for s in specs]


# ----------------------------------------------------------------------------------------------------------- LSA
LSA_FIXED = ("unit_weight", "poisson_ratio", "youngs_modulus", "a0")


def fit_lsa(
    curves: Sequence[PlateCurve] | PlateCurve,
    *,
    density: float,
    youngs_modulus: float,
    poisson_ratio: float = 0.3,
    fit_youngs_modulus: bool = False,
    a0: float = 1.0,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    weighting: str = "relative",
    starts: Sequence[Sequence[float]] | None = None,
) -> FitResult:
    """Fit Lyasko's LSA law (cohesion c, friction angle φ, hardpan depth H, optionally E) to plate curves.

    The thesis fits (c, φ, H) to one virtual bevameter curve (thesis §6.2.2, Fig 6.4, Table 6.1); curves of
    several plate sizes constrain the parameters far better, because the plate width enters the law through
    the bearing capacity (Nγ term) and the elastic term differently from c, φ and H.

    Parameters
    ----------
    curves : PlateCurve or sequence of PlateCurve
        Rectangular-plate pressure–sinkage curves (SI).
    density : float
        Soil bulk density ρ [kg/m³] (held fixed; unit weight γ = ρ·g).
    youngs_modulus : float
        Young's modulus E [Pa]: held fixed, or the starting value when ``fit_youngs_modulus``.
    poisson_ratio : float
        ν [-] (held fixed).
    fit_youngs_modulus : bool
        Also fit E (it is mainly seen at small sinkage, where the law is elastic).
    a0 : float
        Lyasko's A0 [-] (held fixed, design note §3).
    bounds : mapping, optional
        ``{name: (lower, upper)}`` SI, replacing the defaults: c ∈ [0, 200 kPa], φ ∈ [0, 50°],
        H ∈ (1.0001·z_max, max(20 m, 50·z_max)], E ∈ [0.1 MPa, 1 GPa].
    weighting : str
        ``"relative"`` (default) or ``"absolute"`` residuals.
    starts : sequence, optional
        Starting points (c, φ, H[, E]) SI; default a 4 × 3 × 3 grid over φ, c and H, of which the four with the
        smallest initial residual are refined.

    Returns
    -------
    FitResult
        ``names = ("cohesion", "friction_angle", "hardpan_depth"[, "youngs_modulus"])``; fixed
        ``unit_weight``, ``poisson_ratio``, ``youngs_modulus`` (when not fitted), ``a0``.
    """
    data = _stack(curves, weighting, need_rectangle=True)
    gamma = float(density) * GRAVITY
    if not gamma > 0:
        raise ParameterError("density", density, "a positive density [kg/m3]")
    z_max = float(data.z.max())
    specs = [
        ParameterSpec("cohesion", "Pa", 0.0, 200e3, 1e4, floor=500.0),
        ParameterSpec("friction_angle", "rad", 0.0, math.radians(50.0), 0.5, floor=math.radians(1.0)),
        ParameterSpec("hardpan_depth", "m", 1.0001 * z_max, max(20.0, 50.0 * z_max), max(z_max, 0.1)),
    ]
    if fit_youngs_modulus:
        specs.append(ParameterSpec("youngs_modulus", "Pa", 1e5, 1e9, 1e7))
    specs = _override(specs, bounds)
    fixed = {"unit_weight": gamma, "poisson_ratio": float(poisson_ratio), "a0": float(a0)}
    if not fit_youngs_modulus:
        fixed["youngs_modulus"] = float(youngs_modulus)

    def model(theta: np.ndarray) -> np.ndarray:
        c, phi, h = theta[:3]
        e = theta[3] if fit_youngs_modulus else youngs_modulus
        return laws.lsa(data.z, data.width, data.length, c, phi, gamma, e, poisson_ratio, h, a0)

    res = guarded(lambda th: scaled_residual(model(th), data.p, weighting), data.z.size)
    if starts is None:
        h_lo = specs[2].lower
        starts = [[c0, math.radians(f0), h0] + ([youngs_modulus] if fit_youngs_modulus else [])
                  for f0 in (2.0, 12.0, 25.0, 38.0) for c0 in (0.5e3, 5e3, 40e3)
                  for h0 in (1.2 * h_lo, 2.0 * h_lo, 5.0 * h_lo)]
    return least_squares_fit("lsa", specs, res, starts, fixed=fixed, n_refine=4,
                             relative_error=lambda th: (model(th) - data.p) / data.p)


# -------------------------------------------------------------------------------------------- Bekker and Reece
def _power_law_fit(model_name: str, data: _Stack, columns, law, names: tuple[str, str], units: tuple[str, str],
                   fixed: dict, weighting: str, bounds, n_bounds: tuple[float, float]) -> FitResult:
    """Fit p = (a·u + b·v)·g(z)ⁿ, linear in (a, b) for a given n: starts from the linear solution at several n.

    ``columns(n) -> (m, 2) array`` gives the design matrix of (a, b) at exponent n (pressure per unit of each
    modulus); ``law(theta) -> p`` evaluates the law.
    """
    s = np.abs(data.p) if weighting == "relative" else np.full(data.p.size, np.max(np.abs(data.p)))
    candidates = []
    for n0 in (0.15, 0.3, 0.6, 0.9, 1.2, 1.6):
        a = columns(n0) / s[:, None]
        coef, *_ = np.linalg.lstsq(a, data.p / s, rcond=None)
        cost = float(np.sum((a @ coef - data.p / s) ** 2))
        candidates.append((cost, n0, coef))
    candidates.sort(key=lambda t: t[0])
    _, n_best, coef_best = candidates[0]
    # scales: the two terms' pressure contributions at the data's typical size
    contrib = np.abs(coef_best) * np.abs(columns(n_best)).mean(axis=0)
    total = max(float(contrib.sum()), 1e-300)
    mean_col = np.abs(columns(n_best)).mean(axis=0)
    scale = [total / m if m > 0 else 1.0 for m in mean_col]
    specs = [ParameterSpec("n", "-", *n_bounds, 0.5),
             ParameterSpec(names[0], units[0], -np.inf, np.inf, scale[0]),
             ParameterSpec(names[1], units[1], -np.inf, np.inf, scale[1])]
    specs = _override(specs, bounds)
    res = guarded(lambda th: scaled_residual(law(th), data.p, weighting), data.z.size)
    starts = [[n0, *coef] for _, n0, coef in candidates[:3]]
    return least_squares_fit(model_name, specs, res, starts, fixed=fixed,
                             relative_error=lambda th: (law(th) - data.p) / data.p)


def fit_bekker(
    curves: Sequence[PlateCurve] | PlateCurve,
    *,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    weighting: str = "relative",
) -> FitResult:
    """Fit Bekker's law p = (kc/b + kφ)·zⁿ (thesis Eq 2.6) to plate curves of two or more widths.

    Bekker's b is the smaller side of a rectangular plate (the radius of a circular one).  With a single width
    kc and kφ enter only as kc/b + kφ: the fit then reports both as unidentifiable (infinite standard error) and
    only their combination is meaningful.

    Parameters
    ----------
    curves : PlateCurve or sequence of PlateCurve
        Pressure–sinkage curves (SI).
    bounds : mapping, optional
        ``{name: (lower, upper)}`` SI; defaults n ∈ (0.01, 2], kc and kφ free.
    weighting : str
        ``"relative"`` (default) or ``"absolute"``.

    Returns
    -------
    FitResult
        ``names = ("n", "kc", "kphi")``, units ``-``, ``N/m^(n+1)``, ``N/m^(n+2)``.
    """
    data = _stack(curves, weighting)
    b = data.bekker_width

    def columns(n: float) -> np.ndarray:
        zn = data.z ** n
        return np.column_stack([zn / b, zn])

    def law(theta: np.ndarray) -> np.ndarray:
        return laws.bekker(data.z, b, theta[0], theta[1], theta[2])

    result = _power_law_fit("bekker", data, columns, law, ("kc", "kphi"), ("N/m^(n+1)", "N/m^(n+2)"), {},
                            weighting, bounds, (0.01, 2.0))
    return _note_single_width(result, data, "kc/b + kphi",
                              result["kc"] / b[0] + result["kphi"], "N/m^(n+2)")


def fit_reece(
    curves: Sequence[PlateCurve] | PlateCurve,
    *,
    cohesion: float,
    density: float,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    weighting: str = "relative",
) -> FitResult:
    """Fit Reece's law p = (c·k'c + γ·b·k'φ)·(z/b)ⁿ (thesis Eq 2.14/2.15) to plate curves of two or more widths.

    Parameters
    ----------
    curves : PlateCurve or sequence of PlateCurve
        Pressure–sinkage curves (SI).
    cohesion : float
        Soil cohesion c [Pa] (held fixed; with c = 0 k'c is unidentifiable and reported so).
    density : float
        Bulk density ρ [kg/m³] (held fixed; γ = ρ·g).
    bounds, weighting
        As :func:`fit_bekker`.

    Returns
    -------
    FitResult
        ``names = ("n", "kc_prime", "kphi_prime")`` (dimensionless), fixed ``cohesion`` and ``unit_weight``.
    """
    data = _stack(curves, weighting)
    b = data.bekker_width
    c = float(cohesion)
    gamma = float(density) * GRAVITY

    def columns(n: float) -> np.ndarray:
        zn = (data.z / b) ** n
        return np.column_stack([c * zn, gamma * b * zn])

    def law(theta: np.ndarray) -> np.ndarray:
        return laws.reece(data.z, b, theta[0], theta[1], theta[2], c, gamma)

    result = _power_law_fit("reece", data, columns, law, ("kc_prime", "kphi_prime"), ("-", "-"),
                            {"cohesion": c, "unit_weight": gamma}, weighting, bounds, (0.01, 2.0))
    return _note_single_width(result, data, "c*kc' + gamma*b*kphi'",
                              c * result["kc_prime"] + gamma * b[0] * result["kphi_prime"], "Pa")


def _note_single_width(result: FitResult, data: _Stack, combination: str, value: float, unit: str) -> FitResult:
    if data.n_widths >= 2:
        return result
    note = (f"all curves have the same width b = {data.bekker_width[0]:g} m: only {combination} = {value:.6g} "
            f"{unit} is determined; test at least two plate widths to separate the two moduli")
    return replace(result, messages=result.messages + (note,))


# ------------------------------------------------------------------------------------------------- prediction
def predict_pressure(result: FitResult, sinkage, width: float, length: float | None = None,
                     shape: str = "rectangle") -> np.ndarray:
    """Pressure [Pa] of the fitted law at ``sinkage`` [m] for a plate ``width`` × ``length`` [m].

    Bekker's and Reece's b is ``min(width, length)`` (half the diameter for ``shape="circle"``).
    """
    q = result.all_params()
    z = np.asarray(sinkage, dtype=float)
    length = width if length is None else length
    b, ell = min(width, length), max(width, length)
    bb = 0.5 * b if shape == "circle" else b
    if result.model == "lsa":
        return laws.lsa(z, b, ell, q["cohesion"], q["friction_angle"], q["unit_weight"], q["youngs_modulus"],
                        q["poisson_ratio"], q["hardpan_depth"], q.get("a0", 1.0))
    if result.model == "bekker":
        return laws.bekker(z, bb, q["n"], q["kc"], q["kphi"])
    if result.model == "reece":
        return laws.reece(z, bb, q["n"], q["kc_prime"], q["kphi_prime"], q["cohesion"], q["unit_weight"])
    raise ParameterError("model", result.model, "a pressure–sinkage fit (lsa, bekker, reece)")
