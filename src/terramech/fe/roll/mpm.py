"""The plane-strain explicit material point method: state, time step, rigid-body coupling.

Design note "Large deformation" (decision: a project-owned 2D explicit MPM).  A :class:`MpmModel` holds the
particles (soil), the background :class:`~terramech.fe.roll.grid.Grid`, an optional
:class:`~terramech.fe.roll.wheel.RigidBody` and the run controls; :meth:`MpmModel.step` does one explicit step:

1. contact forces between the body and the particles (:mod:`terramech.fe.roll.contact`) from the state at t;
2. the MUSL soil step (:mod:`terramech.fe.roll.kernels`) with those forces and gravity;
3. the body's Newton–Euler update with the contact reaction.

Quasi-static runs (design note: "mass or time scaling only with a check that inertia stays negligible"):
``mass_scaling`` multiplies every inertial mass (soil and body) but not the weights; it lowers the wave speed
by √mass_scaling and raises the stable step by the same factor.  :attr:`MpmModel.kinetic_energy` is recorded so
that a case can check that the kinetic energy stays a small fraction of the work done.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...constants import GRAVITY
from ...errors import ConvergenceError, ParameterError, check_range
from . import kernels
from .contact import ContactLaw, contact_forces
from .grid import GHOST, Grid
from .material import MpmSoil
from .wheel import RigidBody


#: Grid → particle velocity transfers of :class:`Controls`.
TRANSFERS = ("flip", "apic")


@dataclass(frozen=True)
class Controls:
    """Numerical controls of an explicit MPM run.

    Parameters
    ----------
    per_cell : int
        Particles per cell and direction (``per_cell``² per cell).
    cfl : float
        Courant number: Δt = cfl·h / c_p with c_p the (mass-scaled) P-wave speed.
    mass_scaling : float
        Factor on all inertial masses (>= 1); weights are unscaled.
    damping : float
        Local non-viscous damping coefficient α (0 <= α < 1), Cundall 1987.
    flip : float
        FLIP fraction of the particle velocity update (1 = pure FLIP, 0 = PIC).  Default 1: any PIC part is a
        numerical viscosity that acts every step, i.e. at a rate ∝ 1/Δt, so its stress ∝ (1 − flip)·ρ·h·c_p
        times the strain rate ~V/h does **not** fall with refinement (measured: FLIP 0.95 adds +0.3·c to the
        Prandtl plateau at 10 cells and +0.5·c on a 10× stiffer soil; FLIP 0.99 still +0.15·c; docs/fe_roll.md).
    smoothing : str
        Volumetric strain smoothing against the locking of isochoric plastic flow (see
        :mod:`terramech.fe.roll.kernels`): ``"block-elastic"`` (default; the *elastic* volumetric strain rate
        averaged over 2 × 2-cell blocks, each particle keeping its own plastic dilation: one pressure rate per
        block, the P0 pressure of a mixed element), ``"block"`` (the total volumetric strain rate averaged over
        the block, a B-bar; identical for ψ = 0 flow, but it spreads a particle's plastic dilation over the
        elastic particles of its block, which lose their confinement, yield and dilate in turn: a φ = 45°,
        ψ = 10° rolling run heaved without bound, docs/fe_roll.md), ``"block-elastic-apex"`` (block-elastic, but
        a particle on the tension apex takes its own volumetric rate and stays out of its block's elastic mean;
        docs/fe_roll.md, "Block-elastic at the apex"), ``"cell"`` (one per cell), ``"nodal"``
        (projected on the velocity nodes) or ``"none"``.  Only the blocks remove the locking: Prandtl plateau at
        10 cells 5.34 / 5.62 / 5.60 / 5.87 for block / cell / nodal / none.  But the blocks creep in yielded
        soil at rest: a held footing (FLIP 0.9, 10 cells) loses 5 % of its load in 0.5 s with the blocks, 1 %
        with the cell or nodal smoothing; a held wheel at 8 cells/d 51 % against 3.7 % (docs/fe_roll.md,
        "Held punch"); the quasi-static punch protocol uses ``"cell"``.  3D only (:mod:`terramech.fe.roll.kernels3d`):
        ``"block-cell"``, the block mean blended with the cell mean by ``cell_weight``; ``"block-xy"``, a
        2 × 2 × 1-cell block; ``"linear"``, the projection on trilinear hats at the cell centres; and in 3D
        ``"coarse"`` is the projection on a 2h grid's trilinear hats.
    cell_weight : float
        Weight w of the cell mean in ``"block-cell"``: ε̄v = ε̄v_block + w (ε̄v_cell − ε̄v_block) [-], 0 ≤ w ≤ 1
        (0: the block, 1: the cell smoothing); must stay 0 with the other smoothings.
    backend : str
        ``"numba"`` (compiled) or ``"numpy"``; ``"auto"`` picks numba when installed.
    transfer : str
        Grid → particle velocity transfer: ``"flip"`` (the ``flip`` blend above) or ``"apic"`` (affine PIC,
        Jiang et al. 2015: the particle takes the grid velocity and its affine part, ``flip`` is not used).
        Pure FLIP keeps particle velocity modes the grid cannot see and does not damp them; with a wheel in
        contact their kinetic energy grew to ~100× the physical one and the soil crept away from a held wheel
        (docs/fe_roll.md, "Indentation"); APIC has no such modes and, unlike a PIC blend, no viscosity on
        affine (linear) velocity fields.  The 3D model (:mod:`terramech.fe.roll.mpm3d`) has it too (session 7);
        its frictional indentation load still depends on V/Δt with it, as with FLIP 0.95 (docs/fe_roll_3d.md,
        "Affine transfer (APIC) in 3D").
    """

    per_cell: int = 2
    cfl: float = 0.3
    mass_scaling: float = 1.0
    damping: float = 0.1
    flip: float = 1.0
    smoothing: str = "block-elastic"
    backend: str = "auto"
    transfer: str = "flip"
    cell_weight: float = 0.0

    def __post_init__(self) -> None:
        check_range("per_cell", self.per_cell, 1, 4, high_inclusive=True, context="Controls")
        check_range("cfl", self.cfl, 0.0, 1.0, low_inclusive=False, high_inclusive=True, context="Controls")
        check_range("mass_scaling", self.mass_scaling, 1.0, None, context="Controls")
        check_range("damping", self.damping, 0.0, 1.0, context="Controls")
        check_range("flip", self.flip, 0.0, 1.0, high_inclusive=True, context="Controls")
        if self.smoothing not in kernels.SMOOTHING_CODES:
            raise ParameterError("smoothing", self.smoothing, "one of " + ", ".join(map(repr, kernels.SMOOTHING_CODES)),
                                 "Controls")
        check_range("cell_weight", self.cell_weight, 0.0, 1.0, high_inclusive=True, context="Controls")
        if self.cell_weight != 0.0 and self.smoothing != "block-cell":
            raise ParameterError("cell_weight", self.cell_weight, "0 with smoothing=%r (the weight of the cell mean "
                                 "acts only with smoothing='block-cell')" % self.smoothing, "Controls")
        if self.transfer not in TRANSFERS:
            raise ParameterError("transfer", self.transfer, " or ".join(map(repr, TRANSFERS)), "Controls")
        if self.backend not in ("auto", "numba", "numpy"):
            raise ParameterError("backend", self.backend, "'auto', 'numba' or 'numpy'", "Controls")
        if self.backend == "numba" and not kernels.HAVE_NUMBA:
            raise ParameterError("backend", self.backend, "'numpy' (numba is not installed: pip install "
                                 "terramech[fe])", "Controls")

    def resolved_backend(self) -> str:
        """The back-end actually used."""
        if self.backend == "auto":
            return "numba" if kernels.HAVE_NUMBA else "numpy"
        return self.backend


class MpmModel:
    """A plane-strain MPM model of a soil block, optionally loaded by one rigid body.

    Parameters
    ----------
    grid : Grid
        Soil block and background grid.
    soil : MpmSoil
        Soil material.
    controls : Controls
        Numerical controls.
    body : RigidBody, optional
        The wheel or footing.
    contact : ContactLaw, optional
        Wheel–soil contact law (penalty stiffness, Coulomb friction).
    initial_stress : str
        ``"geostatic"`` (σyy = −ρg(depth − y), σxx = σzz = K0·σyy, gravity on from the start) or ``"zero"``
        (gravity is then ramped by the caller through :attr:`gravity_factor`).
    """

    def __init__(self, grid: Grid, soil: MpmSoil, controls: Controls = Controls(), body: RigidBody | None = None,
                 contact: ContactLaw | None = None, initial_stress: str = "geostatic") -> None:
        if initial_stress not in ("geostatic", "zero"):
            raise ParameterError("initial_stress", initial_stress, "'geostatic' or 'zero'", "MpmModel")
        if controls.smoothing in ("block-cell", "block-xy", "linear"):
            raise ParameterError("controls.smoothing", controls.smoothing, "a plane-strain smoothing (e.g. "
                                 "'block-elastic' or 'cell'): %r is implemented in the 3D kernels only"
                                 % controls.smoothing, "MpmModel")
        self.grid, self.soil, self.controls, self.body = grid, soil, controls, body
        self.contact = contact if contact is not None else ContactLaw()
        self.backend = controls.resolved_backend()
        self.x, self.vol = grid.particles(controls.per_cell)
        self.x0 = self.x.copy()
        n = self.x.shape[0]
        self.v = np.zeros((n, 2))
        self.m_weight = soil.density * self.vol
        self.m_inertia = controls.mass_scaling * self.m_weight
        self.sig = np.zeros((n, 4))
        self.plastic = np.zeros(n)  # accumulated plastic multiplier [-] (output only)
        self.plastic_dilation_rate = np.zeros(n)  # plastic volumetric strain rate of the last step [1/s]
        self.ut = np.zeros(n)
        self.affine = np.zeros((n, 4))  # APIC affine velocity matrix C_p (xx, xy, yx, yy) [1/s]
        self.fpart = np.zeros((n, 2))
        self.kind, self.mp = soil.material_vector()
        nnx, nny = grid.shape
        self.nny = nny
        nn = nnx * nny
        self.fix = grid.fixity()
        self.gm = np.zeros(nn)
        self.gp = np.zeros((nn, 2))
        self.gf = np.zeros((nn, 2))
        self.gv = np.zeros((nn, 2))
        self.ga = np.zeros((nn, 2))
        self.origin = grid.origin
        self.wave_speed = math.sqrt(soil.p_wave_modulus / (soil.density * controls.mass_scaling))
        self.dt = controls.cfl * grid.cell / self.wave_speed
        self.time = 0.0
        self.n_steps = 0
        self.gravity_factor = 1.0
        self.contact_resultant = np.zeros(4)
        self._no_body = np.zeros(6)
        if initial_stress == "geostatic":
            self.sig[:] = geostatic_stress(self.x[:, 1], grid.depth, soil)
        else:
            self.gravity_factor = 0.0
        self._xmin = grid.origin[0] + (GHOST - 0.5) * grid.cell
        self._xmax = grid.origin[0] + (grid.shape[0] - GHOST - 0.5) * grid.cell
        self._ymax = grid.top

    @property
    def n_particles(self) -> int:
        """Number of soil particles."""
        return self.x.shape[0]

    @property
    def kinetic_energy(self) -> float:
        """Kinetic energy of the soil with the inertial (scaled) masses [J/m]."""
        return 0.5 * float(np.sum(self.m_inertia * np.sum(self.v * self.v, axis=1)))

    def step(self) -> None:
        """Advance the model by one time step :attr:`dt` [s]."""
        dt = self.dt
        gcon = self.body is not None and self.contact.method == "grid"
        if self.body is not None and not gcon:
            contact_forces(self.backend, self.x, self.v, self.vol, self.ut, self.fpart, self.body, self.contact,
                           self.soil.p_wave_modulus, self.grid.cell, dt, self.contact_resultant)
        else:
            self.fpart[:] = 0.0
            self.contact_resultant[:] = 0.0
        if gcon:
            body, shape, sp = self.body.state_vector(), self.body.shape, self.body.shape_params
        else:
            body, shape, sp = self._no_body, 0, self._no_body
        step = kernels.step_numba if self.backend == "numba" else kernels.step_numpy
        smooth = kernels.SMOOTHING_CODES[self.controls.smoothing]
        outside = step(self.x, self.v, self.m_inertia, self.m_weight, self.vol, self.sig, self.plastic,
                       self.plastic_dilation_rate, self.fpart,
                       self.origin, self.grid.cell, self.nny, self.fix, -GRAVITY * self.gravity_factor, dt,
                       self.controls.damping, self.controls.flip, smooth, self.kind, self.mp, self.gm, self.gp,
                       self.gf, self.gv, self.ga, gcon, shape, sp, body, self.contact.friction,
                       self.contact.reach * self.grid.cell, self.contact_resultant,
                       self.controls.transfer == "apic", self.affine)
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
        if not (np.all(np.isfinite(x)) and x[:, 0].min() > self._xmin and x[:, 0].max() < self._xmax
                and x[:, 1].min() > self._xmin and x[:, 1].max() < self._ymax):
            self._fail()

    def _fail(self) -> None:
        raise ConvergenceError(
            f"MPM run diverged or a particle left the grid at t = {self.time:.4g} s (non-finite or "
            "out-of-grid positions); reduce the Courant number, raise the damping or the mass scaling, or "
            "give the grid more clearance")

    def surface_profile(self, width: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The deformed soil surface: bin centres x [m] and surface height change Δy [m] from the original.

        The surface height in a bin of ``width`` (default: the cell size) is the highest particle there plus
        half a particle spacing; Δy > 0 is heave (the heap in front of the wheel), Δy < 0 the rut.
        """
        width = self.grid.cell if width is None else width
        edges = np.arange(0.0, self.grid.length + 0.5 * width, width)
        idx = np.clip(np.digitize(self.x[:, 0], edges) - 1, 0, edges.size - 2)
        top = np.full(edges.size - 1, np.nan)
        np.fmax.at(top, idx, self.x[:, 1])
        half = 0.5 * math.sqrt(float(np.median(self.vol)))
        centres = 0.5 * (edges[:-1] + edges[1:])
        return centres, top + half - self.grid.depth


def geostatic_stress(y: np.ndarray, depth: float, soil: MpmSoil) -> np.ndarray:
    """At-rest stress (σxx, σyy, σzz, σxy) [Pa] at height ``y`` [m] in a layer of ``depth`` [m], tension positive.

    σyy = −ρ·g·(depth − y), σxx = σzz = K0·σyy with the elastic K0 = ν/(1 − ν) (uniaxial strain).
    """
    syy = -soil.density * GRAVITY * (depth - np.asarray(y, dtype=float))
    out = np.zeros((np.size(y), 4))
    out[:, 1] = syy
    out[:, 0] = soil.k0 * syy
    out[:, 2] = soil.k0 * syy
    return out
