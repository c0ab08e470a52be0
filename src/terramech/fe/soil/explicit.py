"""Quasi-static explicit solution of the soil cases: dynamic relaxation with local damping (no tangent, no Newton).

Why: with non-associated flow (ψ < φ) and a nearly cohesionless soil the implicit Newton solve of the
frictional indentation cycles (quadrature points toggle between the elastic and the plastic branch of the return
mapping; docs/fe-soil.md).  The thesis ran its indentation models with Abaqus/Explicit (thesis §3.2); here the
same soil, mesh, return mappings (:mod:`.plasticity`) and penalty contact (``felupe.ContactRigidCylinder``) as
the implicit model are driven by an explicit pseudo-dynamic scheme that needs no tangent:

- **Central differences** with the pseudo-time step Δt = 1 and a **fictitious diagonal mass** from Gershgorin's
  bound of the elastic stiffness, m_i = f·(1 + α)/4·Σ_j |K_ij| (Underwood 1983, dynamic relaxation; f =
  ``mass_safety`` > 1; the factor 1 + α because local damping amplifies a force that opposes the velocity),
  which makes Δt = 1 stable for every element size (what Abaqus calls mass scaling, carried to the limit: only
  the static solution is wanted).  The contact penalty stiffness is added to the nodes it acts on.
- **Local (non-viscous) damping** F_d = -α |F| sign(v) per degree of freedom (Cundall 1987, the scheme of FLAC;
  α = ``damping``): it damps accelerations, not steady motion, so a plastic mechanism is not resisted.
- Each step is one material increment: the strain increment of the step goes through the elastic–perfectly-
  plastic return mapping from the accepted stress (path following in pseudo time), and the contact's stick
  reference is accepted after each step.
- The load parameter (the wheel's sinkage) is ramped linearly over ``steps_per_increment`` steps per increment,
  then held while the model relaxes until the out-of-balance force ratio ‖F_free‖ / ‖R_prescribed‖ falls below
  ``relax_tol`` (or ``max_relax_steps`` pass); the force is recorded there, with the ratio reached and the
  kinetic energy as a fraction of the external work (both stored, the quasi-static checks).

The internal force is our own vectorised evaluation on felupe's region (shape-function gradients and
integration weights), checked against felupe's ``SolidBody`` assembly by a test.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...errors import ConvergenceError, check_range
from . import plasticity
from .plasticity import _dp_core, _jitable, _mc_principal
from .rounded import rounded_return_many, rounded_return_principal


@dataclass(frozen=True)
class ExplicitSettings:
    """Settings of the explicit quasi-static solver (:func:`explicit_push`).

    Parameters
    ----------
    steps_per_increment : int
        Pseudo-time steps over which the load parameter is ramped from one target to the next (the loading rate:
        twice as many steps is half the rate; the quasi-static check runs both).
    damping : float
        Local damping coefficient α, ``0 < α < 1`` (FLAC's default is 0.8; 0.5 relaxed the indentation model in
        fewer steps, measured in docs/fe-soil.md).
    mass_safety : float
        Factor f ``> 1`` on Gershgorin's stable fictitious mass (1 + α)/4·Σ_j |K_ij| (the mass-scaling factor).
        The bound is computed once on the reference mesh: with ``strain="finite"`` the elements compressed at a
        contact edge grow stiffer than it, and the cohesive indentation (level 0) went unstable at s/d 0.075 with
        1.25; 3 reached s/d 0.1 on the Newton curve within 0.7 % (docs/fe-soil.md "Finite strain").
    relax_tol : float
        Out-of-balance ratio ‖F_free‖ / ‖R_prescribed‖ at which a held increment counts as in equilibrium.
    force_tol, force_window : float, int
        A held increment is in equilibrium when, besides ``relax_tol``, the driven force changed by less than
        ``force_tol`` (relative) over the last ``force_window`` steps: a mechanism that keeps flowing at a fixed
        load parameter (measured: the non-associated Mohr-Coulomb frictional soil) is not an equilibrium.
    max_relax_steps : int
        Largest number of held steps per increment; not reaching ``relax_tol`` and ``force_tol`` in them raises
        :class:`ConvergenceError` when ``strict``.
    strict : bool
        Raise when an increment does not reach ``relax_tol`` (else record it with the ratio reached).
    trace_every : int
        Record (step, load parameter, force, out-of-balance ratio, kinetic energy) every so many steps into
        :attr:`ExplicitHistory.trace` (0: not at all).
    """

    steps_per_increment: int = 2000
    damping: float = 0.5
    mass_safety: float = 1.25
    relax_tol: float = 1e-3
    force_tol: float = 1e-3
    force_window: int = 100
    max_relax_steps: int = 20000
    strict: bool = True
    trace_every: int = 0

    def __post_init__(self) -> None:
        check_range("steps_per_increment", self.steps_per_increment, 1, 10**7, high_inclusive=True)
        check_range("damping", self.damping, 0.0, 1.0, low_inclusive=False, high_inclusive=False)
        check_range("mass_safety", self.mass_safety, 1.0, 100.0, low_inclusive=False, high_inclusive=True)
        check_range("relax_tol", self.relax_tol, 0.0, 1.0, low_inclusive=False, high_inclusive=True)
        check_range("max_relax_steps", self.max_relax_steps, 0, 10**8, high_inclusive=True)
        check_range("force_tol", self.force_tol, 0.0, 1.0, low_inclusive=False, high_inclusive=True)
        check_range("force_window", self.force_window, 1, 10**6, high_inclusive=True)


# ----------------------------------------------------------------------------------------------------------------
# compiled internal force (numba when installed; the NumPy path of ExplicitSolid.force otherwise)
# ----------------------------------------------------------------------------------------------------------------
@_jitable
def _plane_principal(trial):
    """Principal stresses of a plane-strain stress (σxz = σyz = 0) in closed form: ``(sig_tr, vecs, order)``,
    ``sig_tr`` descending, ``vecs`` the unsorted eigenvectors as columns and ``order`` the sorting indices."""
    sxx, syy, sxy, szz = trial[0, 0], trial[1, 1], 0.5 * (trial[0, 1] + trial[1, 0]), trial[2, 2]
    mean = 0.5 * (sxx + syy)
    rad = math.sqrt(0.25 * (sxx - syy) ** 2 + sxy * sxy)
    theta = 0.5 * math.atan2(2.0 * sxy, sxx - syy)
    cs, sn = math.cos(theta), math.sin(theta)
    vecs = np.zeros((3, 3))  # columns: eigenvectors of the values mean + rad, mean - rad, szz
    vecs[0, 0], vecs[1, 0] = cs, sn
    vecs[0, 1], vecs[1, 1] = -sn, cs
    vecs[2, 2] = 1.0
    sig, order = _descending(mean + rad, mean - rad, szz)
    return sig, vecs, order


@_jitable
def _descending(v0, v1, v2):
    """The three values in descending order and their indices ``(sorted, order)``: ``sorted[k] = v[order[k]]``
    (a sorting network; numba's argsort costs more than the rest of a point's principal stresses)."""
    i0, i1, i2 = 0, 1, 2
    if v1 > v0:
        v0, v1, i0, i1 = v1, v0, i1, i0
    if v2 > v1:
        v1, v2, i1, i2 = v2, v1, i2, i1
        if v1 > v0:
            v0, v1, i0, i1 = v1, v0, i1, i0
    return np.array([v0, v1, v2]), np.array([i0, i1, i2])


@_jitable
def _from_principal(sig, vecs, order):
    """The 3×3 stress Σ_k sig_k e_k⊗e_k of the sorted principal stresses ``sig`` (see :func:`_plane_principal`)."""
    stress = np.zeros((3, 3))
    for k in range(3):
        col = order[k]
        for i in range(3):
            for j in range(3):
                stress[i, j] += sig[k] * vecs[i, col] * vecs[j, col]
    return stress


@_jitable
def _principal_3d(trial):
    """Principal stresses of a 3×3 stress by the Jacobi solve :func:`_sym_eig3`, in the form of
    :func:`_plane_principal`: ``(sig_tr, vecs, order)``."""
    vals, vecs = _sym_eig3(trial)
    sig, order = _descending(vals[0], vals[1], vals[2])
    return sig, vecs, order


@_jitable
def _principal_of(dim, trial):
    """:func:`_plane_principal` for ``dim`` 2 (plane strain), :func:`_principal_3d` otherwise."""
    if dim == 2:
        return _plane_principal(trial)
    return _principal_3d(trial)


@_jitable
def _mc_return_fast(dim, trial, bulk, shear, sin_phi, cohesion, sin_psi):
    """Mohr-Coulomb return with the principal stresses of :func:`_principal_of` (closed form in plane strain,
    Jacobi in 3D) instead of LAPACK's 3×3 eigen solve, then the principal-space return of :mod:`.plasticity`.

    Returns ``(stress, dgamma)`` as :func:`.plasticity.mc_return`."""
    sig_tr, vecs, order = _principal_of(dim, trial)
    sig, dgamma, region, mmat = _mc_principal(sig_tr, bulk, shear, sin_phi, cohesion, sin_psi)
    if region == plasticity.REGION_ELASTIC:
        return trial.copy(), 0.0
    return _from_principal(sig, vecs, order), dgamma


@_jitable
def _rounded_return_fast(dim, trial, bulk, shear, sin_phi, cohesion, sin_psi, theta_t, apex):
    """Rounded Mohr-Coulomb return (:func:`.rounded.rounded_return`) with the principal stresses of
    :func:`_principal_of`.  Returns ``(stress, dlambda)``."""
    sig_tr, vecs, order = _principal_of(dim, trial)
    sig, dlam, it = rounded_return_principal(sig_tr, bulk, shear, sin_phi, cohesion, sin_psi, theta_t, apex)
    if dlam == 0.0:
        return trial.copy(), 0.0
    return _from_principal(sig, vecs, order), dlam


@_jitable
def _elastic(kind, dim, trial, a, b, c):
    """Whether the trial stress is inside the yield surface, with the tolerances of the return mappings
    (Drucker-Prager: a, b = tanβ, d; Mohr-Coulomb: a, b = sinφ, c).  Plane-strain Mohr-Coulomb uses the
    closed-form in-plane principal stresses.  3D Mohr-Coulomb uses the trigonometric eigenvalues of
    :func:`_extreme_principal_3d` with a margin of 10⁻⁶ of the stress scale for their round-off, so that a point
    it calls elastic is elastic for the return mapping too; the points within the margin are left to the return
    mapping (False), as is the rounded Mohr-Coulomb (kind 2)."""
    if kind == 0:
        p = (trial[0, 0] + trial[1, 1] + trial[2, 2]) / 3.0
        ss = 0.0
        for i in range(3):
            for j in range(3):
                sij = trial[i, j] - (p if i == j else 0.0)
                ss += sij * sij
        q = math.sqrt(1.5 * ss)
        return q + a * p - b <= 1e-12 * (abs(b) + q + abs(p) + 1.0)
    if kind == 2:
        return False
    cos_phi = math.sqrt(max(1.0 - a * a, 0.0))
    if dim != 2:
        s1, s3, scale = _extreme_principal_3d(trial)
        return s1 - s3 + (s1 + s3) * a - 2.0 * b * cos_phi <= -1e-6 * (scale + abs(b))
    sxx, syy, sxy, szz = trial[0, 0], trial[1, 1], 0.5 * (trial[0, 1] + trial[1, 0]), trial[2, 2]
    mean = 0.5 * (sxx + syy)
    rad = math.sqrt(0.25 * (sxx - syy) ** 2 + sxy * sxy)
    s1 = max(mean + rad, szz)
    s3 = min(mean - rad, szz)
    f = s1 - s3 + (s1 + s3) * a - 2.0 * b * cos_phi
    return f <= 1e-12 * (abs(b) + abs(s1) + abs(s3) + 1.0)


@_jitable
def _extreme_principal_3d(m):
    """Largest and smallest principal stress of a 3×3 stress (symmetric part), allocation-free by the
    trigonometric solution of the characteristic cubic (eigenvalues q + 2p·cos(α + 2πk/3), q the mean, p the
    deviatoric size, cos 3α = det((S - qI)/p)/2), and the scale |q| + p of their round-off: about 10⁻⁸ of it
    where two eigenvalues meet (acos near ±1).  Returns ``(σ1, σ3, scale)``."""
    a01, a02, a12 = 0.5 * (m[0, 1] + m[1, 0]), 0.5 * (m[0, 2] + m[2, 0]), 0.5 * (m[1, 2] + m[2, 1])
    q = (m[0, 0] + m[1, 1] + m[2, 2]) / 3.0
    b00, b11, b22 = m[0, 0] - q, m[1, 1] - q, m[2, 2] - q
    p = math.sqrt((b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * (a01 * a01 + a02 * a02 + a12 * a12)) / 6.0)
    if p <= 1e-300:
        return q, q, abs(q)
    det = (b00 * (b11 * b22 - a12 * a12) - a01 * (a01 * b22 - a12 * a02) + a02 * (a01 * a12 - b11 * a02))
    r = min(max(0.5 * det / p**3, -1.0), 1.0)
    phi = math.acos(r) / 3.0
    return q + 2.0 * p * math.cos(phi), q + 2.0 * p * math.cos(phi + 2.0 * math.pi / 3.0), abs(q) + p


@_jitable
def _plane_stretch(defgrad):
    """Inverse right stretch U⁻¹ and Hencky strain h = ln U (3×3) of a plane-strain deformation gradient
    (F_zz = 1, no out-of-plane shear), from the closed-form eigen decomposition of C = FᵀF."""
    cmat = defgrad.T @ defgrad
    vals, vecs, order = _plane_principal(cmat)
    return _from_principal(vals**-0.5, vecs, order), _from_principal(0.5 * np.log(vals), vecs, order)


@_jitable
def _sym_eig3(a):
    """Eigenvalues and eigenvectors (the columns of the second result) of the symmetric part of a 3×3 matrix by
    cyclic Jacobi rotations, to round-off; allocation-light, for the per-point use in the compiled kernel
    (LAPACK's ``eigh`` from numba costs several µs a call, most of it overhead)."""
    m = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            m[i, j] = 0.5 * (a[i, j] + a[j, i])
    v = np.eye(3)
    for _ in range(32):
        off = m[0, 1] * m[0, 1] + m[0, 2] * m[0, 2] + m[1, 2] * m[1, 2]
        if off <= 1e-32 * (m[0, 0] * m[0, 0] + m[1, 1] * m[1, 1] + m[2, 2] * m[2, 2]):
            break
        for p in range(2):
            for q in range(p + 1, 3):
                apq = m[p, q]
                if abs(apq) < 1e-300:
                    continue
                theta = (m[q, q] - m[p, p]) / (2.0 * apq)
                t = 1.0 / (abs(theta) + math.sqrt(theta * theta + 1.0))
                if theta < 0.0:
                    t = -t
                c = 1.0 / math.sqrt(t * t + 1.0)
                sn = t * c
                for k in range(3):  # columns p, q of m J
                    mkp, mkq = m[k, p], m[k, q]
                    m[k, p] = c * mkp - sn * mkq
                    m[k, q] = sn * mkp + c * mkq
                for k in range(3):  # rows p, q of Jᵀ (m J)
                    mpk, mqk = m[p, k], m[q, k]
                    m[p, k] = c * mpk - sn * mqk
                    m[q, k] = sn * mpk + c * mqk
                for k in range(3):  # V J
                    vkp, vkq = v[k, p], v[k, q]
                    v[k, p] = c * vkp - sn * vkq
                    v[k, q] = sn * vkp + c * vkq
    return np.array([m[0, 0], m[1, 1], m[2, 2]]), v


@_jitable
def _stretch_3d(defgrad):
    """Inverse right stretch U⁻¹ and Hencky strain h = ln U (3×3) of a 3D deformation gradient, from the
    symmetric eigen decomposition of C = FᵀF (:func:`_sym_eig3`)."""
    vals, vecs = _sym_eig3(defgrad.T @ defgrad)
    u_inv = np.zeros((3, 3))
    hencky = np.zeros((3, 3))
    for k in range(3):
        f_inv, f_log = vals[k] ** -0.5, 0.5 * math.log(vals[k])
        for i in range(3):
            for j in range(3):
                w = vecs[i, k] * vecs[j, k]
                u_inv[i, j] += f_inv * w
                hencky[i, j] += f_log * w
    return u_inv, hencky


@_jitable
def _det3(m):
    """Determinant of a 3×3 matrix."""
    return (m[0, 0] * (m[1, 1] * m[2, 2] - m[1, 2] * m[2, 1]) - m[0, 1] * (m[1, 0] * m[2, 2] - m[1, 2] * m[2, 0])
            + m[0, 2] * (m[1, 0] * m[2, 1] - m[1, 1] * m[2, 0]))


@_jitable
def _internal_force(kind, u, u_acc, cells, dhdX, dV, stress_acc, bulk, shear, a, b, c, theta_t, apex, stress_out,
                    force, h_acc, h_out):
    """Trial stress (into ``stress_out``) and internal nodal force (into ``force``, flat) of the displacement
    ``u`` from the accepted state (``u_acc``, ``stress_acc``); returns the number of plastic points.

    ``kind`` 0: Drucker-Prager (a, b, c = tanβ, d, tanψ); 1: Mohr-Coulomb (sinφ, c, sinψ), with the principal
    stresses in closed form in plane strain and by the Jacobi solve in 3D (session 10); 2: rounded Mohr-Coulomb
    (:mod:`.rounded`; sinφ, c, sinψ and the Lode transition angle ``theta_t`` [rad] and apex rounding ``apex``
    [Pa], unused by kinds 0 and 1).

    ``h_acc`` / ``h_out`` None: small strain.  Arrays: finite strain (plane strain: closed-form stretch; 3D:
    Jacobi eigen solve of C, session 9); the stresses are the
    rotated Kirchhoff stress τ̄ = U S U and the strain increment is the Hencky one, h(u) - ``h_acc`` (h into
    ``h_out``), as :func:`.material._soil_function_finite`;
    the nodal force is ∫ F U⁻¹ τ̄ U⁻¹ : ∇N dV₀ (first Piola-Kirchhoff stress on the reference geometry).  An
    element with det F <= 0 at a quadrature point (inverted) stops the evaluation: returns -1 - its index."""
    nc, nb = cells.shape
    dim = dhdX.shape[1]
    nq = dhdX.shape[2]
    lam = bulk - 2.0 * shear / 3.0
    force[:] = 0.0
    plastic = 0
    grad = np.zeros((3, 3))
    trial = np.zeros((3, 3))
    defgrad = np.eye(3)
    u_inv = np.eye(3)
    for e in range(nc):
        for q in range(nq):
            grad[:, :] = 0.0
            if h_acc is not None:  # an `is None` test on an argument: numba compiles the small-strain case
                for n in range(nb):  # without this branch (dead-branch pruning), so it runs at its old speed
                    node = cells[e, n]
                    for i in range(dim):
                        for j in range(dim):
                            grad[i, j] += u[node, i] * dhdX[n, j, q, e]
                defgrad = np.eye(3) + grad
                if dim == 2:
                    if defgrad[0, 0] * defgrad[1, 1] - defgrad[0, 1] * defgrad[1, 0] <= 0.0:
                        return -1 - e  # an inverted element: no stretch, no stress
                    u_inv, hencky = _plane_stretch(defgrad)
                else:
                    if _det3(defgrad) <= 0.0:
                        return -1 - e
                    u_inv, hencky = _stretch_3d(defgrad)
                for i in range(3):
                    for j in range(3):
                        h_out[i, j, q, e] = hencky[i, j]
                        grad[i, j] = hencky[i, j] - h_acc[i, j, q, e]
            else:
                for n in range(nb):
                    node = cells[e, n]
                    for i in range(dim):
                        du = u[node, i] - u_acc[node, i]
                        for j in range(dim):
                            grad[i, j] += du * dhdX[n, j, q, e]
            tr = grad[0, 0] + grad[1, 1] + grad[2, 2]
            for i in range(3):
                for j in range(3):
                    trial[i, j] = stress_acc[i, j, q, e] + shear * (grad[i, j] + grad[j, i])
                trial[i, i] += lam * tr
            # allocation-free elastic check first (most points), the return mappings only for the others
            if _elastic(kind, dim, trial, a, b, c):
                stress = trial
            else:
                if kind == 0:
                    stress, dgamma, region, tangent = _dp_core(trial, bulk, shear, a, b, c, False)
                elif kind == 2:
                    stress, dgamma = _rounded_return_fast(dim, trial, bulk, shear, a, b, c, theta_t, apex)
                else:
                    stress, dgamma = _mc_return_fast(dim, trial, bulk, shear, a, b, c)
                if dgamma != 0.0:
                    plastic += 1
            for i in range(3):
                for j in range(3):
                    stress_out[i, j, q, e] = stress[i, j]
            if h_acc is not None:
                stress = defgrad @ u_inv @ stress @ u_inv  # first Piola-Kirchhoff P = F S, S = U⁻¹ τ̄ U⁻¹
            w = dV[q, e]
            for n in range(nb):
                node = cells[e, n]
                for i in range(dim):
                    acc = 0.0
                    for j in range(dim):
                        acc += stress[i, j] * dhdX[n, j, q, e]
                    force[node * dim + i] += acc * w
    return plastic


_compiled_force: list = []


def _force_kernel():
    """:func:`_internal_force` compiled with numba (cached on disk), or None without numba."""
    if not _compiled_force:
        numba = plasticity._numba
        _compiled_force.append(numba.njit(cache=True)(_internal_force) if numba is not None else None)
    return _compiled_force[0]


class ExplicitSolid:
    """Internal force of an elastic–perfectly-plastic soil body on a felupe region, for explicit stepping.

    Holds the accepted displacement and stress at the quadrature points; :meth:`force` evaluates the trial state
    of a displacement (strain increment from the accepted one, return mapping), :meth:`accept` makes it the
    accepted state.  Small strain, as ``felupe.MaterialStrain`` in the implicit model, or (``strain="finite"``,
    plane strain and 3D) the finite-strain law of :func:`.material._soil_function_finite`.

    Parameters
    ----------
    region : felupe region
        ``dhdX`` (shape-function gradients, (nbasis, dim, nq, ncells)), ``dV`` (integration weights [m²] per
        unit thickness in plane strain, or [m³]) and the mesh cells are used.
    soil : SoilModel
        Elastic constants and strength (:meth:`SoilModel.strength`).
    stress : ndarray, shape (3, 3, nq, ncells)
        Initial stress [Pa] (e.g. :func:`.material.geostatic_stress` at the quadrature points), tension positive.
    strain : str
        ``"small"`` (default) or ``"finite"`` (plane strain or 3D): the law of
        :func:`.material._soil_function_finite` (rotated Kirchhoff stress, Hencky strain increments, forces from
        the first Piola-Kirchhoff stress); :attr:`stress` then holds the rotated Kirchhoff stress τ̄ = Rᵀ J σ R
        (the Cauchy stress at F = 1, so the initial stress is the same).
    """

    def __init__(self, region, soil, stress: np.ndarray, strain: str = "small") -> None:
        from .material import check_strain

        self.finite = check_strain(strain, "ExplicitSolid") == "finite"
        self.dhdX = np.ascontiguousarray(region.dhdX)
        self.dV = np.ascontiguousarray(region.dV)
        self.cells = np.asarray(region.mesh.cells)
        self.dim = self.dhdX.shape[1]
        self.npoints = region.mesh.npoints
        self.bulk, self.shear = soil.bulk_modulus, soil.shear_modulus
        self.strength = soil.strength()
        #: (kind, a, b, c, θT [rad], a_apex [Pa]) of :func:`_internal_force`: kind 2 for the rounded Mohr-Coulomb
        self.kernel_strength = soil.explicit_strength()
        self.stress = np.array(stress, dtype=float)
        self.trial_stress = self.stress.copy()
        self.u = np.zeros((self.npoints, self.dim))
        self.u_trial = self.u.copy()
        #: Hencky strain ln U of the accepted and the trial state (finite strain; zeros otherwise)
        self.hencky = np.zeros_like(self.stress)
        self.hencky_trial = self.hencky.copy()
        self.plastic_points = 0
        self.cells = np.ascontiguousarray(self.cells, dtype=np.int64)
        self._force = np.zeros(self.npoints * self.dim)
        # scatter indices of the element force components into the global vector
        self._index = (self.cells[:, :, None] * self.dim + np.arange(self.dim)).ravel()

    def strain_increment(self, du: np.ndarray) -> np.ndarray:
        """Small-strain increment (3, 3, nq, ncells) of the displacement increment ``du`` (npoints, dim) [m]."""
        grad = np.einsum("cai,ajqc->ijqc", du[self.cells], self.dhdX)
        eps = np.zeros((3, 3) + grad.shape[2:])
        eps[: self.dim, : self.dim] = 0.5 * (grad + grad.transpose(1, 0, 2, 3))
        return eps

    def force(self, u: np.ndarray, compiled: bool = True) -> np.ndarray:
        """Internal nodal force ∫ σ : ∇N dV [N] (flat, npoints·dim) of the trial displacement ``u`` [m].

        ``compiled``: the numba kernel :func:`_internal_force` when numba is installed (about 20× the NumPy
        path, which is used otherwise; both give the same force, checked by a test)."""
        self.u_trial = u
        kernel = _force_kernel() if compiled else None
        if kernel is not None:
            kind, a, b, c, theta_t, apex = self.kernel_strength
            self.trial_stress = np.empty_like(self.stress)
            self.hencky_trial = np.empty_like(self.hencky) if self.finite else self.hencky
            self.plastic_points = kernel(kind, u, self.u, self.cells, self.dhdX, self.dV, self.stress, self.bulk,
                                         self.shear, float(a), float(b), float(c), float(theta_t), float(apex),
                                         self.trial_stress, self._force,
                                         self.hencky if self.finite else None,
                                         self.hencky_trial if self.finite else None)
            if self.plastic_points < 0:
                self._inverted(-1 - self.plastic_points)
            return self._force.copy()
        if self.finite:
            defgrad, u_inv, self.hencky_trial = self._finite_kinematics(u)
            de = self.hencky_trial - self.hencky
        else:
            de = self.strain_increment(u - self.u)
        tr = de[0, 0] + de[1, 1] + de[2, 2]
        trial = self.stress + 2.0 * self.shear * de
        for i in range(3):
            trial[i, i] += (self.bulk - 2.0 * self.shear / 3.0) * tr
        kind, a, b, c, theta_t, apex = self.kernel_strength
        pts = np.moveaxis(trial, (0, 1), (-2, -1))
        if kind == 2:
            stress, dgamma = rounded_return_many(pts, self.bulk, self.shear, a, b, c, theta_t, apex)
        else:
            stress, dgamma, _ = plasticity._many(kind, pts, self.bulk, self.shear, a, b, c, False)
        self.plastic_points = int(np.count_nonzero(dgamma))
        self.trial_stress = np.moveaxis(stress, (-2, -1), (0, 1))
        d = self.dim
        first = self.trial_stress
        if self.finite:  # P = F U⁻¹ τ̄ U⁻¹
            pk1 = defgrad @ u_inv @ stress @ u_inv
            first = np.moveaxis(pk1, (-2, -1), (0, 1))
        fe = np.einsum("ijqc,ajqc,qc->cai", first[:d, :d], self.dhdX, self.dV)
        return np.bincount(self._index, weights=fe.ravel(), minlength=self.npoints * d)

    def _finite_kinematics(self, u: np.ndarray):
        """Deformation gradient F, inverse right stretch U⁻¹ (both (nq, ncells, 3, 3)) and Hencky strain ln U
        (3, 3, nq, ncells) of the displacement ``u`` (NumPy path of the finite-strain kernel)."""
        from .material import _half_log, _inv_sqrt, _isotropic, _spectral

        grad = np.einsum("cai,ajqc->qcij", u[self.cells], self.dhdX)
        defgrad = np.broadcast_to(np.eye(3), grad.shape[:2] + (3, 3)).copy()
        defgrad[..., : self.dim, : self.dim] += grad
        inverted = np.flatnonzero((np.linalg.det(defgrad) <= 0.0).any(axis=0))
        if inverted.size:
            self._inverted(int(inverted[0]))
        vals, vecs = _spectral(np.swapaxes(defgrad, -1, -2) @ defgrad)
        hencky = np.moveaxis(_isotropic(vecs, vals, _half_log), (-2, -1), (0, 1))
        return defgrad, _isotropic(vecs, vals, _inv_sqrt), hencky

    @staticmethod
    def _inverted(cell: int) -> None:
        raise ConvergenceError(f"finite strain: element {cell} inverted (det F <= 0 at a quadrature point): the "
                               "mesh cannot follow the deformation; stop at a smaller sinkage, refine the mesh, or "
                               "use the material point method (terramech fe roll)")

    def accept(self) -> None:
        """Make the last trial state the accepted one."""
        self.u = self.u_trial.copy()
        self.stress = self.trial_stress
        self.hencky = self.hencky_trial

    def gershgorin_mass(self) -> np.ndarray:
        """Row sums Σ_j |K_ij| [N/m] (flat) of the assembled elastic stiffness, an upper bound of its spectrum."""
        from scipy.sparse import coo_matrix

        d = self.dim
        lam, mu = self.bulk - 2.0 * self.shear / 3.0, self.shear
        # element stiffness K_aibj = ∫ (λ ∂a_i ∂b_j + μ ∂a_j ∂b_i + μ δij ∂a·∂b) dV
        g = self.dhdX
        ke = (lam * np.einsum("aiqc,bjqc,qc->caibj", g, g, self.dV)
              + mu * np.einsum("ajqc,biqc,qc->caibj", g, g, self.dV)
              + mu * np.einsum("akqc,bkqc,qc->cab", g, g, self.dV)[:, :, None, :, None] * np.eye(d)[None, None, :,
                                                                                                    None, :])
        nc, nb = self.cells.shape
        idx = (self.cells[:, :, None] * d + np.arange(d)).reshape(nc, nb * d)
        rows = np.broadcast_to(idx[:, :, None], (nc, nb * d, nb * d)).ravel()
        cols = np.broadcast_to(idx[:, None, :], (nc, nb * d, nb * d)).ravel()
        size = self.npoints * d
        k = coo_matrix((ke.reshape(nc, nb * d, nb * d).ravel(), (rows, cols)), shape=(size, size)).tocsr()
        return np.asarray(abs(k).sum(axis=1)).ravel()


class CylinderContactForce:
    """Contact force of a ``felupe.ContactRigidCylinder`` without its stiffness, for explicit stepping.

    The same penalty normal force λn·g·n and Coulomb friction (tangential penalty λt on the elastic slip from
    the accepted stick reference, returned to μ·|fn| when sliding; a point that comes into contact within a
    step starts from its interpolated point of first contact) as felupe's ``ContactRigidBase`` (felupe 11.3),
    whose multipliers and initial state it takes over; felupe's evaluation assembles a stiffness and sparse
    vectors, about half of the time of an explicit step, which this one skips.  Equal to felupe's force
    vector over a sequence of accepted states (test).

    Parameters
    ----------
    contact : felupe.ContactRigidCylinder
        The contact item of the model (its multipliers are evaluated here if they are not yet).
    """

    def __init__(self, contact) -> None:
        if contact.multipliers is None:
            _ = contact.assemble.vector()
        self.points = np.asarray(contact.points)
        self.centre = int(contact.centerpoint)
        self.dX = np.asarray(contact.dX, dtype=float)
        self.radius, self.sign, self.friction = contact.radius, contact.sign, contact.friction
        self.projection = np.asarray(contact.projection_axial)
        self.normal_multiplier = float(contact.multipliers.normal)
        self.tangential_multiplier = float(contact.multipliers.tangential)
        sv = contact.results.statevars
        self.dx, self.dx_ref, self.active = sv["dx"].copy(), sv["dx_ref"].copy(), sv["active"].copy()
        self._trial = (self.dx, self.dx_ref, self.active)

    def _gap(self, dx):
        r = dx @ self.projection
        d = np.maximum(np.linalg.norm(r, axis=1), np.sqrt(np.finfo(float).eps) * self.radius)
        return self.sign * (d - self.radius), self.sign * r / d[:, None]

    def force(self, u: np.ndarray) -> np.ndarray:
        """Residual contribution [N] (flat, as felupe's ``assemble.vector()``) of the displacement ``u`` (npoints,
        dim) [m]: the forces on the contact points and their negative sum on the centre point."""
        dim = u.shape[1]
        dx = self.dX + (u[self.points] - u[self.centre])
        gap, normal = self._gap(dx)
        active = gap < 0.0
        c = np.flatnonzero(active)
        dx_ref = dx.copy()
        f = np.zeros_like(dx)
        if c.size:
            g, n = gap[c], normal[c]
            ln = self.normal_multiplier
            fc = ln * g[:, None] * n
            if self.friction > 0.0:
                pt = np.eye(dim) - n[:, :, None] * n[:, None, :]
                e = np.einsum("aij,aj->ai", pt, dx[c] - self.dx_ref[c])
                new = ~self.active[c]
                if np.any(new):
                    dx_n = self.dx[c][new]
                    g_n = self._gap(dx_n)[0]
                    delta = np.einsum("aij,aj->ai", pt[new], dx[c][new] - dx_n)
                    share = np.ones_like(g_n)
                    first = g_n > 0.0
                    share[first] = -g[new][first] / (g_n[first] - g[new][first])
                    e[new] = share[:, None] * delta
                limit = self.friction * (-ln * g)
                ft = self.tangential_multiplier * e
                norm = np.linalg.norm(ft, axis=1)
                tol = np.sqrt(np.finfo(float).eps) * np.maximum(limit, 1.0)
                slide = (norm > limit + tol) & (norm > 0.0)
                if np.any(slide):
                    scale = limit[slide] / norm[slide]
                    ft[slide] *= scale[:, None]
                    e[slide] *= scale[:, None]
                fc += ft
                dx_ref[c] = dx[c] - e
            f[c] = fc
        self._trial = (dx, dx_ref, active)
        out = np.zeros(u.size)
        idx = (self.points[:, None] * dim + np.arange(dim)).ravel()
        np.add.at(out, idx, f.ravel())
        out[self.centre * dim: self.centre * dim + dim] -= f.sum(axis=0)
        return out

    def accept(self) -> None:
        """Make the last evaluated state the accepted one (felupe's ``update_statevars``)."""
        self.dx, self.dx_ref, self.active = self._trial


@dataclass
class ExplicitHistory:
    """What :func:`explicit_push` saw at each target: load parameter, recorded force, equilibrium measures.

    Attributes
    ----------
    values : list of float
        Load parameter (e.g. sinkage [m]) at each target.
    forces : list of float
        Recorded force [N] at each target (after the hold).
    ratios : list of float
        Out-of-balance ratio ‖F_free‖ / ‖R_prescribed‖ reached at each target.
    kinetic_ratios : list of float
        Kinetic energy ½ Σ m v² (fictitious masses, Δt = 1) as a fraction of the external work done so far, at
        the end of the ramp of each increment (the quasi-static check: small means inertia played no part).
    relax_steps : list of int
        Held steps used per increment.
    steps : int
        All pseudo-time steps.
    plastic_points : int
        Quadrature points on the yield surface in the last step.
    trace : list of tuple
        ``(step, load parameter, force [N], out-of-balance ratio, kinetic energy [J])`` every
        ``ExplicitSettings.trace_every`` steps.
    """

    values: list = field(default_factory=list)
    forces: list = field(default_factory=list)
    ratios: list = field(default_factory=list)
    kinetic_ratios: list = field(default_factory=list)
    relax_steps: list = field(default_factory=list)
    steps: int = 0
    plastic_points: int = 0
    trace: list = field(default_factory=list)


def explicit_push(solid: ExplicitSolid, u: np.ndarray, external: np.ndarray, contact, prescribed: np.ndarray,
                  driven: int, targets, settings: ExplicitSettings, *, label: str, what_to_try: str,
                  progress=None, sign: float = -1.0) -> ExplicitHistory:
    """Drive the degree of freedom ``driven`` to ``sign`` × each target by dynamic relaxation; record its force.

    Parameters
    ----------
    solid : ExplicitSolid
        The soil body.
    u : ndarray, shape (npoints, dim)
        The displacement array [m] the contact item reads (a felupe field's ``values``), updated in place.
    external : ndarray
        Flat external nodal force [N] (body force), constant.
    contact : felupe ContactRigidCylinder or None
        Penalty contact between the soil nodes and the rigid body whose reference point carries ``driven``;
        evaluated by :class:`CylinderContactForce` (the same force, its state accepted after each step).
    prescribed : ndarray of bool
        Flat mask of the prescribed degrees of freedom (supports and ``driven``); those other than ``driven``
        stay 0.
    driven : int
        Flat index of the driven degree of freedom.
    targets : sequence of float
        Increasing load parameter values [m] at which the force is recorded.
    settings : ExplicitSettings
    label, what_to_try : str
        For the :class:`ConvergenceError` when an increment does not reach ``relax_tol`` (``strict``).
    progress : callable, optional
        ``progress(k)`` after each target k = 1 … len(targets).
    sign : float
        Direction of the driven displacement (-1: downwards).

    Returns
    -------
    ExplicitHistory
        The recorded force is ``-R`` at ``driven`` (the force the soil applies to the driven body, positive for a
        body pushed down with ``sign = -1``), as :func:`._model.reaction`.
    """
    flat = u.reshape(-1)
    free = ~prescribed
    fast = CylinderContactForce(contact) if contact is not None else None
    mass = solid.gershgorin_mass()
    if fast is not None:  # the contact penalty adds at most λn + λt to the row sums of its points
        dof = (fast.points[:, None] * solid.dim + np.arange(solid.dim)).ravel()
        mass[dof] += fast.normal_multiplier + fast.tangential_multiplier
    # local damping scales the force by up to (1 + α) where it opposes the velocity: stable for Δt = 1 when
    # m_i >= (1 + α)/4 Σ_j |K_ij|
    mass = settings.mass_safety * 0.25 * (1.0 + settings.damping) * mass
    mass = np.where(mass > 0, mass, 1.0)[free]
    alpha = settings.damping
    v = np.zeros(int(free.sum()))
    hist = ExplicitHistory()
    work = 0.0
    current = 0.0

    def residual() -> np.ndarray:
        r = solid.force(u) - external
        if fast is not None:
            r += fast.force(u)
        return r

    def accept() -> None:
        solid.accept()
        if fast is not None:
            fast.accept()

    r = residual()
    accept()
    for k, target in enumerate(targets):
        n = settings.steps_per_increment
        ke_end = 0.0
        window: list = []  # driven force every force_window held steps
        start = current
        for step in range(1, n + 2 + settings.max_relax_steps):
            ramp = step <= n
            if ramp:
                current = start + (target - start) * step / n
            previous = flat[driven]
            force_f = -r[free]
            v += (force_f - alpha * np.abs(force_f) * np.sign(v)) / mass
            flat[free] += v
            flat[driven] = sign * current
            reaction_before = r[driven]
            r = residual()
            accept()
            hist.steps += 1
            work += 0.5 * (reaction_before + r[driven]) * (flat[driven] - previous)
            if settings.trace_every and hist.steps % settings.trace_every == 0:
                hist.trace.append((hist.steps, current, float(-r[driven]),
                                   float(np.linalg.norm(r[free]) / (np.linalg.norm(r[prescribed]) + 1e-30)),
                                   0.5 * float(np.dot(mass * v, v))))
            if ramp:
                if step == n and work > 0:  # kinetic energy / external work at the end of the ramp
                    ke_end = 0.5 * float(np.dot(mass * v, v)) / work
                continue
            ratio = float(np.linalg.norm(r[free]) / (np.linalg.norm(r[prescribed]) + 1e-30))
            held = step - n
            if held % settings.force_window == 0:
                window.append(-r[driven])
            # in equilibrium: small out-of-balance force, and the driven force steady over the last window
            # (a mechanism that keeps flowing at a fixed load parameter can have a small out-of-balance force)
            if (ratio < settings.relax_tol and len(window) >= 2
                    and abs(window[-1] - window[-2]) <= settings.force_tol * abs(window[-1])):
                break
        steady = len(window) >= 2 and abs(window[-1] - window[-2]) <= settings.force_tol * abs(window[-1])
        hist.relax_steps.append(max(step - n, 0))
        if (ratio >= settings.relax_tol or not steady) and settings.strict:
            drift = abs(window[-1] - window[-2]) / max(abs(window[-1]), 1e-30) if len(window) >= 2 else np.nan
            raise ConvergenceError(
                f"{label}: the explicit solution did not reach equilibrium at target {k + 1} of {len(targets)} "
                f"(load parameter {current:.6g}) in {settings.max_relax_steps} held steps: out-of-balance ratio "
                f"{ratio:.3g} (relax_tol {settings.relax_tol:g}), force change {drift:.3g} over the last "
                f"{settings.force_window} steps (force_tol {settings.force_tol:g}). Try: {what_to_try}")
        hist.values.append(current)
        hist.forces.append(float(-r[driven]))
        hist.ratios.append(ratio)
        hist.kinetic_ratios.append(ke_end)
        hist.plastic_points = solid.plastic_points
        if progress is not None:
            progress(k + 1)
    return hist
