"""Geometry, materials and mass of the FE tyre (no ccx needed)."""

import numpy as np
import pytest

from terramech.errors import ParameterError
from terramech.fe.tyre.geometry import (MeshSpec, TyreSection, element_areas_rz, element_centroids_rz, section_mesh,
                                        sector_mesh)
from terramech.fe.tyre.materials import (TyreMaterials, aniso_constants, belt_layer, carcass_layer,
                                         isotropic_tensor)
from terramech.fe.tyre.model import TyreModel, element_materials, mass_properties


def test_rotary_inertia_matches_thesis_1_94_kgm2():
    # thesis §5.1: the whole tyre's rotary inertia about the axle is 1.94 kg m² (from the component densities).
    # The section thicknesses are not given in the text (Fig 4.2 missing): 5 % tolerance for that uncertainty.
    props = mass_properties(TyreModel())
    assert props.rotary_inertia == pytest.approx(1.94, rel=0.05)
    # the mass of a P235/75R17 light-truck tyre is 14–20 kg
    assert 14.0 < props.mass < 20.0


def test_rotary_inertia_converges_with_mesh():
    coarse = mass_properties(TyreModel().with_mesh(n_meridional=48, n_tread=2)).rotary_inertia
    fine = mass_properties(TyreModel().with_mesh(n_meridional=96, n_tread=4)).rotary_inertia
    assert coarse == pytest.approx(fine, rel=0.01)


def test_section_has_the_standard_dimensions():
    sm = section_mesh(TyreSection(), MeshSpec())
    r, z = sm.nodes_rz[..., 0], sm.nodes_rz[..., 1]
    assert r.max() == pytest.approx(0.381, abs=1e-4)  # outer radius (thesis §5.2)
    assert 2 * np.abs(z).max() == pytest.approx(0.235, rel=0.03)  # section width 235 mm
    # the carcass line passes through appendix B1's points: centre (0.3635, 0) and (0.2625, ±0.1024)
    line = sm.line
    assert line.r[len(line.r) // 2] == pytest.approx(0.3635, abs=1e-6)
    half = line.z > 0.09
    assert np.interp(0.2625, line.r[half][::-1], line.z[half][::-1]) == pytest.approx(0.1024, abs=5e-4)


def test_section_is_symmetric_about_centre_plane():
    sm = section_mesh(TyreSection(), MeshSpec())
    mirrored = sm.nodes_rz[::-1] * np.array([1.0, -1.0])
    np.testing.assert_allclose(mirrored, sm.nodes_rz, atol=1e-12)


def test_sector_elements_have_positive_volume():
    sm = section_mesh(TyreSection(), MeshSpec())
    mesh = sector_mesh(sm, np.radians(2.0))
    x = mesh.coords[mesh.elements - 1]  # (n_el, 8, 3)
    # hexahedron volume sign from the corner triple product at node 1 (edges 1-2, 1-4, 1-5)
    e1, e2, e3 = x[:, 1] - x[:, 0], x[:, 3] - x[:, 0], x[:, 4] - x[:, 0]
    assert np.all(np.einsum("ij,ij->i", np.cross(e1, e2), e3) > 0)
    # swept volume = 2D area × r × angle (Pappus), to element-size accuracy
    vol = np.sum(element_areas_rz(sm) * 0.25 * (sm.nodes_rz[:-1, :-1, 0] + sm.nodes_rz[1:, 1:, 0]
                                               + sm.nodes_rz[1:, :-1, 0] + sm.nodes_rz[:-1, 1:, 0])) * np.radians(2)
    assert vol > 0


def test_bad_dimensions_are_refused():
    with pytest.raises(ParameterError, match="bead < max width"):
        TyreSection(max_width_radius=0.37)
    with pytest.raises(ParameterError, match="n_meridional"):
        MeshSpec(n_meridional=15)


def test_cord_layer_adds_rebar_stiffness_along_the_cord():
    # design note: cord-direction stiffness = E_cord (A/spacing)/t on top of the rubber
    mat = TyreMaterials()
    t = 1.5e-3
    meridian = np.array([0.0, 1.0])  # crown: the meridian is axial
    layer = carcass_layer(mat, meridian, t)
    rubber = isotropic_tensor(mat.shear_modulus, mat.bulk_modulus)
    extra = layer.tensor - rubber
    assert extra[2, 2, 2, 2] == pytest.approx(mat.carcass_modulus * mat.carcass_thickness / t, rel=1e-12)
    assert abs(extra[0, 0, 0, 0]) < 1e-6 and abs(extra[1, 1, 1, 1]) < 1e-6
    assert layer.density == pytest.approx(mat.rubber_density + mat.carcass_density * mat.carcass_thickness / t)


def test_crossed_belts_are_orthotropic_and_stiffest_circumferentially():
    mat = TyreMaterials()
    layer = belt_layer(mat, np.array([0.0, 1.0]), 5e-3)
    c = layer.tensor
    # ±20° cords: the shear couplings cancel, circumferential (2) stiffer than meridional (3)
    assert abs(c[1, 1, 1, 2]) < 1e-9 * c[1, 1, 1, 1]
    assert c[1, 1, 1, 1] > 5 * c[2, 2, 2, 2]
    f = mat.belt_thickness / 5e-3
    rubber = isotropic_tensor(mat.shear_modulus, mat.bulk_modulus)
    expected = 2 * f * mat.belt_modulus * np.cos(mat.belt_angle) ** 4
    assert c[1, 1, 1, 1] - rubber[1, 1, 1, 1] == pytest.approx(expected, rel=1e-12)


def test_aniso_constants_of_isotropic_tensor():
    mu, k = 2e6, 3.9e7
    d = aniso_constants(isotropic_tensor(mu, k))
    lam = k - 2 * mu / 3
    assert d[0] == pytest.approx(lam + 2 * mu) and d[1] == pytest.approx(lam) and d[9] == pytest.approx(mu)
    assert d[6] == 0.0 and d[20] == pytest.approx(mu)


def test_nodal_pressure_forces_equal_pressure_times_projected_area():
    # F along the sector bisector = 2 sin(Δθ/2) p ∫ r dz over the inner surface (surface of revolution), exact for
    # the faceted surface up to the element-size error; no net axial force (symmetric section).
    from terramech.fe.tyre.deck import inner_pressure_forces

    angle = np.radians(2.0)
    sm = section_mesh(TyreSection(), MeshSpec())
    mesh = sector_mesh(sm, angle)
    p = 240e3
    total = inner_pressure_forces(mesh, p).sum(axis=0)
    r, z = sm.nodes_rz[:, 0, 0], sm.nodes_rz[:, 0, 1]
    r_dz = np.sum(0.5 * (r[1:] + r[:-1]) * np.diff(z))
    bisector = np.array([np.cos(angle / 2), np.sin(angle / 2), 0.0])
    assert total @ bisector == pytest.approx(2 * np.sin(angle / 2) * p * r_dz, rel=2e-3)
    assert abs(total[2]) < 1e-9 * np.linalg.norm(total)


def test_zone_aligned_stations_keep_belt_width_and_clamp_under_refinement():
    widths, clamped_r = [], []
    for n in (24, 48, 96):
        sm = section_mesh(TyreSection(), MeshSpec(n_meridional=n, align_zones=True))
        z = sm.line.z
        edges = np.abs(np.r_[z[:-1][sm.in_belt], z[1:][sm.in_belt]])
        widths.append(edges.max())
        clamped_r.append(sm.line.r[sm.clamped.any(axis=1) & (sm.line.z > 0)].max())
    # exact up to the 4001-point arc-length table used to place the stations
    np.testing.assert_allclose(widths, TyreSection().belt_half_width, rtol=1e-6)
    np.testing.assert_allclose(clamped_r, TyreSection().bead_clamp_radius, rtol=1e-6)


def test_carcass_turnup_lies_outside_the_carcass_row_from_bead_to_turnup_radius():
    # thesis §4.2: the carcass "surrounds the bead": a second ply of the carcass cords runs from the bead up to
    # TyreSection.turnup_radius in the row outside the carcass row; stations are placed at its end, so that the
    # turn-up height stays fixed under refinement (exact up to the 4001-point arc-length table)
    section = TyreSection()
    for n in (24, 48, 96):
        model = TyreModel(section=section).with_mesh(n_meridional=n, n_tread=2)
        sm = section_mesh(section, model.mesh)
        kinds = element_materials(model, sm).kind
        row = sm.row_kind.index("belt")
        r_top = np.maximum(sm.line.r[1:], sm.line.r[:-1])[sm.in_turnup]
        assert r_top.max() == pytest.approx(section.turnup_radius, rel=1e-6)
        assert np.all(sm.line.r[:-1][sm.in_turnup] >= 0.9 * section.bead_radius)
        # both beads, neither in the belt
        assert sm.in_turnup[: n // 2].sum() == sm.in_turnup[n // 2:].sum() > 0
        assert not np.any(sm.in_turnup & sm.in_belt)
        np.testing.assert_array_equal(kinds[:, row] == "carcass", sm.in_turnup)
        assert np.all(kinds[:, sm.row_kind.index("carcass")] == "carcass")


def test_turnup_adds_the_carcass_cord_content_and_mass():
    # the turn-up is the carcass ply folded back: per unit length of meridian it adds the carcass's smeared cord
    # thickness A/p on top of its host rubber (embedded rebar: the host keeps its volume), so its mass is
    # 2π ∫ r rho_c A/p ds over both turn-ups
    model = TyreModel()
    sm = section_mesh(model.section, model.mesh)
    em = element_materials(model, sm)
    mat = model.materials
    row = sm.row_kind.index("belt")
    area = element_areas_rz(sm)[:, row]
    r_el = element_centroids_rz(sm)[:, row, 0]
    extra = 2 * np.pi * np.sum((r_el * area * (em.density[:, row] - mat.rubber_density))[sm.in_turnup])
    mid = 0.5 * (sm.nodes_rz[:, row] + sm.nodes_rz[:, row + 1])  # the host row's mid-line
    seg = np.hypot(*np.diff(mid, axis=0).T)
    r_mid = 0.5 * (mid[1:, 0] + mid[:-1, 0])
    expected = 2 * np.pi * np.sum((r_mid * seg)[sm.in_turnup]) * mat.carcass_thickness * mat.carcass_density
    # the row thickness is the mean of the element's two edges: 1 % for the quads' taper
    assert extra == pytest.approx(expected, rel=0.01)
    assert mass_properties(model).mass > mass_properties(TyreModel(section=TyreSection(turnup_radius=None))).mass


def test_turnup_needs_a_carcass_that_reaches_the_bead():
    with pytest.raises(ParameterError, match="turnup_radius"):
        TyreSection(carcass_end_radius=0.2625)
    with pytest.raises(ParameterError, match="turnup_radius"):
        TyreSection(turnup_radius=0.36)
    assert TyreSection(carcass_end_radius=0.2625, turnup_radius=None).turnup_radius is None
