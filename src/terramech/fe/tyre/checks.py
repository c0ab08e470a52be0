"""Self-consistency check of ccx's prestressed frequency step against its own static tangent.

For an eigenpair (ω, φ) of K φ = ω² M φ, the static response to the load ω²·M·φ·s is φ·s.  We compute a c = 0
mode, apply that load (lumped mass: an eighth of each element's mass per node) in a static step after the same
inflation, and return the ratio (response · M φ)/(s · φ · M φ): 1 when the frequency step uses the static
tangent, below 1 when the frequency step is softer than the static tangent.  c = 0 only, because a static step
of a cyclic-symmetry model is the c = 0 problem.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .ccx import run_ccx
from .deck import ModalJob, inner_pressure_forces, modal_deck
from .geometry import element_areas_rz, section_mesh, sector_mesh
from .model import TyreModel, element_materials
from .modal import run_modal_job
from .parse import nodal_array, read_frd_blocks


@dataclass(frozen=True)
class TangentCheck:
    """Result of :func:`frequency_tangent_check`."""

    frequency: float  #: eigenfrequency of the checked mode [Hz]
    ratio: float  #: static response / (φ·s): 1 = consistent
    static_frequency: float  #: frequency / sqrt(ratio): what the static tangent gives for this shape [Hz]
    family: str


def lumped_mass(model: TyreModel) -> np.ndarray:
    """Nodal masses [kg] of the sector (an eighth of each element's mass per node)."""
    sm = section_mesh(model.section, model.mesh)
    mesh = sector_mesh(sm, model.mesh.sector_angle)
    em = element_materials(model, sm)
    area = element_areas_rz(sm)
    mass = np.zeros(len(mesh.coords))
    for e, (i, j) in enumerate(mesh.elem_ij):
        x = mesh.coords[mesh.elements[e] - 1]
        r = np.hypot(x[:, 0], x[:, 1]).mean()
        mass[mesh.elements[e] - 1] += em.density[i, j] * area[i, j] * r * model.mesh.sector_angle / 8.0
    return mass


def _all_displacements(dat: Path, n_nodes: int) -> list[np.ndarray]:
    out = []
    for block in dat.read_text(errors="replace").split("displacements")[1:]:
        u = np.zeros((n_nodes, 3))
        for line in block.splitlines()[1:]:
            parts = line.split()
            if len(parts) == 4:
                try:
                    u[int(parts[0]) - 1] = [float(v) for v in parts[1:]]
                except ValueError:
                    break
        out.append(u)
    return out


def frequency_tangent_check(model: TyreModel, pressure: float, run_dir: Path | str, mode: int = 0,
                            pressure_load: str = "nodal", amplitude: float = 1e-4) -> TangentCheck:
    """Check the ``mode``-th c = 0 mode of the inflated tyre against ccx's static tangent (module docstring).

    ``amplitude`` [m] is the largest displacement of the static probe (small: the check is linear).
    """
    run_dir = Path(run_dir)
    job = ModalJob(model, pressure, 0, n_modes=2 * (mode + 1) + 2, pressure_load=pressure_load)
    res = run_modal_job(job, str(run_dir / "modal"))
    sm = section_mesh(model.section, model.mesh)
    mesh = sector_mesh(sm, model.mesh.sector_angle)
    n = len(mesh.coords)
    block = read_frd_blocks(Path(res.run_dir) / "modal_c0.frd", ("DISP",))[mode]
    phi = nodal_array(block, n)
    phi /= np.abs(phi).max()
    omega2 = (2 * np.pi * block.value) ** 2
    mass = lumped_mass(model)
    force = omega2 * mass[:, None] * phi * amplitude
    if pressure_load == "nodal":  # a *CLOAD of a later step replaces the inflation's value at the same dof
        force = force + inner_pressure_forces(mesh, pressure)
    deck = modal_deck(job)
    base = deck.split("*STEP, PERTURBATION")[0]
    base = base.replace("*STEP, NLGEOM", f"*NSET, NSET=NALL, GENERATE\n1, {n}, 1\n*STEP, NLGEOM", 1)
    base = base.replace("*END STEP", "*NODE PRINT, NSET=NALL\nU\n*END STEP")
    loads = "\n".join(f"{k + 1}, {d + 1}, {force[k, d]:.9g}" for k in range(n) for d in range(3) if force[k, d])
    deck = base + ("*STEP, NLGEOM, INC=100\n*STATIC\n1.0, 1.0, 1e-6, 1.0\n*CLOAD\n" + loads
                   + "\n*NODE PRINT, NSET=NALL\nU\n*END STEP\n")
    run = run_ccx(deck, run_dir / "static", job="probe")
    disp = _all_displacements(run.path("dat"), n)
    du = disp[-1] - disp[-2]
    m_phi = mass[:, None] * phi
    ratio = float(np.sum(du * m_phi) / np.sum(phi * m_phi) / amplitude)
    family = res.modes[mode].family
    return TangentCheck(frequency=float(block.value), ratio=ratio, static_frequency=float(block.value / np.sqrt(ratio)),
                        family=family)
