"""Parametric tyre cross-section and a thin cyclic-symmetry sector mesh (design note "Tyre cases"; thesis §4.2).

The section is built around the carcass line (the mid-surface that carries the radial ply), a smooth curve from
bead to bead through points set by the tyre's standard dimensions and the node coordinates of thesis appendix B1
(P235/75R17: carcass from (0.3635, 0) m to (0.2625, ±0.1024) m, belt edges near (0.355, ±0.080) m, rim seat near
(0.2219, ±0.087) m, outer radius 0.381 m).  The wall is the carcass line offset inward by the inner-rubber
thickness and outward by the tread/sidewall thickness, both smooth functions of the position along the line
(thesis Fig 4.2 is missing from the text: the thicknesses are typical values for a light-truck radial, checked
against the thesis's rotary inertia 1.94 kg m², thesis §5.1).

Through the thickness the mesh has fixed rows: the inner rubber, the carcass host row (the row that carries the
homogenised carcass cords), the belt host row (carries both belts, only between the belt edges) and the tread
rows.  Coordinates: ``r`` radial, ``z`` axial (along the axle, 0 on the centre plane), ``theta`` circumferential;
the 3D mesh has x = r cos(theta), y = r sin(theta), z.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline

from ...errors import ParameterError, check_range

#: row kinds through the thickness, from the inside out
ROW_INNER, ROW_CARCASS, ROW_BELT, ROW_TREAD = "inner", "carcass", "belt", "tread"


@dataclass(frozen=True)
class TyreSection:
    """Dimensions of a radial tyre's cross-section [m] (defaults: P235/75R17 of thesis ch. 4, appendix B1).

    Attributes
    ----------
    outer_radius : float
        Undeformed outer radius on the centre plane [m] (thesis §5.2: 0.381 m).
    section_width : float
        Nominal section width [m] (235 mm).
    bead_radius : float
        Radius of the carcass line's end at the bead [m] (above the rim seat, appendix B1 seat r = 0.2219 m).
    bead_half_width : float
        Axial position of the carcass line's end at the bead [m].
    crown_radius : float
        Carcass line radius on the centre plane [m] (appendix B1: 0.3635 m).
    belt_half_width : float
        Half width of the belts [m] (appendix B1: belt edges near z = ±0.080 m).
    belt_edge_radius : float
        Carcass line radius below the belt edge [m].
    lower_sidewall_point : tuple of float
        (r, z) of the carcass line on the lower sidewall [m] (appendix B1: (0.2625, 0.1024)).
    max_width_radius : float
        Radius of the widest point of the section [m].
    carcass_end_radius : float or None
        Radius [m] where the carcass cords end on the lower sidewall (design note and thesis appendix B1: the
        carcass membrane runs from (0.3635, 0) to (0.2625, ±0.1024) m; below it the section is rubber and the
        bead).  None: cords down to the bead.
    turnup_radius : float or None
        Radius [m] where the carcass turn-up ends (None: no turn-up).  Thesis §4.2: the carcass "covers the side
        walls and surrounds the bead", i.e. the ply wraps round the bead core and runs back up the outside of
        the lower sidewall (the turn-up), as in every radial tyre; its end height is not given (Fig 4.2
        missing).  Default 0.29 m, 43 % of the section height (0.381 − 0.2219 m) above the rim seat, a
        "high turn-up" of light-truck construction (see docs/fe_tyre/RESULTS.md, "Section geometry").  The
        turn-up's cords (the carcass's area, spacing and material, radial) are hosted by the row outside the
        carcass row (the belt host row, which carries no belt below the belt edges), so the two plies and the
        rubber between them make the lower sidewall a sandwich: stiff in meridional bending (the [0,0] lateral
        mode), no stiffer in in-plane shear (the torsional mode; radial cords add no shear stiffness).
    bead_clamp_radius : float
        Radius below which the bead region is held rigidly [m]: the steel bead core (thesis appendix B1: a bead
        element of steel, E = 210 GPa) and the rim seat and flange (17 in rim, flange 17.5 mm high).
    tread_thickness : float
        Rubber over the carcass line on the centre plane [m] (outer radius − crown radius by default).
    sidewall_thickness : float
        Total wall thickness in the sidewall [m] (6 mm: the sidewall gauge of a P-metric radial at its widest
        point; 7.5 mm before 2026-12-14, which with the turn-up left the torsional [0,0] mode 5-7 % high at the
        identification's optimum, docs/fe_tyre/RESULTS.md "Section geometry").
    bead_thickness : float
        Total wall thickness at the bead [m].
    inner_thickness : float
        Rubber inside the carcass line in the crown (inner liner and ply skim) [m].
    carcass_row_thickness : float
        Thickness of the row hosting the carcass cords [m].
    belt_row_top : float
        Offset above the carcass line of the top of the belt host row in the crown [m] (belts at 3.0 and 4.5 mm,
        appendix B1).
    """

    outer_radius: float = 0.381
    section_width: float = 0.235
    bead_radius: float = 0.2290
    bead_half_width: float = 0.0935
    crown_radius: float = 0.3635
    belt_half_width: float = 0.080
    belt_edge_radius: float = 0.3525
    lower_sidewall_point: tuple[float, float] = (0.2625, 0.1024)
    max_width_radius: float = 0.300
    bead_clamp_radius: float = 0.2336
    carcass_end_radius: float | None = None
    turnup_radius: float | None = 0.29
    tread_thickness: float | None = None
    sidewall_thickness: float = 0.006
    bead_thickness: float = 0.016
    inner_thickness: float = 0.0025
    carcass_row_thickness: float = 0.0015
    belt_row_top: float = 0.0060

    def __post_init__(self) -> None:
        ctx = "TyreSection"
        for name in ("outer_radius", "section_width", "bead_radius", "bead_half_width", "crown_radius",
                     "belt_half_width", "belt_edge_radius", "max_width_radius", "bead_clamp_radius",
                     "sidewall_thickness", "bead_thickness", "inner_thickness", "carcass_row_thickness",
                     "belt_row_top"):
            check_range(name, getattr(self, name), 0.0, low_inclusive=False, unit="m", context=ctx)
        if not self.bead_radius < self.max_width_radius < self.belt_edge_radius < self.crown_radius < self.outer_radius:
            raise ParameterError("radii", (self.bead_radius, self.max_width_radius, self.belt_edge_radius,
                                           self.crown_radius, self.outer_radius),
                                 "bead < max width < belt edge < crown < outer radius", ctx)
        if self.turnup_radius is not None:
            if self.carcass_end_radius is not None:
                raise ParameterError("turnup_radius", self.turnup_radius,
                                     "None when carcass_end_radius is set (a carcass ending on the sidewall has "
                                     "no turn-up round the bead)", ctx)
            if not self.bead_radius < self.turnup_radius < self.belt_edge_radius:
                raise ParameterError("turnup_radius", self.turnup_radius,
                                     f"between the bead radius {self.bead_radius:g} m and the belt-edge radius "
                                     f"{self.belt_edge_radius:g} m", ctx)
        if self.carcass_row_thickness / 2 >= self.inner_thickness:
            raise ParameterError("carcass_row_thickness", self.carcass_row_thickness,
                                 f"< 2 × inner_thickness = {2 * self.inner_thickness:g} m", ctx)
        if self.tread_over_carcass <= self.belt_row_top:
            raise ParameterError("belt_row_top", self.belt_row_top,
                                 f"< tread thickness {self.tread_over_carcass:g} m", ctx)

    @property
    def tread_over_carcass(self) -> float:
        """Rubber thickness over the carcass line on the centre plane [m]."""
        return self.tread_thickness if self.tread_thickness is not None else self.outer_radius - self.crown_radius

    def carcass_control_points(self) -> np.ndarray:
        """Control points (r, z) [m] of the carcass line from the bead at −z to the bead at +z, shape (n, 2)."""
        half_width = self.section_width / 2 - self.sidewall_thickness / 2
        r_low, z_low = self.lower_sidewall_point
        shoulder_r = 0.5 * (self.belt_edge_radius + self.max_width_radius) + 0.25 * (
            self.belt_edge_radius - self.max_width_radius)
        half = [
            (self.crown_radius, 0.0),
            (0.5 * (self.crown_radius + self.belt_edge_radius) + 0.25 * (self.crown_radius - self.belt_edge_radius),
             0.55 * self.belt_half_width),
            (self.belt_edge_radius, self.belt_half_width),
            (shoulder_r, 0.5 * (self.belt_half_width + half_width) + 0.3 * (half_width - self.belt_half_width)),
            (self.max_width_radius, half_width),
            (r_low, z_low),
            (self.bead_radius, self.bead_half_width),
        ]
        right = np.array(half)
        left = right[:0:-1] * np.array([1.0, -1.0])
        return np.vstack([left, right])


@dataclass(frozen=True)
class SectionLine:
    """The carcass line sampled at mesh stations, with its unit normal (pointing out of the tyre)."""

    s: np.ndarray  #: arc length from the −z bead [m]
    u: np.ndarray  #: |position| along the half line, 0 on the centre plane, 1 at the bead [-]
    r: np.ndarray  #: radius [m]
    z: np.ndarray  #: axial position [m]
    tangent: np.ndarray  #: unit tangent (dr, dz) along increasing s, shape (n, 2)
    normal: np.ndarray  #: unit outward normal (dr, dz), shape (n, 2)


def carcass_line(section: TyreSection, n_elements: int, grading: float = 1.0,
                 align_zones: bool = False) -> SectionLine:
    """Sample the carcass line at ``n_elements + 1`` stations from bead to bead.

    Parameters
    ----------
    section : TyreSection
    n_elements : int
        Number of meridional elements (even, so that a node lies on the centre plane).
    grading : float
        >1 puts stations closer in the crown (the arc-length parameter is warped symmetrically).
    align_zones : bool
        Put stations exactly at the belt edges, the carcass end or turn-up end and the bead-clamp radius, with
        uniform spacing inside each zone (elements shared in proportion to the zones' lengths): refinement then
        keeps the belt width, the turn-up height and the clamped length fixed (ignores ``grading``).
    """
    if n_elements < 8 or n_elements % 2:
        raise ParameterError("n_meridional", n_elements, "an even integer >= 8")
    pts = section.carcass_control_points()
    chord = np.r_[0.0, np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]
    spline = CubicSpline(chord, pts, bc_type="natural")
    fine = np.linspace(0.0, chord[-1], 4001)
    d = spline(fine, 1)
    arc = np.r_[0.0, np.cumsum(0.5 * (np.hypot(*d[1:].T) + np.hypot(*d[:-1].T)) * np.diff(fine))]
    total = arc[-1]
    if align_zones:
        half_s = _zone_stations(section, spline, fine, arc, n_elements // 2)
        s = np.r_[total / 2 - half_s[:0:-1], total / 2 + half_s]
    else:
        xi = np.linspace(-1.0, 1.0, n_elements + 1)
        warped = np.sign(xi) * np.abs(xi) ** grading
        s = 0.5 * (warped + 1.0) * total
    t_param = np.interp(s, arc, fine)
    rz = spline(t_param)
    d1 = spline(t_param, 1)
    tangent = d1 / np.hypot(*d1.T)[:, None]
    # s runs from −z to +z; outward normal: rotate the tangent (dr, dz) by −90° in the (r, z) plane → (dz, −dr)
    normal = np.column_stack([tangent[:, 1], -tangent[:, 0]])
    u = np.abs(s - total / 2) / (total / 2)
    return SectionLine(s=s, u=u, r=rz[:, 0], z=rz[:, 1], tangent=tangent, normal=normal)


def _zone_stations(section: TyreSection, spline: CubicSpline, fine: np.ndarray, arc: np.ndarray,
                   n_half: int) -> np.ndarray:
    """Arc lengths from the centre plane of the stations of the +z half: zones centre–belt edge, belt edge–(turn-up
    end)–(carcass end)–clamp radius, clamp radius–bead, each uniformly divided (at least one element each)."""
    total = arc[-1]
    rz = spline(fine)
    right = fine >= fine[len(fine) // 2]
    s_right = arc[right] - total / 2
    z_right, r_right = rz[right, 1], rz[right, 0]
    s_belt = float(np.interp(section.belt_half_width, z_right[: np.argmax(z_right) + 1],
                             s_right[: np.argmax(z_right) + 1]))
    lower = s_right > s_belt
    at_radius = lambda r: float(np.interp(r, r_right[lower][::-1], s_right[lower][::-1]))  # noqa: E731
    marks = [s_belt]
    for radius in (section.turnup_radius, section.carcass_end_radius):
        if radius is not None:
            marks.append(at_radius(radius))
    marks.append(at_radius(section.bead_clamp_radius))
    edges = np.r_[0.0, sorted(marks), total / 2]
    lengths = np.diff(edges)
    counts = np.maximum(1, np.round(n_half * lengths / lengths.sum()).astype(int))
    widest = int(np.argmax(lengths[1:])) + 1  # the longest sidewall zone takes up the rounding
    counts[widest] = n_half - (counts.sum() - counts[widest])
    if counts[widest] < 1:
        raise ParameterError("n_meridional", 2 * n_half, "more elements: every zone needs at least one")
    parts = [np.linspace(edges[k], edges[k + 1], counts[k] + 1)[(1 if k else 0):] for k in range(len(lengths))]
    return np.concatenate(parts)


def _smooth_step(u: np.ndarray, u0: float, u1: float) -> np.ndarray:
    x = np.clip((u - u0) / (u1 - u0), 0.0, 1.0)
    return x * x * (3 - 2 * x)


def wall_offsets(section: TyreSection, line: SectionLine) -> tuple[np.ndarray, np.ndarray]:
    """Inner and outer wall offsets from the carcass line [m] at each station (both positive).

    Crown (belt) zone: inner = ``inner_thickness``, outer = tread thickness (the tread surface follows the belt).
    Shoulder: a smooth step down to the sidewall, where the wall is ``sidewall_thickness`` split 1:2 in/out;
    bead: a smooth step up to ``bead_thickness`` split evenly.
    """
    u_belt = _u_at_z(line, section.belt_half_width)
    u_shoulder = min(u_belt + 0.16, 0.6)
    side_in, side_out = section.sidewall_thickness / 3, 2 * section.sidewall_thickness / 3
    side_in = max(side_in, 0.6 * section.carcass_row_thickness)
    step_sh = _smooth_step(line.u, u_belt - 0.04, u_shoulder)
    step_bead = _smooth_step(line.u, 0.72, 0.97)
    t_in = section.inner_thickness + (side_in - section.inner_thickness) * step_sh
    t_out = section.tread_over_carcass + (side_out - section.tread_over_carcass) * step_sh
    t_in = t_in + (section.bead_thickness / 2 - t_in) * step_bead
    t_out = t_out + (section.bead_thickness / 2 - t_out) * step_bead
    return t_in, t_out


def _u_at_z(line: SectionLine, z: float) -> float:
    half = line.z >= 0
    return float(np.interp(z, line.z[half], line.u[half]))


@dataclass(frozen=True)
class MeshSpec:
    """Mesh density of the tyre sector.

    Attributes
    ----------
    n_meridional : int
        Elements along the carcass line from bead to bead (even).
    n_tread : int
        Element rows in the tread above the belt host row.
    sector_angle : float
        Angle of the thin sector [rad] (cyclic symmetry; 2.5° in the design-note check).
    grading : float
        Crown grading of the meridional stations (1 = uniform in arc length).
    align_zones : bool
        Stations at the belt edges and the bead-clamp radius, so that refinement keeps both fixed.
    """

    n_meridional: int = 48
    n_tread: int = 2
    sector_angle: float = float(np.radians(2.0))
    grading: float = 1.0
    align_zones: bool = True  #: stations at the belt edges and the clamp radius (see carcass_line)

    def __post_init__(self) -> None:
        if self.n_meridional < 8 or self.n_meridional % 2:
            raise ParameterError("n_meridional", self.n_meridional, "an even integer >= 8", "MeshSpec")
        if self.n_tread < 1:
            raise ParameterError("n_tread", self.n_tread, "an integer >= 1", "MeshSpec")
        check_range("sector_angle", self.sector_angle, 0.0, np.radians(30.0), low_inclusive=False,
                    high_inclusive=True, unit="rad", context="MeshSpec")


@dataclass(frozen=True)
class SectionMesh:
    """The 2D structured mesh of the cross-section (quadrilaterals in the (r, z) plane).

    ``nodes_rz[i, j]`` is station ``i`` along the carcass line, level ``j`` through the thickness (0 = inner
    surface).  Element ``(i, j)`` spans stations i..i+1 and levels j..j+1; ``row_kind[j]`` says what it hosts.
    """

    nodes_rz: np.ndarray  #: (n_stations, n_levels, 2) [m]
    row_kind: tuple[str, ...]  #: kind of each element row
    line: SectionLine
    in_belt: np.ndarray  #: (n_stations − 1,) bool: element column lies between the belt edges
    in_carcass: np.ndarray  #: (n_stations − 1,) bool: element column carries carcass cords
    clamped: np.ndarray  #: (n_stations, n_levels) bool: node held by the rim
    meridian: np.ndarray  #: (n_stations − 1, 2) unit meridional tangent (dr, dz) at element-column centres
    #: (n_stations − 1,) bool: element column carries the carcass turn-up in its belt host row (None: nowhere)
    in_turnup: np.ndarray | None = None


def section_mesh(section: TyreSection, mesh: MeshSpec = MeshSpec()) -> SectionMesh:
    """Mesh the cross-section (structured quads following the carcass line); see the module docstring."""
    line = carcass_line(section, mesh.n_meridional, mesh.grading, mesh.align_zones)
    t_in, t_out = wall_offsets(section, line)
    hc = section.carcass_row_thickness / 2
    # level offsets from the carcass line, per station
    belt_frac = (section.belt_row_top - hc) / (section.tread_over_carcass - hc)
    outer_levels = [hc + (t_out - hc) * belt_frac]
    for k in range(1, mesh.n_tread + 1):
        outer_levels.append(outer_levels[0] + (t_out - outer_levels[0]) * k / mesh.n_tread)
    offsets = np.column_stack([-t_in, -hc * np.ones_like(t_in), hc * np.ones_like(t_in), *outer_levels])
    rz = np.stack([line.r, line.z], axis=1)
    nodes = rz[:, None, :] + offsets[:, :, None] * line.normal[:, None, :]
    rows = (ROW_INNER, ROW_CARCASS, ROW_BELT) + (ROW_TREAD,) * mesh.n_tread
    zc = 0.5 * (line.z[1:] + line.z[:-1])
    in_belt = np.abs(zc) < section.belt_half_width
    uc, rc = 0.5 * (line.u[1:] + line.u[:-1]), 0.5 * (line.r[1:] + line.r[:-1])
    in_carcass = np.ones(len(zc), dtype=bool)
    if section.carcass_end_radius is not None:
        in_carcass = (uc < 0.5) | (rc > section.carcass_end_radius)
    in_turnup = np.zeros(len(zc), dtype=bool)
    if section.turnup_radius is not None:
        in_turnup = (uc > 0.5) & (rc < section.turnup_radius) & ~in_belt
    # rim and bead core: the end line at each bead and every bead-region node below the clamp radius
    clamped = np.zeros(nodes.shape[:2], dtype=bool)
    clamped[0, :] = clamped[-1, :] = True
    if mesh.align_zones:  # whole stations whose carcass point is at or below the clamp radius
        clamped |= ((line.u > 0.8) & (line.r <= section.bead_clamp_radius + 1e-9))[:, None]
    else:
        clamped |= (line.u > 0.8)[:, None] & (nodes[..., 0] <= section.bead_clamp_radius)
    mer = 0.5 * (line.tangent[1:] + line.tangent[:-1])
    mer /= np.hypot(*mer.T)[:, None]
    _check_positive_areas(nodes)
    return SectionMesh(nodes_rz=nodes, row_kind=rows, line=line, in_belt=in_belt, in_carcass=in_carcass,
                       clamped=clamped, meridian=mer, in_turnup=in_turnup)


def _quad_areas(nodes: np.ndarray) -> np.ndarray:
    a, b = nodes[:-1, :-1], nodes[1:, :-1]
    c, d = nodes[1:, 1:], nodes[:-1, 1:]
    cross = lambda p, q: p[..., 0] * q[..., 1] - p[..., 1] * q[..., 0]  # noqa: E731
    return 0.5 * (cross(a, b) + cross(b, c) + cross(c, d) + cross(d, a))


def _check_positive_areas(nodes: np.ndarray) -> None:
    area = _quad_areas(nodes)
    if not (np.all(area > 0) or np.all(area < 0)):
        raise ParameterError("section geometry", "folded mesh",
                             "thicknesses small enough for the carcass line's curvature (a quad turned inside out)")


def element_areas_rz(sm: SectionMesh) -> np.ndarray:
    """Areas [m²] of the section's quads, shape (n_stations − 1, n_levels − 1)."""
    return np.abs(_quad_areas(sm.nodes_rz))


def element_centroids_rz(sm: SectionMesh) -> np.ndarray:
    """Centroids (r, z) [m] of the section's quads (vertex mean), shape (n_stations − 1, n_levels − 1, 2)."""
    n = sm.nodes_rz
    return 0.25 * (n[:-1, :-1] + n[1:, :-1] + n[1:, 1:] + n[:-1, 1:])


def row_thickness(sm: SectionMesh) -> np.ndarray:
    """Thickness [m] of each element (mean of its two through-thickness edges), shape (n_el_s, n_rows)."""
    edge = np.hypot(*(sm.nodes_rz[:, 1:] - sm.nodes_rz[:, :-1]).transpose(2, 0, 1))
    return 0.5 * (edge[1:] + edge[:-1])


@dataclass(frozen=True)
class SectorMesh:
    """A 3D sector: one element through the sector angle, C3D8-type hexahedra.

    Node numbers are 1-based; ``node_id(i, j, k)`` with station i, level j, face k (0: theta = 0, 1: theta =
    sector angle).  ``elements`` rows hold 8 node ids ordered so that face 1 (nodes 1–4) is the inner surface
    with its outward normal into the cavity, face 6 (4-8-5-1) is theta = 0 and face 4 (2-6-7-3) theta = angle.
    """

    section: SectionMesh
    angle: float  #: sector angle [rad]
    coords: np.ndarray  #: (n_nodes, 3) x, y, z [m]
    elements: np.ndarray  #: (n_el, 8) node ids
    elem_ij: np.ndarray  #: (n_el, 2) station and row of each element
    n_levels: int = field(repr=False, default=0)

    def node_id(self, i: np.ndarray | int, j: np.ndarray | int, k: np.ndarray | int) -> np.ndarray:
        """1-based node number of station i, level j on face k."""
        return 1 + (np.asarray(i) * self.n_levels + np.asarray(j)) * 2 + np.asarray(k)


def sector_mesh(sm: SectionMesh, angle: float) -> SectorMesh:
    """Sweep the section mesh through ``angle`` [rad] (one element) into a 3D sector of hexahedra."""
    ns, nl, _ = sm.nodes_rz.shape
    r = sm.nodes_rz[..., 0]
    z = sm.nodes_rz[..., 1]
    coords = np.empty((ns, nl, 2, 3))
    for k, th in enumerate((0.0, angle)):
        coords[:, :, k, 0] = r * np.cos(th)
        coords[:, :, k, 1] = r * np.sin(th)
        coords[:, :, k, 2] = z
    ii, jj = np.meshgrid(np.arange(ns - 1), np.arange(nl - 1), indexing="ij")
    ii, jj = ii.ravel(), jj.ravel()
    mesh = SectorMesh(section=sm, angle=angle, coords=coords.reshape(-1, 3), elements=np.empty((0, 8), int),
                      elem_ij=np.column_stack([ii, jj]), n_levels=nl)
    nid = mesh.node_id
    # bottom (inner, level j): (i,θ0) (i,θ1) (i+1,θ1) (i+1,θ0); top: the same at level j+1
    elements = np.column_stack([
        nid(ii, jj, 0), nid(ii, jj, 1), nid(ii + 1, jj, 1), nid(ii + 1, jj, 0),
        nid(ii, jj + 1, 0), nid(ii, jj + 1, 1), nid(ii + 1, jj + 1, 1), nid(ii + 1, jj + 1, 0),
    ])
    return SectorMesh(section=sm, angle=angle, coords=mesh.coords, elements=elements, elem_ij=mesh.elem_ij,
                      n_levels=nl)
