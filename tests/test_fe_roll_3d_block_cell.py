"""The blended block–cell volumetric smoothing of the 3D MPM (:mod:`terramech.fe.roll.kernels3d`).

``smoothing="block-cell"`` with ``Controls(cell_weight=w)`` replaces a particle's ``tr L`` by
``ε̄v = ε̄v_block + w (ε̄v_cell − ε̄v_block)``: the 2 × 2 × 2-cell block mean, which does not lock but lets a
held wheel's yielded soil creep away, plus w times the within-block deviation of the cell mean, which gives
those creeping modes a volumetric stiffness w·K (docs/fe_roll_3d.md, "The block-cell smoothing").  Checked here
against its definition: the two ends of the blend are the block and the cell smoothings, the smoothed dilatation
is linear in w, and the back-ends agree; plus the input checks.  All small (a few seconds).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

pytest.importorskip("numba")

from terramech.errors import ParameterError  # noqa: E402
from terramech.fe.roll.grid import Grid  # noqa: E402
from terramech.fe.roll.material import MpmSoil  # noqa: E402
from terramech.fe.roll.mpm import Controls, MpmModel  # noqa: E402

from _mpm3d_twin import FIELDS, assert_backends_agree, wheel_half_model  # noqa: E402

_BASE = Controls(damping=0.05, flip=0.95, smoothing="block")


def _run(controls: Controls, steps: int = 20):
    m = wheel_half_model(controls, "drucker-prager", cell_z=0.025)
    vol0 = m.vol.copy()
    for _ in range(steps):
        m.step()
    return m, m.vol / vol0 - 1.0


def test_block_cell_at_weight_zero_is_the_block_and_at_weight_one_the_cell_smoothing():
    """w = 0 adds 0·(cell − block) to the block mean: the run is the block smoothing's bit for bit.  w = 1 gives
    block + (cell − block), the cell mean up to the round-off of that difference: 1e-12 of each field's size
    (measured ≤ 1e-15).  After 20 steps of a yielding, rolling half model."""
    a, _ = _run(_BASE)
    b, _ = _run(replace(_BASE, smoothing="block-cell", cell_weight=0.0))
    for name in FIELDS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    c, _ = _run(replace(_BASE, smoothing="cell"))
    d, _ = _run(replace(_BASE, smoothing="block-cell", cell_weight=1.0))
    for name in FIELDS:
        np.testing.assert_allclose(getattr(d, name), getattr(c, name), rtol=1e-12,
                                   atol=1e-12 * np.max(np.abs(getattr(c, name))), err_msg=name)
    assert np.max(np.abs(a.sig - c.sig)) > 1e-3 * np.max(np.abs(a.sig))  # the two ends differ: the test bites


def test_block_cell_dilatation_of_one_step_is_linear_in_the_cell_weight():
    """In one step from the same state the particles' volume change is ``(1 + ε̄v Δt)`` with ε̄v linear in w, so
    the change at w = 0.3 is 0.7 × the block's + 0.3 × the cell's, to 1e-9 of its size (round-off; the one-step
    velocity field does not depend on the smoothing, which acts after the grid update)."""
    dv = {w: _run(replace(_BASE, smoothing="block-cell", cell_weight=w), steps=1)[1] for w in (0.0, 0.3, 1.0)}
    size = np.max(np.abs(dv[0.3]))
    assert size > 0.0 and np.max(np.abs(dv[1.0] - dv[0.0])) > 0.01 * size
    np.testing.assert_allclose(dv[0.3], 0.7 * dv[0.0] + 0.3 * dv[1.0], rtol=0.0, atol=1e-9 * size)


@pytest.mark.parametrize("model", ["drucker-prager", "mohr-coulomb"])
def test_3d_block_cell_numba_and_numpy_backends_give_the_same_run(model):
    """Both back-ends of the blend run the same operations in the same order (1e-12 of each field, 20 steps of a
    loaded, rolling, yielding half model, hz = h/2)."""
    def build(backend):
        return wheel_half_model(replace(_BASE, backend=backend, smoothing="block-cell", cell_weight=0.2), model,
                                cell_z=0.025)

    assert_backends_agree(build)


def test_cell_weight_is_refused_where_it_would_not_act():
    with pytest.raises(ParameterError, match="block-cell"):
        Controls(smoothing="block", cell_weight=0.2)
    with pytest.raises(ParameterError, match="cell_weight"):
        Controls(smoothing="block-cell", cell_weight=1.5)
    soil = MpmSoil(density=1800.0, youngs_modulus=2e6, poisson_ratio=0.3, model="elastic")
    with pytest.raises(ParameterError, match="3D kernels only"):
        MpmModel(Grid(length=0.6, depth=0.3, cell=0.1, clearance=0.2), soil,
                 Controls(smoothing="block-cell", cell_weight=0.2))
