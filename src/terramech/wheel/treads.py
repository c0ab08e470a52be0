"""Treaded wheels: the Harnisch-type split into tread-block surface and voids (thesis §6.3.3, design note §6).

A wheel is described to the solver as one or more loaded *surfaces* (rigid circles).  A slick wheel is one
rubber surface.  A treaded wheel is (1 − v) × the tread-block surface (radius R, sinkage z, rubber: shear limited
by the rubber–soil friction μ·σ, thesis §6.3) plus v × the voids, where soil interlocked in the voids shears on
soil.  Two geometries of the voids are offered (``void_geometry``):

- ``"envelope"`` (default): the interlocked soil shears on the envelope of the tread tips, i.e. on the circle of
  radius R at sinkage z, "at the same depth of indentation" as the blocks (thesis §6.3.3, text after Fig 6.22).
  The voids then differ from the blocks only by their (uncapped) soil shear, which is what gives the thesis's
  reported trends (treaded above slick in slip and below in skid, more so as v grows, Figs 6.23–6.24).
- ``"inner"``: design note §6 read literally, the voids are the inner circle of radius R − h at sinkage z − h.
  That circle has a shorter contact and lower pressures, and with it the treaded wheel pulls *less* than the slick
  one in slip (measured; see the docs), contrary to Figs 6.23–6.24.

Voids are filled only where the sinkage exceeds the tread height (thesis §6.3.3); elsewhere the solver warns
(:class:`VoidsNotFilledWarning`) and the voids take no soil shear: ``"envelope"`` voids then act like the rubber
of a slick wheel, ``"inner"`` voids do not touch the soil.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np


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
    fill_depth : float
        Voids: soil interlocks only where the wheel's sinkage exceeds this [m] (the voids are filled).
    unfilled_cap : float or None
        Friction cap where the voids are not filled: the tip envelope then meets the soil like the rubber of a
        slick wheel (``"envelope"`` voids).
    """

    name: str
    weight: float
    radius: float
    sinkage_offset: float = 0.0
    friction_cap: float | None = None
    fill_depth: float = 0.0
    unfilled_cap: float | None = None


VOID_GEOMETRIES = ("envelope", "inner")


def surfaces(radius: float, tread_height: float, void_ratio: float, tyre_friction: float | None,
             void_geometry: str = "envelope") -> tuple[Surface, ...]:
    """The loaded surfaces of a wheel of outer radius ``radius`` [m] (thesis §6.3.3, design note §6).

    Parameters
    ----------
    radius : float
        Outer radius [m] (the substitute circle's radius R* for a pneumatic tyre).
    tread_height, void_ratio : float
        h [m] and v [-]; both zero for a slick wheel.
    tyre_friction : float or None
        Rubber–soil friction coefficient μ limiting the shear on rubber surfaces (slick surface, tread blocks);
        ``None`` leaves it unlimited (soils without one, e.g. Bekker terrains, or ``rubber_friction=False``).
    void_geometry : {"envelope", "inner"}
        Where the interlocked soil of the voids shears (module docstring).
    """
    if void_ratio <= 0.0:
        return (Surface("slick", 1.0, radius, 0.0, tyre_friction),)
    blocks = Surface("blocks", 1.0 - void_ratio, radius, 0.0, tyre_friction)
    if void_geometry == "inner":
        return blocks, Surface("voids", void_ratio, radius - tread_height, tread_height, None)
    # the voids must be filled (sinkage above h) to interlock; their shear surface is the tip envelope
    return blocks, Surface("voids", void_ratio, radius, 0.0, None, fill_depth=tread_height,
                           unfilled_cap=tyre_friction)


def surface_contact(part: Surface, outer_sinkage: Any) -> tuple[np.ndarray, Any]:
    """Sinkage [m] and friction cap μ [-] of one surface at the wheel's outer (dynamic) sinkages [m].

    The surface sinks ``outer_sinkage − part.sinkage_offset`` (at least 0).  Voids (``fill_depth > 0``) interlock
    soil only where the outer sinkage exceeds the fill depth (thesis §6.3.3): there they take soil shear (no cap);
    where they are not filled they shear with ``part.unfilled_cap`` (``"envelope"`` voids: the rubber of a slick
    wheel) or, with no unfilled cap, do not touch the soil (sinkage 0; ``"inner"`` voids).

    Parameters
    ----------
    part : Surface
        The loaded surface (:func:`surfaces`).
    outer_sinkage : array_like
        Dynamic sinkage z [m] of the wheel's outer surface at each operating point.

    Returns
    -------
    sinkage : numpy.ndarray
        The surface's sinkage [m] at each point.
    friction_cap : float, numpy.ndarray or None
        μ limiting the shear to μ·σ (:func:`terramech.wheel.stress.shear_stress`): ``part.friction_cap`` for a
        surface without voids (``None``: soil shear), else one μ per point with ``inf`` for soil shear.
    """
    z_outer = np.asarray(outer_sinkage, dtype=float)
    z = np.maximum(z_outer - part.sinkage_offset, 0.0)
    cap: Any = part.friction_cap
    if part.fill_depth > 0.0:
        filled = z_outer > part.fill_depth
        if part.unfilled_cap is None:
            z = np.where(filled, z, 0.0)
        cap = np.where(filled, np.inf if cap is None else cap,
                       np.inf if part.unfilled_cap is None else part.unfilled_cap)
    return z, cap
