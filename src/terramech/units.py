"""Quantities at the edges: ``"15cm"``, ``"4kN"``, ``"30deg"`` → SI floats.

Nothing inside the package converts units; the CLI and file readers call :func:`parse_quantity` once, where text
comes in.  A bare number is taken to be in SI already (metres, newtons, pascals, radians...), except for angles:
the CLI passes ``default_unit="deg"`` where users think in degrees.
"""

from __future__ import annotations

import math
import re

from .errors import ParameterError

#: unit symbol -> (kind, factor to SI)
UNITS: dict[str, tuple[str, float]] = {
    # length [m]
    "m": ("length", 1.0), "cm": ("length", 1e-2), "mm": ("length", 1e-3), "km": ("length", 1e3),
    "in": ("length", 0.0254), "ft": ("length", 0.3048),
    # force [N]
    "N": ("force", 1.0), "kN": ("force", 1e3), "MN": ("force", 1e6), "lbf": ("force", 4.4482216152605),
    # pressure / stress [Pa]
    "Pa": ("pressure", 1.0), "kPa": ("pressure", 1e3), "MPa": ("pressure", 1e6), "GPa": ("pressure", 1e9),
    "bar": ("pressure", 1e5), "psi": ("pressure", 6894.757293168),
    # angle [rad]
    "rad": ("angle", 1.0), "deg": ("angle", math.pi / 180.0), "°": ("angle", math.pi / 180.0),
    # stiffness [N/m]
    "N/m": ("stiffness", 1.0), "kN/m": ("stiffness", 1e3), "N/mm": ("stiffness", 1e3), "kN/mm": ("stiffness", 1e6),
    # density [kg/m3]
    "kg/m3": ("density", 1.0), "g/cm3": ("density", 1e3), "t/m3": ("density", 1e3),
    # dimensionless
    "%": ("ratio", 1e-2), "": ("ratio", 1.0),
    # moment [N m]
    "Nm": ("moment", 1.0), "kNm": ("moment", 1e3),
    # time [s]
    "s": ("time", 1.0), "ms": ("time", 1e-3), "min": ("time", 60.0),
}

_PATTERN = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([^\s\d].*?)?\s*$")


def parse_quantity(text: str | float, kind: str, default_unit: str | None = None) -> float:
    """Convert ``text`` (``"15cm"``, ``"0.15"``, ``"4 kN"``) to a float in SI units of ``kind``.

    Parameters
    ----------
    text : str or float
        A number with an optional unit symbol.  Numbers pass through unchanged (or scaled by ``default_unit``).
    kind : str
        One of ``length``, ``force``, ``pressure``, ``angle``, ``stiffness``, ``density``, ``ratio``, ``moment``.
    default_unit : str, optional
        Unit assumed when ``text`` carries none (e.g. ``"deg"`` for angles on the command line).

    Raises
    ------
    ParameterError
        If the text is not a number with a known unit of the right kind.
    """
    if isinstance(text, bool):
        raise ParameterError("quantity", text, f"a number with an optional {kind} unit, e.g. {_example(kind)}")
    if isinstance(text, (int, float)):
        value, unit = float(text), ""
    else:
        match = _PATTERN.match(str(text))
        if not match:
            raise ParameterError("quantity", text, f"a number with an optional {kind} unit, e.g. {_example(kind)}")
        value, unit = float(match.group(1)), (match.group(2) or "")
    if unit == "" and default_unit is not None:
        unit = default_unit
    if unit not in UNITS:
        raise ParameterError("unit", unit, f"one of {', '.join(known_units(kind))} for a {kind}")
    unit_kind, factor = UNITS[unit]
    if unit_kind != kind and not (unit == "" and kind != "ratio"):
        raise ParameterError("unit", unit, f"a {kind} unit: one of {', '.join(known_units(kind))}")
    if not math.isfinite(value * factor):  # "1e999", float("nan"): never pass a non-number inside
        raise ParameterError("quantity", text, f"a finite number with an optional {kind} unit, e.g. {_example(kind)}")
    return value * factor


def known_units(kind: str) -> list[str]:
    """The unit symbols accepted for ``kind``."""
    return [u for u, (k, _) in UNITS.items() if k == kind and u]


def _example(kind: str) -> str:
    return {"length": "15cm", "force": "4kN", "pressure": "200kPa", "angle": "30deg"}.get(kind, "1.0")
