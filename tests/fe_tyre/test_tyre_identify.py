"""The SLSQP identification wrapper (thesis §4.4) on a stand-in for the FE modal analysis (no ccx needed)."""

import csv

import numpy as np
import pytest

from terramech.fe.tyre import identify as ident
from terramech.fe.tyre.ccx import CcxFailedError
from terramech.fe.tyre.modal import Mode, ModalResult
from terramech.fe.tyre.model import TyreModel

TRUE_C10, TRUE_BELT = 1.3e6, 3.0e-7


def _fake_modal(model, pressure, run_dir, diameters, n_modes, workers):
    """Table 4.2's modes with frequencies f = f_target·(C10/C10*)^0.3·(A_belt/A*)^0.05 (a smooth stand-in)."""
    t = ident.table_4_2()
    mat = model.materials
    scale = (mat.c10 / TRUE_C10) ** 0.3 * (mat.belt_area / TRUE_BELT) ** 0.05
    modes = {(int(c), int(m), f): Mode(ft * scale, int(c), int(m), f, 1 if c == 0 else 2, 0.0, 0.0)
             for c, m, f, ft in zip(t.c, t.m, t.family, t.frequency)}
    return ModalResult(pressure=pressure, modes=tuple(sorted(modes.values(), key=lambda md: md.frequency)),
                       diameters=())


def test_identification_recovers_the_stand_in_optimum_and_logs_every_evaluation(monkeypatch, tmp_path):
    monkeypatch.setattr(ident, "modal_analysis", _fake_modal)
    res = ident.identify(TyreModel(), tmp_path, max_evaluations=40)
    # the stand-in's objective, |scale − 1|·‖f_target‖, is zero on the curve C10^0.3·A^0.05 = const; its kink
    # there stops SLSQP at about 2 % of the start (measured 0.61 of 29.0 Hz): 5 % tolerance
    assert res.best.objective < 0.05 * res.initial.objective
    assert len(res.history) <= 40
    with open(tmp_path / "evaluations.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == len(res.history)
    assert float(rows[0]["objective_Hz"]) == pytest.approx(res.initial.objective, rel=1e-3)


def test_a_failed_ccx_run_is_logged_and_does_not_stop_the_identification(monkeypatch, tmp_path):
    calls = []

    def flaky(model, *args, **kwargs):
        calls.append(model.materials.c10)
        if len(calls) > 1 and model.materials.c10 != calls[0]:  # every C10 but the start diverges
            raise CcxFailedError("ccx failed (exit code 201): increment size smaller than minimum")
        return _fake_modal(model, *args, **kwargs)

    monkeypatch.setattr(ident, "modal_analysis", flaky)
    res = ident.identify(TyreModel(), tmp_path, max_evaluations=12)
    failed = [e for e in res.history if e.failed]
    assert failed and all(np.isnan(e.frequencies).all() for e in failed)
    assert all(e.objective == pytest.approx(ident.FAILED_OBJECTIVE_FACTOR * res.initial.objective) for e in failed)
    assert not res.best.failed and res.best.objective <= res.initial.objective
