"""terramech: off-road tyres and wheels on deformable terrain.

The public face of the package (re-exports only).  SI units everywhere: m, N, Pa, kg/m³, rad.
"""

from .errors import ConvergenceError, ParameterError, SoilFailureError, TerramechError
from .soil import BekkerSoil, ReeceSoil, Soil, get_soil, list_soils
from .wheel import PneumaticTyre, RigidWheel, TreadedWheel, WheelResult, solve

__version__ = "0.1.0"

__all__ = [
    "Soil",
    "BekkerSoil",
    "ReeceSoil",
    "get_soil",
    "list_soils",
    "RigidWheel",
    "TreadedWheel",
    "PneumaticTyre",
    "WheelResult",
    "solve",
    "TerramechError",
    "ParameterError",
    "SoilFailureError",
    "ConvergenceError",
]
