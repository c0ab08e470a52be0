"""Cz(pressure, load) tables of real tyres and the pneumatic tyre built from them (thesis §6.4, Eq 6.20)."""

import numpy as np
import pytest

from terramech.errors import ParameterError
from terramech.wheel import PneumaticTyre
from terramech.wheel.tyre_tables import StiffnessTable, read_stiffness_table, vertical_stiffness


def _table():
    # deflection δ = W / (k0 + k1 p): bilinear interpolation is exact in load at the grid points
    p = np.array([160e3, 200e3, 242e3])
    w = np.array([1e3, 3e3, 5e3, 7e3])
    d = w[None, :] / (1e5 + 0.5 * p[:, None])
    return StiffnessTable(pressure=p, load=w, deflection=d)


def test_vertical_stiffness_is_load_over_deflection_at_table_points():
    assert vertical_stiffness(200e3, 5e3, _table()) == pytest.approx(1e5 + 0.5 * 200e3, rel=1e-12)


def test_vertical_stiffness_vectorises_and_interpolates_between_pressures():
    cz = vertical_stiffness(np.array([160e3, 180e3, 242e3]), 3e3, _table())
    assert cz.shape == (3,)
    assert cz[0] < cz[1] < cz[2]
    d = 0.5 * (3e3 / (1e5 + 0.5 * 160e3) + 3e3 / (1e5 + 0.5 * 200e3))  # deflection linear in pressure
    assert cz[1] == pytest.approx(3e3 / d, rel=1e-12)


def test_vertical_stiffness_refuses_extrapolation():
    with pytest.raises(ParameterError, match="stiffness table"):
        vertical_stiffness(100e3, 3e3, _table())
    with pytest.raises(ParameterError, match="stiffness table"):
        vertical_stiffness(200e3, 9e3, _table())


def test_packaged_p235_table_is_stiffer_at_higher_pressure_and_near_the_thesis_footprint():
    # the shipped FE footprint table: deflection rises with load and falls with pressure (thesis Fig 5.3); its
    # 242 kPa / 5 kN deflection within 5 % of the thesis's 2.23 cm (§5.2.1); every row says where it came from
    t = read_stiffness_table("P235/75R17")
    assert t.tyre == "P235/75R17" and "CalculiX" in t.source
    assert np.all(np.diff(t.deflection, axis=1) > 0)
    assert np.all(np.diff(t.deflection, axis=0) < 0)
    assert 5e3 / vertical_stiffness(242e3, 5e3) == pytest.approx(0.0223, rel=0.05)
    cz = vertical_stiffness(np.array([160e3, 200e3, 242e3]), 5e3)
    assert np.all(np.diff(cz) > 0) and 1e5 < cz[0] and cz[-1] < 5e5  # thesis §6.4 range 1e5–5e5 N/m


def test_pneumatic_tyre_from_the_table_deflects_as_the_fe_footprint():
    # PneumaticTyre's deflection δ = W/Cz (Eq 6.20) at its working load equals the FE table's deflection
    t = read_stiffness_table()
    k = int(np.searchsorted(t.load, 5e3))
    tyre = PneumaticTyre.from_stiffness_table(0.381, 0.235, 242e3, 5e3, name="P235/75R17")
    assert tyre.deflection(5e3) == pytest.approx(t.deflection[-1, k], rel=1e-12)
    soft = PneumaticTyre.from_stiffness_table(0.381, 0.235, 160e3, 5e3)
    assert soft.stiffness < tyre.stiffness  # lower inflation, softer tyre
    with pytest.raises(ParameterError, match="inflation_pressure"):
        PneumaticTyre.from_stiffness_table(0.381, 0.235, 300e3, 5e3)


def test_unknown_table_names_the_known_tyres():
    with pytest.raises(ParameterError, match="P235/75R17"):
        read_stiffness_table("no-such-tyre")
