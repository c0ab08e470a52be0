"""The projected volumetric smoothings of the 3D MPM (:mod:`terramech.fe.roll.kernels3d`): nodal (B-spline),
and, for the uniform-field and back-end checks, the trilinear-hat projections ``"linear"`` and ``"coarse"``.

``smoothing="nodal"`` replaces a particle's ``tr L`` by ``ε̄v_p = Σi N_ip (Σq N_iq V_q tr L_q)/(Σq N_iq V_q)``
(Mast et al. 2012; the 2D ``SMOOTH_NODAL``).  Checked here against what defines it: the compiled and NumPy
back-ends agree on a yielding wheel run, a uniform volumetric strain rate passes the projection unchanged (and a
non-uniform one does not), and on a plane-strain field (every node held in z) it gives each z layer the 2D nodal
model's smoothed dilatation.  All small (a few seconds).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("numba")

from terramech.fe.roll import kernels3d  # noqa: E402
from terramech.fe.roll.grid import Grid  # noqa: E402
from terramech.fe.roll.grid3d import Grid3D  # noqa: E402
from terramech.fe.roll.material import MATERIAL_ELASTIC, MpmSoil  # noqa: E402
from terramech.fe.roll.mpm import Controls, MpmModel  # noqa: E402
from terramech.fe.roll.mpm3d import MpmModel3D  # noqa: E402

from _mpm3d_twin import assert_backends_agree, wheel_half_model  # noqa: E402

_H = np.array([0.1, 0.1, 0.05])  # a rectilinear grid (hz finer, as the lateral refinement of the 3D cases) [m]
_NODES = (14, 14, 24)  # nodes along x, y, z; the block sits well inside the grid's interior


def _free_block_step(smooth: str, grad: np.ndarray, nonaffine: float) -> tuple[np.ndarray, np.ndarray]:
    """One NumPy-kernel APIC step of a free, stress-free, weightless elastic block of jittered particles (two per
    cell and direction) moving with ``v = grad·(x − c)`` plus ``nonaffine`` × a sine field.  Returns the
    particles' volumes [m³] and stresses [Pa] after the step.

    With zero stress there are no grid forces, and the APIC transfer carries an affine field to the nodes exactly
    (``C_p = grad``): every particle's ``L_p`` is then ``grad`` to round-off."""
    rng = np.random.default_rng(3)
    sp = _H / 2.0
    lo, size = np.array([0.4, 0.4, 0.4]), np.array([0.5, 0.5, 0.4])
    axes = [lo[c] + (np.arange(round(size[c] / sp[c])) + 0.5) * sp[c] for c in range(3)]
    x = np.column_stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")])
    x += 0.8 * sp * rng.uniform(-0.5, 0.5, x.shape)
    n = x.shape[0]
    vol = np.full(n, float(np.prod(sp)))
    mass = 1500.0 * vol
    v = (x - x.mean(axis=0)) @ grad.T
    v[:, 0] += nonaffine * np.sin(7.0 * x[:, 0]) * np.cos(5.0 * x[:, 2])
    cp = np.tile(grad.ravel(), (n, 1))
    sig = np.zeros((n, 6))
    nn = int(np.prod(_NODES))
    grid = [np.zeros(nn), np.zeros((nn, 3)), np.zeros((nn, 4)), np.zeros((nn, 3)), np.zeros((nn, 3))]
    out = kernels3d.step_numpy(x, v, mass, mass, vol, sig, np.zeros(n), np.zeros((n, 3)), np.zeros(3), _H,
                               _NODES[1], _NODES[2], np.zeros((nn, 3), dtype=np.bool_), 0.0, 1e-3, 0.0, 1.0,
                               kernels3d.SMOOTHING_CODES_3D[smooth], 0.0, MATERIAL_ELASTIC, np.array([1e3, 5e2]), *grid,
                               True, cp)
    assert out == 0
    return vol, sig


@pytest.mark.parametrize("smooth", ["nodal", "linear", "coarse"])
def test_projection_smoothing_reproduces_a_uniform_volumetric_strain_rate_exactly(smooth):
    """A homogeneous compression (with shear) of a jittered block: every particle has the same ``tr L``, and a
    lumped projection onto the nodes (quadratic B-splines), the cell-centre hats (``"linear"``) or the 2h-grid
    hats (``"coarse"``) and back must return it unchanged (the weights of a particle and of a node are
    normalised), so volumes and stresses after the step equal the unsmoothed step's to round-off (1e-12
    relative; measured ~1e-16).  A non-uniform field (a sine added to v_x) must be changed by the projection
    (relative volume-change difference > 1 %), or the first check proves nothing."""
    grad = np.array([[-0.3, 0.05, 0.0], [0.02, -0.5, 0.01], [0.0, -0.04, -0.2]])  # [1/s], tr = −1
    vol0 = float(np.prod(_H / 2.0))
    vn, sn = _free_block_step(smooth, grad, 0.0)
    v0, s0 = _free_block_step("none", grad, 0.0)
    np.testing.assert_allclose(vn / vol0 - 1.0, -1e-3, rtol=1e-9)  # ΔV/V = tr(grad)·Δt
    np.testing.assert_allclose(vn, v0, rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(sn, s0, rtol=0.0, atol=1e-12 * np.max(np.abs(s0)))
    assert np.max(np.abs(s0)) > 0.0
    vn, _ = _free_block_step(smooth, grad, 0.3)
    v0, _ = _free_block_step("none", grad, 0.3)
    assert np.max(np.abs(vn - v0)) > 0.01 * np.max(np.abs(v0 - vol0))


@pytest.mark.parametrize("model, smooth", [("drucker-prager", "nodal"), ("mohr-coulomb", "nodal"),
                                           ("mohr-coulomb", "linear"), ("drucker-prager", "coarse")])
def test_3d_projection_numba_and_numpy_backends_give_the_same_run(model, smooth):
    """Both back-ends of the nodal, linear and coarse projections run the same operations in the same order: after
    20 steps of a loaded, rolling, yielding half model (hz = h/2, FLIP) positions, velocities, stresses, volumes,
    plastic multipliers and contact springs agree to 1e-12 of each field's size."""
    def build(backend):
        return wheel_half_model(Controls(backend=backend, smoothing=smooth, damping=0.05), model, cell_z=0.025)

    assert_backends_agree(build)


def _plane_strain_pair(smoothing: str) -> tuple[MpmModel, MpmModel3D, np.ndarray, np.ndarray]:
    """The 2D model and the 3D model of the same geostatic elastic block, uniform along z with every 3D node
    held in z, both given the same non-affine in-plane velocity field and stepped once; with the particles'
    relative volume changes ``V/V0 − 1`` of the step (2D, 3D)."""
    soil = MpmSoil(density=1800.0, youngs_modulus=2e6, poisson_ratio=0.3, model="elastic")
    ctrl = Controls(smoothing=smoothing, damping=0.1)
    two = MpmModel(Grid(length=0.6, depth=0.3, cell=0.1, clearance=0.2), soil, ctrl)
    three = MpmModel3D(Grid3D(length=0.6, depth=0.3, half_width=0.2, cell=0.1, clearance=0.2), soil, ctrl)
    three.fix[:, 2] = True
    change = []
    for m in (two, three):
        x, y = m.x[:, 0], m.x[:, 1]
        m.v[:, 0] = 0.05 * np.sin(math.pi * y / 0.3) * np.cos(2.0 * x)
        m.v[:, 1] = -0.03 * np.sin(math.pi * x / 0.6) * y / 0.3
        vol0 = m.vol.copy()
        m.step()
        change.append(m.vol / vol0 - 1.0)
    return two, three, change[0], change[1]


def test_3d_nodal_on_a_laterally_uniform_block_gives_the_2d_nodal_dilatation():
    """On a plane-strain field each z layer's particles see the 2D stencil times z weights that sum to the same
    value for every particle, so the 3D projection's ``ε̄v`` is the 2D nodal model's: after one step each
    layer's relative volume changes (~1e-4) equal the 2D model's to 1e-9 of their size (round-off of a different
    summation order; measured 2e-12) and the trace of its stresses (elastic: Δtr σ = 3K ε̄v Δt in both, ~500 Pa
    on ~9 kPa) to 1e-12 of its size (measured 2e-16).  The same run with smoothing "none" must differ from the nodal
    one by more than 1 % of the volume change, or the check proves nothing.  Only one step: the 3D step spreads
    ``ε̄v − tr L`` over three normal strains (Δε_zz ≠ 0) and the 2D one over the two in-plane ones, so the
    deviatoric stresses, and with them later steps, differ by design (the same reason the APIC 3D-vs-2D test uses
    "none")."""
    two, three, dv2, dv3 = _plane_strain_pair("nodal")
    nz = three.n_particles // two.n_particles
    layers = lambda a: a.reshape(two.n_particles, nz)  # noqa: E731 (3D particle (i·ny + j)·nz + k)
    size = np.max(np.abs(dv2))
    np.testing.assert_allclose(layers(dv3), np.broadcast_to(dv2[:, None], (two.n_particles, nz)), rtol=0.0,
                               atol=1e-9 * size)
    tr2 = two.sig[:, :3].sum(axis=1)
    tr3 = layers(three.sig[:, :3].sum(axis=1))
    np.testing.assert_allclose(tr3, np.broadcast_to(tr2[:, None], tr3.shape), rtol=0.0,
                               atol=1e-12 * np.max(np.abs(tr2)))
    _, _, plain, _ = _plane_strain_pair("none")
    assert size > 0.0 and np.max(np.abs(plain - dv2)) > 0.01 * size
