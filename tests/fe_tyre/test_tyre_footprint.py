"""Footprint model and the Cz(pressure, load) table for the pneumatic tyre."""

import numpy as np
import pytest

from terramech.errors import ParameterError
from terramech.fe.tyre.footprint import (FootprintJob, StiffnessTable, footprint_deck, quarter_mesh,
                                         run_footprint, vertical_stiffness)
from terramech.fe.tyre.model import TyreModel

from .conftest import needs_ccx


def _table():
    # deflection δ = W / (k0 + k1 p) + W²·1e-12: bilinear interpolation is exact at the grid points
    p = np.array([160e3, 200e3, 242e3])
    w = np.array([1e3, 3e3, 5e3, 7e3])
    d = w[None, :] / (1e5 + 0.5 * p[:, None])
    return StiffnessTable(pressure=p, load=w, deflection=d)


def test_vertical_stiffness_is_load_over_deflection_at_table_points():
    t = _table()
    cz = vertical_stiffness(200e3, 5e3, t)
    assert cz == pytest.approx(1e5 + 0.5 * 200e3, rel=1e-12)


def test_vertical_stiffness_vectorises_and_interpolates_between_pressures():
    t = _table()
    cz = vertical_stiffness(np.array([160e3, 180e3, 242e3]), 3e3, t)
    assert cz.shape == (3,)
    assert cz[0] < cz[1] < cz[2]  # stiffer with pressure in this table
    # linear interpolation of deflection between 160 and 200 kPa at 180 kPa
    d = 0.5 * (3e3 / (1e5 + 0.5 * 160e3) + 3e3 / (1e5 + 0.5 * 200e3))
    assert cz[1] == pytest.approx(3e3 / d, rel=1e-12)


def test_vertical_stiffness_refuses_extrapolation():
    with pytest.raises(ParameterError, match="FE footprint table"):
        vertical_stiffness(100e3, 3e3, _table())
    with pytest.raises(ParameterError, match="FE footprint table"):
        vertical_stiffness(200e3, 9e3, _table())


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
        r = run_footprint(FootprintJob(m, 242e3, travel=0.03, n_contact=8, n_rest=6, increments=20),
                          str(tmp_path / f"a{angle:g}"))
        d[angle] = r.deflection_at(5e3)
    assert d[22.0] > d[18.0]


def test_packaged_cz_table_is_stiffer_at_higher_pressure_and_softens_with_deflection_rate():
    # the shipped FE table (data/footprint_cz.csv): deflection rises with load and falls with pressure (thesis
    # Fig 5.3); its 242 kPa / 5 kN deflection is within 5 % of the thesis's 2.23 cm (§5.2.1)
    from terramech.fe.tyre.footprint import read_stiffness_table

    t = read_stiffness_table()
    assert np.all(np.diff(t.deflection, axis=1) > 0)
    assert np.all(np.diff(t.deflection, axis=0) < 0)
    assert 5e3 / vertical_stiffness(242e3, 5e3) == pytest.approx(0.0223, rel=0.05)
    cz = vertical_stiffness(np.array([160e3, 200e3, 242e3]), 5e3)
    assert np.all(np.diff(cz) > 0) and 1e5 < cz[0] and cz[-1] < 5e5  # design note: 1e5–5e5 N/m
