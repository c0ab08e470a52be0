"""Small soil meshes shared by the explicit-solver tests (not a test module)."""

from __future__ import annotations

import numpy as np


def small_soil_mesh(soil, geometry):
    """(mesh, vertical axis): the level-0 plane-strain indentation mesh of ``soil``, or for ``"3d"`` a
    0.2 × 0.2 × 0.2 m block of 2 × 2 × 2 hex20 below z = 0."""
    import felupe as fem

    from terramech.fe.soil.indentation import IndentationInput, indentation_mesh

    if geometry == "3d":
        return fem.mesh.Grid(*(np.linspace(0.0, 0.2, 3),) * 2, np.linspace(-0.2, 0.0, 3)).convert(order=2), 2
    return indentation_mesh(IndentationInput(soil, refinement=0)), 1
