"""Rounded Mohr-Coulomb: the hexagonal cone with its edges and apex smoothed (after Abbo & Sloan 1995).

Why: the sharp Mohr-Coulomb surface of :mod:`.plasticity` has edges (triaxial compression and extension) and an
apex, where the flow direction jumps.  The frictional indentation (φ = 45°, ψ = 0, nearly no cohesion) flows
under a held wheel beyond s/d ≈ 0.05 with the sharp surface (docs/fe-soil.md); a surface that is smooth
everywhere but close to Mohr-Coulomb tests whether the edges are the cause (measured: they are not; the
rounded surface scatters beyond s/d 0.045 as the sharp one, docs/fe-soil.md).  This module adds the rounded
surface as a separate option (:attr:`.material.SoilModel.rounding`); :mod:`.plasticity` is not changed.

The surface (tension positive, as :mod:`.plasticity`; p = tr σ / 3, σ̄ = sqrt(J2), Lode angle θ ∈ [-30°, 30°]
with sin 3θ = -(3√3/2)·J3/σ̄³, so that θ = +30° is triaxial compression σ1 = σ2 and -30° triaxial extension)::

    F = p·sinφ + sqrt(σ̄²·K(θ)² + a²·sin²φ) - c·cosφ

with the Mohr-Coulomb deviatoric function K(θ) = cosθ - sinθ·sinφ/√3 for |θ| <= θT (there σ̄·K(θ) is exactly
(σ1 - σ3)/2 - s2·sinφ/2, so F is Mohr-Coulomb itself when a = 0) and K(θ) = A - B·sin 3θ for |θ| > θT, with A
and B (one pair per sign of θ) such that K and dK/dθ are continuous at ±θT (Abbo & Sloan's construction; the
constants are derived here from those two conditions, :func:`lode_constants`).  The hyperbola parameter a [Pa]
rounds the apex: the tip moves from c·cotφ to c·cotφ - a.  The flow potential G has the same form with ψ for φ
(and the same θT and a).

The surface lies inside the sharp one (it is weaker): at a given p and θ its deviatoric radius is that of
Mohr-Coulomb times ``K_MC(θ)/K(θ)·sqrt(1 - (a·sinφ / (c·cosφ - p·sinφ))²)`` (:func:`radius_ratio`); the Lode
rounding changes the triaxial failure stresses (θ = ±30°) by at most :func:`lode_bound` and leaves the
plane-strain failure stress of ψ = 0 flow (θ = 0, σ2 = p) unchanged, the apex rounding changes both by the
square-root factor.

Return mapping: the cutting-plane algorithm (Ortiz & Simo 1986) in principal stress space, which needs only the
gradients of F and G: σ ← σ - ΔΛ·D·∂G/∂σ with ΔΛ = F / (∂F/∂σ·D·∂G/∂σ), repeated until |F| is below 1e-10 of
the stress scale.  It is first order but the explicit solver's strain increments are small, so it converges in
a few iterations.  No consistent tangent: the rounded surface is for the explicit solver (:mod:`.explicit`).
Trial stresses beyond the tip (no return along G reaches the surface: ψ = 0 flow keeps p) go to the tip.
"""

from __future__ import annotations

import math

import numpy as np

from dataclasses import dataclass

from ...errors import check_range
from .plasticity import _jitable, _principal

__all__ = ["MCRounding", "check_rounding", "lode_constants", "lode_function", "lode_bound", "radius_ratio",
           "rounded_yield", "rounded_return", "rounded_return_principal", "rounded_return_many"]

_SQRT3 = math.sqrt(3.0)
_MAX_ITER = 100


@_jitable
def lode_constants(sin_phi: float, theta_t: float):
    """``(A+, B+, A-, B-)`` of the rounded K(θ) = A - B·sin 3θ for θ > θT (+) and θ < -θT (-).

    Chosen so that K and dK/dθ equal the Mohr-Coulomb K_MC(θ) = cosθ - sinθ·sinφ/√3 at ±θT:
    B = -K_MC'(±θT) / (3 cos 3θT), A = K_MC(±θT) + B·sin(±3θT)."""
    c3 = math.cos(3.0 * theta_t)
    s3 = math.sin(3.0 * theta_t)
    st, ct = math.sin(theta_t), math.cos(theta_t)
    k = sin_phi / _SQRT3
    # K_MC'(θ) = -sinθ - cosθ·sinφ/√3
    b_plus = (st + ct * k) / (3.0 * c3)
    a_plus = (ct - st * k) + b_plus * s3
    b_minus = (-st + ct * k) / (3.0 * c3)
    a_minus = (ct + st * k) - b_minus * s3
    return a_plus, b_plus, a_minus, b_minus


@_jitable
def lode_function(theta: float, sin_phi: float, theta_t: float) -> float:
    """Rounded deviatoric function K(θ) [-] (θ [rad] in [-π/6, π/6], θT [rad] in (0, π/6))."""
    if abs(theta) <= theta_t:
        return math.cos(theta) - math.sin(theta) * sin_phi / _SQRT3
    a_p, b_p, a_m, b_m = lode_constants(sin_phi, theta_t)
    if theta > 0.0:
        return a_p - b_p * math.sin(3.0 * theta)
    return a_m - b_m * math.sin(3.0 * theta)


def lode_bound(sin_phi: float, theta_t: float, samples: int = 2001) -> float:
    """Largest relative change of the deviatoric radius by the Lode rounding, max |K_MC(θ)/K(θ) - 1| [-] over
    θ ∈ [-30°, 30°] (sampled), the bound of the triaxial failure stresses' change at a given p."""
    theta = np.linspace(-math.pi / 6, math.pi / 6, samples)
    k_mc = np.cos(theta) - np.sin(theta) * sin_phi / _SQRT3
    k = np.array([lode_function(float(t), sin_phi, theta_t) for t in theta])
    return float(np.max(np.abs(k_mc / k - 1.0)))


def radius_ratio(p: float, theta: float, sin_phi: float, cohesion: float, theta_t: float, apex: float) -> float:
    """Deviatoric failure radius of the rounded surface over that of Mohr-Coulomb at mean stress p [Pa] (tension
    positive) and Lode angle θ [rad]: ``K_MC(θ)/K(θ)·sqrt(1 - (a·sinφ/X)²)``, X = c·cosφ - p·sinφ [Pa]."""
    cos_phi = math.sqrt(1.0 - sin_phi * sin_phi)
    x = cohesion * cos_phi - p * sin_phi
    k_mc = math.cos(theta) - math.sin(theta) * sin_phi / _SQRT3
    return k_mc / lode_function(theta, sin_phi, theta_t) * math.sqrt(1.0 - (apex * sin_phi / x) ** 2)


def check_rounding(theta_t: float, apex_fraction: float) -> None:
    """Validate the rounding parameters: θT [rad] in (0, 30°), apex fraction a/(c·cotφ) in [0, 1)."""
    check_range("lode_transition_angle", theta_t, 0.0, math.pi / 6, low_inclusive=False, high_inclusive=False,
                unit="rad", context="rounded Mohr-Coulomb (Abbo & Sloan recommend 25°–29°)")
    check_range("apex_fraction", apex_fraction, 0.0, 1.0, high_inclusive=False, unit="-",
                context="rounded Mohr-Coulomb (a / (c·cotφ); 0.05 is usual)")


@dataclass(frozen=True)
class MCRounding:
    """Rounding of the Mohr-Coulomb surface (:attr:`.material.SoilModel.rounding`; explicit solver only).

    Parameters
    ----------
    lode_transition_angle : float
        θT [rad], ``0 < θT < 30°``: the Lode angle beyond which the edges are rounded (default 29°: the
        triaxial compression strength at φ = 45° is then 1.1 % below Mohr-Coulomb, :func:`lode_bound`).
    apex_fraction : float
        a / (c·cotφ) [-], ``0 <= . < 1``: the apex hyperbola parameter as a fraction of the tip's mean stress
        (default 0.05, Abbo & Sloan's usual value).
    """

    lode_transition_angle: float = math.radians(29.0)
    apex_fraction: float = 0.05

    def __post_init__(self) -> None:
        check_rounding(self.lode_transition_angle, self.apex_fraction)

    def apex(self, sin_phi: float, cohesion: float) -> float:
        """The apex rounding a [Pa] for sinφ [-] and c [Pa] (0 for φ = 0: Tresca has no apex)."""
        if sin_phi <= 0.0:
            return 0.0
        return self.apex_fraction * cohesion * math.sqrt(1.0 - sin_phi * sin_phi) / sin_phi


# ----------------------------------------------------------------------------------------------------------------
# yield function and gradient in principal stress space (jitable)
# ----------------------------------------------------------------------------------------------------------------
@_jitable
def _surface(sig, sin_a, cohesion, theta_t, apex, want_grad):
    """F (or G with sin_a = sinψ, cohesion 0) and its gradient ∂/∂σ_i of three principal stresses (any order).

    Returns ``(value, grad)``; value = p·sin_a + sqrt(T² + apex²·sin_a²) - c·cos_a with T = σ̄·K(θ)."""
    p = (sig[0] + sig[1] + sig[2]) / 3.0
    s = np.empty(3)
    for i in range(3):
        s[i] = sig[i] - p
    j2 = 0.5 * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2])
    j3 = s[0] * s[1] * s[2]
    sbar = math.sqrt(j2)
    cos_a = math.sqrt(max(1.0 - sin_a * sin_a, 0.0))
    grad_t = np.zeros(3)
    scale = abs(p) + sbar + abs(cohesion) + 1e-300
    if sbar <= 1e-14 * scale:
        t = 0.0
    else:
        sin3 = -1.5 * _SQRT3 * j3 / (sbar * sbar * sbar)
        sin3 = min(1.0, max(-1.0, sin3))
        theta = math.asin(sin3) / 3.0
        k = sin_a / _SQRT3
        if abs(theta) <= theta_t:
            # T = (σ_max - σ_min)/2 - s_mid·sinφ/2: linear in the principal stresses
            i_max, i_min = 0, 0
            for i in range(3):
                if sig[i] > sig[i_max]:
                    i_max = i
                if sig[i] < sig[i_min]:
                    i_min = i
            if i_max == i_min:
                i_min = (i_max + 1) % 3
            i_mid = 3 - i_max - i_min
            t = 0.5 * (sig[i_max] - sig[i_min]) - 0.5 * s[i_mid] * sin_a
            if want_grad:
                for i in range(3):
                    grad_t[i] = k * _SQRT3 / 6.0  # -½ sinφ · (-1/3)
                grad_t[i_mid] = -k * _SQRT3 / 3.0  # -½ sinφ · (2/3)
                grad_t[i_max] += 0.5
                grad_t[i_min] -= 0.5
        else:
            a_p, b_p, a_m, b_m = lode_constants(sin_a, theta_t)
            aa, bb = (a_p, b_p) if theta > 0.0 else (a_m, b_m)
            # T = A σ̄ - B σ̄ sin3θ = A σ̄ + B (3√3/2) J3 / σ̄²
            c3 = 1.5 * _SQRT3
            t = aa * sbar + bb * c3 * j3 / j2
            if want_grad:
                for i in range(3):
                    dj3 = s[(i + 1) % 3] * s[(i + 2) % 3] + j2 / 3.0  # ∂J3/∂σ_i (Σ_{i<j} s_i s_j = -J2)
                    grad_t[i] = aa * s[i] / (2.0 * sbar) + bb * c3 * (dj3 / j2 - j3 * s[i] / (j2 * j2))
    root = math.sqrt(t * t + apex * apex * sin_a * sin_a)
    value = p * sin_a + root - cohesion * cos_a
    grad = np.zeros(3)
    if want_grad:
        for i in range(3):
            grad[i] = sin_a / 3.0 + (t / root * grad_t[i] if root > 0.0 else 0.0)
    return value, grad


@_jitable
def rounded_yield(stress, sin_phi, cohesion, theta_t, apex):
    """Rounded Mohr-Coulomb yield function F [Pa] of a 3×3 stress (tension positive; θT [rad], a [Pa])."""
    values, vectors = _principal(stress)
    value, grad = _surface(values, sin_phi, cohesion, theta_t, apex, False)
    return value


@_jitable
def rounded_return_principal(sig_tr, bulk_modulus, shear_modulus, sin_phi, cohesion, sin_psi, theta_t, apex):
    """Cutting-plane return of principal trial stresses ``sig_tr`` (any order).

    Returns ``(sig, dlambda, iterations)``: the returned principal stresses, the plastic multiplier ΣΔΛ [-]
    (0: elastic; for a return to the tip, the volumetric plastic strain (p_tr - p_tip)/K) and the cutting-plane
    iterations (-1: sent to the tip)."""
    cos_phi = math.sqrt(max(1.0 - sin_phi * sin_phi, 0.0))
    f, grad_f = _surface(sig_tr, sin_phi, cohesion, theta_t, apex, True)
    scale = abs(sig_tr[0]) + abs(sig_tr[1]) + abs(sig_tr[2]) + abs(cohesion) + 1e-300
    tol = 1e-10 * scale
    if f <= tol:
        return sig_tr.copy(), 0.0, 0
    lam = bulk_modulus - 2.0 * shear_modulus / 3.0
    p_tr = (sig_tr[0] + sig_tr[1] + sig_tr[2]) / 3.0
    p_tip = (cohesion * cos_phi / sin_phi - apex) if sin_phi > 0.0 else 0.0
    if sin_phi > 0.0 and sin_psi <= 0.0 and p_tr >= p_tip:
        # ψ = 0 flow is deviatoric (keeps p): beyond the tip no return reaches the surface
        return np.full(3, p_tip), (p_tr - p_tip) / bulk_modulus, -1
    sig = sig_tr.copy()
    total = 0.0
    for it in range(1, _MAX_ITER + 1):
        g, grad_g = _surface(sig, sin_psi, 0.0, theta_t, apex, True)
        trace = grad_g[0] + grad_g[1] + grad_g[2]
        dg = np.empty(3)
        for i in range(3):
            dg[i] = 2.0 * shear_modulus * grad_g[i] + lam * trace
        den = grad_f[0] * dg[0] + grad_f[1] * dg[1] + grad_f[2] * dg[2]
        if den <= 0.0:
            break
        dl = f / den
        for i in range(3):
            sig[i] -= dl * dg[i]
        total += dl
        f, grad_f = _surface(sig, sin_phi, cohesion, theta_t, apex, True)
        if abs(f) <= tol:
            return sig, total, it
    if sin_phi > 0.0:  # no convergence (near the tip): the tip
        return np.full(3, p_tip), max(p_tr - p_tip, 0.0) / bulk_modulus, -1
    return sig, total, _MAX_ITER


@_jitable
def rounded_return(stress_trial, bulk_modulus, shear_modulus, sin_phi, cohesion, sin_psi, theta_t, apex):
    """Rounded Mohr-Coulomb elastic–perfectly-plastic return of a 3×3 trial stress [Pa] (tension positive).

    Parameters as :func:`.plasticity.mc_return`, plus θT [rad] (Lode transition angle) and a [Pa] (apex
    rounding).  Returns ``(stress, dlambda)`` as :func:`.plasticity.mc_return`."""
    values, vectors = _principal(stress_trial)
    sig, dlam, it = rounded_return_principal(values, bulk_modulus, shear_modulus, sin_phi, cohesion, sin_psi,
                                             theta_t, apex)
    if dlam == 0.0:
        return stress_trial.copy(), 0.0
    stress = np.zeros((3, 3))
    for k in range(3):
        for i in range(3):
            for j in range(3):
                stress[i, j] += sig[k] * vectors[i, k] * vectors[j, k]
    return stress, dlam


def _loop(stress_trial, bulk_modulus, shear_modulus, sin_phi, cohesion, sin_psi, theta_t, apex):
    n = stress_trial.shape[0]
    stress = np.empty((n, 3, 3))
    dlam = np.empty(n)
    for k in range(n):
        stress[k], dlam[k] = rounded_return(stress_trial[k], bulk_modulus, shear_modulus, sin_phi, cohesion,
                                            sin_psi, theta_t, apex)
    return stress, dlam


def rounded_return_many(stress_trial, bulk_modulus, shear_modulus, sin_phi, cohesion, sin_psi, theta_t, apex):
    """:func:`rounded_return` over trial stresses of shape (..., 3, 3) [Pa]; returns (stress, dlambda)."""
    trial = np.asarray(stress_trial, dtype=float)
    shape = trial.shape[:-2]
    stress, dlam = _loop(trial.reshape(-1, 3, 3), float(bulk_modulus), float(shear_modulus), float(sin_phi),
                         float(cohesion), float(sin_psi), float(theta_t), float(apex))
    return stress.reshape(*shape, 3, 3), dlam.reshape(shape)
