"""Exceptions raised by terramech.

Every error says what is wrong and what would be right, so that a user can fix the input without reading the
source.  All of them are ``ValueError`` subclasses, so ``except ValueError`` catches them too.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


class TerramechError(ValueError):
    """Base class of the errors terramech raises for bad input or impossible operating points."""


class ParameterError(TerramechError):
    """A parameter is missing, not a number, or outside its allowed range.

    Attributes
    ----------
    name : str
        The parameter's name as the user wrote it.
    value : Any
        The offending value.
    allowed : str
        The allowed range, in words (``"0 <= x < 0.5"``).
    """

    def __init__(self, name: str, value: Any, allowed: str, context: str = "") -> None:
        self.name, self.value, self.allowed = name, value, allowed
        where = f"{context}: " if context else ""
        super().__init__(f"{where}{name} = {value!r} is not allowed; expected {allowed}")


class SoilFailureError(TerramechError):
    """The soil cannot carry the load (no equilibrium sinkage below the allowed maximum).

    Attributes
    ----------
    max_load : float
        The largest load [N] (or pressure [Pa] for a plate) the soil carries in this configuration.
    """

    def __init__(self, message: str, max_load: float) -> None:
        self.max_load = max_load
        super().__init__(message)


class ConvergenceError(TerramechError):
    """An iterative solver (root search, Newton, FE increment) did not converge."""


def check_range(
    name: str,
    value: float,
    low: float | None = None,
    high: float | None = None,
    *,
    low_inclusive: bool = True,
    high_inclusive: bool = False,
    unit: str = "",
    context: str = "",
) -> float:
    """Return ``value`` as a float after checking ``low <= value < high`` (inclusiveness as given).

    NaN, infinities and non-numbers always fail.  The error names the parameter, its value and the range.
    """
    if isinstance(value, (bool, np.bool_)):  # float(True) is 1.0: a flag passed where a quantity belongs
        raise ParameterError(name, value, "a number, not True/False", context)
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "a number", context) from None
    finite = math.isfinite(x)
    if (finite and (low is None or x > low or (x == low and low_inclusive))
            and (high is None or x < high or (x == high and high_inclusive))):
        return x  # the common case: no message is built
    parts = []
    if low is not None:
        parts.append(f"{low:g} {'<=' if low_inclusive else '<'}")
    parts.append(name)
    if high is not None:
        parts.append(f"{'<=' if high_inclusive else '<'} {high:g}")
    allowed = " ".join(parts) + (f" [{unit}]" if unit else "")
    raise ParameterError(name, value, allowed if finite else "a finite number, " + allowed, context)


def check_values(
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

    The vectorised :func:`check_range`: one ``min``/``max`` pass for an array; NaN and infinities always fail.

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
