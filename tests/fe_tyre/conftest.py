"""Shared fixtures of the FE tyre tests: a coarse mesh that keeps each ccx job around a second."""

import pytest

from terramech.fe.tyre.ccx import INSTALL_HINT, ccx_available
from terramech.fe.tyre.model import TyreModel

needs_ccx = pytest.mark.skipif(not ccx_available(), reason=f"ccx (CalculiX) not installed: {INSTALL_HINT}")


@pytest.fixture(scope="session")
def coarse_model() -> TyreModel:
    """24 meridional elements, one tread row, 3° sector: about 300 nodes."""
    return TyreModel().with_mesh(n_meridional=24, n_tread=1, sector_angle=float(__import__("numpy").radians(3.0)))
