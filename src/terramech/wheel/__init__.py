"""The semi-analytical wheel and tyre model (thesis ch. 6, design note §5–§8).

Public entry point :func:`solve`; wheels :class:`RigidWheel`, :class:`TreadedWheel`, :class:`PneumaticTyre`;
multi-pass :func:`rut_soil` and :func:`multipass`.  The stress distributions and force integrands are defined
once, in :mod:`terramech.wheel.stress`.
"""

from .geometry import PneumaticTyre, RigidWheel, TreadedWheel, stiffness_from_inflation
from .multipass import multipass, rut_soil
from .result import SolveOptions, StressDistribution, WheelResult
from .solver import solve
from .treads import VoidsNotFilledWarning

__all__ = ["RigidWheel", "TreadedWheel", "PneumaticTyre", "stiffness_from_inflation", "solve", "WheelResult",
           "SolveOptions", "StressDistribution", "VoidsNotFilledWarning", "multipass", "rut_soil"]
