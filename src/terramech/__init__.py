"""terramech: off-road tyres and wheels on deformable terrain.

The public face of the package (re-exports only).  SI units everywhere: m, N, Pa, kg/m³, rad.
"""

from .errors import ConvergenceError, ParameterError, SoilFailureError, TerramechError
from .soil import BekkerSoil, ReeceSoil, Soil, get_soil, list_soils

__version__ = "0.1.0"

__all__ = [
    "Soil",
    "BekkerSoil",
    "ReeceSoil",
    "get_soil",
    "list_soils",
    "TerramechError",
    "ParameterError",
    "SoilFailureError",
    "ConvergenceError",
]
