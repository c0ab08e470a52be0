"""Mixed-control stress paths for point checks of the MPM stress updates (not a test module)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np


def hold_lateral_stress(trial: Callable[[float], np.ndarray], target: float) -> np.ndarray:
    """The stress ``trial(dx)`` whose first component equals ``target`` [Pa]: Newton on the lateral strain increment
    ``dx`` with a finite-difference slope (tolerance 1e-7 Pa, at most 40 iterations)."""
    dx = 0.0
    for _ in range(40):
        s = trial(dx)
        res = s[0] - target
        if abs(res) < 1e-7:
            break
        dx -= res / ((trial(dx + 1e-9)[0] - s[0]) / 1e-9)
    return trial(dx)
