"""Elastic–perfectly-plastic Drucker-Prager and Mohr-Coulomb return mappings (thesis §3.3, design note "Soil").

Pure per-point functions written in a numba-compatible subset (plain float math, small NumPy arrays; no Python
objects, dicts or exceptions inside), shared by the felupe soil material (:mod:`terramech.fe.soil.material`) and
the material point method of the rolling-wheel workflow, which compiles them with ``numba.njit``.  The helpers
they call are registered with ``numba.extending.register_jitable`` when numba is installed, so
``numba.njit(dp_return)`` compiles without further work; without numba they are ordinary Python functions.

Sign convention
---------------
**Tension positive** stress and strain everywhere in code.  The mean stress ``p = tr(σ)/3`` is therefore
*negative* in compression (the thesis's and Abaqus's pressure, thesis Eq 3.4, is ``-p``).  The von Mises
equivalent stress is ``q = sqrt(3/2 s:s)`` with ``s`` the stress deviator.  Principal stresses are ordered
``σ1 >= σ2 >= σ3``, so ``σ3`` is the most compressive.

Yield functions and flow potentials
-----------------------------------
Drucker-Prager (linear, flow stress ratio K = 1, thesis Eq 3.2 in tension-positive form)::

    F = q + tanβ · p - d          G = q + tanψ_DP · p

with ``β`` the friction angle and ``d`` the cohesion of the Drucker-Prager cone in the meridional (p, q) plane
and ``ψ_DP`` its dilation angle (the Mohr-Coulomb ↔ Drucker-Prager matches live in
:mod:`terramech.soil.matching`).  The apex is at ``p = d / tanβ`` (none for ``tanβ = 0``: von Mises).

Mohr-Coulomb (thesis Eq 3.6 in tension-positive form)::

    F = (σ1 - σ3) + (σ1 + σ3)·sinφ - 2c·cosφ      G = (σ1 - σ3) + (σ1 + σ3)·sinψ

with the two edges (triaxial compression ``σ1 = σ2`` and triaxial extension ``σ2 = σ3``) and the apex
``σ1 = σ2 = σ3 = c·cotφ`` (none for ``φ = 0``: Tresca).

Flow is non-associated when ``ψ != φ`` (``tanψ_DP != tanβ``): the consistent tangents are then non-symmetric.
Returns to the apex put the stress on the apex whatever ψ is (the usual practice, de Souza Neto, Perić & Owen
2008, §8.2–8.3), and the tangent there is zero (perfect plasticity).

Algorithms: the closed-form returns of de Souza Neto, Perić & Owen (2008), *Computational Methods for
Plasticity*, Boxes 8.5 (Mohr-Coulomb, principal stress space) and 8.9 (Drucker-Prager), specialised to zero
hardening, in which every return is a linear projection in the elastic metric.

Plastic multiplier ``dgamma`` (returned): for a return to the smooth cone or one Mohr-Coulomb plane it is the
multiplier Δγ of ``Δε_p = Δγ ∂G/∂σ`` (dimensionless, a strain); on a Mohr-Coulomb edge it is the sum of the two
multipliers; at the apex it is the volumetric plastic strain ``(p_trial - p_apex)/K``.  Zero means elastic.
"""

from __future__ import annotations

import math

import numpy as np

try:  # numba is optional (extra ``fe``); without it everything runs as plain Python
    import numba as _numba
    from numba.extending import register_jitable as _jitable
except ImportError:  # pragma: no cover - exercised only where numba is missing
    _numba = None

    def _jitable(func):  # type: ignore[no-redef]
        return func


__all__ = [
    "REGION_ELASTIC", "REGION_SMOOTH", "REGION_EDGE_COMPRESSION", "REGION_EDGE_EXTENSION", "REGION_APEX",
    "elastic_tangent", "dp_yield", "mc_yield",
    "dp_return", "dp_return_tangent", "mc_return", "mc_return_tangent",
    "dp_return_many", "mc_return_many",
]

#: Region codes returned by the ``*_tangent`` functions.
REGION_ELASTIC = 0
REGION_SMOOTH = 1  # Drucker-Prager cone or one Mohr-Coulomb plane
REGION_EDGE_COMPRESSION = 2  # Mohr-Coulomb σ1 = σ2 (triaxial compression edge)
REGION_EDGE_EXTENSION = 3  # Mohr-Coulomb σ2 = σ3 (triaxial extension edge)
REGION_APEX = 4

_SQRT_2_3 = math.sqrt(2.0 / 3.0)


def bulk_modulus(youngs_modulus, poisson_ratio):
    """Bulk modulus K = E / (3 (1 - 2ν)) [Pa] from Young's modulus E [Pa] and Poisson's ratio ν [-]."""
    return youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio))


def shear_modulus(youngs_modulus, poisson_ratio):
    """Shear modulus G = E / (2 (1 + ν)) [Pa] from Young's modulus E [Pa] and Poisson's ratio ν [-]."""
    return youngs_modulus / (2.0 * (1.0 + poisson_ratio))


# ----------------------------------------------------------------------------------------------------------------
# small helpers (jitable)
# ----------------------------------------------------------------------------------------------------------------
@_jitable
def elastic_tangent(bulk_modulus: float, shear_modulus: float) -> np.ndarray:
    """Isotropic elasticity tensor ``C_ijkl = K δij δkl + 2G (I_sym - 1/3 δij δkl)`` [Pa], shape (3, 3, 3, 3)."""
    c = np.zeros((3, 3, 3, 3))
    lam = bulk_modulus - 2.0 * shear_modulus / 3.0
    for i in range(3):
        for j in range(3):
            if i == j:
                for k in range(3):
                    c[i, i, k, k] += lam
            c[i, j, i, j] += shear_modulus
            c[i, j, j, i] += shear_modulus
    return c


@_jitable
def _invariants(stress: np.ndarray):
    """Mean stress p (tension positive), deviator s and von Mises q of a 3×3 stress."""
    p = (stress[0, 0] + stress[1, 1] + stress[2, 2]) / 3.0
    s = stress.copy()
    for i in range(3):
        s[i, i] -= p
    ss = 0.0
    for i in range(3):
        for j in range(3):
            ss += s[i, j] * s[i, j]
    return p, s, math.sqrt(1.5 * ss)


@_jitable
def dp_yield(stress: np.ndarray, tan_beta: float, d: float) -> float:
    """Drucker-Prager yield function ``F = q + tanβ·p - d`` [Pa] of a 3×3 stress (tension positive)."""
    p, s, q = _invariants(stress)
    return q + tan_beta * p - d


@_jitable
def _principal(stress: np.ndarray):
    """Principal stresses in descending order (σ1 >= σ2 >= σ3) and eigenvectors as columns."""
    sym = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            sym[i, j] = 0.5 * (stress[i, j] + stress[j, i])
    w, v = np.linalg.eigh(sym)
    values = np.empty(3)
    vectors = np.empty((3, 3))
    for k in range(3):
        values[k] = w[2 - k]
        for i in range(3):
            vectors[i, k] = v[i, 2 - k]
    return values, vectors


@_jitable
def mc_yield(stress: np.ndarray, sin_phi: float, cohesion: float) -> float:
    """Mohr-Coulomb yield function ``(σ1-σ3) + (σ1+σ3) sinφ - 2c cosφ`` [Pa] of a 3×3 stress (tension positive)."""
    values, vectors = _principal(stress)
    cos_phi = math.sqrt(1.0 - sin_phi * sin_phi)
    return values[0] - values[2] + (values[0] + values[2]) * sin_phi - 2.0 * cohesion * cos_phi


# ----------------------------------------------------------------------------------------------------------------
# Drucker-Prager
# ----------------------------------------------------------------------------------------------------------------
@_jitable
def _dp_core(stress_trial, bulk_modulus, shear_modulus, tan_beta, d, tan_psi, want_tangent):
    p_tr, s_tr, q_tr = _invariants(stress_trial)
    f_tr = q_tr + tan_beta * p_tr - d
    tangent = np.zeros((3, 3, 3, 3))
    tol = 1e-12 * (abs(d) + q_tr + abs(p_tr) + 1.0)
    if f_tr <= tol:
        if want_tangent:
            tangent = elastic_tangent(bulk_modulus, shear_modulus)
        return stress_trial.copy(), 0.0, REGION_ELASTIC, tangent
    h = 3.0 * shear_modulus + bulk_modulus * tan_beta * tan_psi
    dgamma = f_tr / h
    if q_tr - 3.0 * shear_modulus * dgamma >= 0.0 or tan_beta <= 0.0:
        # smooth cone: s = s_tr (1 - 3GΔγ/q_tr), p = p_tr - K tanψ Δγ
        factor = 1.0 - 3.0 * shear_modulus * dgamma / q_tr
        p = p_tr - bulk_modulus * tan_psi * dgamma
        stress = s_tr * factor
        for i in range(3):
            stress[i, i] += p
        if want_tangent:
            norm_s = _SQRT_2_3 * q_tr
            n = s_tr / norm_s
            g = shear_modulus
            k = bulk_modulus
            a = 3.0 * g * dgamma / q_tr
            c_nn = 2.0 * g * a - 6.0 * g * g / h
            c_ni = -3.0 * g * _SQRT_2_3 * k * tan_beta / h
            c_in = -k * tan_psi * math.sqrt(6.0) * g / h
            c_ii = k * (1.0 - k * tan_psi * tan_beta / h)
            dev = 2.0 * g * (1.0 - a)
            for i in range(3):
                for j in range(3):
                    for m in range(3):
                        for l in range(3):
                            val = c_nn * n[i, j] * n[m, l]
                            if m == l:
                                val += c_ni * n[i, j]
                            if i == j:
                                val += c_in * n[m, l]
                                if m == l:
                                    val += c_ii - dev / 3.0
                            if i == m and j == l:
                                val += 0.5 * dev
                            if i == l and j == m:
                                val += 0.5 * dev
                            tangent[i, j, m, l] = val
        return stress, dgamma, REGION_SMOOTH, tangent
    # apex
    p_apex = d / tan_beta
    stress = np.zeros((3, 3))
    for i in range(3):
        stress[i, i] = p_apex
    return stress, (p_tr - p_apex) / bulk_modulus, REGION_APEX, tangent


@_jitable
def dp_return(stress_trial, bulk_modulus, shear_modulus, tan_beta, d, tan_psi):
    """Drucker-Prager elastic–perfectly-plastic return mapping at one point.

    Parameters
    ----------
    stress_trial : ndarray, shape (3, 3)
        Elastic trial stress ``σ_n + C:Δε`` [Pa], tension positive, symmetric, float64.
    bulk_modulus, shear_modulus : float
        Elastic K and G [Pa].
    tan_beta : float
        tan β of the Drucker-Prager friction angle β [-] (``>= 0``; 0 gives von Mises).
    d : float
        Drucker-Prager cohesion d [Pa] (``q`` at ``p = 0``).
    tan_psi : float
        tan ψ of the Drucker-Prager dilation angle [-] (``= tan_beta`` for associated flow).

    Returns
    -------
    stress : ndarray, shape (3, 3)
        Returned stress [Pa].
    dgamma : float
        Plastic multiplier (see module docstring); 0 for an elastic step.
    """
    stress, dgamma, region, tangent = _dp_core(stress_trial, bulk_modulus, shear_modulus, tan_beta, d, tan_psi,
                                               False)
    return stress, dgamma


@_jitable
def dp_return_tangent(stress_trial, bulk_modulus, shear_modulus, tan_beta, d, tan_psi):
    """:func:`dp_return` plus the consistent tangent ``dσ/dε`` [Pa], shape (3, 3, 3, 3), and the region code.

    Returns ``(stress, dgamma, region, tangent)``; ``region`` is one of the ``REGION_*`` codes.  The tangent is
    non-symmetric (major) for non-associated flow; zero at the apex.
    """
    return _dp_core(stress_trial, bulk_modulus, shear_modulus, tan_beta, d, tan_psi, True)


# ----------------------------------------------------------------------------------------------------------------
# Mohr-Coulomb
# ----------------------------------------------------------------------------------------------------------------
@_jitable
def _dot3(a, b):
    """a·b of two 3-vectors, without numba's BLAS call (whose overhead dominates at this size)."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@_jitable
def _elastic_action(b, lam, two_g):
    """D·b of the principal elasticity matrix D = λ·1⊗1 + 2G·I [Pa] on a 3-vector."""
    trace = lam * (b[0] + b[1] + b[2])
    out = np.empty(3)
    for i in range(3):
        out[i] = trace + two_g * b[i]
    return out


@_jitable
def _identity_minus(u1, v1, u2, v2):
    """I - u1⊗v1 - u2⊗v2 (3×3)."""
    out = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            out[i, j] = (1.0 if i == j else 0.0) - u1[i] * v1[j] - u2[i] * v2[j]
    return out


@_jitable
def _mc_principal(sig_tr, bulk_modulus, shear_modulus, sin_phi, cohesion, sin_psi):
    """Return in principal stress space.  ``sig_tr`` descending; returns (sig, dgamma, region, M = dσ/dσ_tr).

    Written with 3-vector helpers instead of matrix products: a point's return is called once per quadrature
    point and explicit step, where numba's allocations and BLAS calls cost more than the arithmetic."""
    cos_phi = math.sqrt(max(1.0 - sin_phi * sin_phi, 0.0))
    f_tr = sig_tr[0] - sig_tr[2] + (sig_tr[0] + sig_tr[2]) * sin_phi - 2.0 * cohesion * cos_phi
    tol = 1e-12 * (abs(cohesion) + abs(sig_tr[0]) + abs(sig_tr[2]) + 1.0)
    if f_tr <= tol:
        return sig_tr.copy(), 0.0, REGION_ELASTIC, np.eye(3)
    lam = bulk_modulus - 2.0 * shear_modulus / 3.0
    two_g = 2.0 * shear_modulus
    zero = np.zeros(3)
    # main plane
    a1 = np.array([1.0 + sin_phi, 0.0, -1.0 + sin_phi])
    b1 = np.array([1.0 + sin_psi, 0.0, -1.0 + sin_psi])
    db1 = _elastic_action(b1, lam, two_g)
    den = _dot3(a1, db1)
    dgamma = f_tr / den
    sig = sig_tr - dgamma * db1
    if sig[0] >= sig[1] and sig[1] >= sig[2]:
        return sig, dgamma, REGION_SMOOTH, _identity_minus(db1, a1 / den, zero, zero)
    # edge: compression edge (σ1 = σ2) if the intermediate stress came out above σ1, extension edge otherwise
    if sig[1] > sig[0]:
        region = REGION_EDGE_COMPRESSION
        a2 = np.array([0.0, 1.0 + sin_phi, -1.0 + sin_phi])
        b2 = np.array([0.0, 1.0 + sin_psi, -1.0 + sin_psi])
        f2 = sig_tr[1] - sig_tr[2] + (sig_tr[1] + sig_tr[2]) * sin_phi - 2.0 * cohesion * cos_phi
    else:
        region = REGION_EDGE_EXTENSION
        a2 = np.array([1.0 + sin_phi, -1.0 + sin_phi, 0.0])
        b2 = np.array([1.0 + sin_psi, -1.0 + sin_psi, 0.0])
        f2 = sig_tr[0] - sig_tr[1] + (sig_tr[0] + sig_tr[1]) * sin_phi - 2.0 * cohesion * cos_phi
    db2 = _elastic_action(b2, lam, two_g)
    a00, a01, a10, a11 = _dot3(a1, db1), _dot3(a1, db2), _dot3(a2, db1), _dot3(a2, db2)
    det = a00 * a11 - a01 * a10
    g1 = (a11 * f_tr - a01 * f2) / det
    g2 = (-a10 * f_tr + a00 * f2) / det
    sig = sig_tr - g1 * db1 - g2 * db2
    p = (sig[0] + sig[1] + sig[2]) / 3.0
    beyond_apex = sin_phi > 0.0 and p * sin_phi > cohesion * cos_phi
    if (g1 >= 0.0 and g2 >= 0.0 and not beyond_apex) or sin_phi <= 0.0:  # Tresca (φ = 0) has no apex
        # M = I - [Db1 Db2] A^-1 [a1 a2]^T
        mmat = _identity_minus(db1, (a11 * a1 - a01 * a2) / det, db2, (-a10 * a1 + a00 * a2) / det)
        return sig, g1 + g2, region, mmat
    # apex (only reachable for φ > 0)
    p_apex = cohesion * cos_phi / sin_phi
    p_tr = (sig_tr[0] + sig_tr[1] + sig_tr[2]) / 3.0
    sig = np.full(3, p_apex)
    return sig, (p_tr - p_apex) / bulk_modulus, REGION_APEX, np.zeros((3, 3))


@_jitable
def _mc_core(stress_trial, bulk_modulus, shear_modulus, sin_phi, cohesion, sin_psi, want_tangent):
    values, vectors = _principal(stress_trial)
    sig, dgamma, region, mmat = _mc_principal(values, bulk_modulus, shear_modulus, sin_phi, cohesion, sin_psi)
    tangent = np.zeros((3, 3, 3, 3))
    if region == REGION_ELASTIC:
        if want_tangent:
            tangent = elastic_tangent(bulk_modulus, shear_modulus)
        return stress_trial.copy(), 0.0, region, tangent
    stress = np.zeros((3, 3))
    for k in range(3):
        for i in range(3):
            for j in range(3):
                stress[i, j] += sig[k] * vectors[i, k] * vectors[j, k]
    if want_tangent and region != REGION_APEX:
        # dσ/dε = Σ (M D)_ab E_a⊗E_b + Σ_{a≠b} 2G (σa-σb)/(σtr_a-σtr_b) sym(E_ab⊗E_ab), E_ab = e_a⊗e_b
        lam = bulk_modulus - 2.0 * shear_modulus / 3.0
        dmat = np.full((3, 3), lam)
        for i in range(3):
            dmat[i, i] += 2.0 * shear_modulus
        md = mmat @ dmat
        scale = abs(values[0]) + abs(values[2]) + abs(cohesion) + 1.0
        for a in range(3):
            for b in range(3):
                if a == b:
                    coef = 0.0
                else:
                    gap = values[a] - values[b]
                    if abs(gap) > 1e-10 * scale:
                        coef = 2.0 * shear_modulus * (sig[a] - sig[b]) / gap
                    else:
                        coef = 2.0 * shear_modulus * (mmat[a, a] - mmat[a, b])
                for i in range(3):
                    for j in range(3):
                        eai = vectors[i, a]
                        ebj = vectors[j, b]
                        for m in range(3):
                            for l in range(3):
                                val = md[a, b] * vectors[i, a] * vectors[j, a] * vectors[m, b] * vectors[l, b]
                                if a != b:
                                    val += 0.5 * coef * eai * ebj * (vectors[m, a] * vectors[l, b]
                                                                     + vectors[m, b] * vectors[l, a])
                                tangent[i, j, m, l] += val
    return stress, dgamma, region, tangent


@_jitable
def mc_return(stress_trial, bulk_modulus, shear_modulus, sin_phi, cohesion, sin_psi):
    """Mohr-Coulomb elastic–perfectly-plastic return mapping at one point (planes, edges, apex).

    Parameters
    ----------
    stress_trial : ndarray, shape (3, 3)
        Elastic trial stress ``σ_n + C:Δε`` [Pa], tension positive, symmetric, float64.
    bulk_modulus, shear_modulus : float
        Elastic K and G [Pa].
    sin_phi : float
        sin φ of the friction angle [-] (``0 <= sin φ < 1``; 0 gives Tresca).
    cohesion : float
        Cohesion c [Pa].
    sin_psi : float
        sin ψ of the dilation angle [-] (``= sin_phi`` for associated flow).

    Returns
    -------
    stress : ndarray, shape (3, 3)
        Returned stress [Pa].
    dgamma : float
        Plastic multiplier (see module docstring); 0 for an elastic step.
    """
    stress, dgamma, region, tangent = _mc_core(stress_trial, bulk_modulus, shear_modulus, sin_phi, cohesion,
                                               sin_psi, False)
    return stress, dgamma


@_jitable
def mc_return_tangent(stress_trial, bulk_modulus, shear_modulus, sin_phi, cohesion, sin_psi):
    """:func:`mc_return` plus the consistent tangent ``dσ/dε`` [Pa], shape (3, 3, 3, 3), and the region code.

    Returns ``(stress, dgamma, region, tangent)``.  The tangent combines the principal-space projection of the
    active planes with the spin terms of an isotropic tensor function (de Souza Neto et al. 2008, Box 8.6).
    """
    return _mc_core(stress_trial, bulk_modulus, shear_modulus, sin_phi, cohesion, sin_psi, True)


# ----------------------------------------------------------------------------------------------------------------
# vectorised wrappers
# ----------------------------------------------------------------------------------------------------------------
@_jitable
def _loop(kind, stress_trial, bulk_modulus, shear_modulus, a, b, c, want_tangent):
    """Loop over points; ``kind`` 0 = Drucker-Prager (a, b, c = tanβ, d, tanψ), 1 = Mohr-Coulomb (sinφ, c, sinψ)."""
    n = stress_trial.shape[0]
    stress = np.empty((n, 3, 3))
    dgamma = np.empty(n)
    region = np.empty(n, dtype=np.int64)
    tangent = np.empty((n if want_tangent else 0, 3, 3, 3, 3))
    for k in range(n):
        if kind == 0:
            s, g, r, t = _dp_core(stress_trial[k], bulk_modulus, shear_modulus, a, b, c, want_tangent)
        else:
            s, g, r, t = _mc_core(stress_trial[k], bulk_modulus, shear_modulus, a, b, c, want_tangent)
        stress[k] = s
        dgamma[k] = g
        region[k] = r
        if want_tangent:
            tangent[k] = t
    return stress, dgamma, region, tangent


_compiled: list = []


def _kernel():
    """The loop over points, compiled with numba (cached on disk) when numba is installed, else plain Python."""
    if not _compiled:
        _compiled.append(_numba.njit(cache=True)(_loop) if _numba is not None else _loop)
    return _compiled[0]


def _many(kind, stress_trial, bulk_modulus, shear_modulus, a, b, c, tangent):
    trial = np.asarray(stress_trial, dtype=float)
    shape = trial.shape[:-2]
    if trial.shape[-2:] != (3, 3):
        raise ValueError(f"stress_trial must have shape (..., 3, 3), got {trial.shape}")
    flat = np.ascontiguousarray(trial.reshape(-1, 3, 3))
    stress, dgamma, region, tan = _kernel()(kind, flat, float(bulk_modulus), float(shear_modulus), float(a),
                                                float(b), float(c), bool(tangent))
    out = (stress.reshape(*shape, 3, 3), dgamma.reshape(shape), region.reshape(shape))
    if tangent:
        return out + (tan.reshape(*shape, 3, 3, 3, 3),)
    return out


def dp_return_many(stress_trial, bulk_modulus, shear_modulus, tan_beta, d, tan_psi, tangent=False):
    """:func:`dp_return` over many points.

    Parameters
    ----------
    stress_trial : array_like, shape (..., 3, 3)
        Trial stresses [Pa], tension positive.
    bulk_modulus, shear_modulus, tan_beta, d, tan_psi : float
        As :func:`dp_return`.
    tangent : bool
        Also return the consistent tangents.

    Returns
    -------
    stress : ndarray (..., 3, 3); dgamma : ndarray (...); region : ndarray of int (...);
    and, with ``tangent=True``, the tangents : ndarray (..., 3, 3, 3, 3) [Pa].
    """
    return _many(0, stress_trial, bulk_modulus, shear_modulus, tan_beta, d, tan_psi, tangent)


def mc_return_many(stress_trial, bulk_modulus, shear_modulus, sin_phi, cohesion, sin_psi, tangent=False):
    """:func:`mc_return` over many points; arguments and results as :func:`dp_return_many`."""
    return _many(1, stress_trial, bulk_modulus, shear_modulus, sin_phi, cohesion, sin_psi, tangent)
