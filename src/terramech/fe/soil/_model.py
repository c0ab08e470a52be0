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


#: Gauss–Legendre orders of the element integration: 2×2 (×2) "reduced" points, 3×3 (×3) "full" points.
INTEGRATIONS = {"reduced": 1, "full": 2}


def solid_field(mesh, geometry: str, integration: str = "reduced"):
    """Region and displacement field container of the given geometry.

    ``integration="reduced"`` (default): 2×2 (2×2×2) Gauss points for the 8-node quadrilaterals (20-node
    hexahedra), the classic remedy for the locking of full integration under isochoric plastic flow
    (Sloan & Randolph 1982; de Borst & Vermeer 1984); the one spurious zero-energy mode of a reduced-integrated
    quad8 does not propagate through a mesh of several elements (checked by a test on the footing mesh).
    ``"full"``: 3×3 (3×3×3) points.
    """
    import felupe as fem

    if integration not in INTEGRATIONS:
        raise ParameterError("integration", integration, " or ".join(map(repr, INTEGRATIONS)))
    order = INTEGRATIONS[integration]
    if geometry == "3d":
        region = fem.RegionQuadraticHexahedron(mesh, quadrature=fem.GaussLegendre(order=order, dim=3))
        u = fem.Field(region, dim=3)
    else:
        region = fem.RegionQuadraticQuad(mesh, quadrature=fem.GaussLegendre(order=order, dim=2))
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


def soil_items(fieldc, soil, umat, vertical_axis: int, gravity: bool = True) -> list:
    """The items of a soil model: ``[solid]`` (a ``felupe.SolidBody`` of ``umat``), and for a soil with weight
    (``gravity`` and density > 0) its geostatic initial stress below the surface z = 0 and the body force.

    Parameters
    ----------
    soil : SoilModel
        The soil (its unit weight and K0 give the initial stress).
    umat : felupe material
        Usually :func:`.material.felupe_material` of ``soil``.
    vertical_axis : int
        Index of the vertical direction (1 in plane strain, 2 in 3D).
    """
    import felupe as fem

    from .material import set_geostatic_stress

    solid = fem.SolidBody(umat, fieldc)
    items = [solid]
    if gravity and soil.density > 0:
        set_geostatic_stress(solid, soil, surface=0.0, vertical_axis=vertical_axis)
        items.append(gravity_item(fieldc, soil.unit_weight, vertical_axis))
    return items


def _pardiso():
    """The ``pypardiso`` module (optional extra ``pardiso``) or None."""
    try:
        import pypardiso
    except ImportError:
        return None
    return pypardiso


def sparse_solver(A, b):
    """Direct sparse solve of ``A x = b``: PARDISO (``pypardiso``, optional extra ``pardiso``) when installed,
    else SuperLU with the MMD(Aᵀ + A) ordering.

    Measured on the 2D soil tangents (1 351 / 9 235 free dof, one thread): PARDISO 1–3 ms / 9–23 ms per solve,
    SuperLU MMD(Aᵀ + A) 8–18 ms / 117 ms, SuperLU COLAMD (scipy's default) 7–9 ms / 340 ms.  A singular matrix
    gives NaNs (the Newton solve then fails and the increment is cut back).
    """
    import warnings

    pypardiso = _pardiso()
    if pypardiso is not None:
        try:
            x = pypardiso.spsolve(A.tocsr(), np.asarray(b, dtype=float))
        except Exception:  # PyPardisoError on a singular/ill-posed matrix  # noqa: BLE001
            return np.full(A.shape[0], np.nan)
        return x if np.all(np.isfinite(x)) else np.full(A.shape[0], np.nan)

    from scipy.sparse.linalg import MatrixRankWarning, spsolve

    with warnings.catch_warnings():
        warnings.simplefilter("error", MatrixRankWarning)
        try:
            return spsolve(A.tocsc(), b, permc_spec="MMD_AT_PLUS_A")
        except MatrixRankWarning:  # singular tangent: NaNs make the Newton solve fail, the increment is cut back
            return np.full(A.shape[0], np.nan)


@dataclass
class NewtonResult:
    """One converged (or failed) Newton solve of :func:`newton`.

    Attributes
    ----------
    fun : ndarray
        Residual f_int - f_ext of every degree of freedom [N] at the last iterate (reactions at prescribed ones).
    fnorms : list of float
        Relative residual norm ‖r₁‖ / ‖r₀‖ after each iteration (r₁: free dof, r₀: prescribed dof).
    success : bool
    iterations : int
    stalled : bool
        Accepted on the stalled-residual criterion (see :func:`newton`), not on ``tol``.
    """

    fun: np.ndarray
    fnorms: list
    success: bool
    iterations: int
    stalled: bool = False


def _assemble_vector(items, size: int) -> np.ndarray:
    r = np.zeros(size)
    for item in items:
        v = item.assemble.vector(field=item.field)
        if item.assemble.multiplier is not None:
            v = v * item.assemble.multiplier
        v = v.toarray().ravel() if hasattr(v, "toarray") else np.asarray(v).ravel()
        r[: v.size] += v
    return r


def _assemble_matrix(items, size: int):
    K = None
    for item in items:
        k = item.assemble.matrix(field=item.field)
        if item.assemble.multiplier is not None:
            k = k * item.assemble.multiplier
        k = k.tocsr()
        if k.shape != (size, size):
            k.resize((size, size))
        K = k if K is None else K + k
    return K


def newton(fieldc, items, dof0: np.ndarray, dof1: np.ndarray, ext0: np.ndarray, *, tol: float = 1e-8,
           maxiter: int = 12, solver=sparse_solver, eps: float = 1e-3, line_search: int = 3,
           stall_tol: float = 1e-5) -> NewtonResult:
    """Newton–Raphson with the consistent tangent for the prescribed values ``ext0`` at ``dof0``.

    The first iteration applies the prescribed increment with the tangent of the start state (felupe's
    partitioned solve); each iteration assembles the items' residual and tangent once.  Converged when the
    free-dof residual norm falls below ``tol`` × (norm of the reactions + ``eps``) — felupe's criterion — or
    when the correction is at machine precision (‖Δx‖ ≤ 10⁻¹⁰ ‖x‖) with the residual below 10³·``tol``.  The
    trial state variables of the items are accepted only on success (``results.update_statevars``); on failure
    the field is left at the last iterate (the caller restores it).

    From the second iteration on, a full step that raises the free-dof residual norm is backtracked
    (α = 1/2, 1/4, … up to ``line_search`` halvings; the best α is kept, 0 switches this off).

    Non-associated flow (ψ < φ) can make a quadrature point at the yield surface toggle between the elastic and
    the plastic branch from one iteration to the next; Newton then cycles at a residual of the order of the step
    (measured: frictional indentation, one point of 748).  When the residual converges slowly (less than
    halved in the last iteration, from the third on) the iterate is accepted if its norm is below ``stall_tol``
    (``stalled=True`` in the result; Abaqus's default criterion is 5·10⁻³ of the average force); when it has
    stalled (the last three norms no better than half the best before them) above ``stall_tol`` the solve fails
    at once so that the caller cuts the step.  A solve that ends unconverged but saw an iterate below
    ``stall_tol`` returns that iterate (also ``stalled=True``).  Fails early (``success=False``) also on a NaN solve
    or when the residual has grown 10⁶-fold.
    """
    u = fieldc[0]
    flat = u.values.reshape(-1)
    size = flat.size
    r = _assemble_vector(items, size)
    fnorms: list = []
    first = True
    success = stalled_accept = False
    iteration = 0
    best = (np.inf, None)  # (fnorm, field values) of the best iterate
    for iteration in range(1, maxiter + 1):
        K = _assemble_matrix(items, size)
        K1 = K[dof1]
        rhs = -r[dof1]
        d0 = ext0 - flat[dof0]
        if first and np.any(d0):
            rhs = rhs - K1[:, dof0] @ d0
        dx = solver(K1[:, dof1], rhs)
        if not np.all(np.isfinite(dx)):
            break
        base = flat[dof1].copy()
        flat[dof1] += dx
        if first:
            flat[dof0] = ext0
        previous = np.linalg.norm(r[dof1])
        r = _assemble_vector(items, size)
        if line_search and not first and np.linalg.norm(r[dof1]) > previous:
            # backtracking on the residual norm: the full step made it worse (perfect plasticity and contact
            # switching make Newton cycle); keep the best of alpha = 1, 1/2, 1/4, ...
            trial = (np.linalg.norm(r[dof1]), 1.0, r)
            for alpha in 0.5 ** np.arange(1, line_search + 1):
                flat[dof1] = base + alpha * dx
                r_a = _assemble_vector(items, size)
                norm_a = np.linalg.norm(r_a[dof1])
                if norm_a < trial[0]:
                    trial = (norm_a, alpha, r_a)
                if norm_a < previous:
                    break
            flat[dof1] = base + trial[1] * dx
            r = trial[2] if trial[1] == alpha else _assemble_vector(items, size)  # the items hold the last trial
            dx = trial[1] * dx
        first = False
        fnorm = float(np.linalg.norm(r[dof1]) / (eps + np.linalg.norm(r[dof0])))
        fnorms.append(fnorm)
        if not np.isfinite(fnorm) or (len(fnorms) > 2 and fnorm > 1e6 * max(fnorms[0], tol)):
            break
        # converged: residual below tol, or (round-off floor of a stiff, barely loaded model) a correction at machine
        # precision with a residual that is already small
        at_floor = np.linalg.norm(dx) <= 1e-10 * np.linalg.norm(flat) and fnorm < 1e3 * tol
        # stalled: the last three residuals are no better than half the best before them (a quadrature point
        # toggling across the kink of the elastic-plastic return; its residual is of the order of the step)
        stalled = len(fnorms) >= 5 and min(fnorms[-3:]) > 0.5 * min(fnorms[:-3])
        slow = len(fnorms) >= 3 and fnorm > 0.5 * fnorms[-2]  # no longer converging quadratically
        if fnorm < tol or at_floor or ((stalled or slow) and fnorm < stall_tol):
            success = True
            stalled_accept = not (fnorm < tol or at_floor)
            for item in items:
                item.results.update_statevars()
            break
        if fnorm < best[0]:
            best = (fnorm, flat.copy())
        if stalled:
            break
    if not success and best[0] < stall_tol:  # cycling: take the best iterate seen
        flat[...] = best[1]
        r = _assemble_vector(items, size)  # the items' trial state of that iterate
        success = stalled_accept = True
        for item in items:
            item.results.update_statevars()
    return NewtonResult(r, fnorms, success, iteration, stalled_accept)


@dataclass(kw_only=True)
class RunStats:
    """Mesh size and solver statistics shared by the soil-case results (keyword-only fields, listed last).

    Attributes
    ----------
    elements, nodes, dofs : int
        Mesh size of the modelled part (8-node quadrilaterals / 20-node hexahedra).
    wall_time : float
        Seconds for the whole run (wall clock).
    cpu_time : float
        CPU seconds of this process for the whole run (``time.process_time``).
    cutbacks : int
        Failed Newton solves that were retried with a smaller step by :func:`run_increments`.
    fnorms : list of list of float
        Newton residual norms of every converged solve.
    stalled_solves : int
        Converged solves accepted on the stalled-residual criterion of :func:`newton` (residual < ``stall_tol``).
    """

    elements: int
    nodes: int
    dofs: int
    wall_time: float
    cpu_time: float = float("nan")
    cutbacks: int = 0
    fnorms: list = field(default_factory=list)
    stalled_solves: int = 0

    @property
    def newton_iterations(self) -> int:
        """Newton iterations of the converged solves."""
        return sum(len(f) for f in self.fnorms)


def run_stats(mesh, dim: int, timer: "Timer", hist: "IncrementHistory") -> dict:
    """The :class:`RunStats` keyword arguments of a run on ``mesh`` with ``dim`` unknowns per node."""
    return dict(elements=mesh.ncells, nodes=mesh.npoints, dofs=dim * mesh.npoints, wall_time=timer.seconds,
                cpu_time=timer.cpu_seconds, cutbacks=hist.cutbacks, fnorms=hist.fnorms, stalled_solves=hist.stalled)


@dataclass
class IncrementHistory:
    """What the increment loop saw: the converged values, Newton residual norms per solve, failed solves."""

    values: list = field(default_factory=list)
    fnorms: list = field(default_factory=list)
    cutbacks: int = 0
    stalled: int = 0


def run_increments(fieldc, items, boundaries, set_value: Callable[[float], None], targets: Sequence[float], *,
                   record: Callable[[float, object], None], label: str, what_to_try: str,
                   progress: Callable[[int], None] | None = None, max_cutbacks: int = 6,
                   tol: float = 1e-8, maxiter: int = 12, first_step: float = 0.25, growth: float = 1.5,
                   easy_iterations: int = 6, extrapolate: bool = True, stall_tol: float = 1e-5) -> IncrementHistory:
    """Drive the load parameter through ``targets`` with adaptive sub-steps (one Newton solve each).

    The sub-step size is carried from one increment to the next: it starts at ``first_step`` × the first
    increment (the first plastic steps are the hard ones), grows by ``growth`` after a solve that took at most
    ``easy_iterations`` Newton iterations (never past the next target), and is halved after a failed solve.
    With ``extrapolate`` each sub-step starts from the linear extrapolation of the last two converged states of
    the free unknowns (a better Newton start in steady plastic flow); the prescribed values are set exactly.

    Parameters
    ----------
    fieldc : felupe.FieldContainer
        The unknowns (updated in place after each converged sub-step).
    items : list
        felupe items (solid bodies, body forces, contacts).
    boundaries : dict
        felupe boundaries; ``set_value(v)`` updates those that carry the load parameter ``v``.
    targets : sequence of float
        Load parameter after each increment (e.g. settlement [m]), increasing; recorded there.
    record : callable
        ``record(value, newton_result)`` after each target is reached (reactions, stresses, ...).
    label, what_to_try : str
        Used in the :class:`ConvergenceError` message.
    progress : callable, optional
        ``progress(k)`` after each requested increment k = 1 … len(targets) (e.g.
        ``terramech.cli._common.stderr_progress``).
    max_cutbacks : int
        How many successive halvings a sub-step may take before giving up (reset after each converged solve).
    tol, maxiter, stall_tol : float, int, float
        Newton tolerance (relative residual), iteration limit and stalled-residual acceptance per solve
        (:func:`newton`).

    Raises
    ------
    ConvergenceError
        Naming the increment, the load parameter reached and what to try.
    """
    import felupe as fem

    hist = IncrementHistory()
    current, res = 0.0, None
    step = first_step * (targets[0] if len(targets) else 0.0)
    previous = None  # (load parameter, free values) of the converged state before the current one
    for k, target in enumerate(targets):
        cuts = 0
        while current < target - 1e-12 * max(abs(target), 1e-30):
            trial = min(current + step, target)
            if target - trial < 0.2 * step:  # no sliver sub-step before a target
                trial = target
            set_value(trial)
            # a failed solve leaves its last iterate in the field; the items' state variables are only accepted on
            # success, so the field values are all there is to restore
            backup = [f.values.copy() for f in fieldc.fields]
            dof0, dof1 = fem.dof.partition(fieldc, boundaries)
            ext0 = fem.dof.apply(fieldc, boundaries, dof0)
            if extrapolate and previous is not None and current > previous[0]:
                flat = fieldc[0].values.reshape(-1)
                flat += (trial - current) / (current - previous[0]) * (flat - previous[1])
            try:
                res_try = newton(fieldc, items, dof0, dof1, ext0, tol=tol, maxiter=maxiter, stall_tol=stall_tol)
                ok = res_try.success
            except (np.linalg.LinAlgError, RuntimeError, ValueError):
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
                step = (trial - current) / 2.0
                continue
            res = res_try
            previous = (current, backup[0].reshape(-1))
            if res.iterations <= easy_iterations:
                step = (trial - current) * growth
            else:
                step = trial - current
            current = trial
            cuts = 0
            hist.fnorms.append([float(v) for v in res.fnorms])
            hist.stalled += int(res.stalled)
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
    """Wall-clock and CPU timer (``with Timer() as t: ...; t.seconds, t.cpu_seconds``)."""

    def __enter__(self) -> "Timer":
        self.start = time.perf_counter()
        self.cpu_start = time.process_time()
        self.seconds = 0.0
        self.cpu_seconds = 0.0
        return self

    def __exit__(self, *exc) -> None:
        self.seconds = time.perf_counter() - self.start
        self.cpu_seconds = time.process_time() - self.cpu_start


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
