"""The elastic–perfectly-plastic soil as a felupe material, and its parameters (thesis §3.3).

:class:`SoilModel` holds E, ν, ρ and the strength of one law: Mohr-Coulomb (c, φ, ψ) or Drucker-Prager
(tan β, d, tan ψ_DP).  :func:`felupe_material` wraps the return mappings of :mod:`.plasticity` in a
``felupe.MaterialStrain``, small strain (default) or finite strain (felupe's total-Lagrange framework:
:data:`STRAINS`).  :func:`set_geostatic_stress` writes the gravity (K0) initial stress
into a solid body's state so that the first increment starts in equilibrium.

Tension positive throughout (see :mod:`.plasticity`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ...constants import GRAVITY
from ...errors import ParameterError, check_range
from . import plasticity
from .rounded import MCRounding

LAWS = ("mohr-coulomb", "drucker-prager")

#: Strain measures of :func:`felupe_material` and the felupe ``MaterialStrain`` framework that carries each:
#: ``"small"`` (linearised strain sym ∇u and Cauchy stress on the fixed reference geometry) and ``"finite"``
#: (felupe's total-Lagrange framework: Green-Lagrange strain E in, second Piola-Kirchhoff stress S out, converted
#: by felupe to P = F S and its tangent; inside, the return mapping works on the rotated Kirchhoff stress with
#: logarithmic strain increments, :func:`_soil_function_finite`; docs/fe-soil.md "Finite strain").
STRAINS = {"small": "small-strain", "finite": "total-lagrange"}


def check_strain(strain: str, context: str = "") -> str:
    """Validate a strain option (a key of :data:`STRAINS`); return it."""
    if strain not in STRAINS:
        raise ParameterError("strain", strain, " or ".join(map(repr, STRAINS)) + " (small strain or the "
                             "total-Lagrange finite strain)", context)
    return strain


@dataclass(frozen=True)
class SoilModel:
    """Elastic–perfectly-plastic soil of the finite-element cases (SI units).

    Parameters
    ----------
    youngs_modulus : float
        E [Pa], ``> 0``.
    poisson_ratio : float
        ν [-], ``0 <= ν < 0.5``.
    density : float
        ρ [kg/m³], ``>= 0`` (0: weightless soil, as in the Prandtl check).
    law : str
        ``"mohr-coulomb"`` or ``"drucker-prager"``.
    cohesion, friction_angle, dilation_angle : float
        Mohr-Coulomb c [Pa], φ [rad], ψ [rad] (``0 <= ψ <= φ < π/2``); used when ``law == "mohr-coulomb"``.
    tan_beta, dp_cohesion, tan_psi : float
        Drucker-Prager tan β [-], d [Pa], tan ψ_DP [-]; used when ``law == "drucker-prager"`` (see
        :mod:`.plasticity` for the yield function ``q + tanβ·p - d``).  Obtain them from (c, φ, ψ) with the
        matches of :mod:`terramech.soil.matching` (:meth:`drucker_prager`).
    k0 : float or None
        Lateral earth pressure coefficient of the geostatic stress [-]; default ``ν/(1-ν)`` (elastic).
    rounding : MCRounding or None
        Mohr-Coulomb only: round the edges and apex of the surface (:mod:`.rounded`, after Abbo & Sloan 1995).
        The rounded surface has no consistent tangent here: explicit solver only (:mod:`.explicit`).
    name : str
        Free text for messages and plots.
    """

    youngs_modulus: float
    poisson_ratio: float
    density: float
    law: str = "mohr-coulomb"
    cohesion: float = 0.0
    friction_angle: float = 0.0
    dilation_angle: float = 0.0
    tan_beta: float = 0.0
    dp_cohesion: float = 0.0
    tan_psi: float = 0.0
    k0: float | None = None
    name: str = ""
    rounding: MCRounding | None = None

    def __post_init__(self) -> None:
        ctx = f"SoilModel {self.name!r}" if self.name else "SoilModel"
        if self.law not in LAWS:
            raise ParameterError("law", self.law, " or ".join(repr(x) for x in LAWS), ctx)
        check_range("youngs_modulus", self.youngs_modulus, 0.0, None, low_inclusive=False, unit="Pa", context=ctx)
        check_range("poisson_ratio", self.poisson_ratio, 0.0, 0.5, unit="-", context=ctx)
        check_range("density", self.density, 0.0, None, unit="kg/m3", context=ctx)
        if self.law == "mohr-coulomb":
            check_range("cohesion", self.cohesion, 0.0, None, unit="Pa", context=ctx)
            check_range("friction_angle", self.friction_angle, 0.0, math.pi / 2, unit="rad", context=ctx)
            check_range("dilation_angle", self.dilation_angle, 0.0, self.friction_angle, high_inclusive=True,
                        unit="rad", context=ctx)
            if self.cohesion == 0.0 and self.friction_angle == 0.0:
                raise ParameterError("cohesion", 0.0, "> 0 when friction_angle = 0 (no strength at all)", ctx)
        else:
            check_range("tan_beta", self.tan_beta, 0.0, 3.0, unit="-", context=ctx)  # tanβ < 3: cone opens
            check_range("dp_cohesion", self.dp_cohesion, 0.0, None, unit="Pa", context=ctx)
            check_range("tan_psi", self.tan_psi, 0.0, self.tan_beta, high_inclusive=True, unit="-", context=ctx)
            if self.dp_cohesion == 0.0 and self.tan_beta == 0.0:
                raise ParameterError("dp_cohesion", 0.0, "> 0 when tan_beta = 0 (no strength at all)", ctx)
        if self.rounding is not None and self.law != "mohr-coulomb":
            raise ParameterError("rounding", self.rounding, "None for law 'drucker-prager' (the rounding is of the "
                                 "Mohr-Coulomb surface)", ctx)
        if self.k0 is not None:
            check_range("k0", self.k0, 0.0, None, low_inclusive=False, unit="-", context=ctx)

    # -- elastic constants -------------------------------------------------------------------------------------
    @property
    def bulk_modulus(self) -> float:
        """K = E / (3 (1 - 2ν)) [Pa]."""
        return plasticity.bulk_modulus(self.youngs_modulus, self.poisson_ratio)

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + ν)) [Pa]."""
        return plasticity.shear_modulus(self.youngs_modulus, self.poisson_ratio)

    @property
    def unit_weight(self) -> float:
        """ρ·g [N/m³]."""
        return self.density * GRAVITY

    @property
    def lateral_coefficient(self) -> float:
        """K0 of the geostatic stress [-] (``k0`` or ν/(1-ν))."""
        return self.k0 if self.k0 is not None else self.poisson_ratio / (1.0 - self.poisson_ratio)

    def strength(self) -> tuple[int, float, float, float]:
        """``(kind, a, b, c)`` for the vectorised return mappings: kind 1 = Mohr-Coulomb (sinφ, c, sinψ),
        kind 0 = Drucker-Prager (tanβ, d, tanψ)."""
        if self.law == "mohr-coulomb":
            return 1, math.sin(self.friction_angle), self.cohesion, math.sin(self.dilation_angle)
        return 0, self.tan_beta, self.dp_cohesion, self.tan_psi

    def explicit_strength(self) -> tuple[int, float, float, float, float, float]:
        """``(kind, a, b, c, θT [rad], a_apex [Pa])`` for the explicit solver's kernel: :meth:`strength` with
        zeros for the rounding, or kind 2 with the rounding of :attr:`rounding` (:mod:`.rounded`)."""
        kind, a, b, c = self.strength()
        if self.rounding is None:
            return kind, a, b, c, 0.0, 0.0
        return 2, a, b, c, self.rounding.lode_transition_angle, self.rounding.apex(a, b)

    def drucker_prager(self, match: str = "thesis") -> "SoilModel":
        """The Drucker-Prager soil matched to this Mohr-Coulomb soil (:func:`terramech.soil.matching.mc_to_dp`).

        Parameters
        ----------
        match : str
            One of ``terramech.soil.matching.MATCHES``: ``"thesis"`` (thesis Eq 3.12–3.13),
            ``"triaxial_compression"``, ``"triaxial_tension"``, ``"plane_strain_associated"``,
            ``"plane_strain_nonassociated"``, ``"plane_strain"`` (any ψ).
        """
        if self.law != "mohr-coulomb":
            return self
        from ...soil import matching

        dp = matching.mc_to_dp(self.cohesion, self.friction_angle, match, dilation_angle=self.dilation_angle)
        return replace(self, law="drucker-prager", tan_beta=math.tan(dp.beta), dp_cohesion=float(dp.d),
                       tan_psi=math.tan(dp.dilation_angle), rounding=None, name=f"{self.name} (DP {match})".strip())

    @classmethod
    def from_soil(cls, soil, *, dilation_angle: float | None = None, law: str = "mohr-coulomb",
                  match: str = "thesis") -> "SoilModel":
        """The FE soil of a :class:`terramech.soil.Soil` (c, φ, ρ, E, ν; ψ from ``dilation_angle`` or the soil's)."""
        psi = soil.dilation_angle if dilation_angle is None else dilation_angle
        model = cls(youngs_modulus=soil.youngs_modulus, poisson_ratio=soil.poisson_ratio, density=soil.density,
                    cohesion=soil.cohesion, friction_angle=soil.friction_angle, dilation_angle=psi, name=soil.name)
        return model.drucker_prager(match) if law == "drucker-prager" else model


def _soil_function(de, en, sn, zn, bulk, shear, kind, a, b, c, apex_stiffness=1e-3, viscous_ratio=0.0,
                   tangent=True, **kwargs):
    """felupe ``MaterialStrain`` function: trial stress, return mapping, consistent tangent.

    With ``viscous_ratio`` r = Δt/η > 0 the return is Duvaut-Lions viscoplastic (Simo & Hughes 1998, §2.7):
    σ = (σ_trial + r·σ_inviscid)/(1 + r), tangent (C + r·C_ep)/(1 + r); r is per Newton solve (the relaxation
    time η is a fixed fraction 1/r of each pseudo-time sub-step).  0 (default) is the inviscid return.

    At apex returns the consistent tangent is zero; ``apex_stiffness`` × the elastic tangent is used there
    instead, so that a patch of soil at the apex (cohesionless surface soil) does not make the stiffness
    matrix singular.  It changes the Newton path, not the converged solution.

    Arrays are (3, 3, nq, ncells); state variables ``zn = [accumulated Δγ (1,), region (1,)]``.
    """
    tr = de[0, 0] + de[1, 1] + de[2, 2]
    eye = np.eye(3).reshape(3, 3, 1, 1)
    trial = sn + 2.0 * shear * (de - eye * tr / 3.0) + bulk * tr * eye
    trial_pts = np.moveaxis(trial, (0, 1), (-2, -1))
    out = plasticity._many(kind, trial_pts, bulk, shear, a, b, c, tangent)
    stress = np.moveaxis(out[0], (-2, -1), (0, 1))
    state = [zn[0] + out[1][None], out[2][None].astype(float)]
    if viscous_ratio > 0:
        stress = (trial + viscous_ratio * stress) / (1.0 + viscous_ratio)
    dsde = None
    if tangent:
        tan = out[3]
        apex = out[2] == plasticity.REGION_APEX
        if apex.any():  # the consistent apex tangent is zero: keep a small elastic stiffness for Newton
            tan[apex] = apex_stiffness * plasticity.elastic_tangent(bulk, shear)
        if viscous_ratio > 0:
            tan = (plasticity.elastic_tangent(bulk, shear) + viscous_ratio * tan) / (1.0 + viscous_ratio)
        dsde = np.moveaxis(tan, (-4, -3, -2, -1), (0, 1, 2, 3))
    return dsde, stress, state


def _spectral(sym: np.ndarray):
    """Eigenvalues (..., 3) and eigenvectors (..., 3, 3) (columns) of symmetric matrices (..., 3, 3)."""
    return np.linalg.eigh(sym)


def _isotropic(vecs: np.ndarray, vals: np.ndarray, fun) -> np.ndarray:
    """The isotropic matrix function Q diag(fun(λ)) Qᵀ (..., 3, 3) of a spectral decomposition."""
    return np.einsum("...ia,...a,...ja->...ij", vecs, fun(vals), vecs)


def _isotropic_derivative(vecs: np.ndarray, vals: np.ndarray, fun, dfun) -> np.ndarray:
    """Derivative d f(C) / dC (..., 3, 3, 3, 3) of the isotropic matrix function f of symmetric C = Q Λ Qᵀ
    (Daleckii-Krein: in the eigenbasis, component ab of df is (f(λa) - f(λb))/(λa - λb) · dC_ab, with f'(λa)
    for equal eigenvalues); symmetric in the last pair of indices."""
    la, lb = vals[..., :, None], vals[..., None, :]
    close = np.abs(la - lb) <= 1e-7 * np.maximum(np.abs(la), np.abs(lb))
    diff = np.where(close, 1.0, la - lb)
    g = np.where(close, dfun(0.5 * (la + lb)), (fun(la) - fun(lb)) / diff)
    m = np.einsum("...ia,...ka->...ika", vecs, vecs)  # Q_ia Q_ka for each eigenvector a
    d = np.einsum("...ika,...ab,...jlb->...ijkl", m, g, m)
    return 0.5 * (d + np.swapaxes(d, -1, -2))


def _half_log(x):
    return 0.5 * np.log(x)


def _half_log_prime(x):
    return 0.5 / x


def _inv_sqrt(x):
    return x**-0.5


def _inv_sqrt_prime(x):
    return -0.5 * x**-1.5


def _soil_function_finite(de, en, sn, zn, tangent=True, **params):
    """felupe ``MaterialStrain`` function for the total-Lagrange framework (``strain="finite"``).

    felupe passes the Green-Lagrange strain increment ΔE, the old E_n and the old second Piola-Kirchhoff stress
    S_n and expects the new S and dS/dE.  The soil law itself is not written in S (a yield function of S drifts
    from the Cauchy one by the mean stress times the strain, docs/fe-soil.md "Finite strain"), but in the
    rotated Kirchhoff stress τ̄ = Rᵀ τ R = U S U (τ = J σ, F = R U, U = √C, C = 1 + 2E) with the Hencky strain
    h = ln U of the same frame:

    τ̄_trial = τ̄_n + ℂ : (h - h_n),  τ̄ = return mapping of :func:`_soil_function` (same law, same ``params``),
    S = U⁻¹ τ̄ U⁻¹,

    so that a rigid rotation (U unchanged) changes nothing but the orientation of σ, and at small strain
    (U ≈ 1 + E, h ≈ E) the law is the small-strain one.  Additive Hencky increments in the rotated frame are
    exact for coaxial (proportional) stretching and the usual approximation of the logarithmic-rate
    formulations otherwise (Simo & Hughes 1998, ch. 8–9; Abaqus's co-rotational log-strain update works the
    same way).  Tangent: dS/dE = dU⁻¹/dE τ̄ U⁻¹ + U⁻¹ τ̄ dU⁻¹/dE + U⁻¹ (dτ̄/dh : dh/dE) U⁻¹, with the
    consistent dτ̄/dh of the return mapping and the isotropic-function derivatives of U⁻¹(C) and h(C).

    Arrays are felupe's (3, 3, nq, ncells); state variables as :func:`_soil_function`.
    """
    eye = np.eye(3)
    last = (-2, -1)
    c_old = eye + 2.0 * np.moveaxis(en, (0, 1), last)
    c_new = eye + 2.0 * np.moveaxis(en + de, (0, 1), last)
    vals_o, vecs_o = _spectral(c_old)
    vals, vecs = _spectral(c_new)
    u_old = _isotropic(vecs_o, vals_o, np.sqrt)
    tau_old = u_old @ np.moveaxis(sn, (0, 1), last) @ u_old
    dh = _isotropic(vecs, vals, _half_log) - _isotropic(vecs_o, vals_o, _half_log)
    dtau, tau, state = _soil_function(np.moveaxis(dh, last, (0, 1)), None, np.moveaxis(tau_old, last, (0, 1)), zn,
                                      tangent=tangent, **params)
    tau = np.moveaxis(tau, (0, 1), last)
    u_inv = _isotropic(vecs, vals, _inv_sqrt)
    stress = np.moveaxis(u_inv @ tau @ u_inv, last, (0, 1))
    dsde = None
    if tangent:
        # d/dE = 2 d/dC
        dh_de = 2.0 * _isotropic_derivative(vecs, vals, _half_log, _half_log_prime)
        du_de = 2.0 * _isotropic_derivative(vecs, vals, _inv_sqrt, _inv_sqrt_prime)
        dtau_dh = np.moveaxis(dtau, (0, 1, 2, 3), (-4, -3, -2, -1))
        dtau_de = np.einsum("...mnpq,...pqkl->...mnkl", dtau_dh, dh_de)
        tu = tau @ u_inv
        ut = u_inv @ tau
        ds = (np.einsum("...imkl,...mj->...ijkl", du_de, tu) + np.einsum("...im,...mjkl->...ijkl", ut, du_de)
              + np.einsum("...im,...mnkl,...nj->...ijkl", u_inv, dtau_de, u_inv))
        dsde = np.moveaxis(ds, (-4, -3, -2, -1), (0, 1, 2, 3))
    return dsde, stress, state


def felupe_material(model: SoilModel, apex_stiffness: float = 1e-3, viscous_ratio: float = 0.0,
                    strain: str = "small"):
    """A ``felupe.MaterialStrain`` of the soil ``model``, small or finite strain.

    Parameters
    ----------
    model : SoilModel
        The soil (not rounded: the rounded Mohr-Coulomb has no consistent tangent).
    apex_stiffness : float
        Fraction of the elastic tangent used at apex returns [-] (see ``_soil_function``).
    viscous_ratio : float
        Δt/η of the optional Duvaut-Lions regularisation [-], 0 = inviscid (see ``_soil_function``).
    strain : str
        ``"small"`` (default; felupe ``framework="small-strain"``: the return mapping works on the linearised
        strain and the Cauchy stress) or ``"finite"`` (``framework="total-lagrange"`` with
        :func:`_soil_function_finite`: the same return mapping on the rotated Kirchhoff stress U S U with
        logarithmic strain increments, so that a rigid rotation leaves the yield state unchanged and the yield
        function is the Cauchy one (times J) at any strain; felupe returns P = F S and the consistent tangent
        F F : dS/dE + 1 ⊗ S).  At F = 1, S is the Cauchy stress, so the geostatic initial stress of
        :func:`set_geostatic_stress` is the same in both.

    Notes
    -----
    State variables per quadrature point: accumulated plastic multiplier Σ Δγ [-] and the region code of the last
    return (``plasticity.REGION_*``).  felupe keeps the strain and stress of the last converged increment itself
    (ε and σ, or E and S).
    """
    import felupe as fem

    if model.rounding is not None:
        raise ParameterError("rounding", model.rounding, "None for the implicit (Newton) solver: the rounded "
                             "Mohr-Coulomb has no consistent tangent; use the explicit solver "
                             "(IndentationInput(solver='explicit'))", f"SoilModel {model.name!r}")
    framework = STRAINS[check_strain(strain, "felupe_material")]
    function = _soil_function if strain == "small" else _soil_function_finite
    kind, a, b, c = model.strength()
    return fem.MaterialStrain(material=function, dim=3, statevars=((1,), (1,)), framework=framework,
                              bulk=model.bulk_modulus, shear=model.shear_modulus, kind=kind, a=a, b=b, c=c,
                              apex_stiffness=apex_stiffness, viscous_ratio=viscous_ratio)


def quadrature_points(field) -> np.ndarray:
    """Coordinates of the quadrature points of a field's region, shape (dim, nq, ncells) [m]."""
    region = field.region
    pts = region.mesh.points[region.mesh.cells]  # (nc, nbasis, dim)
    h = region.h
    return np.einsum("aqc,cai->iqc" if h.ndim == 3 else "aq,cai->iqc", h, pts)


def geostatic_stress(model: SoilModel, depth: np.ndarray, vertical_axis: int) -> np.ndarray:
    """Gravity initial stress (3, 3, …) [Pa] at ``depth`` [m] below the surface: σv = -ρ g depth, σh = K0 σv.

    ``vertical_axis`` is the index of the vertical direction (1 in plane strain / axisymmetry, 2 in 3D).  The
    out-of-plane (hoop) direction of 2D models gets σh as well.
    """
    sv = -model.unit_weight * np.asarray(depth, dtype=float)
    stress = np.zeros((3, 3, *sv.shape))
    for i in range(3):
        stress[i, i] = sv if i == vertical_axis else model.lateral_coefficient * sv
    return stress


def set_geostatic_stress(solid, model: SoilModel, surface: float, vertical_axis: int) -> None:
    """Write the geostatic stress of the soil below the level ``surface`` [m] into ``solid``'s state variables.

    The stored stress is the old stress of the material: Cauchy with ``strain="small"``, second Piola-Kirchhoff
    with ``"finite"``; the model starts undeformed (F = 1), where the two are equal."""
    x = quadrature_points(solid.field[0])
    depth = np.maximum(surface - x[vertical_axis], 0.0)
    stress = geostatic_stress(model, depth, vertical_axis)
    sv = solid.results.statevars
    sv[-9:] = stress.reshape(9, *stress.shape[2:])
