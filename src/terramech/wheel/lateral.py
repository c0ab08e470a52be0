"""Lateral force under a slip angle: the bulldozing part (thesis Eq 6.14–6.17, design note §5.7).

The soil-shear part F_ys = R·b·∫ τy·cos θ dθ is integrated by the solver from :func:`~.stress.shear_stress`
with the lateral displacement :func:`~.stress.lateral_shear_displacement` (thesis Eq 6.11–6.13); this module holds
the passive-earth-pressure bulldozing force on the wheel's side.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def passive_coefficient(friction_angle: Any) -> np.ndarray:
    """Passive earth-pressure coefficient Nφ = tan²(π/4 + φ/2) [-] (thesis Eq 6.17)."""
    return np.tan(0.25 * np.pi + 0.5 * np.asarray(friction_angle, dtype=float)) ** 2


def bulldozing_force(sinkage: Any, width: float, slip_angle: Any, cohesion: float, friction_angle: float,
                     unit_weight: float) -> np.ndarray:
    """Lateral bulldozing force F_yb [N] of a wheel sunk ``sinkage`` z [m] (thesis Eq 6.16, design note §5.7).

    F_yb = 2·b·(½·γ·z²·Nφ + 2·c·z·√Nφ)·sin²α, signed like α.  The factor 2 covers both halves of the wheel
    interface (thesis text after Eq 6.17); no surcharge (passive failure, Wong 2010).

    Parameters
    ----------
    sinkage : array
        Dynamic sinkage z [m].
    width : float
        Wheel width b [m].
    slip_angle : array
        Slip angle α [rad].
    cohesion, friction_angle, unit_weight : float
        c [Pa], φ [rad], γ [N/m³] of the soil.
    """
    z = np.asarray(sinkage, dtype=float)
    n_phi = passive_coefficient(friction_angle)
    alpha = np.asarray(slip_angle, dtype=float)
    per_width = 0.5 * unit_weight * z * z * n_phi + 2.0 * cohesion * z * np.sqrt(n_phi)
    return 2.0 * width * per_width * np.sin(alpha) ** 2 * np.sign(alpha)
