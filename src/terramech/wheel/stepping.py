"""Stepping interface for vehicle simulators: one object per wheel and soil, forces per call (issue 5).

A multibody or quarter-car simulation calls the tyre model at every step.  :class:`WheelStepper` validates the
wheel, the soil and the options once (:func:`terramech.wheel.kernel.problem`), keeps preallocated buffers, and
per call takes

- ``step(load, slip, slip_angle)``: the thesis flow (static sinkage under the load W, Lyasko's dynamic sinkage
  or, with ``vertical_balance="enforce"``, Fz = W); the static sinkage of a new load is read from a table of
  z_s(W) built once (:func:`terramech.wheel.kernel.static_table`, 1e-12), the ``enforce`` search is
  warm-started from the previous call, or
- ``at_sinkage(sinkage, slip, slip_angle)``: forces at a given dynamic sinkage, e.g. from a vertical degree of
  freedom of the simulator (no root search; the vertical force is then the soil's reaction),

and returns a :class:`StepForces` view of its buffers: no array is allocated per call with the compiled
(``numba``) back-end.  With ``derivatives=True`` it also fills the derivatives of every output with respect to
slip and to load (or sinkage), by central differences of the kernel (4 more evaluations, warm-started), which
an implicit integrator needs.

Units SI: N, N·m, m, rad; forces on the wheel as :class:`terramech.wheel.WheelResult` (design note §1).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import ConvergenceError, ParameterError, check_range
from . import kernel as _kernel
from . import solver as _solver
from ._compiled import OUT as _OUT

#: Relative central-difference steps: slip (absolute), load and sinkage (relative).
SLIP_STEP = 1e-5
LOAD_STEP = 1e-5


class StepForces:
    """Read-only named view of a :class:`WheelStepper`'s buffers (valid until its next call).

    Forces [N], torque [N·m], sinkages [m], angles [rad] as in :class:`terramech.wheel.WheelResult`.
    ``d_slip(name)`` and ``d_load(name)`` / ``d_sinkage(name)`` give the derivatives when they were asked for.
    """

    __slots__ = ("_out", "_d_slip", "_d_second", "_second", "_have")

    def __init__(self, out: np.ndarray, d_slip: np.ndarray, d_second: np.ndarray) -> None:
        self._out, self._d_slip, self._d_second = out, d_slip, d_second
        self._second, self._have = "load", False

    def _get(self, buf: np.ndarray, name: str) -> float:
        if name == "drawbar_pull":
            return float(buf[_C["thrust"]] - buf[_C["compaction_resistance"]])
        if name == "lateral_force":
            return float(buf[_C["lateral_force_soil"]] + buf[_C["lateral_force_bulldozing"]])
        try:
            return float(buf[_C[name]])
        except KeyError:
            raise ParameterError("name", name, f"one of {', '.join(NAMES)}") from None

    def __getitem__(self, name: str) -> float:
        return self._get(self._out, name)

    def d_slip(self, name: str) -> float:
        """∂(name)/∂slip [unit of name per unit slip]."""
        self._need()
        return self._get(self._d_slip, name)

    def d_load(self, name: str) -> float:
        """∂(name)/∂load [unit of name per N] (after :meth:`WheelStepper.step`)."""
        self._need("load")
        return self._get(self._d_second, name)

    def d_sinkage(self, name: str) -> float:
        """∂(name)/∂sinkage [unit of name per m] (after :meth:`WheelStepper.at_sinkage`)."""
        self._need("sinkage")
        return self._get(self._d_second, name)

    def _need(self, second: str | None = None) -> None:
        if not self._have:
            raise ParameterError("derivatives", False, "True in the call that produced these forces")
        if second is not None and second != self._second:
            raise ParameterError("derivative", second, f"d_{self._second} (this call varied the {self._second})")

    def as_dict(self) -> dict[str, float]:
        """All outputs as plain floats (allocates; for logging)."""
        return {name: self[name] for name in NAMES}


_C = {name: k for k, name in enumerate(_OUT[:-1])}  # buffer columns (the compiled back-end's, less status)
#: Output names of :class:`StepForces`.
NAMES = ("drawbar_pull", "lateral_force") + tuple(_C)


def _install_properties() -> None:
    for name in NAMES:
        setattr(StepForces, name, property(lambda self, n=name: self[n], doc=f"{name} (SI)"))


_install_properties()


class WheelStepper:
    """Wheel forces per simulation step for one wheel on one soil (issue 5; design note §5–§7).

    Parameters
    ----------
    wheel, soil
        As :func:`terramech.wheel.solve`.
    accuracy : float
        Target relative error of the force integrals (:func:`terramech.wheel.kernel.graded_rule`).
    backend : {"auto", "numpy", "numba"}
        ``numba`` (extra ``fast``) makes a call cost microseconds and allocate nothing; ``numpy`` gives the same
        numbers and allocates.
    load_table : bool
        Read the static sinkage of a new load from a table of z_s(W) built once here
        (:func:`terramech.wheel.kernel.static_table`, within 1e-12 relative of the root search, a few ms to
        build) instead of searching its root at every call (default True; loads outside the table's range are
        root-searched).  ``static_vertical_force`` is then the load.
    **options
        Model options of :func:`terramech.wheel.solve` (``pressure_law``, ``plate``, ``segments``, ``a0``,
        ``a1``, ``kr``, ``vertical_balance``, ``lsa_a0``).

    Examples
    --------
    >>> stepper = WheelStepper(RigidWheel(0.4364, 0.215), get_soil("Loam"))      # doctest: +SKIP
    >>> f = stepper.step(load=3000.0, slip=0.2)                                    # doctest: +SKIP
    >>> f.drawbar_pull, f.torque, f.dynamic_sinkage                                # doctest: +SKIP
    """

    def __init__(self, wheel: Any, soil: Any, *, accuracy: float = _kernel.DEFAULT_ACCURACY,
                 backend: str = "auto", load_table: bool = True, **options: Any) -> None:
        self.problem = _kernel.problem(wheel, soil, accuracy=accuracy, **options)
        self.backend = _kernel._backend(backend)
        #: The static-sinkage table (:func:`terramech.wheel.kernel.static_table`), or None.
        self.static_table = _kernel.static_table(self.problem) if load_table else None
        self._a0, self._a1 = self.problem.options.a0, self.problem.options.a1
        self._zs_col, self._zd_col = _C["static_sinkage"], _C["dynamic_sinkage"]
        self._dyn = (-1.0, -1.0)  # start value [m] and slope of the dynamic (enforce) search: the last call's
        n = len(_C) + 1  # + status column of the compiled back-end
        self._out = np.zeros(n)
        self._plus, self._minus = np.zeros(n), np.zeros(n)
        self._d_slip, self._d_second = np.zeros(n), np.zeros(n)
        self.forces = StepForces(self._out, self._d_slip, self._d_second)
        self._last_load, self._last_static = -1.0, -1.0
        if self.backend == "numba":
            from . import _compiled as c

            self._c = c
            self._p = c.parameters(self.problem)
            self._x, self._w, self._table = self.problem.rule.x, self.problem.rule.w, self.problem.guess_table
            self._acc = np.zeros(5)
            self._scratch = c.scratch_for(self.problem.rule)
            self._panels = self.problem.rule.panels
            self._ztab = c.NO_TABLE if self.static_table is None else self.static_table

    # ------------------------------------------------------------------------------------------------ calls
    def step(self, load: float, slip: float, slip_angle: float = 0.0, derivatives: bool = False) -> StepForces:
        """Forces under the vertical load W [N] at slip i [-] and slip angle α [rad] (thesis flow).

        Raises the errors of :func:`terramech.wheel.kernel.solve` (e.g. SoilFailureError if the soil cannot carry
        the load).  With ``derivatives``, ∂/∂slip and ∂/∂load of every output (:meth:`StepForces.d_slip`,
        :meth:`StepForces.d_load`).
        """
        self._check(slip, slip_angle)
        if not load > 0.0:
            check_range("load", load, 0.0, None, low_inclusive=False, unit="N")
        self._load_point(self._out, load, slip, slip_angle)
        self._last_load, self._last_static = load, float(self._out[self._zs_col])
        self.forces._have = False
        if derivatives:
            lo, hi, h = self._slip_pair(slip)
            self._load_point(self._plus, load, hi, slip_angle)
            self._load_point(self._minus, load, lo, slip_angle)
            np.subtract(self._plus, self._minus, out=self._d_slip)
            self._d_slip /= h
            dw = LOAD_STEP * load
            self._load_point(self._plus, load + dw, slip, slip_angle)
            self._load_point(self._minus, load - dw, slip, slip_angle)
            np.subtract(self._plus, self._minus, out=self._d_second)
            self._d_second /= 2.0 * dw
            self.forces._have, self.forces._second = True, "load"
        return self.forces

    def at_sinkage(self, sinkage: float, slip: float, slip_angle: float = 0.0, load: float | None = None,
                   derivatives: bool = False) -> StepForces:
        """Forces at a given dynamic sinkage z [m] (no root search): ``vertical_force`` is the soil reaction.

        ``load`` [N] is needed for a pneumatic tyre only (its deflection δ = W/Cz sets the substitute circle).
        With ``derivatives``, ∂/∂slip and ∂/∂sinkage (:meth:`StepForces.d_sinkage`).
        """
        self._check(slip, slip_angle)
        check_range("sinkage", sinkage, 0.0, self.problem.z_cap, low_inclusive=False, high_inclusive=True,
                    unit="m (up to the largest allowed sinkage)")
        deflection = 0.0
        if self.problem.is_tyre:
            if load is None:
                raise ParameterError("load", None, "the load [N] for a pneumatic tyre (its deflection W/Cz)")
            deflection = float(self.problem.deflection(load))
        self._sink_point(self._out, sinkage, slip, slip_angle, deflection)
        self.forces._have = False
        if derivatives:
            lo, hi, h = self._slip_pair(slip)
            self._sink_point(self._plus, sinkage, hi, slip_angle, deflection)
            self._sink_point(self._minus, sinkage, lo, slip_angle, deflection)
            np.subtract(self._plus, self._minus, out=self._d_slip)
            self._d_slip /= h
            dz = LOAD_STEP * sinkage
            up = min(sinkage + dz, self.problem.z_cap)
            self._sink_point(self._plus, up, slip, slip_angle, deflection)
            self._sink_point(self._minus, sinkage - dz, slip, slip_angle, deflection)
            np.subtract(self._plus, self._minus, out=self._d_second)
            self._d_second /= (up - (sinkage - dz))
            self.forces._have, self.forces._second = True, "sinkage"
        return self.forces

    # ------------------------------------------------------------------------------------------- internals
    def _check(self, slip: float, slip_angle: float) -> None:
        if not -1.0 <= slip < 1.0:
            check_range("slip", slip, -1.0, 1.0, unit="-")
        if not -np.pi / 2 < slip_angle < np.pi / 2:
            check_range("slip_angle", slip_angle, -np.pi / 2, np.pi / 2, low_inclusive=False, unit="rad")
        ratio = self._a0 + self._a1 * slip
        if not 0.0 <= ratio <= 1.0:
            _solver.operating_points(slip, slip_angle, self.problem.options)

    @staticmethod
    def _slip_pair(slip: float) -> tuple[float, float, float]:
        lo, hi = max(slip - SLIP_STEP, -1.0), min(slip + SLIP_STEP, 1.0 - 1e-12)
        return lo, hi, hi - lo

    def _load_point(self, out: np.ndarray, load: float, slip: float, alpha: float) -> None:
        known = self._last_static if load == self._last_load else -1.0
        if self.backend == "numba":
            c = self._c
            slope = c.point(load, slip, alpha, known, self._last_static, self._last_load, self._dyn[0], self._dyn[1],
                            self._p, self._x, self._w, self._panels, self._table, self._ztab, out, self._acc,
                            self._scratch)
            if out[c.O_STATUS] != c.OK:  # let the NumPy back-end raise the proper error
                _kernel.evaluate(self.problem, load, slip, alpha, backend="numpy")
                raise ConvergenceError(f"compiled kernel failed (status {int(out[c.O_STATUS])}) at load {load:g} N, "
                                       f"slip {slip:g}, slip angle {alpha:g} rad")
            if slope > 0.0:  # enforce: the next dynamic sinkage search starts here
                self._dyn = (float(out[self._zd_col]), slope)
            return
        warm = self._last_static if self._last_static > 0 else None
        res = _kernel.evaluate(self.problem, load, slip, alpha, backend="numpy", warm_start=warm,
                               static_table=self.static_table)
        for name, k in _C.items():
            out[k] = float(getattr(res, name))

    def _sink_point(self, out: np.ndarray, z: float, slip: float, alpha: float, deflection: float) -> None:
        if self.backend == "numba":
            self._c.at_sinkage(z, slip, alpha, deflection, self._p, self._x, self._w, self._panels, out, self._acc,
                               self._scratch)
            return
        pb = self.problem
        radius = pb.radius_of(np.array([z]), np.array([deflection]))
        arr = lambda v: np.array([float(v)])  # noqa: E731
        res = _kernel._combine_numpy(pb, radius, arr(z), arr(slip), arr(alpha))
        c, phi, _, _ = _solver.shear_parameters(pb.soil)
        bull = _kernel.bulldozing_force(arr(z), pb.wheel.width, arr(alpha), c, phi, pb.soil.unit_weight)
        for name in ("thrust", "compaction_resistance", "vertical_force", "torque", "lateral_force_soil",
                     "entry_angle", "max_stress_angle", "exit_angle"):
            out[_C[name]] = float(res[name][0])
        out[_C["dynamic_sinkage"]], out[_C["substitute_radius"]] = z, float(radius[0])
        out[_C["lateral_force_bulldozing"]] = float(bull[0])
