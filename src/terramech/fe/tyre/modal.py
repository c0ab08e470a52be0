"""Modal analysis of the inflated tyre: frequencies with [c, m] labels (thesis §4.4, Table 4.2; design note
tyre case 1).

One ccx job per nodal diameter c (the circumferential wave number), each repeating the inflation (CalculiX 2.20
gives wrong results for several diameters after a static step).  A mode of diameter c ≥ 1 is a pair of repeated
roots (the cos and sin shapes, listed twice by ccx); c = 0 modes are single.

Labels from the mode shape (the complex sector shape DISP + i·DISPI, in the cylindrical frame at theta = 0):

- family: ``torsional`` when the circumferential component carries most of the kinetic norm at c = 0;
  otherwise ``radial`` (in-plane) when the shape is symmetric about the centre plane (u_r, u_theta even, u_z odd)
  and ``lateral`` (out-of-plane) when antisymmetric;
- m: the number of sign changes of the normal displacement of the carcass line across the tread band
  (|z| ≤ belt half width, where the deformation of these modes is largest), counting only stations where it
  exceeds 5 % of the largest displacement there.  This gives Table 4.2's convention: [c, 0] for the in-plane
  modes and [c, 1] for the rocking/lateral-bending modes.  The c = 0 axial mode (lateral translation of the
  belt) has the same antisymmetric crown profile, one sign change, but Table 4.2 labels it [0, 0] (f1, "the
  fundamental axial or lateral mode"), as it does the torsional mode (f2): for c = 0 lateral modes the count is
  therefore lowered by one, and torsional modes get m = 0.
"""

from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from ...errors import ParameterError
from .ccx import run_ccx
from .deck import ModalJob, modal_deck
from .geometry import SectorMesh, section_mesh, sector_mesh
from .model import TyreModel
from .parse import nodal_array, read_eigenvalues, read_frd_blocks

FAMILY_RADIAL, FAMILY_LATERAL, FAMILY_TORSIONAL = "radial", "lateral", "torsional"
#: relative amplitude below which a station does not count in the sign-change count of m
SIGN_THRESHOLD = 0.05


@dataclass(frozen=True)
class Mode:
    """One natural mode: frequency [Hz], [c, m], family, multiplicity (2 for a repeated pair, c ≥ 1)."""

    frequency: float
    c: int
    m: int
    family: str
    multiplicity: int
    symmetric_fraction: float  #: share of the squared amplitude in the part symmetric about the centre plane
    circumferential_fraction: float  #: share of the squared amplitude in u_theta

    @property
    def label(self) -> str:
        """``[c,m]`` as in thesis Table 4.2."""
        return f"[{self.c},{self.m}]"


@dataclass(frozen=True)
class DiameterResult:
    """The modes of one nodal diameter and the run that gave them."""

    diameter: int
    modes: tuple[Mode, ...]
    run_dir: str
    wall_time: float  #: ccx wall time [s]


def classify_shape(mesh: SectorMesh, u: np.ndarray, c: int, belt_half_width: float) -> tuple[str, int, float, float]:
    """Family, m, symmetric fraction and circumferential fraction of a complex sector shape ``u`` (n_nodes, 3).

    See the module docstring for the rules.
    """
    sm = mesh.section
    ns, nl = sm.nodes_rz.shape[:2]
    ii, jj = np.meshgrid(np.arange(ns), np.arange(nl), indexing="ij")
    face0 = u[mesh.node_id(ii, jj, 0) - 1]  # at theta = 0: x = r, y = theta, z = axial
    ur, ut, uz = face0[..., 0], face0[..., 1], face0[..., 2]
    total = np.sum(np.abs(face0) ** 2)
    if not total > 0:
        raise ParameterError("mode shape", "all zeros", "a non-zero eigenvector")
    mirror = face0[::-1]
    sym = 0.5 * (face0 + mirror * np.array([1.0, 1.0, -1.0]))
    sym_fraction = float(np.sum(np.abs(sym) ** 2) / total)
    circ_fraction = float(np.sum(np.abs(ut) ** 2) / total)
    if c == 0 and circ_fraction > 0.5:
        family = FAMILY_TORSIONAL
    else:
        family = FAMILY_RADIAL if sym_fraction >= 0.5 else FAMILY_LATERAL
    # normal displacement of the carcass line (mean of the carcass host row's two levels)
    n = sm.line.normal
    un = 0.5 * ((ur[:, 1] + ur[:, 2]) * n[:, 0] + (uz[:, 1] + uz[:, 2]) * n[:, 1])
    amp = np.sqrt(np.abs(0.5 * (face0[:, 1] + face0[:, 2])) ** 2 @ np.ones(3))
    band = np.abs(sm.line.z) <= belt_half_width
    if family == FAMILY_TORSIONAL:
        return family, 0, sym_fraction, circ_fraction
    # a real profile: rotate the complex phase to make the band's normal displacement as real as possible
    phase = 0.5 * np.angle(np.sum(un[band] ** 2))
    prof = np.real(un[band] * np.exp(-1j * phase))
    significant = np.abs(prof) > SIGN_THRESHOLD * amp[band].max()
    signs = np.sign(prof[significant])
    m = int(np.count_nonzero(signs[1:] != signs[:-1]))
    if c == 0 and family == FAMILY_LATERAL:
        m = max(m - 1, 0)  # Table 4.2 convention: the axial (lateral translation) mode is [0, 0]
    return family, m, sym_fraction, circ_fraction


def run_modal_job(job: ModalJob, folder: str, timeout: float = 600.0) -> DiameterResult:
    """Run one :class:`ModalJob` in ``folder`` and label its modes (a pure function of its inputs: pool-safe)."""
    deck = modal_deck(job)
    run = run_ccx(deck, folder, job=f"modal_c{job.diameter}", timeout=timeout)
    table = read_eigenvalues(run.path("dat"))
    model = job.model
    mesh = sector_mesh(section_mesh(model.section, model.mesh), model.mesh.sector_angle)
    blocks = read_frd_blocks(run.path("frd"), ("DISP", "DISPI"))
    n_nodes = len(mesh.coords)
    shapes = []
    for k in range(0, len(blocks) - 1, 2):
        if blocks[k].name != "DISP" or blocks[k + 1].name != "DISPI":
            continue
        shapes.append((blocks[k].value,
                       nodal_array(blocks[k], n_nodes) + 1j * nodal_array(blocks[k + 1], n_nodes)))
    if job.diameter == 0 and not shapes:  # c = 0 without an imaginary part
        shapes = [(b.value, nodal_array(b, n_nodes).astype(complex)) for b in blocks if b.name == "DISP"]
    modes = []
    for freq, shape in shapes:
        family, m, sym, circ = classify_shape(mesh, shape, job.diameter, model.section.belt_half_width)
        modes.append(Mode(frequency=float(freq), c=job.diameter, m=m, family=family,
                          multiplicity=1 if job.diameter == 0 else 2, symmetric_fraction=sym,
                          circumferential_fraction=circ))
    _check_frequencies(table.frequency, [md.frequency for md in modes], folder)
    return DiameterResult(diameter=job.diameter, modes=tuple(modes), run_dir=str(folder), wall_time=run.wall_time)


def _check_frequencies(dat_freqs: np.ndarray, frd_freqs: list[float], folder: str) -> None:
    if not frd_freqs:
        raise ParameterError("mode shapes", folder, "DISP blocks in the .frd (the deck asks *NODE FILE U)")
    for f in frd_freqs:
        if np.min(np.abs(dat_freqs - f)) > 1e-6 * max(f, 1.0) + 1e-6:
            raise ParameterError("frd frequency", f, f"one of the .dat frequencies {dat_freqs}")


@dataclass(frozen=True)
class ModalResult:
    """Modes of all requested diameters at one inflation pressure, sorted by frequency."""

    pressure: float  #: inflation pressure [Pa]
    modes: tuple[Mode, ...]
    diameters: tuple[DiameterResult, ...] = field(repr=False)

    def first(self, count: int = 16) -> list[Mode]:
        """The first ``count`` roots, a pair counted twice (thesis Table 4.2 lists f1…f16 that way)."""
        out: list[Mode] = []
        for md in self.modes:
            out.extend([md] * md.multiplicity)
        if len(out) < count:
            raise ParameterError("count", count, f"<= {len(out)} roots found; ask for more diameters or modes")
        return out[:count]

    def find(self, c: int, m: int, family: str | None = None) -> Mode | None:
        """The lowest mode with label [c, m] (and ``family`` when given), or None."""
        for md in self.modes:
            if md.c == c and md.m == m and (family is None or md.family == family):
                return md
        return None

    @property
    def wall_time(self) -> float:
        """Sum of the ccx wall times [s] of the diameters' jobs."""
        return float(sum(d.wall_time for d in self.diameters))


def modal_analysis(model: TyreModel, pressure: float, run_dir: Path | str, diameters: Sequence[int] = range(6),
                   n_modes: int = 6, workers: int = 1, timeout: float = 600.0,
                   progress: Callable[[int], None] | None = None, pressure_load: str = "follower") -> ModalResult:
    """Inflate the tyre to ``pressure`` [Pa] and compute its modes for each nodal diameter in ``diameters``.

    Parameters
    ----------
    model : TyreModel
    pressure : float
        Inflation pressure [Pa] (thesis §4.4: 240 kPa).
    run_dir : path
        Folder for the runs (one sub-folder ``c<n>`` per diameter, deck and logs kept).
    n_modes : int
        Eigenvalues asked of ccx per diameter (each distinct mode is listed twice, so ``n_modes/2`` modes).
    workers : int
        Parallel ccx jobs (1–2 on this project's machines).
    pressure_load : str
        ``"nodal"`` or ``"follower"`` (see :mod:`terramech.fe.tyre.deck`).
    progress : callable, optional
        Called with the number of finished diameters.
    """
    if workers < 1:
        raise ParameterError("workers", workers, "an integer >= 1")
    run_dir = Path(run_dir)
    jobs = [ModalJob(model, pressure, int(c), n_modes, pressure_load) for c in diameters]
    folders = [str(run_dir / f"c{job.diameter}") for job in jobs]
    results: list[DiameterResult] = []
    if workers == 1 or len(jobs) == 1:
        for k, (job, folder) in enumerate(zip(jobs, folders)):
            results.append(run_modal_job(job, folder, timeout))
            if progress:
                progress(k + 1)
    else:
        with ProcessPoolExecutor(max_workers=min(workers, len(jobs), os.cpu_count() or 1)) as pool:
            futures = [pool.submit(run_modal_job, job, folder, timeout) for job, folder in zip(jobs, folders)]
            for k, fut in enumerate(futures):
                results.append(fut.result())
                if progress:
                    progress(k + 1)
    modes = sorted((md for d in results for md in d.modes), key=lambda md: md.frequency)
    return ModalResult(pressure=pressure, modes=tuple(modes), diameters=tuple(results))
