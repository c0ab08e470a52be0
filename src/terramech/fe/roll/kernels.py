"""The explicit MPM time step (MUSL) and the particle–rigid-body contact, compiled with numba or in NumPy.

One time step (modified update-stress-last, MUSL; Sulsky, Zhou & Schreyer 1995; Nairn 2003):

1. particle → grid: nodal mass, momentum and force ``f_i = Σp [−V_p σ_p·∇N_ip + N_ip (W_p g + f_p^c)]``,
   where ``W_p`` is the particle's weight mass (true density) and ``f_p^c`` its contact force;
2. grid update: local non-viscous damping ``f_i ← f_i − α |f_i| sign(v_i)`` (Cundall 1987; it vanishes in
   static equilibrium and in steady flow, unlike mass-proportional damping, so it does not bias a quasi-static
   result), momentum ``p_i += Δt f_i``, boundary conditions (fixed velocity components set to zero);
3. grid → particle: FLIP velocity ``v_p += Δt Σ N a_i`` blended with PIC ``Σ N v_i`` (weight ``flip``), or,
   with ``apic`` (affine PIC, Jiang et al. 2015), ``v_p = Σ N v_i`` and the particle's affine velocity matrix
   ``C_p = (4/h²) Σ N v_i ⊗ (x_i − x_p)`` (``4/h²`` = D_p⁻¹ of quadratic B-splines), which the particle →
   grid transfers carry as ``m_p N (v_p + C_p (x_i − x_p))``; position ``x_p += Δt Σ N v_i``;
4. MUSL re-map of the new particle momentum to the grid, the boundary conditions again, and the velocity
   gradient ``L_p = Σ v_i ⊗ ∇N_ip`` from it; strain increment ``Δε = sym(L)Δt`` whose in-plane volumetric part
   ``tr L_p`` is replaced, by ``smooth``, with a smoothed ``ε̄v_p`` (a B-bar device against the locking of
   isochoric plastic flow; ``Δεxx``, ``Δεyy`` each get ``(ε̄v − tr L)Δt/2``, ``Δεzz`` stays 0):
   ``SMOOTH_BLOCK_ELASTIC`` (the default) the particle's own plastic volumetric strain rate ``evp`` (from its
   last return mapping: ``ε̄v − Δtr σ/(3KΔt)``, i.e. one step lagged) plus the volume-weighted mean of
   ``tr L − evp`` over the particles in the same 2 × 2-cell block — one *elastic* dilatation (pressure rate)
   per four velocity nodes, like the P0 pressure of mixed elements, while plastic dilation stays where the soil
   yields; ``SMOOTH_BLOCK`` the volume-weighted mean of the total ``tr L`` over the block (the same for ψ = 0
   flow; with dilation it hands a yielding particle's dilation to the elastic particles of its block, which
   lose confinement — a ψ = 10° rolling run heaved without bound),
   ``SMOOTH_BLOCK_ELASTIC_APEX`` block-elastic except for a particle whose stress is on the tension apex
   (:func:`_at_apex`: its last return mapping put it there, the same one-step lag as ``evp``): it takes its own
   ``tr L`` and stays out of its block's elastic mean (at the apex the stress does not change, so the particle
   has no elastic rate to share; in block-elastic its ``evp = ε̄v`` makes ``tr L − evp`` a spurious elastic
   rate and its next ``ε̄v`` the block's mean plus its own previous rate, so an apex particle can take up the
   dilatation of its whole block — roll8, docs/fe_roll.md "Block-elastic at the apex"),
   ``SMOOTH_CELL`` the same per cell, ``SMOOTH_NODAL`` the B-spline projection
   ``ε̄v_p = Σi N_ip (Σq N_iq V_q tr L_q)/(Σq N_iq V_q)`` (Mast et al. 2012; as many dilatations as velocity nodes,
   and it still locks: Prandtl +9 % at 10 cells against +4 % for the block); then the Jaumann rotation
   of the stress ``σ += (Wσ − σW)Δt`` with ``W = skew(L)``, the material update
   (:func:`material.stress_update`; its plastic multiplier is added to ``dgam``) and the volume update
   ``V_p *= 1 + ε̄v Δt``.

Shape functions: uniform quadratic B-splines on a regular grid (Steffen, Kirby & Berzins 2008), which avoid the
cell-crossing noise of linear MPM.  Node ``(i, j)`` sits at ``origin + (i, j)·h`` and has flat index ``i·nny + j``.

Both back-ends run the same floating-point operations in the same order (NumPy's ``np.add.at`` accumulates
sequentially in index order, like the loops), so their results agree to round-off; the tests check it.
"""

from __future__ import annotations

import math

import numpy as np

from .material import MATERIAL_DP, MATERIAL_MC, stress_update

try:
    import numba as _numba
except ImportError:  # pragma: no cover - exercised only where numba is missing
    _numba = None

HAVE_NUMBA = _numba is not None

#: Volumetric strain smoothing (anti-locking) codes of the step kernels: none; nodal (B-spline projection on the
#: velocity nodes); cell-average over 1 × 1 or 2 × 2 grid cells (code − 1 = block size in cells).
SMOOTH_NONE = 0
SMOOTH_NODAL = 1
SMOOTH_CELL = 2
SMOOTH_BLOCK = 3
SMOOTH_COARSE = 4
SMOOTH_BLOCK_ELASTIC = 5
SMOOTH_BLOCK_ELASTIC_APEX = 6
#: 3D only (:mod:`terramech.fe.roll.kernels3d`): the block mean blended with the cell mean (``Controls.cell_weight``)
SMOOTH_BLOCK_CELL = 7
#: 3D only: the 2 × 2 × 1-cell block (one cell across the width: the block of a lateral grid h_z = h)
SMOOTH_BLOCK_XY = 8
#: 3D only: the lumped projection on trilinear hats at the cell centres (degree-1 splines on the quadratic
#: B-splines' knots; Elguedj et al. 2008's B-bar for quadratic splines)
SMOOTH_LINEAR = 9
SMOOTHING_CODES = {"none": SMOOTH_NONE, "nodal": SMOOTH_NODAL, "cell": SMOOTH_CELL, "block": SMOOTH_BLOCK,
                   "coarse": SMOOTH_COARSE, "block-elastic": SMOOTH_BLOCK_ELASTIC,
                   "block-elastic-apex": SMOOTH_BLOCK_ELASTIC_APEX, "block-cell": SMOOTH_BLOCK_CELL,
                   "block-xy": SMOOTH_BLOCK_XY, "linear": SMOOTH_LINEAR}

#: Relative tolerance on the mean stress of :func:`_at_apex` (the apex return sets the stress to p_apex·I to
#: round-off, ~1e-16 relative after the Mohr-Coulomb eigenvector rotation; 1e-9 leaves room for that and for the
#: Jaumann rotation of a round-off shear, and no admissible non-apex state lies that close to p_apex in practice).
APEX_RTOL = 1e-9


SHAPE_CIRCLE = 0  # params: (R, n_lugs, lug_height, lug_width)
SHAPE_BOX = 1  # params: (half_width, half_height)


def _jit(func):
    return _numba.njit(cache=True)(func) if HAVE_NUMBA else func


def _jitable(func):
    if HAVE_NUMBA:
        from numba.extending import register_jitable

        return register_jitable(func)
    return func


@_jitable
def block_size(smooth):
    """Cells per side of the averaging block of a cell/block smoothing code (0: not a block code)."""
    if smooth == SMOOTH_CELL:
        return 1
    if smooth == SMOOTH_BLOCK or smooth == SMOOTH_BLOCK_ELASTIC or smooth == SMOOTH_BLOCK_ELASTIC_APEX:
        return 2
    return 0


@_jitable
def elastic_block(smooth):
    """True for the block codes that average the *elastic* volumetric rate ``tr L − evp`` (block-elastic and its
    apex variant)."""
    return smooth == SMOOTH_BLOCK_ELASTIC or smooth == SMOOTH_BLOCK_ELASTIC_APEX


@_jitable
def apex_mean_stress(kind, mp):
    """Mean stress p_apex [Pa] (tension positive) of the tension apex of material ``kind`` with parameters ``mp``
    (see :mod:`.material`): Drucker-Prager ``d / tan β``, Mohr-Coulomb ``c cos φ / sin φ``.  Returns
    ``(has_apex, p_apex)``; elastic soil and the apex-free cones (tan β = 0, sin φ = 0) give ``(False, 0)``."""
    if kind == MATERIAL_DP and mp[2] > 0.0:
        return True, mp[3] / mp[2]
    if kind == MATERIAL_MC and mp[2] > 0.0:
        return True, mp[3] * math.sqrt(1.0 - mp[2] * mp[2]) / mp[2]
    return False, 0.0


@_jitable
def _at_apex(has_apex, p_apex, s0, s1, s2):
    """True when the mean stress ``(s0 + s1 + s2)/3`` [Pa] is at the tension apex ``p_apex`` (within
    :data:`APEX_RTOL`): the particle's last return mapping put it on the apex (p cannot exceed p_apex)."""
    return has_apex and (s0 + s1 + s2) / 3.0 >= p_apex - APEX_RTOL * abs(p_apex)


# ----------------------------------------------------------------------------------------------------------------
# shape functions
# ----------------------------------------------------------------------------------------------------------------
@_jitable
def _bspline(xi):
    """Base node and the three weights / derivatives (per unit grid spacing) of a quadratic B-spline."""
    base = int(math.floor(xi - 0.5))
    f = xi - base
    t0 = 1.5 - f
    t1 = f - 1.0
    t2 = f - 0.5
    return base, 0.5 * t0 * t0, 0.75 - t1 * t1, 0.5 * t2 * t2, -t0, -2.0 * t1, t2


@_jitable
def _stencil(x, p, origin, inv_h):
    """Base nodes (bx, by) and the weight / derivative triples (wx, wy, dx, dy) of particle ``p`` at ``x[p]`` [m]
    on the grid with lower-left node ``origin`` [m] and inverse spacing ``inv_h`` [1/m] (see :func:`_bspline`)."""
    bx, wx0, wx1, wx2, dx0, dx1, dx2 = _bspline((x[p, 0] - origin[0]) * inv_h)
    by, wy0, wy1, wy2, dy0, dy1, dy2 = _bspline((x[p, 1] - origin[1]) * inv_h)
    return bx, by, (wx0, wx1, wx2), (wy0, wy1, wy2), (dx0, dx1, dx2), (dy0, dy1, dy2)


def bspline_np(xi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vectorised :func:`_bspline`: base index (int), weights (…, 3) and derivatives (…, 3) per unit spacing."""
    base = np.floor(xi - 0.5).astype(np.int64)
    f = xi - base
    t0 = 1.5 - f
    t1 = f - 1.0
    t2 = f - 0.5
    w = np.stack([0.5 * t0 * t0, 0.75 - t1 * t1, 0.5 * t2 * t2], axis=-1)
    d = np.stack([-t0, -2.0 * t1, t2], axis=-1)
    return base, w, d


@_jitable
def _block(x, p, origin, inv_h, nny, size):
    """Flat index of the block of ``size`` × ``size`` grid cells that holds particle ``p`` (cell-averaged
    volumetric strain; the index is below the node count, so node arrays can hold the block sums)."""
    cx = int(math.floor((x[p, 0] - origin[0]) * inv_h)) // size
    cy = int(math.floor((x[p, 1] - origin[1]) * inv_h)) // size
    return cx * ((nny - 2) // size + 1) + cy


@_jitable
def _coarse(x, p, origin, inv_h, nny):
    """The four nodes (flat indices) and bilinear weights of particle ``p`` on the coarse grid of spacing 2h with
    the same origin (the node count of the coarse grid is below the fine one, so node arrays hold its sums)."""
    xi = (x[p, 0] - origin[0]) * inv_h * 0.5
    yi = (x[p, 1] - origin[1]) * inv_h * 0.5
    i = int(math.floor(xi))
    j = int(math.floor(yi))
    fx = xi - i
    fy = yi - j
    ny = nny // 2 + 2
    c0 = i * ny + j
    return (c0, c0 + 1, c0 + ny, c0 + ny + 1, (1.0 - fx) * (1.0 - fy), (1.0 - fx) * fy, fx * (1.0 - fy),
            fx * fy)


# ----------------------------------------------------------------------------------------------------------------
# rigid body signed distance (jitable)
# ----------------------------------------------------------------------------------------------------------------
@_jitable
def _box_sdf(px, py, a, b):
    """Signed distance and outward normal of the axis-aligned box |x| <= a, |y| <= b at (px, py)."""
    qx = abs(px) - a
    qy = abs(py) - b
    sx = 1.0 if px >= 0.0 else -1.0
    sy = 1.0 if py >= 0.0 else -1.0
    if qx > 0.0 or qy > 0.0:
        ox = max(qx, 0.0)
        oy = max(qy, 0.0)
        dist = math.sqrt(ox * ox + oy * oy)
        return dist, sx * ox / dist, sy * oy / dist
    if qx > qy:
        return qx, sx, 0.0
    return qy, 0.0, sy


@_jitable
def body_sdf(shape, sp, cx, cy, theta, px, py):
    """Signed distance [m] from the body surface to (px, py) (positive outside) and the outward unit normal.

    ``SHAPE_CIRCLE``: a wheel of radius ``sp[0]`` with ``sp[1]`` lateral lugs (grousers) of height ``sp[2]`` and
    width ``sp[3]`` equally spaced on the rim, the first at angle ``theta`` from the downward vertical.
    ``SHAPE_BOX``: a rectangle of half-width ``sp[0]`` and half-height ``sp[1]`` (a strip footing).
    """
    rx = px - cx
    ry = py - cy
    if shape == SHAPE_BOX:
        return _box_sdf(rx, ry, sp[0], sp[1])
    r = math.sqrt(rx * rx + ry * ry)
    if r > 0.0:
        best, nx, ny = r - sp[0], rx / r, ry / r
    else:
        best, nx, ny = -sp[0], 0.0, -1.0
    n_lugs = int(sp[1])
    for k in range(n_lugs):
        ang = theta + 2.0 * math.pi * k / n_lugs
        ux = math.sin(ang)  # radial direction of lug k (0 = straight down)
        uy = -math.cos(ang)
        # lug box centred on the rim, half sizes (lug_height/2 + overlap, lug_width/2), overlap into the wheel
        half_u = 0.5 * sp[2] + 0.25 * sp[2]
        cu = sp[0] + 0.5 * sp[2] - 0.25 * sp[2]
        lu = rx * ux + ry * uy - cu
        lv = -rx * uy + ry * ux
        dl, nu, nv = _box_sdf(lu, lv, half_u, 0.5 * sp[3])
        if dl < best:
            best = dl
            nx = nu * ux - nv * uy
            ny = nu * uy + nv * ux
    return best, nx, ny


@_jitable
def _contact_one(shape, sp, body, kpen, mu, dt, xp, yp, vxp, vyp, volp, ut_old, samples):
    """Penalty force on one particle from the rigid body; returns (fx, fy, new tangential spring).

    The particle is a disc of radius a = ½√V whose face towards the body is a segment of length 2a normal to the
    body normal at its centre, sampled at ``samples`` midpoints (1: the centre only, a point contact); each
    sample with gap g = d − a < 0 carries k·(2a/samples)·(−g) along its own normal, so a particle at the edge of
    the contact takes load gradually as the body covers its face.
    """
    radius_p = 0.5 * math.sqrt(volp)
    dist, nx, ny = body_sdf(shape, sp, body[0], body[1], body[2], xp, yp)
    if dist - radius_p >= (radius_p if samples > 1 else 0.0):
        return 0.0, 0.0, 0.0  # no sample within reach (the signed distance is 1-Lipschitz)
    tx = -ny
    ty = nx
    seg = 2.0 * radius_p / samples
    fx = 0.0
    fy = 0.0
    fn = 0.0
    covered = 0.0
    for k in range(samples):
        off = ((k + 0.5) / samples - 0.5) * 2.0 * radius_p
        dk, nkx, nky = body_sdf(shape, sp, body[0], body[1], body[2], xp + off * tx, yp + off * ty)
        gap = dk - radius_p
        if gap < 0.0:
            f = -kpen * seg * gap
            fx += f * nkx
            fy += f * nky
            fn += f
            covered += seg
    if fn == 0.0:
        return 0.0, 0.0, 0.0
    stiff = kpen * covered
    # rigid-body velocity at the particle
    vbx = body[3] - body[5] * (yp - body[1])
    vby = body[4] + body[5] * (xp - body[0])
    vt = (vxp - vbx) * tx + (vyp - vby) * ty
    ut = ut_old + vt * dt
    ft = -stiff * ut
    limit = mu * fn
    if abs(ft) > limit:
        ft = -limit if ut > 0.0 else limit
        ut = -ft / stiff
    return fx + ft * tx, fy + ft * ty, ut


@_jitable
def grid_contact(gm, q, momentum, origin, h, nny, fix, shape, sp, body, mu, reach, dt, out):
    """Node-based rigid-body contact (Bardenhagen et al. 2001 with a rigid second field), in place on ``q``.

    ``q`` holds the nodal momenta (``momentum`` True: the trial momenta of the grid update; the corrections are
    the contact impulses, and their reaction on the body is added to ``out`` = (Fx, Fy, torque, contact node
    count)) or the nodal velocities (False: the MUSL re-mapped velocities, corrected without recording).  A node
    with soil mass is in contact when its distance to the body surface (normal n from the body geometry,
    :func:`body_sdf`) is below ``reach`` [m] and the soil there approaches the body, (v − v_body)·n < 0; the
    normal relative velocity is removed and the tangential one reduced by at most μ times that change
    (Coulomb; stick when it vanishes).  Fixed velocity components stay fixed.
    """
    for n in range(gm.shape[0]):
        if gm[n] <= 0.0:
            continue
        xn = origin[0] + (n // nny) * h
        yn = origin[1] + (n % nny) * h
        dist, nx, ny = body_sdf(shape, sp, body[0], body[1], body[2], xn, yn)
        if dist >= reach:
            continue
        m = gm[n] if momentum else 1.0
        rx = q[n, 0] / m - (body[3] - body[5] * (yn - body[1]))
        ry = q[n, 1] / m - (body[4] + body[5] * (xn - body[0]))
        vn = rx * nx + ry * ny
        if vn >= 0.0:
            continue
        cx = -vn * nx
        cy = -vn * ny
        tx = rx + cx
        ty = ry + cy
        vt = math.sqrt(tx * tx + ty * ty)
        if vt > 0.0:
            r = min(vt, -mu * vn) / vt
            cx -= r * tx
            cy -= r * ty
        if fix[n, 0]:
            cx = 0.0
        if fix[n, 1]:
            cy = 0.0
        q[n, 0] += m * cx
        q[n, 1] += m * cy
        if momentum:
            fx = m * cx / dt
            fy = m * cy / dt
            out[0] -= fx
            out[1] -= fy
            out[2] -= (xn - body[0]) * fy - (yn - body[1]) * fx
            out[3] += 1.0


# ----------------------------------------------------------------------------------------------------------------
# numba back-end
# ----------------------------------------------------------------------------------------------------------------
def _contact_loop(x, v, vol, ut, fpart, shape, sp, body, kpen, mu, dt, out, samples=1):
    """Contact forces on all particles (``fpart``, in place) and the resultant on the body.

    ``body`` = (cx, cy, θ, Vx, Vy, ω).  ``out`` receives (Fx, Fy, torque about the centre, contact count)
    acting on the body.
    """
    fx_b = 0.0
    fy_b = 0.0
    tq = 0.0
    count = 0.0
    for p in range(x.shape[0]):
        fx, fy, ut_new = _contact_one(shape, sp, body, kpen, mu, dt, x[p, 0], x[p, 1], v[p, 0], v[p, 1],
                                      vol[p], ut[p], samples)
        ut[p] = ut_new
        fpart[p, 0] = fx
        fpart[p, 1] = fy
        if fx != 0.0 or fy != 0.0:
            fx_b -= fx
            fy_b -= fy
            tq -= (x[p, 0] - body[0]) * fy - (x[p, 1] - body[1]) * fx
            count += 1.0
    out[0] = fx_b
    out[1] = fy_b
    out[2] = tq
    out[3] = count


def _step_loop(x, v, m_in, m_w, vol, sig, dgam, evp, fpart, origin, h, nny, fix, gy, dt, damp, flip, smooth, kind,
               mp, gm, gp, gf, gv, ga, gcon, shape, sp, body, mu, reach, cres, apic, cp):
    """One MUSL step on all particles, in place (see the module docstring).

    Returns 1 (and changes nothing) when a particle is outside the grid's interior or not finite, else 0.
    """
    n_nodes = gm.shape[0]
    n_p = x.shape[0]
    inv_h = 1.0 / h
    nnx = n_nodes // nny
    for p in range(n_p):
        xi = (x[p, 0] - origin[0]) * inv_h
        yi = (x[p, 1] - origin[1]) * inv_h
        if not (1.0 <= xi <= nnx - 2.0 and 1.0 <= yi <= nny - 2.0):
            return 1
    for n in range(n_nodes):
        gm[n] = 0.0
        gp[n, 0] = 0.0
        gp[n, 1] = 0.0
        gf[n, 0] = 0.0
        gf[n, 1] = 0.0
    # 1. particle -> grid
    for p in range(n_p):
        bx, by, wx, wy, dx, dy = _stencil(x, p, origin, inv_h)
        for a in range(3):
            for b in range(3):
                n = (bx + a) * nny + (by + b)
                w = wx[a] * wy[b]
                gxw = dx[a] * wy[b] * inv_h
                gyw = wx[a] * dy[b] * inv_h
                wm = w * m_in[p]
                gm[n] += wm
                if apic:
                    rx = origin[0] + (bx + a) * h - x[p, 0]
                    ry = origin[1] + (by + b) * h - x[p, 1]
                    gp[n, 0] += wm * (v[p, 0] + cp[p, 0] * rx + cp[p, 1] * ry)
                    gp[n, 1] += wm * (v[p, 1] + cp[p, 2] * rx + cp[p, 3] * ry)
                else:
                    gp[n, 0] += wm * v[p, 0]
                    gp[n, 1] += wm * v[p, 1]
                gf[n, 0] += -vol[p] * (sig[p, 0] * gxw + sig[p, 3] * gyw) + w * fpart[p, 0]
                gf[n, 1] += -vol[p] * (sig[p, 3] * gxw + sig[p, 1] * gyw) + w * (fpart[p, 1] + m_w[p] * gy)
    # 2. grid update
    for n in range(n_nodes):
        if gm[n] > 0.0:
            for c in range(2):
                f = gf[n, c]
                vold = gp[n, c] / gm[n]
                if vold > 0.0:
                    f -= damp * abs(f)
                elif vold < 0.0:
                    f += damp * abs(f)
                pnew = gp[n, c] + dt * f
                if fix[n, c]:
                    pnew = 0.0
                gv[n, c] = pnew  # trial momentum, turned into the velocity below
        else:
            gv[n, 0] = 0.0
            gv[n, 1] = 0.0
    if gcon:
        grid_contact(gm, gv, True, origin, h, nny, fix, shape, sp, body, mu, reach, dt, cres)
    for n in range(n_nodes):
        if gm[n] > 0.0:
            for c in range(2):
                ga[n, c] = (gv[n, c] - gp[n, c]) / (dt * gm[n])
                gv[n, c] = gv[n, c] / gm[n]
        else:
            ga[n, 0] = 0.0
            ga[n, 1] = 0.0
    # 3. grid -> particle velocity, and MUSL re-map of momentum
    for n in range(n_nodes):
        gp[n, 0] = 0.0
        gp[n, 1] = 0.0
    for p in range(n_p):
        bx, by, wx, wy, dx, dy = _stencil(x, p, origin, inv_h)
        ax = 0.0
        ay = 0.0
        vx = 0.0
        vy = 0.0
        for a in range(3):
            for b in range(3):
                n = (bx + a) * nny + (by + b)
                w = wx[a] * wy[b]
                ax += w * ga[n, 0]
                ay += w * ga[n, 1]
                vx += w * gv[n, 0]
                vy += w * gv[n, 1]
        if apic:
            c00 = 0.0
            c01 = 0.0
            c10 = 0.0
            c11 = 0.0
            for a in range(3):
                for b in range(3):
                    n = (bx + a) * nny + (by + b)
                    w = wx[a] * wy[b] * 4.0 * inv_h * inv_h
                    rx = origin[0] + (bx + a) * h - x[p, 0]
                    ry = origin[1] + (by + b) * h - x[p, 1]
                    c00 += w * gv[n, 0] * rx
                    c01 += w * gv[n, 0] * ry
                    c10 += w * gv[n, 1] * rx
                    c11 += w * gv[n, 1] * ry
            cp[p, 0] = c00
            cp[p, 1] = c01
            cp[p, 2] = c10
            cp[p, 3] = c11
            v[p, 0] = vx
            v[p, 1] = vy
        else:
            v[p, 0] = flip * (v[p, 0] + dt * ax) + (1.0 - flip) * vx
            v[p, 1] = flip * (v[p, 1] + dt * ay) + (1.0 - flip) * vy
        for a in range(3):
            for b in range(3):
                n = (bx + a) * nny + (by + b)
                wm = wx[a] * wy[b] * m_in[p]
                if apic:
                    rx = origin[0] + (bx + a) * h - x[p, 0]
                    ry = origin[1] + (by + b) * h - x[p, 1]
                    gp[n, 0] += wm * (v[p, 0] + cp[p, 0] * rx + cp[p, 1] * ry)
                    gp[n, 1] += wm * (v[p, 1] + cp[p, 2] * rx + cp[p, 3] * ry)
                else:
                    gp[n, 0] += wm * v[p, 0]
                    gp[n, 1] += wm * v[p, 1]
    for n in range(n_nodes):
        for c in range(2):
            if gm[n] > 0.0 and not fix[n, c]:
                gp[n, c] = gp[n, c] / gm[n]
            else:
                gp[n, c] = 0.0
    if gcon:
        grid_contact(gm, gp, False, origin, h, nny, fix, shape, sp, body, mu, reach, dt, cres)
    # 4. velocity gradient from the re-mapped nodal velocity (gp), smoothed volumetric part, stress, volume,
    #    position
    lp = np.empty((n_p, 4))
    for p in range(n_p):
        bx, by, wx, wy, dx, dy = _stencil(x, p, origin, inv_h)
        l00 = 0.0
        l01 = 0.0
        l10 = 0.0
        l11 = 0.0
        for a in range(3):
            for b in range(3):
                n = (bx + a) * nny + (by + b)
                gxw = dx[a] * wy[b] * inv_h
                gyw = wx[a] * dy[b] * inv_h
                l00 += gp[n, 0] * gxw
                l01 += gp[n, 0] * gyw
                l10 += gp[n, 1] * gxw
                l11 += gp[n, 1] * gyw
        lp[p, 0] = l00
        lp[p, 1] = l01
        lp[p, 2] = l10
        lp[p, 3] = l11
    for n in range(n_nodes):
        gf[n, 0] = 0.0
        gf[n, 1] = 0.0
    bsize = block_size(smooth)
    has_apex, p_apex = apex_mean_stress(kind, mp)
    if smooth == SMOOTH_NODAL:
        for p in range(n_p):
            bx, by, wx, wy, dx, dy = _stencil(x, p, origin, inv_h)
            for a in range(3):
                for b in range(3):
                    n = (bx + a) * nny + (by + b)
                    wv = wx[a] * wy[b] * vol[p]
                    gf[n, 0] += wv * (lp[p, 0] + lp[p, 3])
                    gf[n, 1] += wv
    elif smooth == SMOOTH_COARSE:
        for p in range(n_p):
            c0, c1, c2, c3, w0, w1, w2, w3 = _coarse(x, p, origin, inv_h, nny)
            tr = vol[p] * (lp[p, 0] + lp[p, 3])
            gf[c0, 0] += w0 * tr
            gf[c0, 1] += w0 * vol[p]
            gf[c1, 0] += w1 * tr
            gf[c1, 1] += w1 * vol[p]
            gf[c2, 0] += w2 * tr
            gf[c2, 1] += w2 * vol[p]
            gf[c3, 0] += w3 * tr
            gf[c3, 1] += w3 * vol[p]
    elif bsize > 0:
        for p in range(n_p):
            if smooth == SMOOTH_BLOCK_ELASTIC_APEX and _at_apex(has_apex, p_apex, sig[p, 0], sig[p, 1], sig[p, 2]):
                continue  # an apex particle has no elastic rate to share
            n = _block(x, p, origin, inv_h, nny, bsize)
            tr = lp[p, 0] + lp[p, 3]
            if elastic_block(smooth):
                tr -= evp[p]
            gf[n, 0] += vol[p] * tr
            gf[n, 1] += vol[p]
    deps = np.zeros(4)
    for p in range(n_p):
        bx, by, wx, wy, dx, dy = _stencil(x, p, origin, inv_h)
        vx = 0.0
        vy = 0.0
        ev = 0.0
        for a in range(3):
            for b in range(3):
                n = (bx + a) * nny + (by + b)
                w = wx[a] * wy[b]
                vx += w * gv[n, 0]
                vy += w * gv[n, 1]
                if smooth == SMOOTH_NODAL and gf[n, 1] > 0.0:
                    ev += w * (gf[n, 0] / gf[n, 1])
        l00 = lp[p, 0]
        l01 = lp[p, 1]
        l10 = lp[p, 2]
        l11 = lp[p, 3]
        if smooth == SMOOTH_NONE:
            ev = l00 + l11
        elif smooth == SMOOTH_COARSE:
            c0, c1, c2, c3, w0, w1, w2, w3 = _coarse(x, p, origin, inv_h, nny)
            ev = 0.0
            if gf[c0, 1] > 0.0:
                ev += w0 * gf[c0, 0] / gf[c0, 1]
            if gf[c1, 1] > 0.0:
                ev += w1 * gf[c1, 0] / gf[c1, 1]
            if gf[c2, 1] > 0.0:
                ev += w2 * gf[c2, 0] / gf[c2, 1]
            if gf[c3, 1] > 0.0:
                ev += w3 * gf[c3, 0] / gf[c3, 1]
        elif smooth == SMOOTH_BLOCK_ELASTIC_APEX and _at_apex(has_apex, p_apex, sig[p, 0], sig[p, 1], sig[p, 2]):
            ev = l00 + l11  # at the apex: its own kinematic rate
        elif bsize > 0:
            n = _block(x, p, origin, inv_h, nny, bsize)
            ev = gf[n, 0] / gf[n, 1]
            if elastic_block(smooth):
                ev += evp[p]
        corr = 0.5 * (ev - (l00 + l11))
        x[p, 0] += dt * vx
        x[p, 1] += dt * vy
        spin = 0.5 * (l01 - l10) * dt
        sxx = sig[p, 0]
        syy = sig[p, 1]
        sxy = sig[p, 3]
        sig[p, 0] = sxx + 2.0 * spin * sxy
        sig[p, 1] = syy - 2.0 * spin * sxy
        sig[p, 3] = sxy + spin * (syy - sxx)
        deps[0] = (l00 + corr) * dt
        deps[1] = (l11 + corr) * dt
        deps[2] = 0.0
        deps[3] = 0.5 * (l01 + l10) * dt
        tr_old = sig[p, 0] + sig[p, 1] + sig[p, 2]
        dgam[p] += stress_update(kind, mp, deps, sig[p])
        evp[p] = ev - (sig[p, 0] + sig[p, 1] + sig[p, 2] - tr_old) / (3.0 * mp[0] * dt)
        vol[p] *= 1.0 + ev * dt
    return 0


contact_numba = _jit(_contact_loop)
step_numba = _jit(_step_loop)


# ----------------------------------------------------------------------------------------------------------------
# NumPy back-end (same operations, same order)
# ----------------------------------------------------------------------------------------------------------------
def contact_numpy(x, v, vol, ut, fpart, shape, sp, body, kpen, mu, dt, out, samples=1):
    """NumPy back-end of :func:`contact_numba` (same arguments; a Python loop over the particles)."""
    _contact_loop(x, v, vol, ut, fpart, shape, sp, body, kpen, mu, dt, out, samples)


def _weights_np(x, origin, h, nny):
    inv_h = 1.0 / h
    bx, wx, dx = bspline_np((x[:, 0] - origin[0]) * inv_h)
    by, wy, dy = bspline_np((x[:, 1] - origin[1]) * inv_h)
    a = np.repeat(np.arange(3), 3)
    b = np.tile(np.arange(3), 3)
    nodes = (bx[:, None] + a) * nny + (by[:, None] + b)
    w = wx[:, a] * wy[:, b]
    gxw = dx[:, a] * wy[:, b] * inv_h
    gyw = wx[:, a] * dy[:, b] * inv_h
    return nodes, w, gxw, gyw


def _block_np(x, origin, h, nny, size):
    """Vectorised :func:`_block`."""
    cx = np.floor((x[:, 0] - origin[0]) / h).astype(np.int64) // size
    cy = np.floor((x[:, 1] - origin[1]) / h).astype(np.int64) // size
    return cx * ((nny - 2) // size + 1) + cy


def _coarse_np(x, origin, h, nny):
    """Vectorised :func:`_coarse`: nodes (n, 4) and weights (n, 4)."""
    xi = (x[:, 0] - origin[0]) / (2.0 * h)
    yi = (x[:, 1] - origin[1]) / (2.0 * h)
    i = np.floor(xi).astype(np.int64)
    j = np.floor(yi).astype(np.int64)
    fx = xi - i
    fy = yi - j
    ny = nny // 2 + 2
    c0 = i * ny + j
    nodes = np.stack([c0, c0 + 1, c0 + ny, c0 + ny + 1], axis=1)
    w = np.stack([(1.0 - fx) * (1.0 - fy), (1.0 - fx) * fy, fx * (1.0 - fy), fx * fy], axis=1)
    return nodes, w


def step_numpy(x, v, m_in, m_w, vol, sig, dgam, evp, fpart, origin, h, nny, fix, gy, dt, damp, flip, smooth, kind,
               mp, gm, gp, gf, gv, ga, gcon, shape, sp, body, mu, reach, cres, apic, cp):
    """NumPy back-end of :func:`step_numba` (same arguments, results and return value)."""
    nnx = gm.shape[0] // nny
    xi = (x[:, 0] - origin[0]) / h
    yi = (x[:, 1] - origin[1]) / h
    if not np.all((xi >= 1.0) & (xi <= nnx - 2.0) & (yi >= 1.0) & (yi <= nny - 2.0)):
        return 1
    nodes, w, gxw, gyw = _weights_np(x, origin, h, nny)
    flat = nodes.ravel()
    gm[:] = 0.0
    gp[:] = 0.0
    gf[:] = 0.0
    wm = w * m_in[:, None]
    np.add.at(gm, flat, wm.ravel())
    if apic:  # node minus particle position, (n, 9) each
        rx = origin[0] + (nodes // nny) * h - x[:, 0:1]
        ry = origin[1] + (nodes % nny) * h - x[:, 1:2]
        np.add.at(gp[:, 0], flat, (wm * (v[:, 0:1] + cp[:, 0:1] * rx + cp[:, 1:2] * ry)).ravel())
        np.add.at(gp[:, 1], flat, (wm * (v[:, 1:2] + cp[:, 2:3] * rx + cp[:, 3:4] * ry)).ravel())
    else:
        np.add.at(gp[:, 0], flat, (wm * v[:, 0:1]).ravel())
        np.add.at(gp[:, 1], flat, (wm * v[:, 1:2]).ravel())
    vol_c = -vol[:, None]
    fx = vol_c * (sig[:, 0:1] * gxw + sig[:, 3:4] * gyw) + w * fpart[:, 0:1]
    fy = vol_c * (sig[:, 3:4] * gxw + sig[:, 1:2] * gyw) + w * (fpart[:, 1:2] + (m_w * gy)[:, None])
    np.add.at(gf[:, 0], flat, fx.ravel())
    np.add.at(gf[:, 1], flat, fy.ravel())
    has = gm > 0.0
    safe_m = np.where(has, gm, 1.0)[:, None]
    vold = gp / safe_m
    f = gf - damp * np.abs(gf) * np.sign(vold)
    pnew = np.where(fix, 0.0, gp + dt * f)
    pnew[~has] = 0.0
    if gcon:
        grid_contact(gm, pnew, True, origin, h, nny, fix, shape, sp, body, mu, reach, dt, cres)
    ga[:] = np.where(has[:, None], (pnew - gp) / (dt * safe_m), 0.0)
    gv[:] = np.where(has[:, None], pnew / safe_m, 0.0)
    # grid -> particle
    ax = np.zeros(x.shape[0])
    ay = np.zeros(x.shape[0])
    vx = np.zeros(x.shape[0])
    vy = np.zeros(x.shape[0])
    for k in range(9):  # accumulate in the loops' order
        nk = nodes[:, k]
        ax += w[:, k] * ga[nk, 0]
        ay += w[:, k] * ga[nk, 1]
        vx += w[:, k] * gv[nk, 0]
        vy += w[:, k] * gv[nk, 1]
    gp[:] = 0.0
    if apic:
        cp[:] = 0.0
        for k in range(9):
            nk = nodes[:, k]
            wk = w[:, k] * 4.0 * (1.0 / h) * (1.0 / h)
            cp[:, 0] += wk * gv[nk, 0] * rx[:, k]
            cp[:, 1] += wk * gv[nk, 0] * ry[:, k]
            cp[:, 2] += wk * gv[nk, 1] * rx[:, k]
            cp[:, 3] += wk * gv[nk, 1] * ry[:, k]
        v[:, 0] = vx
        v[:, 1] = vy
        np.add.at(gp[:, 0], flat, (wm * (v[:, 0:1] + cp[:, 0:1] * rx + cp[:, 1:2] * ry)).ravel())
        np.add.at(gp[:, 1], flat, (wm * (v[:, 1:2] + cp[:, 2:3] * rx + cp[:, 3:4] * ry)).ravel())
    else:
        v[:, 0] = flip * (v[:, 0] + dt * ax) + (1.0 - flip) * vx
        v[:, 1] = flip * (v[:, 1] + dt * ay) + (1.0 - flip) * vy
        np.add.at(gp[:, 0], flat, (wm * v[:, 0:1]).ravel())
        np.add.at(gp[:, 1], flat, (wm * v[:, 1:2]).ravel())
    gp[:] = np.where(has[:, None] & ~fix, gp / safe_m, 0.0)
    if gcon:
        grid_contact(gm, gp, False, origin, h, nny, fix, shape, sp, body, mu, reach, dt, cres)
    n_p = x.shape[0]
    l00 = np.zeros(n_p)
    l01 = np.zeros(n_p)
    l10 = np.zeros(n_p)
    l11 = np.zeros(n_p)
    for k in range(9):
        nk = nodes[:, k]
        l00 += gp[nk, 0] * gxw[:, k]
        l01 += gp[nk, 0] * gyw[:, k]
        l10 += gp[nk, 1] * gxw[:, k]
        l11 += gp[nk, 1] * gyw[:, k]
    gf[:] = 0.0
    has_apex, p_apex = apex_mean_stress(kind, mp)
    apex = np.zeros(x.shape[0], dtype=bool) | _at_apex(has_apex, p_apex, sig[:, 0], sig[:, 1], sig[:, 2])
    if smooth == SMOOTH_NODAL:
        wv = w * vol[:, None]
        np.add.at(gf[:, 0], flat, (wv * (l00 + l11)[:, None]).ravel())
        np.add.at(gf[:, 1], flat, wv.ravel())
    elif smooth == SMOOTH_COARSE:
        cn, cw = _coarse_np(x, origin, h, nny)
        tr = vol * (l00 + l11)
        cflat = cn.ravel()
        np.add.at(gf[:, 0], cflat, (cw * tr[:, None]).ravel())
        np.add.at(gf[:, 1], cflat, (cw * vol[:, None]).ravel())
    elif block_size(smooth) > 0:
        blk = _block_np(x, origin, h, nny, block_size(smooth))
        tr = l00 + l11
        if elastic_block(smooth):
            tr = tr - evp
        share = ~apex if smooth == SMOOTH_BLOCK_ELASTIC_APEX else np.ones(n_p, dtype=bool)
        np.add.at(gf[:, 0], blk[share], (vol * tr)[share])
        np.add.at(gf[:, 1], blk[share], vol[share])
    node_ev = np.where(gf[:, 1] > 0.0, gf[:, 0] / np.where(gf[:, 1] > 0.0, gf[:, 1], 1.0), 0.0)
    vx = np.zeros(n_p)
    vy = np.zeros(n_p)
    ev = np.zeros(n_p)
    for k in range(9):
        nk = nodes[:, k]
        vx += w[:, k] * gv[nk, 0]
        vy += w[:, k] * gv[nk, 1]
        if smooth == SMOOTH_NODAL:
            ev += np.where(gf[nk, 1] > 0.0, w[:, k] * node_ev[nk], 0.0)
    if smooth == SMOOTH_NONE:
        ev = l00 + l11
    elif smooth == SMOOTH_COARSE:
        ev = np.zeros(n_p)
        for k in range(4):
            ev += np.where(gf[cn[:, k], 1] > 0.0, cw[:, k] * node_ev[cn[:, k]], 0.0)
    elif block_size(smooth) > 0:
        ev = node_ev[blk]
        if elastic_block(smooth):
            ev = ev + evp
        if smooth == SMOOTH_BLOCK_ELASTIC_APEX:
            ev = np.where(apex, l00 + l11, ev)
    corr = 0.5 * (ev - (l00 + l11))
    x[:, 0] += dt * vx
    x[:, 1] += dt * vy
    spin = 0.5 * (l01 - l10) * dt
    sxx = sig[:, 0].copy()
    syy = sig[:, 1].copy()
    sxy = sig[:, 3].copy()
    sig[:, 0] = sxx + 2.0 * spin * sxy
    sig[:, 1] = syy - 2.0 * spin * sxy
    sig[:, 3] = sxy + spin * (syy - sxx)
    deps = np.zeros(4)
    for p in range(n_p):
        deps[0] = (l00[p] + corr[p]) * dt
        deps[1] = (l11[p] + corr[p]) * dt
        deps[2] = 0.0
        deps[3] = 0.5 * (l01[p] + l10[p]) * dt
        tr_old = sig[p, 0] + sig[p, 1] + sig[p, 2]
        dgam[p] += stress_update(kind, mp, deps, sig[p])
        evp[p] = ev[p] - (sig[p, 0] + sig[p, 1] + sig[p, 2] - tr_old) / (3.0 * mp[0] * dt)
    vol *= 1.0 + ev * dt
    return 0
