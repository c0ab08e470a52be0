"""Wheels: the rigid slick wheel, the rigid treaded wheel and the pneumatic tyre (thesis §6.3–6.4).

Frozen, validated dataclasses in SI units.  They hold geometry and tyre properties only; the soil and the
operating point go to :func:`terramech.solve`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import ParameterError, check_range

#: Fallback tyre stiffness relation (design note §7, thesis §6.4): the thesis states that vertical stiffnesses of
#: 1e5 … 5e5 N/m span inflation pressures of about 80 … 250 kPa.  Without a tyre-specific (FE footprint) relation
#: the stiffness is interpolated linearly between these two points, and only inside this range.
INFLATION_RANGE_PA = (80e3, 250e3)
STIFFNESS_RANGE_N_M = (1e5, 5e5)


def _check_size(name: str, value: float, ctx: str) -> float:
    return check_range(name, value, 0.0, None, low_inclusive=False, unit="m", context=ctx)


def _check_tread(tread_height: float, void_ratio: float, radius: float, ctx: str, *, required: bool) -> None:
    low_ok = not required
    check_range("tread_height", tread_height, 0.0, radius, low_inclusive=low_ok, unit="m (below the radius)",
                context=ctx)
    check_range("void_ratio", void_ratio, 0.0, 0.5, low_inclusive=low_ok, high_inclusive=True, unit="-",
                context=ctx)
    if (tread_height > 0) != (void_ratio > 0):
        raise ParameterError("tread_height, void_ratio", (tread_height, void_ratio),
                             "both zero (slick) or both positive (treaded)", ctx)


class _WheelBase:
    """Behaviour shared by the wheels (no fields of its own)."""

    radius: float
    width: float
    name: str

    def _context(self) -> str:
        return type(self).__name__ + (f" {self.name!r}" if self.name else "")

    def _check_sizes(self) -> None:
        _check_size("radius", self.radius, self._context())
        _check_size("width", self.width, self._context())

    @property
    def diameter(self) -> float:
        """Diameter d = 2R [m]."""
        return 2.0 * self.radius

    @classmethod
    def from_diameter(cls, diameter: float, width: float, *args: object, **kwargs: object):
        """Build the wheel from its diameter d [m] (the thesis quotes diameters); other arguments as the class."""
        check_range("diameter", diameter, 0.0, None, low_inclusive=False, unit="m", context=cls.__name__)
        return cls(0.5 * float(diameter), width, *args, **kwargs)


@dataclass(frozen=True)
class RigidWheel(_WheelBase):
    """A rigid slick (treadless) wheel, thesis §6.3.2.

    Parameters
    ----------
    radius : float
        Wheel radius R [m], ``R > 0``.
    width : float
        Wheel width b [m], ``b > 0``.
    name : str
        Free text for messages and plots.
    """

    radius: float
    width: float
    name: str = field(default="", kw_only=True)

    def __post_init__(self) -> None:
        self._check_sizes()


@dataclass(frozen=True)
class TreadedWheel(_WheelBase):
    """A rigid wheel with a Harnisch-type tread, thesis §6.3.3 and design note §6.

    The response is the void-ratio-weighted sum of the tread-block surface (radius R, rubber–soil shear limited by
    the soil's ``tyre_friction``) and the voids (radius R − h, soil-on-soil shear).

    Parameters
    ----------
    radius, width : float
        Outer radius R [m] (over the tread blocks) and width b [m].
    tread_height : float
        Tread block height h [m], ``0 < h < R``.
    void_ratio : float
        Share of the circumference that is voids v [-], ``0 < v <= 0.5`` (more would make the wheel a smaller
        wheel with blocks, thesis §6.3.3).
    """

    radius: float
    width: float
    tread_height: float
    void_ratio: float
    name: str = field(default="", kw_only=True)

    def __post_init__(self) -> None:
        self._check_sizes()
        _check_tread(self.tread_height, self.void_ratio, self.radius, self._context(), required=True)


@dataclass(frozen=True)
class PneumaticTyre(_WheelBase):
    """A pneumatic tyre modelled by the Bekker/Harnisch substitute circle, thesis §6.4 and design note §7.

    Give exactly one of ``vertical_stiffness`` and ``inflation_pressure``.  Without a tyre-specific relation the
    inflation pressure is turned into a stiffness by the documented fallback of :func:`stiffness_from_inflation`;
    :meth:`from_stiffness_table` takes Cz from a tyre's FE footprint table by inflation pressure and load.

    Parameters
    ----------
    radius, width : float
        Unloaded radius R [m] and width b [m].
    vertical_stiffness : float, optional
        Vertical tyre stiffness Cz [N/m], ``Cz > 0``; the deflection is δ = W/Cz (thesis Eq 6.20).  Above about
        1e7 N/m the tyre behaves as a rigid wheel.
    inflation_pressure : float, optional
        Inflation pressure [Pa], 80 kPa … 250 kPa for the fallback relation.
    tread_height, void_ratio : float
        Optional tread (both zero for a slick tyre), as :class:`TreadedWheel`.
    """

    radius: float
    width: float
    vertical_stiffness: float | None = None
    inflation_pressure: float | None = None
    tread_height: float = 0.0
    void_ratio: float = 0.0
    name: str = field(default="", kw_only=True)

    def __post_init__(self) -> None:
        self._check_sizes()
        ctx = self._context()
        if (self.vertical_stiffness is None) == (self.inflation_pressure is None):
            raise ParameterError("vertical_stiffness / inflation_pressure",
                                 (self.vertical_stiffness, self.inflation_pressure),
                                 "exactly one of the two given", ctx)
        if self.vertical_stiffness is not None:
            check_range("vertical_stiffness", self.vertical_stiffness, 0.0, None, low_inclusive=False,
                        unit="N/m", context=ctx)
        else:
            stiffness_from_inflation(self.inflation_pressure)  # validates the range
        _check_tread(self.tread_height, self.void_ratio, self.radius, ctx, required=False)

    @property
    def stiffness(self) -> float:
        """Vertical stiffness Cz [N/m] (given, or from the inflation pressure by the fallback relation)."""
        if self.vertical_stiffness is not None:
            return float(self.vertical_stiffness)
        return stiffness_from_inflation(self.inflation_pressure)

    def deflection(self, load: float) -> float:
        """Tyre deflection δ = W / Cz [m] under the vertical load W [N] (thesis Eq 6.20)."""
        return float(load) / self.stiffness

    @classmethod
    def from_stiffness_table(cls, radius: float, width: float, inflation_pressure: float, load: float,
                             table: str = "P235/75R17", **kwargs) -> "PneumaticTyre":
        """A tyre whose ``vertical_stiffness`` is the secant Cz(inflation pressure, load) of a stiffness table.

        Parameters
        ----------
        radius, width : float
            Unloaded radius [m] and width [m] (P235/75R17: 0.381 m, 0.235 m).
        inflation_pressure : float
            [Pa], within the table (P235/75R17: 160–242 kPa).
        load : float
            Working vertical load W [N] at which the secant stiffness is taken (P235/75R17: 0.5–7 kN); the
            deflection at that load is then the table's, δ = W/Cz (thesis Eq 6.20).
        table : str
            A tyre of :data:`terramech.wheel.tyre_tables.TABLES` (the FE footprint of thesis §5.2.1) or a CSV
            path in that format.
        **kwargs
            Other fields (``tread_height``, ``void_ratio``, ``name``).
        """
        from .tyre_tables import vertical_stiffness

        cz = float(vertical_stiffness(inflation_pressure, load, table))
        return cls(radius, width, vertical_stiffness=cz, **kwargs)


def stiffness_from_inflation(inflation_pressure: float | None) -> float:
    """Fallback vertical stiffness Cz [N/m] of a tyre inflated to ``inflation_pressure`` [Pa].

    Linear between (80 kPa, 1e5 N/m) and (250 kPa, 5e5 N/m), the range the thesis states in §6.4; outside that
    range no value is invented and a :class:`~terramech.errors.ParameterError` asks for the stiffness instead.
    A tyre-specific relation Cz(pressure, load) comes from an FE footprint table:
    :meth:`PneumaticTyre.from_stiffness_table`.
    """
    (p_lo, p_hi), (k_lo, k_hi) = INFLATION_RANGE_PA, STIFFNESS_RANGE_N_M
    p = check_range("inflation_pressure", inflation_pressure, p_lo, p_hi, high_inclusive=True,
                    unit="Pa (range of the fallback stiffness relation; give vertical_stiffness otherwise)")
    return k_lo + (p - p_lo) * (k_hi - k_lo) / (p_hi - p_lo)


Wheel = RigidWheel | TreadedWheel | PneumaticTyre


def tread_of(wheel: Wheel) -> tuple[float, float]:
    """(tread height h [m], void ratio v [-]) of any wheel; (0, 0) for a slick one."""
    return float(getattr(wheel, "tread_height", 0.0)), float(getattr(wheel, "void_ratio", 0.0))
