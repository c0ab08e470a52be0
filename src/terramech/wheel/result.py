"""The result of :func:`terramech.solve`: named arrays, the options used, and on request the stresses."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields
from typing import Any

import numpy as np

from ..errors import ParameterError


@dataclass(frozen=True)
class SolveOptions:
    """The model options of one solve (design note §5), as resolved by :func:`terramech.solve`.

    Attributes
    ----------
    pressure_law : str
        ``"lsa"``, ``"bekker"`` or ``"reece"``.
    plate : str
        Plate given to the pressure law: ``"segment"`` (B = segment length, thesis), ``"patch"`` (B × L = contact
        patch) or ``"width"`` (B = wheel width: Bekker/Wong–Reece classical).
    segments : int
        Number of segments N over each integration range.
    a0, a1, kr : float
        θM = (a0 + a1·i)·θ0 and θr = −acos(1 − kr·z/R) (thesis Eq 6.8).
    vertical_balance : str
        ``"thesis"`` (dynamic sinkage from Lyasko's Eq 6.6, Fz reported, not re-balanced) or ``"enforce"`` (the
        dynamic sinkage is solved so that Fz = W at every operating point).
    rubber_friction : bool
        Whether rubber surfaces limit the shear to μ·σ (thesis §6.3).
    void_geometry : str
        ``"envelope"`` or ``"inner"`` (treaded wheels, :mod:`terramech.wheel.treads`).
    lsa_a0 : float
        The LSA law's finite-layer constant A0.
    tolerance : float
        Relative tolerance of the vertical balance |Fz − W| / W.
    """

    pressure_law: str = "lsa"
    plate: str = "segment"
    segments: int = 1000
    a0: float = 0.4
    a1: float = 0.2
    kr: float = 0.2
    vertical_balance: str = "thesis"
    rubber_friction: bool = True
    void_geometry: str = "envelope"
    lsa_a0: float = 1.0
    tolerance: float = 1e-10

    def to_dict(self) -> dict[str, Any]:
        """Plain data (for JSON and CSV headers)."""
        return asdict(self)


@dataclass(frozen=True)
class StressDistribution:
    """Stresses along the contact of one surface, arrays of shape (*operating points, N).

    Attributes
    ----------
    theta : ndarray
        Segment mid angles [rad].
    normal_stress : ndarray
        Radial normal stress σ [Pa].
    shear_stress : ndarray
        Longitudinal shear stress τx [Pa].
    lateral_shear_stress : ndarray
        Lateral shear stress τy [Pa].
    """

    theta: np.ndarray
    normal_stress: np.ndarray
    shear_stress: np.ndarray
    lateral_shear_stress: np.ndarray


#: Result arrays and their column names (with units) in tables, CSV and JSON.
COLUMNS = {
    "slip": "slip",
    "slip_angle": "slip_angle_deg",
    "drawbar_pull": "drawbar_pull_N",
    "thrust": "thrust_N",
    "compaction_resistance": "compaction_resistance_N",
    "torque": "torque_Nm",
    "vertical_force": "vertical_force_N",
    "lateral_force": "lateral_force_N",
    "lateral_force_soil": "lateral_force_soil_N",
    "lateral_force_bulldozing": "lateral_force_bulldozing_N",
    "dynamic_sinkage": "sinkage_m",
    "entry_angle": "entry_angle_deg",
    "exit_angle": "exit_angle_deg",
    "max_stress_angle": "max_stress_angle_deg",
}
_DEGREES = {"slip_angle", "entry_angle", "exit_angle", "max_stress_angle"}


@dataclass(frozen=True)
class WheelResult:
    """Forces, sinkages and angles of a wheel at one or many operating points (SI units).

    All arrays have the broadcast shape of ``slip`` and ``slip_angle``.  Forces on the wheel (design note §1):
    drawbar pull positive forward, vertical force positive up, driving torque positive, lateral force along the
    axle towards positive slip angle.

    Attributes
    ----------
    slip, slip_angle : ndarray
        Slip ratio i [-] and slip angle α [rad].
    drawbar_pull, thrust, compaction_resistance : ndarray
        DP = thrust − compaction resistance [N] (thesis Eq 6.9).
    torque : ndarray
        Driving torque T [N·m].
    vertical_force : ndarray
        Fz [N] of the dynamic stress distribution (equals ``load`` only with ``vertical_balance="enforce"``).
    lateral_force, lateral_force_soil, lateral_force_bulldozing : ndarray
        Fy = F_ys + F_yb [N] (thesis Eq 6.10).
    static_sinkage : ndarray
        Static sinkage [m] under ``load`` (thesis Eq 6.4, 6.5; for a tyre, Eq 6.21); the same at every point of
        one solve (it does not depend on slip), an array so that multi-pass results can be stacked.
    dynamic_sinkage : ndarray
        Total (dynamic) sinkage [m] (thesis Eq 6.6, or solved under ``enforce``).
    entry_angle, exit_angle, max_stress_angle : ndarray
        θ0, θr, θM [rad] (thesis Eq 6.8) of the outer surface.
    voids_filled : ndarray of bool
        For treaded wheels, whether the voids reach the soil (dynamic sinkage > tread height); True otherwise.
    load : float or ndarray
        Vertical load W [N]: a float from :func:`~terramech.wheel.solve` and from a kernel batch whose points
        share one load; an array of the points' shape from a kernel batch (:mod:`terramech.wheel.kernel`) with
        different loads.
    static_vertical_force : ndarray
        Fz [N] of the static solution (equals ``load`` to the tolerance).
    substitute_radius : ndarray
        Radius of the rigid circle actually solved [m]: R, or R* for a pneumatic tyre (thesis Eq 6.19).
    tyre_deflection : float or ndarray
        δ = W/Cz [m] (0 for rigid wheels); like ``load``, a float where all points share it and an array of the
        points' shape where it differs between the points of a kernel batch (a tyre under different loads).
    options : SolveOptions
        The options used (which plate mode, law, …).
    wheel, soil : object
        The inputs.
    stresses : dict[str, StressDistribution] or None
        With ``stresses=True``: per surface (``"slick"``, or ``"blocks"`` and ``"voids"``) the distributions.
    """

    slip: np.ndarray
    slip_angle: np.ndarray
    drawbar_pull: np.ndarray
    thrust: np.ndarray
    compaction_resistance: np.ndarray
    torque: np.ndarray
    vertical_force: np.ndarray
    lateral_force: np.ndarray
    lateral_force_soil: np.ndarray
    lateral_force_bulldozing: np.ndarray
    dynamic_sinkage: np.ndarray
    entry_angle: np.ndarray
    exit_angle: np.ndarray
    max_stress_angle: np.ndarray
    voids_filled: np.ndarray
    static_sinkage: np.ndarray
    static_vertical_force: np.ndarray
    substitute_radius: np.ndarray
    load: float | np.ndarray
    tyre_deflection: float | np.ndarray
    options: SolveOptions
    wheel: Any = field(repr=False)
    soil: Any = field(repr=False)
    stresses: dict[str, StressDistribution] | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray):
                value.setflags(write=False)

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the operating-point arrays."""
        return self.slip.shape

    @property
    def size(self) -> int:
        """Number of operating points."""
        return int(self.slip.size)

    @property
    def residual_rut_depth(self) -> np.ndarray:
        """Rut depth left behind the wheel (1 − kr)·z_dynamic [m] (design note §8)."""
        return (1.0 - self.options.kr) * self.dynamic_sinkage

    def point(self, index: int | tuple[int, ...]) -> "WheelResult":
        """The result at one operating point (``index`` into the flattened or shaped arrays)."""
        flat = np.ravel_multi_index(index, self.shape) if isinstance(index, tuple) else int(index)
        if not -self.size <= flat < self.size:
            raise ParameterError("index", index, f"an operating point index below {self.size}")
        pick = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray) and value.shape == self.shape:
                pick[f.name] = np.array(value.reshape(-1)[flat])
        if self.stresses is not None:
            pick["stresses"] = {k: StressDistribution(*(np.array(a.reshape(-1, a.shape[-1])[flat]) for a in (
                d.theta, d.normal_stress, d.shear_stress, d.lateral_shear_stress))) for k, d in self.stresses.items()}
        return _replace(self, **pick)

    def columns(self) -> dict[str, np.ndarray]:
        """The result as flat table columns named with their units (``drawbar_pull_N``, ``sinkage_m``, …)."""
        out = {}
        for attr, name in COLUMNS.items():
            value = np.ravel(getattr(self, attr)).astype(float)
            out[name] = np.degrees(value) if attr in _DEGREES else value
        out["static_sinkage_m"] = np.ravel(self.static_sinkage).astype(float)
        return out


def _replace(result: WheelResult, **changes: Any) -> WheelResult:
    values = {f.name: getattr(result, f.name) for f in fields(result)}
    values.update(changes)
    return WheelResult(**values)


def stack_points(results: list[WheelResult]) -> WheelResult:
    """Join single-point results of the same wheel and load (e.g. per-slip rear wheels) into one result.

    The soils of the points (which differ between the points of a multi-pass rear wheel) are kept as a tuple in
    ``soil`` when they differ.  Stress distributions are dropped.
    """
    if not results:
        raise ParameterError("results", results, "at least one result")
    first = results[0]
    arrays = {}
    for f in fields(first):
        value = getattr(first, f.name)
        if isinstance(value, np.ndarray):
            arrays[f.name] = np.array([np.ravel(getattr(r, f.name))[0] for r in results])
    soils = tuple(r.soil for r in results)
    soil = first.soil if all(s == first.soil for s in soils) else soils
    return _replace(first, stresses=None, soil=soil, **arrays)
