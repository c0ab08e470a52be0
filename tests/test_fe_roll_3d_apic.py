"""The affine (APIC) transfer of the 3D MPM (Jiang et al. 2015; :mod:`terramech.fe.roll.kernels3d`).

What the transfer must do, each checked against the property that defines it: an affine velocity field survives
particle → grid → particle exactly (a PIC blend damps it), the angular momentum of a freely spinning block is
conserved (PIC loses it), the compiled and NumPy back-ends agree, and on a laterally uniform problem the 3D step
is the 2D one.  All small (a few hundred to a few thousand particles; a few seconds).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")

from terramech.fe.roll import kernels3d  # noqa: E402
from terramech.fe.roll.cases import thesis_soil  # noqa: E402
from terramech.fe.roll.grid import Grid  # noqa: E402
from terramech.fe.roll.grid3d import Grid3D  # noqa: E402
from terramech.fe.roll.material import MATERIAL_ELASTIC, MpmSoil  # noqa: E402
from terramech.fe.roll.mpm import Controls, MpmModel  # noqa: E402
from terramech.fe.roll.mpm3d import MpmModel3D  # noqa: E402

from _mpm3d_twin import FIELDS, assert_backends_agree, wheel_half_model  # noqa: E402

#: a rectilinear grid (hz finer than hx, hy, as the lateral refinement of the 3D cases) [m]
_H = np.array([0.1, 0.1, 0.05])
_NODES = (14, 14, 24)  # nodes along x, y, z; the block sits well inside, away from the interior limit
_EPS = np.zeros((3, 3, 3))  # Levi-Civita
_EPS[0, 1, 2] = _EPS[1, 2, 0] = _EPS[2, 0, 1] = 1.0
_EPS[0, 2, 1] = _EPS[2, 1, 0] = _EPS[1, 0, 2] = -1.0


class _Block:
    """A free block of particles (no boundary conditions, no gravity, no damping, zero stress, elastic) driven
    through the 3D step kernel directly."""

    def __init__(self, jitter: float, seed: int = 1):
        rng = np.random.default_rng(seed)
        sp = _H / 2.0  # two particles per cell and direction
        lo, size = np.array([0.4, 0.4, 0.4]), np.array([0.5, 0.5, 0.4])  # the block [m]
        axes = [lo[c] + (np.arange(round(size[c] / sp[c])) + 0.5) * sp[c] for c in range(3)]
        xx, yy, zz = np.meshgrid(*axes, indexing="ij")
        self.x = np.column_stack([xx.ravel(), yy.ravel(), zz.ravel()])
        self.x += jitter * sp * rng.uniform(-0.5, 0.5, self.x.shape)
        n = self.x.shape[0]
        self.centre = self.x.mean(axis=0)
        self.vol = np.full(n, float(np.prod(sp)))
        self.mass = 1500.0 * self.vol
        self.sig = np.zeros((n, 6))
        self.dgam = np.zeros(n)
        self.fpart = np.zeros((n, 3))
        self.v = np.zeros((n, 3))
        self.cp = np.zeros((n, 9))
        nn = int(np.prod(_NODES))
        self.grid = [np.zeros(nn), np.zeros((nn, 3)), np.zeros((nn, 4)), np.zeros((nn, 3)), np.zeros((nn, 3))]
        self.fix = np.zeros((nn, 3), dtype=np.bool_)
        self.mp = np.array([1e3, 5e2])  # K, G [Pa]: elastic and soft (c_p ≈ 1 m/s: Δt = 3 ms is stable)

    def step(self, backend: str, apic: bool, flip: float, dt: float = 1e-3) -> None:
        func = kernels3d.step_numba if backend == "numba" else kernels3d.step_numpy
        out = func(self.x, self.v, self.mass, self.mass, self.vol, self.sig, self.dgam, self.fpart, np.zeros(3), _H,
                   _NODES[1], _NODES[2], self.fix, 0.0, dt, 0.0, flip, kernels3d.SMOOTHING_CODES_3D["none"],
                   0.0, MATERIAL_ELASTIC, self.mp, *self.grid, apic, self.cp)
        assert out == 0

    def angular_momentum(self) -> np.ndarray:
        """Σ m_p (x_p × v_p + ε : (C_p D)ᵀ) [kg·m²/s] about the origin, D = diag(h²/4) (the APIC particle's
        angular momentum, Jiang et al. 2015; with C = 0 the plain particle sum)."""
        b = self.cp.reshape(-1, 3, 3) * (_H * _H / 4.0)[None, None, :]
        spin = np.einsum("kab,pba->pk", _EPS, b)
        return np.sum(self.mass[:, None] * (np.cross(self.x, self.v) + spin), axis=0)


def _affine_field(block: _Block, a: np.ndarray, v0: np.ndarray) -> np.ndarray:
    return v0 + (block.x - block.centre) @ a.T


_A = np.array([[0.3, -1.1, 0.4], [0.7, -0.2, 0.9], [-0.5, 0.6, 0.5]])  # a general velocity gradient [1/s]
_V0 = np.array([0.2, -0.1, 0.05])  # [m/s]


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_apic_carries_an_affine_velocity_field_through_grid_and_back_exactly(backend):
    """v = v0 + A (x − x_c) with C_p = A on jittered particles: after one step (no forces act in it: zero stress,
    no gravity) APIC returns v_p = v(x_p) at the step's start and C_p = A to round-off (1e-12 of |v|: the
    B-splines reproduce linear fields and Σ N (x_i − x_p)(x_i − x_p)ᵀ = h²/4 exactly, also with hz ≠ hx).  The
    indentation's FLIP 0.95 blend and pure PIC instead change it (measured max error 0.45 % / 9.0 % of max |v|, C_p
    error 7·10⁻¹⁴; asserted > 0.2 % and > 4 %), and PIC loses kinetic energy (a projection; measured 9 %,
    asserted > 3 %)."""
    errors = {}
    for name, apic, flip in (("apic", True, 0.0), ("flip0.95", False, 0.95), ("pic", False, 0.0)):
        blk = _Block(jitter=0.8)
        blk.v[:] = _affine_field(blk, _A, _V0)
        if apic:
            blk.cp[:] = _A.ravel()
        expect = blk.v.copy()
        energy0 = float(np.sum(blk.mass * np.sum(blk.v ** 2, axis=1)))
        blk.step(backend, apic, flip)
        scale = np.max(np.abs(expect))
        errors[name] = np.max(np.abs(blk.v - expect)) / scale
        if apic:
            np.testing.assert_allclose(blk.cp, np.broadcast_to(_A.ravel(), blk.cp.shape), rtol=0.0,
                                       atol=1e-12 * np.max(np.abs(_A)))
        if name == "pic":
            assert float(np.sum(blk.mass * np.sum(blk.v ** 2, axis=1))) < 0.97 * energy0
    assert errors["apic"] < 1e-12
    assert errors["flip0.95"] > 2e-3
    assert errors["pic"] > 4e-2


def test_apic_conserves_the_angular_momentum_of_a_freely_spinning_block_and_pic_loses_it():
    """A block spinning about a tilted axis (ω = (1, 2, 3) rad/s, ω·Δt = 0.011 per step) for 40 steps with no
    boundary conditions or damping: APIC keeps Σ m (x × v + ε:(C D)ᵀ) to 1e-12 relative (Jiang et al. 2015 prove
    it exact; the internal forces of a symmetric stress have no moment; measured 4·10⁻¹⁴), while PIC, which drops
    the affine part at every transfer, loses over half of it (measured 95 %)."""
    omega = np.array([1.0, 2.0, 3.0])
    spin = np.array([[0.0, -omega[2], omega[1]], [omega[2], 0.0, -omega[0]], [-omega[1], omega[0], 0.0]])
    result = {}
    for apic in (True, False):
        blk = _Block(jitter=0.0)
        blk.v[:] = _affine_field(blk, spin, np.zeros(3))
        blk.cp[:] = spin.ravel() if apic else 0.0
        start = blk.angular_momentum()
        for _ in range(40):
            blk.step("numba", apic, 0.0, dt=3e-3)
        result[apic] = (start, blk.angular_momentum())
    a0, a1 = result[True]
    np.testing.assert_allclose(a1, a0, rtol=0.0, atol=1e-12 * np.linalg.norm(a0))
    p0, p1 = result[False]
    assert np.linalg.norm(p1) < 0.5 * np.linalg.norm(p0)


@pytest.mark.parametrize("model", ["drucker-prager", "mohr-coulomb"])
def test_3d_apic_numba_and_numpy_backends_give_the_same_run(model):
    """The two back-ends of the APIC step run the same operations in the same order: after 20 steps of a loaded,
    rolling, yielding half model (hz = h/2) positions, velocities, affine matrices and stresses agree to 1e-12
    (measured: bitwise equal)."""
    def build(backend):
        return wheel_half_model(Controls(backend=backend, transfer="apic", damping=0.05), model, cell_z=0.025)

    a, _ = assert_backends_agree(build, FIELDS + ("affine",))
    assert np.max(np.abs(a.affine)) > 0.0


def test_3d_apic_on_a_laterally_uniform_block_is_the_2d_apic():
    """A geostatic elastic block, uniform along z with every node held in z (plane strain), set moving with a
    non-affine velocity field: after 30 APIC steps each z layer of the 3D model equals the 2D model particle by
    particle — positions, in-plane velocities, affine matrices (in-plane part; the z row and column stay 0) and
    stresses (σxx, σyy, σzz, σxy; σyz = σxz = 0) — to 1e-9 of each field's size (round-off of a different summation
    order; measured ≤ 3·10⁻¹⁵).  Smoothing "none" (the 3D "cell"/"block" spread a volumetric correction over three
    normal strains, the 2D ones over two), damping 0.1 on both."""
    soil = MpmSoil(density=1800.0, youngs_modulus=2e6, poisson_ratio=0.3, model="elastic")
    ctrl = Controls(transfer="apic", smoothing="none", damping=0.1)
    two = MpmModel(Grid(length=0.6, depth=0.3, cell=0.1, clearance=0.2), soil, ctrl)
    three = MpmModel3D(Grid3D(length=0.6, depth=0.3, half_width=0.2, cell=0.1, clearance=0.2), soil, ctrl)
    three.fix[:, 2] = True
    nz = three.n_particles // two.n_particles
    for m in (two, three):
        x, y = m.x[:, 0], m.x[:, 1]
        m.v[:, 0] = 0.05 * np.sin(math.pi * y / 0.3) * np.cos(2.0 * x)
        m.v[:, 1] = -0.03 * np.sin(math.pi * x / 0.6) * y / 0.3
    for _ in range(30):
        two.step()
        three.step()
    layers = lambda a: a.reshape(two.n_particles, nz, -1)  # noqa: E731 (3D particle (i·ny + j)·nz + k)
    aff3 = layers(three.affine).reshape(two.n_particles, nz, 3, 3)
    aff2 = two.affine.reshape(-1, 2, 2)
    pairs = (("x", layers(three.x)[:, :, :2], two.x), ("v", layers(three.v)[:, :, :2], two.v),
             ("affine", aff3[:, :, :2, :2], aff2), ("sig", layers(three.sig)[:, :, :4], two.sig))
    assert np.max(np.abs(two.affine)) > 0.0
    for name, a3, a2 in pairs:
        scale = np.max(np.abs(a2))
        np.testing.assert_allclose(a3, np.broadcast_to(a2[:, None], a3.shape), rtol=0.0, atol=1e-9 * scale,
                                   err_msg=name)
    assert np.max(np.abs(three.v[:, 2])) == 0.0 and np.max(np.abs(aff3[:, :, 2, :])) == 0.0
    assert np.max(np.abs(aff3[:, :, :, 2])) < 1e-9 * np.max(np.abs(aff2))
    assert np.max(np.abs(three.sig[:, 4:])) < 1e-9 * np.max(np.abs(two.sig))


def test_3d_model_accepts_apic_and_keeps_flip_unchanged():
    """``Controls(transfer="apic")`` builds a 3D model with zero affine matrices; the FLIP transfer never touches
    them (the kernels take ``cp`` but a FLIP step must leave it 0)."""
    grid = Grid3D(length=0.4, depth=0.2, half_width=0.2, cell=0.1, clearance=0.1)
    m = MpmModel3D(grid, thesis_soil(), Controls(transfer="apic"))
    assert m.affine.shape == (m.n_particles, 9) and not m.affine.any()
    f = MpmModel3D(grid, thesis_soil(), Controls(flip=0.95))
    for _ in range(3):
        f.step()
    assert not f.affine.any() and np.max(np.abs(f.v)) > 0.0
