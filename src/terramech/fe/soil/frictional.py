"""Frictional rigid-wheel indentation to s/d = 0.1 by the large-deformation MPM (design note soil case 5, issue 6).

The felupe model (small strain) is usable on the frictional soil only to s/d ≈ 0.045 (docs/fe-soil.md); the
curve to s/d = 0.1 is computed with the plane-strain material point method of :mod:`terramech.fe.roll`
(validated against felupe on the cohesive soil).  This module holds

- :func:`mpm_soil` — the thesis's frictional soil (φ 45°, ψ 0, c/(ρgd) 1.25·10⁻², E/(ρgd) 10³) as an
  :class:`~terramech.fe.roll.material.MpmSoil`, with the Drucker-Prager cone of any
  :data:`terramech.soil.matching.MATCHES` match (the MPM itself builds its cone with the plane-strain match;
  another match is passed as the Mohr-Coulomb parameters whose plane-strain match *is* that cone);
- :class:`FrictionalIndentation` / :func:`run_frictional_indentation` — one curve, a pure function of a frozen
  input (a process pool can run several);
- :func:`linearity` — the thesis's "quasi-linear" trend as two numbers (R² of a straight line, slope ratio of
  the two halves);
- :class:`FrictionalIndentation3D` / :func:`run_frictional_indentation_3d` — the same curve for the thesis's 3D
  wheel of width b (quarter model of :func:`terramech.fe.roll.cases3d.run_indentation_3d`), where the 3D model
  builds the Drucker-Prager cone of any match itself (docs/fe_roll_3d.md, "Frictional indentation in 3D"), with
  the push-and-hold staircase (``stops``; docs/fe_roll_3d.md, "Push-and-hold staircase (session 8)").

Plane-strain forces are per metre of width, so ``Q/(ρ·g·b·d²) = Q'/(ρ·g·d²)``; the 3D forces are those of the
whole wheel of width b.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from ...errors import ParameterError, check_range
from ...soil.matching import MATCHES, dp_to_mc, mc_to_dp

__all__ = ["FrictionalIndentation", "FrictionalIndentation3D", "FrictionalIndentationResult",
           "FrictionalIndentationResult3D", "Linearity", "linearity", "mpm_soil", "run_frictional_indentation",
           "run_frictional_indentation_3d", "soil_summary", "window_means"]

#: The thesis's frictional indentation soil (thesis §3.3, Fig 3.9; design note case 5).
FRICTION_ANGLE = math.radians(45.0)
COHESION_RATIO = 1.25e-2


def mpm_soil(model: str = "mohr-coulomb", match: str = "plane_strain", cohesion_ratio: float = COHESION_RATIO,
             friction_angle: float = FRICTION_ANGLE, dilation_angle: float = 0.0, diameter: float = 0.53,
             stiffness_ratio: float = 1e3):
    """The MPM soil of the frictional indentation with the Drucker-Prager cone of ``match``.

    Parameters
    ----------
    model : str
        ``"mohr-coulomb"`` or ``"drucker-prager"``.
    match : str
        MC → DP match of the DP cone (:data:`terramech.soil.matching.MATCHES`; ignored for Mohr-Coulomb).
        ``"plane_strain"`` is the MPM's own (with ψ = 0: tanβ = √3 sinφ, d = √3 c cosφ, the same plane-strain
        collapse stress as MC); ``"thesis"`` is thesis Eq 3.12–3.13 (tanβ = 2 sinφ, d = 2 c cosφ).
    cohesion_ratio : float
        c/(ρ·g·d) [-] (thesis: 1.25·10⁻²).
    friction_angle, dilation_angle : float
        Mohr-Coulomb φ and ψ [rad] (thesis: 45°, 0).
    diameter : float
        Wheel diameter d [m] (0.53 m).
    stiffness_ratio : float
        E/(ρ·g·d) [-] (thesis: 10³).

    Returns
    -------
    MpmSoil
        For DP with ``match != "plane_strain"``: the soil whose plane-strain DP cone (what the MPM builds) is
        ``mc_to_dp(c, φ, match, ψ)``, i.e. the (c*, φ*, ψ*) of ``dp_to_mc(β, d, "plane_strain", ψ_DP)``.  For the
        thesis match at φ = 45°, ψ = 0: φ* = 54.7°, c* = 1.41·c (docs/fe-soil.md).
    """
    from ..roll.cases import thesis_soil

    if model not in ("mohr-coulomb", "drucker-prager"):
        raise ParameterError("model", model, "'mohr-coulomb' or 'drucker-prager'", "mpm_soil")
    if match not in MATCHES:
        raise ParameterError("match", match, "one of " + ", ".join(map(repr, MATCHES)), "mpm_soil")
    soil = thesis_soil(cohesion_ratio, friction_angle, dilation_angle, diameter=diameter,
                       stiffness_ratio=stiffness_ratio, model=model)
    if model == "mohr-coulomb" or match == "plane_strain":
        return soil
    dp = mc_to_dp(soil.cohesion, friction_angle, match,
                  dilation_angle=None if match.startswith("plane_strain_") else dilation_angle)
    try:
        mc = dp_to_mc(dp.beta, dp.d, "plane_strain", dilation_angle=dp.dilation_angle)
    except ParameterError:
        raise ParameterError("match", match, f"a match whose cone the plane-strain MPM can build: {match!r} gives "
                             f"tanβ = {math.tan(dp.beta):.4g} at φ = {math.degrees(friction_angle):g} deg, above "
                             "the plane-strain match's limit (tanβ < √3 at ψ = 0)", "mpm_soil") from None
    return replace(soil, cohesion=mc.cohesion, friction_angle=mc.friction_angle, dilation_angle=mc.dilation_angle)


def soil_summary(soil) -> dict:
    """The soil actually run, JSON-ready: ``model``, ``cohesion_pa`` [Pa], ``friction_angle_deg`` and
    ``dilation_angle_deg`` [deg] of an :class:`~terramech.fe.roll.material.MpmSoil` (for a non-plane-strain DP
    match, the equivalent Mohr-Coulomb parameters of :func:`mpm_soil`)."""
    return {"model": soil.model, "cohesion_pa": soil.cohesion,
            "friction_angle_deg": math.degrees(soil.friction_angle),
            "dilation_angle_deg": math.degrees(soil.dilation_angle)}


@dataclass(frozen=True)
class Linearity:
    """How straight a load–sinkage curve is (thesis §3.3: frictional "quasi-linear", cohesive "the rate of
    increase gradually decreases").

    Attributes
    ----------
    r_squared : float
        Coefficient of determination [-] of the least-squares line Q = a + k·s over the records in the window.
    slope_ratio : float
        Secant slope of the second half of the window ÷ that of the first half [-]:
        ``(Q(s1) − Q(sm)) / (Q(sm) − Q(s0))`` with sm the midpoint, Q interpolated from the records (and
        Q(0) = 0).  1 for a straight line; < 1 for a falling slope (cohesive soil), > 1 for a rising one.
    """

    r_squared: float
    slope_ratio: float


def linearity(sinkage_ratio, load_ratio, low: float = 0.0, high: float = 0.1) -> Linearity:
    """:class:`Linearity` of a curve over the sinkage window [low, high] (s/d, [-]).

    Parameters
    ----------
    sinkage_ratio, load_ratio : array_like
        s/d [-] (ascending) and Q/(ρ·g·b·d²) [-] of the records.
    low, high : float
        The window [-]; ``0 <= low < high <= the last record``.
    """
    s = np.asarray(sinkage_ratio, dtype=float)
    q = np.asarray(load_ratio, dtype=float)
    if s.shape != q.shape or s.ndim != 1 or s.size < 3:
        raise ParameterError("sinkage_ratio/load_ratio", (s.shape, q.shape), "two 1-D arrays of equal length >= 3",
                             "linearity")
    if not 0.0 <= low < high <= float(s.max()) * (1.0 + 1e-9):
        raise ParameterError("window", (low, high), f"0 <= low < high <= the last record ({s.max():.4g})",
                             "linearity")
    inside = (s >= low - 1e-12) & (s <= high + 1e-12)
    if inside.sum() < 3:
        raise ParameterError("window", (low, high), "a window holding at least 3 records", "linearity")
    k, a = np.polyfit(s[inside], q[inside], 1)
    resid = q[inside] - (a + k * s[inside])
    total = np.sum((q[inside] - q[inside].mean()) ** 2)
    r2 = 1.0 - float(np.sum(resid**2) / total) if total > 0 else 1.0
    mid = 0.5 * (low + high)
    q0, qm, q1 = np.interp([low, mid, high], np.r_[0.0, s], np.r_[0.0, q])
    if qm <= q0:
        raise ParameterError("load_ratio", (q0, qm), "a load rising over the first half of the window", "linearity")
    return Linearity(r2, float((q1 - qm) / (qm - q0)))


def _check_push(case, ctx: str) -> None:
    """The push controls shared by the 2D and 3D inputs: speed > 0 [m/s], 0 < s/d ≤ 0.5, at least 3 records."""
    check_range("speed", case.speed, 0.0, None, low_inclusive=False, unit="m/s", context=ctx)
    check_range("max_sinkage_ratio", case.max_sinkage_ratio, 0.0, 0.5, low_inclusive=False, context=ctx)
    check_range("records", case.records, 3, None, context=ctx)


@dataclass(frozen=True)
class FrictionalIndentation:
    """Input of one frictional MPM indentation curve (SI units; the soil in the thesis's groups).

    Parameters
    ----------
    model : str
        ``"mohr-coulomb"`` or ``"drucker-prager"``.
    match : str
        Drucker-Prager match (:func:`mpm_soil`): ``"plane_strain"`` (default) or ``"thesis"`` (or another of
        :data:`~terramech.soil.matching.MATCHES`).
    cells_per_diameter : int
        Grid resolution h = d/N (12, 16, 24 measured; docs/fe_roll.md).
    speed : float
        Wheel speed [m/s] (0.05: the MPM indentation default).
    max_sinkage_ratio : float
        Final s/d [-].
    records : int
        Records over the push (each the mean contact force over its interval).
    cohesion_ratio, friction_angle, dilation_angle, diameter : float
        c/(ρgd) [-], φ, ψ [rad], d [m] (thesis: 1.25·10⁻², 45°, 0, 0.53 m).
    friction : float
        Wheel–soil Coulomb friction [-] (thesis 0.5).
    length, depth : float
        Soil block [m] (1.6 m × 0.5 m, the :class:`~terramech.fe.roll.cases.IndentationCase` default).  It
        confines the φ = 45° mechanism: a 3.2 m × 1.0 m block gives a 28–30 % lower DP curve
        (docs/fe_roll.md, "Frictional indentation to s/d 0.1").
    smoothing : str
        Volumetric strain smoothing of the MPM (:class:`~terramech.fe.roll.mpm.Controls`; default
        ``"block-elastic"``, the validated one; others for diagnosis).
    """

    model: str = "mohr-coulomb"
    match: str = "plane_strain"
    cells_per_diameter: int = 12
    speed: float = 0.05
    max_sinkage_ratio: float = 0.1
    records: int = 40
    cohesion_ratio: float = COHESION_RATIO
    friction_angle: float = FRICTION_ANGLE
    dilation_angle: float = 0.0
    diameter: float = 0.53
    friction: float = 0.5
    length: float = 1.6
    depth: float = 0.5
    smoothing: str = "block-elastic"

    def __post_init__(self) -> None:
        ctx = "FrictionalIndentation"
        check_range("cells_per_diameter", self.cells_per_diameter, 4, 64, high_inclusive=True, context=ctx)
        _check_push(self, ctx)
        from ..roll.kernels import SMOOTHING_CODES

        if self.smoothing not in SMOOTHING_CODES:
            raise ParameterError("smoothing", self.smoothing, "one of " + ", ".join(map(repr, SMOOTHING_CODES)), ctx)
        mpm_soil(self.model, self.match, self.cohesion_ratio, self.friction_angle, self.dilation_angle,
                 self.diameter)  # validates the soil


@dataclass(frozen=True)
class FrictionalIndentationResult:
    """One frictional curve: ``sinkage_ratio`` s/d [-], ``load_ratio`` Q/(ρgbd²) [-], ``kinetic_energy`` of
    the soil [J/m] at each record, ``linearity`` over
    s/d 0–``max_sinkage_ratio``, ``n_particles``, ``n_steps``, ``wall_time`` and ``cpu_time`` [s] (process time
    of this call), ``load_average`` (1-min, before and after), ``soil`` (the MPM soil's c [Pa], φ, ψ [rad] and
    model actually run), ``case`` (the input)."""

    sinkage_ratio: np.ndarray
    load_ratio: np.ndarray
    kinetic_energy: np.ndarray
    linearity: Linearity
    n_particles: int
    n_steps: int
    wall_time: float
    cpu_time: float
    load_average: tuple[float, float]
    soil: dict
    case: FrictionalIndentation

    def to_dict(self) -> dict:
        """A JSON-ready summary (the curve rounded to 4 decimals)."""
        return {"case": asdict(self.case), "soil": self.soil,
                "sinkage_ratio": [round(float(v), 5) for v in self.sinkage_ratio],
                "load_ratio": [round(float(v), 4) for v in self.load_ratio],
                "kinetic_energy_j_per_m": [float(f"{v:.3e}") for v in self.kinetic_energy],
                "r_squared": self.linearity.r_squared, "slope_ratio": self.linearity.slope_ratio,
                "n_particles": self.n_particles, "n_steps": self.n_steps, "wall_s": round(self.wall_time, 1),
                "cpu_s": round(self.cpu_time, 1), "load_average": self.load_average}


def run_frictional_indentation(case: FrictionalIndentation, progress=None) -> FrictionalIndentationResult:
    """Press the rigid wheel into the frictional soil with the MPM and return the Q/(ρgbd²)–s/d curve.

    The numerical controls are the :class:`~terramech.fe.roll.cases.IndentationCase` defaults (FLIP 0.95, local
    damping 0.05, no mass scaling, block-elastic smoothing), the set validated against felupe on the cohesive
    soil (docs/fe_roll.md, "Indentation against felupe").  What was measured with it — grids 12/16/24 cells/d,
    speed, smoothing, block size, felupe, MC/DP under both matches — is in docs/fe_roll.md, "Frictional
    indentation to s/d 0.1": the curves are quasi-linear to s/d 0.08 on every grid, the weaker laws (MC, DP of
    the plane-strain match) are not grid-converged beyond s/d ≈ 0.07 on the default block, and the default
    1.6 m × 0.5 m block confines the φ = 45° mechanism (about 30 % on the DP curve).

    Parameters
    ----------
    case : FrictionalIndentation
        The input.
    progress : callable, optional
        Called with the fraction done (0…1).

    Returns
    -------
    FrictionalIndentationResult
    """
    from ..roll.cases import INDENTATION_CONTROLS, IndentationCase, WheelGeometry, run_indentation

    soil = mpm_soil(case.model, case.match, case.cohesion_ratio, case.friction_angle, case.dilation_angle,
                    case.diameter)
    controls = replace(INDENTATION_CONTROLS, smoothing=case.smoothing)
    load0 = os.getloadavg()[0]
    cpu0 = time.process_time()
    res = run_indentation(IndentationCase(wheel=WheelGeometry(case.diameter), soil=soil,
                                          cells_per_diameter=case.cells_per_diameter, length=case.length,
                                          depth=case.depth, max_sinkage_ratio=case.max_sinkage_ratio,
                                          speed=case.speed, friction=case.friction, records=case.records,
                                          controls=controls),
                          progress=progress)
    cpu = time.process_time() - cpu0
    lin = linearity(res.sinkage_ratio, res.load_ratio, 0.0,
                    min(case.max_sinkage_ratio, float(res.sinkage_ratio[-1])))
    return FrictionalIndentationResult(res.sinkage_ratio, res.load_ratio, res.kinetic_energy, lin,
                                       res.n_particles, res.n_steps,
                                       res.wall_time, cpu, (load0, os.getloadavg()[0]), soil_summary(soil), case)


# ----------------------------------------------------------------------------------------------------------------
# 3D: the thesis's wheel of width b (quarter model)
# ----------------------------------------------------------------------------------------------------------------
#: The sinkage windows [s/d] of the MC/DP comparison (docs/fe_roll.md and docs/fe_roll_3d.md).
WINDOWS = ((0.0, 0.02), (0.01, 0.04), (0.05, 0.1))


def window_means(sinkage_ratio, load_ratio, windows=WINDOWS) -> dict[str, float]:
    """Mean Q/(ρgbd²) [-] of a curve over each s/d window (:func:`terramech.fe.roll.cases.window_mean`: linear
    interpolation from Q(0) = 0), keyed ``"low-high"``.  Windows reaching past the last record (by more than
    0.1 %, the record spacing's rounding) are left out; the others end at most at the last record."""
    from ..roll.cases import window_mean

    s = np.asarray(sinkage_ratio, dtype=float)
    end = float(s.max())
    return {f"{lo:g}-{hi:g}": window_mean(s, load_ratio, lo, min(hi, end)) for lo, hi in windows
            if hi <= end * 1.001}


@dataclass(frozen=True)
class FrictionalIndentation3D:
    """Input of one frictional 3D MPM indentation curve: the thesis's wheel of width b (thesis §3.3, Fig 3.9).

    Quarter model (:class:`terramech.fe.roll.cases3d.IndentationCase3D`): the axle plane x = 0 and the mid-plane
    z = 0 are symmetry planes; the soil is ``half_length`` × ``depth`` × ``half_width`` [m].

    Parameters
    ----------
    model : str
        ``"mohr-coulomb"`` or ``"drucker-prager"``.
    match : str
        Drucker-Prager match (:func:`terramech.fe.roll.material3d.material_vector_3d`, any of
        :data:`~terramech.soil.matching.MATCHES`): ``"thesis"`` (default; thesis Eq 3.12–3.13, tanβ = 2 sinφ,
        d = 2c cosφ: in triaxial compression the MC of φ = 34.9° at φ = 45°) or ``"plane_strain"``.  Ignored for
        Mohr-Coulomb.
    cells_per_diameter : int
        h = d/N along x and y.
    lateral_refinement : int
        z spacing h/k (k = 2: b/2 = 0.08 m is 2.4 cells at 8 cells/d).
    speed, max_sinkage_ratio, records : float, float, int
        Push speed [m/s], final s/d [-], records over the push.
    cohesion_ratio, friction_angle, dilation_angle, diameter, stiffness_ratio : float
        c/(ρgd) [-], φ, ψ [rad], d [m], E/(ρgd) [-] (thesis: 1.25·10⁻², 45°, 0, 0.53 m, 10³).
    width, fillet_ratio : float
        Wheel width b [m] (0.16: b/d = 0.3) and edge-fillet radius / d [-].
    friction : float
        Wheel–soil Coulomb friction [-] (0.5).
    half_length, depth, half_width : float
        Soil block of the quarter model [m] (each rounded to whole cells).
    smoothing : str
        Volumetric smoothing (``"block-elastic"``, taken as ``"block"`` in 3D for ψ = 0; or any of
        :data:`terramech.fe.roll.kernels3d.SMOOTHING_CODES_3D`: ``"block"``, ``"block-xy"``, ``"block-cell"``,
        ``"cell"``, ``"nodal"``, ``"linear"``, ``"coarse"``, ``"none"``; what each does to the held and the
        cohesive load: docs/fe_roll_3d.md, "The lock–creep trade-off of the 3D smoothings").  The other controls are :data:`terramech.fe.roll.cases.INDENTATION_CONTROLS`
        (FLIP 0.95, damping 0.05, no mass scaling), those the plane-strain frictional runs use, with
    cfl, flip : float
        Courant number (Δt = cfl·min(h, h_z)/c_p) and FLIP fraction [-] (defaults: those of
        ``INDENTATION_CONTROLS``, 0.3 and 0.95; others for diagnosis: the PIC part is a viscosity that acts every
        step, so a smaller Δt — a finer h_z — makes it larger, docs/fe_roll_3d.md).
    transfer : str
        Grid → particle transfer (:class:`terramech.fe.roll.mpm.Controls`): ``"flip"`` (default, the ``flip``
        blend) or ``"apic"`` (affine PIC; ``flip`` is then unused), docs/fe_roll_3d.md "Affine transfer (APIC)
        in 3D".
    cell_weight : float
        Weight w [-] of the cell mean in ``smoothing="block-cell"`` (0 < w ≤ 1; :class:`~terramech.fe.roll.mpm.
        Controls`); 0 with the other smoothings.
    hold_time : float
        Without ``stops``: after the push, hold the wheel still this long [s] (0: no hold); the result's ``hold``
        then has the load while held (:class:`terramech.fe.roll.cases3d.IndentationCase3D`).  With ``stops``:
        the longest hold at each stop [s].
    stops : tuple of float
        Push-and-hold staircase (docs/fe_roll_3d.md, "Push-and-hold staircase (session 8)"): the sinkage ratios
        s/d [-] (strictly increasing, in (0, ``max_sinkage_ratio``]) at which the wheel stops and is held until
        the load levels off or ``hold_time`` has passed, then pushed on (:class:`~terramech.fe.roll.cases3d.
        IndentationCase3D`).  Empty (default): one push, with the single hold above.
    level_window, level_tolerance : float
        The level-off test of each hold: the mean load of the records in the last ``level_window`` [s] differs
        from that of the window before by less than ``level_tolerance`` [-] (relative).  Tolerance 0 (default):
        every hold lasts ``hold_time``.  ``level_window`` also sets the held load (the mean over the last window).
    """

    model: str = "mohr-coulomb"
    match: str = "thesis"
    cells_per_diameter: int = 8
    lateral_refinement: int = 2
    speed: float = 0.05
    max_sinkage_ratio: float = 0.1
    records: int = 40
    cohesion_ratio: float = COHESION_RATIO
    friction_angle: float = FRICTION_ANGLE
    dilation_angle: float = 0.0
    diameter: float = 0.53
    stiffness_ratio: float = 1e3
    width: float = 0.16
    fillet_ratio: float = 0.05
    friction: float = 0.5
    half_length: float = 1.06
    depth: float = 0.53
    half_width: float = 0.53
    smoothing: str = "block-elastic"
    cfl: float = 0.3
    flip: float = 0.95
    transfer: str = "flip"
    hold_time: float = 0.0
    stops: tuple = ()
    cell_weight: float = 0.0
    level_window: float = 0.1
    level_tolerance: float = 0.0

    def __post_init__(self) -> None:
        ctx = "FrictionalIndentation3D"
        from ..roll.cases3d import check_staircase
        from ..roll.mpm import TRANSFERS, Controls

        if self.transfer not in TRANSFERS:
            raise ParameterError("transfer", self.transfer, " or ".join(map(repr, TRANSFERS)), ctx)
        Controls(smoothing=self.smoothing, cell_weight=self.cell_weight)  # checks the name and the weight
        check_range("cells_per_diameter", self.cells_per_diameter, 2, 32, high_inclusive=True, context=ctx)
        check_range("lateral_refinement", self.lateral_refinement, 1, 4, high_inclusive=True, context=ctx)
        _check_push(self, ctx)
        object.__setattr__(self, "stops", check_staircase(self.stops, self.max_sinkage_ratio, self.hold_time,
                                                          self.level_window, self.level_tolerance, ctx))
        if self.match not in MATCHES:
            raise ParameterError("match", self.match, "one of " + ", ".join(map(repr, MATCHES)), ctx)
        for name in ("half_length", "depth"):
            check_range(name, getattr(self, name), 0.5 * self.diameter, None, unit="m", context=ctx)
        check_range("half_width", self.half_width, 0.5 * self.width + 0.5 * self.diameter, None, unit="m",
                    context=ctx)
        self.wheel  # validates width and fillet
        self.soil  # validates the soil and the model

    @property
    def wheel(self):
        """The :class:`~terramech.fe.roll.cases3d.WheelGeometry3D`."""
        from ..roll.cases3d import WheelGeometry3D

        return WheelGeometry3D(self.diameter, self.width, self.fillet_ratio)

    def indentation_case(self):
        """The :class:`~terramech.fe.roll.cases3d.IndentationCase3D` this input runs: its soil, wheel, grid and
        protocol, with :data:`~terramech.fe.roll.cases.INDENTATION_CONTROLS` given this input's smoothing, cell
        weight, Courant number, FLIP fraction and transfer."""
        from ..roll.cases import INDENTATION_CONTROLS
        from ..roll.cases3d import IndentationCase3D

        controls = replace(INDENTATION_CONTROLS, smoothing=self.smoothing, cfl=self.cfl, flip=self.flip,
                           transfer=self.transfer, cell_weight=self.cell_weight)
        return IndentationCase3D(wheel=self.wheel, soil=self.soil, dp_match=self.match,
                                 cells_per_diameter=self.cells_per_diameter,
                                 lateral_refinement=self.lateral_refinement, half_length=self.half_length,
                                 depth=self.depth, half_width=self.half_width,
                                 max_sinkage_ratio=self.max_sinkage_ratio, speed=self.speed, friction=self.friction,
                                 controls=controls, records=self.records, hold_time=self.hold_time, stops=self.stops,
                                 level_window=self.level_window, level_tolerance=self.level_tolerance)

    @property
    def soil(self):
        """The Mohr-Coulomb soil (c, φ, ψ as given) with the yield criterion ``model``; the 3D model builds the
        DP cone of ``match`` from it."""
        return mpm_soil(self.model, "plane_strain", self.cohesion_ratio, self.friction_angle, self.dilation_angle,
                        self.diameter, self.stiffness_ratio)

    def soil_summary(self) -> dict:
        """:func:`soil_summary` plus, for Drucker-Prager, the match, tanβ, d [Pa] and the Mohr-Coulomb φ [deg] and
        c [Pa] whose triaxial-compression cone (tanβ = 6 sinφ/(3 − sinφ)) it is (for the thesis match at φ = 45°:
        φ = 34.9°, docs/fe-soil.md)."""
        soil = self.soil
        out = soil_summary(soil)
        if soil.model == "drucker-prager":
            dp = mc_to_dp(soil.cohesion, soil.friction_angle, self.match, dilation_angle=soil.dilation_angle)
            tc = dp_to_mc(dp.beta, dp.d, "triaxial_compression")
            out.update(dp_match=self.match, tan_beta=math.tan(dp.beta), d_pa=dp.d,
                       triaxial_compression_phi_deg=math.degrees(tc.friction_angle),
                       triaxial_compression_cohesion_pa=tc.cohesion)
        return out


@dataclass(frozen=True)
class FrictionalIndentationResult3D:
    """One frictional 3D curve: ``sinkage_ratio`` s/d [-], ``load_ratio`` Q/(ρgbd²) [-] of the whole wheel,
    ``linearity`` over s/d 0–``max_sinkage_ratio``, ``window_means`` (:data:`WINDOWS`), ``n_particles``,
    ``n_steps``, ``wall_time`` / ``cpu_time`` [s], ``load_average`` (1-min, before and after), ``cell`` (h, h_z)
    [m], ``extent`` (:func:`terramech.fe.roll.cases3d.mechanism_extent`), ``soil``
    (:meth:`FrictionalIndentation3D.soil_summary`), ``case``; the curve, window means and linearity are those
    of the push (every record while the wheel moves), and ``hold`` (with ``case.hold_time`` > 0, else empty)
    has the held wheel's records: ``time_s`` from the start of their hold [s] (without stops: from the push's
    end), ``load_ratio`` [-], the soil's ``kinetic_energy_j`` (quarter model) [J] and ``stop`` (the index of
    their stop).  ``stops``: the :class:`~terramech.fe.roll.cases3d.HoldStop` of each hold (the staircase);
    ``history``: every record in time order (``time_s``, ``sinkage_ratio``, ``load_ratio``,
    ``kinetic_energy_j``, ``stop``: −1 while pushed)."""

    sinkage_ratio: np.ndarray
    load_ratio: np.ndarray
    linearity: Linearity
    window_means: dict
    n_particles: int
    n_steps: int
    wall_time: float
    cpu_time: float
    load_average: tuple[float, float]
    cell: tuple[float, float]
    extent: dict
    soil: dict
    case: FrictionalIndentation3D
    hold: dict = field(default_factory=dict)
    stops: tuple = ()
    history: dict = field(default_factory=dict)

    def held_curve(self) -> tuple[np.ndarray, np.ndarray]:
        """The staircase's held points: s/d [-] and the held Q/(ρgbd²) [-] of each stop."""
        return (np.array([st.sinkage_ratio for st in self.stops]),
                np.array([st.held_load_ratio for st in self.stops]))

    def held_linearity(self) -> Linearity | None:
        """:func:`linearity` of the held points with Q(0) = 0 over s/d 0 … the last stop (None with fewer than 3
        stops, or when the held load does not rise over the first half)."""
        s, q = self.held_curve()
        if s.size < 3:
            return None
        try:
            return linearity(s, q, 0.0, float(s[-1]))
        except ParameterError:
            return None

    def to_dict(self) -> dict:
        """A JSON-ready summary (the curve rounded to 4 decimals; with stops, ``stops``, the held points'
        ``held_r_squared`` / ``held_slope_ratio`` and the full ``history``)."""
        return {"case": asdict(self.case), "soil": self.soil,
                "sinkage_ratio": [round(float(v), 5) for v in self.sinkage_ratio],
                "load_ratio": [round(float(v), 4) for v in self.load_ratio],
                "window_means": {k: round(m, 4) for k, m in self.window_means.items()},
                "r_squared": self.linearity.r_squared, "slope_ratio": self.linearity.slope_ratio,
                "n_particles": self.n_particles, "n_steps": self.n_steps, "cell_m": list(self.cell),
                "wall_s": round(self.wall_time, 1), "cpu_s": round(self.cpu_time, 1),
                "load_average": self.load_average, "extent": self.extent,
                **({"hold": {"time_s": [round(float(v), 6) for v in self.hold["time_s"]],
                             "load_ratio": [round(float(v), 4) for v in self.hold["load_ratio"]],
                             "kinetic_energy_j": [float(f"{v:.4g}") for v in self.hold["kinetic_energy_j"]]}}
                   if self.hold else {}),
                **(self._staircase_dict() if self.case.stops else {})}

    def _staircase_dict(self) -> dict:
        lin = self.held_linearity()
        h = self.history
        return {"stops": [st.to_dict() for st in self.stops],
                "held_r_squared": None if lin is None else lin.r_squared,
                "held_slope_ratio": None if lin is None else lin.slope_ratio,
                "history": {"time_s": [round(float(v), 6) for v in h["time_s"]],
                            "sinkage_ratio": [round(float(v), 6) for v in h["sinkage_ratio"]],
                            "load_ratio": [round(float(v), 4) for v in h["load_ratio"]],
                            "kinetic_energy_j": [float(f"{v:.4g}") for v in h["kinetic_energy_j"]],
                            "stop": [int(v) for v in h["stop"]]}}


def run_frictional_indentation_3d(case: FrictionalIndentation3D, progress=None) -> FrictionalIndentationResult3D:
    """Press the 3D wheel of width b into the frictional soil with the 3D MPM and return Q/(ρgbd²)–s/d.

    Controls: :data:`~terramech.fe.roll.cases.INDENTATION_CONTROLS` (FLIP 0.95, damping 0.05, no mass scaling)
    with ``case.smoothing``.  What was measured with it (block sizes, grids 8/12 cells/d, MC against DP of both
    matches, against plane strain and the Vesić/De Beer estimate): docs/fe_roll_3d.md, "Frictional indentation
    in 3D (MC against DP, thesis match)".

    Parameters
    ----------
    case : FrictionalIndentation3D
        The input.
    progress : callable, optional
        Called with the fraction done (0…1).

    Returns
    -------
    FrictionalIndentationResult3D
    """
    from ..roll.cases3d import run_indentation_3d

    load0 = os.getloadavg()[0]
    res = run_indentation_3d(case.indentation_case(), progress=progress)
    idx = res.stop_index
    held = idx >= 0
    s, q = res.sinkage_ratio[~held], res.load_ratio[~held]
    end = min(case.max_sinkage_ratio, float(s[-1]))
    lin = linearity(s, q, 0.0, end)
    hold = {}
    if np.any(held):
        starts = np.array([st.start_time for st in res.stops])
        hold = {"time_s": res.time[held] - starts[idx[held]], "load_ratio": res.load_ratio[held],
                "kinetic_energy_j": res.kinetic_energy[held], "stop": idx[held]}
    history = {"time_s": res.time, "sinkage_ratio": res.sinkage_ratio, "load_ratio": res.load_ratio,
               "kinetic_energy_j": res.kinetic_energy, "stop": idx}
    return FrictionalIndentationResult3D(s, q, lin, window_means(s, q), res.n_particles, res.n_steps,
                                         res.wall_time, res.cpu_time, (load0, os.getloadavg()[0]), res.cell,
                                         res.extent, case.soil_summary(), case, hold, res.stops, history)
