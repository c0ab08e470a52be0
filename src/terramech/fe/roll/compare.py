"""Rolling FE steady state beside the semi-analytical wheel model on the same wheel and soil (thesis Fig 6.14).

Thesis §6.3.1 compares, for the cohesive soil of §3.4 and a rigid treadless wheel (b = 0.16 m, d = 0.53 m,
b/d = 0.3), the dimensionless vertical load Q/(ρ·g·b·d²) against the dimensionless **steady-state** sinkage s/d of
the rolling FE wheel and of the semi-analytical model (LSA pressure law, thesis ch. 6).  This module does that
with the plane-strain MPM of :mod:`terramech.fe.roll` and :func:`terramech.solve`.

Soil mapping (FE → invariant parameters, thesis §6.3.1 "same soil").  The FE soil has c, φ, ψ, E, ν, ρ; the
semi-analytical :class:`~terramech.soil.Soil` needs in addition the hardpan depth H, the shear deformation
modulus K and the tyre–soil friction μ:

* c, φ, ρ, E, ν, ψ: taken over unchanged (the LSA law is written in these invariant parameters, thesis Eq 2.24
  family and design note §3);
* H = the FE soil depth (the rigid base of the FE block is the hardpan);
* μ = the FE wheel–soil Coulomb friction (thesis §3.4: 0.5);
* K: not an FE parameter.  Lyasko's K0(φ) (thesis Eq 2.19) holds for 15° <= φ <= 40° only and the thesis used
  "average values found in the literature" (§6.3.1).  The cohesive FE soil (c = 13 kPa at ρ = 2000 kg/m³) is
  thesis Table 6.1's "Wet Clay 1" (c = 13.05 kPa, φ = 1°), whose K = 6 mm is the default here (a parameter).

The thesis additionally calibrated some LSA parameters by optimisation against the FE pressure–sinkage curve
(§7 conclusions); that is ``terramech fit lsa`` and is not done here: the comparison uses the direct mapping.

Operating point.  A towed FE wheel turns freely (zero axle torque); the semi-analytical wheel is solved at the
slip where its torque is zero (found by a root search), so both wheels carry the same load with no drive
torque.  A driven FE wheel has a prescribed slip; the semi-analytical wheel is solved at the same slip.  The
semi-analytical steady sinkage is the dynamic sinkage of thesis Eq 6.6 at that slip (equal to the static sinkage
for i <= 0).  The FE horizontal force (towing force, > 0 resists) is compared with −DP of the semi-analytical
model (DP = thrust − compaction resistance, thesis Eq 6.9).

Plane strain vs the thesis's 3D FE.  The MPM is plane strain: its Q/(ρ·g·b·d²) is Q'/(ρ·g·d²) with Q' the load per
unit width, i.e. an infinitely wide wheel.  The semi-analytical model is solved for the actual width b
(default 0.16 m), W = Q/(ρ·g·b·d²)·ρ·g·b·d².  The two are the same dimensionless load but not the same 3D
problem: the plane-strain soil cannot escape sideways, which the thesis's b/d = 0.3 wheel does (thesis Figs 3.12,
3.13: a wider wheel sinks less).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import brentq

from ...constants import GRAVITY
from ...errors import ConvergenceError, ParameterError, check_range
from ...soil.parameters import Soil
from .cases import RollingCase, RollingResult, run_rolling
from .material import MpmSoil

#: Thesis Table 6.1, "Wet Clay 1" (c = 13.05 kPa, φ = 1°): K = 6 mm, the default shear deformation modulus.
WET_CLAY_SHEAR_MODULUS = 0.006


def invariant_soil(fe_soil: MpmSoil, depth: float, shear_modulus: float = WET_CLAY_SHEAR_MODULUS,
                   tyre_friction: float = 0.5) -> Soil:
    """The semi-analytical (invariant-parameter) soil of an FE soil (mapping in the module docstring).

    Parameters
    ----------
    fe_soil : MpmSoil
        The FE soil (c [Pa], φ, ψ [rad], E [Pa], ν, ρ [kg/m³]).
    depth : float
        FE soil depth [m]; becomes the hardpan depth H.
    shear_modulus : float
        Janosi–Hanamoto shear deformation modulus K [m] (default 6 mm, thesis Table 6.1 wet clays).
    tyre_friction : float
        Wheel–soil friction μ [-] (the FE contact friction).
    """
    return Soil(cohesion=fe_soil.cohesion, friction_angle=fe_soil.friction_angle, density=fe_soil.density,
                youngs_modulus=fe_soil.youngs_modulus, poisson_ratio=fe_soil.poisson_ratio, hardpan_depth=depth,
                shear_modulus=shear_modulus, tyre_friction=tyre_friction, dilation_angle=fe_soil.dilation_angle,
                name="FE soil (mapped)")


@dataclass(frozen=True)
class SemiAnalyticalPoint:
    """The semi-analytical wheel at one load: slip [-], dynamic sinkage ratio s/d [-], static sinkage ratio [-],
    towing force ratio −DP/W [-] and torque [N·m] (0 for a towed wheel, up to the root tolerance)."""

    slip: float
    sinkage_ratio: float
    static_sinkage_ratio: float
    force_ratio: float
    torque: float


def semi_analytical_point(soil: Soil, diameter: float, width: float, load_ratio: float, mode: str = "towed",
                          slip: float = 0.0, **solve_kw) -> SemiAnalyticalPoint:
    """Solve the semi-analytical model (:func:`terramech.solve`) for a wheel of ``diameter`` and ``width`` [m] at
    the load W = load_ratio·ρ·g·b·d² [N]: at zero torque (``mode="towed"``, slip from a root search in
    −0.5…0.5) or at the given ``slip`` (``"driven"``).  ``solve_kw`` go to :func:`terramech.solve`."""
    from ...wheel import RigidWheel, solve

    if mode not in ("towed", "driven"):
        raise ParameterError("mode", mode, "'towed' or 'driven'", "semi_analytical_point")
    wheel = RigidWheel.from_diameter(diameter, width)
    load = load_ratio * soil.density * GRAVITY * width * diameter ** 2
    if mode == "towed":
        def torque(i: float) -> float:
            return float(solve(wheel, soil, load, i, **solve_kw).torque)

        lo, hi = -0.5, 0.5
        t_lo, t_hi = torque(lo), torque(hi)
        if not t_lo < 0.0 < t_hi:
            raise ConvergenceError(f"the semi-analytical torque does not change sign on slip {lo}…{hi} "
                                   f"({t_lo:.4g} … {t_hi:.4g} N·m): no free-rolling point to compare with a "
                                   "towed FE wheel; compare a driven run (--mode driven --slip …) instead")
        slip = brentq(torque, lo, hi, xtol=1e-8)
    res = solve(wheel, soil, load, slip, **solve_kw)
    d = diameter
    return SemiAnalyticalPoint(float(slip), float(res.dynamic_sinkage) / d, float(res.static_sinkage) / d,
                               float(-res.drawbar_pull) / load, float(res.torque))


@dataclass(frozen=True)
class FeSteady:
    """The FE side of one comparison point: a rolling run's steady state and what defines its semi-analytical twin.

    Attributes: ``load_ratio`` Q/(ρgbd²) [-], ``sinkage_ratio`` steady-window mean s/d [-], ``reached`` (the
    steady criterion held), ``force_ratio`` F/Q [-], ``slip`` [-] (window mean), ``soil`` (:class:`MpmSoil`),
    ``diameter`` and ``depth`` [m] (wheel, soil block), ``friction`` [-], ``mode`` and ``prescribed_slip`` [-].
    """

    load_ratio: float
    sinkage_ratio: float
    reached: bool
    force_ratio: float
    slip: float
    soil: MpmSoil
    diameter: float
    depth: float
    friction: float
    mode: str
    prescribed_slip: float

    @classmethod
    def from_result(cls, run: RollingResult) -> "FeSteady":
        """From a finished :func:`run_rolling` result."""
        c, st = run.case, run.steady
        return cls(c.load_ratio, st.sinkage_ratio, st.reached, st.force_ratio, st.slip, c.soil, c.wheel.diameter,
                   c.depth, c.friction, c.mode, c.slip)

    @classmethod
    def from_summary(cls, data: dict) -> "FeSteady":
        """From the ``summary.json`` that ``terramech fe roll run --out DIR`` writes (keys ``summary``, ``case``)."""
        try:
            sm, c = data["summary"], data["case"]
            soil = MpmSoil(**c["soil"])
            return cls(float(c["load_ratio"]), float(sm["sinkage_ratio"]), bool(sm["reached"]),
                       float(sm["force_ratio"]), float("nan" if sm["slip"] is None else sm["slip"]), soil,
                       float(c["wheel"]["diameter"]), float(c["depth"]), float(c["friction"]), str(c["mode"]),
                       float(c["slip"]))
        except (KeyError, TypeError) as exc:
            raise ParameterError("summary", f"missing {exc}", "a summary.json written by 'terramech fe roll run "
                                 "--out DIR' (keys 'summary' and 'case')", "FeSteady.from_summary") from None


@dataclass(frozen=True)
class ComparisonCase:
    """Rolling FE runs at several loads beside the semi-analytical wheel (thesis Fig 6.14).

    Parameters
    ----------
    rolling : RollingCase
        Template FE case (soil, wheel, mode, slip, resolution, protocol); its ``load_ratio`` is replaced by each
        of ``load_ratios``.
    load_ratios : tuple of float
        Q/(ρ·g·b·d²) [-] (the thesis's rolling case is 1.9).
    width : float
        Wheel width b [m] of the semi-analytical wheel (thesis: 0.16 m, b/d = 0.3).
    shear_modulus : float
        K [m] of the mapped soil (see :func:`invariant_soil`).
    """

    rolling: RollingCase = field(default_factory=RollingCase)
    load_ratios: tuple[float, ...] = (1.0, 1.45, 1.9)
    width: float = 0.16
    shear_modulus: float = WET_CLAY_SHEAR_MODULUS

    def __post_init__(self) -> None:
        if len(self.load_ratios) == 0:
            raise ParameterError("load_ratios", self.load_ratios, "at least one load ratio", "ComparisonCase")
        for q in self.load_ratios:
            check_range("load_ratio", q, 0.0, None, low_inclusive=False, context="ComparisonCase")
        check_range("width", self.width, 0.0, None, low_inclusive=False, unit="m", context="ComparisonCase")


@dataclass(frozen=True)
class ComparisonResult:
    """Side-by-side steady states, one entry per load ratio.

    Attributes: ``fe`` (:class:`FeSteady` per load), ``sa`` (:class:`SemiAnalyticalPoint` per load), ``soil``
    the mapped invariant soil of the first point, ``width`` [m] and ``shear_modulus`` [m] of the semi-analytical
    side, ``fe_runs`` the :class:`RollingResult` objects when the FE runs were made here (else empty).
    """

    fe: list
    sa: list
    soil: Soil
    width: float
    shear_modulus: float
    fe_runs: list

    @property
    def load_ratio(self) -> np.ndarray:
        """Q/(ρgbd²) [-] per point."""
        return np.array([p.load_ratio for p in self.fe])

    @property
    def fe_sinkage_ratio(self) -> np.ndarray:
        """FE steady s/d [-] per point."""
        return np.array([p.sinkage_ratio for p in self.fe])

    @property
    def fe_steady(self) -> np.ndarray:
        """Whether the FE steady criterion held, per point."""
        return np.array([p.reached for p in self.fe], dtype=bool)

    @property
    def sa_sinkage_ratio(self) -> np.ndarray:
        """Semi-analytical s/d [-] per point."""
        return np.array([p.sinkage_ratio for p in self.sa])

    def columns(self) -> dict[str, np.ndarray]:
        """The comparison table (named columns with units)."""
        return {"Q/(rho g b d^2) [-]": self.load_ratio,
                "FE s/d [-]": self.fe_sinkage_ratio,
                "FE steady [-]": self.fe_steady.astype(float),
                "SA s/d [-]": self.sa_sinkage_ratio,
                "SA static s/d [-]": np.array([p.static_sinkage_ratio for p in self.sa]),
                "(SA - FE)/FE [-]": relative_difference(self),
                "FE F/Q [-]": np.array([p.force_ratio for p in self.fe]),
                "SA -DP/W [-]": np.array([p.force_ratio for p in self.sa]),
                "FE slip [-]": np.array([p.slip for p in self.fe]),
                "SA slip [-]": np.array([p.slip for p in self.sa])}


def compare_semi_analytical(fe: list, width: float = 0.16, shear_modulus: float = WET_CLAY_SHEAR_MODULUS,
                            **solve_kw) -> ComparisonResult:
    """Put FE rolling steady states beside the semi-analytical model on the same wheel, soil and mode.

    ``fe`` holds :class:`FeSteady` records or :class:`RollingResult` objects.  Each point's soil, wheel
    diameter, soil depth, friction, mode, slip and load ratio define its semi-analytical twin
    (:func:`invariant_soil`, :func:`semi_analytical_point`).  ``solve_kw`` go to :func:`terramech.solve`.
    """
    if not fe:
        raise ParameterError("fe", fe, "at least one rolling result", "compare_semi_analytical")
    runs = [r for r in fe if isinstance(r, RollingResult)]
    points = [FeSteady.from_result(r) if isinstance(r, RollingResult) else r for r in fe]
    sa, soils = [], []
    for p in points:
        soil = invariant_soil(p.soil, p.depth, shear_modulus, p.friction)
        soils.append(soil)
        sa.append(semi_analytical_point(soil, p.diameter, width, p.load_ratio, p.mode, p.prescribed_slip,
                                        **solve_kw))
    return ComparisonResult(points, sa, soils[0], width, shear_modulus, runs)


def run_comparison(case: ComparisonCase, progress=None) -> ComparisonResult:
    """Run the FE rolling case at each load ratio and compare it with the semi-analytical model (Fig 6.14)."""
    runs = []
    n = len(case.load_ratios)
    for k, q in enumerate(case.load_ratios):
        sub = None if progress is None else (lambda f, k=k: progress((k + f) / n))
        runs.append(run_rolling(replace(case.rolling, load_ratio=q), progress=sub))
    return compare_semi_analytical(runs, case.width, case.shear_modulus)


def comparison_figure(res: ComparisonResult):
    """Thesis Fig 6.14: Q/(ρgbd²) against steady s/d, FE (filled: steady criterion met; open: not) and
    semi-analytical."""
    from ...figures._io import new_figure

    fig, ax = new_figure("Rolling rigid wheel, steady state: MPM vs semi-analytical (thesis Fig 6.14)",
                         "steady-state sinkage s/d [-]", "Q/(ρ g b d²) [-]")
    q = res.load_ratio
    s_fe = res.fe_sinkage_ratio
    s_sa = res.sa_sinkage_ratio
    order = np.argsort(q)
    ax.plot(s_sa[order], q[order], "-o", label="semi-analytical (LSA, thesis ch. 6)")
    ax.plot(s_fe[order], q[order], "--", color="C1")
    ax.plot(s_fe[res.fe_steady], q[res.fe_steady], "s", color="C1", label="MPM plane strain, steady")
    if np.any(~res.fe_steady):
        ax.plot(s_fe[~res.fe_steady], q[~res.fe_steady], "s", mfc="none", color="C1",
                label="MPM, steady criterion not met (last-window mean)")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.legend()
    return fig


def relative_difference(res: ComparisonResult) -> np.ndarray:
    """(s_SA − s_FE)/s_FE per load [-] (NaN where the FE sinkage is not positive)."""
    s_fe = res.fe_sinkage_ratio
    s_sa = res.sa_sinkage_ratio
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(s_fe > 0.0, (s_sa - s_fe) / s_fe, math.nan)
