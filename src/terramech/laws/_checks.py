"""Vectorised parameter checks shared by the laws (one NumPy pass per argument, errors name the parameter).

The laws accept scalars or arrays.  :func:`check` validates either at the cost of one ``min``/``max`` pass and
raises :class:`~terramech.errors.ParameterError` built by :func:`terramech.errors.check_range` (so messages look
the same everywhere) for the first offending element.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError, check_range


def check(
    name: str,
    value,
    low: float | None = None,
    high: float | None = None,
    *,
    low_inclusive: bool = True,
    high_inclusive: bool = False,
    unit: str = "",
    context: str = "",
):
    """Return ``value`` (float or float array) after checking ``low <= value < high`` element-wise.

    Raises
    ------
    ParameterError
        Naming ``name``, the first offending value and the allowed range.
    """
    kw = dict(low_inclusive=low_inclusive, high_inclusive=high_inclusive, unit=unit, context=context)
    if np.ndim(value) == 0:
        return check_range(name, value, low, high, **kw)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "numbers", context) from None
    if arr.size == 0:
        return arr
    lo, hi = arr.min(), arr.max()
    ok = np.isfinite(lo) and np.isfinite(hi)
    if ok and low is not None:
        ok = lo > low or (low_inclusive and lo == low)
    if ok and high is not None:
        ok = hi < high or (high_inclusive and hi == high)
    if not ok:
        bad = ~np.isfinite(arr)
        if low is not None:
            bad |= (arr < low) if low_inclusive else (arr <= low)
        if high is not None:
            bad |= (arr > high) if high_inclusive else (arr >= high)
        check_range(name, arr[bad].flat[0], low, high, **kw)
    return arr


def check_angle(name: str, value, *, context: str = "") -> float | np.ndarray:
    """Friction-type angle [rad], ``0 <= value < π/2``; the message gives the range in degrees."""
    if np.ndim(value) == 0:
        try:
            x = float(value)
        except (TypeError, ValueError):
            raise ParameterError(name, value, "an angle in radians, 0 <= angle < pi/2", context) from None
        if 0.0 <= x < np.pi / 2:
            return x
    arr = np.asarray(value, dtype=float)
    if arr.size and np.isfinite(arr).all() and arr.min() >= 0.0 and arr.max() < np.pi / 2:
        return arr
    bad = arr[~(np.isfinite(arr) & (arr >= 0.0) & (arr < np.pi / 2))].flat[0]
    raise ParameterError(name, float(bad), f"0 <= {name} < pi/2 rad (0 <= {name} < 90 deg; got "
                         f"{np.degrees(bad):g} deg)", context)
