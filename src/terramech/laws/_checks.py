"""Vectorised parameter checks shared by the laws (one NumPy pass per argument, errors name the parameter).

The laws accept scalars or arrays.  :func:`check` (:func:`terramech.errors.check_values`) validates either at the
cost of one ``min``/``max`` pass and raises :class:`~terramech.errors.ParameterError` built by
:func:`terramech.errors.check_range` (so messages look the same everywhere) for the first offending element.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError, check_range, check_values as check  # noqa: F401  (the laws' name)


def finite(name: str, value, unit: str = "", context: str = ""):
    """Return ``value`` (float or float array) after checking that it is a finite number (no range)."""
    return check(name, value, None, None, unit=unit, context=context)


def check_angle(name: str, value, *, context: str = "", scalar: bool = False) -> float | np.ndarray:
    """Friction-type angle [rad], ``0 <= value < π/2``; the message gives the range in degrees.

    ``scalar=True``: the law takes one angle (a soil constant), returned as a float; an array is refused.
    """
    if scalar:
        if np.size(value) != 1:
            raise ParameterError(name, value, "one angle in radians (a soil constant, not an array)", context)
        value = np.asarray(value).item()
    try:
        return check(name, value, 0.0, np.pi / 2, unit="rad", context=context)
    except ParameterError as exc:
        bad = exc.value
        if isinstance(bad, (int, float, np.floating)) and not isinstance(bad, bool):
            raise ParameterError(name, float(bad), f"0 <= {name} < pi/2 rad (0 <= {name} < 90 deg; got "
                                 f"{np.degrees(bad):g} deg)", context) from None
        raise ParameterError(name, bad, "an angle in radians, 0 <= angle < pi/2", context) from None
