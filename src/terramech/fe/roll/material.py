"""Soil materials of the material point method: plane-strain stress update at one point.

The MPM stores the stress of a particle as four components ``(σxx, σyy, σzz, σxy)`` [Pa], **tension positive**
(the convention of :mod:`terramech.fe.soil.plasticity`), and the strain increment as ``(Δεxx, Δεyy, Δεzz, Δεxy)``
(tensor shear, ``Δεzz = 0`` in plane strain).  A material is an integer kind and a small parameter vector so that
one compiled kernel serves them all:

``MATERIAL_ELASTIC``  ``(K, G)``
``MATERIAL_DP``       ``(K, G, tanβ, d, tanψ_DP)``  Drucker-Prager, :func:`terramech.fe.soil.plasticity.dp_return`
``MATERIAL_MC``       ``(K, G, sinφ, c, sinψ)``     Mohr-Coulomb, :func:`terramech.fe.soil.plasticity.mc_return`

The return mappings are the FE soil's (design note "Large deformation": *the same Drucker-Prager / Mohr-Coulomb
return mapping as the FE soil*); this module only builds the elastic trial stress and unpacks the result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import ParameterError, check_range
from ...soil.matching import mc_to_dp
from ..soil import plasticity as _plasticity
from ..soil.plasticity import dp_return, mc_return

try:  # numba is optional; without it the functions below are plain Python
    from numba.extending import register_jitable as _jitable
except ImportError:  # pragma: no cover - exercised only where numba is missing
    def _jitable(func):  # type: ignore[no-redef]
        return func

MATERIAL_ELASTIC = 0
MATERIAL_DP = 1
MATERIAL_MC = 2


@dataclass(frozen=True)
class MpmSoil:
    """Soil of the material point method (SI units, plane strain).

    Parameters
    ----------
    density : float
        Bulk density ρ [kg/m³]; the weight of the soil is ρ·g per unit volume.
    youngs_modulus : float
        Young's modulus E [Pa].
    poisson_ratio : float
        Poisson's ratio ν [-], ``0 <= ν < 0.5``.
    cohesion : float
        Mohr-Coulomb cohesion c [Pa] (ignored for ``model="elastic"``).
    friction_angle : float
        Mohr-Coulomb friction angle φ [rad].
    dilation_angle : float
        Mohr-Coulomb dilation angle ψ [rad], ``0 <= ψ <= φ``.
    model : str
        ``"elastic"``, ``"mohr-coulomb"`` or ``"drucker-prager"``.  The Drucker-Prager cone is matched to
        Mohr-Coulomb in plane strain, see :meth:`material_vector`.
    """

    density: float
    youngs_modulus: float
    poisson_ratio: float
    cohesion: float = 0.0
    friction_angle: float = 0.0
    dilation_angle: float = 0.0
    model: str = "mohr-coulomb"

    def __post_init__(self) -> None:
        ctx = "MpmSoil"
        check_range("density", self.density, 0.0, None, low_inclusive=False, unit="kg/m3", context=ctx)
        check_range("youngs_modulus", self.youngs_modulus, 0.0, None, low_inclusive=False, unit="Pa", context=ctx)
        check_range("poisson_ratio", self.poisson_ratio, 0.0, 0.5, unit="-", context=ctx)
        check_range("cohesion", self.cohesion, 0.0, None, unit="Pa", context=ctx)
        check_range("friction_angle [deg]", math.degrees(self.friction_angle), 0.0, 89.0, unit="deg", context=ctx)
        check_range("dilation_angle [deg]", math.degrees(self.dilation_angle), 0.0,
                    math.degrees(self.friction_angle), high_inclusive=True, unit="deg", context=ctx)
        if self.model not in ("elastic", "mohr-coulomb", "drucker-prager"):
            raise ParameterError("model", self.model, "'elastic', 'mohr-coulomb' or 'drucker-prager'", ctx)
        if self.model != "elastic" and self.cohesion == 0.0 and self.friction_angle == 0.0:
            raise ParameterError("cohesion", self.cohesion, "> 0 when friction_angle = 0 (no strength)", ctx)

    @property
    def bulk_modulus(self) -> float:
        """K = E / (3(1 − 2ν)) [Pa]."""
        return _plasticity.bulk_modulus(self.youngs_modulus, self.poisson_ratio)

    @property
    def shear_modulus(self) -> float:
        """G = E / (2(1 + ν)) [Pa]."""
        return _plasticity.shear_modulus(self.youngs_modulus, self.poisson_ratio)

    @property
    def p_wave_modulus(self) -> float:
        """Constrained (oedometric) modulus M = K + 4G/3 [Pa]; the P-wave speed is √(M/ρ)."""
        return self.bulk_modulus + 4.0 * self.shear_modulus / 3.0

    @property
    def k0(self) -> float:
        """Elastic at-rest earth pressure coefficient K0 = ν / (1 − ν) [-] (uniaxial strain under gravity)."""
        return self.poisson_ratio / (1.0 - self.poisson_ratio)

    def material_vector(self) -> tuple[int, np.ndarray]:
        """The ``(kind, params)`` pair the compiled kernels read (see the module docstring).

        Drucker-Prager is matched to Mohr-Coulomb in plane strain with the soil's dilation angle
        (:func:`terramech.soil.matching.mc_to_dp` with ``match="plane_strain"``: same plane-strain collapse
        stress).  At φ = 0 this is the von Mises cone ``q = √3·c``, whose plane-strain shear strength is c.
        """
        k, g = self.bulk_modulus, self.shear_modulus
        if self.model == "elastic":
            return MATERIAL_ELASTIC, np.array([k, g, 0.0, 0.0, 0.0])
        if self.model == "mohr-coulomb":
            return MATERIAL_MC, np.array([k, g, math.sin(self.friction_angle), self.cohesion,
                                          math.sin(self.dilation_angle)])
        dp = mc_to_dp(self.cohesion, self.friction_angle, "plane_strain", dilation_angle=self.dilation_angle)
        tan_beta, d, tan_psi = math.tan(dp.beta), dp.d, math.tan(dp.dilation_angle)
        return MATERIAL_DP, np.array([k, g, tan_beta, d, tan_psi])


#: Tensor indices (i, j) of the kernels' stress components, in their order xx, yy, zz, xy, yz, xz (plane strain
#: stores the first four, the 3D MPM all six).
VOIGT_I = np.array([0, 1, 2, 0, 1, 0])
VOIGT_J = np.array([0, 1, 2, 1, 2, 2])


@_jitable
def stress_update_components(kind, mp, deps, sig, n):
    """Advance one particle's stress ``sig`` (its first ``n`` components in :data:`VOIGT_I`/:data:`VOIGT_J`
    order, in place: 4 in plane strain, 6 in 3D) by the strain increment ``deps`` (tensor shears).

    Elastic trial ``σ + λ tr(Δε) I + 2G Δε``, then the return mapping of ``kind`` on the 3×3 trial stress
    (:func:`~terramech.fe.soil.plasticity.dp_return` / :func:`~terramech.fe.soil.plasticity.mc_return`).
    Returns the plastic multiplier of the return mapping (0 for an elastic step) — a measure of plastic
    straining used for output.
    """
    k = mp[0]
    g = mp[1]
    lam = k - 2.0 * g / 3.0
    tr = deps[0] + deps[1] + deps[2]
    trial = np.zeros((3, 3))
    for a in range(n):
        t = sig[a] + lam * tr + 2.0 * g * deps[a] if a < 3 else sig[a] + 2.0 * g * deps[a]
        if kind == MATERIAL_ELASTIC:
            sig[a] = t
        trial[VOIGT_I[a], VOIGT_J[a]] = t
        trial[VOIGT_J[a], VOIGT_I[a]] = t
    if kind == MATERIAL_ELASTIC:
        return 0.0
    if kind == MATERIAL_DP:
        out, dgamma = dp_return(trial, k, g, mp[2], mp[3], mp[4])
    else:
        out, dgamma = mc_return(trial, k, g, mp[2], mp[3], mp[4])
    for a in range(n):
        sig[a] = out[a, a] if a < 3 else 0.5 * (out[VOIGT_I[a], VOIGT_J[a]] + out[VOIGT_J[a], VOIGT_I[a]])
    return dgamma


@_jitable
def stress_update(kind, mp, deps, sig):
    """Advance one particle's plane-strain stress ``sig`` (4 components, in place) by ``deps``; returns the
    plastic multiplier (:func:`stress_update_components` with n = 4)."""
    return stress_update_components(kind, mp, deps, sig, 4)
