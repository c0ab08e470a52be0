"""Soil descriptions, the soil database and Mohr-Coulomb ↔ Drucker-Prager matching."""

from .database import SoilRecord, get_invariant_soil, get_record, get_soil, list_soils
from .parameters import BekkerSoil, ReeceSoil, Soil

__all__ = ["Soil", "BekkerSoil", "ReeceSoil", "SoilRecord", "get_soil", "get_invariant_soil", "get_record",
           "list_soils"]
