"""The 3D MPM cases (half model): frozen inputs → result objects, each a pure function.

Validation order (design note "Large deformation", soil case 6 in 3D): :func:`run_column_3d` (elastic column under
gravity, σyy and K0 in both lateral directions), :func:`run_indentation_3d` (rigid wheel of width b pressed
into the soil, the 3D counterpart of the felupe quarter model
:func:`terramech.fe.soil.indentation.run_indentation_3d`), then :func:`run_rolling_3d` (thesis §3.4 in 3D: the
width trend of thesis Figs 3.12–3.13).

Geometry: x along the travel, y up (surface at y = depth), z along the axle; z = 0 is the wheel's mid-plane (the
thesis's half model).  The wheel is a cylinder of diameter d and width b with edge fillets of radius r_f
(:class:`WheelGeometry3D`; the thesis (§3.4) says a fillet was mandatory but not its size).  All forces and
torques in the results are for the **whole** wheel (twice the half model's), and the thesis's groups are formed
with the full width: ``Q/(ρ·g·b·d²)``.
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from ...constants import GRAVITY
from ...errors import ParameterError, check_range
from .cases import (ROLLING_SMOOTHING, ROLLING_SMOOTHING_3D, ColumnCase, ColumnResult, Progress, RollingCase,
                    RollingResult, WheelGeometry, press, roll, thesis_soil)
from .contact import ContactLaw
from .grid3d import Grid3D
from .kernels import SHAPE_CIRCLE
from .material import MpmSoil
from .mpm import Controls
from .mpm3d import MpmModel3D
from .wheel import RigidBody, ramp, step_on


# ----------------------------------------------------------------------------------------------------------------
# 1. elastic column under gravity
# ----------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ColumnResult3D(ColumnResult):
    """:class:`~terramech.fe.roll.cases.ColumnResult` of the 3D column plus ``sigma_zz`` [Pa] (row means)."""

    sigma_zz: np.ndarray = field(default_factory=lambda: np.zeros(0))


def run_column_3d(case: ColumnCase, progress: Progress | None = None) -> ColumnResult3D:
    """Load a 3D elastic column (``case.width`` × ``case.depth`` × ``case.width``, rollers on all four sides, base
    fixed) by gravity ramped from zero and return its stress profile (validation step 1 in 3D).

    Uniaxial strain: σyy = −ρ·g·z and σxx = σzz = K0·σyy with K0 = ν/(1 − ν).  Energy and counts as in 2D.
    """
    t0 = _time.perf_counter()
    grid = Grid3D(length=case.width, depth=case.depth, half_width=case.width, cell=case.cell,
                  clearance=2 * case.cell)
    model = MpmModel3D(grid, case.soil, case.controls, initial_stress="zero")
    period = 4.0 * case.depth / model.wave_speed
    n_steps = int(math.ceil(case.periods * period / model.dt))
    grav = ramp(1.0, 0.0, case.ramp_periods * period)
    for k in range(n_steps):
        model.gravity_factor = grav(model.time)
        model.step()
        if progress is not None and (k + 1) % 200 == 0:
            progress((k + 1) / n_steps)
    rows = np.unique(np.round(model.x0[:, 1], 10))
    z = case.depth - rows
    means = np.array([model.sig[np.abs(model.x0[:, 1] - r) < 1e-9, :3].mean(axis=0) for r in rows])
    order = np.argsort(z)
    return ColumnResult3D(z[order], means[order, 1], means[order, 0], -case.soil.density * GRAVITY * z[order],
                          case.soil.k0, model.kinetic_energy, model.n_particles, n_steps,
                          _time.perf_counter() - t0, sigma_zz=means[order, 2])


# ----------------------------------------------------------------------------------------------------------------
# wheel and grid
# ----------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class WheelGeometry3D:
    """A rigid wheel of finite width, treadless or with treads as geometry.

    Parameters
    ----------
    diameter : float
        Wheel diameter d [m] (thesis: 0.53).
    width : float
        Wheel width b [m] (thesis: 0.16, b/d = 0.3).
    fillet_ratio : float
        Edge-fillet radius as a fraction of d [-] (thesis §3.4: a fillet "was mandatory", size not given;
        default 0.05, i.e. 26.5 mm at d = 0.53 m, about half a coarse cell).
    lugs : int
        Lateral treads (grousers) across the whole width, equally spaced on the rim (0: none); their section is
        the 2D wheel's (:class:`terramech.fe.roll.cases.WheelGeometry`, thesis Fig 3.18's e and t).
    lug_height, lug_width : float
        Lug height e and width t along the rim [m].
    rib_height, rib_width : float
        Longitudinal treads: rings of height ``rib_height`` e [m] above the rim and width ``rib_width`` t [m]
        (along the axle; thesis Fig 3.16a, e/t), the first on the wheel's mid-plane (0, 0: none).
    rib_pitch : float
        Spacing of the ribs along the axle [m], centre to centre (0: one rib on the mid-plane; ribs are added at
        ±pitch, ±2·pitch, … while they fit inside the width).
    """

    diameter: float = 0.53
    width: float = 0.16
    fillet_ratio: float = 0.05
    lugs: int = 0
    lug_height: float = 0.0
    lug_width: float = 0.0
    rib_height: float = 0.0
    rib_width: float = 0.0
    rib_pitch: float = 0.0

    def __post_init__(self) -> None:
        ctx = "WheelGeometry3D"
        check_range("width", self.width, 0.0, None, low_inclusive=False, unit="m", context=ctx)
        self.section  # validates the diameter and the lateral lugs (the 2D checks)
        limit = min(0.5, 0.5 * self.width / self.diameter)
        check_range("fillet_ratio", self.fillet_ratio, 0.0, limit, high_inclusive=True, unit="-", context=ctx)
        check_range("rib_height", self.rib_height, 0.0, None, unit="m", context=ctx)
        check_range("rib_width", self.rib_width, 0.0, self.width, high_inclusive=True, unit="m", context=ctx)
        if (self.rib_height > 0.0) != (self.rib_width > 0.0):
            raise ParameterError("rib_height/rib_width", (self.rib_height, self.rib_width),
                                 "both > 0 (a rib) or both 0 (none)", ctx)
        if self.rib_pitch != 0.0:
            check_range("rib_pitch", self.rib_pitch, self.rib_width, None, low_inclusive=False, unit="m",
                        context=ctx)

    @property
    def section(self) -> WheelGeometry:
        """The wheel's cross-section in the travel plane (circle with the lateral lugs)."""
        return WheelGeometry(self.diameter, self.lugs, self.lug_height, self.lug_width)

    @property
    def radius(self) -> float:
        """R = d/2 [m]."""
        return 0.5 * self.diameter

    @property
    def aspect_ratio(self) -> float:
        """b/d [-]."""
        return self.width / self.diameter

    def shape_params(self) -> np.ndarray:
        """The wheel vector of :func:`terramech.fe.roll.kernels3d.wheel_sdf` [m]: the section's shape parameters,
        then (b/2, r_f, rib height, width and pitch) (:func:`terramech.fe.roll.kernels3d.wheel_params`)."""
        return np.concatenate([self.section.shape_params(),
                               [0.5 * self.width, self.fillet_ratio * self.diameter, self.rib_height,
                                self.rib_width, self.rib_pitch]])


def _grid3d(length: float, depth: float, half_width: float, diameter: float, cells_per_diameter: int,
            lateral_refinement: int, side: str = "roller") -> Grid3D:
    h = diameter / cells_per_diameter
    hz = h / lateral_refinement
    return Grid3D(length=round(length / h) * h, depth=round(depth / h) * h, half_width=round(half_width / hz) * hz,
                  cell=h, clearance=0.75 * diameter, side=side, cell_z=hz)


# ----------------------------------------------------------------------------------------------------------------
# 2. indentation (quarter model)
# ----------------------------------------------------------------------------------------------------------------
def check_staircase(stops, max_sinkage_ratio: float, hold_time: float, level_window: float,
                    level_tolerance: float, context: str) -> tuple[float, ...]:
    """Check the push-and-hold staircase inputs shared by :class:`IndentationCase3D` and
    :class:`terramech.fe.soil.frictional.FrictionalIndentation3D` and return ``stops`` as a tuple of floats.

    ``stops`` (s/d [-]) must increase strictly and lie in (0, ``max_sinkage_ratio``]; with stops, ``hold_time``
    [s] (the longest hold at each) must be > 0; ``hold_time``, ``level_window`` [s] and ``level_tolerance`` [-]
    must be >= 0.
    """
    check_range("hold_time", hold_time, 0.0, None, unit="s", context=context)
    check_range("level_window", level_window, 0.0, None, unit="s", context=context)
    check_range("level_tolerance", level_tolerance, 0.0, None, context=context)
    try:
        out = tuple(float(s) for s in stops)
    except (TypeError, ValueError):
        raise ParameterError("stops", stops, "a sequence of sinkage ratios s/d", context) from None
    if not out:
        return out
    if not all(math.isfinite(s) and 0.0 < s <= max_sinkage_ratio * (1.0 + 1e-12) for s in out):
        raise ParameterError("stops", out, f"sinkage ratios in (0, max_sinkage_ratio = {max_sinkage_ratio:g}]",
                             context)
    if any(b <= a for a, b in zip(out, out[1:])):
        raise ParameterError("stops", out, "strictly increasing sinkage ratios", context)
    if hold_time <= 0.0:
        raise ParameterError("hold_time", hold_time, "> 0 s with stops (the longest hold at each stop)", context)
    return out


@dataclass(frozen=True)
class IndentationCase3D:
    """A rigid wheel of width b pressed vertically (no rotation) into the soil to ``max_sinkage_ratio``.

    Quarter model, as felupe's :func:`terramech.fe.soil.indentation.run_indentation_3d`: the axle plane x = 0 is
    the roller end wall of the grid (a symmetry plane of the vertical push) and z = 0 the mid-plane; the soil is
    ``half_length`` × ``depth`` × ``half_width`` [m] (felupe defaults 2d × d × d).  ``cells_per_diameter`` sets
    h = d/N along x and y, ``lateral_refinement`` the z spacing h/k.  ``dp_match`` as
    :func:`terramech.fe.roll.material3d.material_vector_3d` (``"thesis"`` = felupe's Drucker-Prager soil).

    Push-and-hold staircase (docs/fe_roll_3d.md, "Push-and-hold staircase (session 8)"): the wheel is pushed at
    ``speed`` [m/s] and stops at each sinkage ratio of ``stops`` (s/d [-], strictly increasing, in
    (0, ``max_sinkage_ratio``]), is held there, then pushed on (to ``max_sinkage_ratio`` after the last stop,
    unless that is the last stop).  Each hold ends when the load has levelled off — the mean of the records in
    the last ``level_window`` [s] differs from that of the window before by less than ``level_tolerance`` [-]
    (relative; tested after each record once 2 windows have passed) — or after ``hold_time`` [s], the longest
    hold.  ``level_tolerance`` 0 (the default) holds each stop the full ``hold_time``.  Without stops,
    ``hold_time`` > 0 is one stop at ``max_sinkage_ratio`` (the push, then a hold of ``hold_time``: a creep
    check, a quasi-static soil must keep the load; 0: no hold).  Each push segment between stops gets
    ``records`` × its share of ``max_sinkage_ratio`` records (at least 1), each hold about as many records per
    second as the push before it.
    """

    wheel: WheelGeometry3D = WheelGeometry3D()
    soil: MpmSoil = field(default_factory=lambda: thesis_soil(density=1700.0))
    dp_match: str = "thesis"
    cells_per_diameter: int = 8
    lateral_refinement: int = 1
    half_length: float = 1.06
    depth: float = 0.53
    half_width: float = 0.53
    max_sinkage_ratio: float = 0.1
    speed: float = 0.05
    friction: float = 0.5
    controls: Controls = Controls(damping=0.05)
    records: int = 40
    hold_time: float = 0.0
    stops: tuple = ()
    level_window: float = 0.1
    level_tolerance: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "stops", check_staircase(self.stops, self.max_sinkage_ratio, self.hold_time,
                                                          self.level_window, self.level_tolerance,
                                                          "IndentationCase3D"))

    @property
    def schedule(self) -> tuple[float, ...]:
        """The stops the run makes (s/d [-]): ``stops``, or without them ``(max_sinkage_ratio,)`` if
        ``hold_time`` > 0 (the single hold after the push), else none."""
        if self.stops:
            return self.stops
        return (self.max_sinkage_ratio,) if self.hold_time > 0.0 else ()


@dataclass(frozen=True)
class HoldStop:
    """One stop of the push-and-hold staircase (:class:`IndentationCase3D` ``stops``).

    Attributes
    ----------
    sinkage_ratio : float
        s/d [-] where the wheel stopped (the push's last step, at most one step of travel past the stop asked).
    arrival_load_ratio : float
        Q/(ρ·g·b·d²) [-] on arrival: the last push record (the pushed load).
    held_load_ratio : float
        Q/(ρ·g·b·d²) [-] at the end of the hold: the mean of the records in its last ``level_window`` (the last
        record when the window is 0).
    kept : float
        held ÷ arrival load [-] (0 if the arrival load is not positive: a wheel not yet in contact).
    hold_time : float
        Time held [s] (``hold_time`` unless it levelled off earlier).
    levelled : bool
        Whether the load levelled off (the ``level_tolerance`` test passed) before ``hold_time``.
    start_time, end_time : float
        Model time [s] at the hold's start and end.
    """

    sinkage_ratio: float
    arrival_load_ratio: float
    held_load_ratio: float
    kept: float
    hold_time: float
    levelled: bool
    start_time: float
    end_time: float

    def to_dict(self) -> dict:
        """JSON-ready (loads rounded to 5 decimals, times to 6)."""
        return {"sinkage_ratio": round(self.sinkage_ratio, 6),
                "arrival_load_ratio": round(self.arrival_load_ratio, 5),
                "held_load_ratio": round(self.held_load_ratio, 5), "kept": round(self.kept, 5),
                "hold_time_s": round(self.hold_time, 6), "levelled": self.levelled,
                "start_time_s": round(self.start_time, 6), "end_time_s": round(self.end_time, 6)}


@dataclass(frozen=True)
class IndentationResult3D:
    """Load–sinkage curve of the indenting 3D wheel.

    Attributes: ``sinkage_ratio`` s/d [-], ``load`` Q [N] of the whole wheel (mean over each record interval),
    ``load_ratio`` Q/(ρ·g·b·d²) [-], ``n_particles``, ``n_steps``, ``wall_time``, ``cpu_time`` [s], ``cell``
    (hx, hz) [m], ``extent`` (:func:`mechanism_extent` of the final state: how far the moved and the yielded
    soil reach, against the block, a check that the block does not confine the mechanism), ``time`` [s] and
    ``kinetic_energy`` [J] (soil of the quarter model) at each record; ``push_time`` [s]: when the wheel first
    stops (the push's end without stops); ``stop_index``: for each record the index of the stop (into
    ``stops``) at which the wheel is held, −1 while it is pushed; ``stops``: the :class:`HoldStop` of each hold.
    """

    sinkage_ratio: np.ndarray
    load: np.ndarray
    load_ratio: np.ndarray
    n_particles: int
    n_steps: int
    wall_time: float
    cpu_time: float
    cell: tuple[float, float]
    extent: dict = field(default_factory=dict)
    time: np.ndarray = field(default_factory=lambda: np.zeros(0))
    kinetic_energy: np.ndarray = field(default_factory=lambda: np.zeros(0))
    push_time: float = 0.0
    stop_index: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    stops: tuple = ()


class _LevelOff:
    """The hold's level-off test (:class:`IndentationCase3D`): called with each record's time [s] and load, True
    once the mean load of the last ``window`` [s] differs from that of the window before by less than
    ``tolerance`` (relative), with at least 2 windows held since ``start`` [s]."""

    def __init__(self, window: float, tolerance: float, start: float) -> None:
        self.window, self.tolerance, self.start = window, tolerance, start
        self.times: list[float] = []
        self.loads: list[float] = []
        self.levelled = False

    def last_mean(self) -> float:
        """Mean load of the records in the last window (the last record for a zero window)."""
        t, q = np.array(self.times), np.array(self.loads)
        return float(q[t > t[-1] - self.window].mean()) if self.window > 0.0 else float(q[-1])

    def __call__(self, time: float, load: float) -> bool:
        self.times.append(time)
        self.loads.append(load)
        w = self.window
        if self.tolerance <= 0.0 or w <= 0.0 or time - self.start < 2.0 * w * (1.0 - 1e-9):
            return False
        t, q = np.array(self.times), np.array(self.loads)
        last, prev = q[t > time - w], q[(t > time - 2.0 * w) & (t <= time - w)]
        if last.size == 0 or prev.size == 0:
            return False
        self.levelled = bool(abs(last.mean() - prev.mean()) < self.tolerance * abs(last.mean()))
        return self.levelled


def mechanism_extent(model: MpmModel3D, sinkage: float, displacement_fractions=(0.02, 0.05, 0.1),
                     plastic_thresholds=(1e-4, 1e-3, 1e-2)) -> dict:
    """How far the indentation mechanism reaches in a 3D quarter model [m], to judge whether the block confines it.

    For each fraction f of ``displacement_fractions``, the particles that moved by more than f × ``sinkage`` (the
    wheel's sinkage [m]); for each threshold of ``plastic_thresholds``, those whose accumulated plastic
    multiplier (:attr:`MpmModel3D.plastic`, strain-like [-]) exceeds it.  Each set gives the largest initial x
    (from the axle plane x = 0), depth below the surface and z (from the mid-plane z = 0) [m] (zeros for an
    empty set).  ``block_m`` is the block's length, depth and half width [m]: a set that reaches a wall (within
    a cell) is confined by it.
    """
    g = model.grid
    x0 = model.x0
    moved = np.linalg.norm(model.x - x0, axis=1)

    def reach(sel):
        if not np.any(sel):
            return [0.0, 0.0, 0.0]
        p = x0[sel]
        return [float(p[:, 0].max()), float(g.depth - p[:, 1].min()), float(p[:, 2].max())]

    return {"block_m": [g.length, g.depth, g.half_width],
            "moved_m": {f"{f:g}": reach(moved > f * sinkage) for f in displacement_fractions},
            "yielded_m": {f"{t:g}": reach(model.plastic > t) for t in plastic_thresholds}}


def run_indentation_3d(case: IndentationCase3D, progress: Progress | None = None) -> IndentationResult3D:
    """Press the 3D wheel into the soil at constant speed and record Q(s) (validation step 3 in 3D), holding it
    at each stop of ``case.schedule`` (the push-and-hold staircase of :class:`IndentationCase3D`)."""
    t0, c0 = _time.perf_counter(), _time.process_time()
    wheel = case.wheel
    d = wheel.diameter
    grid = _grid3d(case.half_length, case.depth, case.half_width, d, case.cells_per_diameter,
                   case.lateral_refinement)
    centre0 = np.array([0.0, grid.depth + wheel.radius])
    # the wheel is held for held[0] < t <= held[1] [s] (set while it runs, once Δt and the stop times are known)
    held = [math.inf, math.inf]
    body = RigidBody(SHAPE_CIRCLE, np.array([wheel.radius, 0.0, 0.0, 0.0]), centre0, mass=1.0, inertia=1.0,
                     vx=lambda t: 0.0, vy=lambda t: 0.0 if held[0] < t <= held[1] else -case.speed,
                     omega=lambda t: 0.0)
    model = MpmModel3D(grid, case.soil, case.controls, body=body, wheel=wheel.shape_params(),
                       contact=ContactLaw(case.friction), initial_stress="geostatic", dp_match=case.dp_match)
    scale = case.soil.density * GRAVITY * wheel.width * d * d
    schedule = case.schedule
    targets = schedule if schedule and schedule[-1] >= case.max_sinkage_ratio else (*schedule,
                                                                                      case.max_sinkage_ratio)
    # progress over the planned steps (every hold at its longest)
    planned = max(case.max_sinkage_ratio * d / case.speed + len(schedule) * case.hold_time, 1e-30)
    done = [0.0]

    def part(duration):
        if progress is None:
            return None
        return lambda f: progress(min(1.0, (done[0] + f * duration) / planned))

    extra = {"time": [], "kinetic_energy": []}
    s_parts, q_parts, idx_parts, stops = [], [], [], []
    n_steps, push_time, previous = 0, None, 0.0
    for i, target in enumerate(targets):
        sunk = float(centre0[1] - body.centre[1])  # [m], 0 at the start
        records = max(1, round(case.records * (target - previous) / case.max_sinkage_ratio))
        previous = target
        t_seg = model.time
        if target * d > sunk:
            s, q, steps = press(model, body, target * d - sunk, case.speed, records, 4.0,
                                part((target * d - sunk) / case.speed), extra=extra)
            s_parts.append(sunk + s)
            q_parts.append(q)
            idx_parts.append(np.full(s.size, -1))
            n_steps += steps
        done[0] += (target * d - sunk) / case.speed
        if i >= len(schedule):
            break
        # the hold: press's "push" of speed × hold_time only sets its longest step count and, with as many
        # records per second as the push before it, its record spacing
        if push_time is None:
            push_time = model.time
        held[0], held[1] = model.time + 0.5 * model.dt, math.inf
        arrival = float(q_parts[-1][-1]) if q_parts else 0.0
        seg_time = max(model.time - t_seg, model.dt)
        n_hold = max(1, round(records * case.hold_time / seg_time))
        start, sunk = model.time, float(centre0[1] - body.centre[1])
        level = _LevelOff(case.level_window, case.level_tolerance, start)
        s, q, steps = press(model, body, case.speed * case.hold_time, case.speed, n_hold, 4.0,
                            part(case.hold_time), extra=extra, until=level)
        held[1] = model.time + 0.5 * model.dt
        done[0] += case.hold_time
        s_parts.append(sunk + s)
        q_parts.append(q)
        idx_parts.append(np.full(s.size, i))
        n_steps += steps
        q_held = level.last_mean()
        stops.append(HoldStop(sunk / d, arrival / scale, q_held / scale, q_held / arrival if arrival > 0 else 0.0,
                              model.time - start, level.levelled, start, model.time))
    if push_time is None:
        push_time = model.time
    s, q = np.concatenate(s_parts), np.concatenate(q_parts)
    return IndentationResult3D(s / d, q, q / scale, model.n_particles, n_steps, _time.perf_counter() - t0,
                               _time.process_time() - c0, (grid.cell, grid.hz),
                               mechanism_extent(model, float(s[-1]) if s.size else 0.0),
                               np.array(extra["time"]), np.array(extra["kinetic_energy"]), push_time,
                               np.concatenate(idx_parts), tuple(stops))


# ----------------------------------------------------------------------------------------------------------------
# 3. rolling (half model)
# ----------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class RollingCase3D:
    """A rigid wheel of width b rolling under a constant vertical load, 3D half model (thesis §3.4).

    Parameters
    ----------
    protocol : RollingCase
        The 2D case supplies the protocol and its checks: load ratio Q/(ρ·g·b·d²), mode (towed / driven), slip,
        velocity, soil block length and depth, start, load ramp and run time [T*], grid ``cells_per_diameter``
        (h along x and y), friction, rotary inertia and vertical damping ratios, numerical controls, steady-state
        window and tolerance, records, frames, side walls, gravity time; its ``wheel.diameter`` is d and its
        ``soil`` the soil.  The 2D rolling default smoothing :data:`~terramech.fe.roll.cases.ROLLING_SMOOTHING`
        (``"block-elastic-apex"``, which the 3D model does not have) runs as
        :data:`~terramech.fe.roll.cases.ROLLING_SMOOTHING_3D` (:func:`rolling_controls_3d`).
    width : float
        Wheel width b [m].
    fillet_ratio : float
        Edge-fillet radius r_f/d [-] (see :class:`WheelGeometry3D`).
    soil_half_width : float
        Half width of the soil block [m] (thesis: 1.0 m wide → 0.5).
    lateral_refinement : int
        z spacing h/k [-] (a finer lateral grid resolves the wheel's half width b/2).
    dp_match : str
        Drucker-Prager match (:func:`terramech.fe.roll.material3d.material_vector_3d`).
    rib_height, rib_width, rib_pitch : float
        Longitudinal treads [m] (:class:`WheelGeometry3D`); lateral lugs come from ``protocol.wheel`` (``lugs``,
        ``lug_height``, ``lug_width``) and span the width.
    """

    protocol: RollingCase = field(default_factory=lambda: RollingCase(cells_per_diameter=8))
    width: float = 0.16
    fillet_ratio: float = 0.05
    soil_half_width: float = 0.5
    lateral_refinement: int = 1
    dp_match: str = "plane_strain"
    rib_height: float = 0.0
    rib_width: float = 0.0
    rib_pitch: float = 0.0

    def __post_init__(self) -> None:
        ctx = "RollingCase3D"
        check_range("lateral_refinement", self.lateral_refinement, 1, 4, high_inclusive=True, context=ctx)
        self.geometry  # validates width and fillet
        if self.soil_half_width < 0.5 * self.width + 0.5 * self.protocol.wheel.diameter:
            raise ParameterError("soil_half_width", self.soil_half_width,
                                 f">= b/2 + d/2 = {0.5 * (self.width + self.protocol.wheel.diameter):.3g} m "
                                 "(room for the soil displaced sideways)", ctx)

    @property
    def geometry(self) -> WheelGeometry3D:
        """The 3D wheel (the protocol wheel's lateral lugs across the width, and the rib)."""
        w = self.protocol.wheel
        return WheelGeometry3D(w.diameter, self.width, self.fillet_ratio, w.lugs, w.lug_height, w.lug_width,
                               self.rib_height, self.rib_width, self.rib_pitch)

    @property
    def wheel(self) -> WheelGeometry:
        """The wheel's cross-section (for :class:`RollingResult`: its ``diameter``)."""
        return self.protocol.wheel

    @property
    def soil(self) -> MpmSoil:
        """The soil."""
        return self.protocol.soil

    @property
    def time_unit(self) -> float:
        """T* = d·√(ρ/E) [s]."""
        return self.protocol.time_unit

    @property
    def load(self) -> float:
        """Vertical load of the whole wheel Q = load_ratio·ρ·g·b·d² [N]."""
        return self.protocol.load * self.width


@dataclass(frozen=True)
class RollingResult3D(RollingResult):
    """:class:`~terramech.fe.roll.cases.RollingResult` of a 3D run: forces [N] and torques [N·m] of the whole
    wheel (not per width), kinetic energy [J] of the half model; ``case`` is the :class:`RollingCase3D` and
    ``cpu_time`` [s] the process time of the run.  Frames hold ``z`` [m] as well."""

    cpu_time: float = 0.0

    def histories(self) -> dict[str, np.ndarray]:
        """The histories as named columns with units (for CSV/JSON)."""
        return {"time [s]": self.time, "x [m]": self.x, "sinkage [m]": self.sinkage,
                "s/d [-]": self.sinkage / self.case.wheel.diameter, "horizontal_force [N]": self.horizontal_force,
                "vertical_force [N]": self.vertical_force, "torque [N m]": self.torque,
                "omega [rad/s]": self.angular_velocity, "slip [-]": self.slip,
                "kinetic_energy [J]": self.kinetic_energy}

    def summary(self) -> dict:
        """Steady state, counts and timings as a JSON-able dict."""
        out = super().summary()
        out.update(width_m=self.case.width, aspect_ratio=self.case.geometry.aspect_ratio, cpu_time_s=self.cpu_time)
        return out


def rolling_controls_3d(controls: Controls) -> Controls:
    """The numerical controls a 3D rolling run uses for the protocol's ``controls``: the same, except that the 2D
    rolling default smoothing ``"block-elastic-apex"`` becomes ``"block-elastic"`` (for ψ = 0 the 3D total-strain
    block, which has no apex ratchet to remove; docs/fe_roll.md "Block-elastic at the apex").  A 3D model given
    ``"block-elastic-apex"`` directly still refuses it (:class:`~terramech.fe.roll.mpm3d.MpmModel3D`)."""
    if controls.smoothing == ROLLING_SMOOTHING:
        return replace(controls, smoothing=ROLLING_SMOOTHING_3D)
    return controls


def run_rolling_3d(case: RollingCase3D, progress: Progress | None = None) -> RollingResult3D:
    """Roll the 3D wheel (thesis §3.4, half model) and return histories, steady state and the deformed surface.

    The protocol is that of :func:`terramech.fe.roll.cases.run_rolling` (velocity from the start, load ramp,
    geostatic start or gravity ramp, the same steady-state criterion :func:`~terramech.fe.roll.cases.steady_state`)
    on the half model: the wheel carries Q/2, mass (Q/2)/g × mass scaling, rotary inertia ``inertia_ratio``·M·R²,
    vertical damping ``wheel_damping`` of critical on the stiffness E·b/2.
    """
    t0, c0 = _time.perf_counter(), _time.process_time()
    pc = case.protocol
    soil, geo = pc.soil, case.geometry
    d, r = geo.diameter, geo.radius
    grid = _grid3d(pc.length, pc.depth, case.soil_half_width, d, pc.cells_per_diameter, case.lateral_refinement,
                   pc.side)
    ctrl = rolling_controls_3d(pc.controls)
    tu = pc.time_unit
    t_grav = pc.gravity_time * tu
    t_load = t_grav + pc.load_ramp * tu
    q_half = 0.5 * case.load
    mass = ctrl.mass_scaling * q_half / GRAVITY
    damp = pc.wheel_damping * 2.0 * math.sqrt(soil.youngs_modulus * 0.5 * geo.width * mass)
    omega = None
    if pc.mode == "driven":
        omega = step_on(-pc.velocity / (r * (1.0 - pc.slip)), t_grav)
    body = RigidBody(SHAPE_CIRCLE, np.array([r, 0.0, 0.0, 0.0]), np.array([pc.start, grid.depth + r]), mass=mass,
                     inertia=pc.inertia_ratio * mass * r * r, vx=step_on(pc.velocity, t_grav), vy=None, omega=omega,
                     fy=ramp(-q_half, t_grav, t_load - t_grav), damping_y=damp)
    model = MpmModel3D(grid, soil, ctrl, body=body, wheel=geo.shape_params(), contact=ContactLaw(pc.friction),
                       initial_stress="zero" if t_grav > 0.0 else "geostatic", dp_match=case.dp_match)
    fields = roll(model, body, pc, grid.depth + r, t_grav, t_load, case.load, 2.0, progress, z_max=0.5 * geo.width)
    return RollingResult3D(*fields[:14], tu, model.n_particles, fields[14], _time.perf_counter() - t0, grid.cell,
                           *fields[15:], case, cpu_time=_time.process_time() - c0)


def summary_json(result: RollingResult3D) -> dict:
    """The summary plus the case's main inputs, JSON-able (for ``terramech fe roll run3d --json``)."""
    out = result.summary()
    pc = result.case.protocol
    out.update(load_ratio=pc.load_ratio, mode=pc.mode, cells_per_diameter=pc.cells_per_diameter,
               lateral_refinement=result.case.lateral_refinement, run_time_T=pc.run_time, length_m=pc.length,
               soil=asdict(pc.soil))
    return out
