"""Constitutive point checks of the Drucker-Prager / Mohr-Coulomb return mappings (design note, soil case 1).

Tolerances: failure stresses within 1 % (the brief), reached after enough strain that the asymptotic approach
(Drucker-Prager in plane strain approaches its limit only asymptotically) is well inside that; tangents against
central finite differences to 1e-6 relative (the differences themselves are good to ~1e-9).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from terramech.fe.soil import plasticity as P
from terramech.fe.soil import points as Pt

E, NU = 20e6, 0.3
K = E / (3 * (1 - 2 * NU))
G = E / (2 * (1 + NU))
PHI = math.radians(30.0)
C = 10e3
P0 = 50e3


def _plane_strain_dp(phi: float, c: float) -> tuple[float, float]:
    """Plane-strain associated Drucker-Prager match (tan β, d) of Mohr-Coulomb (c, φ), for test inputs only."""
    t = math.tan(phi)
    den = math.sqrt(9 + 12 * t * t)
    return 3 * math.sqrt(3) * t / den, 3 * math.sqrt(3) * c / den


def _axial_path(law: Pt.PointLaw, axial_increment: float, steps: int, lateral_free: int = 2):
    """Axial strain on z; lateral x (and y if ``lateral_free == 2``) stress-controlled at -p0."""
    inc = np.zeros((steps, 3))
    inc[:, 2] = axial_increment
    controlled = [False, lateral_free == 1, True]
    return Pt.drive(law, [-P0, -P0, -P0], controlled, inc)


MC = Pt.PointLaw("mohr-coulomb", K, G, math.sin(PHI), C, math.sin(PHI) / 2)
TB_TC = 6 * math.sin(PHI) / (3 - math.sin(PHI))  # outer-cone (triaxial compression) DP match
D_TC = 6 * C * math.cos(PHI) / (3 - math.sin(PHI))
DP = Pt.PointLaw("drucker-prager", K, G, TB_TC, D_TC, 0.3)


@pytest.mark.parametrize("law", [MC, DP], ids=["mc", "dp"])
def test_triaxial_compression_reaches_analytic_failure_stress(law):
    hist = _axial_path(law, -2e-4, 40)
    if law.law == "mohr-coulomb":
        expected = Pt.mc_triaxial_compression_axial(P0, C, PHI)
    else:
        expected = Pt.dp_triaxial_axial(P0, TB_TC, D_TC, compression=True)
        # the outer cone of Drucker-Prager touches Mohr-Coulomb in triaxial compression
        assert expected == pytest.approx(Pt.mc_triaxial_compression_axial(P0, C, PHI), rel=1e-12)
    assert hist.stress[-1, 2] == pytest.approx(expected, rel=0.01)
    assert hist.stress[-1, 2] == pytest.approx(hist.stress[-5, 2], rel=1e-9)  # a plateau: perfect plasticity


@pytest.mark.parametrize("law", [MC, DP], ids=["mc", "dp"])
def test_triaxial_extension_reaches_analytic_failure_stress(law):
    hist = _axial_path(law, +1e-4, 40)
    if law.law == "mohr-coulomb":
        expected = Pt.mc_triaxial_extension_axial(P0, C, PHI)
    else:
        expected = Pt.dp_triaxial_axial(P0, TB_TC, D_TC, compression=False)
    assert hist.stress[-1, 2] == pytest.approx(expected, rel=0.01)


@pytest.mark.parametrize("psi_deg", [30.0, 0.0])
def test_plane_strain_mohr_coulomb_reaches_analytic_failure_stress(psi_deg):
    law = Pt.PointLaw("mohr-coulomb", K, G, math.sin(PHI), C, math.sin(math.radians(psi_deg)))
    hist = _axial_path(law, -2e-4, 40, lateral_free=1)
    assert hist.stress[-1, 2] == pytest.approx(Pt.mc_triaxial_compression_axial(P0, C, PHI), rel=0.01)
    # design note: associated φ = 30°, c = 10 kPa, p0 = 50 kPa → σ1 = 184.6 kPa
    assert -hist.stress[-1, 2] == pytest.approx(184.6e3, rel=1e-3)


@pytest.mark.parametrize("psi_assoc, expected_kpa", [(True, 184.6), (False, 174.5)])
def test_plane_strain_drucker_prager_reaches_analytic_failure_stress(psi_assoc, expected_kpa):
    tb, d = _plane_strain_dp(PHI, C)
    law = Pt.PointLaw("drucker-prager", K, G, tb, d, tb if psi_assoc else 0.0)
    hist = _axial_path(law, -1e-3, 60, lateral_free=1)
    expected = Pt.dp_plane_strain_axial(P0, tb, d, law.c)
    assert hist.stress[-1, 2] == pytest.approx(expected, rel=0.01)
    # the design note's feasibility numbers (associated = Mohr-Coulomb, ψ = 0 lower)
    assert -expected / 1e3 == pytest.approx(expected_kpa, abs=0.1)


def _plastic_increment(law: Pt.PointLaw, hist: Pt.PointHistory) -> np.ndarray:
    """Plastic principal strain increment of the last step: total minus elastic."""
    de = hist.strain[-1] - hist.strain[-2]
    ds = hist.stress[-1] - hist.stress[-2]
    lam = law.bulk_modulus - 2 * law.shear_modulus / 3
    dmat = lam * np.ones((3, 3)) + 2 * law.shear_modulus * np.eye(3)
    return de - np.linalg.solve(dmat, ds)


@pytest.mark.parametrize("psi_deg", [0.0, 10.0, 30.0])
def test_mohr_coulomb_plastic_dilatancy_follows_psi(psi_deg):
    """On a Mohr-Coulomb plane Δε_v^p / (Δε_1^p - Δε_3^p) = sin ψ (tension positive: dilation > 0)."""
    law = Pt.PointLaw("mohr-coulomb", K, G, math.sin(PHI), C, math.sin(math.radians(psi_deg)))
    hist = _axial_path(law, -2e-4, 40, lateral_free=1)
    assert hist.region[-1] == P.REGION_SMOOTH
    dep = _plastic_increment(law, hist)
    ratio = dep.sum() / (dep.max() - dep.min())
    assert ratio == pytest.approx(math.sin(math.radians(psi_deg)), abs=1e-6)


@pytest.mark.parametrize("tan_psi", [0.0, 0.2, TB_TC])
def test_drucker_prager_plastic_dilatancy_follows_psi(tan_psi):
    """On the cone Δε_v^p / Δε̄^p = tan ψ with Δε̄ = sqrt(2/3 Δe:Δe) (flow potential q + tanψ·p)."""
    law = Pt.PointLaw("drucker-prager", K, G, TB_TC, D_TC, tan_psi)
    hist = _axial_path(law, -2e-4, 40)
    dep = _plastic_increment(law, hist)
    dev = dep - dep.mean()
    assert dep.sum() / math.sqrt(2 / 3 * (dev @ dev)) == pytest.approx(tan_psi, abs=1e-6)


def _convergence_order(res):
    r = [x for x in res if x > 1e-9 * P0]  # below that the residual is round-off
    return math.log(r[-1] / r[-2]) / math.log(r[-2] / r[-3])


@pytest.mark.parametrize("law", [
    Pt.PointLaw("drucker-prager", K, G, *_plane_strain_dp(PHI, C), _plane_strain_dp(PHI, C)[0]),
    Pt.PointLaw("drucker-prager", K, G, _plane_strain_dp(PHI, C)[0], _plane_strain_dp(PHI, C)[1], 0.0),
], ids=["associated", "psi0"])
def test_newton_with_consistent_tangent_converges_quadratically(law):
    hist = _axial_path(law, -2e-4, 30, lateral_free=1)
    long_runs = [r for r in hist.residuals if len([x for x in r if x > 1e-9 * P0]) >= 4]
    assert long_runs, "no step took enough iterations to measure the convergence order"
    for res in long_runs:
        assert _convergence_order(res) > 1.8


def _trial_states():
    rng = np.random.default_rng(3)
    rot = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    cases = {
        "smooth": np.diag([-40e3, -90e3, -200e3]),
        "edge_compression": np.diag([-50e3, -52e3, -250e3]),
        "edge_extension": np.diag([30e3, -140e3, -142e3]),
        "elastic": np.diag([-50e3, -55e3, -60e3]),
    }
    return {k: rot @ v @ rot.T for k, v in cases.items()}


def _fd_tangent(fn, trial, args, h=1e-7):
    cel = P.elastic_tangent(K, G)
    out = np.zeros((3, 3, 3, 3))
    for m in range(3):
        for n in range(3):
            de = np.zeros((3, 3))
            de[m, n] += h / 2
            de[n, m] += h / 2
            dsig = np.einsum("ijkl,kl->ij", cel, de)
            out[:, :, m, n] = (fn(trial + dsig, K, G, *args)[0] - fn(trial - dsig, K, G, *args)[0]) / (2 * h)
    return out


@pytest.mark.parametrize("state", list(_trial_states()))
@pytest.mark.parametrize("law", ["mc", "dp"])
def test_consistent_tangent_matches_finite_differences(law, state):
    trial = _trial_states()[state]
    if law == "mc":
        fn, fnt, args = P.mc_return, P.mc_return_tangent, (math.sin(PHI), C, 0.1)
    else:
        fn, fnt, args = P.dp_return, P.dp_return_tangent, (TB_TC, D_TC, 0.2)
    stress, dgamma, region, tangent = fnt(trial, K, G, *args)
    if law == "mc":
        expected_region = {"smooth": P.REGION_SMOOTH, "edge_compression": P.REGION_EDGE_COMPRESSION,
                           "edge_extension": P.REGION_EDGE_EXTENSION, "elastic": P.REGION_ELASTIC}[state]
        assert region == expected_region
    sym = 0.5 * (tangent + tangent.transpose(0, 1, 3, 2))
    fd = _fd_tangent(fn, trial, args)
    assert np.abs(sym - fd).max() <= 1e-6 * np.abs(fd).max()


@pytest.mark.parametrize("law", ["mc", "dp"])
def test_return_beyond_apex_lands_on_apex(law):
    trial = np.diag([200e3, 190e3, 180e3])  # far in tension
    if law == "mc":
        stress, dgamma, region, tangent = P.mc_return_tangent(trial, K, G, math.sin(PHI), C, 0.0)
        apex = C / math.tan(PHI)
    else:
        stress, dgamma, region, tangent = P.dp_return_tangent(trial, K, G, TB_TC, D_TC, 0.0)
        apex = D_TC / TB_TC
    assert region == P.REGION_APEX
    np.testing.assert_allclose(stress, apex * np.eye(3), rtol=1e-12)
    assert dgamma > 0 and not tangent.any()


def test_returned_stress_is_on_the_yield_surface():
    for trial in _trial_states().values():
        s_mc, g_mc = P.mc_return(trial, K, G, math.sin(PHI), C, 0.0)
        s_dp, g_dp = P.dp_return(trial, K, G, TB_TC, D_TC, 0.0)
        for f, g in ((P.mc_yield(s_mc, math.sin(PHI), C), g_mc), (P.dp_yield(s_dp, TB_TC, D_TC), g_dp)):
            assert f <= 1e-6 * C
            if g > 0:
                assert f == pytest.approx(0.0, abs=1e-6 * C)


def test_vectorised_wrappers_equal_per_point_functions():
    states = np.array(list(_trial_states().values()))
    s, g, r, t = P.mc_return_many(states, K, G, math.sin(PHI), C, 0.1, tangent=True)
    for k, trial in enumerate(states):
        s1, g1, r1, t1 = P.mc_return_tangent(trial, K, G, math.sin(PHI), C, 0.1)
        np.testing.assert_allclose(s[k], s1, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(t[k], t1, rtol=1e-10, atol=1e-3)
    s, g, r = P.dp_return_many(states.reshape(2, 2, 3, 3), K, G, TB_TC, D_TC, 0.2)
    assert s.shape == (2, 2, 3, 3) and g.shape == (2, 2)
    np.testing.assert_allclose(s[1, 0], P.dp_return(states[2], K, G, TB_TC, D_TC, 0.2)[0], rtol=1e-12)


def test_per_point_functions_compile_with_numba():
    numba = pytest.importorskip("numba")
    trial = _trial_states()["edge_compression"]
    for fn, args in ((P.dp_return, (TB_TC, D_TC, 0.2)), (P.mc_return, (math.sin(PHI), C, 0.1))):
        compiled = numba.njit(cache=True)(fn)  # cached: the Mohr-Coulomb compile takes ~10 s
        np.testing.assert_allclose(compiled(trial, K, G, *args)[0], fn(trial, K, G, *args)[0], rtol=1e-12)


def _viscous_point(de, ratio):
    """One Mohr-Coulomb point through the felupe material function (``material._soil_function``)."""
    from terramech.fe.soil import material

    bulk, shear = P.bulk_modulus(10e6, 0.3), P.shear_modulus(10e6, 0.3)
    sn = np.diag([-20e3, -20e3, -20e3]).reshape(3, 3, 1, 1)
    dsde, stress, _ = material._soil_function(de.reshape(3, 3, 1, 1), None, sn, [np.zeros((1, 1, 1))] * 2, bulk,
                                              shear, 1, math.sin(math.radians(30)), 5e3, 0.0, viscous_ratio=ratio)
    return dsde[..., 0, 0], stress[..., 0, 0]


@pytest.mark.parametrize("ratio", [0.5, 10.0])
def test_duvaut_lions_tangent_is_the_derivative_of_its_stress(ratio):
    """The viscoplastic (Duvaut-Lions) stress map's tangent against central differences (1e-4 relative: the
    differences' truncation error on a smooth plane of the return)."""
    de = np.array([[-2e-2, 0, 0], [0, 8e-3, 0], [0, 0, 3e-3]])
    tan, _ = _viscous_point(de, ratio)
    assert _viscous_point(de, 0.0)[1][0, 0] > _viscous_point(de, 1e-12)[1][0, 0]  # a plastic step
    h = 1e-8
    for i, j in ((0, 0), (1, 1), (0, 1)):
        e = np.zeros((3, 3))
        e[i, j] = e[j, i] = h / (2.0 if i != j else 1.0)
        fd = (_viscous_point(de + e, ratio)[1] - _viscous_point(de - e, ratio)[1]) / (2 * h)
        an = np.einsum("ijkl,kl->ij", tan, e / h)
        np.testing.assert_allclose(an, fd, rtol=1e-4, atol=1e-4 * np.abs(tan).max())


def test_duvaut_lions_overstress_falls_as_one_over_one_plus_ratio():
    """Plastic step: σ − σ_inviscid = (σ_trial − σ_inviscid)/(1 + r), so r → ∞ recovers the inviscid return and
    the overstress is outside the yield surface (F > 0); an elastic step is unchanged."""
    de = np.array([[-2e-2, 0, 0], [0, 8e-3, 0], [0, 0, 3e-3]])
    _, inviscid = _viscous_point(de, 0.0)
    _, trial = _viscous_point(de, 1e-12)  # r -> 0: the trial stress
    for ratio in (1.0, 9.0, 99.0):
        _, s = _viscous_point(de, ratio)
        np.testing.assert_allclose(s - inviscid, (trial - inviscid) / (1 + ratio), rtol=1e-6,
                                   atol=1e-9 * np.abs(trial).max())
        assert P.mc_yield(s, math.sin(math.radians(30)), 5e3) > 0
    small = 1e-3 * de
    np.testing.assert_allclose(_viscous_point(small, 5.0)[1], _viscous_point(small, 0.0)[1], rtol=1e-12)
