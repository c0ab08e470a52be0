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
from ..soil.plasticity import dp_return, mc_return
from .material import MATERIAL_DP, MATERIAL_ELASTIC, MpmSoil, _jitable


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
    """Advance one particle's stress ``sig`` (6 components, in place) by the strain increment ``deps`` (6).

    Elastic trial ``σ + λ tr(Δε) I + 2G Δε``, then the return mapping of ``kind``.  Returns the plastic
    multiplier (0 for an elastic step).
    """
    k = mp[0]
    g = mp[1]
    lam = k - 2.0 * g / 3.0
    tr = deps[0] + deps[1] + deps[2]
    t0 = sig[0] + lam * tr + 2.0 * g * deps[0]
    t1 = sig[1] + lam * tr + 2.0 * g * deps[1]
    t2 = sig[2] + lam * tr + 2.0 * g * deps[2]
    t3 = sig[3] + 2.0 * g * deps[3]
    t4 = sig[4] + 2.0 * g * deps[4]
    t5 = sig[5] + 2.0 * g * deps[5]
    if kind == MATERIAL_ELASTIC:
        sig[0] = t0
        sig[1] = t1
        sig[2] = t2
        sig[3] = t3
        sig[4] = t4
        sig[5] = t5
        return 0.0
    trial = np.empty((3, 3))
    trial[0, 0] = t0
    trial[1, 1] = t1
    trial[2, 2] = t2
    trial[0, 1] = t3
    trial[1, 0] = t3
    trial[1, 2] = t4
    trial[2, 1] = t4
    trial[0, 2] = t5
    trial[2, 0] = t5
    if kind == MATERIAL_DP:
        out, dgamma = dp_return(trial, k, g, mp[2], mp[3], mp[4])
    else:
        out, dgamma = mc_return(trial, k, g, mp[2], mp[3], mp[4])
    sig[0] = out[0, 0]
    sig[1] = out[1, 1]
    sig[2] = out[2, 2]
    sig[3] = 0.5 * (out[0, 1] + out[1, 0])
    sig[4] = 0.5 * (out[1, 2] + out[2, 1])
    sig[5] = 0.5 * (out[0, 2] + out[2, 0])
    return dgamma
