"""Terramechanics laws: pressure–sinkage, shear, bearing capacity, closed-form resistances (thesis ch. 2).

Plain vectorised functions, one per published model, SI units (design note §3, §4, §9):

- :mod:`.bearing`: bearing capacity factors and footing stiffness,
- :mod:`.pressure`: plate pressure–sinkage laws (LSA, Bekker, Reece, ...),
- :mod:`.shear`: shear stress – shear displacement laws (Janosi–Hanamoto, ...),
- :mod:`.resistance`: closed-form rolling resistances (Bekker, Gee-Clough, Hetherington–Littleton),
- :mod:`.cone_index`: cone-index traction models (WES, Wismer–Luth, Brixius).
"""

from . import bearing, cone_index, pressure, resistance, shear

__all__ = ["bearing", "cone_index", "pressure", "resistance", "shear"]
