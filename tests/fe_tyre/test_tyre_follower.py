"""The inflation pressure as a follower load in ccx's frequency step (terramech.fe.tyre.deck docstring)."""

import pytest

from terramech.fe.tyre.checks import frequency_tangent_check, pressurised_ring_check, ring_closed_form

from .conftest import needs_ccx


def test_ring_closed_form_gives_the_hydrostatic_buckling_pressure():
    # q = −EI(n²−1)/R³ is the buckling load of a ring under hydrostatic pressure (Timoshenko & Gere §7.5)
    ei, r = 2.0, 0.3
    assert ring_closed_form(2, r, ei, 1.0, -3 * ei / r ** 3) == pytest.approx(0.0, abs=1e-9)
    assert ring_closed_form(3, r, ei, 1.0, -3 * ei / r ** 3) > 0


@needs_ccx
@pytest.mark.parametrize("waves", [2, 3])
def test_pressurised_ring_matches_thin_ring_theory_with_the_follower_load(tmp_path, waves):
    # pressure term = bending term at n = 2, so a missing or doubled load stiffness shifts the frequency by
    # about 7 % (measured: +6.6 % with ccx's own treatment, −6.6 % without load stiffness).  Tolerance 1 %:
    # thin-ring theory at h/R = 0.02 and the C3D8I discretisation (0.05 % at zero pressure).
    res = pressurised_ring_check(tmp_path, waves=waves)
    assert res.closed_form > 1.1 * res.closed_form_unpressurised  # the pressure matters
    assert res.computed == pytest.approx(res.closed_form, rel=0.01)


@needs_ccx
@pytest.mark.parametrize("mode, family", [(0, "lateral"), (1, "torsional")])
def test_frequency_step_uses_the_static_tangent_with_follower_inflation(coarse_model, tmp_path, mode, family):
    # K φ = ω² M φ  ⇒  the static response to ω² M φ is φ under ccx's follower static step (exact follower
    # load).  Measured 0.996 (lateral) and 0.993 (torsional); without the halved perturbation load 0.28 / 0.44.
    # 1.5 % tolerance: lumped vs consistent mass and ccx's Newton tolerance in the probe step.
    check = frequency_tangent_check(coarse_model, 240e3, tmp_path, mode=mode, pressure_load="follower")
    assert check.family == family
    assert check.ratio == pytest.approx(1.0, abs=0.015)
