"""The 3D explicit material point method (half model): state, time step, rigid-wheel coupling.

The 3D counterpart of :class:`terramech.fe.roll.mpm.MpmModel` (design note soil case 6, thesis §3.4's 3D half
model with a symmetry plane at the wheel's mid-plane).  :meth:`MpmModel3D.step` does, as in 2D:

1. contact forces between the wheel and the particles (:func:`terramech.fe.roll.kernels3d.contact_numba`);
2. the MUSL soil step (:mod:`terramech.fe.roll.kernels3d`) with those forces and gravity;
3. the wheel's Newton–Euler update (:class:`terramech.fe.roll.wheel.RigidBody`, reused as it is: the wheel moves
   in the x–y plane and rotates about its axle z; the symmetry plane holds z).

Forces, torques and masses of the model are those of the **half** model (half the wheel and its load); the cases
(:mod:`terramech.fe.roll.cases3d`) double them for output.  Numerical controls are the 2D
:class:`~terramech.fe.roll.mpm.Controls` (``smoothing`` one of :data:`kernels3d.SMOOTHING_CODES_3D`, or the 2D
default ``"block-elastic"`` for ψ = 0, where it is ``"block"``; ``transfer`` ``"flip"`` (the ``flip`` blend) or
``"apic"``, the affine transfer of :mod:`terramech.fe.roll.kernels3d` with the particles' affine matrices in
:attr:`MpmModel3D.affine`).
"""

from __future__ import annotations

import math

import numpy as np

from ...constants import GRAVITY
from ...errors import ConvergenceError, ParameterError
from . import kernels3d
from .kernels3d import WHEEL_PARAMS, wheel_params
from .contact import ContactLaw
from .grid import GHOST
from .grid3d import Grid3D
from .material import MpmSoil
from .material3d import material_vector_3d
from .mpm import Controls, geostatic_stress
from .wheel import RigidBody


def _smoothing_code_3d(smoothing: str, soil: MpmSoil, ctx: str) -> int:
    """Kernel code of the volumetric smoothing ``smoothing`` in 3D.

    The 2D default ``"block-elastic"`` averages only the elastic part of the volumetric strain rate over a block;
    with isochoric plastic flow (ψ = 0) that is exactly ``"block"``, which the 3D kernels implement. For a
    dilatant soil the 3D kernels have no block-elastic scheme yet, and plain ``"block"`` lets the dilation spread
    (docs/fe_roll.md, dilatant soil), so that combination is refused.
    """
    if smoothing == "block-elastic":
        if soil.dilation_angle == 0.0:
            return kernels3d.SMOOTHING_CODES_3D["block"]
        raise ParameterError("controls.smoothing", smoothing,
                             "'none', 'nodal' or 'cell' for a dilatant soil (dilation angle > 0) in 3D: the 3D "
                             "kernels have no block-elastic smoothing yet", ctx)
    if smoothing not in kernels3d.SMOOTHING_CODES_3D:
        raise ParameterError("controls.smoothing", smoothing,
                             "one of 'block-elastic' (ψ = 0 only), " + ", ".join(map(repr, kernels3d.SMOOTHING_CODES_3D))
                             + " in 3D", ctx)
    return kernels3d.SMOOTHING_CODES_3D[smoothing]


class MpmModel3D:
    """A 3D MPM half model of a soil block, optionally loaded by one rigid wheel (axis along z).

    Parameters
    ----------
    grid : Grid3D
        Soil block and background grid.
    soil : MpmSoil
        Soil material.
    controls : Controls
        Numerical controls (the 2D ones; ``smoothing`` in ``"block-elastic"`` (ψ = 0 only, where it is
        ``"block"``), ``"block"``, ``"cell"``, ``"nodal"``, ``"none"``; ``transfer`` ``"flip"`` or ``"apic"``).
    body : RigidBody, optional
        The wheel's rigid-body state (x, y, θ and their velocities; per half model).
    wheel : ndarray, optional
        ``(R, b/2, r_f)`` [m]: radius, half width and edge-fillet radius of a treadless wheel, or the vector of
        :func:`terramech.fe.roll.kernels3d.wheel_params` (with lateral lugs and a longitudinal rib); required with
        ``body``.
    contact : ContactLaw, optional
        Wheel–soil penalty contact with Coulomb friction.
    initial_stress : str
        ``"geostatic"`` (K0 state, gravity on) or ``"zero"`` (gravity ramped by the caller via
        :attr:`gravity_factor`).
    dp_match : str
        Drucker-Prager match of :func:`terramech.fe.roll.material3d.material_vector_3d`.
    """

    def __init__(self, grid: Grid3D, soil: MpmSoil, controls: Controls = Controls(), body: RigidBody | None = None,
                 wheel: np.ndarray | None = None, contact: ContactLaw | None = None,
                 initial_stress: str = "geostatic", dp_match: str = "plane_strain") -> None:
        ctx = "MpmModel3D"
        if initial_stress not in ("geostatic", "zero"):
            raise ParameterError("initial_stress", initial_stress, "'geostatic' or 'zero'", ctx)
        self.smooth = _smoothing_code_3d(controls.smoothing, soil, ctx)
        if body is not None:
            wheel = None if wheel is None else np.asarray(wheel, dtype=float)
            if wheel is not None and wheel.shape == (3,):
                wheel = wheel_params(*wheel)
            if (wheel is None or wheel.shape != (WHEEL_PARAMS,) or not (0.0 <= wheel[5] <= min(wheel[0], wheel[4]))
                    or wheel[1] < 0.0 or min(wheel[6:]) < 0.0):
                raise ParameterError("wheel", wheel, "(R, b/2, r_f) [m] with 0 <= r_f <= min(R, b/2), or the vector "
                                     "of kernels3d.wheel_params", ctx)
        self.grid, self.soil, self.controls, self.body, self.wheel = grid, soil, controls, body, wheel
        self.contact = contact if contact is not None else ContactLaw()
        self.backend = controls.resolved_backend()
        self.x, self.vol = grid.particles(controls.per_cell)
        self.x0 = self.x.copy()
        n = self.x.shape[0]
        self.v = np.zeros((n, 3))
        self.m_weight = soil.density * self.vol
        self.m_inertia = controls.mass_scaling * self.m_weight
        self.sig = np.zeros((n, 6))
        self.plastic = np.zeros(n)
        self.ut = np.zeros((n, 3))
        #: APIC affine velocity matrices C_p (n, 9), row by row (C_xx, C_xy, C_xz, C_yx, …) [1/s]; zero and unused
        #: with the FLIP/PIC transfer
        self.affine = np.zeros((n, 9))
        #: (a_0, V_0): contact radius and volume of a particle at the start (kernels3d docstring) [m, m³]
        self.contact_size = np.array([0.5 * grid.cell / controls.per_cell, float(self.vol[0])])
        self.fpart = np.zeros((n, 3))
        self.kind, self.mp = material_vector_3d(soil, dp_match)
        _, self.nny, self.nnz = grid.shape
        nn = grid.n_nodes
        self.fix = grid.fixity()
        self.gm = np.zeros(nn)
        self.gp = np.zeros((nn, 3))
        self.gf = np.zeros((nn, 4))
        self.gv = np.zeros((nn, 3))
        self.ga = np.zeros((nn, 3))
        self.origin = grid.origin
        self.spacing = grid.spacing
        self.wave_speed = math.sqrt(soil.p_wave_modulus / (soil.density * controls.mass_scaling))
        self.dt = controls.cfl * float(np.min(self.spacing)) / self.wave_speed
        self.time = 0.0
        self.n_steps = 0
        self.gravity_factor = 1.0
        self.contact_resultant = np.zeros(5)
        if initial_stress == "geostatic":
            s2 = geostatic_stress(self.x[:, 1], grid.depth, soil)
            self.sig[:, :3] = s2[:, :3]
        else:
            self.gravity_factor = 0.0
        lo = grid.origin + (GHOST - 0.5) * self.spacing
        hi = grid.origin + (np.array(grid.shape) - GHOST - 0.5) * self.spacing
        hi[1] = grid.top
        self._lo, self._hi = lo, hi

    @property
    def n_particles(self) -> int:
        """Number of soil particles."""
        return self.x.shape[0]

    @property
    def kinetic_energy(self) -> float:
        """Kinetic energy of the soil of the half model with the inertial (scaled) masses [J] (of the particle
        velocities; with APIC the affine matrices' share, Σ m C D : C / 2, is not included)."""
        return 0.5 * float(np.sum(self.m_inertia * np.sum(self.v * self.v, axis=1)))

    def step(self) -> None:
        """Advance the model by one time step :attr:`dt` [s]."""
        dt = self.dt
        numba = self.backend == "numba"
        if self.body is not None:
            kpen = self.contact.penalty * self.soil.p_wave_modulus / self.grid.cell
            func = kernels3d.contact_numba if numba else kernels3d.contact_numpy
            func(self.x, self.v, self.vol, self.contact_size, self.ut, self.fpart, self.wheel,
                 self.body.state_vector(), kpen, self.contact.friction, dt, self.contact_resultant)
        else:
            self.fpart[:] = 0.0
        step = kernels3d.step_numba if numba else kernels3d.step_numpy
        smooth = self.smooth
        outside = step(self.x, self.v, self.m_inertia, self.m_weight, self.vol, self.sig, self.plastic, self.fpart,
                       self.origin, self.spacing, self.nny, self.nnz, self.fix, -GRAVITY * self.gravity_factor, dt,
                       self.controls.damping, self.controls.flip, smooth, self.controls.cell_weight, self.kind,
                       self.mp, self.gm, self.gp, self.gf, self.gv, self.ga, self.controls.transfer == "apic", self.affine)
        if outside:
            self._fail()
        if self.body is not None:
            self.body.advance(self.contact_resultant[:3], self.time, dt)
        self.time += dt
        self.n_steps += 1
        if self.n_steps % 25 == 0:
            self._check()

    def _check(self) -> None:
        x = self.x
        if not (np.all(np.isfinite(x)) and np.all(x.min(axis=0) > self._lo) and np.all(x.max(axis=0) < self._hi)):
            self._fail()

    def _fail(self) -> None:
        raise ConvergenceError(
            f"3D MPM run diverged or a particle left the grid at t = {self.time:.4g} s (non-finite or "
            "out-of-grid positions); reduce the Courant number, raise the damping or the mass scaling, or "
            "give the grid more clearance")

    def surface_profile(self, z_max: float | None = None, width: float | None = None) -> tuple[np.ndarray,
                                                                                                np.ndarray]:
        """The deformed surface along x within ``0 <= z <= z_max`` (default: one z cell, the mid-plane strip).

        Returns bin centres x [m] and the height change Δy [m] of the highest particle in each bin (plus half a
        particle spacing) from the original surface; Δy > 0 heave, < 0 rut.
        """
        z_max = self.grid.hz if z_max is None else z_max
        width = self.grid.cell if width is None else width
        sel = self.x[:, 2] <= z_max
        edges = np.arange(0.0, self.grid.length + 0.5 * width, width)
        idx = np.clip(np.digitize(self.x[sel, 0], edges) - 1, 0, edges.size - 2)
        top = np.full(edges.size - 1, np.nan)
        np.fmax.at(top, idx, self.x[sel, 1])
        half = 0.5 * self.grid.cell / self.controls.per_cell
        return 0.5 * (edges[:-1] + edges[1:]), top + half - self.grid.depth
