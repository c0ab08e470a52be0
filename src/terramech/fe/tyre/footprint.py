"""Footprint of the inflated tyre on a rigid flat surface (thesis §5.2.1, Figs 5.3–5.5; design note tyre case 4).

Model: a quarter of the tyre, the half section z ≥ 0 (symmetry plane z = 0: the homogenised belt row holds both
±angle belts, so the section is mirror-symmetric) swept over theta ∈ [−90°, 90°] (symmetry plane x = 0 through
the contact centre at theta = −90°), finer near the contact.  Rim fixed (bead clamped), inflation by a follower
pressure (``*DLOAD``, a static step: the follower load is exact there), then a rigid plane — one hexahedron whose
nodes all move together, displacement-controlled — pushed up against the tread, frictionless (the thesis's
footprint results are frictionless) with a linear penalty (node-to-surface contact).

Outputs per increment: the vertical load (4 × the quarter's reaction), the deflection (upward displacement of
the tread's contact-centre node since the end of inflation), the contact area (4 × the tributary area of the tread nodes carrying contact
pressure).  The secant vertical stiffness Cz = W/δ is what the semi-analytical pneumatic tyre needs (design note
semi-analytical §7, δ = W/Cz).
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...errors import ConvergenceError, ParameterError, check_range
from .ccx import run_ccx
from .deck import _fmt_rows, _id_lines
from .geometry import section_mesh
from .materials import aniso_constants, rubber_material_lines
from .model import TyreModel, element_materials


@dataclass(frozen=True)
class FootprintJob:
    """One footprint run: inflate to ``pressure`` [Pa], then push the plane up by up to ``travel`` [m].

    Attributes
    ----------
    n_contact : int
        Elements over the fine zone theta ∈ [−90°, −90° + contact_angle].
    n_rest : int
        Elements over the rest of the half circle.
    contact_angle : float
        Angular extent of the fine zone [rad].
    penalty : float
        Slope of the linear pressure–overclosure law [Pa/m].
    increments : int
        Equal increments of the plane's travel (each one is a load point).
    """

    model: TyreModel
    pressure: float
    travel: float = 0.05
    n_contact: int = 16
    n_rest: int = 16
    contact_angle: float = float(np.radians(30.0))
    penalty: float = 2e9
    increments: int = 20
    gap: float = 0.004  #: initial clearance between the undeformed tread and the plane [m]

    def __post_init__(self) -> None:
        check_range("pressure", self.pressure, 0.0, 2e6, low_inclusive=False, unit="Pa", context="FootprintJob")
        check_range("travel", self.travel, 0.0, 0.15, low_inclusive=False, unit="m", context="FootprintJob")
        if self.n_contact < 2 or self.n_rest < 2 or self.increments < 2:
            raise ParameterError("n_contact/n_rest/increments", (self.n_contact, self.n_rest, self.increments),
                                 "integers >= 2", "FootprintJob")


def _thetas(job: FootprintJob) -> np.ndarray:
    fine = -np.pi / 2 + np.linspace(0.0, job.contact_angle, job.n_contact + 1)
    rest = np.linspace(fine[-1], np.pi / 2, job.n_rest + 1)[1:]
    return np.concatenate([fine, rest])


@dataclass(frozen=True)
class QuarterMesh:
    coords: np.ndarray  #: (n_nodes, 3)
    elements: np.ndarray  #: (n_el, 8)
    elem_ij: np.ndarray  #: (n_el, 2) station (in the half section) and row
    node_ijk: np.ndarray  #: (n_nodes, 3) station, level, theta index
    thetas: np.ndarray
    n_levels: int


def quarter_mesh(job: FootprintJob):
    """The quarter-tyre hexahedral mesh and its section data (stations from the centre plane to the +z bead)."""
    model = job.model
    sm = section_mesh(model.section, model.mesh)
    mid = sm.nodes_rz.shape[0] // 2
    nodes_rz = sm.nodes_rz[mid:]
    ns, nl, _ = nodes_rz.shape
    th = _thetas(job)
    nt = len(th)
    ii, jj, kk = np.meshgrid(np.arange(ns), np.arange(nl), np.arange(nt), indexing="ij")
    r = nodes_rz[ii, jj, 0]
    coords = np.stack([r * np.cos(th[kk]), r * np.sin(th[kk]), nodes_rz[ii, jj, 1]], axis=-1).reshape(-1, 3)
    nid = lambda i, j, k: 1 + (i * nl + j) * nt + k  # noqa: E731
    ei, ej, ek = (a.ravel() for a in np.meshgrid(np.arange(ns - 1), np.arange(nl - 1), np.arange(nt - 1),
                                                 indexing="ij"))
    elements = np.column_stack([
        nid(ei, ej, ek), nid(ei, ej, ek + 1), nid(ei + 1, ej, ek + 1), nid(ei + 1, ej, ek),
        nid(ei, ej + 1, ek), nid(ei, ej + 1, ek + 1), nid(ei + 1, ej + 1, ek + 1), nid(ei + 1, ej + 1, ek),
    ])
    qm = QuarterMesh(coords=coords, elements=elements, elem_ij=np.column_stack([ei, ej]),
                     node_ijk=np.stack([ii, jj, kk], -1).reshape(-1, 3), thetas=th, n_levels=nl)
    return qm, sm, mid


def footprint_deck(job: FootprintJob) -> str:
    """The ccx deck of a :class:`FootprintJob`."""
    model = job.model
    qm, sm, mid = quarter_mesh(job)
    em = element_materials(model, sm)
    mat = model.materials
    out = ["*HEADING", f"terramech tyre footprint: quarter model, {job.pressure:g} Pa"]
    out.append("*NODE")
    out += [f"{k + 1}, {x:.9g}, {y:.9g}, {z:.9g}" for k, (x, y, z) in enumerate(qm.coords)]
    n_nodes = len(qm.coords)
    out.append("*ELEMENT, TYPE=C3D8I, ELSET=E_TYRE")
    out += [f"{e + 1}, " + ", ".join(str(int(n)) for n in conn) for e, conn in enumerate(qm.elements)]
    # materials: one per (station, row) of the section, shared around the circumference
    si, sj = qm.elem_ij.T
    kinds = em.kind[si + mid, sj]
    out += ["*ELSET, ELSET=E_RUBBER", _id_lines(np.flatnonzero(kinds == "rubber") + 1)]
    out += ["*ELSET, ELSET=E_INNER", _id_lines(np.flatnonzero(sj == 0) + 1)]
    out += ["*ORIENTATION, NAME=CYL, SYSTEM=CYLINDRICAL", "0., 0., 0., 0., 0., 1."]
    out += rubber_material_lines(mat) + ["*SOLID SECTION, ELSET=E_RUBBER, MATERIAL=RUBBER"]
    for (i, j), layer in em.layers.items():
        if i < mid:
            continue
        members = np.flatnonzero((si + mid == i) & (sj == j)) + 1
        name = f"L{i}_{j}"
        out += [f"*ELSET, ELSET={name}", _id_lines(members), f"*MATERIAL, NAME={name}", "*ELASTIC, TYPE=ANISO",
                _fmt_rows(aniso_constants(layer.tensor)), "*DENSITY", f"{layer.density:.9g}",
                f"*SOLID SECTION, ELSET={name}, MATERIAL={name}, ORIENTATION=CYL"]
    # the plane: one hexahedron under the contact zone, top face (face 2) at y0
    r_out = model.section.outer_radius
    y0 = -(r_out + job.gap)
    xs, zs = (-0.02, 0.6 * r_out), (-0.02, model.section.section_width)
    slab = []
    for y in (y0 - 0.05, y0):
        slab += [(xs[0], y, zs[0]), (xs[0], y, zs[1]), (xs[1], y, zs[1]), (xs[1], y, zs[0])]
    slab_ids = np.arange(n_nodes + 1, n_nodes + 9)
    out.append("*NODE")
    out += [f"{n}, {x:.9g}, {y:.9g}, {z:.9g}" for n, (x, y, z) in zip(slab_ids, slab)]
    n_el = len(qm.elements)
    out += ["*ELEMENT, TYPE=C3D8, ELSET=E_PLANE", f"{n_el + 1}, " + ", ".join(str(n) for n in slab_ids)]
    out += ["*MATERIAL, NAME=STEEL", "*ELASTIC", "2.1e11, 0.3", "*DENSITY", "7800.",
            "*SOLID SECTION, ELSET=E_PLANE, MATERIAL=STEEL", "*NSET, NSET=PLANE", _id_lines(slab_ids)]
    # node sets
    i_n, j_n, k_n = qm.node_ijk.T
    clamped = sm.clamped[i_n + mid, j_n]
    out += ["*NSET, NSET=FIXED", _id_lines(np.flatnonzero(clamped) + 1)]
    out += ["*NSET, NSET=SYMZ", _id_lines(np.flatnonzero((i_n == 0) & ~clamped) + 1)]
    out += ["*NSET, NSET=SYMX", _id_lines(np.flatnonzero(((k_n == 0) | (k_n == len(qm.thetas) - 1)) & ~clamped) + 1)]
    tread = (j_n == qm.n_levels - 1) & (k_n <= job.n_contact + 2) & ~clamped
    out += ["*NSET, NSET=TREAD", _id_lines(np.flatnonzero(tread) + 1)]
    bottom = int(np.flatnonzero((i_n == 0) & (j_n == qm.n_levels - 1) & (k_n == 0))[0]) + 1
    out += ["*NSET, NSET=BOTTOM", str(bottom)]
    out += ["*SURFACE, NAME=S_TREAD, TYPE=NODE", "TREAD", "*SURFACE, NAME=S_PLANE, TYPE=ELEMENT", f"{n_el + 1}, S2",
            "*CONTACT PAIR, INTERACTION=SI, TYPE=NODE TO SURFACE", "S_TREAD, S_PLANE",
            "*SURFACE INTERACTION, NAME=SI", "*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR",
            f"{job.penalty:.6g}, 1e-3, 1e-3"]
    out += ["*BOUNDARY", "FIXED, 1, 3", "SYMZ, 3, 3", "SYMX, 1, 1", "PLANE, 1, 3"]
    out += ["*STEP, NLGEOM, INC=200", "*STATIC", "0.125, 1.0, 1e-6, 0.5",
            "*DLOAD", f"E_INNER, P1, {job.pressure:.9g}", "*NODE PRINT, NSET=BOTTOM", "U", "*END STEP"]
    dt = 1.0 / job.increments
    out += ["*STEP, NLGEOM, INC=1000", "*STATIC", f"{dt:.6g}, 1.0, {dt * 1e-4:.6g}, {dt:.6g}",
            "*BOUNDARY", f"PLANE, 2, 2, {job.travel + job.gap:.9g}",
            "*NODE PRINT, NSET=PLANE, TOTALS=ONLY", "RF", "*NODE PRINT, NSET=BOTTOM", "U",
            "*CONTACT PRINT", "CSTR", "*END STEP"]
    return "\n".join(out) + "\n"


@dataclass(frozen=True)
class FootprintResult:
    """Load [N], deflection [m] and contact area [m²] of the whole tyre at each converged increment."""

    pressure: float
    load: np.ndarray
    deflection: np.ndarray
    contact_area: np.ndarray
    inflated_growth: float  #: radial growth of the tread centre by inflation [m]
    run_dir: str
    wall_time: float  #: [s] (nan when ccx stopped early, 0 when a kept run was read)
    complete: bool = True  #: False: ccx stopped before the full travel (contact divergence); the increments
    #: that converged are kept

    def deflection_at(self, load: float) -> float:
        """Deflection [m] at ``load`` [N], interpolated (raises if outside the computed range)."""
        if not (self.load.min() <= load <= self.load.max()):
            raise ParameterError("load", load, f"within the computed {self.load.min():g}..{self.load.max():g} N")
        return float(np.interp(load, self.load, self.deflection))


_TIME = re.compile(r"time\s+([-+]?\d*\.\d+E[-+]\d+)")


def _dat_blocks(text: str) -> list[tuple[str, float, list[list[float]]]]:
    blocks, cur = [], None
    for line in text.splitlines():
        s = line.strip()
        if not s:
            continue
        m = _TIME.search(s)
        if m and ("for set" in s or "contact" in s):
            cur = (s.split("(")[0].strip(), float(m.group(1)), [])
            blocks.append(cur)
            continue
        if cur is not None:
            try:
                cur[2].append([float(v) for v in s.split()])
            except ValueError:
                cur = None
    return blocks


def _tread_node_areas(job: FootprintJob) -> tuple[np.ndarray, np.ndarray]:
    """Tributary area [m²] of each outer-surface node of the quarter mesh (a quarter of each face per node)."""
    qm, _, _ = quarter_mesh(job)
    top = qm.elem_ij[:, 1] == qm.n_levels - 2
    faces = qm.elements[top][:, 4:] - 1
    x = qm.coords[faces]
    area = 0.5 * np.linalg.norm(np.cross(x[:, 2] - x[:, 0], x[:, 3] - x[:, 1]), axis=1)
    node_area = np.zeros(len(qm.coords))
    for k in range(4):
        np.add.at(node_area, faces[:, k], area / 4)
    return node_area, qm.node_ijk


def run_footprint(job: FootprintJob, folder: str, timeout: float = 1800.0, allow_partial: bool = False,
                  reuse: bool = False) -> FootprintResult:
    """Run one :class:`FootprintJob` in ``folder`` (pure function of its inputs: pool-safe).

    ``allow_partial``: when ccx stops before the full travel (contact divergence), return the converged
    increments with ``complete=False`` instead of raising.  ``reuse``: read a previous run's ``footprint.dat`` in
    ``folder`` if it was made from the same deck, instead of running ccx again.
    """
    deck = footprint_deck(job)
    folder_path = Path(folder)
    dat = folder_path / "footprint.dat"
    inp = folder_path / "footprint.inp"
    if reuse and dat.exists() and inp.exists() and inp.read_text() == deck:
        log = (folder_path / "ccx.log").read_text(errors="replace") if (folder_path / "ccx.log").exists() else ""
        complete = "Job finished" in log and "*ERROR" not in log
        if not complete and not allow_partial:
            raise ConvergenceError(f"the footprint run kept in {folder} did not finish (see ccx.log)")
        return footprint_result(job, folder_path, 0.0, complete)
    try:
        run = run_ccx(deck, folder, job="footprint", timeout=timeout)
    except ConvergenceError:
        if not allow_partial or not dat.exists():
            raise
        return footprint_result(job, folder_path, float("nan"), complete=False)
    return footprint_result(job, folder_path, run.wall_time, complete=True)


def footprint_result(job: FootprintJob, folder: Path, wall_time: float, complete: bool = True) -> FootprintResult:
    """Read the load, deflection and contact-area history of a footprint run in ``folder``."""
    text = (folder / "footprint.dat").read_text(errors="replace")
    blocks = _dat_blocks(text)
    disp = [b for b in blocks if b[0].startswith("displacements")]
    forces = [b for b in blocks if b[0].startswith("total force")]
    contact = [b for b in blocks if "contact" in b[0]]
    if not disp or not forces:
        raise ConvergenceError(f"footprint run in {folder} gave no load steps (see ccx.log)")
    # end of inflation: the last BOTTOM displacement of step 1 (ccx prints total time: step 2 runs from 1 to 2)
    inflated = [b for b in disp if b[1] <= 1.0 + 1e-9]
    u_inflated = inflated[-1][2][0][2] if inflated else 0.0  # u_y of the contact-centre tread node (y < 0 there)
    growth = -u_inflated
    node_area, _ = _tread_node_areas(job)
    disp_by_time = {t: rows for _, t, rows in disp}
    contact_by_time = {t: rows for _, t, rows in contact}
    load, deflection, area = [0.0], [0.0], [0.0]
    for _, t, rows in forces:
        if t <= 1.0 + 1e-9 or t not in disp_by_time:
            continue
        load.append(4.0 * abs(rows[0][1]))
        deflection.append(disp_by_time[t][0][2] - u_inflated)
        in_contact = [int(r[0]) for r in contact_by_time.get(t, []) if len(r) >= 2 and r[1] > 0]
        area.append(4.0 * float(node_area[np.array(in_contact, dtype=int) - 1].sum()) if in_contact else 0.0)
    load, deflection, area = np.array(load), np.array(deflection), np.array(area)
    if len(load) < 3:
        raise ConvergenceError(f"footprint run in {folder} gave fewer than two load points (see ccx.log)")
    keep = np.r_[True, load[1:] > 1e-6 * load.max()]
    return FootprintResult(pressure=job.pressure, load=load[keep], deflection=np.clip(deflection[keep], 0, None),
                           contact_area=area[keep], inflated_growth=growth, run_dir=str(folder),
                           wall_time=wall_time, complete=complete)


# ---- vertical stiffness table for the semi-analytical pneumatic tyre -------------------------------------------

#: the package's P235/75R17 table, read by terramech.wheel.tyre_tables (the wheel model reads data, not FE code)
DATA_FILE = Path(__file__).resolve().parents[2] / "wheel" / "data" / "p235_75r17_cz.csv"
#: columns of the table (terramech.wheel.tyre_tables.COLUMNS; repeated here so that fe needs no wheel import)
TABLE_COLUMNS = ("tyre", "pressure_Pa", "load_N", "deflection_m", "cz_N_per_m", "source")


def write_stiffness_table(results: list[FootprintResult], path: Path | str,
                          loads: np.ndarray = np.arange(500.0, 7001.0, 500.0), source: str = "",
                          tyre: str = "P235/75R17") -> None:
    """Write deflection and secant Cz = W/δ on a common load grid for each pressure, one row per (pressure, load),
    in the format :func:`terramech.wheel.tyre_tables.read_stiffness_table` reads (``source`` goes in every row)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        fh.write("# Secant vertical stiffness Cz = W/deflection of the FE tyre on a rigid plane (thesis §5.2.1), read "
                 "by terramech.wheel.tyre_tables; written by `terramech fe tyre footprint --data-out`.\n")
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(TABLE_COLUMNS)
        for res in sorted(results, key=lambda r: r.pressure):
            for load in loads:
                if res.load.max() >= load:
                    d = res.deflection_at(float(load))
                    w.writerow([tyre, f"{res.pressure:.6g}", f"{load:.6g}", f"{d:.6e}", f"{load / d:.6e}", source])
