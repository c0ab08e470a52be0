"""The numba / NumPy twin run of the 3D MPM kernels, shared by tests/test_fe_roll_3d*.py: a small loaded, rolling,
yielding half model stepped on both back-ends, and the check that the two states agree."""
from __future__ import annotations

import math

import numpy as np

from terramech.fe.roll.contact import ContactLaw
from terramech.fe.roll.grid3d import Grid3D
from terramech.fe.roll.kernels import SHAPE_CIRCLE
from terramech.fe.roll.material import MpmSoil
from terramech.fe.roll.mpm import Controls
from terramech.fe.roll.mpm3d import MpmModel3D
from terramech.fe.roll.wheel import RigidBody

#: The plain wheel of the twin runs: (R, b/2, r_f) [m].
PLAIN = (0.15, 0.08, 0.02)
#: The state arrays every twin run compares.
FIELDS = ("x", "v", "sig", "vol", "plastic", "ut")


def wheel_half_model(controls: Controls, model: str, wheel=PLAIN, dilation_angle: float = 0.0,
                     cell_z: float | None = None) -> MpmModel3D:
    """A 0.5 × 0.2 × 0.15 m half block (h 0.05 m, ``cell_z`` optional) of c–φ soil (c 5 kPa, φ 30°, ψ
    ``dilation_angle`` [rad]) under a wheel pressed down with 20 kN and pulled at 0.5 m/s: it yields and touches
    within a few steps."""
    grid = Grid3D(length=0.5, depth=0.2, half_width=0.15, cell=0.05, clearance=0.3, cell_z=cell_z)
    soil = MpmSoil(density=2000.0, youngs_modulus=1e7, poisson_ratio=0.3, cohesion=5e3,
                   friction_angle=math.radians(30.0), dilation_angle=dilation_angle, model=model)
    body = RigidBody(SHAPE_CIRCLE, np.array([0.15, 0.0, 0.0, 0.0]), np.array([0.25, 0.2 + 0.15 - 0.004]),
                     mass=50.0, inertia=1.0, vx=lambda t: 0.5, vy=None, omega=None, fy=lambda t: -2e4)
    return MpmModel3D(grid, soil, controls, body=body, wheel=np.array(wheel), contact=ContactLaw(0.5))


def assert_backends_agree(build, fields=FIELDS, steps: int = 20) -> tuple[MpmModel3D, MpmModel3D]:
    """Step ``build("numba")`` and ``build("numpy")`` ``steps`` times and assert that the soil yielded, the wheel
    touched it and every array of ``fields`` agrees to 1e-12 of its size; returns the two models."""
    runs, touching = [], 0.0
    for backend in ("numba", "numpy"):
        m = build(backend)
        for _ in range(steps):
            m.step()
            touching = max(touching, m.contact_resultant[3])
        runs.append(m)
    a, b = runs
    assert np.max(a.plastic) > 0.0 and touching > 0  # covers plastic returns and contact
    for name in fields:
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=1e-12,
                                   atol=1e-12 * np.max(np.abs(getattr(a, name))), err_msg=name)
    return a, b
