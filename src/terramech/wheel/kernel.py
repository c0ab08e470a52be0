"""Fast wheel-force kernel: Gauss–Legendre panels instead of 1000 segments (design note §5–§7, issue 5).

The thesis scheme (:func:`terramech.wheel.solve`) samples the force integrands of :mod:`terramech.wheel.stress`
at the mid points of N = 1000 equal segments and bisects (the solver: Brent) on the load.  The integrands are smooth on
each side of the angle of maximum stress θM, except near the two ends of the contact, where the local sinkage
goes to zero and the pressure law has a boundary layer (LSA: the elastic term, a near pole a few µm of sinkage
away; Bekker/Reece: zⁿ).  This module integrates the *same* integrands with

- two intervals per rigid circle, [θr, θM] and [θM, θ0] (one for the static distribution, [0, θs]), each with
  Gauss–Legendre panels geometrically graded towards the end where the local sinkage vanishes (hp-grading:
  exponential convergence for end-point singularities and near poles, :func:`graded_rule`);
- in the thesis's ``segment`` plate mode the plate size is part of the integrand: a segment of the N-segment
  scheme centred on θ has the length B(θ) = R·(sin(θ + Δ/2) − sin(θ − Δ/2)), Δ = span/N, so the kernel
  integrates ∫ f(θ; B(θ)) dθ with the N of the scheme (``segments``) as a parameter, i.e. it converges to what
  the N-segment scheme approximates, not to a different model;
- the Gauss panel that holds a kink of the integrand (shear reversal under skid, the rubber friction cap) is
  split there;
- a bracketed, safeguarded secant (Newton with secant slope, bisection fall-back) on ln Fz(ln z) for the static
  (and, with ``vertical_balance="enforce"``, the dynamic) sinkage, with an optional warm start;
- batch evaluation over arrays of loads, slips, slip angles (and a sequence of soils: one problem per distinct
  soil) with no Python loop per operating point.

Two back-ends give the same numbers (to rounding): ``"numpy"`` evaluates the stress functions of
:mod:`terramech.wheel.stress` on arrays (points × nodes); ``"numba"`` (optional extra ``fast``) runs compiled
copies of the same functions (:mod:`terramech.wheel._compiled`, each tested against its :mod:`~.stress`
original) in a loop over points; it is what makes one operating point cost microseconds.

The accuracy parameter ``accuracy`` is the target relative error of the integrals (default 1e-5, achieved
errors on the thesis soils and option cases 5e-8 … 4e-5); it sets the grading depth (or, at >= 1e-6, the sinh
end panels) and the number of nodes.  See docs/kernel.md.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import MISSING, dataclass, field, fields, replace
from functools import lru_cache
from typing import Any, Callable

import numpy as np

from ..errors import ConvergenceError, ParameterError, SoilFailureError, check_range
from . import stress as st
from . import solver as _solver
from .geometry import PneumaticTyre, RigidWheel, TreadedWheel, tread_of
from .lateral import bulldozing_force
from .pneumatic import substitute_radius
from .result import SolveOptions, WheelResult
from .treads import VoidsNotFilledWarning, surface_contact

BACKENDS = ("auto", "numpy", "numba")
DEFAULT_ACCURACY = 1e-5
_FORCES = st.INTEGRANDS
_TINY = np.finfo(float).tiny
ROOT_RTOL = 1e-11  # relative tolerance |F − W|/W of the sinkage searches
# ... of the dynamic one under vertical_balance="enforce": tighter, so that the back-ends, which start it from
# different values (the compiled loop from the neighbouring slips), agree to ~1e-13
DYNAMIC_ROOT_RTOL = 1e-13
JUMP_TOL = 1e-8  # |ln F − ln W| left when the bracket has collapsed: above it, F jumps over W (no root)
GUESS_POINTS = 24  # sinkages in the table of the static force (start values)
_Z_FLOOR = 1e-12  # smallest sinkage of the root bracket, relative to the radius (as the solver)


# ------------------------------------------------------------------------------------------------------ quadrature
@dataclass(frozen=True)
class Rule:
    """A quadrature rule on [0, 1] graded towards x = 1: nodes ``x`` and weights ``w`` (sum 1).

    Attributes
    ----------
    x, w : ndarray
        Nodes and weights, float arrays of the same length (read-only).
    accuracy : float
        The target relative error the rule was built for.
    panels : ndarray
        One row per Gauss panel, in the order of ``x``: [x_lo, x_hi, first node index, node count, the panel's
        Gauss nodes on [0, 1] (padded), their weights (padded with 0), d (> 0: a sinh panel)]; a kink inside a
        panel is handled by splitting that panel only (:func:`_interval`).  Then n_max rows (x_lo = x_hi = inf)
        holding the Gauss rules of orders 1 … n_max, for the pieces of a split sinh panel (:func:`_piece_orders`).
    """

    x: np.ndarray
    w: np.ndarray
    accuracy: float
    panels: np.ndarray = field(default=None, repr=False)

    @property
    def size(self) -> int:
        """Number of nodes."""
        return int(self.x.size)


def _rule_parameters(accuracy: float) -> tuple[int, int, float, int, float]:
    """(nodes on the bulk panel, number of graded panels, grading ratio σ, fewest nodes on a panel, nodes
    dropped per level).

    Tuned on the thesis soils and wheels (benchmarks/bench_kernel.py prints the achieved errors): the bulk panel
    needs ~log(1/accuracy)/(2 ln ρ) nodes (ρ ≈ 2.3 for a singularity at the graded end and σ = 0.15); the graded
    panels go down to a relative size ~10·accuracy, below which whatever the integrand does contributes less
    than ~accuracy of the integral (it is bounded, and the panel's two nodes still integrate it).  (At
    ``accuracy >= SINH_MIN_ACCURACY`` only the bulk panel's count is used: the rest is sinh end panels,
    :func:`graded_rule`.)  Graded all the way at accuracy 1e-5: 27 nodes per interval (7 on the bulk panel, 6 graded panels), worst achieved error 1.9e-5 on torque,
    1.5e-5 on sinkage over the thesis soils and the option cases (grading two levels deeper, 31 nodes, gave the
    same errors; a 6-node bulk panel, 9e-5 on sinkage, and σ = 0.1, 7e-5, came too close to the 1e-4 target).
    """
    digits = -math.log10(accuracy)
    sigma = 0.15
    levels = max(1, int(math.ceil(math.log(10.0 * accuracy) / math.log(sigma))))
    n_bulk = max(3, int(math.ceil(0.9 * digits + 2)))
    n_min = 2 if digits <= 6 else 3
    return n_bulk, levels, sigma, n_min, 1.0


#: Below this accuracy target the rule is graded geometrically all the way; at and above it the graded panels
#: are replaced by one Gauss panel in u, s = d·sinh(u) (d = SINH_SCALE: the LSA law's pole lies ~1e-4…1e-3 of
#: the interval beyond its end), which resolves that boundary layer with fewer nodes (docs/kernel.md).
SINH_MIN_ACCURACY = 1e-6
SINH_SCALE = 3e-4
SINH_PANELS = 2  # equal parts of the u range
SINH_NODES = 1.2  # nodes per sinh panel per digit of accuracy


def _sinh_nodes(s_a: Any, s_b: Any, scale: Any, t01: np.ndarray, w01: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Nodes x = 1 − s and weights of Gauss in u = asinh(s/d) over s ∈ [s_b, s_a] (any order; arrays broadcast as
    (pieces, 1) against the Gauss nodes ``t01``/weights ``w01`` on [0, 1])."""
    u_a, u_b = np.arcsinh(s_a / scale), np.arcsinh(s_b / scale)
    u = u_b + (u_a - u_b) * t01
    return 1.0 - scale * np.sinh(u), scale * np.cosh(u) * np.abs(u_a - u_b) * w01


@lru_cache(maxsize=32)
def graded_rule(accuracy: float = DEFAULT_ACCURACY) -> Rule:
    """Composite Gauss–Legendre rule on [0, 1], geometrically graded towards x = 1 (hp-grading).

    With s = 1 − x the panels are [σ^(k+1), σ^k] (k = 0 … K−1) and [0, σ^K]; the node count falls by one per
    level from the bulk panel's.  This resolves an end-point singularity (zⁿ of Bekker's law) or a near pole
    (the LSA law's elastic term at small local sinkage) at a cost that grows with log(1/accuracy) only.
    For ``accuracy >= SINH_MIN_ACCURACY`` (the default 1e-5 included) the graded panels on [0, σ] are replaced
    by SINH_PANELS Gauss panels in u = asinh(s/d), d = SINH_SCALE, of ⌈SINH_NODES·log10(1/accuracy)⌉ nodes
    each (19 nodes in all at 1e-5 instead of 27; a kink in such a panel is split in u, :func:`_interval`).
    The last column of ``panels`` holds d (0: a plain Gauss panel).

    Parameters
    ----------
    accuracy : float
        Target relative error, ``1e-14 <= accuracy <= 1e-2``.
    """
    accuracy = check_range("accuracy", accuracy, 1e-14, 1e-2, high_inclusive=True, unit="- (relative error)")
    n_bulk, levels, sigma, n_min, drop = _rule_parameters(accuracy)
    if accuracy >= SINH_MIN_ACCURACY:  # bulk panel, then one sinh-mapped panel on [0, σ] (SINH_SCALE)
        u_max = math.asinh(sigma / SINH_SCALE)
        s_edges = [sigma] + [SINH_SCALE * math.sinh(u_max * (1.0 - (k + 1) / SINH_PANELS))
                             for k in range(SINH_PANELS)]
        n_sinh = int(math.ceil(SINH_NODES * -math.log10(accuracy)))
        specs = [(1.0, sigma, n_bulk, 0.0)] + [(s_edges[k], s_edges[k + 1], n_sinh, SINH_SCALE)
                                               for k in range(SINH_PANELS)]
    else:
        edges = [sigma ** k for k in range(levels + 1)] + [0.0]  # s-edges, decreasing: 1, σ, σ², …, σ^K, 0
        specs = [(edges[k], edges[k + 1], max(n_min, n_bulk - int(drop * k)), 0.0) for k in range(levels + 1)]
    n_max = max(spec[2] for spec in specs)
    xs, ws, rows, start = [], [], [], 0
    for s_hi, s_lo, size, scale in specs:  # in increasing x: the bulk panel first
        t, wt = np.polynomial.legendre.leggauss(size)
        t01, w01 = 0.5 * (t + 1.0), 0.5 * wt
        x_lo, x_hi = 1.0 - s_hi, 1.0 - s_lo
        if scale > 0.0:
            xp, wp = _sinh_nodes(s_hi, s_lo, scale, t01, w01)
        else:
            xp, wp = x_lo + (x_hi - x_lo) * t01, (x_hi - x_lo) * w01
        order = np.argsort(xp)
        xs.append(xp[order])
        ws.append(wp[order])
        pad = n_max - size
        rows.append(_panel_row(x_lo, x_hi, start, t01, w01, n_max, scale))
        start += size
    for order in range(1, n_max + 1):  # Gauss rules of every order (the pieces of a split sinh panel)
        t, wt = np.polynomial.legendre.leggauss(order)
        rows.append(_panel_row(math.inf, math.inf, 0, 0.5 * (t + 1.0), 0.5 * wt, n_max, 0.0))
    x, w, panels = np.concatenate(xs), np.concatenate(ws), np.array(rows)
    for a in (x, w, panels):
        a.setflags(write=False)
    return Rule(x, w, accuracy, panels)


def _panel_row(x_lo: float, x_hi: float, start: int, t01: np.ndarray, w01: np.ndarray, n_max: int,
               scale: float) -> np.ndarray:
    """A row of ``Rule.panels``: [x_lo, x_hi, first node, node count, Gauss nodes on [0, 1] (padded with 0.5),
    weights (padded with 0), d]."""
    pad = n_max - t01.size
    return np.concatenate(([x_lo, x_hi, start, t01.size], t01, np.full(pad, 0.5), w01, np.zeros(pad), [scale]))


#: A piece of a split sinh panel that lies within u = asinh(s/d) <= SINH_THIN_U of the end of the contact
#: (s <= ~0.1·d: the rubber-friction cap's layer at θr on sand, 1e-9…3e-5 of the interval) gets SINH_THIN_NODES
#: Gauss nodes instead of the panel's (kernel6, :func:`_piece_orders`).
SINH_THIN_U = 0.1
SINH_THIN_NODES = 2


def _piece_orders(size: Any, u_far: Any) -> Any:
    """Node count of a piece of a split sinh panel of ``size`` nodes whose far side from the end of the contact
    is at u = ``u_far``: SINH_THIN_NODES in the thin layer u_far <= SINH_THIN_U, else the panel's.  There the
    piece is shorter than a tenth of the LSA pole's distance beyond the end (~d or more), so the integrand is
    nearly linear on it (2-node Gauss error ~(s/δ)⁴ of a piece worth <= ~3e-5 of the interval's integral).
    (Nodes in proportion to a piece's u share were tried: 4.5e-5 on a drawbar pull, Sand 1 at slip −0.35 — a
    piece that holds the pole's layer needs the panel's nodes.)"""
    return np.where(u_far <= SINH_THIN_U, SINH_THIN_NODES, size).astype(int)


# ---------------------------------------------------------------------------------------------- integrand (NumPy)
def plate_at(mode: str, theta: np.ndarray, step: Any, theta0: Any, theta_r: Any, radius: Any,
             width: float) -> tuple[np.ndarray, np.ndarray]:
    """Plate sides (B, L) [m] the pressure law gets at angle θ (design note §5.2).

    ``segment``: the segment of the N-segment scheme centred on θ, B = R·(sin(θ + Δ/2) − sin(θ − Δ/2)) with
    Δ = ``step`` = span/N (:func:`~.stress.segment_length`, as the solver's segments); ``patch``: the contact
    patch; ``width``: B = wheel width.  The solver's plate choice, written for a continuous θ.
    """
    if mode == "segment":
        half = 0.5 * np.asarray(step, dtype=float)
        length = st.segment_length(theta - half, theta + half, radius)
        # At θ → π/2 (sinkage = radius, only reached by the failure check at the cap) B(θ) rounds to 0.
        return st.plate_sides(np.maximum(length, _TINY), width)
    patch = st.patch_length(theta0, theta_r, radius)
    if mode == "patch":
        return st.plate_sides(patch, width)
    return np.full_like(patch, width), np.maximum(patch, width)


def _col(a: Any) -> np.ndarray:
    return np.asarray(a, dtype=float)[:, None]


def static_force_numpy(z: np.ndarray, radius: np.ndarray, width: float, law: st.PressureLaw, plate: str,
                       segments: int, rule: Rule) -> np.ndarray:
    """Static vertical force Fz [N] (thesis Eq 6.4) of rigid circles ``radius`` sunk ``z``, 1-D arrays."""
    theta_s = st.contact_angle(z, radius)
    ts, r = _col(theta_s), _col(radius)
    theta = ts * rule.x
    b_side, l_side = plate_at(plate, theta, ts / segments, ts, -ts, r, width)
    sigma = st.normal_stress(theta, ts, 0.0, -ts, r, b_side, l_side, law)
    f = st.force_integrands(theta, sigma, 0.0, 0.0)["vertical_force"]
    return 2.0 * radius * width * theta_s * (f @ rule.w)


#: A kink is located by Illinois (regula falsi) iterations to this fraction of its distance from the interval's
#: graded end (where the local sinkage vanishes), at least KINK_FLOOR of the interval (at most KINK_ITER
#: iterations).  The integrand's slope jumps there, so a position error δ costs ~|jump|·δ² (~1e-14 of the
#: integral in the bulk); near the graded end, where a rubber-friction kink can sit 1e-7 of the interval from
#: θr, the pieces' quadrature error moves with the kink (~1e-6·δ/s relative), so the tolerance is relative to
#: that distance s: a location to 1e-7 of s keeps both back-ends, which locate it differently (the compiled loop
#: starts from the neighbouring slip's kink), within ~1e-13 of each other.
KINK_RTOL = 1e-7
KINK_FLOOR = 1e-15
KINK_ITER = 60
#: Most kinks looked for in one interval.
KINK_MAX = 4


class _Stresses:
    """The stress functions of :mod:`~.stress` at angles θ of one rigid circle (points × nodes arrays)."""

    def __init__(self, radius: np.ndarray, width: float, t0: np.ndarray, tm: np.ndarray, tr: np.ndarray,
                 slip: np.ndarray, alpha: np.ndarray, law: st.PressureLaw, options: SolveOptions,
                 friction_cap: float | None) -> None:
        self.r, self.width, self.t0, self.tm, self.tr = radius, width, t0, tm, tr
        self.slip, self.alpha, self.law, self.options = slip, alpha, law, options
        # friction cap μ per point, (points, 1), inf: none (the solver's convention)
        self.cap = np.full(slip.shape, np.inf) if friction_cap is None else \
            np.broadcast_to(np.asarray(friction_cap, dtype=float).reshape(-1, 1), slip.shape)
        self.shear_par = _solver.shear_parameters(law.soil)

    def take(self, rows: np.ndarray) -> "_Stresses":
        """The same circle for a subset of the points."""
        return _Stresses(self.r[rows], self.width, *(a[rows] for a in (
            self.t0, self.tm, self.tr, self.slip, self.alpha)), self.law, self.options, self.cap[rows])

    def at(self, theta: np.ndarray, cap: bool = True) -> tuple[np.ndarray, ...]:
        """(σ, jx, τx, τy) at θ (shape (points, m)); ``cap=False``: soil shear without the friction cap."""
        b_side, l_side = plate_at(self.options.plate, theta, (self.t0 - self.tr) / self.options.segments, self.t0,
                                  self.tr, self.r, self.width)
        sigma = st.normal_stress(theta, self.t0, self.tm, self.tr, self.r, b_side, l_side, self.law)
        jx = st.longitudinal_shear_displacement(theta, self.t0, self.slip, self.r)
        jy = st.lateral_shear_displacement(theta, self.t0, self.slip, self.alpha, self.r)
        c, phi, kx, ky = self.shear_par
        tau_x, tau_y = st.shear_stress(sigma, jx, jy, c, phi, kx, ky, self.cap if cap else None)
        return sigma, jx, tau_x, tau_y

    def switches(self, theta: np.ndarray) -> np.ndarray:
        """Functions whose sign changes are the integrand's kinks, shape (2, points, m).

        jx (|jx| in the shear law: a skidding wheel's shear changes sign inside the contact) and, with a friction
        cap, τ_soil − μ·σ (the min of the cap, tread-block surface).
        """
        sigma, jx, tx, ty = self.at(theta, cap=False)
        limited = np.isfinite(self.cap)
        cap = np.where(limited, np.hypot(tx, ty) - np.where(limited, self.cap, 0.0) * sigma, 1.0)
        return np.stack(np.broadcast_arrays(jx, cap))


def _integrals(fields: _Stresses, theta: np.ndarray, weight: np.ndarray) -> dict[str, np.ndarray]:
    """Per-node weighted force integrands (points × nodes) at θ (:func:`~.stress.force_integrands`)."""
    sigma, _, tau_x, tau_y = fields.at(theta)
    f = st.force_integrands(theta, sigma, tau_x, tau_y)
    return {name: f[name] * weight for name in _FORCES}


def _kinks(fields: _Stresses, theta: np.ndarray, lo: np.ndarray, hi: np.ndarray,
           sample_hi: bool) -> tuple[np.ndarray, np.ndarray]:
    """Kinks inside the intervals: (point index, θ) of each, at most KINK_MAX per point (the first in θ).

    Sign changes of the switch functions between neighbouring nodes ``theta`` and the interval's ends (``lo``;
    ``hi`` with ``sample_hi``: not at θ0, where both switches vanish), located by Illinois iterations.  A kink
    between an end and the first node (e.g. the friction cap taking over just in front of θM) is found too.
    """
    ends = (lo[:, None], theta, hi[:, None]) if sample_hi else (lo[:, None], theta)
    theta = np.concatenate(ends, axis=1)
    order = np.argsort(theta, axis=1)
    th = np.take_along_axis(theta, order, axis=1)
    sw = fields.switches(th)
    change = (np.sign(sw[:, :, 1:]) * np.sign(sw[:, :, :-1])) < 0.0  # (2, points, m-1)
    if not change.any():
        return np.zeros(0, dtype=int), np.zeros(0)
    kind, rows, cols = np.nonzero(change)
    a, b = th[rows, cols], th[rows, cols + 1]
    fa, fb = sw[kind, rows, cols], sw[kind, rows, cols + 1]
    end = (lo if sample_hi else hi)[rows]  # the graded end: θr (rear interval, sampled at hi), θ0
    floor = KINK_FLOOR * (hi - lo)[rows]
    sub = fields.take(rows)
    done = np.zeros(a.shape, dtype=bool)
    for _ in range(KINK_ITER):  # Illinois, vectorised over all the kinks of all the points
        c = np.where(done, b, b - fb * (b - a) / np.where(done, 1.0, fb - fa))
        fc = sub.switches(c[:, None])[kind, np.arange(c.size), 0]
        same = np.sign(fc) == np.sign(fb)
        live = ~done
        a, fa = np.where(live & ~same, b, a), np.where(live, np.where(same, 0.5 * fa, fb), fa)
        b, fb = np.where(live, c, b), np.where(live, fc, fb)
        done |= (np.abs(b - a) <= np.maximum(KINK_RTOL * np.abs(b - end), floor)) | (fc == 0.0)
        if done.all():
            break
    order = np.lexsort((b, rows))
    rows, b = rows[order], b[order]
    rank = np.arange(rows.size) - np.searchsorted(rows, rows)  # 0, 1, … within each point
    keep = rank < KINK_MAX
    return rows[keep], b[keep]


def _interval(fields: _Stresses, lo: np.ndarray, hi: np.ndarray, toward_hi: bool,
              rule: Rule) -> dict[str, np.ndarray]:
    """Force integrals over [lo, hi] (points,), with the graded rule oriented towards the vanishing-sinkage end.

    A Gauss panel that contains a kink of the integrand (shear reversal under skid, the rubber friction cap) is
    replaced by Gauss rules of the same order on its pieces between the kinks; the other panels are kept.
    """
    length = (hi - lo)[:, None]
    theta = lo[:, None] + length * rule.x if toward_hi else hi[:, None] - length * rule.x
    contrib = _integrals(fields, theta, length * rule.w)
    sums = {name: v.sum(axis=1) for name, v in contrib.items()}
    rows, kink = _kinks(fields, theta, lo, hi, not toward_hi)
    if rows.size == 0:
        return sums
    pan = rule.panels
    n_max = (pan.shape[1] - 5) // 2
    span = (hi - lo)[rows]
    xk = (kink - lo[rows]) / span if toward_hi else (hi[rows] - kink) / span
    panel = np.clip(np.searchsorted(pan[:, 0], xk, side="right") - 1, 0, pan.shape[0] - 1)
    # θ range of each kink's panel
    e_lo, e_hi = pan[panel, 0], pan[panel, 1]
    if toward_hi:
        p_lo, p_hi = lo[rows] + span * e_lo, lo[rows] + span * e_hi
    else:
        p_lo, p_hi = hi[rows] - span * e_hi, hi[rows] - span * e_lo
    order = np.lexsort((kink, panel, rows))  # kinks of one panel of one point are consecutive, in θ
    rows, kink, panel, p_lo, p_hi = rows[order], kink[order], panel[order], p_lo[order], p_hi[order]
    first = np.ones(rows.size, dtype=bool)
    first[1:] = (rows[1:] != rows[:-1]) | (panel[1:] != panel[:-1])
    last = np.ones(rows.size, dtype=bool)
    last[:-1] = first[1:]
    prev = np.where(first, p_lo, np.roll(kink, 1))
    # pieces: [prev, kink] for every kink, [kink, panel end] after the last kink of a panel
    a = np.concatenate((prev, kink[last]))
    b = np.concatenate((kink, p_hi[last]))
    prow = np.concatenate((rows, rows[last]))
    ppan = np.concatenate((panel, panel[last]))
    t, wt = pan[ppan, 4:4 + n_max], pan[ppan, 4 + n_max:4 + 2 * n_max]
    theta_p, weight_p = a[:, None] + (b - a)[:, None] * t, (b - a)[:, None] * wt
    scale = pan[ppan, -1]
    mapped = scale > 0.0
    if mapped.any():  # a piece of a sinh panel: Gauss in u = asinh(s/d), s the distance to the graded end
        length_p = (hi - lo)[prow[mapped]][:, None]
        end = (hi if toward_hi else lo)[prow[mapped]][:, None]
        d = scale[mapped, None]
        s_a, s_b = np.abs(a[mapped, None] - end) / length_p, np.abs(b[mapped, None] - end) / length_p
        n_piece = _piece_orders(pan[ppan[mapped], 3:4], np.maximum(np.arcsinh(s_a / d), np.arcsinh(s_b / d)))
        g = pan.shape[0] - n_max + n_piece[:, 0] - 1  # the Gauss rows of Rule.panels
        x_p, w_p = _sinh_nodes(s_a, s_b, d, pan[g, 4:4 + n_max], pan[g, 4 + n_max:4 + 2 * n_max])
        s_p = 1.0 - x_p
        theta_p[mapped] = end - length_p * s_p if toward_hi else end + length_p * s_p
        weight_p[mapped] = length_p * w_p
    piece = _integrals(fields.take(prow), theta_p, weight_p)
    # scan contributions of the replaced panels
    g_rows, g_pan = rows[first], panel[first]
    idx = np.arange(rule.size)
    in_panel = (idx >= pan[g_pan, 2:3]) & (idx < pan[g_pan, 2:3] + pan[g_pan, 3:4])
    n = lo.size
    for name in _FORCES:
        sums[name] = sums[name] + np.bincount(prow, piece[name].sum(axis=1), minlength=n) \
            - np.bincount(g_rows, (contrib[name][g_rows] * in_panel).sum(axis=1), minlength=n)
    return sums


def surface_forces_numpy(radius: np.ndarray, width: float, z: np.ndarray, slip: np.ndarray, alpha: np.ndarray,
                         law: st.PressureLaw, options: SolveOptions, friction_cap: Any,
                         rule: Rule) -> dict[str, np.ndarray]:
    """Forces [N, N·m] and angles of one rigid circle at dynamic sinkages ``z`` (1-D arrays of points).

    The kernel counterpart of :func:`terramech.wheel.solver.surface_forces`: same stress functions, graded
    Gauss–Legendre panels on [θr, θM] and [θM, θ0], each split where the integrand has a kink (zero of the shear
    displacement under skid, the rubber friction cap).  Points with ``z <= 0`` give zero forces.
    ``friction_cap``: μ, one μ per point (``inf``: none) or ``None``, as the solver's.
    """
    radius = np.broadcast_to(np.asarray(radius, dtype=float), z.shape)
    theta0, theta_m, theta_r = _solver.contact_angles(z, slip, radius, options.a0, options.a1, options.kr)
    out = {k: np.zeros(z.shape) for k in _FORCES}
    out.update(entry_angle=theta0, max_stress_angle=theta_m, exit_angle=theta_r)
    touch = z > 0.0
    if not touch.any():
        return out
    t0, tm, tr, r, i, a = (_col(v[touch]) for v in (theta0, theta_m, theta_r, radius, slip, alpha))
    cap = None if friction_cap is None else np.broadcast_to(np.asarray(friction_cap, dtype=float), z.shape)[touch]
    fields = _Stresses(r, width, t0, tm, tr, i, a, law, options, cap)
    rb = r[:, 0] * width
    for lo, hi, toward_hi in ((tr[:, 0], tm[:, 0], False), (tm[:, 0], t0[:, 0], True)):
        sums = _interval(fields, lo, hi, toward_hi, rule)
        for name in _FORCES:
            scale = rb * (r[:, 0] if name == "torque" else 1.0)
            out[name][touch] += scale * sums[name]
    return out


# ------------------------------------------------------------------------------------------------- root (vectorised)
def solve_sinkage(force: Callable[[np.ndarray, np.ndarray], np.ndarray], load: np.ndarray, z_low: np.ndarray,
                  z_high: np.ndarray, guess: np.ndarray, slope: np.ndarray | float = 1.0,
                  rtol: float = ROOT_RTOL, max_iter: int = 100) -> np.ndarray:
    """Sinkages z with ``force(z, idx) = load`` for every point, bracketed in [z_low, z_high] (vectorised).

    Safeguarded secant (Newton with the secant slope, the first step with ``slope``) on g(u) = ln F(e^u) − ln W,
    u = ln z, which is nearly linear for every pressure law (F grows like a power of z); a step that leaves the
    bracket, or does not halve it in three steps, is replaced by bisection, so convergence is guaranteed for a
    monotonic, continuous F.  ``force`` takes the sinkages of the still active points and their indices.  The
    caller checks F(z_high) >= W.  A bracket that collapses onto a jump of F over W raises ConvergenceError.

    Parameters
    ----------
    force : callable
        ``force(z, idx) -> F`` [N] for the points ``idx`` (1-D int array) at sinkages ``z`` [m].
    load : ndarray
        Target forces W [N], ``> 0``.
    z_low, z_high : ndarray
        Bracket [m], F(z_low) < W <= F(z_high).
    guess : ndarray
        Start values [m] (warm start: the neighbouring operating point's sinkage, or :func:`guess_from_table`).
    slope : ndarray or float
        d ln F / d ln z at the guess (first Newton step).
    rtol : float
        Stop when |F − W| <= rtol·W or the bracket is below rtol relative.
    """
    n = load.shape[0]
    lo, hi = np.log(z_low) * np.ones(n), np.log(z_high) * np.ones(n)
    u = np.clip(np.log(np.asarray(guess, dtype=float) * np.ones(n)), lo, hi)
    first = np.asarray(slope, dtype=float) * np.ones(n)
    u_prev, g_prev = np.full(n, np.nan), np.full(n, np.nan)
    width_before = hi - lo
    active = np.arange(n)
    z = np.exp(u)
    tol = math.log1p(rtol)
    g = np.zeros(0)
    for it in range(max_iter):
        g = np.log(force(np.exp(u[active]), active)) - np.log(load[active])
        idx = active
        below = g < 0.0
        lo[idx] = np.where(below, u[idx], lo[idx])
        hi[idx] = np.where(below, hi[idx], u[idx])
        z[idx] = np.exp(u[idx])
        narrow = (hi[idx] - lo[idx]) <= tol
        if np.any(narrow & (np.abs(g) > JUMP_TOL)):
            k = int(idx[np.flatnonzero(narrow & (np.abs(g) > JUMP_TOL))[0]])
            raise ConvergenceError(
                f"sinkage search: the force jumps over the target {load[k]:.6g} N at sinkage {z[k]:.6g} m (it is "
                "discontinuous there, e.g. where the voids of a treaded wheel fill, thesis §6.3.3): no sinkage "
                "balances the load")
        keep = ~((np.abs(g) <= tol) | narrow)
        if not keep.any():
            return z
        idx, g = idx[keep], g[keep]
        du = u[idx] - u_prev[idx]
        dg = g - g_prev[idx]
        secant = np.isfinite(du) & (du != 0.0) & (dg * du > 0.0)
        step_slope = np.where(secant, dg / np.where(secant, du, 1.0), first[idx])
        new = u[idx] - g / step_slope
        bad = ~((new > lo[idx]) & (new < hi[idx]))
        if it % 3 == 2:  # guarantee progress: bisect where the bracket did not halve over the last steps
            bad |= (hi[idx] - lo[idx]) > 0.5 * width_before[idx]
            width_before[idx] = hi[idx] - lo[idx]
        new = np.where(bad, 0.5 * (lo[idx] + hi[idx]), new)
        u_prev[idx], g_prev[idx] = u[idx], g
        u[idx] = new
        active = idx
    raise ConvergenceError(f"sinkage search did not converge in {max_iter} iterations "
                           f"(largest |ln F − ln W| = {np.max(np.abs(g)):.3g}); the force may not grow with sinkage")


def guess_from_table(table: np.ndarray, load: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start value [m] and slope d ln F/d ln z of the static sinkage search from a (ln z, ln F) table.

    Quadratic (Lagrange) interpolation of ln z against ln F (both increasing) through the three table points
    around ln W; below the table, the first segment's straight line.
    """
    ln_z, ln_f = table
    lf = np.log(load)
    k = np.searchsorted(ln_f, lf)
    m = np.clip(k, 1, ln_f.size - 2)
    x0, x1, x2 = ln_f[m - 1], ln_f[m], ln_f[m + 1]
    y0, y1, y2 = ln_z[m - 1], ln_z[m], ln_z[m + 1]
    d0, d1, d2 = lf - x0, lf - x1, lf - x2
    y = (y0 * d1 * d2 / ((x0 - x1) * (x0 - x2)) + y1 * d0 * d2 / ((x1 - x0) * (x1 - x2))
         + y2 * d0 * d1 / ((x2 - x0) * (x2 - x1)))
    dy = (y0 * (d1 + d2) / ((x0 - x1) * (x0 - x2)) + y1 * (d0 + d2) / ((x1 - x0) * (x1 - x2))
          + y2 * (d0 + d1) / ((x2 - x0) * (x2 - x1)))
    below = k == 0
    lin = (ln_z[1] - ln_z[0]) / (ln_f[1] - ln_f[0])
    y = np.where(below, ln_z[0] + d0 * lin, y)
    dy = np.where(below | ~(dy > 0.0), lin, dy)
    return np.exp(y), 1.0 / dy


# ---------------------------------------------------------------------------------------------------- the problem
@dataclass(frozen=True)
class Problem:
    """Everything about one wheel on one soil that does not change between operating points.

    Built once by :func:`problem` (validation, the pressure law, the quadrature rule, the surfaces); the batch
    solver and :class:`terramech.wheel.stepping.WheelStepper` take it.

    Attributes
    ----------
    wheel, soil : object
        The inputs.
    options : SolveOptions
        The resolved model options (as :func:`terramech.wheel.solve` reports them).
    law : PressureLaw
        The pressure–sinkage law bound to the soil.
    rule : Rule
        The quadrature rule (per interval).
    accuracy : float
        Target relative error of the integrals.
    z_cap : float
        Largest allowed sinkage [m] (0.8·H for LSA, the radius).
    guess_table : ndarray
        (ln z, ln Fz) of the static force of the rigid circle at GUESS_POINTS sinkages up to ``z_cap``: start
        values of the static sinkage search (:func:`guess_from_table`).
    """

    wheel: Any
    soil: Any
    options: SolveOptions
    law: st.PressureLaw
    rule: Rule
    accuracy: float
    z_cap: float
    guess_table: np.ndarray = field(repr=False, default=None)

    @property
    def is_tyre(self) -> bool:
        """Whether the wheel is a pneumatic tyre (substitute circle, design note §7)."""
        return isinstance(self.wheel, PneumaticTyre)

    def deflection(self, load: Any) -> np.ndarray:
        """Tyre deflection δ = W/Cz [m] (0 for rigid wheels) of loads W [N]."""
        load = np.asarray(load, dtype=float)
        return load / self.wheel.stiffness if self.is_tyre else np.zeros(load.shape)

    def radius_of(self, z: Any, deflection: Any) -> np.ndarray:
        """Radius [m] of the rigid circle solved at sinkage z: R, or R*(δ, z) for a tyre (thesis Eq 6.19)."""
        z = np.asarray(z, dtype=float)
        if not self.is_tyre:
            return np.full(z.shape, self.wheel.radius)
        d = np.asarray(deflection, dtype=float)
        return np.where(d > 0.0, substitute_radius(self.wheel.radius, np.where(d > 0, d, 1.0), z),
                        self.wheel.radius)


def problem(wheel: Any, soil: Any, *, pressure_law: str = "lsa", plate: str | None = None, segments: int = 1000,
            a0: float = 0.4, a1: float = 0.2, kr: float = 0.2, vertical_balance: str = "thesis",
            rubber_friction: bool = True, void_geometry: str = "envelope", lsa_a0: float = 1.0,
            accuracy: float = DEFAULT_ACCURACY) -> Problem:
    """Validate a wheel, a soil and the model options once (arguments as :func:`terramech.wheel.solve`).

    ``accuracy`` is the target relative error of the force integrals (:func:`graded_rule`).
    """
    options = _solver.solve_options(pressure_law, plate, segments, a0, a1, kr, vertical_balance, rubber_friction,
                                    void_geometry, lsa_a0, 1e-10)
    law = st.PressureLaw(options.pressure_law, soil, options.lsa_a0)
    if not isinstance(wheel, (RigidWheel, TreadedWheel, PneumaticTyre)):
        raise ParameterError("wheel", type(wheel).__name__, "a RigidWheel, TreadedWheel or PneumaticTyre")
    rule = graded_rule(float(accuracy))
    pb = Problem(wheel, soil, options, law, rule, float(accuracy), float(min(law.max_sinkage, wheel.radius)))
    # Static force of the rigid circle (no tyre deflection) at sinkages z_cap·10^(−4…0): start values of the
    # static sinkage search; its last entry is F(z_cap) itself for rigid wheels.
    z = pb.z_cap * np.logspace(-4.0, 0.0, GUESS_POINTS)
    f = static_force_numpy(z, np.full(z.shape, wheel.radius), wheel.width, law, options.plate, options.segments, rule)
    table = np.log(np.stack((z, f)))
    table.setflags(write=False)
    return replace(pb, guess_table=table)


# ----------------------------------------------------------------------------------------------- NumPy back-end
def surfaces_of(pb: "Problem", radius: Any) -> tuple:
    """The wheel's loaded surfaces of a problem (:func:`terramech.wheel.solver.wheel_surfaces`)."""
    return _solver.wheel_surfaces(pb.wheel, pb.soil, pb.options, radius)


def _combine_numpy(pb: Problem, radius: np.ndarray, z_outer: np.ndarray, slip: np.ndarray,
                   alpha: np.ndarray) -> dict[str, np.ndarray]:
    """Weighted sum over the wheel's surfaces (thesis §6.3.3; ``solver._combine``), angles of the outer one."""
    total = {k: np.zeros(z_outer.shape) for k in _FORCES}
    for k, part in enumerate(surfaces_of(pb, radius)):
        z, cap = surface_contact(part, z_outer)
        res = surface_forces_numpy(part.radius, pb.wheel.width, z, slip, alpha, pb.law, pb.options, cap, pb.rule)
        for name in _FORCES:
            total[name] += part.weight * res[name]
        if k == 0:
            for name in ("entry_angle", "max_stress_angle", "exit_angle"):
                total[name] = res[name]
    return total


def _static_numpy(pb: Problem, load: np.ndarray, guess: np.ndarray | None, rtol: float = ROOT_RTOL,
                  table: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Static sinkage [m] and solved radius [m] for each load (thesis Eq 6.4; tyre: Eq 6.19–6.20).

    With a ``table`` (:func:`static_table`) the loads inside its range take its sinkage, the others are solved.
    """
    if table is not None and table.size:
        z = table_sinkage(table, load)
        inside = z > 0.0
        if inside.any():
            if not inside.all():
                z[~inside] = _static_numpy(pb, load[~inside], None if guess is None else guess[~inside], rtol)[0]
            return z, pb.radius_of(z, pb.deflection(load))
    defl = pb.deflection(load)
    width, law, opt = pb.wheel.width, pb.law, pb.options

    def force(z: np.ndarray, idx: np.ndarray) -> np.ndarray:
        return static_force_numpy(z, pb.radius_of(z, defl[idx]), width, law, opt.plate, opt.segments, pb.rule)

    top = np.exp(pb.guess_table[1, -1]) * np.ones(load.shape)
    if pb.is_tyre:
        top = force(np.full(load.shape, pb.z_cap), np.arange(load.size))
    if np.any(top < load):
        k = int(np.argmax(load - top))
        max_load = _solver.max_static_load(pb.wheel, pb.z_cap, law, opt)
        raise SoilFailureError(
            f"the soil cannot carry {load[k]:.6g} N on this wheel: at the largest allowed sinkage {pb.z_cap:.4g} m "
            f"({_solver.sinkage_cap_words(law, pb.wheel)}) it carries {top[k]:.6g} N; the largest load it carries for "
            f"this wheel is {max_load:.6g} N", max_load)
    start, slope = guess_from_table(pb.guess_table, load)
    if guess is not None:
        start = guess
    z = solve_sinkage(force, load, np.full(load.shape, _Z_FLOOR * pb.wheel.radius), np.full(load.shape, pb.z_cap),
                      start, slope, rtol)
    return z, pb.radius_of(z, defl)


# ------------------------------------------------------------------------------- static sinkage as a function of load
TABLE_DEGREE = 10  # Chebyshev degree per panel of the static-sinkage table
TABLE_RTOL = 1e-12  # |Δ ln z| the table is built to (checked between its nodes against the root search)
TABLE_ROOT_RTOL = 1e-14  # the root search at the table's nodes and check points
TABLE_PANELS = (16, 256)  # first and largest panel count (doubled in between)
_TABLE_HEAD = 4  # [panels, degree, ln W of the first panel's start, panel width in ln W], then the coefficients


def static_table(pb: Problem, degree: int = TABLE_DEGREE, rtol: float = TABLE_RTOL) -> np.ndarray:
    """The static sinkage z_s(W) of a problem as a piecewise Chebyshev interpolant of ln z_s in ln W.

    The static sinkage (thesis Eq 6.4; a tyre's substitute circle, Eq 6.19–6.20) depends on the load only, so a
    stepper that meets a new load at every call can read it from a table built once instead of searching a root
    (2–4 evaluations of the static force per call).  Panels of equal width in ln W span the loads the rigid circle
    carries between 10⁻⁴·z_cap and z_cap (the start-value table's range); each holds the interpolant of degree
    ``degree`` through the root-searched ln z_s at its Chebyshev points (root tolerance 1e-14).  The panel count
    doubles (16 … 256) until, at the midpoints between the nodes of every panel, the interpolant is within
    ``rtol`` (in ln z, i.e. relative) of the root search; if some panels still miss it (z_s(W) is not smooth
    where the sinkage nears the radius: the contact angle nears π/2), the table keeps the longest run of panels
    that meet it.  Loads outside the table's range are left to the root search (:func:`table_sinkage` gives −1
    there).

    Returns
    -------
    ndarray
        Flat: [panels, degree, ln W₀, panel width h in ln W, Chebyshev coefficients of panel 0, 1, …] (read-only);
        what :func:`evaluate` (``static_table=``) and the compiled back-end read.  Empty if no panel meets
        ``rtol`` (then every load is root-searched).
    """
    u_lo, u_hi = float(pb.guess_table[1, 0]), float(pb.guess_table[1, -1])
    t = np.cos(np.pi * (np.arange(degree + 1) + 0.5) / (degree + 1))[::-1]  # Chebyshev points, first kind
    check = 0.5 * (t[1:] + t[:-1])
    vander = np.polynomial.chebyshev.chebvander(t, degree)
    n_pan = TABLE_PANELS[0]
    while True:
        h = (u_hi - u_lo) / n_pan
        start = u_lo + h * np.arange(n_pan)[:, None]
        ln_z = np.log(_static_numpy(pb, np.exp(start + 0.5 * h * (t + 1.0)).ravel(), None,
                                    TABLE_ROOT_RTOL)[0]).reshape(n_pan, -1)
        coef = np.linalg.solve(vander, ln_z.T).T  # (panels, degree + 1)
        u_check = start + 0.5 * h * (check + 1.0)
        z_check = _static_numpy(pb, np.exp(u_check).ravel(), None, TABLE_ROOT_RTOL)[0].reshape(n_pan, -1)
        fit = np.polynomial.chebyshev.chebval(check, coef.T)  # (panels, check points)
        good = np.max(np.abs(fit - np.log(z_check)), axis=1) <= rtol
        if good.all() or n_pan >= TABLE_PANELS[1]:
            break
        n_pan *= 2
    edges = np.flatnonzero(np.diff(np.concatenate(([0], good.astype(int), [0]))))  # [start, end) of good runs
    if edges.size == 0:
        return np.zeros(0)
    k = int(np.argmax(edges[1::2] - edges[::2]))
    first, last = int(edges[2 * k]), int(edges[2 * k + 1])
    table = np.concatenate(([last - first, degree, u_lo + h * first, h], coef[first:last].ravel()))
    table.setflags(write=False)
    return table


def table_sinkage(table: np.ndarray, load: np.ndarray) -> np.ndarray:
    """Static sinkage [m] from a :func:`static_table` for each load W [N]; −1 outside the table's range.

    Clenshaw's recurrence on the panel holding ln W (as the compiled ``_compiled.table_sinkage``).
    """
    load = np.asarray(load, dtype=float)
    if table.size == 0:
        return np.full(load.shape, -1.0)
    n_pan, degree, u0, h = int(table[0]), int(table[1]), table[2], table[3]
    x = (np.log(load) - u0) / h
    inside = (x >= 0.0) & (x <= n_pan)
    k = np.clip(np.floor(np.where(inside, x, 0.0)).astype(int), 0, n_pan - 1)
    t = 2.0 * (x - k) - 1.0
    coef = table[_TABLE_HEAD:].reshape(n_pan, degree + 1)[k]
    b1, b2 = np.zeros(x.shape), np.zeros(x.shape)
    for j in range(degree, 0, -1):
        b1, b2 = 2.0 * t * b1 - b2 + coef[..., j], b1
    return np.where(inside, np.exp(np.where(inside, t * b1 - b2 + coef[..., 0], 0.0)), -1.0)


def _dynamic_numpy(pb: Problem, load: np.ndarray, z_static: np.ndarray, radius: np.ndarray, slip: np.ndarray,
                   alpha: np.ndarray, guess: np.ndarray | None) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Dynamic sinkage (thesis Eq 6.6, or Fz = W under ``enforce``) and the wheel forces at it."""
    if pb.options.vertical_balance == "thesis":
        z_dyn = _solver.dynamic_sinkage(z_static, slip)
        _check_dig_in(pb, z_dyn, slip, load)
    else:
        def force(z: np.ndarray, idx: np.ndarray) -> np.ndarray:
            return _combine_numpy(pb, radius[idx], z, slip[idx], alpha[idx])["vertical_force"]

        top = force(np.full(load.shape, pb.z_cap), np.arange(load.size))
        if np.any(top < load):
            raise SoilFailureError(
                f"with vertical_balance='enforce' the soil carries at most {float(top.min()):.6g} N on this wheel at "
                f"these slips (sinkage {pb.z_cap:.4g} m, {_solver.sinkage_cap_words(pb.law, pb.wheel)}); asked "
                f"{float(load.max()):.6g} N", float(top.min()))
        start = _solver.dynamic_sinkage(z_static, slip) if guess is None else guess
        z_dyn = solve_sinkage(force, load, np.full(load.shape, _Z_FLOOR * pb.wheel.radius),
                              np.full(load.shape, pb.z_cap), np.minimum(start, pb.z_cap), rtol=DYNAMIC_ROOT_RTOL)
    return z_dyn, _combine_numpy(pb, radius, z_dyn, slip, alpha)


def _check_dig_in(pb: Problem, z_dyn: np.ndarray, slip: np.ndarray, load: np.ndarray) -> None:
    """Refuse dynamic sinkages above the cap, as the solver does (thesis Eq 6.6 digs the wheel in)."""
    if np.any(z_dyn > pb.z_cap):
        k = int(np.argmax(z_dyn))
        worst = float(slip[k])
        z_allowed = pb.z_cap / float(_solver.dynamic_sinkage(1.0, worst))
        max_load = _solver.max_static_load(pb.wheel, z_allowed, pb.law, pb.options)
        raise SoilFailureError(
            f"at slip {worst:g} (load {float(load[k]):.6g} N) the dynamic sinkage {float(z_dyn[k]):.4g} m (Eq 6.6) "
            f"passes the largest allowed sinkage {pb.z_cap:.4g} m ({_solver.sinkage_cap_words(pb.law, pb.wheel)}): the "
            f"wheel digs in; the soil carries at most {max_load:.6g} N on this wheel at this slip", max_load)


# ------------------------------------------------------------------------------------------------------ public API
def _backend(name: str) -> str:
    if name not in BACKENDS:
        raise ParameterError("backend", name, f"one of {', '.join(BACKENDS)}")
    if name == "numpy":
        return name
    from . import _compiled

    if _compiled.AVAILABLE:
        return "numba"
    if name == "numba":
        raise ParameterError("backend", name, "'numpy' or 'auto': numba is not installed (pip install "
                             "'terramech[fast]')")
    return "numpy"


def _points(load: Any, slip: Any, slip_angle: Any, options: SolveOptions) -> tuple[np.ndarray, ...]:
    """(shape, W [N], i [-], α [rad]): validated, broadcast, flat float copies of the operating points.

    A few whole-array checks accept valid input (the per-call cost of a batch); anything they refuse goes through
    :func:`terramech.wheel.solver.operating_points` and the load check, which raise the error that names it.
    """
    try:
        w, i, alpha = (np.asarray(v, dtype=float) for v in (load, slip, slip_angle))
        (w_lo, w_hi), (i_lo, i_hi), (a_lo, a_hi) = (_extremes(v) for v in (w, i, alpha))
        shapes = {v.shape for v in (w, i, alpha) if v.ndim}
        shape = shapes.pop() if len(shapes) == 1 else np.broadcast_shapes(w.shape, i.shape, alpha.shape)
    except (TypeError, ValueError):
        return _points_checked(load, slip, slip_angle, options)
    r_lo, r_hi = sorted((options.a0 + options.a1 * i_lo, options.a0 + options.a1 * i_hi))
    # (NaN fails every comparison)
    if 0.0 < w_lo and w_hi < math.inf and -1.0 <= i_lo and i_hi < 1.0 and -0.5 * math.pi < a_lo and \
            a_hi < 0.5 * math.pi and 0.0 <= r_lo and r_hi <= 1.0:
        return shape, *(_flat(v, shape) for v in (w, i, alpha))
    return _points_checked(load, slip, slip_angle, options)


def _same(a: np.ndarray) -> bool:
    """Whether all entries of a non-empty 1-D array are equal (one pass: the first and the others)."""
    return bool(a.size) and (a.size == 1 or bool((a[1:] == a[0]).all()))


def _extremes(a: np.ndarray) -> tuple[float, float]:
    """(min, max) of an array (NaN where it holds one); ValueError if it is empty.  A contiguous 1-D float
    array (a curve's slips) by the compiled one-pass :func:`_compiled.extremes` where numba is installed."""
    if a.ndim == 0:
        return float(a), float(a)
    if a.size == 0:
        raise ValueError("no operating points")
    if a.ndim == 1 and a.dtype == np.float64 and a.flags.c_contiguous and _compiled_extremes() is not None:
        return _EXTREMES[0](a)
    return float(a.min()), float(a.max())


_EXTREMES: list = []  # [_compiled.extremes or None], filled on first use (the compiled module loads lazily)


def _compiled_extremes() -> Any:
    if not _EXTREMES:
        from . import _compiled

        _EXTREMES.append(_compiled.extremes if _compiled.AVAILABLE else None)
    return _EXTREMES[0]


def _flat(a: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """A flat float copy of ``a`` broadcast to ``shape``."""
    if a.shape == shape:
        return np.array(a, dtype=float).ravel()
    if a.ndim == 0:  # (empty + fill: ~0.5 µs less than np.full)
        out = np.empty(math.prod(shape))
        out.fill(float(a))
        return out
    return np.array(np.broadcast_to(a, shape), dtype=float).ravel()


def _points_checked(load: Any, slip: Any, slip_angle: Any, options: SolveOptions) -> tuple[np.ndarray, ...]:
    """:func:`_points` by the solver's checks (raise the error for invalid input)."""
    i, alpha = _solver.operating_points(slip, slip_angle, options)
    w = np.asarray(load, dtype=float)
    if not np.all(np.isfinite(w)) or np.any(w <= 0.0):
        bad = w[~(np.isfinite(w) & (w > 0.0))].flat[0] if w.ndim else w
        check_range("load", bad, 0.0, None, low_inclusive=False, unit="N")
    try:
        w, i, alpha = np.broadcast_arrays(w, i, alpha)
    except ValueError:
        raise ParameterError("load, slip, slip_angle", (w.shape, i.shape, alpha.shape),
                             "shapes that broadcast together") from None
    return w.shape, w.ravel().astype(float), i.ravel().astype(float), alpha.ravel().astype(float)


def evaluate(pb: Problem, load: Any, slip: Any, slip_angle: Any = 0.0, *, backend: str = "auto",
             warm_start: Any = None, static_table: np.ndarray | None = None) -> WheelResult:
    """Wheel result for a batch of operating points of one wheel and soil (see :func:`solve`).

    Parameters
    ----------
    pb : Problem
        From :func:`problem`.
    load, slip, slip_angle : float or array_like
        Vertical loads W [N] (> 0), slips i [-] (−1 <= i < 1), slip angles α [rad] (|α| < π/2), broadcast.
    backend : {"auto", "numpy", "numba"}
        ``auto``: numba when installed.
    warm_start : float or array_like, optional
        Start values [m] of the static sinkage search (for example the previous call's ``static_sinkage``).
    static_table : ndarray, optional
        :func:`static_table` of this problem: the loads inside its range take the table's static sinkage (within
        its 1e-12 relative) instead of a root search; ``static_vertical_force`` is then the load.

    Notes
    -----
    A scalar load and slip angle with a 1-D float array of slips (a drawbar-pull curve) on a slick wheel or a tyre
    take a compiled fast path with ~5 µs of Python per call (:func:`_evaluate_curve`, kernel8; the same result
    bitwise); everything else, and any input it refuses, takes the generic path.
    """
    if warm_start is None and type(slip) is np.ndarray and (backend == "auto" or backend == "numba"):
        res = _evaluate_curve(pb, load, slip, slip_angle, static_table)
        if res is not None:
            return res
    shape, w, i, alpha = _points(load, slip, slip_angle, pb.options)
    which = _backend(backend)
    if which == "numba":
        from . import _compiled

        arrays = _compiled.evaluate(pb, w, i, alpha, warm_start, static_table)
    else:
        arrays = _evaluate_numpy(pb, w, i, alpha, warm_start, static_table)
    return _result(pb, shape, w, i, alpha, arrays, same_load=True if np.ndim(load) == 0 else None)


def _evaluate_curve(pb: Problem, load: Any, slip: np.ndarray, slip_angle: Any,
                    static_table: np.ndarray | None) -> WheelResult | None:
    """:func:`evaluate`'s common case by the compiled :func:`_compiled.curve` (kernel8): one scalar load and slip
    angle, a 1-D contiguous writeable float64 array of slips, a slick rigid wheel or a tyre, no warm start, numba
    installed.
    The range checks run in the compiled function, the derived columns (drawbar pull, lateral force, slip, slip
    angle) are written there, and every result array is a read-only column view of its one output array: ~5 µs
    of Python per call instead of ~35.  None where the case does not apply, an operating point is outside the
    accepted ranges or the compiled loop fails: the generic path then gives the result or raises its error."""
    # (a read-only array would compile another specialisation of the compiled loop: the generic path copies it)
    if not (isinstance(load, (float, int)) and isinstance(slip_angle, (float, int)) and slip.ndim == 1
            and slip.dtype == np.float64 and slip.flags.c_contiguous and slip.flags.writeable and slip.shape[0]):
        return None
    fast = _curve_inputs(pb)
    if fast is None:
        return None
    c, p, x, w, panels, guess_table, constant, stiffness = fast
    n = slip.shape[0]
    out = np.empty((n, c.N_CURVE))
    load, slip_angle = float(load), float(slip_angle)  # (one compiled specialisation: float arguments)
    if c.curve(load, slip, slip_angle, p, x, w, panels, guess_table, c.NO_TABLE if static_table is None
               else static_table, out) != -1:
        return None
    out.setflags(write=False)  # (its column views are then read-only too)
    state = dict(zip(c.CURVE_OUT, out.T))
    del state["status"]
    state.update(constant)
    state["load"] = load
    state["tyre_deflection"] = 0.0 if stiffness is None else load / stiffness
    state["voids_filled"] = _all_true(n)
    res = object.__new__(WheelResult)
    res.__dict__.update(state)
    return res


_CURVE: dict[int, tuple[Problem, Any]] = {}  # id(problem) → (problem, _curve_inputs), at most 64


def _curve_inputs(pb: Problem) -> tuple | None:
    """What :func:`_evaluate_curve` passes for a problem, cached per problem object (problems are immutable):
    (the compiled module, P, rule nodes, weights and panels, the start-value table, the result fields that do
    not depend on the call, the tyre stiffness Cz [N/m] or None); None without numba or for a treaded wheel
    (whose voids_filled and warning the generic path computes)."""
    hit = _CURVE.get(id(pb))
    if hit is not None and hit[0] is pb:
        return hit[1]
    from . import _compiled

    fast = None
    if _compiled.AVAILABLE and tread_of(pb.wheel)[1] == 0.0:
        constant = dict(_RESULT_DEFAULTS, options=pb.options, wheel=pb.wheel, soil=pb.soil)
        fast = (_compiled, _compiled.pb_parameters(pb), pb.rule.x, pb.rule.w, pb.rule.panels, pb.guess_table,
                constant, pb.wheel.stiffness if pb.is_tyre else None)
    if len(_CURVE) > 64:
        _CURVE.clear()
    _CURVE[id(pb)] = (pb, fast)
    return fast


_TRUE: list = [np.ones(0, dtype=bool)]  # a read-only all-True array, grown as needed; views of it are shared


def _all_true(n: int) -> np.ndarray:
    """A read-only all-True bool array of n entries (a view: no allocation per call; a view of a read-only array
    cannot be made writeable)."""
    if _TRUE[0].size < n:
        base = np.ones(max(n, 2 * _TRUE[0].size), dtype=bool)
        base.setflags(write=False)
        _TRUE[0] = base
    return _TRUE[0][:n]


def _evaluate_numpy(pb: Problem, w: np.ndarray, i: np.ndarray, alpha: np.ndarray,
                    warm_start: Any, table: np.ndarray | None = None) -> dict[str, np.ndarray]:
    loads, inverse = np.unique(w, return_inverse=True)  # the static sinkage depends on the load only
    guess = None
    if warm_start is not None:
        guess = np.broadcast_to(np.asarray(warm_start, dtype=float), w.shape)
        guess = np.array([guess[inverse == k][0] for k in range(loads.size)]) if loads.size < w.size else guess
    z_s, r_s = _static_numpy(pb, loads, guess, table=table)
    z_static, radius = z_s[inverse], r_s[inverse]
    z_dyn, res = _dynamic_numpy(pb, w, z_static, radius, i, alpha, None)
    c, phi, _, _ = _solver.shear_parameters(pb.soil)
    bulldozing = bulldozing_force(z_dyn, pb.wheel.width, alpha, c, phi, pb.soil.unit_weight)
    fz_static = static_force_numpy(z_static, radius, pb.wheel.width, pb.law, pb.options.plate,
                                   pb.options.segments, pb.rule)
    if table is not None and table.size:  # the table's sinkage balances the load (to its 1e-12 in ln z)
        fz_static = np.where(table_sinkage(table, w) > 0.0, w, fz_static)
    return dict(res, dynamic_sinkage=z_dyn, static_sinkage=z_static, substitute_radius=radius,
                lateral_force_bulldozing=bulldozing, static_vertical_force=fz_static)


def _result(pb: Problem, shape: tuple[int, ...], w: np.ndarray, i: np.ndarray, alpha: np.ndarray,
            a: dict[str, np.ndarray], same_load: bool | None = None) -> WheelResult:
    """The :class:`WheelResult` of a batch; ``same_load``: whether all loads are equal (None: look; True for a
    scalar load, kernel7: saves the ~3 µs array comparison per call)."""
    h, v = tread_of(pb.wheel)
    z_dyn = a["dynamic_sinkage"]
    voids_filled = z_dyn > h if v > 0 else np.ones(z_dyn.shape, dtype=bool)
    if v > 0 and not voids_filled.all():
        bad = i[~voids_filled]
        warnings.warn(
            f"the dynamic sinkage is at most the tread height {h:g} m at slip {bad.min():g}…{bad.max():g}: the voids "
            "are not filled with soil and take no soil shear there (thesis §6.3.3 warns that such results may be "
            "invalid)", VoidsNotFilledWarning, stacklevel=3)
    values = {name: a[name] for name in _RESULT_COLUMNS}
    values.update(slip=i, slip_angle=alpha, drawbar_pull=a["thrust"] - a["compaction_resistance"],
                  lateral_force=a["lateral_force_soil"] + a["lateral_force_bulldozing"], voids_filled=voids_filled)
    if len(shape) != 1 or shape[0] != w.size:  # (the flat arrays are already shaped for 1-D input)
        values = {name: x.reshape(shape) for name, x in values.items()}
    defl = pb.deflection(w) if pb.is_tyre else None
    same_load = _same(w) if same_load is None else same_load
    values.update(load=float(w[0]) if same_load else w.reshape(shape),
                  tyre_deflection=0.0 if defl is None else float(defl[0]) if same_load else defl.reshape(shape),
                  options=pb.options, wheel=pb.wheel, soil=pb.soil)
    return _new_result(values)


#: The WheelResult fields that are columns of the kernel's output as they are.
_RESULT_COLUMNS = ("thrust", "compaction_resistance", "torque", "vertical_force", "lateral_force_soil",
                   "lateral_force_bulldozing", "dynamic_sinkage", "entry_angle", "exit_angle", "max_stress_angle",
                   "static_sinkage", "static_vertical_force", "substitute_radius")


def _new_result(values: dict[str, Any]) -> WheelResult:
    """``WheelResult(**values)`` without the generic field walk of its ``__post_init__`` (~20 µs per call, a
    fifth of a 101-point curve's Python): the same frozen object with the same read-only arrays (test
    ``test_kernel_result_equals_the_wheel_result_constructor``).  Fields not given take their defaults; keys that
    are not fields are ignored.  kernel7: the instance dictionary is filled in one update instead of one
    ``object.__setattr__`` per field (14 → ~4 µs per call; the dataclass is frozen, not slotted)."""
    res = object.__new__(WheelResult)
    state = dict(_RESULT_DEFAULTS)
    for name, value in values.items():
        if name in _RESULT_FIELD_SET:
            if isinstance(value, np.ndarray) and value.flags.writeable:  # (views of a read-only output are not)
                value.setflags(write=False)
            state[name] = value
    missing = _RESULT_FIELD_SET.difference(state)
    if missing:
        raise TypeError(f"WheelResult fields missing: {', '.join(sorted(missing))}")
    res.__dict__.update(state)
    return res


_RESULT_FIELDS = tuple(f.name for f in fields(WheelResult))
_RESULT_DEFAULTS = {f.name: f.default for f in fields(WheelResult) if f.default is not MISSING}
_RESULT_FIELD_SET = frozenset(_RESULT_FIELDS)


def solve(wheel: Any, soil: Any, load: Any, slip: Any, slip_angle: Any = 0.0, *, pressure_law: str = "lsa",
          plate: str | None = None, segments: int = 1000, a0: float = 0.4, a1: float = 0.2, kr: float = 0.2,
          vertical_balance: str = "thesis", rubber_friction: bool = True, void_geometry: str = "envelope",
          lsa_a0: float = 1.0, accuracy: float = DEFAULT_ACCURACY, backend: str = "auto",
          warm_start: Any = None) -> WheelResult:
    """Fast wheel result: the model of :func:`terramech.wheel.solve` by Gauss–Legendre panels (issue 5).

    Same wheels, soils, options and result as :func:`terramech.wheel.solve` (thesis §6.3–6.4, design note
    §5–§7), and in addition vectorised over the load: ``load``, ``slip`` and ``slip_angle`` broadcast together
    (the static sinkage is solved once per distinct load).  ``segments`` is the N of the thesis scheme whose
    integrand is integrated (it sets the plate size in ``segment`` mode and nothing else).  The result's ``load``
    and ``tyre_deflection`` are arrays when the loads differ.

    Parameters
    ----------
    wheel, load, slip, slip_angle, pressure_law, plate, segments, a0, a1, kr, vertical_balance
        As :func:`terramech.wheel.solve`.
    soil : soil or sequence of soils
        One soil, or a list/tuple of soils broadcast with the operating points (a sweep over soils: one problem
        per distinct soil; the result's ``soil`` is then the tuple of the points' soils, flat order).
    rubber_friction, void_geometry, lsa_a0
        As :func:`terramech.wheel.solve`.
    accuracy : float
        Target relative error of the force integrals, 1e-14 … 1e-2 (default 1e-5; benchmarks/bench_kernel.py
        prints the achieved errors).
    backend : {"auto", "numpy", "numba"}
        ``numba`` needs the ``fast`` extra; ``auto`` uses it when installed.  Both give the same numbers.
    warm_start : float or array_like, optional
        Start value(s) [m] of the static sinkage search (e.g. the neighbouring operating point's).

    Returns
    -------
    WheelResult

    Raises
    ------
    ParameterError, SoilFailureError, ConvergenceError
        As :func:`terramech.wheel.solve`.
    """
    def make(one_soil: Any) -> Problem:
        return problem(wheel, one_soil, pressure_law=pressure_law, plate=plate, segments=segments, a0=a0, a1=a1,
                       kr=kr, vertical_balance=vertical_balance, rubber_friction=rubber_friction,
                       void_geometry=void_geometry, lsa_a0=lsa_a0, accuracy=accuracy)

    if isinstance(soil, (list, tuple)):
        return _solve_soils(make, list(soil), load, slip, slip_angle, backend, warm_start)
    return evaluate(make(soil), load, slip, slip_angle, backend=backend, warm_start=warm_start)


def _solve_soils(make: Callable[[Any], Problem], soils: list, load: Any, slip: Any, slip_angle: Any, backend: str,
                 warm_start: Any) -> WheelResult:
    """Batch over soils: ``soils`` broadcast with the operating points; one problem per distinct soil.

    The result's ``soil`` is the tuple of the points' soils (as :func:`terramech.wheel.result.stack_points`).
    """
    if not soils:
        raise ParameterError("soil", soils, "a soil or a non-empty sequence of soils")
    index = np.arange(len(soils))
    try:
        shape = np.broadcast_shapes(np.shape(load), np.shape(slip), np.shape(slip_angle), index.shape)
    except ValueError:
        raise ParameterError("load, slip, slip_angle, soil", (np.shape(load), np.shape(slip),
                             np.shape(slip_angle), index.shape), "shapes that broadcast together") from None
    w, i, a, k = (np.broadcast_to(np.asarray(v, dtype=float if n < 3 else int), shape).ravel()
                  for n, v in enumerate((load, slip, slip_angle, index)))
    warm = None if warm_start is None else np.broadcast_to(np.asarray(warm_start, dtype=float), shape).ravel()
    distinct: dict[int, list[int]] = {}
    for j, sl in enumerate(soils):  # group equal soils (loop over soils, not over points)
        distinct.setdefault(next((m for m in distinct if soils[m] == sl), j), []).append(j)
    parts: dict[str, np.ndarray] = {}
    for head, members in distinct.items():
        rows = np.flatnonzero(np.isin(k, members))
        res = evaluate(make(soils[head]), w[rows], i[rows], a[rows], backend=backend,
                       warm_start=None if warm is None else warm[rows])
        for f in fields(WheelResult):
            value = getattr(res, f.name)
            if isinstance(value, np.ndarray) or f.name in ("load", "tyre_deflection"):
                col = parts.setdefault(f.name, np.zeros(w.size, dtype=bool if f.name == "voids_filled" else float))
                col[rows] = np.ravel(value) if np.ndim(value) else value
    first = evaluate(make(soils[0]), w[:1], i[:1], a[:1], backend=backend)
    values = {f.name: getattr(first, f.name) for f in fields(WheelResult)}
    for name, col in parts.items():
        values[name] = col.reshape(shape)
    for name in ("load", "tyre_deflection"):
        if np.all(values[name] == values[name].flat[0]):
            values[name] = float(values[name].flat[0])
    values["soil"] = tuple(soils[int(j)] for j in k)
    return WheelResult(**values)
