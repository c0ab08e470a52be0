"""The MPM cases of the rolling-wheel workflow: frozen inputs → result objects, each a pure function.

Validation order of the design note ("Large deformation"): :func:`run_column` (elastic column under gravity, K0
stress state), :func:`run_punch` (Prandtl punch, plateau (2 + π)·c), :func:`run_indentation` (rigid wheel pressed
into the soil, design note soil case 5), then :func:`run_rolling` (design note soil case 6, thesis §3.4).

Plane strain throughout: forces are per metre of width.  The thesis's groups are formed with the per-width load,
``Q/(ρ·g·b·d²) = Q'/(ρ·g·d²)``, so a plane-strain result stands for a wheel of any width b: the width effect of
thesis Figs 3.12–3.13 (b/d) is a 3D effect and is not represented here.

Time scale: ``T* = d·√(ρ/E)`` (thesis §3.4: load ramp 180 T*, run 1180 T*).
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import asdict, dataclass, field
from typing import Callable

import numpy as np

from ...constants import GRAVITY
from ...errors import ConvergenceError, ParameterError, check_range
from .contact import ContactLaw
from .grid import Grid
from .kernels import SHAPE_BOX, SHAPE_CIRCLE
from .material import MpmSoil
from .mpm import Controls, MpmModel
from .wheel import RigidBody, ramp, step_on

Progress = Callable[[float], None]  # called with the fraction done, 0…1


def thesis_soil(cohesion_ratio: float = 1.25, friction_angle: float = 0.0, dilation_angle: float = 0.0,
                diameter: float = 0.53, density: float = 2000.0, stiffness_ratio: float = 1e3,
                poisson_ratio: float = 0.3, model: str = "drucker-prager") -> MpmSoil:
    """The thesis's dimensionless soil (§3.4): ``c/(ρ·g·d)``, φ, ψ [rad] and ``E/(ρ·g·d)`` (10³).

    ρ = 2000 kg/m³ makes the cohesive soil's c = 13 kPa, i.e. the Drucker-Prager "cohesion and shear stress
    limit" d = 2c = 26 kPa the thesis quotes (§3.4); ν = 0.3 (not given in the thesis).
    """
    rgd = density * GRAVITY * diameter
    return MpmSoil(density=density, youngs_modulus=stiffness_ratio * rgd, poisson_ratio=poisson_ratio,
                   cohesion=cohesion_ratio * rgd, friction_angle=friction_angle, dilation_angle=dilation_angle,
                   model=model)


#: Volumetric smoothing of the 2D rolling runs (:func:`rolling_controls`, ``terramech fe roll run`` / ``compare``):
#: block-elastic, except that a particle on the tension apex keeps its own volumetric rate (docs/fe_roll.md,
#: "Block-elastic at the apex").  The 3D model has no such scheme; its rolling runs map this name to
#: :data:`ROLLING_SMOOTHING_3D` (:func:`terramech.fe.roll.cases3d.run_rolling_3d`).
ROLLING_SMOOTHING = "block-elastic-apex"
#: Volumetric smoothing of the 3D rolling runs: ``"block-elastic"``, which the 3D model runs as the total-strain block
#: for ψ = 0 (no apex ratchet there) and refuses for a dilatant soil (:mod:`terramech.fe.roll.mpm3d`).
ROLLING_SMOOTHING_3D = "block-elastic"


def rolling_controls(mass_scaling: float = 10.0, smoothing: str = ROLLING_SMOOTHING) -> Controls:
    """Numerical controls of the rolling runs: local damping 0.05, ``mass_scaling`` (default 10), FLIP 0.95 and
    the volumetric ``smoothing`` (default :data:`ROLLING_SMOOTHING`, ``"block-elastic-apex"``).

    Why this smoothing (docs/fe_roll.md): the total-strain ``"block"`` made a φ = 45°, ψ = 10° soil heave without
    bound (dilation handed to the elastic particles of a block); ``"block-elastic"`` fixed that but ratchets at the
    tension apex (a particle that stays on the apex adds its block's mean volumetric rate to its own every step):
    on the frictional soil (φ = 45°, c/(ρgd) = 0.25) it sprayed particles behind the wheel at 16 and 24 cells per
    diameter and its F/Q 0.112 / 0.131 / 0.102 over 12 / 16 / 24 cells/d had no trend.  The apex variant is
    block-elastic everywhere but at the apex (identical for a soil without apex, e.g. the cohesive φ = 0 soil):
    no spray, F/Q 0.125 / 0.105 / 0.095, monotonic.

    Pure FLIP (the validation default, no numerical viscosity) is unstable over the ~10⁴-step rolling runs:
    the particle velocity noise grows (8 cells per diameter: the kinetic energy rose from 1 to 100 J/m and the
    run diverged at 7.9 s; FLIP 0.99 gave an inertia ratio of 0.014 and an erratic slip).  The 5 % PIC part
    damps it at the price of a numerical viscosity ∝ √mass_scaling; its share of the rolling resistance was
    measured by rerunning without mass scaling (docs/fe_roll.md).
    """
    return Controls(damping=0.05, mass_scaling=mass_scaling, flip=0.95, smoothing=smoothing)


def _loop(model: MpmModel, n_steps: int, record: Callable[[int], None], every: int,
          progress: Progress | None) -> None:
    for k in range(n_steps):
        model.step()
        if (k + 1) % every == 0 or (k + 1 == n_steps and n_steps % every):
            record(k + 1)
            if progress is not None:
                progress((k + 1) / n_steps)


# ----------------------------------------------------------------------------------------------------------------
# 1. elastic column under gravity
# ----------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ColumnCase:
    """Elastic soil column loaded by gravity from zero stress (ramped over ``ramp_periods`` wave periods).

    Parameters
    ----------
    depth, width, cell : float
        Column height, width and grid spacing [m].
    soil : MpmSoil
        Elastic soil.
    periods : float
        Run length in fundamental periods ``4·depth/c_p`` of the column.
    controls : Controls
        Numerical controls.
    """

    depth: float = 1.0
    width: float = 0.2
    cell: float = 0.05
    soil: MpmSoil = MpmSoil(density=2000.0, youngs_modulus=1e7, poisson_ratio=0.3, model="elastic")
    periods: float = 40.0
    ramp_periods: float = 5.0
    controls: Controls = Controls(damping=0.2)


@dataclass(frozen=True)
class ColumnResult:
    """Stresses of the settled column, per particle row (depth below the surface ascending).

    Attributes: ``depth_below_surface`` [m], ``sigma_yy`` and ``sigma_xx`` [Pa] (row means, tension positive),
    ``sigma_yy_exact`` = −ρ·g·z [Pa], ``k0_exact`` = ν/(1−ν), ``kinetic_energy`` [J/m] at the end,
    ``n_particles``, ``n_steps``, ``wall_time`` [s].
    """

    depth_below_surface: np.ndarray
    sigma_yy: np.ndarray
    sigma_xx: np.ndarray
    sigma_yy_exact: np.ndarray
    k0_exact: float
    kinetic_energy: float
    n_particles: int
    n_steps: int
    wall_time: float


def run_column(case: ColumnCase, progress: Progress | None = None) -> ColumnResult:
    """Load the column by gravity and return its stress profile (design note validation step 1)."""
    t0 = _time.perf_counter()
    grid = Grid(length=case.width, depth=case.depth, cell=case.cell, clearance=2 * case.cell)
    model = MpmModel(grid, case.soil, case.controls, initial_stress="zero")
    period = 4.0 * case.depth / model.wave_speed
    n_steps = int(math.ceil(case.periods * period / model.dt))
    t_ramp = case.ramp_periods * period
    grav = ramp(1.0, 0.0, t_ramp)

    for k in range(n_steps):
        model.gravity_factor = grav(model.time)
        model.step()
        if progress is not None and (k + 1) % 200 == 0:
            progress((k + 1) / n_steps)
    rows = np.unique(np.round(model.x0[:, 1], 10))
    z = case.depth - rows
    syy = np.array([model.sig[np.abs(model.x0[:, 1] - r) < 1e-9, 1].mean() for r in rows])
    sxx = np.array([model.sig[np.abs(model.x0[:, 1] - r) < 1e-9, 0].mean() for r in rows])
    order = np.argsort(z)
    return ColumnResult(z[order], syy[order], sxx[order], -case.soil.density * GRAVITY * z[order],
                        case.soil.k0, model.kinetic_energy, model.n_particles, n_steps,
                        _time.perf_counter() - t0)


# ----------------------------------------------------------------------------------------------------------------
# 2. Prandtl punch
# ----------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PunchCase:
    """Rigid rough strip footing pressed into weightless cohesive soil (half model, symmetry at x = 0).

    Parameters
    ----------
    half_width : float
        Footing half-width B/2 [m].
    cells_per_half_width : int
        Grid resolution: h = (B/2) / cells_per_half_width.
    soil : MpmSoil
        Soil (φ = 0 for the Prandtl check; Drucker-Prager matched in plane strain or Mohr-Coulomb).
    max_settlement_ratio : float
        Final settlement s/B [-].
    speed : float
        Footing speed [m/s].
    domain : tuple
        Soil block (length, depth) in footing widths B.
    friction : float
        Footing–soil Coulomb friction coefficient [-].
    controls : Controls
        Numerical controls (default pure FLIP, block smoothing: the constant-speed plateau).  The quasi-static
        protocol of docs/fe_roll.md ("Held punch") uses ``Controls(damping=0.05, flip=0.9, smoothing="cell")``
        with ``stop_time = 0.2`` and ``hold_time = 0.5``: the block smoothing creeps in yielded soil at rest.
    records : int
        Number of records over the push.
    hold_time : float
        Time [s] the footing is held at rest after the push (0: none); :attr:`PunchResult.held` is the load then.
    stop_time : float
        Duration [s] of the half-cosine deceleration at the end of the push (0: the abrupt stop); the final
        settlement is ``max_settlement_ratio`` either way.
    """

    half_width: float = 0.5
    cells_per_half_width: int = 10
    soil: MpmSoil = MpmSoil(density=2000.0, youngs_modulus=1e7, poisson_ratio=0.3, cohesion=1e4,
                            model="drucker-prager")
    max_settlement_ratio: float = 0.04
    speed: float = 0.05
    domain: tuple[float, float] = (2.0, 1.0)
    friction: float = 0.5
    controls: Controls = Controls(damping=0.05)
    records: int = 80
    hold_time: float = 0.0
    stop_time: float = 0.0

    def __post_init__(self) -> None:
        check_range("hold_time", self.hold_time, 0.0, None, unit="s", context="PunchCase")
        check_range("stop_time", self.stop_time, 0.0, None, unit="s", context="PunchCase")
        check_range("speed", self.speed, 0.0, None, low_inclusive=False, unit="m/s", context="PunchCase")
        if 0.5 * self.stop_time * self.speed >= self.max_settlement_ratio * 2.0 * self.half_width:
            limit = 4.0 * self.max_settlement_ratio * self.half_width / self.speed
            raise ParameterError("stop_time", self.stop_time, f"< 2·s_max/speed = {limit:.4g} s (the deceleration "
                                 "must end inside the settlement)", "PunchCase")

    @property
    def constant_speed_time(self) -> float:
        """End of the constant-speed push [s]: the deceleration ramp (``stop_time``) starts there and ends at the
        final settlement, ``speed·(t₁ + stop_time/2) = max_settlement_ratio·B``."""
        return self.max_settlement_ratio * 2.0 * self.half_width / self.speed - 0.5 * self.stop_time

    def footing_speed(self, t: float) -> float:
        """Downward footing speed [m/s] at time ``t`` [s]: ``speed`` up to :attr:`constant_speed_time`, then a
        half-cosine deceleration to rest over ``stop_time`` (0: the abrupt stop), then at rest (hold)."""
        t1 = self.constant_speed_time
        if t < t1:
            return self.speed
        if t < t1 + self.stop_time:
            return 0.5 * self.speed * (1.0 + math.cos(math.pi * (t - t1) / self.stop_time))
        return 0.0


@dataclass(frozen=True)
class PunchResult:
    """Pressure–settlement curve of the punch.

    Attributes: ``settlement_ratio`` s/B [-], ``pressure`` q [Pa] (mean over each record interval),
    ``bearing_ratio`` q/c [-], ``plateau`` the mean q/c over the last quarter of the settlement [-] (records of
    the constant-speed push only), ``prandtl`` 2 + π, ``n_particles``, ``n_steps``, ``wall_time`` [s], ``cell``
    [m], ``time`` [s] of each record (records after the push are the ``hold_time`` phase, the footing at rest),
    ``kinetic_energy`` [J/m] of the half model's soil at each record, ``work`` [J/m] done by the footing on the
    half model up to each record, ``held`` q/c [-] averaged over the last tenth of the hold (NaN without a
    hold), ``push_time`` [s] when the footing comes to rest.
    """

    settlement_ratio: np.ndarray
    pressure: np.ndarray
    bearing_ratio: np.ndarray
    plateau: float
    prandtl: float
    n_particles: int
    n_steps: int
    wall_time: float
    cell: float
    time: np.ndarray
    kinetic_energy: np.ndarray
    work: np.ndarray
    held: float
    push_time: float


def run_punch(case: PunchCase, progress: Progress | None = None) -> PunchResult:
    """Press the strip footing to ``max_settlement_ratio`` (design note validation step 2).

    The plateau is the mean of q/c over the last quarter of the settlement (constant-speed records only).
    Prandtl's (2 + π)·c holds for a smooth and for a rough footing on φ = 0 soil.  With ``hold_time`` > 0 the
    footing is then held at rest; a quasi-static solution keeps its load (``held`` ≈ ``plateau``).
    """
    t0 = _time.perf_counter()
    b2 = case.half_width
    h = b2 / case.cells_per_half_width
    width = 2.0 * b2
    grid = Grid(length=case.domain[0] * width, depth=case.domain[1] * width, cell=h, clearance=4 * h)
    t_const = case.constant_speed_time
    t_push = t_const + case.stop_time
    body = RigidBody(SHAPE_BOX, np.array([b2, 2.0 * h]), np.array([0.0, grid.depth + 2.0 * h]),
                     mass=1.0, inertia=1.0, vx=lambda t: 0.0, vy=lambda t: -case.footing_speed(t),
                     omega=lambda t: 0.0)
    model = MpmModel(grid, case.soil, case.controls, body=body, contact=ContactLaw(case.friction),
                     initial_stress="zero")
    model.gravity_factor = 0.0
    n_push = int(math.ceil(t_push / model.dt))
    n_steps = n_push + int(math.ceil(case.hold_time / model.dt))
    every = max(1, n_push // case.records)
    s_hist, q_hist, t_hist, ke_hist, w_hist = [], [], [], [], []
    acc = {"f": 0.0, "n": 0, "w": 0.0}

    def record(k: int) -> None:
        s_hist.append(grid.depth + 2.0 * h - body.centre[1])
        q_hist.append(acc["f"] / max(acc["n"], 1) / b2)
        t_hist.append(model.time)
        ke_hist.append(model.kinetic_energy)
        w_hist.append(acc["w"])
        acc["f"], acc["n"] = 0.0, 0

    for k in range(n_steps):
        v_down = case.footing_speed(model.time)
        model.step()
        acc["f"] += model.contact_resultant[1]
        acc["n"] += 1
        acc["w"] += model.contact_resultant[1] * v_down * model.dt
        if (k + 1) % every == 0 or (k + 1 == n_steps and n_steps % every):
            record(k + 1)
            if progress is not None:
                progress((k + 1) / n_steps)
    s = np.array(s_hist) / width
    q = np.array(q_hist)
    t = np.array(t_hist)
    c = case.soil.cohesion
    s_end = case.max_settlement_ratio
    last = (s >= 0.75 * s_end) & (t <= t_const + model.dt)
    if not np.any(last):
        raise ConvergenceError("no constant-speed records in the last quarter of the settlement: shorten "
                               "PunchCase.stop_time or raise PunchCase.records")
    hold = t >= t_push + 0.9 * case.hold_time
    held = float(np.mean(q[hold]) / c) if case.hold_time > 0.0 and np.any(hold) else math.nan
    return PunchResult(s, q, q / c, float(np.mean(q[last]) / c), 2.0 + math.pi, model.n_particles, n_steps,
                       _time.perf_counter() - t0, h, t, np.array(ke_hist), np.array(w_hist), held, t_push)


# ----------------------------------------------------------------------------------------------------------------
# 3. and 4. rigid wheel: indentation and rolling
# ----------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class WheelGeometry:
    """A rigid wheel in plane strain.

    Parameters
    ----------
    diameter : float
        Wheel diameter d [m] (thesis: 0.53 m).
    lugs : int
        Number of lateral treads (grousers) on the rim (0: treadless).
    lug_height, lug_width : float
        Tread height e and contact width t [m] (thesis Fig 3.18's e/d and t/d).
    """

    diameter: float = 0.53
    lugs: int = 0
    lug_height: float = 0.0
    lug_width: float = 0.0

    def __post_init__(self) -> None:
        check_range("diameter", self.diameter, 0.0, None, low_inclusive=False, unit="m", context="WheelGeometry")
        check_range("lugs", self.lugs, 0, 64, high_inclusive=True, context="WheelGeometry")
        if self.lugs and (self.lug_height <= 0.0 or self.lug_width <= 0.0):
            raise ParameterError("lug_height/lug_width", (self.lug_height, self.lug_width),
                                 "both > 0 when lugs > 0", "WheelGeometry")

    @property
    def radius(self) -> float:
        """R = d/2 [m]."""
        return 0.5 * self.diameter

    def shape_params(self) -> np.ndarray:
        """Shape parameters of :func:`kernels.body_sdf` (circle with lugs)."""
        return np.array([self.radius, float(self.lugs), self.lug_height, self.lug_width])


#: The numerical controls of :class:`IndentationCase` (FLIP 0.95, local damping 0.05, no mass scaling, block-elastic
#: smoothing; why: its docstring).  Callers that change one control start from it: ``replace(INDENTATION_CONTROLS, ...)``.
INDENTATION_CONTROLS = Controls(damping=0.05, flip=0.95)


@dataclass(frozen=True)
class IndentationCase:
    """A rigid wheel pressed vertically (no rotation) into the soil to ``max_sinkage_ratio`` (design note case 5).

    ``cells_per_diameter`` sets the grid: h = d / cells_per_diameter.  The soil block is ``length`` × ``depth``
    [m] with the wheel near mid-length: its centre is ``grid_offset`` cells to the right of mid-length
    (default 0; mid-length is a grid node when the block is an even number of cells long).  The MPM load–sinkage curve is a staircase whose jumps depend on this alignment
    (a quarter cell moves them to other sinkages but does not remove them, docs/fe_roll.md), so the offset is a
    diagnostic of grid-alignment error.  ``contact`` is the wheel–soil contact law (friction, penalty,
    face samples); ``None`` gives ``ContactLaw(friction)``.  ``symmetric``: model only the half x >= 0 of the
    block with the wheel centre on the symmetry plane x = 0 (a roller, as in the Prandtl punch and the felupe
    half model); the load is then twice the half model's and ``grid_offset`` is not used.  ``hold_time`` [s]:
    after the push, the wheel is held at ``max_sinkage_ratio`` for this long (records continue), a check that the
    load is quasi-static (a rate-independent soil keeps it).

    ``controls`` default to FLIP 0.95 (5 % PIC, the rolling runs' value), not the pure FLIP of the punch: with
    pure FLIP the particle velocity noise grows under the wheel contact (soil kinetic energy 15–19 % of the work
    done, ~100× the physical ½mV²) and a wheel held at s/d = 0.02 loses all its load within 0.25 s, which made
    the curve 12 % low at every grid; FLIP 0.99 and APIC still let the held load creep down by 20–30 % in
    0.3–0.5 s at 12 cells per diameter, FLIP 0.95 keeps it within 2 % (docs/fe_roll.md, "Indentation").
    That holds at s/d = 0.02 on 12 cells per diameter, not deeper on finer grids: held at s/d = 0.055 on 16
    cells per diameter the load falls by 17 % in 0.3 s with the default block smoothing and by 5 % with
    ``smoothing="cell"`` (at 24 cells per diameter the cell smoothing holds within 0.3 %, the block loses 12 %;
    but the cell smoothing locks: its curve is 13 / 11 / 10 % above felupe's at 16 / 24 / 32 cells per
    diameter), so a slower push lowers the block curve partly by creep; docs/fe_roll.md, "Refined grids".
    """

    wheel: WheelGeometry = WheelGeometry()
    soil: MpmSoil = field(default_factory=thesis_soil)
    cells_per_diameter: int = 16
    length: float = 1.6
    depth: float = 0.5
    max_sinkage_ratio: float = 0.1
    speed: float = 0.05
    friction: float = 0.5
    controls: Controls = INDENTATION_CONTROLS
    records: int = 60
    grid_offset: float = 0.0
    contact: ContactLaw | None = None
    symmetric: bool = False
    hold_time: float = 0.0

    def __post_init__(self) -> None:
        check_range("grid_offset", self.grid_offset, 0.0, 1.0, context="IndentationCase")
        check_range("hold_time", self.hold_time, 0.0, None, unit="s", context="IndentationCase")


@dataclass(frozen=True)
class IndentationResult:
    """Load–sinkage curve of the indenting wheel.

    Attributes: ``sinkage_ratio`` s/d [-], ``load`` Q' [N/m] (mean over each record interval), ``load_ratio``
    Q'/(ρ·g·d²) = Q/(ρ·g·b·d²) [-], ``chord_estimate`` ((2 + π)·c + ρ·g·s)·ℓ(s) [N/m] with ℓ = 2√(s(d − s))
    the chord of the contact (a rough flat strip of width ℓ at depth s on φ = 0 soil: Prandtl plus the
    overburden; :func:`chord_estimate`), ``n_particles``, ``n_steps``, ``wall_time`` [s], ``cell`` [m],
    ``time`` [s] and the soil ``kinetic_energy`` [J/m] at each record.
    """

    sinkage_ratio: np.ndarray
    load: np.ndarray
    load_ratio: np.ndarray
    chord_estimate: np.ndarray
    n_particles: int
    n_steps: int
    wall_time: float
    cell: float
    time: np.ndarray
    kinetic_energy: np.ndarray


def chord_estimate(sinkage: np.ndarray, diameter: float, cohesion: float, unit_weight: float) -> np.ndarray:
    """Plane-strain load [N/m] of a rigid rough strip as wide as the wheel's chord ℓ = 2√(s(d − s)) at depth s
    on φ = 0 (Tresca) soil: ``((2 + π)·c + γ·s)·ℓ`` (Prandtl's bearing capacity with the overburden γ·s, Nq = 1).

    An independent anchor for the wheel indentation at small sinkage.  It neglects the elastic part of the
    sinkage (which lowers the load at a given s), the curved, inclined contact beyond the flat strip and the
    heave that widens the contact (which raise it), and the effect of roughness on a curved contact.
    """
    s = np.asarray(sinkage, dtype=float)
    chord = 2.0 * np.sqrt(np.clip(s * (diameter - s), 0.0, None))
    return ((2.0 + math.pi) * cohesion + unit_weight * s) * chord


def window_ratio(s_a: np.ndarray, q_a: np.ndarray, s_b: np.ndarray, q_b: np.ndarray, low: float,
                 high: float) -> float:
    """Mean of curve a over the sinkage window [low, high] ÷ the mean of curve b over it (both linearly
    interpolated, from zero load at zero sinkage, at 401 equally spaced sinkages).

    For two load–sinkage curves that both step where their contact takes on a new particle row or node: the
    steps sit at discretisation-dependent sinkages, so pointwise ratios scatter by ±10–20 % while the mean over
    a window a few steps wide does not (docs/fe_roll.md, "Indentation").
    """
    end = min(float(np.max(s_a)), float(np.max(s_b)))
    if not 0.0 <= low < high <= end * (1.0 + 1e-9):
        raise ParameterError("window", (low, high), f"0 <= low < high <= the shorter curve's end ({end:.4g})",
                             "window_ratio")
    return window_mean(s_a, q_a, low, high) / window_mean(s_b, q_b, low, high)


def window_mean(s: np.ndarray, q: np.ndarray, low: float, high: float) -> float:
    """Mean of the curve q(s) over the sinkage window [low, high] (same unit as ``s``), linearly interpolated from
    zero load at zero sinkage at 401 equally spaced sinkages; the measure of :func:`window_ratio` (q's unit)."""
    grid = np.linspace(low, high, 401)
    return float(np.mean(np.interp(grid, np.r_[0.0, np.asarray(s, float)], np.r_[0.0, np.asarray(q, float)])))


def _wheel_grid(length: float, depth: float, diameter: float, cells_per_diameter: int, side: str = "roller") -> Grid:
    h = diameter / cells_per_diameter
    length = round(length / h) * h
    depth = round(depth / h) * h
    return Grid(length=length, depth=depth, cell=h, clearance=0.75 * diameter, side=side)


def run_indentation(case: IndentationCase, progress: Progress | None = None) -> IndentationResult:
    """Press the wheel into the soil at constant speed and record Q'(s) (design note validation step 3)."""
    t0 = _time.perf_counter()
    d = case.wheel.diameter
    grid = _wheel_grid(0.5 * case.length if case.symmetric else case.length, case.depth, d,
                       case.cells_per_diameter)
    soil = case.soil
    if case.symmetric:
        centre_x = 0.0
    else:
        centre_x = 0.5 * grid.length + case.grid_offset * grid.cell
    centre0 = np.array([centre_x, grid.depth + case.wheel.radius])
    halves = 2.0 if case.symmetric else 1.0
    depth = case.max_sinkage_ratio * d
    t_push = depth / case.speed
    body = RigidBody(SHAPE_CIRCLE, case.wheel.shape_params(), centre0, mass=1.0, inertia=1.0,
                     vx=lambda t: 0.0, vy=lambda t: -case.speed if t < t_push else 0.0, omega=lambda t: 0.0)
    law = case.contact if case.contact is not None else ContactLaw(case.friction)
    model = MpmModel(grid, soil, case.controls, body=body, contact=law, initial_stress="geostatic")
    extra = {"time": [], "kinetic_energy": []}
    s, q, n_steps = press(model, body, depth, case.speed, case.records, halves, progress, hold_time=case.hold_time,
                          extra=extra)
    rgd2 = soil.density * GRAVITY * d * d
    return IndentationResult(s / d, q, q / rgd2, chord_estimate(s, d, soil.cohesion, soil.density * GRAVITY),
                             model.n_particles, n_steps, _time.perf_counter() - t0, grid.cell,
                             np.array(extra["time"]), halves * np.array(extra["kinetic_energy"]))


def press(model, body: RigidBody, depth: float, speed: float, records: int, scale: float,
          progress: Progress | None = None, hold_time: float = 0.0,
          extra: dict | None = None, until=None) -> tuple[np.ndarray, np.ndarray, int]:
    """Drive the wheel ``body`` of a built model down by ``depth`` [m] at ``speed`` [m/s] (indentation).

    Shared by :func:`run_indentation` and the 3D ``run_indentation_3d``.  Returns the sinkage [m] and the
    step-averaged vertical contact force × ``scale`` (whole wheel: 2 for a half model, 4 for a quarter model)
    [N or N/m] at ``records`` records, and the number of steps.  ``hold_time`` [s] of steps follow the push,
    recorded at the same spacing (the body's prescribed velocity must be zero by then).  ``extra``, if given,
    receives the time [s] and the model's soil kinetic energy at each record (lists ``"time"`` and
    ``"kinetic_energy"``).  ``until``, if given, is called after each record with the model's time [s] and
    the record's force (as returned) and ends the run early when it returns True (the returned step count is
    then the steps done; the 3D staircase's level-off test, ``cases3d.run_indentation_3d``).
    """
    y0 = float(body.centre[1])
    n_push = int(math.ceil(depth / speed / model.dt))
    n_steps = n_push + int(math.ceil(hold_time / model.dt))
    every = max(1, n_push // records)
    s_hist, f_hist = [], []
    acc = [0.0, 0]
    for k in range(n_steps):
        model.step()
        acc[0] += model.contact_resultant[1]
        acc[1] += 1
        if (k + 1) % every == 0 or (k + 1 == n_steps and n_steps % every):
            s_hist.append(y0 - body.centre[1])
            f_hist.append(scale * acc[0] / acc[1])
            acc[0], acc[1] = 0.0, 0
            if extra is not None:
                extra["time"].append(model.time)
                extra["kinetic_energy"].append(model.kinetic_energy)
            if progress is not None:
                progress((k + 1) / n_steps)
            if until is not None and until(model.time, f_hist[-1]):
                return np.array(s_hist), np.array(f_hist), k + 1
    return np.array(s_hist), np.array(f_hist), n_steps


@dataclass(frozen=True)
class RollingCase:
    """A rigid wheel rolling on the soil under a constant vertical load (design note soil case 6, thesis §3.4).

    Protocol of thesis §3.4: the forward velocity acts from the start ("set to act instantaneously"), the load
    ramps from 0 to Q' over ``load_ramp`` (in T* = d·√(ρ/E); thesis 180) and the run lasts ``run_time`` T*
    (thesis 1180).  The soil starts in its geostatic (K0) state, which replaces the thesis's gravity step
    (60 T*); :func:`run_column` checks that gravity loading gives that state.

    Parameters
    ----------
    wheel : WheelGeometry
        The wheel.
    soil : MpmSoil
        The soil (thesis: Drucker-Prager, c/(ρgd) = 1.25, φ = ψ = 0).
    load_ratio : float
        Q/(ρ·g·b·d²) = Q'/(ρ·g·d²) [-] (thesis: 1.9).
    mode : str
        ``"towed"`` (free rotation, zero axle torque) or ``"driven"`` (prescribed angular velocity).
    slip : float
        Driven wheel: prescribed slip i = 1 − V/(ωR) [-] (ω = V/(R(1 − i))).
    velocity : float
        Forward speed V [m/s] (thesis: 0.137).
    length, depth, start : float
        Soil block length and depth [m] and the wheel's initial x [m] (thesis: 3.0, 0.5, 0.74).
    cells_per_diameter : int
        Grid resolution h = d / cells_per_diameter.
    inertia_ratio : float
        Rotary inertia as a fraction of M·R² [-] ("small", thesis §3.4); M = Q'/g the wheel mass.
    wheel_damping : float
        Vertical viscous damping of the wheel as a fraction of the critical value for M on the soil's elastic
        stiffness E (0: none); zero at steady sinkage.
    steady_window : float
        Steady-state window as travelled distance in wheel diameters (see :func:`steady_state`).
    steady_tolerance : float
        Relative change of the window means that counts as steady.
    frames : int
        Number of deformed-soil snapshots kept.
    side : str
        Side walls: ``"roller"`` (x fixed; design note) or ``"fixed"`` (x and y; thesis §3.4 "base and outer
        sidewalls fully constrained").
    gravity_time : float
        0: the soil starts in its geostatic (K0) state.  > 0: thesis §3.4's first step — gravity ramped from zero
        over ``gravity_time`` T* (thesis 60) with the wheel resting unloaded on the soil; velocity and load ramp
        start after it, and every time above (load ramp, run time, steady window) counts from its end.
    contact_penalty : float
        Normal penalty factor of the wheel–soil contact (:class:`~terramech.fe.roll.contact.ContactLaw`
        ``penalty``, default 1): the particles penetrate the wheel by q·h/(penalty·M) under a contact pressure q;
        the tangential stick spring scales with it too (docs/fe_roll.md, "Steady sinkage resolved by the grid":
        4 lowered the soft-soil sinkage by ~6 % at each grid and changed slip and F/Q).  Used by the 2D
        :func:`run_rolling`; the 3D half model (``cases3d.run_rolling_3d``) keeps penalty 1.
    """

    wheel: WheelGeometry = WheelGeometry()
    soil: MpmSoil = field(default_factory=thesis_soil)
    load_ratio: float = 1.9
    mode: str = "towed"
    slip: float = 0.0
    velocity: float = 0.137
    length: float = 3.0
    depth: float = 0.5
    start: float = 0.74
    load_ramp: float = 180.0
    run_time: float = 1180.0
    cells_per_diameter: int = 16
    friction: float = 0.5
    inertia_ratio: float = 0.05
    wheel_damping: float = 0.1
    controls: Controls = field(default_factory=rolling_controls)
    steady_window: float = 0.5
    steady_tolerance: float = 0.05
    records: int = 400
    frames: int = 6
    side: str = "roller"
    gravity_time: float = 0.0
    contact_penalty: float = 1.0

    def __post_init__(self) -> None:
        ctx = "RollingCase"
        check_range("gravity_time", self.gravity_time, 0.0, None, context=ctx)
        ContactLaw(self.friction, self.contact_penalty)  # checks friction >= 0 and 0 < penalty <= 10
        check_range("load_ratio", self.load_ratio, 0.0, None, low_inclusive=False, context=ctx)
        if self.mode not in ("towed", "driven"):
            raise ParameterError("mode", self.mode, "'towed' or 'driven'", ctx)
        check_range("slip", self.slip, -1.0, 1.0, context=ctx)
        check_range("velocity", self.velocity, 0.0, None, low_inclusive=False, unit="m/s", context=ctx)
        check_range("cells_per_diameter", self.cells_per_diameter, 4, 200, high_inclusive=True, context=ctx)
        travel = self.velocity * self.run_time * self.time_unit
        if self.load_ramp >= self.run_time:
            raise ParameterError("load_ramp", self.load_ramp, f"< run_time ({self.run_time:g} T*)", ctx)
        if self.start - self.wheel.radius < 0.0 or self.start + travel + self.wheel.diameter > self.length:
            raise ParameterError("start/run_time", (self.start, self.run_time),
                                 f"a path inside the soil: start − R >= 0 and start + travel ({travel:.3g} m) + d <= "
                                 f"length ({self.length:g} m)", ctx)

    @property
    def time_unit(self) -> float:
        """T* = d·√(ρ/E) [s]."""
        return self.wheel.diameter * math.sqrt(self.soil.density / self.soil.youngs_modulus)

    @property
    def load(self) -> float:
        """Vertical load per unit width Q' = load_ratio·ρ·g·d² [N/m]."""
        return self.load_ratio * self.soil.density * GRAVITY * self.wheel.diameter ** 2


@dataclass(frozen=True)
class SteadyState:
    """Steady-state values of a rolling run and the window they are averaged over.

    Attributes: ``reached`` (the criterion held), ``window`` (t_start, t_end) [s], ``sinkage`` [m],
    ``sinkage_ratio`` s/d [-], ``horizontal_force`` [N/m], ``force_ratio`` F/Q [-], ``torque`` [N·m/m],
    ``slip`` [-], ``relative_change`` (of the sinkage between the last two windows) [-].
    """

    reached: bool
    window: tuple[float, float]
    sinkage: float
    sinkage_ratio: float
    horizontal_force: float
    force_ratio: float
    torque: float
    slip: float
    relative_change: float


@dataclass(frozen=True)
class RollingResult:
    """Histories and steady state of a rolling run (per unit width).

    Attributes
    ----------
    time : ndarray
        Time [s] of each record (mean values over the record interval for forces).
    x : ndarray
        Wheel centre x [m].
    sinkage : ndarray
        Sinkage s [m]: depth of the wheel's rim (lowest point of the circle, lugs not counted) below the original
        surface.
    horizontal_force : ndarray
        Force the axle applies along x to keep the forward speed [N/m] (> 0 pulls forward: rolling resistance of
        a towed wheel; < 0 for a driven wheel with net traction).
    vertical_force : ndarray
        Vertical soil reaction on the wheel [N/m].
    torque : ndarray
        Axle torque needed to keep ω (driven) [N·m/m]; 0 for towed.
    angular_velocity : ndarray
        ω [rad/s] (negative = rolling forward, counter-clockwise positive).
    slip : ndarray
        i = 1 − V/(|ω|R) [-] (NaN while ω = 0).
    kinetic_energy : ndarray
        Soil kinetic energy [J/m] with the scaled masses (inertia check).
    steady : SteadyState
        Steady-state values.
    surface_x, surface_dy : ndarray
        Final surface profile: bin centre x [m] and height change [m] (rut < 0, heap > 0).
    heap_front : float
        Largest surface rise [m] in the diameter ahead of the wheel centre at the end.
    frames : list of dict
        Snapshots ``{"time", "x", "y", "plastic", "wheel"}`` of the particles (positions [m], accumulated
        plastic multiplier) and the wheel centre [m].
    time_unit : float
        T* [s].
    n_particles, n_steps : int
    wall_time : float
        [s].
    cell : float
        Grid spacing [m].
    inertia_ratio : float
        Max soil kinetic energy during rolling ÷ work of the load and the drive (should be ≪ 1).
    peak_sinkage : float
        Largest sinkage of the run [m] (the thesis's transient peak, Figs 3.10, 3.12).
    mean_sinkage : float
        Mean sinkage after the load ramp [m].
    mean_force : float
        Mean horizontal force after the load ramp [N/m].
    """

    time: np.ndarray
    x: np.ndarray
    sinkage: np.ndarray
    horizontal_force: np.ndarray
    vertical_force: np.ndarray
    torque: np.ndarray
    angular_velocity: np.ndarray
    slip: np.ndarray
    kinetic_energy: np.ndarray
    steady: SteadyState
    surface_x: np.ndarray
    surface_dy: np.ndarray
    heap_front: float
    frames: list
    time_unit: float
    n_particles: int
    n_steps: int
    wall_time: float
    cell: float
    inertia_ratio: float
    peak_sinkage: float
    mean_sinkage: float
    mean_force: float
    case: RollingCase

    def histories(self) -> dict[str, np.ndarray]:
        """The histories as named columns with units (for CSV/JSON)."""
        return {"time [s]": self.time, "x [m]": self.x, "sinkage [m]": self.sinkage,
                "s/d [-]": self.sinkage / self.case.wheel.diameter,
                "horizontal_force [N/m]": self.horizontal_force, "vertical_force [N/m]": self.vertical_force,
                "torque [N m/m]": self.torque, "omega [rad/s]": self.angular_velocity, "slip [-]": self.slip,
                "kinetic_energy [J/m]": self.kinetic_energy}

    def summary(self) -> dict:
        """Steady state, counts and timings as a JSON-able dict, with the steady sinkage in cells and particle
        spacings and a warning when it is below one spacing (:func:`sinkage_resolution`)."""
        out = {k: v for k, v in asdict(self.steady).items()}
        out.update(n_particles=self.n_particles, n_steps=self.n_steps, wall_time_s=self.wall_time,
                   cell_m=self.cell, heap_front_m=self.heap_front, inertia_ratio=self.inertia_ratio,
                   time_unit_s=self.time_unit, peak_sinkage_ratio=self.peak_sinkage / self.case.wheel.diameter,
                   mean_sinkage_ratio=self.mean_sinkage / self.case.wheel.diameter,
                   mean_force_ratio=self.mean_force / self.case.load)
        controls = getattr(self.case, "protocol", self.case).controls  # a 3D case carries its 2D protocol
        out.update(sinkage_resolution(self.steady.sinkage, self.cell, controls.per_cell))
        return out


def sinkage_resolution(sinkage: float, cell: float, per_cell: int) -> dict:
    """The steady sinkage measured against the discretisation (docs/fe_roll.md, "Steady sinkage resolved by the
    grid").

    Parameters
    ----------
    sinkage : float
        Steady sinkage s [m].
    cell : float
        Grid spacing h [m].
    per_cell : int
        Particles per cell and direction: the particle spacing is h / per_cell.

    Returns
    -------
    dict
        ``sinkage_cells`` s/h [-], ``sinkage_spacings`` s/(h/per_cell) [-] and ``resolution_warning``: None, or a
        message when s is below one particle spacing.  The wheel rests on particle discs of that spacing and its
        contact then spans one to three cells, so such a sinkage is not resolved and need not converge with the
        grid (issue 8: the thesis's cohesive and frictional cases sink 0.10–0.26 h at 12–32 cells/d and change
        by 11–47 % between levels; a soft-soil case sinking 1.5–3.7 spacings changes by 2–4 %).
    """
    spacing = cell / per_cell
    ratio = sinkage / spacing
    warning = None
    if ratio < 1.0:
        warning = (f"steady sinkage {sinkage * 1e3:.3g} mm is {ratio:.2f} particle spacings ({sinkage / cell:.2f} "
                   f"cells): below one particle spacing ({spacing * 1e3:.3g} mm) it is not resolved by the grid "
                   f"and need not converge with refinement; compare forces, not this sinkage, or refine")
    return {"sinkage_cells": sinkage / cell, "sinkage_spacings": ratio, "resolution_warning": warning}


def steady_state(time: np.ndarray, sinkage: np.ndarray, force: np.ndarray, torque: np.ndarray,
                 slip: np.ndarray, rolling_from: float, window: float, tolerance: float, diameter: float,
                 load: float) -> SteadyState:
    """Steady state by a stated criterion.

    The run is steady when the mean sinkage over the last ``window`` [s] of rolling differs from the mean over
    the window before it by less than ``tolerance`` (relative, with a floor of 1 % of d against division by a
    near-zero sinkage).  The steady values are the means over the last window.
    """
    t_end = float(time[-1])
    last = (time > t_end - window) & (time >= rolling_from)
    prev = (time > t_end - 2 * window) & (time <= t_end - window) & (time >= rolling_from)
    if not np.any(last):
        raise ConvergenceError("no rolling records to average; run longer")
    s_last = float(np.mean(sinkage[last]))
    change = (abs(s_last - float(np.mean(sinkage[prev]))) / max(abs(s_last), 0.01 * diameter)
              if np.any(prev) else math.inf)
    f = float(np.mean(force[last]))
    sl = slip[last]
    return SteadyState(bool(change < tolerance), (float(t_end - window), t_end), s_last, s_last / diameter, f,
                       f / load, float(np.mean(torque[last])),
                       float(np.nanmean(sl)) if np.any(np.isfinite(sl)) else math.nan, float(change))


def run_rolling(case: RollingCase, progress: Progress | None = None) -> RollingResult:
    """Roll the wheel (thesis §3.4) and return histories, the steady state and the deformed surface."""
    t0 = _time.perf_counter()
    soil, wheel = case.soil, case.wheel
    d, r = wheel.diameter, wheel.radius
    grid = _wheel_grid(case.length, case.depth, d, case.cells_per_diameter, case.side)
    ctrl = case.controls
    tu = case.time_unit
    t_grav = case.gravity_time * tu
    t_load = t_grav + case.load_ramp * tu  # end of the load ramp [s]
    q = case.load
    mass = ctrl.mass_scaling * q / GRAVITY
    inertia = case.inertia_ratio * mass * r * r
    damp = case.wheel_damping * 2.0 * math.sqrt(soil.youngs_modulus * mass)
    omega = None
    if case.mode == "driven":
        omega = step_on(-case.velocity / (r * (1.0 - case.slip)), t_grav)
    body = RigidBody(SHAPE_CIRCLE, wheel.shape_params(), np.array([case.start, grid.depth + r]), mass=mass,
                     inertia=inertia, vx=step_on(case.velocity, t_grav), vy=None, omega=omega,
                     fy=ramp(-q, t_grav, t_load - t_grav), damping_y=damp)
    model = MpmModel(grid, soil, ctrl, body=body, contact=ContactLaw(case.friction, case.contact_penalty),
                     initial_stress="zero" if t_grav > 0.0 else "geostatic")
    fields = roll(model, body, case, grid.depth + r, t_grav, t_load, q, 1.0, progress)
    return RollingResult(*fields[:14], tu, model.n_particles, fields[14], _time.perf_counter() - t0, grid.cell,
                         *fields[15:], case)


def roll(model, body: RigidBody, case: RollingCase, y_surface: float, t_grav: float, t_load: float, load: float,
         scale: float, progress: Progress | None = None, **profile) -> tuple:
    """Run a rolling protocol on a built model (2D :class:`MpmModel` or 3D half model) and reduce its records.

    Shared by :func:`run_rolling` and the 3D ``run_rolling_3d``: gravity ramp, ``case.records`` records of the
    step-averaged wheel forces (× ``scale``: 1 in plane strain, 2 for a half model, so that the forces and the
    kinetic energy are the whole wheel's), frame snapshots, the steady state of :func:`steady_state`, the surface
    profile (``profile``: keyword arguments of ``model.surface_profile``) and the heap ahead of the wheel.

    Parameters
    ----------
    y_surface : float
        Height [m] of the wheel centre when it touches the undisturbed surface (sinkage = y_surface − y_centre).
    t_grav, t_load : float
        End of the gravity ramp and of the load ramp [s].
    load : float
        Vertical load Q of the whole wheel [N] (per metre in plane strain).

    Returns
    -------
    tuple
        ``(t, x, sinkage, fx, fy, torque, omega, slip, kinetic_energy, steady, surface_x, surface_dy, heap,
        frames, n_steps, inertia_ratio, peak_sinkage, mean_sinkage, mean_fx)``, in the order of
        :class:`RollingResult`'s fields.
    """
    d, r = case.wheel.diameter, case.wheel.radius
    t_total = t_grav + case.run_time * case.time_unit
    gravity = ramp(1.0, 0.0, t_grav)
    n_steps = int(math.ceil(t_total / model.dt))
    every = max(1, n_steps // case.records)
    frame_at = set(np.linspace(0, n_steps, case.frames).astype(int).tolist()) if case.frames else set()
    rec = {k: [] for k in ("t", "x", "s", "fx", "fy", "tq", "w", "ke")}
    acc = np.zeros(3)
    n_acc = 0
    frames = []
    dim = model.x.shape[1]

    def snapshot() -> None:
        frame = {"time": model.time, "x": model.x[:, 0].copy(), "y": model.x[:, 1].copy()}
        if dim == 3:
            frame["z"] = model.x[:, 2].copy()
        frames.append({**frame, "plastic": model.plastic.copy(), "wheel": body.centre.copy()})

    if 0 in frame_at:
        snapshot()
    for k in range(n_steps):
        if t_grav > 0.0:
            model.gravity_factor = gravity(model.time)
        model.step()
        acc += (body.drive[0], model.contact_resultant[1], body.drive[2])
        n_acc += 1
        if (k + 1) % every == 0 or (k + 1 == n_steps and n_steps % every):
            rec["t"].append(model.time)
            rec["x"].append(body.centre[0])
            rec["s"].append(y_surface - body.centre[1])
            for key, value in zip(("fx", "fy", "tq"), scale * acc / n_acc):
                rec[key].append(value)
            rec["w"].append(body.angular_velocity)
            rec["ke"].append(model.kinetic_energy)
            acc[:] = 0.0
            n_acc = 0
            if progress is not None:
                progress((k + 1) / n_steps)
        if (k + 1) in frame_at:
            snapshot()
    t = np.array(rec["t"])
    sink = np.array(rec["s"])
    fx = np.array(rec["fx"])
    tq = np.array(rec["tq"]) if case.mode == "driven" else np.zeros_like(t)
    w = np.array(rec["w"])
    with np.errstate(divide="ignore", invalid="ignore"):
        slip = np.where(np.abs(w) > 0.0, 1.0 - case.velocity / (np.abs(w) * r), np.nan)
    window = case.steady_window * d / case.velocity
    steady = steady_state(t, sink, fx, tq, slip, t_load, window, case.steady_tolerance, d, load)
    sx, sdy = model.surface_profile(**profile)
    ahead = (sx > body.centre[0]) & (sx < body.centre[0] + d)
    heap = float(np.nanmax(sdy[ahead])) if np.any(ahead & np.isfinite(sdy)) else math.nan
    ke = scale * np.array(rec["ke"])
    after = t >= t_load
    work = load * max(float(sink[-1]), 1e-12) + abs(float(np.mean(fx[after]))) * (body.centre[0] - case.start)
    inertia_ratio = float(np.max(ke[after]) / work) if np.any(after) else math.nan
    return (t, np.array(rec["x"]), sink, fx, np.array(rec["fy"]), tq, w, slip, ke, steady, sx, sdy, heap, frames,
            n_steps, inertia_ratio, float(np.max(sink)), float(np.mean(sink[after])), float(np.mean(fx[after])))
