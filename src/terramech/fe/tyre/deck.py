"""CalculiX deck writer for the tyre sector: inflation then cyclic-symmetry modes of one nodal diameter
(design note "What a feasibility check on CalculiX 2.20 found": one job per diameter, each repeating the
inflation; fixed bead nodes kept off the slave side of the cyclic tie).

How the inflation pressure is applied (``ModalJob.pressure_load``):

- ``"follower"`` (default): ``*DLOAD … P1`` on the inner faces, a follower load, exact in the static step.  The
  frequency step then needs the pressure's load stiffness (the pressure turns with the wall), and CalculiX 2.20
  counts it twice in a ``*STEP, PERTURBATION`` frequency step after a static step with a ``*DLOAD``: with the
  inflation's ``*DLOAD`` left active the frequencies come out as if the load stiffness were doubled.  The deck
  therefore re-states the load in the perturbation step at half its value (``*DLOAD, OP=NEW`` with p/2): the
  prestress comes from the static step unchanged, the load stiffness once.  Checked two ways
  (``tests/fe_tyre/test_tyre_follower.py``): (1) a thin elastic ring under internal follower pressure in the same
  cyclic-symmetry set-up gives the closed-form in-plane frequencies of a ring under hydrostatic pressure,
  ρA·ω² = n²(n²−1)/(n²+1)·[EI(n²−1)/R⁴ + q/R] (q the line load; within 0.25 % for n = 2, 3), where the
  doubled load stiffness is 6.6 % high and no load stiffness 6.6 % low; (2) on the tyre, applying a computed
  c = 0 mode's inertial load ω²·M·φ as a static load (follower inflation, ccx's own Newton tangent) returns φ
  (ratio 0.996 lateral, 0.993 torsional, :mod:`.checks`); without the fix the same check returned 0.28 / 0.44.
- ``"nodal"``: the pressure on the undeformed inner surface as fixed nodal forces (``*CLOAD``): dead loads that
  keep their direction.  The prestress enters the frequency step, no load stiffness does; a dead radial load
  field even resists a rigid rotation of the crown about the axle (torque −dθ·Σ r·F_r), which stiffens the
  torsional mode.  Kept for comparison (it is what this model used before the follower fix: c = 0 lateral and
  torsional 32.7 and 41.2 Hz instead of 26.9 and 33.6 Hz on a 16×1 mesh at 240 kPa).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import ParameterError, check_range
from .geometry import SectorMesh, sector_mesh, section_mesh
from .materials import TyreMaterials, aniso_constants, rubber_material_lines
from .model import ElementMaterials, TyreModel, element_materials


@dataclass(frozen=True)
class ModalJob:
    """One ccx job: inflate the tyre to ``pressure`` [Pa], then the ``n_modes`` lowest modes of diameter
    ``diameter`` (the circumferential wave number c)."""

    model: TyreModel
    pressure: float
    diameter: int
    n_modes: int = 6
    pressure_load: str = "follower"

    def __post_init__(self) -> None:
        check_range("pressure", self.pressure, 0.0, 2e6, unit="Pa", context="ModalJob")
        if not (isinstance(self.diameter, (int, np.integer)) and self.diameter >= 0):
            raise ParameterError("diameter", self.diameter, "an integer >= 0 (nodal diameter)", "ModalJob")
        n_sectors = sectors_in_circle(self.model.mesh.sector_angle)
        if self.diameter > n_sectors // 2:
            raise ParameterError("diameter", self.diameter, f"<= {n_sectors // 2} for {n_sectors} sectors", "ModalJob")
        if self.n_modes < 1:
            raise ParameterError("n_modes", self.n_modes, "an integer >= 1", "ModalJob")
        if self.pressure_load not in PRESSURE_LOADS:
            raise ParameterError("pressure_load", self.pressure_load, f"one of {PRESSURE_LOADS}", "ModalJob")


PRESSURE_LOADS = ("follower", "nodal")
#: share of the inflation pressure re-stated in the frequency step (CalculiX 2.20 doubles the load stiffness)
FREQUENCY_STEP_LOAD_FACTOR = 0.5


def inner_pressure_forces(mesh: SectorMesh, pressure: float) -> np.ndarray:
    """Nodal forces [N] (n_nodes, 3) of ``pressure`` [Pa] on the inner faces (face 1 of row-0 elements) of the
    undeformed sector: each face's area vector ½(d13 × d24), pointing out of the cavity, shared by its 4 nodes."""
    forces = np.zeros_like(mesh.coords)
    inner = np.flatnonzero(mesh.elem_ij[:, 1] == 0)
    nodes = mesh.elements[inner, :4] - 1
    x = mesh.coords[nodes]
    area = 0.5 * np.cross(x[:, 2] - x[:, 0], x[:, 3] - x[:, 1])
    for k in range(4):
        np.add.at(forces, nodes[:, k], pressure * area / 4.0)
    return forces


def sectors_in_circle(angle: float) -> int:
    """Number of sectors of ``angle`` [rad] in 360° (the angle must divide the circle)."""
    n = int(round(2 * np.pi / angle))
    if abs(n * angle - 2 * np.pi) > 1e-9:
        raise ParameterError("sector_angle", angle, "360°/N for an integer N")
    return n


def _fmt_rows(values: list, per_line: int = 8) -> str:
    lines = []
    for k in range(0, len(values), per_line):
        lines.append(", ".join(f"{v:.9g}" if isinstance(v, float) else str(v) for v in values[k:k + per_line]))
    return "\n".join(lines)


def _id_lines(ids: np.ndarray) -> str:
    return _fmt_rows([int(i) for i in ids], 16)


def write_nodes_and_elements(mesh: SectorMesh, em: ElementMaterials, mat: TyreMaterials) -> list[str]:
    """Deck lines for nodes, elements, materials, sections and the sets every tyre deck needs."""
    out = ["*NODE"]
    out += [f"{k + 1}, {x:.9g}, {y:.9g}, {z:.9g}" for k, (x, y, z) in enumerate(mesh.coords)]
    out.append("*ELEMENT, TYPE=C3D8I, ELSET=E_ALL")
    out += [f"{e + 1}, " + ", ".join(str(int(n)) for n in conn) for e, conn in enumerate(mesh.elements)]
    i_el, j_el = mesh.elem_ij.T
    kinds = em.kind[i_el, j_el]
    rubber = np.flatnonzero(kinds == "rubber") + 1
    out += ["*ELSET, ELSET=E_RUBBER", _id_lines(rubber)]
    out += ["*ELSET, ELSET=E_INNER", _id_lines(np.flatnonzero(j_el == 0) + 1)]
    out += ["*ORIENTATION, NAME=CYL, SYSTEM=CYLINDRICAL", "0., 0., 0., 0., 0., 1."]
    out += rubber_material_lines(mat) + ["*SOLID SECTION, ELSET=E_RUBBER, MATERIAL=RUBBER"]
    for e in np.flatnonzero(kinds != "rubber"):
        layer = em.layers[(int(i_el[e]), int(j_el[e]))]
        name = f"L{e + 1}"
        out += [f"*ELSET, ELSET={name}", str(e + 1), f"*MATERIAL, NAME={name}", "*ELASTIC, TYPE=ANISO",
                _fmt_rows(aniso_constants(layer.tensor)), "*DENSITY", f"{layer.density:.9g}",
                f"*SOLID SECTION, ELSET={name}, MATERIAL={name}, ORIENTATION=CYL"]
    return out


def modal_deck(job: ModalJob) -> str:
    """The ccx input deck of a :class:`ModalJob` (text)."""
    model = job.model
    sm = section_mesh(model.section, model.mesh)
    mesh = sector_mesh(sm, model.mesh.sector_angle)
    em = element_materials(model, sm)
    out = ["*HEADING", f"terramech tyre sector: inflation {job.pressure:g} Pa, modes of nodal diameter {job.diameter}"]
    out += write_nodes_and_elements(mesh, em, model.materials)
    out += cyclic_modal_steps(mesh, sm.clamped, job.pressure, job.diameter, job.n_modes, job.pressure_load)
    return "\n".join(out) + "\n"


def cyclic_modal_steps(mesh: SectorMesh, clamped: np.ndarray, pressure: float, diameter: int, n_modes: int,
                       pressure_load: str = "follower") -> list[str]:
    """Deck lines after the model data: the cyclic tie of the sector's two faces, the clamped nodes, the
    inflation step (pressure [Pa] on the elements of set ``E_INNER``, face 1) and the frequency step of one nodal
    diameter (module docstring for ``pressure_load``).  ``clamped`` (n_stations, n_levels) bool marks the
    section nodes held fixed; the deck must define ``E_INNER``."""
    ns, nl = clamped.shape
    ii, jj = np.meshgrid(np.arange(ns), np.arange(nl), indexing="ij")
    fixed = clamped[ii, jj]
    fixed_ids = np.concatenate([mesh.node_id(ii[fixed], jj[fixed], 0), mesh.node_id(ii[fixed], jj[fixed], 1)])
    slave = mesh.node_id(ii[~fixed], jj[~fixed], 0)
    out = []
    if len(fixed_ids):
        out += ["*NSET, NSET=FIXED", _id_lines(np.sort(fixed_ids))]
    out += ["*NSET, NSET=SLAVE", _id_lines(np.sort(slave))]
    out += ["*SURFACE, NAME=SSLAVE, TYPE=NODE", "SLAVE", "*SURFACE, NAME=SMASTER, TYPE=ELEMENT"]
    out += [f"{e + 1}, S4" for e in range(len(mesh.elements))]
    n_sectors = sectors_in_circle(mesh.angle)
    out += ["*TIE, NAME=CYC, CYCLIC SYMMETRY", "SSLAVE, SMASTER",
            f"*CYCLIC SYMMETRY MODEL, N={n_sectors}, NGRAPH=1, TIE=CYC", "0., 0., 0., 0., 0., 1."]
    if len(fixed_ids):
        out += ["*BOUNDARY", "FIXED, 1, 3"]
    if pressure > 0:
        out += ["*STEP, NLGEOM, INC=200", "*STATIC", "0.125, 1.0, 1e-6, 0.5"]
        if pressure_load == "follower":
            out += ["*DLOAD", f"E_INNER, P1, {pressure:.9g}"]
        else:
            forces = inner_pressure_forces(mesh, pressure)
            loaded = np.flatnonzero(np.any(forces != 0, axis=1))
            out += ["*CLOAD"] + [f"{k + 1}, {d + 1}, {forces[k, d]:.9g}" for k in loaded for d in range(3)]
        out += ["*END STEP"]
        out += ["*STEP, PERTURBATION"]
        if pressure_load == "follower":
            out += ["*DLOAD, OP=NEW", f"E_INNER, P1, {FREQUENCY_STEP_LOAD_FACTOR * pressure:.9g}"]
    else:
        out += ["*STEP"]
    out += ["*FREQUENCY", f"{n_modes}",
            f"*SELECT CYCLIC SYMMETRY MODES, NMIN={diameter}, NMAX={diameter}",
            "*NODE FILE", "U", "*END STEP"]
    return out
