"""Soil stress update of the 3D material point method: the FE soil's return mappings on a full 3D stress.

The 3D MPM stores a particle's stress as six components ``(σxx, σyy, σzz, σxy, σyz, σxz)`` [Pa], tension positive
(the convention of :mod:`terramech.fe.soil.plasticity`), and the strain increment in the same order with tensor
shears ``(Δεxy, Δεyz, Δεxz)``.  The material kinds and parameter vectors are those of
:mod:`terramech.fe.roll.material` (``MATERIAL_ELASTIC`` / ``MATERIAL_DP`` / ``MATERIAL_MC``); the return mappings
are the FE soil's :func:`~terramech.fe.soil.plasticity.dp_return` and
:func:`~terramech.fe.soil.plasticity.mc_return`, which work on a 3×3 stress in any dimension.

What differs from plane strain is only the Drucker-Prager match: a 3D model has no plane-strain constraint, so
:func:`material_vector_3d` lets the caller choose the match (``"plane_strain"``, as the 2D MPM, so that a very
wide wheel tends to the 2D result; or ``"thesis"``, thesis Eq 3.12–3.13, d = 2c at φ = 0, as the felupe FE soil).
"""

from __future__ import annotations

import math

import numpy as np

from ...errors import ParameterError
from ...soil.matching import MATCHES, mc_to_dp
from .material import MATERIAL_DP, MpmSoil, _jitable, stress_update_components


def material_vector_3d(soil: MpmSoil, dp_match: str = "plane_strain") -> tuple[int, np.ndarray]:
    """The ``(kind, params)`` pair of the 3D kernels for ``soil``.

    Elastic and Mohr-Coulomb soils are as :meth:`MpmSoil.material_vector`.  A Drucker-Prager soil is matched to
    its Mohr-Coulomb c, φ, ψ by :func:`terramech.soil.matching.mc_to_dp` with ``dp_match`` (one of
    ``terramech.soil.matching.MATCHES``).
    """
    if soil.model != "drucker-prager" or dp_match == "plane_strain":
        return soil.material_vector()
    if dp_match not in MATCHES:
        raise ParameterError("dp_match", dp_match, "one of " + ", ".join(map(repr, MATCHES)), "material_vector_3d")
    dp = mc_to_dp(soil.cohesion, soil.friction_angle, dp_match, dilation_angle=soil.dilation_angle)
    return MATERIAL_DP, np.array([soil.bulk_modulus, soil.shear_modulus, math.tan(dp.beta), dp.d,
                                  math.tan(dp.dilation_angle)])


@_jitable
def stress_update_3d(kind, mp, deps, sig):
    """Advance one particle's stress ``sig`` (6 components, in place) by the strain increment ``deps`` (6);
    returns the plastic multiplier (:func:`terramech.fe.roll.material.stress_update_components` with n = 6)."""
    return stress_update_components(kind, mp, deps, sig, 6)
