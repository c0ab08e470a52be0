"""Footprint model and the Cz(pressure, load) table for the pneumatic tyre."""

import numpy as np
import pytest

from terramech.fe.tyre.footprint import FootprintJob, footprint_deck, quarter_mesh, run_footprint
from terramech.fe.tyre.model import TyreModel

from .conftest import needs_ccx


def test_quarter_mesh_spans_half_circle_and_half_section():
    job = FootprintJob(TyreModel().with_mesh(n_meridional=24, n_tread=1), 242e3, n_contact=8, n_rest=6)
    qm, sm, mid = quarter_mesh(job)
    assert qm.thetas[0] == pytest.approx(-np.pi / 2) and qm.thetas[-1] == pytest.approx(np.pi / 2)
    assert qm.coords[:, 2].min() == pytest.approx(0.0, abs=1e-12)  # z >= 0 half
    x = qm.coords[qm.elements - 1]
    e1, e2, e3 = x[:, 1] - x[:, 0], x[:, 3] - x[:, 0], x[:, 4] - x[:, 0]
    assert np.all(np.einsum("ij,ij->i", np.cross(e1, e2), e3) > 0)
    deck = footprint_deck(job)
    assert "*CONTACT PAIR" in deck and "SYMZ, 3, 3" in deck and "SYMX, 1, 1" in deck


@needs_ccx
@pytest.mark.slow
def test_deflection_rises_with_load_and_falls_with_pressure(tmp_path):
    # thesis §5.2.1 / Fig 5.3; about 3–6 minutes on 2 shared cores
    model = TyreModel().with_mesh(n_meridional=24, n_tread=1)
    res = {p: run_footprint(FootprintJob(model, p, travel=0.035, n_contact=8, n_rest=6, increments=8),
                            str(tmp_path / f"p{p:g}")) for p in (160e3, 242e3)}
    for r in res.values():
        assert np.all(np.diff(r.load) > 0) and np.all(np.diff(r.deflection) >= 0)
        assert np.all(np.diff(r.contact_area) >= -1e-12)
    assert res[160e3].deflection_at(3e3) > res[242e3].deflection_at(3e3)


@needs_ccx
@pytest.mark.slow
def test_larger_belt_angle_gives_more_deflection(tmp_path):
    # thesis Fig 5.5: ±18° → ±22° belts, deflection at 5 kN 3.88 → 3.94 cm (+1.6 %): softer with the larger angle
    model = TyreModel().with_mesh(n_meridional=24, n_tread=1)
    d = {}
    for angle in (18.0, 22.0):
        m = model.with_materials(belt_angle=float(np.radians(angle)))
        # 16 increments: ccx 2.20 cuts some ±22° runs below its minimum increment, depending on the increment
        # count (measured 2026-12-14: previous section, 20 fails, 16 and 30 converge and agree to 0.02 %; with the
        # carcass turn-up and 6 mm sidewall, 24 and 30 fail, 16 converges)
        r = run_footprint(FootprintJob(m, 242e3, travel=0.03, n_contact=8, n_rest=6, increments=16),
                          str(tmp_path / f"a{angle:g}"))
        d[angle] = r.deflection_at(5e3)
    assert d[22.0] > d[18.0]
