"""Bridges between the invariant (LSA) soil description and the classical Bekker / Reece parameter sets.

Forward (:func:`bekker_from_soil`, :func:`reece_from_soil`): the LSA law (thesis Eq 2.25) of an invariant soil
gives pressure–sinkage curves for any plate; the classical law is fitted to those curves over the working sinkage
range of a contact of the given width.  Bekker's kc and kφ describe how the pressure changes with the width, so
the curves are generated for plates of widths ``width·f`` for ``f`` in ``width_factors`` (default 0.8, 1, 1.25,
lengths scaled alike): the set reproduces LSA at the nominal width and its local size dependence, which is what a
simulator that applies the Bekker law to a changing contact patch (Project Chrono's SCM) needs.

Reverse (:func:`soil_from_bekker`, :func:`soil_from_reece`): curves of the classical law for the given plates are
fitted with the LSA law (:func:`~terramech.identify.pressure.fit_lsa`), giving c, φ, H (and E if asked) for the
supplied density, E and ν.  The LSA c and φ are pressure–sinkage parameters of the upper layer; they need not
equal the Mohr–Coulomb shear values of the Bekker set (thesis §6.2.2 says the same of its FE fits), which are
carried over unchanged for the shear law.

A classical law is a power law and LSA is not (it is elastic at small sinkage and rises steeply near the
hardpan), so a bridge is only as good as the range it was made for: every result reports the largest relative
deviation between the two laws over that range.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..errors import ParameterError
from ..laws import pressure as laws
from ..soil.parameters import BekkerSoil, ReeceSoil, Soil
from .pressure import fit_bekker, fit_lsa, fit_reece, predict_pressure
from .readers import PlateCurve
from .result import FitResult

#: aspect ratio L/B of the thesis's virtual bevameter plate, 0.3048 m / 0.15 m (thesis §6.2.2)
BEVAMETER_ASPECT = 0.3048 / 0.15
#: default plate widths of a forward bridge, as multiples of the contact width
WIDTH_FACTORS = (0.8, 1.0, 1.25)


@dataclass(frozen=True)
class BridgeResult:
    """A parameter set obtained from another soil description.

    Parameters
    ----------
    soil : BekkerSoil, ReeceSoil or Soil
        The new parameter set.
    fit : FitResult
        The fit that produced it (its standard errors measure model misfit, not measurement noise).
    widths, lengths : tuple of float
        Plate sizes [m] of the generated curves.
    sinkage_range : tuple of float
        (z_min, z_max) [m] of the generated curves.
    max_relative_deviation : float
        Largest |p_new − p_source| / p_source over all generated points [-].
    """

    soil: BekkerSoil | ReeceSoil | Soil
    fit: FitResult
    widths: tuple[float, ...]
    lengths: tuple[float, ...]
    sinkage_range: tuple[float, float]
    max_relative_deviation: float


def default_sinkage_range(width: float, hardpan_depth: float | None = None) -> tuple[float, float]:
    """Working sinkage range [m] of a contact of width ``width``: 2 % to 40 % of the width, capped at 0.5·H.

    A wheel rarely sinks deeper than half its width; the thesis limits plates to 0.8·H (thesis §6.2.2).
    """
    hi = 0.4 * width if hardpan_depth is None else min(0.4 * width, 0.5 * hardpan_depth)
    return 0.02 * width, hi


def _sizes(width: float, length: float | None, factors: Sequence[float]) -> tuple[tuple[float, ...], ...]:
    if not width > 0:
        raise ParameterError("width", width, "a contact width > 0 [m]")
    length = width * BEVAMETER_ASPECT if length is None else float(length)
    if not length >= width:
        raise ParameterError("length", length, f"a contact length >= width = {width:g} m")
    return tuple(width * f for f in factors), tuple(length * f for f in factors)


def _curves(law, widths, lengths, z_range, n_points) -> list[PlateCurve]:
    z = np.linspace(z_range[0], z_range[1], n_points)
    return [PlateCurve(z, law(z, b, ell), b, ell, label=f"{b:g} x {ell:g} m") for b, ell in zip(widths, lengths)]


def _deviation(fit: FitResult, curves: Sequence[PlateCurve]) -> float:
    return max(float(np.max(np.abs(predict_pressure(fit, c.sinkage, c.width, c.length) / c.pressure - 1.0)))
               for c in curves)


def _check_range(z_range: tuple[float, float], hardpan_depth: float | None) -> tuple[float, float]:
    lo, hi = float(z_range[0]), float(z_range[1])
    if not 0 < lo < hi:
        raise ParameterError("sinkage_range", z_range, "0 < z_min < z_max [m]")
    if hardpan_depth is not None and hi >= 0.8 * hardpan_depth:
        raise ParameterError("sinkage_range", z_range, f"z_max < 0.8·H = {0.8 * hardpan_depth:g} m (thesis "
                             "§6.2.2 sinkage limit)")
    return lo, hi


def bekker_from_soil(soil: Soil, width: float, length: float | None = None, *,
                     sinkage_range: tuple[float, float] | None = None,
                     width_factors: Sequence[float] = WIDTH_FACTORS, n_points: int = 25,
                     a0: float = 1.0) -> BridgeResult:
    """Bekker set (n, kc, kφ) equivalent to an invariant soil for a contact of width ``width``.

    Parameters
    ----------
    soil : Soil
        Invariant soil (LSA parameters).
    width : float
        Contact (wheel) width b [m].
    length : float, optional
        Contact length [m] used as the LSA plate's longer side; default ``width·BEVAMETER_ASPECT``.
    sinkage_range : (float, float), optional
        Working sinkage range [m]; default :func:`default_sinkage_range`.
    width_factors : sequence of float
        Plate widths of the generated curves as multiples of ``width`` (at least two distinct values).
    n_points : int
        Points per curve.
    a0 : float
        LSA's A0.

    Returns
    -------
    BridgeResult
        ``soil`` is a :class:`~terramech.soil.BekkerSoil` with the soil's c, φ, K and density.
    """
    widths, lengths = _sizes(width, length, width_factors)
    z_range = _check_range(sinkage_range or default_sinkage_range(width, soil.hardpan_depth), soil.hardpan_depth)
    curves = _curves(lambda z, b, ell: laws.lsa_for_soil(z, b, ell, soil, a0), widths, lengths, z_range, n_points)
    fit = fit_bekker(curves)
    q = fit.params
    bekker = BekkerSoil(n=q["n"], kc=q["kc"], kphi=q["kphi"], cohesion=soil.cohesion,
                        friction_angle=soil.friction_angle, shear_modulus=soil.shear_modulus, density=soil.density,
                        name=f"{soil.name} (Bekker, b = {width:g} m)" if soil.name else "",
                        source=f"LSA bridge: Bekker law fitted to LSA curves, b = {width:g} m, "
                               f"z = {z_range[0]:g}..{z_range[1]:g} m")
    return BridgeResult(bekker, fit, widths, lengths, z_range, _deviation(fit, curves))


def reece_from_soil(soil: Soil, width: float, length: float | None = None, *,
                    sinkage_range: tuple[float, float] | None = None,
                    width_factors: Sequence[float] = WIDTH_FACTORS, n_points: int = 25,
                    a0: float = 1.0) -> BridgeResult:
    """Reece set (n, k'c, k'φ) equivalent to an invariant soil for a contact of width ``width``.

    As :func:`bekker_from_soil`; Reece's law uses the soil's own c and γ (thesis Eq 2.14/2.15).
    """
    widths, lengths = _sizes(width, length, width_factors)
    z_range = _check_range(sinkage_range or default_sinkage_range(width, soil.hardpan_depth), soil.hardpan_depth)
    curves = _curves(lambda z, b, ell: laws.lsa_for_soil(z, b, ell, soil, a0), widths, lengths, z_range, n_points)
    fit = fit_reece(curves, cohesion=soil.cohesion, density=soil.density)
    q = fit.params
    reece = ReeceSoil(n=q["n"], kc_prime=q["kc_prime"], kphi_prime=q["kphi_prime"], cohesion=soil.cohesion,
                      friction_angle=soil.friction_angle, shear_modulus=soil.shear_modulus, density=soil.density,
                      name=f"{soil.name} (Reece, b = {width:g} m)" if soil.name else "",
                      source=f"LSA bridge: Reece law fitted to LSA curves, b = {width:g} m, "
                             f"z = {z_range[0]:g}..{z_range[1]:g} m")
    return BridgeResult(reece, fit, widths, lengths, z_range, _deviation(fit, curves))


def _soil_from_classical(law, source: BekkerSoil | ReeceSoil, kind: str, widths: Sequence[float],
                         lengths: Sequence[float] | None, sinkage_range: tuple[float, float], youngs_modulus: float,
                         poisson_ratio: float, fit_youngs_modulus: bool, n_points: int,
                         tyre_friction: float) -> BridgeResult:
    widths = tuple(float(b) for b in widths)
    if len(set(widths)) < 2:
        raise ParameterError("widths", widths, "at least two different plate widths (one width cannot separate "
                             "the LSA parameters)")
    lengths = tuple(b * BEVAMETER_ASPECT for b in widths) if lengths is None else tuple(float(x) for x in lengths)
    if len(lengths) != len(widths):
        raise ParameterError("lengths", lengths, f"one length per width ({len(widths)})")
    z_range = _check_range(sinkage_range, None)
    curves = _curves(law, widths, lengths, z_range, n_points)
    fit = fit_lsa(curves, density=source.density, youngs_modulus=youngs_modulus, poisson_ratio=poisson_ratio,
                  fit_youngs_modulus=fit_youngs_modulus)
    q = fit.all_params()
    soil = Soil(cohesion=q["cohesion"], friction_angle=q["friction_angle"], density=source.density,
                youngs_modulus=q["youngs_modulus"], poisson_ratio=poisson_ratio, hardpan_depth=q["hardpan_depth"],
                shear_modulus=source.shear_modulus, tyre_friction=tyre_friction,
                name=f"{source.name} (LSA from {kind})" if source.name else "")
    return BridgeResult(soil, fit, widths, lengths, z_range, _deviation(fit, curves))


def soil_from_bekker(bekker: BekkerSoil, widths: Sequence[float], lengths: Sequence[float] | None = None, *,
                     sinkage_range: tuple[float, float], youngs_modulus: float, poisson_ratio: float = 0.3,
                     fit_youngs_modulus: bool = False, n_points: int = 25,
                     tyre_friction: float = 0.5) -> BridgeResult:
    """Invariant (LSA) soil reproducing a Bekker set on the given plates over ``sinkage_range``.

    Parameters
    ----------
    bekker : BekkerSoil
        The classical set (its density is used as the LSA unit weight ρ·g; its K is carried over).
    widths : sequence of float
        Plate widths [m], at least two different.
    lengths : sequence of float, optional
        Plate lengths [m]; default ``width·BEVAMETER_ASPECT``.
    sinkage_range : (float, float)
        Sinkage range [m] of the generated Bekker curves.
    youngs_modulus : float
        E [Pa], fixed (or the start when ``fit_youngs_modulus``).
    poisson_ratio : float
        ν [-].
    fit_youngs_modulus : bool
        Fit E too.
    n_points : int
        Points per curve.
    tyre_friction : float
        μ of the new soil (not part of a Bekker set).

    Returns
    -------
    BridgeResult
        ``soil`` is a :class:`~terramech.soil.Soil`.
    """
    return _soil_from_classical(lambda z, b, ell: laws.bekker_for_soil(z, b, bekker), bekker, "Bekker", widths,
                                lengths, sinkage_range, youngs_modulus, poisson_ratio, fit_youngs_modulus,
                                n_points, tyre_friction)


def soil_from_reece(reece: ReeceSoil, widths: Sequence[float], lengths: Sequence[float] | None = None, *,
                    sinkage_range: tuple[float, float], youngs_modulus: float, poisson_ratio: float = 0.3,
                    fit_youngs_modulus: bool = False, n_points: int = 25,
                    tyre_friction: float = 0.5) -> BridgeResult:
    """Invariant (LSA) soil reproducing a Reece set on the given plates; as :func:`soil_from_bekker`."""
    return _soil_from_classical(lambda z, b, ell: laws.reece_for_soil(z, b, reece), reece, "Reece", widths,
                                lengths, sinkage_range, youngs_modulus, poisson_ratio, fit_youngs_modulus,
                                n_points, tyre_friction)
