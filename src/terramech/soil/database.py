"""The built-in soil database: data files in ``soil/data`` with a source for every row.

- ``thesis_table_6_1.csv``: the ten invariant soils of thesis Table 6.1 (E and ν assumed, flagged per row).
- ``wong_table_2_3.csv``: Bekker terrain values after Wong (2001) Table 2.3 (a ``verified`` column says which rows
  were cross-checked).

Lookup is case-insensitive and ignores spaces, hyphens and underscores; a miss suggests the closest names.
"""

from __future__ import annotations

import csv
import difflib
import io
import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

from ..errors import ParameterError
from .parameters import BekkerSoil, Soil


@dataclass(frozen=True)
class SoilRecord:
    """One row of the database: the soil object plus its provenance."""

    name: str
    kind: str  # "invariant" or "bekker"
    soil: Soil | BekkerSoil
    source: str
    note: str  # assumptions / verification status


def _read_csv(filename: str) -> list[dict[str, str]]:
    text = resources.files(__package__).joinpath("data", filename).read_text(encoding="utf-8")
    lines = [line for line in text.splitlines() if line and not line.startswith("#")]
    return list(csv.DictReader(io.StringIO("\n".join(lines))))


def _key(name: str) -> str:
    return "".join(ch for ch in name.lower() if ch.isalnum())


@lru_cache(maxsize=1)
def _records() -> dict[str, SoilRecord]:
    records: dict[str, SoilRecord] = {}
    for row in _read_csv("thesis_table_6_1.csv"):
        soil = Soil.from_table_units(
            cohesion_kPa=float(row["cohesion_kPa"]),
            friction_angle_deg=float(row["friction_angle_deg"]),
            density_kg_m3=float(row["density_kg_m3"]),
            youngs_modulus_MPa=float(row["youngs_modulus_MPa"]),
            poisson_ratio=float(row["poisson_ratio"]),
            hardpan_depth_m=float(row["hardpan_depth_m"]),
            shear_modulus_mm=float(row["shear_modulus_mm"]),
            tyre_friction=float(row["tyre_friction"]),
            moisture_percent=float(row["moisture_percent"]),
            name=row["name"],
        )
        note = "assumed: " + row["assumed"].replace(";", ", ") if row["assumed"] else ""
        records[_key(row["name"])] = SoilRecord(row["name"], "invariant", soil, row["source"], note)
    for row in _read_csv("wong_table_2_3.csv"):
        soil = BekkerSoil(
            n=float(row["n"]),
            kc=float(row["kc_kN_m"]) * 1e3,
            kphi=float(row["kphi_kN_m"]) * 1e3,
            cohesion=float(row["cohesion_kPa"]) * 1e3,
            friction_angle=math.radians(float(row["friction_angle_deg"])),
            shear_modulus=float(row["shear_modulus_mm"]) * 1e-3,
            name=row["name"],
            source=row["source"],
        )
        note = "values verified against two independent codes" if row["verified"] == "cross-checked" else \
            "UNVERIFIED transcription; shear_modulus assumed"
        records[_key(row["name"])] = SoilRecord(row["name"], "bekker", soil, row["source"], note)
    return records


def list_soils(kind: str | None = None) -> list[SoilRecord]:
    """All database rows, optionally only ``kind`` = ``"invariant"`` or ``"bekker"``."""
    if kind not in (None, "invariant", "bekker"):
        raise ParameterError("kind", kind, "'invariant', 'bekker' or None (all)")
    return [r for r in _records().values() if kind is None or r.kind == kind]


def get_record(name: str) -> SoilRecord:
    """The database row called ``name`` (case-insensitive); a miss raises with the closest names."""
    if not isinstance(name, str):
        raise ParameterError("soil", name, "a soil name (text), e.g. 'Sand 1'; see `terramech soils`")
    records = _records()
    key = _key(name)
    if key in records:
        return records[key]
    names = [r.name for r in records.values()]
    close = difflib.get_close_matches(name, names, n=3, cutoff=0.4) or difflib.get_close_matches(
        key, [_key(n) for n in names], n=3, cutoff=0.4)
    close = [r.name for r in records.values() if r.name in close or _key(r.name) in close]
    hint = f"a known soil name (did you mean {' or '.join(repr(c) for c in close)}?)" if close else \
        "one of the names listed by `terramech soils`"
    raise ParameterError("soil", name, hint)


def get_soil(name: str) -> Soil | BekkerSoil:
    """The soil called ``name``: a :class:`Soil` (thesis Table 6.1) or a :class:`BekkerSoil` (Wong Table 2.3)."""
    return get_record(name).soil


def get_invariant_soil(name: str) -> Soil:
    """Like :func:`get_soil` but insists on an invariant-parameter soil (for the LSA law and the wheel model)."""
    record = get_record(name)
    if not isinstance(record.soil, Soil):
        invariant = ", ".join(repr(r.name) for r in list_soils("invariant"))
        raise ParameterError("soil", name, f"a soil with invariant parameters (LSA needs E, ν, H): {invariant}")
    return record.soil
