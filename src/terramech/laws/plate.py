"""Pressure–sinkage curve of a rectangular plate under any of the pressure laws (thesis §6.2.2, Figs 6.5, 6.7)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, check_range
from ..soil.parameters import BekkerSoil, ReeceSoil, Soil

#: the laws a plate curve can use, and the soil description each needs
PLATE_LAWS = {"lsa": Soil, "bekker": BekkerSoil, "reece": ReeceSoil}


@dataclass(frozen=True)
class PlateCurve:
    """A plate pressure–sinkage curve.

    Attributes
    ----------
    sinkage : ndarray
        Sinkage z [m], increasing from 0.
    pressure : ndarray
        Mean plate pressure p [Pa] at each sinkage.
    width, length : float
        Plate sides B ≤ L [m].
    law : str
        The pressure law used.
    """

    sinkage: np.ndarray
    pressure: np.ndarray
    width: float
    length: float
    law: str

    def columns(self) -> dict[str, np.ndarray]:
        """The curve as named columns with units (the CLI's CSV/JSON layout)."""
        return {"sinkage_m": self.sinkage, "pressure_Pa": self.pressure}


def plate_curve(
    soil: Soil | BekkerSoil | ReeceSoil,
    width: float,
    length: float,
    law: str = "lsa",
    points: int = 101,
    max_sinkage: float | None = None,
) -> PlateCurve:
    """Pressure–sinkage curve of a B × L plate up to ``max_sinkage``.

    Parameters
    ----------
    soil : Soil, BekkerSoil or ReeceSoil
        The soil; the law decides which description is needed (LSA: invariant ``Soil``).
    width, length : float
        Plate sides [m]; they are sorted so that B ≤ L.
    law : {"lsa", "bekker", "reece"}
        Pressure–sinkage law: LSA (thesis Eq 2.25, design note §3), Bekker (Eq 2.6), Reece (Eq 2.14).
    points : int
        Number of sinkage points (≥ 2), evenly spaced from 0.
    max_sinkage : float, optional
        Largest sinkage [m]; default 0.8·H for LSA (the thesis cap, §6.2.2) and the plate width for the
        classical laws. For LSA it must stay below 0.8·H.
    """
    from . import pressure  # the laws module; imported here so that this helper stays a thin layer

    if law not in PLATE_LAWS:
        raise ParameterError("law", law, f"one of {', '.join(PLATE_LAWS)}")
    needed = PLATE_LAWS[law]
    if not isinstance(soil, needed):
        raise ParameterError("soil", getattr(soil, "name", soil),
                             f"a {needed.__name__} for the {law!r} law (got a {type(soil).__name__})")
    width = check_range("width", width, 0.0, None, low_inclusive=False, unit="m")
    length = check_range("length", length, 0.0, None, low_inclusive=False, unit="m")
    width, length = min(width, length), max(width, length)
    if int(points) < 2:
        raise ParameterError("points", points, "an integer >= 2")
    if law == "lsa":
        cap = soil.max_plate_sinkage
        z_max = cap if max_sinkage is None else check_range(
            "max_sinkage", max_sinkage, 0.0, cap, low_inclusive=False, high_inclusive=True, unit="m (at most 0.8·H)")
    else:
        z_max = width if max_sinkage is None else check_range(
            "max_sinkage", max_sinkage, 0.0, None, low_inclusive=False, unit="m")
    z = np.linspace(0.0, z_max, int(points))
    if law == "lsa":
        p = pressure.lsa_for_soil(z, width, length, soil)
    elif law == "bekker":
        p = pressure.bekker_for_soil(z, width, soil)
    else:
        p = pressure.reece_for_soil(z, width, soil)
    return PlateCurve(z, np.asarray(p, dtype=float), width, length, law)
