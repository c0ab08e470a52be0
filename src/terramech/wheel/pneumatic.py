"""The pneumatic tyre's substitute rigid circle (Bekker 1956, Harnisch et al. 2005; thesis §6.4, design §7)."""

from __future__ import annotations

from typing import Any

import numpy as np


def substitute_radius(radius: float, deflection: float, sinkage: Any) -> np.ndarray:
    """Radius R* [m] of the rigid circle that replaces a tyre deflected δ and sunk z (thesis Eq 6.19).

    R* = R·(√(1 + δ/z) + √(δ/z))², from front arc √(2R(z + δ)) + half flat √(2Rδ) = √(2R*·z)
    (design note §7).  δ = 0 gives R* = R.

    Parameters
    ----------
    radius : float
        Unloaded tyre radius R [m].
    deflection : float
        Tyre deflection δ = W/Cz [m] (thesis Eq 6.20).
    sinkage : array
        Sinkage z [m] of the tyre (and of the substitute circle) into the soil, ``z > 0``.
    """
    ratio = deflection / np.asarray(sinkage, dtype=float)
    return radius * (np.sqrt(1.0 + ratio) + np.sqrt(ratio)) ** 2

