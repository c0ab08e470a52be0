"""Fits of shear stress – displacement laws (Janosi–Hanamoto thesis Eq 2.18, Wong Eq 2.20, Wong–Oida Eq 2.21).

Curves at several normal pressures from known parameters with 2 % multiplicative noise on the stress, fitted
back; the seeded repeat checks the standard-error coverage with the windows explained in
``test_identify_pressure.py``.
"""

import math

import numpy as np
import pytest

from terramech.identify import ShearCurve, fit_shear, predict_shear
from terramech.identify.result import coverage_rates
from terramech.laws import shear as shear_laws

C, PHI, K = 5e3, math.radians(30.0), 0.02
PRESSURES = (20e3, 50e3, 100e3)
J = np.linspace(0.002, 0.15, 10)


def _curves(law, rng=None, pressures=PRESSURES, j=J):
    out = []
    for p in pressures:
        tau = law(j, p)
        if rng is not None:
            tau = tau * (1 + 0.02 * rng.standard_normal(j.size))
        out.append(ShearCurve(j, tau, p))
    return out


def _jh(j, p):
    return shear_laws.janosi_hanamoto(j, p, C, PHI, K)


def test_janosi_hanamoto_fit_recovers_k_c_phi():
    exact = fit_shear(_curves(_jh))
    assert exact["shear_modulus"] == pytest.approx(K, rel=1e-6)
    assert exact["cohesion"] == pytest.approx(C, rel=1e-5)
    assert exact["friction_angle"] == pytest.approx(PHI, rel=1e-6)
    noisy = fit_shear(_curves(_jh, np.random.default_rng(8)))
    # about 3 standard errors of this design: K ±6 %, c ±1.5 kPa, φ ±1.5°
    assert noisy["shear_modulus"] == pytest.approx(K, rel=0.06)
    assert noisy["cohesion"] == pytest.approx(C, abs=1.5e3)
    assert noisy["friction_angle"] == pytest.approx(PHI, abs=math.radians(1.5))
    assert noisy.identifiable


def test_janosi_hanamoto_standard_errors_cover_the_truth_at_their_nominal_rate():
    rng = np.random.default_rng(99)
    fits = [fit_shear(_curves(_jh, rng)) for _ in range(50)]
    one, two = coverage_rates([K, C, PHI], fits)
    assert 0.55 <= one <= 0.80
    assert 0.88 <= two <= 1.0


def test_one_normal_pressure_cannot_separate_cohesion_from_friction():
    fit = fit_shear(_curves(_jh, np.random.default_rng(2), pressures=(50e3,)))
    assert {"cohesion", "friction_angle"} <= set(fit.unidentifiable)
    assert "shear_modulus" not in fit.unidentifiable
    assert fit["shear_modulus"] == pytest.approx(K, rel=0.1)
    # the shear strength at the tested pressure is still right
    strength = fit["cohesion"] + 50e3 * math.tan(fit["friction_angle"])
    assert strength == pytest.approx(C + 50e3 * math.tan(PHI), rel=0.03)


def test_known_cohesion_and_friction_leave_only_k_to_fit():
    fit = fit_shear(_curves(_jh, np.random.default_rng(4), pressures=(50e3,)), cohesion=C, friction_angle=PHI)
    assert fit.names == ("shear_modulus",)
    assert fit["shear_modulus"] == pytest.approx(K, rel=0.05)
    assert fit.fixed == {"cohesion": C, "friction_angle": PHI}
    np.testing.assert_allclose(predict_shear(fit, J, 50e3), shear_laws.janosi_hanamoto(J, 50e3, C, PHI,
                                                                                        fit["shear_modulus"]))


def test_unknown_shear_model_is_refused():
    with pytest.raises(ValueError, match="janosi_hanamoto"):
        fit_shear(_curves(_jh), model="bekker")


needs_wong = pytest.mark.skipif(not hasattr(shear_laws, "wong_hump") or not hasattr(shear_laws, "wong_oida"),
                                reason="terramech.laws.shear has no Wong laws yet")


@needs_wong
def test_wong_hump_fit_recovers_kw_c_phi():
    kw = 0.01

    def law(j, p):
        return shear_laws.wong_hump(j, p, C, PHI, kw)

    fit = fit_shear(_curves(law, np.random.default_rng(6)), model="wong_hump")
    assert fit["kw"] == pytest.approx(kw, rel=0.05)
    assert fit["cohesion"] == pytest.approx(C, abs=1.5e3)
    assert fit["friction_angle"] == pytest.approx(PHI, abs=math.radians(1.5))


@needs_wong
def test_wong_oida_fit_recovers_kw_kr():
    kw, kr = 0.01, 0.6
    j = np.linspace(0.002, 0.1, 12)

    def law(jj, p):
        return shear_laws.wong_oida(jj, p, C, PHI, kw, kr)

    fit = fit_shear(_curves(law, np.random.default_rng(12), j=j), model="wong_oida")
    assert fit["kw"] == pytest.approx(kw, rel=0.1)
    assert fit["kr"] == pytest.approx(kr, rel=0.05)
    assert fit.identifiable


@needs_wong
@pytest.mark.parametrize("model,own", [("wong_hump", (0.01,)), ("wong_oida", (0.01, 0.6))])
def test_wong_standard_errors_cover_the_truth_at_their_nominal_rate(model, own):
    law = getattr(shear_laws, model)
    rng = np.random.default_rng(5)
    j = np.linspace(0.002, 0.1, 10)
    fits = [fit_shear(_curves(lambda jj, p: law(jj, p, C, PHI, *own), rng, j=j), model=model) for _ in range(50)]
    one, two = coverage_rates([*own, C, PHI], fits)
    assert 0.55 <= one <= 0.80
    assert 0.88 <= two <= 1.0
