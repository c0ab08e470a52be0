"""Fits of pressure–sinkage laws (LSA thesis Eq 2.25, Bekker Eq 2.6, Reece Eq 2.14/2.15) to plate curves.

Synthetic round trips: curves from known parameters, 2 % multiplicative Gaussian noise on the pressure (a
bevameter's error is roughly proportional to the reading), fitted back.  The seeded repeats check that the
reported standard errors are honest: over 50 trials × 3 parameters the truth must lie within one standard error
in about 68 % and within two in about 95 % of the cases.  With 150 checks the binomial spread of a 68 % rate is
±3.8 % (one sigma), so the accepted windows [0.55, 0.80] and [0.88, 1.0] fail an estimate that is off by a factor
of 1.5 either way while passing an honest one.
"""

import math

import numpy as np
import pytest

from terramech.identify import PlateCurve, fit_bekker, fit_lsa, fit_reece, predict_pressure
from terramech.identify.result import coverage_rates, covariance_from_jacobian
from terramech.laws.pressure import bekker_for_soil, lsa_for_soil, reece
from terramech.soil import get_soil, list_soils

PLATES = ((0.15, 0.3048), (0.3, 0.6))  # the thesis's bevameter plate and one twice its size


def _lsa_curves(soil, z, rng=None, noise=0.02, plates=PLATES):
    out = []
    for b, ell in plates:
        p = lsa_for_soil(z, b, ell, soil)
        if rng is not None:
            p = p * (1 + noise * rng.standard_normal(z.size))
        out.append(PlateCurve(z, p, b, ell))
    return out


def _fit_lsa(soil, curves, **kw):
    return fit_lsa(curves, density=soil.density, youngs_modulus=soil.youngs_modulus,
                   poisson_ratio=soil.poisson_ratio, **kw)


# ----------------------------------------------------------------------------------------------- statistics
def test_covariance_of_a_straight_line_is_the_textbook_formula():
    # y = a + b·x: var(b) = σ²/Σ(x − x̄)², var(a) = σ²·Σx²/(m·Σ(x − x̄)²), σ² = RSS/(m − 2)
    rng = np.random.default_rng(0)
    x = np.linspace(0, 1, 12)
    r = rng.standard_normal(12)
    jac = np.column_stack([np.ones_like(x), x])
    cov, cond = covariance_from_jacobian(jac, r)
    s2 = r @ r / 10
    sxx = np.sum((x - x.mean()) ** 2)
    assert cov[1, 1] == pytest.approx(s2 / sxx, rel=1e-12)
    assert cov[0, 0] == pytest.approx(s2 * np.sum(x**2) / (12 * sxx), rel=1e-12)
    assert math.isfinite(cond)


def test_collinear_jacobian_gives_infinite_errors_for_the_collinear_parameters_only():
    x = np.linspace(0, 1, 10)
    jac = np.column_stack([x, 2 * x, np.ones_like(x)])  # columns 0 and 1 indistinguishable
    cov, cond = covariance_from_jacobian(jac, np.full(10, 0.1))
    assert np.isinf(cov[0, 0]) and np.isinf(cov[1, 1]) and np.isinf(cond)
    assert math.isfinite(cov[2, 2])


# ------------------------------------------------------------------------------------------------------ LSA
@pytest.mark.parametrize("name", [r.name for r in list_soils("invariant")])
def test_lsa_fit_recovers_noise_free_parameters_exactly(name):
    # every soil of thesis Table 6.1, no noise: the multi-start search must find the truth (the global optimum);
    # tolerance 1e-5 relative (optimiser tolerance)
    soil = get_soil(name)
    z = np.linspace(0.02, 0.7 * soil.hardpan_depth, 10)
    fit = _fit_lsa(soil, _lsa_curves(soil, z))
    assert fit["cohesion"] == pytest.approx(soil.cohesion, rel=1e-5)
    assert fit["friction_angle"] == pytest.approx(soil.friction_angle, rel=1e-5)
    assert fit["hardpan_depth"] == pytest.approx(soil.hardpan_depth, rel=1e-5)
    assert fit.residual_norm < 1e-6


def test_lsa_fit_with_youngs_modulus_recovers_e_from_the_elastic_start_of_the_curve():
    soil = get_soil("Wet Clay 1")
    z = np.concatenate([np.geomspace(1e-4, 0.02, 6), np.linspace(0.05, 0.4, 8)])
    fit = fit_lsa(_lsa_curves(soil, z), density=soil.density, youngs_modulus=2 * soil.youngs_modulus,
                  poisson_ratio=soil.poisson_ratio, fit_youngs_modulus=True)
    assert fit["youngs_modulus"] == pytest.approx(soil.youngs_modulus, rel=1e-4)
    assert fit["hardpan_depth"] == pytest.approx(soil.hardpan_depth, rel=1e-4)


@pytest.mark.parametrize("name,tol", [
    # tolerances: about 3 standard errors of this design (two plates, 10 points each to 0.7·H, 2 % noise)
    ("Sand 1", dict(cohesion=0.1e3, friction_angle=math.radians(0.3), hardpan_depth=0.1)),
    ("Wet Clay 1", dict(cohesion=2.5e3, friction_angle=math.radians(4.0), hardpan_depth=0.03)),
])
def test_lsa_fit_recovers_table_6_1_soils_from_two_plates_with_2_percent_noise(name, tol):
    soil = get_soil(name)
    z = np.linspace(0.02, 0.7 * soil.hardpan_depth, 10)
    fit = _fit_lsa(soil, _lsa_curves(soil, z, np.random.default_rng(11)))
    for key, t in tol.items():
        assert abs(fit[key] - getattr(soil, key)) < t, key
        assert abs(fit[key] - getattr(soil, key)) < 4 * fit.standard_error(key), key
    assert fit.rms_relative_error == pytest.approx(0.02, abs=0.008)  # the noise level


def test_lsa_standard_errors_cover_the_truth_at_their_nominal_rate():
    soil = get_soil("Sand 1")
    rng = np.random.default_rng(2024)
    z = np.linspace(0.02, 0.7 * soil.hardpan_depth, 8)
    fits = [_fit_lsa(soil, _lsa_curves(soil, z, rng)) for _ in range(50)]
    one, two = coverage_rates([soil.cohesion, soil.friction_angle, soil.hardpan_depth], fits)
    assert 0.55 <= one <= 0.80
    assert 0.88 <= two <= 1.0


def test_lsa_hardpan_depth_is_unidentifiable_from_shallow_tests_on_a_deep_layer():
    # Sand 1 has H = 1.4 m; plates sunk 5 cm barely feel the hardpan (D1, D2 within 1 % of 1)
    soil = get_soil("Sand 1")
    z = np.linspace(0.005, 0.05, 10)
    fit = _fit_lsa(soil, _lsa_curves(soil, z, np.random.default_rng(5)))
    assert "hardpan_depth" in fit.unidentifiable
    assert not fit.identifiable
    assert any("hardpan_depth" in m for m in fit.messages)


def test_lsa_refuses_circular_plates():
    c = PlateCurve([0.01, 0.02, 0.03, 0.04], [1e4, 2e4, 3e4, 4e4], 0.2, 0.2, shape="circle")
    with pytest.raises(ValueError, match="rectangular"):
        fit_lsa([c], density=1500, youngs_modulus=1e7)


# --------------------------------------------------------------------------------------------------- Bekker
BEKKER_WIDTHS = (0.1, 0.2, 0.3)


def _bekker_curves(soil, z, rng=None, widths=BEKKER_WIDTHS):
    out = []
    for b in widths:
        p = bekker_for_soil(z, b, soil)
        if rng is not None:
            p = p * (1 + 0.02 * rng.standard_normal(z.size))
        out.append(PlateCurve(z, p, b, 2 * b))
    return out


def test_bekker_fit_recovers_wong_table_values_from_three_widths():
    soil = get_soil("Clayey soil 38% (Thailand)")
    z = np.linspace(0.005, 0.1, 10)
    exact = fit_bekker(_bekker_curves(soil, z))
    assert exact["n"] == pytest.approx(soil.n, rel=1e-6)
    assert exact["kc"] == pytest.approx(soil.kc, rel=1e-5)
    assert exact["kphi"] == pytest.approx(soil.kphi, rel=1e-6)
    noisy = fit_bekker(_bekker_curves(soil, z, np.random.default_rng(3)))
    # tolerances ~3 standard errors of this design: n ±0.03, kc ±40 %, kphi ±10 %
    assert noisy["n"] == pytest.approx(soil.n, abs=0.03)
    assert noisy["kc"] == pytest.approx(soil.kc, rel=0.4)
    assert noisy["kphi"] == pytest.approx(soil.kphi, rel=0.1)
    assert noisy.identifiable


def test_bekker_standard_errors_cover_the_truth_at_their_nominal_rate():
    soil = get_soil("Clayey soil 38% (Thailand)")
    rng = np.random.default_rng(7)
    z = np.linspace(0.005, 0.1, 8)
    fits = [fit_bekker(_bekker_curves(soil, z, rng)) for _ in range(50)]
    one, two = coverage_rates([soil.n, soil.kc, soil.kphi], fits)
    assert 0.55 <= one <= 0.80
    assert 0.88 <= two <= 1.0


def test_bekker_with_one_plate_width_flags_kc_and_kphi_but_fits_their_sum():
    soil = get_soil("Clayey soil 38% (Thailand)")
    z = np.linspace(0.005, 0.1, 12)
    fit = fit_bekker(_bekker_curves(soil, z, np.random.default_rng(1), widths=(0.2,)))
    assert set(fit.unidentifiable) == {"kc", "kphi"}
    assert math.isinf(fit.standard_error("kc")) and math.isinf(fit.standard_error("kphi"))
    assert any("two plate widths" in m for m in fit.messages)
    # what a single width does determine: n and kc/b + kphi
    assert fit["n"] == pytest.approx(soil.n, abs=0.05)
    assert fit["kc"] / 0.2 + fit["kphi"] == pytest.approx(soil.kc / 0.2 + soil.kphi, rel=0.1)


def test_predicted_pressure_of_a_bekker_fit_follows_the_fitted_law():
    soil = get_soil("Dry sand (LLL)")
    fit = fit_bekker(_bekker_curves(soil, np.linspace(0.01, 0.1, 6)))
    z = np.array([0.02, 0.05])
    np.testing.assert_allclose(predict_pressure(fit, z, 0.25, 0.5), bekker_for_soil(z, 0.25, soil), rtol=1e-5)


# ---------------------------------------------------------------------------------------------------- Reece
def test_reece_standard_errors_cover_the_truth_at_their_nominal_rate():
    c, rho, truth = 5e3, 1600.0, (0.7, 40.0, 300.0)
    z = np.linspace(0.005, 0.1, 8)
    rng = np.random.default_rng(17)
    clean = [(b, reece(z, b, *truth, c, rho * 9.81)) for b in BEKKER_WIDTHS]
    fits = [fit_reece([PlateCurve(z, p * (1 + 0.02 * rng.standard_normal(z.size)), b, 2 * b) for b, p in clean],
                      cohesion=c, density=rho) for _ in range(50)]
    one, two = coverage_rates(truth, fits)
    assert 0.55 <= one <= 0.80
    assert 0.88 <= two <= 1.0


def test_reece_fit_round_trip_and_zero_cohesion_makes_kc_prime_unidentifiable():
    c, rho, n, kc1, kphi1 = 5e3, 1600.0, 0.7, 40.0, 300.0
    z = np.linspace(0.005, 0.1, 10)
    rng = np.random.default_rng(4)

    def curves(coh):
        return [PlateCurve(z, reece(z, b, n, kc1, kphi1, coh, rho * 9.81) * (1 + 0.02 * rng.standard_normal(10)),
                           b, 2 * b) for b in BEKKER_WIDTHS]

    fit = fit_reece(curves(c), cohesion=c, density=rho)
    assert fit["n"] == pytest.approx(n, abs=0.03)
    assert fit["kc_prime"] == pytest.approx(kc1, rel=0.3)
    assert fit["kphi_prime"] == pytest.approx(kphi1, rel=0.1)
    assert fit.identifiable
    dry = fit_reece(curves(0.0), cohesion=0.0, density=rho)
    assert "kc_prime" in dry.unidentifiable and "kphi_prime" not in dry.unidentifiable
