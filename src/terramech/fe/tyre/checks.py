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

from ...errors import ParameterError
from .ccx import run_ccx
from .deck import ModalJob, inner_pressure_forces, modal_deck
from .geometry import element_areas_rz, section_mesh, sector_mesh
from .model import TyreModel, element_materials
from .modal import run_modal_job
from .parse import nodal_array, read_frd_blocks


#: tight Newton tolerances for the probe step (residual 1e-7, correction 1e-5 of the increment; more iterations):
#: with a follower inflation ccx's static Newton tangent is not exact and its default tolerances (0.005, 0.02)
#: stop 3-4 % short of the converged probe response
PROBE_CONTROLS = ("*CONTROLS, PARAMETERS=FIELD\n1e-7, 1e-5\n"
                  "*CONTROLS, PARAMETERS=TIME INCREMENTATION\n30, 30, 9, 60, 10, 4, 12, 5\n")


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
                            pressure_load: str = "follower", amplitude: float = 1e-4) -> TangentCheck:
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
    deck = base + ("*STEP, NLGEOM, INC=100\n*STATIC\n1.0, 1.0, 1e-6, 1.0\n" + PROBE_CONTROLS + "*CLOAD\n" + loads
                   + "\n*NODE PRINT, NSET=NALL\nU\n*END STEP\n")
    run = run_ccx(deck, run_dir / "static", job="probe")
    disp = _all_displacements(run.path("dat"), n)
    du = disp[-1] - disp[-2]
    m_phi = mass[:, None] * phi
    ratio = float(np.sum(du * m_phi) / np.sum(phi * m_phi) / amplitude)
    family = res.modes[mode].family
    return TangentCheck(frequency=float(block.value), ratio=ratio, static_frequency=float(block.value / np.sqrt(ratio)),
                        family=family)


@dataclass(frozen=True)
class RingCheck:
    """Result of :func:`pressurised_ring_check`: in-plane bending frequencies [Hz] of a ring of ``n`` waves."""

    waves: int
    computed: float  #: lowest in-plane bending frequency from ccx [Hz]
    closed_form: float  #: thin-ring theory under hydrostatic (follower) pressure [Hz]
    closed_form_unpressurised: float  #: the same at zero pressure [Hz]


def ring_closed_form(waves: int, radius: float, bending_stiffness: float, mass_per_length: float,
                     line_load: float) -> float:
    """In-plane inextensional bending frequency [Hz] of a thin ring under internal follower pressure.

    ρA·ω² = n²(n²−1)/(n²+1)·[EI(n²−1)/R⁴ + q/R], with EI [N m²], ρA [kg/m], q the pressure per unit length of
    the mid line [N/m] (q < 0 external) and R the mid-line radius [m]; at q = −EI(n²−1)/R³ it gives the
    classical buckling pressure of a ring under hydrostatic pressure (Lévy; Timoshenko & Gere, Theory of Elastic
    Stability, §7.5), the pressure term comes from the hoop tension qR together with the pressure's own load
    stiffness, so that a solver that misses or doubles the latter is off.
    """
    n2 = waves * waves
    bend = bending_stiffness * (n2 - 1) / radius ** 4
    omega2 = n2 * (n2 - 1) / (n2 + 1) * (bend + line_load / radius)
    if omega2 < -1e-9 * n2 * bend:
        raise ParameterError("line_load", line_load, f"> {-bend * radius:g} N/m (the ring buckles beyond)")
    return float(np.sqrt(max(omega2, 0.0) / mass_per_length) / (2 * np.pi))


def pressurised_ring_check(run_dir: Path | str, waves: int = 2, pressure_load: str = "follower",
                           radius: float = 0.3, thickness: float = 0.006, width: float = 0.02,
                           modulus: float = 10e6, density: float = 1000.0) -> RingCheck:
    """A thin elastic ring (axis z, rectangular section ``thickness`` × ``width`` [m]) under an internal pressure
    that makes the pressure term equal to the bending term for n = 2, in the tyre's cyclic-symmetry deck (2°
    sector, C3D8I, inflation step then a perturbation frequency step): the lowest in-plane frequency of ``waves``
    circumferential waves against :func:`ring_closed_form`."""
    from .deck import cyclic_modal_steps
    from .geometry import SectionLine, SectionMesh
    from .parse import read_eigenvalues

    nz, nr = 4, 2
    z = np.linspace(-width / 2, width / 2, nz + 1)
    r = np.linspace(radius - thickness / 2, radius + thickness / 2, nr + 1)
    nodes = np.stack([np.broadcast_to(r, (nz + 1, nr + 1)), np.broadcast_to(z[:, None], (nz + 1, nr + 1))], -1)
    along = np.tile([0.0, 1.0], (nz + 1, 1))
    line = SectionLine(s=z, u=np.abs(z) / z.max(), r=np.full(nz + 1, radius), z=z, tangent=along,
                       normal=np.tile([1.0, 0.0], (nz + 1, 1)))
    sm = SectionMesh(nodes_rz=nodes, row_kind=("ring",) * nr, line=line, in_belt=np.zeros(nz, bool),
                     in_carcass=np.zeros(nz, bool),
                     clamped=np.zeros((nz + 1, nr + 1), bool), meridian=along[:-1])
    mesh = sector_mesh(sm, np.radians(2.0))
    bending = modulus * width * thickness ** 3 / 12
    mass = density * width * thickness
    line_load_mid = 3.0 * bending / radius ** 3  # pressure term = bending term at n = 2
    pressure = line_load_mid / width * radius / (radius - thickness / 2)  # acting on the inner face
    out = ["*HEADING", "thin ring under internal pressure", "*NODE"]
    out += [f"{k + 1}, {x:.12g}, {y:.12g}, {zz:.12g}" for k, (x, y, zz) in enumerate(mesh.coords)]
    out += ["*ELEMENT, TYPE=C3D8I, ELSET=E_ALL"]
    out += [f"{e + 1}, " + ", ".join(str(int(n)) for n in conn) for e, conn in enumerate(mesh.elements)]
    out += ["*ELSET, ELSET=E_INNER", ", ".join(str(e + 1) for e in np.flatnonzero(mesh.elem_ij[:, 1] == 0))]
    out += ["*MATERIAL, NAME=RING", "*ELASTIC", f"{modulus:.9g}, 0.3", "*DENSITY", f"{density:.9g}",
            "*SOLID SECTION, ELSET=E_ALL, MATERIAL=RING"]
    out += cyclic_modal_steps(mesh, sm.clamped, pressure, waves, 6, pressure_load)
    run = run_ccx("\n".join(out) + "\n", Path(run_dir), job=f"ring_n{waves}")
    freqs = read_eigenvalues(run.path("dat")).frequency
    computed = _lowest_in_plane(run.path("frd"), mesh, len(mesh.coords))
    if computed is None:
        computed = float(freqs.min())
    return RingCheck(waves=waves, computed=computed,
                     closed_form=ring_closed_form(waves, radius, bending, mass, line_load_mid),
                     closed_form_unpressurised=ring_closed_form(waves, radius, bending, mass, 0.0))


def _lowest_in_plane(frd: Path, mesh, n_nodes: int) -> float | None:
    """Frequency [Hz] of the lowest mode whose radial motion exceeds its axial motion (in-plane bending)."""
    blocks = read_frd_blocks(frd, ("DISP",))
    for b in sorted(blocks, key=lambda b: b.value):
        u = nodal_array(b, n_nodes)
        if np.sum(u[:, 0] ** 2 + u[:, 1] ** 2) > np.sum(u[:, 2] ** 2):
            return float(b.value)
    return None
