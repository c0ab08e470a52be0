"""Treaded wheels: the Harnisch-type split into tread-block surface and voids (thesis §6.3.3, design note §6).

A wheel is described to the solver as one or more loaded *surfaces* (rigid circles).  A slick wheel is one
surface.  A treaded wheel is (1 − v) × the tread-block surface (radius R, sinkage z, shear limited by the
rubber–soil friction μ·σ) plus v × the voids (radius R − h, sinkage z − h, soil-on-soil shear).
"""

from __future__ import annotations

from dataclasses import dataclass


class VoidsNotFilledWarning(UserWarning):
    """The dynamic sinkage does not exceed the tread height: the voids hold no soil (thesis §6.3.3)."""


@dataclass(frozen=True)
class Surface:
    """One loaded rigid circle of a wheel.

    Attributes
    ----------
    name : str
        ``"slick"``, ``"blocks"`` or ``"voids"``.
    weight : float
        Share of the wheel's circumference [-] that this surface stands for.
    radius : float
        Radius of the circle [m].
    sinkage_offset : float
        The surface's sinkage is the wheel's (outer) sinkage minus this [m] (the tread height for the voids).
    friction_cap : float or None
        Rubber–soil friction coefficient μ limiting the shear to μ·σ, or ``None`` for soil shear.
    """

    name: str
    weight: float
    radius: float
    sinkage_offset: float = 0.0
    friction_cap: float | None = None


def surfaces(radius: float, tread_height: float, void_ratio: float, tyre_friction: float | None) -> tuple[Surface, ...]:
    """The loaded surfaces of a wheel of outer radius ``radius`` [m] (thesis §6.3.3, design note §6).

    Parameters
    ----------
    radius : float
        Outer radius [m] (the substitute circle's radius R* for a pneumatic tyre).
    tread_height, void_ratio : float
        h [m] and v [-]; both zero for a slick wheel.
    tyre_friction : float or None
        The soil's rubber–soil friction coefficient μ (thesis Table 6.1 "mew"); ``None`` (soils without one, e.g.
        Bekker terrains) leaves the tread-block shear unlimited.
    """
    if void_ratio <= 0.0:
        return (Surface("slick", 1.0, radius),)
    return (Surface("blocks", 1.0 - void_ratio, radius, 0.0, tyre_friction),
            Surface("voids", void_ratio, radius - tread_height, tread_height, None))
