"""Mohr-Coulomb ↔ Drucker-Prager matching (thesis §3.3, design note §10).

Conventions (the ones the finite-element soil uses; state them in any FE input built from these numbers)
--------------------------------------------------------------------------------------------------------
- Stresses are **tension positive** (as in Abaqus and felupe); principal stresses σ1 >= σ2 >= σ3.
- Mean pressure p = −(σ1 + σ2 + σ3)/3, **positive in compression**.
- Mises stress q = sqrt(3·J2) = sqrt(½·[(σ1 − σ2)² + (σ2 − σ3)² + (σ3 − σ1)²]).
- **Drucker-Prager** (Abaqus "linear" model): F = t − p·tanβ − d, with
  t = ½·q·[1 + 1/K − (1 − 1/K)·(r/q)³] (r the third deviatoric invariant); every match here has K = 1, so
  t = q and F = q − p·tanβ − d (thesis Eq 3.2, 3.14–3.17).  β is the friction angle of the DP model [rad], d its
  cohesion [Pa].  The flow potential is G = q − p·tanψ_DP (ψ_DP the DP dilation angle).
- The same cone in the form sqrt(J2) = α·I1 + k, with I1 = 3·p (the first invariant taken **positive in
  compression**), has α = tanβ/(3·√3) and k = d/√3 (:func:`dp_to_alpha_k`, :func:`alpha_k_to_dp`).
- **Mohr-Coulomb**: F = (σ1 − σ3) + (σ1 + σ3)·sinφ − 2·c·cosφ (thesis Eq 3.6, tension positive).

The matches
-----------
``thesis``
    tanβ = 2·sinφ, d = 2·c·cosφ, K = 1 (thesis Eq 3.12, 3.13): the volumetric parts of the DP and MC yield
    normals made equal, and the two criteria equal at zero mean pressure.  The thesis derives it with
    q = sqrt((σ1 − σ2)² + ...) (no factor ½, i.e. √2 times the Mises stress) but then uses the numbers in Abaqus,
    whose q is the Mises stress; this module follows the thesis's use (Mises q), as design note §10 asks.
``triaxial_compression``
    The DP cone through the MC compression meridian (σ1 = σ2 > σ3 compressive order, i.e. axial compression):
    tanβ = 6·sinφ/(3 − sinφ), d = 6·c·cosφ/(3 − sinφ).
``triaxial_tension``
    Through the MC extension meridian: tanβ = 6·sinφ/(3 + sinφ), d = 6·c·cosφ/(3 + sinφ).
``plane_strain_associated``
    Same plane-strain collapse load with associated flow (ψ = φ, ψ_DP = β):
    tanβ = √3·sinφ/sqrt(1 + sin²φ/3), d = √3·c·cosφ/sqrt(1 + sin²φ/3).
``plane_strain_nonassociated``
    Plane strain with zero dilation (ψ = ψ_DP = 0): tanβ = √3·sinφ, d = √3·c·cosφ.
``plane_strain``
    Plane strain with a given MC dilation angle ψ (0 <= ψ <= φ); ψ_DP from the plane-strain dilatancy match
    tanψ_DP = √3·sinψ/sqrt(1 + sin²ψ/3), and (derived from the plane-strain flow constraint ε̇_z = 0)
    tanβ = √3·sinφ·R/(1 + sinφ·sinψ/3), d = √3·c·cosφ·R/(1 + sinφ·sinψ/3), R = sqrt(1 + sin²ψ/3).
    ψ = φ and ψ = 0 give the two named plane-strain matches.

The dilation angle maps with the same formula as the friction angle (ψ → ψ_DP) in the ``thesis`` and triaxial
matches.  Every match has its exact inverse (:func:`dp_to_mc`); the DP → MC direction refuses a β for which no
real friction angle exists (each match's largest β is in :data:`MAX_BETA`).

References
----------
Abaqus Analysis User's Guide, "Extended Drucker-Prager models" (matching Mohr-Coulomb parameters);
Chen, W. F. & Saleeb, A. F. (1982). Constitutive Equations for Engineering Materials, vol. 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..errors import ParameterError, check_range

__all__ = ["DruckerPrager", "MohrCoulomb", "MATCHES", "MAX_BETA", "mc_to_dp", "dp_to_mc", "mc_to_dp_for_soil",
           "dp_to_alpha_k", "alpha_k_to_dp", "drucker_prager_yield", "mohr_coulomb_yield"]

_SQRT3 = math.sqrt(3.0)


@dataclass(frozen=True)
class DruckerPrager:
    """Linear Drucker-Prager parameters (Abaqus convention, see the module notes).

    Attributes
    ----------
    beta : float
        Friction angle β of the DP cone [rad] (in the p–t plane), ``0 <= β < π/2``.
    d : float
        Cohesion d [Pa] of the DP model (t at p = 0), ``>= 0``.
    K : float
        Flow stress ratio [-] (yield stress in triaxial tension over compression); 1 for every match here.
    dilation_angle : float
        DP dilation angle ψ_DP [rad] of the flow potential G = t − p·tanψ_DP.
    match : str
        Name of the match that produced the values ("" if given directly).
    """

    beta: float
    d: float
    K: float = 1.0
    dilation_angle: float = 0.0
    match: str = ""

    def __post_init__(self) -> None:
        ctx = "DruckerPrager"
        check_range("beta [deg]", math.degrees(self.beta), 0.0, 90.0, unit="deg", context=ctx)
        check_range("d", self.d, 0.0, None, unit="Pa", context=ctx)
        check_range("K", self.K, 0.778, 1.0, high_inclusive=True, unit="- (Abaqus linear DP: 0.778 <= K <= 1)",
                    context=ctx)
        check_range("dilation_angle [deg]", math.degrees(self.dilation_angle), 0.0, 90.0, unit="deg", context=ctx)

    @property
    def tan_beta(self) -> float:
        """tanβ [-], the slope of the cone in the p–q plane."""
        return math.tan(self.beta)

    @property
    def alpha(self) -> float:
        """α [-] of the form sqrt(J2) = α·I1 + k (I1 = 3p, compression positive)."""
        return dp_to_alpha_k(self.beta, self.d)[0]

    @property
    def k(self) -> float:
        """k [Pa] of the form sqrt(J2) = α·I1 + k."""
        return dp_to_alpha_k(self.beta, self.d)[1]

    @property
    def compression_yield_stress(self) -> float:
        """Uniaxial compression yield stress σc = d/(1 − tanβ/3) [Pa] (Abaqus's hardening input); needs tanβ < 3."""
        t = math.tan(self.beta)
        if t >= 3.0:
            raise ParameterError("beta [deg]", math.degrees(self.beta),
                                 "beta < 71.57 deg (tanβ < 3) for a finite uniaxial compression yield stress")
        return self.d / (1.0 - t / 3.0)

    def to_mohr_coulomb(self, match: str | None = None) -> "MohrCoulomb":
        """The inverse match (default: the match that made these values, else ``thesis``)."""
        return dp_to_mc(self.beta, self.d, match or self.match or "thesis", dilation_angle=self.dilation_angle,
                        K=self.K)


@dataclass(frozen=True)
class MohrCoulomb:
    """Mohr-Coulomb parameters: cohesion c [Pa] (>= 0), friction angle φ [rad] (0 <= φ < π/2), dilation angle
    ψ [rad] (0 <= ψ <= φ)."""

    cohesion: float
    friction_angle: float
    dilation_angle: float = 0.0

    def __post_init__(self) -> None:
        _check_mc(self.cohesion, self.friction_angle, "MohrCoulomb")
        check_range("dilation_angle [deg]", math.degrees(self.dilation_angle), 0.0,
                    math.degrees(self.friction_angle) * (1 + 1e-12), high_inclusive=True,
                    unit="deg (at most the friction angle)", context="MohrCoulomb")

    def to_drucker_prager(self, match: str = "thesis") -> DruckerPrager:
        """:func:`mc_to_dp` of these values (the associated / non-associated matches fix ψ themselves)."""
        psi = None if match in ("plane_strain_associated", "plane_strain_nonassociated") else self.dilation_angle
        return mc_to_dp(self.cohesion, self.friction_angle, match, dilation_angle=psi)


# ------------------------------------------------------------------------------ one pair of maps per match
# Each match maps (sinφ) → tanβ and the factor f with d = f·c·cosφ; the inverse maps tanβ → sinφ.
# The dilation angle maps with the friction-angle formula (ψ → ψ_DP), except where noted.

def _thesis(s):
    return 2.0 * s, 2.0


def _thesis_inv(t):
    return t / 2.0


def _tc(s):
    return 6.0 * s / (3.0 - s), 6.0 / (3.0 - s)


def _tc_inv(t):
    return 3.0 * t / (6.0 + t)


def _tt(s):
    return 6.0 * s / (3.0 + s), 6.0 / (3.0 + s)


def _tt_inv(t):
    return 3.0 * t / (6.0 - t)


def _psa(s):
    r = math.sqrt(1.0 + s * s / 3.0)
    return _SQRT3 * s / r, _SQRT3 / r


def _psa_inv(t):
    return t / math.sqrt(3.0 - t * t / 3.0)


def _psn(s):
    return _SQRT3 * s, _SQRT3


def _psn_inv(t):
    return t / _SQRT3


@dataclass(frozen=True)
class _Match:
    forward: Callable[[float], tuple[float, float]]  # sinφ → (tanβ, d/(c·cosφ))
    inverse: Callable[[float], float]  # tanβ → sinφ
    max_tan_beta: float  # tanβ at φ → 90°
    description: str


MATCHES: dict[str, _Match] = {
    "thesis": _Match(_thesis, _thesis_inv, 2.0, "thesis Eq 3.12-3.13: tanβ = 2 sinφ, d = 2 c cosφ"),
    "triaxial_compression": _Match(_tc, _tc_inv, 3.0, "tanβ = 6 sinφ/(3 − sinφ), d = 6 c cosφ/(3 − sinφ)"),
    "triaxial_tension": _Match(_tt, _tt_inv, 1.5, "tanβ = 6 sinφ/(3 + sinφ), d = 6 c cosφ/(3 + sinφ)"),
    "plane_strain_associated": _Match(_psa, _psa_inv, 1.5,
                                      "tanβ = √3 sinφ/√(1 + sin²φ/3), d = √3 c cosφ/√(1 + sin²φ/3), ψ = φ"),
    "plane_strain_nonassociated": _Match(_psn, _psn_inv, _SQRT3, "tanβ = √3 sinφ, d = √3 c cosφ, ψ = 0"),
    # forward/inverse here are the dilatancy map ψ ↔ ψ_DP; β and d use the ψ-dependent formulas in mc_to_dp /
    # dp_to_mc.  Its largest tanβ (ψ = 0) is √3; a smaller ψ-dependent bound is checked in dp_to_mc.
    "plane_strain": _Match(_psa, _psa_inv, _SQRT3, "plane strain with dilation ψ (see module notes)"),
}

#: Largest DP friction angle β [rad] each match can produce (φ → 90°); dp_to_mc refuses larger ones.
MAX_BETA: dict[str, float] = {name: math.atan(m.max_tan_beta) for name, m in MATCHES.items()}


def _get_match(match: str, context: str) -> _Match:
    try:
        return MATCHES[match]
    except KeyError:
        raise ParameterError("match", match, "one of " + ", ".join(repr(m) for m in MATCHES), context) from None


def _check_mc(cohesion, friction_angle, context):
    c = check_range("cohesion", cohesion, 0.0, None, unit="Pa", context=context)
    try:
        phi_deg = math.degrees(float(friction_angle))
    except (TypeError, ValueError):
        raise ParameterError("friction_angle", friction_angle, "an angle in radians", context) from None
    check_range("friction_angle [deg]", phi_deg, 0.0, 90.0, unit="deg", context=context)
    return c, float(friction_angle)


def _dilation_for(match: str, phi: float, dilation_angle, context: str, what: str = "friction_angle") -> float:
    """Resolve the (MC or DP) dilation angle a match implies; ``phi`` is the matching friction-type angle."""
    if match == "plane_strain_associated":
        if dilation_angle is not None and not math.isclose(float(dilation_angle), phi, rel_tol=1e-12,
                                                           abs_tol=1e-15):
            raise ParameterError("dilation_angle [deg]", math.degrees(float(dilation_angle)),
                                 f"equal to the {what} ({math.degrees(phi):g} deg) for the associated match; "
                                 "use match='plane_strain' for another dilation angle", context)
        return phi
    if match == "plane_strain_nonassociated":
        if dilation_angle not in (None, 0, 0.0):
            raise ParameterError("dilation_angle [deg]", math.degrees(float(dilation_angle)),
                                 "0 for the non-associated match; use match='plane_strain' for another", context)
        return 0.0
    if dilation_angle is None:
        return 0.0
    psi = check_range("dilation_angle [deg]", math.degrees(float(dilation_angle)), 0.0, math.degrees(phi),
                      high_inclusive=True, unit=f"deg (0 <= dilation_angle <= {what})", context=context)
    return math.radians(psi)


def mc_to_dp(cohesion: float, friction_angle: float, match: str = "thesis", *,
             dilation_angle: float | None = None) -> DruckerPrager:
    """Drucker-Prager parameters matching a Mohr-Coulomb soil (thesis Eq 3.12–3.13, design note §10).

    Parameters
    ----------
    cohesion : float
        MC cohesion c [Pa], ``>= 0``.
    friction_angle : float
        MC friction angle φ [rad], ``0 <= φ < π/2``.
    match : str
        One of :data:`MATCHES` (see the module notes): ``thesis`` (default), ``triaxial_compression``,
        ``triaxial_tension``, ``plane_strain_associated``, ``plane_strain_nonassociated``, ``plane_strain``.
    dilation_angle : float, optional
        MC dilation angle ψ [rad], ``0 <= ψ <= φ``.  Default: φ for ``plane_strain_associated``, else 0.  The
        associated / non-associated matches accept only ψ = φ / ψ = 0.

    Returns
    -------
    DruckerPrager
        β [rad], d [Pa], K = 1, ψ_DP [rad] and the match name.

    Raises
    ------
    ParameterError
        For an unknown match or a parameter outside its range.
    """
    ctx = f"mc_to_dp(match={match!r})"
    m = _get_match(match, ctx)
    c, phi = _check_mc(cohesion, friction_angle, ctx)
    psi = _dilation_for(match, phi, dilation_angle, ctx)
    s = math.sin(phi)
    if match == "plane_strain":
        sp = math.sin(psi)
        r = math.sqrt(1.0 + sp * sp / 3.0)
        den = 1.0 + s * sp / 3.0
        tan_beta, factor = _SQRT3 * s * r / den, _SQRT3 * r / den
    else:
        tan_beta, factor = m.forward(s)
    tan_psi = m.forward(math.sin(psi))[0]
    return DruckerPrager(beta=math.atan(tan_beta), d=factor * c * math.cos(phi), K=1.0,
                         dilation_angle=math.atan(tan_psi), match=match)


def dp_to_mc(beta: float, d: float, match: str = "thesis", *, dilation_angle: float | None = None,
             K: float = 1.0) -> MohrCoulomb:
    """Mohr-Coulomb parameters of a Drucker-Prager model: the exact inverse of :func:`mc_to_dp`.

    Parameters
    ----------
    beta : float
        DP friction angle β [rad], ``0 <= β < MAX_BETA[match]`` (thesis: 63.43°, triaxial compression 71.57°,
        triaxial tension and plane strain associated 56.31°, plane strain non-associated 60°).
    d : float
        DP cohesion d [Pa], ``>= 0``.
    match : str
        As :func:`mc_to_dp`.
    dilation_angle : float, optional
        DP dilation angle ψ_DP [rad], ``0 <= ψ_DP <= β``; default β for ``plane_strain_associated``, else 0.
    K : float
        Flow stress ratio; every match here assumes K = 1 and refuses another value.

    Returns
    -------
    MohrCoulomb
        c [Pa], φ [rad], ψ [rad].
    """
    ctx = f"dp_to_mc(match={match!r})"
    m = _get_match(match, ctx)
    if float(K) != 1.0:
        raise ParameterError("K", K, "K = 1 (every Mohr-Coulomb match here assumes a circular deviatoric section)",
                             ctx)
    beta_max = math.degrees(MAX_BETA[match])
    b = check_range("beta [deg]", math.degrees(float(beta)), 0.0, beta_max,
                    unit=f"deg (largest β the {match!r} match reaches, φ → 90°)", context=ctx)
    d = check_range("d", d, 0.0, None, unit="Pa", context=ctx)
    t = math.tan(math.radians(b))
    psi_dp = _dilation_for(match, math.radians(b), dilation_angle, ctx, what="beta")
    # The dilation angle inverts with the friction-angle formula of the match.
    sin_psi = m.inverse(math.tan(psi_dp))
    if match == "plane_strain":
        r = math.sqrt(1.0 + sin_psi**2 / 3.0)
        s = t / (_SQRT3 * r - t * sin_psi / 3.0)
        if not s < 1.0:
            raise ParameterError("beta [deg]", b, f"a β whose friction angle is below 90 deg for dilation "
                                 f"{math.degrees(psi_dp):g} deg", ctx)
        factor = _SQRT3 * r / (1.0 + s * sin_psi / 3.0)
    else:
        s = m.inverse(t)
        factor = m.forward(s)[1]
    phi = math.asin(s)
    return MohrCoulomb(cohesion=d / (factor * math.cos(phi)), friction_angle=phi, dilation_angle=math.asin(sin_psi))


def mc_to_dp_for_soil(soil, match: str = "thesis") -> DruckerPrager:
    """:func:`mc_to_dp` for a :class:`~terramech.soil.Soil` (its c, φ and dilation angle ψ).

    The associated / non-associated plane-strain matches fix ψ themselves and ignore the soil's ψ.
    """
    return MohrCoulomb(soil.cohesion, soil.friction_angle, soil.dilation_angle).to_drucker_prager(match)


def dp_to_alpha_k(beta, d):
    """(α, k) of sqrt(J2) = α·I1 + k (I1 = 3p, compression positive) for the DP cone q = p·tanβ + d.

    α = tanβ/(3·√3) [-], k = d/√3 [Pa].
    """
    return np.tan(beta) / (3.0 * _SQRT3), d / _SQRT3


def alpha_k_to_dp(alpha, k):
    """(β [rad], d [Pa]) of the DP cone from α, k of sqrt(J2) = α·I1 + k: tanβ = 3·√3·α, d = √3·k."""
    return np.arctan(3.0 * _SQRT3 * np.asarray(alpha, dtype=float)), _SQRT3 * np.asarray(k, dtype=float)


def _invariants(principal_stresses):
    s = np.asarray(principal_stresses, dtype=float)
    if s.shape[-1] != 3:
        raise ParameterError("principal_stresses", s.shape, "an array whose last axis holds the 3 principal "
                             "stresses")
    p = -s.mean(axis=-1)
    dev = s + p[..., None]
    q = np.sqrt(1.5 * np.sum(dev * dev, axis=-1))
    return s, p, q


def drucker_prager_yield(principal_stresses, beta, d):
    """DP yield function F = q − p·tanβ − d [Pa] (K = 1) of principal stresses (tension positive, last axis)."""
    _, p, q = _invariants(principal_stresses)
    return q - p * np.tan(beta) - d


def mohr_coulomb_yield(principal_stresses, cohesion, friction_angle):
    """MC yield function F = (σmax − σmin) + (σmax + σmin)·sinφ − 2·c·cosφ [Pa] (thesis Eq 3.6, tension positive)."""
    s, _, _ = _invariants(principal_stresses)
    hi, lo = s.max(axis=-1), s.min(axis=-1)
    return (hi - lo) + (hi + lo) * np.sin(friction_angle) - 2.0 * cohesion * np.cos(friction_angle)
