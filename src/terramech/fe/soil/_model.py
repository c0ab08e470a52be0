"""Shared machinery of the soil cases: graded meshes, felupe regions and fields, the increment loop.

Element choice (design note, felupe feasibility facts): 8-node quadrilaterals / 20-node hexahedra with reduced
(2×2 / 2×2×2) Gauss integration; full integration of linear elements locks under plastic flow.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from ...errors import ConvergenceError, ParameterError, check_range

#: Geometries of the plate model.  felupe's axisymmetric field takes x as the axial (here: vertical) and y as the
#: radial coordinate; it integrates over the full circumference (2π r).
GEOMETRIES = ("plane-strain", "axisymmetric", "3d")


def graded_line(fine_length: float, fine_count: int, total_length: float, growth: float = 1.25,
                refine_end: float = 1.0) -> np.ndarray:
    """Node coordinates on [0, total_length] [m]: ``fine_count`` elements on [0, fine_length], then growing.

    Parameters
    ----------
    fine_length : float
        Length of the fine zone [m].
    fine_count : int
        Elements in the fine zone.
    total_length : float
        Total length [m] (``>= fine_length``).
    growth : float
        Ratio of successive element sizes beyond the fine zone.
    refine_end : float
        Ratio of the first to the last element size in the fine zone (``< 1`` refines towards ``fine_length``,
        e.g. towards a footing edge).

    Returns
    -------
    ndarray
        Increasing coordinates starting at 0 and ending at ``total_length``.
    """
    ratio = refine_end ** (1.0 / max(fine_count - 1, 1))
    sizes = ratio ** np.arange(fine_count)
    fine = np.concatenate([[0.0], np.cumsum(sizes)]) * fine_length / sizes.sum()
    h = fine_length * sizes[-1] / sizes.sum()
    coords = list(fine)
    x = fine_length
    while x < total_length - 1e-12:
        h *= growth
        if x + 1.5 * h >= total_length:  # last element: stretch to the end
            x = total_length
        else:
            x += h
        coords.append(x)
    return np.asarray(coords)


def quad8_mesh(x_lines: np.ndarray, y_lines: np.ndarray):
    """A felupe mesh of 8-node quadrilaterals on the tensor grid of ``x_lines`` × ``y_lines`` [m]."""
    import felupe as fem

    return fem.mesh.Grid(x_lines, y_lines).convert(order=2)


def hex20_mesh(x_lines, y_lines, z_lines):
    """A felupe mesh of 20-node hexahedra on a tensor grid [m]."""
    import felupe as fem

    return fem.mesh.Grid(x_lines, y_lines, z_lines).convert(order=2)


def solid_field(mesh, geometry: str):
    """Region with reduced integration and the displacement field container of the given geometry."""
    import felupe as fem

    if geometry == "3d":
        region = fem.RegionQuadraticHexahedron(mesh, quadrature=fem.GaussLegendre(order=1, dim=3))
        u = fem.Field(region, dim=3)
    else:
        region = fem.RegionQuadraticQuad(mesh, quadrature=fem.GaussLegendre(order=1, dim=2))
        cls = fem.FieldPlaneStrain if geometry == "plane-strain" else fem.FieldAxisymmetric
        u = cls(region, dim=2)
    return region, fem.FieldContainer([u])


def gravity_item(fieldc, unit_weight: float, vertical_axis: int):
    """Body force -ρg along ``vertical_axis`` as a felupe item (``felupe.SolidBodyForce``).

    Not for felupe's axisymmetric field: its body-force assembly fails in felupe 11.3 and a hand-integrated
    2πr-weighted load did not reproduce the geostatic equilibrium in a check, so weight is refused there.
    """
    import felupe as fem

    if isinstance(fieldc[0], fem.FieldAxisymmetric):
        raise ParameterError("geometry", "axisymmetric",
                             "'plane-strain' or '3d' for a soil with weight (axisymmetric gravity is not validated)")
    values = np.zeros(fieldc[0].dim)
    values[vertical_axis] = -unit_weight
    return fem.SolidBodyForce(fieldc, values=values)


def sparse_solver(A, b, min_pardiso_dofs: int = 20000):
    """Direct sparse solve: PARDISO (``pypardiso``, optional) when installed, else SuperLU with the MMD(AᵀA)
    ordering (design note: about 3× faster than COLAMD here).  3D models need PARDISO to be practical.

    PARDISO is used for systems of more than ``min_pardiso_dofs`` unknowns (3D models pass 0: a 17 655-dof
    hex20 tangent took 3.9 s with PARDISO and 19.9 s with SuperLU, one thread each)."""
    import warnings

    try:
        import pypardiso
    except ImportError:
        pypardiso = None
    if pypardiso is not None and A.shape[0] > min_pardiso_dofs:
        x = pypardiso.spsolve(A.tocsr(), np.asarray(b, dtype=float))
        return x if np.all(np.isfinite(x)) else np.full(A.shape[0], np.nan)

    from scipy.sparse.linalg import MatrixRankWarning, spsolve

    with warnings.catch_warnings():
        warnings.simplefilter("error", MatrixRankWarning)
        try:
            return spsolve(A, b, permc_spec="MMD_AT_PLUS_A")
        except MatrixRankWarning:  # singular tangent: NaNs make felupe's Newton fail, the increment is cut back
            return np.full(A.shape[0], np.nan)


def solver_for(geometry: str) -> Callable:
    """The linear solver of a model: :func:`sparse_solver`, with PARDISO at any size for ``"3d"``."""
    if geometry == "3d":
        return lambda A, b: sparse_solver(A, b, min_pardiso_dofs=0)
    return sparse_solver


@dataclass(kw_only=True)
class RunStats:
    """Mesh size and solver statistics shared by the soil-case results (keyword-only fields, listed last).

    Attributes
    ----------
    elements, nodes, dofs : int
        Mesh size of the modelled part (8-node quadrilaterals / 20-node hexahedra).
    wall_time : float
        Seconds for the whole run.
    cutbacks : int
        Increment halvings taken by :func:`run_increments`.
    fnorms : list of list of float
        Newton residual norms of every converged solve.
    """

    elements: int
    nodes: int
    dofs: int
    wall_time: float
    cutbacks: int = 0
    fnorms: list = field(default_factory=list)


def run_stats(mesh, dim: int, seconds: float, hist: "IncrementHistory") -> dict:
    """The :class:`RunStats` keyword arguments of a run on ``mesh`` with ``dim`` unknowns per node."""
    return dict(elements=mesh.ncells, nodes=mesh.npoints, dofs=dim * mesh.npoints, wall_time=seconds,
                cutbacks=hist.cutbacks, fnorms=hist.fnorms)


@dataclass
class IncrementHistory:
    """What the increment loop saw: the converged values, Newton residual norms per increment, cutbacks."""

    values: list = field(default_factory=list)
    fnorms: list = field(default_factory=list)
    cutbacks: int = 0


def run_increments(fieldc, items, boundaries, set_value: Callable[[float], None], targets: Sequence[float], *,
                   record: Callable[[float, object], None], label: str, what_to_try: str,
                   progress: Callable[[int], None] | None = None, max_cutbacks: int = 6,
                   tol: float = 1e-8, maxiter: int = 16, solver: Callable = sparse_solver) -> IncrementHistory:
    """Drive the load parameter through ``targets``, one Newton solve per increment, halving failed increments.

    Parameters
    ----------
    fieldc : felupe.FieldContainer
        The unknowns (updated in place after each converged increment).
    items : list
        felupe items (solid bodies, body forces, contacts).
    boundaries : dict
        felupe boundaries; ``set_value(v)`` updates those that carry the load parameter ``v``.
    targets : sequence of float
        Load parameter after each increment (e.g. settlement [m]), increasing.
    record : callable
        ``record(value, newton_result)`` after each converged increment (reactions, stresses, ...).
    label, what_to_try : str
        Used in the :class:`ConvergenceError` message.
    progress : callable, optional
        ``progress(k)`` after each requested increment k = 1 … len(targets) (e.g.
        ``terramech.cli._common.stderr_progress``).
    max_cutbacks : int
        How many successive halvings a step may take before giving up (reset after each converged step).
    solver : callable
        ``solver(A, b) -> x`` for the Newton corrections (default :func:`sparse_solver`).

    Raises
    ------
    ConvergenceError
        Naming the increment, the load parameter reached and what to try.
    """
    import felupe as fem

    hist = IncrementHistory()
    current, res = 0.0, None
    for k, target in enumerate(targets):
        step = target - current
        cuts = 0
        while current < target - 1e-12 * max(abs(target), 1e-30):
            trial = min(current + step, target)
            set_value(trial)
            backup = [f.values.copy() for f in fieldc.fields]  # a failed solve may leave garbage in place
            dof0, dof1 = fem.dof.partition(fieldc, boundaries)
            ext0 = fem.dof.apply(fieldc, boundaries, dof0)
            try:
                res_try = fem.newtonraphson(fieldc, items=items, dof0=dof0, dof1=dof1, ext0=ext0, tol=tol,
                                            maxiter=maxiter, solver=solver, verbose=0)
                ok = bool(res_try.success)
            except (fem.NewtonConvergenceError, np.linalg.LinAlgError, RuntimeError):
                ok = False
            if not ok:
                for f, values in zip(fieldc.fields, backup):
                    f.values[...] = values
                cuts += 1
                hist.cutbacks += 1
                if cuts > max_cutbacks:
                    set_value(current)
                    raise ConvergenceError(
                        f"{label}: Newton did not converge in increment {k + 1} of {len(targets)} "
                        f"(load parameter {current:.6g} -> {trial:.6g}, after {max_cutbacks} successive cutbacks). "
                        f"Try: {what_to_try}")
                step /= 2.0
                continue
            res = res_try
            fieldc.link(res.x)
            current = trial
            step *= 1.5  # grow a cut-back step again (trials never pass the increment's target)
            cuts = 0
            hist.fnorms.append([float(v) for v in res.fnorms])
        hist.values.append(current)
        record(current, res)
        if progress is not None:
            progress(k + 1)
    return hist


def reaction(res, nodes: np.ndarray, component: int, dim: int) -> float:
    """Sum of the nodal reactions [N] (per unit thickness in plane strain) of ``component`` at ``nodes``.

    The residual at prescribed degrees of freedom is the reaction R = f_int - f_ext that the support applies to
    the soil; the value returned is -ΣR, the force the soil applies to the support, so that a plate pushed down
    (R < 0) gives a positive bearing force.
    """
    f = np.asarray(res.fun).reshape(-1, dim)
    return float(-np.sum(f[nodes, component]))


def check_refinement(level: int, low: int = 0, high: int = 5) -> int:
    """Validate a mesh-refinement level (an integer in [low, high])."""
    value = check_range("refinement", level, low, high, high_inclusive=True)
    if value != int(value):
        raise ParameterError("refinement", level, f"an integer {low} … {high}")
    return int(value)


class Timer:
    """Wall-clock timer (``with Timer() as t: ...; t.seconds``)."""

    def __enter__(self) -> "Timer":
        self.start = time.perf_counter()
        self.seconds = 0.0
        return self

    def __exit__(self, *exc) -> None:
        self.seconds = time.perf_counter() - self.start


def half_model_boundaries(u, points: np.ndarray, mask: np.ndarray, name: str) -> dict:
    """Boundaries of a plane-strain half model x ∈ [0, x_max], y ∈ [y_min, 0] pushed down on ``mask``.

    Symmetry plane x = 0 and far side x = x_max on rollers (u_x = 0), bottom y = y_min fixed, and the nodes of
    ``mask`` with u_x = 0 (``name + "_x"``, rough contact) and a prescribed u_y (``name + "_y"``, set by
    :func:`push_down`).  ``points`` [m] are the nodes that set x_max and y_min.
    """
    import felupe as fem

    x, y = np.asarray(points).T
    return {
        "symmetry": fem.Boundary(u, fx=0.0, skip=(False, True)),
        "side": fem.Boundary(u, fx=float(x.max()), skip=(False, True)),
        "bottom": fem.Boundary(u, fy=float(y.min())),
        f"{name}_x": fem.Boundary(u, mask=mask, skip=(False, True)),
        f"{name}_y": fem.Boundary(u, mask=mask, skip=(True, False)),
    }


def push_down(fieldc, items, boundaries, key: str, final: float, increments: int, nodes: np.ndarray,
              component: int, factor: float = 1.0, **kwargs):
    """Prescribe ``boundaries[key]`` = -s for s in ``increments`` equal steps to ``final`` [m]; record the force.

    Parameters
    ----------
    key : str
        The boundary carrying the prescribed displacement (updated with -s).
    final : float
        Final displacement s [m] (downwards).
    nodes, component, factor :
        After each converged increment the force ``factor · reaction(res, nodes, component, dim)`` is recorded
        (see :func:`reaction`; ``factor`` turns the modelled part into the whole, e.g. 2 for a half model).
    **kwargs
        Passed to :func:`run_increments` (``label``, ``what_to_try``, ``progress``, ``max_cutbacks``, ...).

    Returns
    -------
    hist : IncrementHistory
        Displacements reached, Newton residual norms, cutbacks.
    forces : ndarray
        Recorded force [N] (per unit thickness in plane strain, times ``factor``) after each increment.
    """
    targets = final * np.arange(1, increments + 1) / increments
    dim = fieldc[0].dim
    forces = []

    def set_value(s: float) -> None:
        boundaries[key].update(-s)

    def record(s: float, res) -> None:
        forces.append(factor * reaction(res, nodes, component, dim))

    hist = run_increments(fieldc, items, boundaries, set_value, targets, record=record, **kwargs)
    return hist, np.asarray(forces)
