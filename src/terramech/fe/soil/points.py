"""Constitutive point checks (design note "Soil cases" 1): a single material point driven along mixed paths.

The point's principal axes stay fixed (x, y, z).  Each axis is either strain-controlled (prescribed strain
increments) or stress-controlled (its stress held at the initial value); the unknown strains of the
stress-controlled axes are found by Newton's method with the consistent tangent, so that the residual sequence
shows whether the tangent is consistent (quadratic convergence).  Tension positive, as
:mod:`terramech.fe.soil.plasticity`.

Closed forms for the failure stresses live here too, so that the tests and the documentation share them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...errors import ConvergenceError, ParameterError
from . import plasticity

LAWS = ("mohr-coulomb", "drucker-prager")


@dataclass(frozen=True)
class PointLaw:
    """Elastic–perfectly-plastic law of one point.

    Parameters
    ----------
    law : str
        ``"mohr-coulomb"`` (a, b, c = sin φ, c [Pa], sin ψ) or ``"drucker-prager"`` (tan β, d [Pa], tan ψ).
    bulk_modulus, shear_modulus : float
        K, G [Pa].
    a, b, c : float
        The three strength parameters in the order of :func:`plasticity.mc_return` / :func:`plasticity.dp_return`.
    """

    law: str
    bulk_modulus: float
    shear_modulus: float
    a: float
    b: float
    c: float

    def __post_init__(self) -> None:
        if self.law not in LAWS:
            raise ParameterError("law", self.law, " or ".join(repr(x) for x in LAWS))

    def return_tangent(self, stress_trial: np.ndarray):
        """``(stress, dgamma, region, tangent)`` of the return mapping for a 3×3 trial stress."""
        fn = plasticity.mc_return_tangent if self.law == "mohr-coulomb" else plasticity.dp_return_tangent
        return fn(stress_trial, self.bulk_modulus, self.shear_modulus, self.a, self.b, self.c)


@dataclass
class PointHistory:
    """Result of :func:`drive`: diagonal stresses [Pa] and strains [-] after each step, Newton residuals [Pa]."""

    stress: np.ndarray
    strain: np.ndarray
    dgamma: np.ndarray
    region: np.ndarray
    residuals: list = field(default_factory=list)


def drive(law: PointLaw, stress0, strain_controlled, strain_increments, *, tol: float = 1e-10,
          max_iter: int = 25) -> PointHistory:
    """Drive one point from the diagonal stress ``stress0`` [Pa] along a mixed strain/stress path.

    Parameters
    ----------
    law : PointLaw
    stress0 : array_like, shape (3,)
        Initial principal (diagonal) stresses [Pa], inside the yield surface.
    strain_controlled : array_like of bool, shape (3,)
        Which axes have prescribed strain; the others keep their initial stress.
    strain_increments : array_like, shape (n, 3)
        Strain increments of the strain-controlled axes per step (other columns ignored).
    tol : float
        Newton tolerance on the stress residual, relative to ``max|stress0|``.

    Returns
    -------
    PointHistory
    """
    stress0 = np.asarray(stress0, dtype=float)
    ctrl = np.asarray(strain_controlled, dtype=bool)
    free = np.flatnonzero(~ctrl)
    incs = np.atleast_2d(np.asarray(strain_increments, dtype=float))
    cel = plasticity.elastic_tangent(law.bulk_modulus, law.shear_modulus)
    sigma_n = np.diag(stress0)
    strain = np.zeros(3)
    scale = max(np.abs(stress0).max(), 1.0)
    out_s, out_e, out_g, out_r, residuals = [], [], [], [], []
    for step, inc in enumerate(incs):
        de = np.where(ctrl, inc, 0.0)
        res_seq = []
        for _ in range(max_iter):
            trial = sigma_n + np.einsum("ijkl,kl->ij", cel, np.diag(de))
            sigma, dgamma, region, tangent = law.return_tangent(trial)
            r = np.diag(sigma)[free] - stress0[free]
            res_seq.append(float(np.abs(r).max()) if free.size else 0.0)
            if res_seq[-1] <= tol * scale:
                break
            jac = np.array([[tangent[i, i, j, j] for j in free] for i in free])
            de[free] -= np.linalg.lstsq(jac, r, rcond=1e-12)[0]  # least squares: singular on MC edges
        else:
            raise ConvergenceError(
                f"point check: Newton did not converge in step {step + 1} (residuals {res_seq[-3:]} Pa); "
                "use smaller strain increments")
        residuals.append(res_seq)
        sigma_n = sigma
        strain = strain + de
        out_s.append(np.diag(sigma).copy())
        out_e.append(strain.copy())
        out_g.append(dgamma)
        out_r.append(region)
    return PointHistory(np.array(out_s), np.array(out_e), np.array(out_g), np.array(out_r), residuals)


# ----------------------------------------------------------------------------------------------------------------
# closed forms (tension positive; confining stress -p0)
# ----------------------------------------------------------------------------------------------------------------
def mc_triaxial_compression_axial(p0: float, cohesion: float, phi: float) -> float:
    """Axial stress [Pa] at Mohr-Coulomb failure in triaxial compression, lateral stress ``-p0``.

    ``σ_a = -(p0·Nφ + 2c·√Nφ)``, ``Nφ = (1 + sin φ)/(1 - sin φ)``; it also holds in plane strain when the
    out-of-plane stress stays intermediate.
    """
    n_phi = (1 + math.sin(phi)) / (1 - math.sin(phi))
    return -(p0 * n_phi + 2 * cohesion * math.sqrt(n_phi))


def mc_triaxial_extension_axial(p0: float, cohesion: float, phi: float) -> float:
    """Axial stress [Pa] at Mohr-Coulomb failure in triaxial extension (axial unloading), lateral ``-p0``.

    ``σ_a = -p0/Nφ + 2c/√Nφ``.
    """
    n_phi = (1 + math.sin(phi)) / (1 - math.sin(phi))
    return -p0 / n_phi + 2 * cohesion / math.sqrt(n_phi)


def dp_triaxial_axial(p0: float, tan_beta: float, d: float, *, compression: bool = True) -> float:
    """Axial stress [Pa] at Drucker-Prager failure, triaxial compression or extension, lateral ``-p0``.

    From ``q + tanβ·p = d`` with ``q = |σ_a + p0|`` and ``p = (σ_a - 2 p0)/3``.
    """
    if compression:
        return -p0 - (d + tan_beta * p0) / (1 - tan_beta / 3)
    return -p0 + (d + tan_beta * p0) / (1 + tan_beta / 3)


def dp_plane_strain_axial(p0: float, tan_beta: float, d: float, tan_psi: float) -> float:
    """Axial stress [Pa] at Drucker-Prager failure in plane strain (axial compression, in-plane lateral ``-p0``).

    At the limit the elastic strain rates vanish, so the out-of-plane plastic strain rate must: with flow
    potential ``q + tanψ·p`` this gives ``s_out = -2 q tanψ / 9``; together with ``F = 0`` this fixes
    ``σ_a`` and ``σ_out`` (two equations solved here in closed form for ``q``).
    """
    # σ_r = -p0 (in-plane lateral), σ_a = -p0 - t (axial), σ_o out of plane; s_o = σ_o - p = -2 q tanψ / 9
    # gives σ_o for each t (inner root), F(t) = 0 the axial stress (outer root).
    from scipy.optimize import brentq

    def f(t: float) -> float:
        sr, sa = -p0, -p0 - t
        def g(so: float) -> float:
            pm = (sr + sa + so) / 3
            q = math.sqrt(0.5 * ((sr - sa) ** 2 + (sa - so) ** 2 + (so - sr) ** 2))
            return (so - pm) + 2 * q * tan_psi / 9
        so = brentq(g, sa - 1e3 * (abs(p0) + abs(d) + t), sr + 1e3 * (abs(p0) + abs(d) + t))
        pm = (sr + sa + so) / 3
        q = math.sqrt(0.5 * ((sr - sa) ** 2 + (sa - so) ** 2 + (so - sr) ** 2))
        return q + tan_beta * pm - d

    t = brentq(f, 0.0, 1e3 * (abs(p0) + abs(d)) + 1.0)
    return -p0 - t
