"""The tyre model as one serialisable input: section, mesh density, materials; and what follows from them alone
(the element materials, the mass and the rotary inertia, thesis §5.1)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from .geometry import (ROW_BELT, ROW_CARCASS, MeshSpec, SectionMesh, TyreSection, element_areas_rz,
                       element_centroids_rz, row_thickness, section_mesh)
from .materials import LayerMaterial, TyreMaterials, belt_layer, carcass_layer


@dataclass(frozen=True)
class TyreModel:
    """Everything that defines the FE tyre (a pure, picklable input for a ccx job)."""

    section: TyreSection = field(default_factory=TyreSection)
    mesh: MeshSpec = field(default_factory=MeshSpec)
    materials: TyreMaterials = field(default_factory=TyreMaterials)

    def with_materials(self, **changes: float) -> "TyreModel":
        """A copy with some material fields changed (e.g. ``belt_area=…``)."""
        return dataclasses.replace(self, materials=dataclasses.replace(self.materials, **changes))

    def with_mesh(self, **changes: float) -> "TyreModel":
        """A copy with some mesh fields changed (e.g. ``n_meridional=…``)."""
        return dataclasses.replace(self, mesh=dataclasses.replace(self.mesh, **changes))


@dataclass(frozen=True)
class ElementMaterials:
    """Per-element material assignment of the section mesh (indices (station, row))."""

    kind: np.ndarray  #: (n_s, n_rows) str: "rubber", "carcass" or "belt"
    density: np.ndarray  #: (n_s, n_rows) [kg/m³]
    layers: dict  #: (i, j) → LayerMaterial for the cord host elements


def element_materials(model: TyreModel, sm: SectionMesh | None = None) -> ElementMaterials:
    """Assign rubber or a homogenised cord layer to every element of the section (module materials).

    The carcass row carries the carcass cords; the belt host row carries both belts between the belt edges and
    the carcass turn-up (the carcass cords, radial) where ``sm.in_turnup`` (``TyreSection.turnup_radius``).
    """
    sm = sm if sm is not None else section_mesh(model.section, model.mesh)
    mat = model.materials
    thick = row_thickness(sm)
    n_s, n_r = thick.shape
    kind = np.full((n_s, n_r), "rubber", dtype=object)
    density = np.full((n_s, n_r), mat.rubber_density)
    layers: dict[tuple[int, int], LayerMaterial] = {}
    turnup = sm.in_turnup if sm.in_turnup is not None else np.zeros(n_s, dtype=bool)
    for j, row in enumerate(sm.row_kind):
        for i in range(n_s):
            if (row == ROW_CARCASS and sm.in_carcass[i]) or (row == ROW_BELT and turnup[i]):
                layer, kind[i, j] = carcass_layer(mat, sm.meridian[i], thick[i, j]), "carcass"
            elif row == ROW_BELT and sm.in_belt[i]:
                layer, kind[i, j] = belt_layer(mat, sm.meridian[i], thick[i, j]), "belt"
            else:
                continue
            density[i, j] = layer.density
            layers[(i, j)] = layer
    return ElementMaterials(kind=kind, density=density, layers=layers)


@dataclass(frozen=True)
class MassProperties:
    """Mass [kg] and rotary inertia about the axle [kg m²] of the whole (360°) tyre, rim excluded."""

    mass: float
    rotary_inertia: float


def mass_properties(model: TyreModel) -> MassProperties:
    """Mass and rotary inertia of the tyre: I = 2π ∫ rho r³ dA over the section (thesis §5.1: 1.94 kg m²).

    The section integral uses the quads' areas and centroid radii (exact for r³ to second order in the element
    size); the rim (rigid in the thesis, fixed here) is not part of the tyre.
    """
    sm = section_mesh(model.section, model.mesh)
    em = element_materials(model, sm)
    area = element_areas_rz(sm)
    r = element_centroids_rz(sm)[..., 0]
    mass = 2.0 * np.pi * float(np.sum(em.density * r * area))
    inertia = 2.0 * np.pi * float(np.sum(em.density * r ** 3 * area))
    return MassProperties(mass=mass, rotary_inertia=inertia)
