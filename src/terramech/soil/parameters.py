"""Soil descriptions: the invariant parameters of the thesis and the classical Bekker / Reece sets.

The invariant description (thesis §2.2, design note §2) holds parameters that do not depend on the size of the
loaded area: cohesion, friction angle, density, elastic constants and the depth of the deformable layer.  The
classical descriptions (Bekker 1956, Reece 1965) hold size-dependent moduli and are kept for the laws that use
them.  All values are SI; use :meth:`Soil.from_table_units` for the kPa / degree / mm units of soil tables.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from typing import Any

from ..constants import GRAVITY
from ..errors import ParameterError, check_range


def _check_common(obj: Any, kind: str) -> None:
    ctx = f"{kind} {obj.name!r}" if obj.name else kind
    check_range("cohesion", obj.cohesion, 0.0, None, unit="Pa", context=ctx)
    phi = check_range("friction_angle", obj.friction_angle, unit="rad", context=ctx)
    if not 0.0 <= phi < math.pi / 2:
        check_range("friction_angle [deg]", math.degrees(phi), 0.0, 90.0, unit="deg", context=ctx)
    check_range("density", obj.density, 0.0, None, low_inclusive=False, unit="kg/m3", context=ctx)
    check_range("shear_modulus", obj.shear_modulus, 0.0, None, low_inclusive=False, unit="m", context=ctx)


@dataclass(frozen=True)
class Soil:
    """A soil described by invariant (size-independent) parameters, SI units.

    Parameters
    ----------
    cohesion : float
        Mohr-Coulomb cohesion c [Pa], ``c >= 0``.
    friction_angle : float
        Internal friction angle φ [rad], ``0 <= φ < π/2``.
    density : float
        Bulk density ρ [kg/m³] (the thesis's "unit weight" column); unit weight is ``ρ·g``.
    youngs_modulus : float
        Young's modulus E [Pa] of the soil skeleton, ``E > 0``.
    poisson_ratio : float
        Poisson's ratio ν [-], ``0 <= ν < 0.5``.
    hardpan_depth : float
        Thickness H [m] of the deformable upper layer above the hardpan, ``H > 0``.
    shear_modulus : float
        Janosi–Hanamoto shear deformation modulus K (Kx) [m], ``K > 0``.
    tyre_friction : float
        Tyre–soil (rubber–soil) Coulomb friction coefficient μ [-], ``μ > 0`` (thesis Table 6.1 "mew").
    shear_modulus_lateral : float, optional
        Lateral shear deformation modulus Ky [m]; defaults to ``shear_modulus``.
    moisture : float
        Moisture content w [%], ``0 <= w < 100`` (used by the multi-pass correlations).
    dilation_angle : float
        Dilation angle ψ [rad] (finite-element soil only), ``0 <= ψ <= φ``.
    name : str
        Free text, used in messages and plots.
    """

    cohesion: float
    friction_angle: float
    density: float
    youngs_modulus: float
    poisson_ratio: float
    hardpan_depth: float
    shear_modulus: float
    tyre_friction: float = 0.5
    shear_modulus_lateral: float | None = None
    moisture: float = 0.0
    dilation_angle: float = 0.0
    name: str = ""

    def __post_init__(self) -> None:
        _check_common(self, "Soil")
        ctx = f"Soil {self.name!r}" if self.name else "Soil"
        check_range("youngs_modulus", self.youngs_modulus, 0.0, None, low_inclusive=False, unit="Pa", context=ctx)
        check_range("poisson_ratio", self.poisson_ratio, 0.0, 0.5, unit="-", context=ctx)
        check_range("hardpan_depth", self.hardpan_depth, 0.0, None, low_inclusive=False, unit="m", context=ctx)
        check_range("tyre_friction", self.tyre_friction, 0.0, None, low_inclusive=False, unit="-", context=ctx)
        if self.shear_modulus_lateral is not None:
            check_range("shear_modulus_lateral", self.shear_modulus_lateral, 0.0, None, low_inclusive=False,
                        unit="m", context=ctx)
        check_range("moisture", self.moisture, 0.0, 100.0, unit="%", context=ctx)
        check_range("dilation_angle [deg]", math.degrees(self.dilation_angle), 0.0,
                    math.degrees(self.friction_angle), high_inclusive=True, unit="deg (at most φ)", context=ctx)

    @property
    def unit_weight(self) -> float:
        """Unit weight γ = ρ·g [N/m³]."""
        return self.density * GRAVITY

    @property
    def lateral_shear_modulus(self) -> float:
        """Ky [m]: ``shear_modulus_lateral`` if given, else ``shear_modulus``."""
        return self.shear_modulus if self.shear_modulus_lateral is None else self.shear_modulus_lateral

    @property
    def max_plate_sinkage(self) -> float:
        """The largest sinkage [m] the thesis allows a plate or wheel: 0.8·H (thesis §6.2.2)."""
        return 0.8 * self.hardpan_depth

    def with_(self, **changes: Any) -> "Soil":
        """A copy with some parameters changed (validated again)."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (SI), for JSON and process pools."""
        return asdict(self)

    @classmethod
    def from_table_units(
        cls,
        *,
        cohesion_kPa: float,
        friction_angle_deg: float,
        density_kg_m3: float,
        youngs_modulus_MPa: float,
        poisson_ratio: float,
        hardpan_depth_m: float,
        shear_modulus_mm: float,
        tyre_friction: float = 0.5,
        moisture_percent: float = 0.0,
        dilation_angle_deg: float = 0.0,
        name: str = "",
    ) -> "Soil":
        """Build a soil from the units soil tables use (kPa, degrees, MPa, mm)."""
        return cls(
            cohesion=cohesion_kPa * 1e3,
            friction_angle=math.radians(friction_angle_deg),
            density=density_kg_m3,
            youngs_modulus=youngs_modulus_MPa * 1e6,
            poisson_ratio=poisson_ratio,
            hardpan_depth=hardpan_depth_m,
            shear_modulus=shear_modulus_mm * 1e-3,
            tyre_friction=tyre_friction,
            moisture=moisture_percent,
            dilation_angle=math.radians(dilation_angle_deg),
            name=name,
        )


@dataclass(frozen=True)
class BekkerSoil:
    """Bekker's classical (size-dependent) terrain values, SI units (thesis Eq 2.6).

    Parameters
    ----------
    n : float
        Sinkage exponent [-], ``0 < n <= 2``.
    kc : float
        Cohesive modulus [N/m^(n+1)].
    kphi : float
        Frictional modulus [N/m^(n+2)].
    cohesion : float
        Cohesion c [Pa].
    friction_angle : float
        Friction angle φ [rad].
    shear_modulus : float
        Janosi–Hanamoto K [m].
    density : float
        Bulk density [kg/m³] (bulldozing, bearing capacity); default 1500.
    name, source : str
        Identification and where the values come from.
    """

    n: float
    kc: float
    kphi: float
    cohesion: float
    friction_angle: float
    shear_modulus: float = 0.025
    density: float = 1500.0
    name: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        _check_common(self, "BekkerSoil")
        ctx = f"BekkerSoil {self.name!r}" if self.name else "BekkerSoil"
        check_range("n", self.n, 0.0, 2.0, low_inclusive=False, high_inclusive=True, unit="-", context=ctx)
        check_range("kc", self.kc, None, None, unit="N/m^(n+1)", context=ctx)
        check_range("kphi", self.kphi, None, None, unit="N/m^(n+2)", context=ctx)
        if self.kc <= 0 and self.kphi <= 0:
            raise ParameterError("kc, kphi", (self.kc, self.kphi), "at least one of kc, kphi > 0", ctx)

    @property
    def unit_weight(self) -> float:
        """Unit weight γ = ρ·g [N/m³]."""
        return self.density * GRAVITY


@dataclass(frozen=True)
class ReeceSoil:
    """Reece's dimensionless pressure–sinkage moduli (thesis Eq 2.15, "Reece model II"), SI units.

    p = (c·k'c + γ·b·k'φ)·(z/b)^n.

    Parameters
    ----------
    n : float
        Sinkage exponent [-], ``0 < n <= 2``.
    kc_prime, kphi_prime : float
        Dimensionless cohesive and frictional moduli k'c, k'φ [-].
    cohesion, friction_angle, shear_modulus, density, name, source
        As :class:`BekkerSoil`.
    """

    n: float
    kc_prime: float
    kphi_prime: float
    cohesion: float
    friction_angle: float
    shear_modulus: float = 0.025
    density: float = 1500.0
    name: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        _check_common(self, "ReeceSoil")
        ctx = f"ReeceSoil {self.name!r}" if self.name else "ReeceSoil"
        check_range("n", self.n, 0.0, 2.0, low_inclusive=False, high_inclusive=True, unit="-", context=ctx)
        check_range("kc_prime", self.kc_prime, None, None, unit="-", context=ctx)
        check_range("kphi_prime", self.kphi_prime, None, None, unit="-", context=ctx)
        if self.cohesion * self.kc_prime <= 0 and self.kphi_prime <= 0:
            raise ParameterError("kc_prime, kphi_prime", (self.kc_prime, self.kphi_prime),
                                 "cohesion*kc_prime > 0 or kphi_prime > 0 (else p <= 0 on every plate)", ctx)

    @property
    def unit_weight(self) -> float:
        """Unit weight γ = ρ·g [N/m³]."""
        return self.density * GRAVITY
