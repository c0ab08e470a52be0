"""CalculiX runs of the tyre on a coarse mesh (skipped with a message when ccx is absent)."""

import dataclasses

import numpy as np
import pytest

from terramech.fe.tyre.ccx import CcxFailedError, CcxNotFoundError, run_ccx
from terramech.fe.tyre.deck import ModalJob
from terramech.fe.tyre.geometry import TyreSection
from terramech.fe.tyre.modal import FAMILY_LATERAL, FAMILY_RADIAL, FAMILY_TORSIONAL, modal_analysis, run_modal_job
from terramech.fe.tyre.parse import read_eigenvalues

from .conftest import needs_ccx


@needs_ccx
def test_in_plane_and_lateral_modes_of_c2_come_in_repeated_pairs(coarse_model, tmp_path):
    res = run_modal_job(ModalJob(coarse_model, 240e3, 2, n_modes=4), str(tmp_path / "c2"))
    families = {(md.family, md.m) for md in res.modes}
    # thesis Table 4.2: c = 2 has a lateral [2,1] and an in-plane [2,0] mode among the first 16
    assert (FAMILY_LATERAL, 1) in families and (FAMILY_RADIAL, 0) in families
    assert all(md.multiplicity == 2 and md.c == 2 for md in res.modes)
    # ccx lists each root of a pair twice in the .dat
    freqs = read_eigenvalues(tmp_path / "c2" / "modal_c2.dat").frequency
    np.testing.assert_allclose(freqs[0::2], freqs[1::2], rtol=1e-6)
    # the shapes are clean: a mode is either symmetric or antisymmetric about the centre plane
    assert all(min(md.symmetric_fraction, 1 - md.symmetric_fraction) < 0.02 for md in res.modes)
    # the deck and logs stay in the run folder
    assert (tmp_path / "c2" / "modal_c2.inp").exists() and (tmp_path / "c2" / "ccx.log").exists()


@needs_ccx
def test_frequencies_rise_with_inflation_pressure(coarse_model, tmp_path):
    # thesis Fig 4.6: "as the inflation pressure rises, the eigenfrequency of a specific eigenmode increases",
    # faster at low pressure.  In-plane modes [1,0], [2,0], the rocking [1,1] and the lateral [2,1].
    freqs = {}
    for p in (60e3, 150e3, 240e3):
        res = modal_analysis(coarse_model, p, tmp_path / f"p{p:g}", diameters=(1, 2), n_modes=4)
        freqs[p] = {(md.c, md.m, md.family): md.frequency for md in res.modes}
    for key in ((1, 0, FAMILY_RADIAL), (2, 0, FAMILY_RADIAL), (1, 1, FAMILY_LATERAL), (2, 1, FAMILY_LATERAL)):
        f60, f150, f240 = (freqs[p][key] for p in (60e3, 150e3, 240e3))
        assert f60 < f150 < f240, key
        assert (f150 - f60) / 90e3 > (f240 - f150) / 90e3, key  # concave: faster at low pressure


def test_missing_ccx_gives_install_hint(monkeypatch, tmp_path):
    monkeypatch.setenv("TERRAMECH_CCX", str(tmp_path / "no-such-ccx"))
    with pytest.raises(CcxNotFoundError, match="apt-get install calculix-ccx"):
        run_ccx("*HEADING\n", tmp_path)


@needs_ccx
def test_failing_deck_raises_with_the_run_folder(tmp_path):
    with pytest.raises(CcxFailedError, match=str(tmp_path)):
        run_ccx("*NODE\n1, 0., 0., 0.\n*STEP\n*STATIC\n*CLOAD\n99, 1, 1.\n*END STEP\n", tmp_path, job="bad")
    assert (tmp_path / "bad.inp").exists()


@needs_ccx
def test_frequency_step_uses_the_static_tangent_with_nodal_inflation(coarse_model, tmp_path):
    # K φ = ω² M φ  ⇒  the static response to ω² M φ is φ.  Lumped vs consistent mass and NLGEOM at a 0.1 mm probe:
    # 1 % tolerance.  (With a ccx follower *DLOAD the same check gives 0.28–0.44: see terramech.fe.tyre.deck.)
    from terramech.fe.tyre.checks import frequency_tangent_check

    check = frequency_tangent_check(coarse_model, 240e3, tmp_path, mode=0, pressure_load="nodal")
    assert check.family == "lateral"
    assert check.ratio == pytest.approx(1.0, abs=0.01)


@needs_ccx
def test_carcass_turnup_stiffens_the_lateral_mode_and_not_the_torsional(coarse_model, tmp_path):
    # The turn-up's radial cords outside the carcass ply make the lower sidewall a sandwich, stiff in meridional
    # bending, which the c = 0 lateral mode (crown moving along the axle, the sidewalls bending at the bead)
    # loads; the torsional mode shears the sidewall in its own plane, where radial cords add no stiffness (only
    # their small mass).  docs/fe_tyre/RESULTS.md: 48×2 mesh, identified parameters, +4.4 % and −0.2 %.
    freqs = {}
    for name, turnup in (("none", None), ("default", TyreSection().turnup_radius)):
        model = dataclasses.replace(coarse_model, section=TyreSection(turnup_radius=turnup))
        res = modal_analysis(model, 240e3, tmp_path / name, diameters=(0,), n_modes=6)
        freqs[name] = (res.find(0, 0, FAMILY_LATERAL).frequency, res.find(0, 0, FAMILY_TORSIONAL).frequency)
    lateral_gain = freqs["default"][0] / freqs["none"][0] - 1
    torsional_gain = freqs["default"][1] / freqs["none"][1] - 1
    assert lateral_gain > 0.02
    assert abs(torsional_gain) < 0.01
