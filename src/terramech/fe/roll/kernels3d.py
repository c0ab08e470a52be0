"""The 3D explicit MPM time step (MUSL) and the particle–wheel contact, compiled with numba or in NumPy.

The 3D generalisation of :mod:`terramech.fe.roll.kernels` (read its docstring for the algorithm; the steps and
their order are the same):

1. particle → grid: mass, momentum, force ``f_i = Σp [−V_p σ_p·∇N_ip + N_ip (W_p g + f_p^c)]``;
2. grid update: local non-viscous damping (Cundall), ``p_i += Δt f_i``, fixed velocity components zeroed;
3. grid → particle: FLIP/PIC velocity blend, or with ``apic`` (affine PIC, Jiang et al. 2015, as in 2D)
   ``v_p = Σ N v_i`` and the particle's affine velocity matrix ``C_p = Σ N v_i ⊗ (x_i − x_p) D⁻¹`` with
   ``D⁻¹ = diag(4/hx², 4/hy², 4/hz²)`` (the inertia tensor ``Σ N (x_i − x_p) ⊗ (x_i − x_p)`` of the quadratic
   B-splines, exact on the rectilinear grid), which both particle → grid transfers then carry as
   ``m_p N (v_p + C_p (x_i − x_p))``: an affine velocity field survives the round trip exactly and the angular
   momentum ``Σ m_p (x_p × v_p + ε : (C_p D)ᵀ)`` is conserved, where a PIC blend damps both;
   MUSL re-map of the particle momentum to the grid;
4. velocity gradient ``L_p = Σ v_i ⊗ ∇N_ip`` from the re-mapped velocity, the volumetric part ``tr L`` replaced
   by a smoothed ``ε̄v`` (each normal strain gets ``(ε̄v − tr L)Δt/3``), Jaumann rotation ``σ += (Wσ − σW)Δt``,
   the material update (:func:`terramech.fe.roll.material3d.stress_update_3d`), ``V_p *= 1 + ε̄v Δt`` and the
   position update ``x_p += Δt Σ N v_i`` with the grid velocity of step 2.

Shape functions: tensor products of the uniform quadratic B-splines of the 2D code
(:func:`terramech.fe.roll.kernels._bspline`, 27 nodes per particle) on a rectilinear grid of spacings
``h = (hx, hy, hz)``; node ``(i, j, k)`` sits at ``origin + (i·hx, j·hy, k·hz)``, flat index ``(i·nny + j)·nnz + k``.

Volumetric smoothing (``smooth``): ``SMOOTH_NONE``; ``SMOOTH_CELL`` / ``SMOOTH_BLOCK`` the volume-weighted mean
of ``tr L`` over the particles of the same grid cell / 2 × 2 × 2-cell block (the 2D default generalised: one
dilatation per eight cells' velocity nodes, like a Q2–P0 mixed element); ``SMOOTH_NODAL`` the B-spline
projection of the 2D code in 3D, ``ε̄v_p = Σi N_ip (Σq N_iq V_q tr L_q)/(Σq N_iq V_q)`` over the 27 nodes of the
particle's stencil (Mast et al. 2012: one dilatation per velocity node; a uniform ``tr L`` is reproduced exactly,
since the ``N_ip`` of a particle sum to 1).  Session 8 (docs/fe_roll_3d.md, "The lock–creep trade-off of the 3D
smoothings"): ``SMOOTH_BLOCK_XY`` the mean over a 2 × 2 × 1-cell block (one cell across the width);
``SMOOTH_BLOCK_CELL`` the block mean plus ``wcell`` × (cell mean − block mean) (``Controls.cell_weight``; 0 is the
block, 1 the cell smoothing); ``SMOOTH_LINEAR`` and ``SMOOTH_COARSE`` the lumped projection of the same form as the
nodal one on trilinear hats at the cell centres (the degree-1 splines on the quadratic B-splines' knots, the
B-bar of Elguedj et al. 2008) or at every other node (the 2D ``coarse`` 2h grid in 3D).  Only the blocks do not
lock, and they let a held wheel's soil creep away; measured, none of the others removes one without the other.
The 2D ``block-elastic`` scheme is not implemented in 3D.

Contact: the particle-penalty Coulomb contact of :mod:`terramech.fe.roll.contact` in 3D.  A particle is a sphere
of radius ``a_p = a_0 (V_p/V_0)^(1/3)`` with contact area ``V_p/(2 a_p)``, where ``a_0`` is half the initial
vertical particle spacing and ``V_0`` the initial volume: the spheres of the top layer then touch the original
surface ``y = depth`` and their areas tile it, also on a grid with a finer lateral spacing (for cubic cells this is
the 2D rule, ``a_p = ½ V_p^(1/3)``, area ``(2 a_p)²``).  The body is a cylinder of radius R, half width
b/2 about the symmetry plane z = 0 and an edge fillet of radius r_f (:func:`wheel_sdf`, the thesis's fillet
"mandatory to avoid numerical instabilities caused by sharp edges", §3.4), axis along z through (cx, cy),
rotating about that axis; optionally with treads as geometry: lateral lugs across the width (the 2D wheel section
of :func:`terramech.fe.roll.kernels.body_sdf`, extruded) and longitudinal ribs.  The tangential spring is a vector
kept in the current tangent plane.

Both back-ends run the same operations in the same order (``np.add.at`` accumulates in index order, like the
loops); the tests check that they agree.
"""

from __future__ import annotations

import math

import numpy as np

from .kernels import (HAVE_NUMBA, SHAPE_CIRCLE, SMOOTH_BLOCK, SMOOTH_BLOCK_CELL, SMOOTH_BLOCK_XY, SMOOTH_CELL,
                      SMOOTH_COARSE, SMOOTH_LINEAR, SMOOTH_NODAL, SMOOTH_NONE, _bspline, _jit, _jitable, body_sdf,
                      bspline_np)
from .material3d import stress_update_3d

#: Volumetric smoothing codes the 3D kernels implement (a subset of :data:`kernels.SMOOTHING_CODES`).
SMOOTHING_CODES_3D = {"none": SMOOTH_NONE, "nodal": SMOOTH_NODAL, "cell": SMOOTH_CELL, "block": SMOOTH_BLOCK,
                      "block-cell": SMOOTH_BLOCK_CELL, "block-xy": SMOOTH_BLOCK_XY, "linear": SMOOTH_LINEAR,
                      "coarse": SMOOTH_COARSE}

__all__ = ["HAVE_NUMBA", "SMOOTHING_CODES_3D", "WHEEL_PARAMS", "wheel_params", "wheel_sdf", "contact_numba",
           "contact_numpy", "step_numba", "step_numpy"]


# ----------------------------------------------------------------------------------------------------------------
# geometry
# ----------------------------------------------------------------------------------------------------------------
#: Length of the wheel parameter vector ``wp`` of :func:`wheel_sdf`.
WHEEL_PARAMS = 9


def wheel_params(radius: float, half_width: float, fillet: float, lugs: int = 0, lug_height: float = 0.0,
                 lug_width: float = 0.0, rib_height: float = 0.0, rib_width: float = 0.0,
                 rib_pitch: float = 0.0) -> np.ndarray:
    """The parameter vector ``wp`` of :func:`wheel_sdf` [m] (lug count as a float).

    ``wp[:4] = (R, n_lugs, lug_height, lug_width)`` are the 2D wheel section's shape parameters
    (:func:`terramech.fe.roll.kernels.body_sdf`, lateral lugs), ``wp[4:] = (b/2, r_f, rib_height, rib_width,
    rib_pitch)`` the extrusion along the axle: half width, edge-fillet radius and the longitudinal ribs (one on
    the mid-plane, and more every ``rib_pitch`` along the axle while they fit inside the width; pitch 0: one).
    """
    return np.array([radius, float(lugs), lug_height, lug_width, half_width, fillet, rib_height, rib_width,
                     rib_pitch], dtype=float)


@_jitable
def _rounded_slab(qr, ux, uy, qa, sz, rf):
    """Distance and normal of a section extruded over |z| <= b/2 with its side edges rounded by r_f.

    ``qr`` = in-plane signed distance of the section + r_f, ``(ux, uy)`` its in-plane normal, ``qa`` = |z| −
    (b/2 − r_f), ``sz`` the sign of z.  In the (in-plane distance, |z|) quarter plane this is the rounded corner
    of the filleted cylinder; inside the slab and off the edge it is the section's own distance."""
    if qr > 0.0 and qa > 0.0:
        ln = math.sqrt(qr * qr + qa * qa)
        return ln - rf, ux * qr / ln, uy * qr / ln, sz * qa / ln
    if qr >= qa:
        return qr - rf, ux, uy, 0.0
    return qa - rf, 0.0, 0.0, sz


@_jitable
def wheel_sdf(wp, cx, cy, theta, px, py, pz):
    """Signed distance [m] from the surface of the (treaded) filleted cylinder to (px, py, pz) and its normal.

    ``wp`` from :func:`wheel_params`: radius R, lateral lugs, half width b/2, edge-fillet radius r_f and a
    longitudinal rib; axis along z through (cx, cy, 0), turned by ``theta`` [rad] (the first lug at θ from the
    downward vertical, as in 2D).  The wheel is the 2D section (a circle with lateral lugs,
    :func:`terramech.fe.roll.kernels.body_sdf`) extruded over |z| <= b/2, its side edges (the lugs' ends too)
    rounded by r_f; a rib is a ring of outer radius R + rib_height and width rib_width, the first centred on
    the mid-plane z = 0 and one more at every multiple of rib_pitch along the axle while it fits in |z| <= b/2
    (edges rounded by min(r_f, rib_width/2)), joined to the wheel.  Returns
    ``(dist, nx, ny, nz)`` (positive outside).
    """
    rad = wp[0]
    hb = wp[4]
    rf = wp[5]
    rx = px - cx
    ry = py - cy
    r = math.sqrt(rx * rx + ry * ry)
    if r > 0.0:
        ux = rx / r
        uy = ry / r
    else:
        ux = 0.0
        uy = -1.0
    sz = 1.0 if pz >= 0.0 else -1.0
    az = abs(pz)
    if wp[1] > 0.0:
        d2, nx2, ny2 = body_sdf(SHAPE_CIRCLE, wp, cx, cy, theta, px, py)
        dist, nx, ny, nz = _rounded_slab(d2 + rf, nx2, ny2, az - (hb - rf), sz, rf)
    else:
        dist, nx, ny, nz = _rounded_slab(r - (rad - rf), ux, uy, az - (hb - rf), sz, rf)
    if wp[6] > 0.0:
        # the nearest rib along the axle (all ribs have the same section, so it is the closest one)
        zc = 0.0
        if wp[8] > 0.0:
            k_max = math.floor((hb - 0.5 * wp[7]) / wp[8] + 1e-12)
            zc = wp[8] * min(math.floor(az / wp[8] + 0.5), k_max)
        dz = az - zc
        sr = sz if dz >= 0.0 else -sz
        rr = min(rf, 0.5 * wp[7])
        dr, mx, my, mz = _rounded_slab(r - (rad + wp[6] - rr), ux, uy, abs(dz) - (0.5 * wp[7] - rr), sr, rr)
        if dr < dist:
            return dr, mx, my, mz
    return dist, nx, ny, nz


@_jitable
def _contact_one(wp, body, kpen, mu, dt, xp, yp, zp, vxp, vyp, vzp, volp, size, ut):
    """Penalty force (fx, fy, fz) on one particle; updates its tangential spring ``ut`` (3,) in place.
    ``size = (a_0, V_0)`` (module docstring)."""
    radius_p = size[0] * (volp / size[1]) ** (1.0 / 3.0)
    dist, nx, ny, nz = wheel_sdf(wp, body[0], body[1], body[2], xp, yp, zp)
    gap = dist - radius_p
    if gap >= 0.0:
        ut[0] = 0.0
        ut[1] = 0.0
        ut[2] = 0.0
        return 0.0, 0.0, 0.0
    stiff = kpen * volp / (2.0 * radius_p)
    fn = -stiff * gap
    rvx = vxp - (body[3] - body[5] * (yp - body[1]))
    rvy = vyp - (body[4] + body[5] * (xp - body[0]))
    rvz = vzp
    vn = rvx * nx + rvy * ny + rvz * nz
    un = ut[0] * nx + ut[1] * ny + ut[2] * nz
    tx = ut[0] - un * nx + (rvx - vn * nx) * dt
    ty = ut[1] - un * ny + (rvy - vn * ny) * dt
    tz = ut[2] - un * nz + (rvz - vn * nz) * dt
    fx = -stiff * tx
    fy = -stiff * ty
    fz = -stiff * tz
    ft = math.sqrt(fx * fx + fy * fy + fz * fz)
    limit = mu * fn
    if ft > limit:
        s = limit / ft
        fx *= s
        fy *= s
        fz *= s
        tx *= s
        ty *= s
        tz *= s
    ut[0] = tx
    ut[1] = ty
    ut[2] = tz
    return fn * nx + fx, fn * ny + fy, fn * nz + fz


def _contact_loop(x, v, vol, size, ut, fpart, wp, body, kpen, mu, dt, out):
    """Contact forces on all particles (``fpart`` (n, 3), in place) and the resultant on the body.

    ``body`` = (cx, cy, θ, Vx, Vy, ω) (the layout of :meth:`RigidBody.state_vector`).  ``out`` receives
    (Fx, Fy, torque about the axle, contact count, Fz) acting on the body [N, N, N·m, -, N].
    """
    fx_b = 0.0
    fy_b = 0.0
    fz_b = 0.0
    tq = 0.0
    count = 0.0
    for p in range(x.shape[0]):
        fx, fy, fz = _contact_one(wp, body, kpen, mu, dt, x[p, 0], x[p, 1], x[p, 2], v[p, 0], v[p, 1], v[p, 2],
                                  vol[p], size, ut[p])
        fpart[p, 0] = fx
        fpart[p, 1] = fy
        fpart[p, 2] = fz
        if fx != 0.0 or fy != 0.0 or fz != 0.0:
            fx_b -= fx
            fy_b -= fy
            fz_b -= fz
            tq -= (x[p, 0] - body[0]) * fy - (x[p, 1] - body[1]) * fx
            count += 1.0
    out[0] = fx_b
    out[1] = fy_b
    out[2] = tq
    out[3] = count
    out[4] = fz_b


# ----------------------------------------------------------------------------------------------------------------
# numba back-end of the step
# ----------------------------------------------------------------------------------------------------------------
@_jitable
def _stencil3(x, p, origin, inv_h):
    bx, wx0, wx1, wx2, dx0, dx1, dx2 = _bspline((x[p, 0] - origin[0]) * inv_h[0])
    by, wy0, wy1, wy2, dy0, dy1, dy2 = _bspline((x[p, 1] - origin[1]) * inv_h[1])
    bz, wz0, wz1, wz2, dz0, dz1, dz2 = _bspline((x[p, 2] - origin[2]) * inv_h[2])
    return (bx, by, bz, (wx0, wx1, wx2), (wy0, wy1, wy2), (wz0, wz1, wz2), (dx0, dx1, dx2), (dy0, dy1, dy2),
            (dz0, dz1, dz2))


@_jitable
def _block3(x, p, origin, inv_h, nny, nnz, size, size_z):
    """Flat index of the ``size`` × ``size`` × ``size_z``-cell block holding particle ``p`` (below the node
    count)."""
    cx = int(math.floor((x[p, 0] - origin[0]) * inv_h[0])) // size
    cy = int(math.floor((x[p, 1] - origin[1]) * inv_h[1])) // size
    cz = int(math.floor((x[p, 2] - origin[2]) * inv_h[2])) // size_z
    return (cx * ((nny - 2) // size + 1) + cy) * ((nnz - 2) // size_z + 1) + cz


@_jitable
def hat_grid3(smooth):
    """Spacing (in cells) and offset (in cells) of the trilinear hat functions of a 3D projection code: the
    ``"linear"`` hats sit at the cell centres (the knots of the quadratic B-splines: their degree-1 spline space),
    the ``"coarse"`` ones at every other node (a 2h grid); (0, 0) for the other codes."""
    if smooth == SMOOTH_LINEAR:
        return 1.0, 0.5
    if smooth == SMOOTH_COARSE:
        return 2.0, 0.0
    return 0.0, 0.0


@_jitable
def _hat3(x, p, origin, inv_h, spacing, offset):
    """Lower hat index along x, y, z and the weights of the upper hats (the lower ones weigh 1 − t) of particle
    ``p`` for the hats of :func:`hat_grid3`; the hat (i, j, k) is stored at the flat node index
    ``(i·nny + j)·nnz + k`` (fewer hats than nodes along every axis)."""
    u0 = ((x[p, 0] - origin[0]) * inv_h[0] - offset) / spacing
    u1 = ((x[p, 1] - origin[1]) * inv_h[1] - offset) / spacing
    u2 = ((x[p, 2] - origin[2]) * inv_h[2] - offset) / spacing
    i = int(math.floor(u0))
    j = int(math.floor(u1))
    k = int(math.floor(u2))
    return i, j, k, u0 - i, u1 - j, u2 - k


@_jitable
def _hat_weight(tx, ty, tz, a, b, c):
    """Weight of the hat (lower + (a, b, c)) of :func:`_hat3`'s upper weights ``tx, ty, tz``."""
    return (tx if a else 1.0 - tx) * (ty if b else 1.0 - ty) * (tz if c else 1.0 - tz)


@_jitable
def block_dims3(smooth):
    """Cells per block along x and y, and along z, of a 3D block smoothing code ((0, 0): not a block code; the
    block of ``SMOOTH_BLOCK_CELL``)."""
    if smooth == SMOOTH_CELL:
        return 1, 1
    if smooth == SMOOTH_BLOCK or smooth == SMOOTH_BLOCK_CELL:
        return 2, 2
    if smooth == SMOOTH_BLOCK_XY:
        return 2, 1
    return 0, 0


@_jitable
def _jaumann(sig, l, dt):
    """σ += (Wσ − σW)Δt with W = skew(L), ``l`` the 9 components of L row by row; ``sig`` in place."""
    w01 = 0.5 * (l[1] - l[3]) * dt
    w02 = 0.5 * (l[2] - l[6]) * dt
    w12 = 0.5 * (l[5] - l[7]) * dt
    a = sig[0]
    b = sig[1]
    c = sig[2]
    d = sig[3]
    e = sig[4]
    f = sig[5]
    sig[0] = a + 2.0 * (w01 * d + w02 * f)
    sig[1] = b + 2.0 * (-w01 * d + w12 * e)
    sig[2] = c + 2.0 * (-w02 * f - w12 * e)
    sig[3] = d + (w01 * b + w02 * e) + (-w01 * a + w12 * f)
    sig[4] = e + (-w01 * f + w12 * c) + (-w02 * d - w12 * b)
    sig[5] = f + (w01 * e + w02 * c) + (-w02 * a - w12 * d)


@_jitable
def _grid_update(gm, gp, gf, gv, ga, fix, dt, damp):
    """Step 2 on every node: damping, momentum update, boundary conditions; ``gv``, ``ga`` out."""
    for n in range(gm.shape[0]):
        if gm[n] > 0.0:
            for c in range(gp.shape[1]):
                f = gf[n, c]
                vold = gp[n, c] / gm[n]
                if vold > 0.0:
                    f -= damp * abs(f)
                elif vold < 0.0:
                    f += damp * abs(f)
                pnew = gp[n, c] + dt * f
                if fix[n, c]:
                    pnew = 0.0
                ga[n, c] = (pnew - gp[n, c]) / (dt * gm[n])
                gv[n, c] = pnew / gm[n]
        else:
            for c in range(gp.shape[1]):
                gv[n, c] = 0.0
                ga[n, c] = 0.0


@_jitable
def _carried3(v, cp, p, x, origin, h, i, j, k):
    """The velocity ``v_p + C_p (x_i − x_p)`` particle ``p`` carries to node (i, j, k) in an APIC particle → grid
    transfer (``cp[p]`` is C_p row by row: C_xx, C_xy, C_xz, C_yx, …)."""
    r0 = origin[0] + i * h[0] - x[p, 0]
    r1 = origin[1] + j * h[1] - x[p, 1]
    r2 = origin[2] + k * h[2] - x[p, 2]
    return (v[p, 0] + cp[p, 0] * r0 + cp[p, 1] * r1 + cp[p, 2] * r2,
            v[p, 1] + cp[p, 3] * r0 + cp[p, 4] * r1 + cp[p, 5] * r2,
            v[p, 2] + cp[p, 6] * r0 + cp[p, 7] * r1 + cp[p, 8] * r2)


def _step_loop(x, v, m_in, m_w, vol, sig, dgam, fpart, origin, h, nny, nnz, fix, gy, dt, damp, flip, smooth,
               wcell, kind, mp, gm, gp, gf, gv, ga, apic, cp):
    """One 3D MUSL step on all particles, in place (module docstring).  ``apic``: affine transfer with the
    particles' affine matrices ``cp`` (n, 9) [1/s] (row by row; in place), else the ``flip`` blend (``cp``
    unused).  Returns 1 (changing nothing) when a particle is outside the grid's interior or not finite, else 0."""
    n_nodes = gm.shape[0]
    n_p = x.shape[0]
    inv_h = np.empty(3)
    dinv = np.empty(3)  # D⁻¹ of the quadratic B-splines, 4/h² per direction
    for c in range(3):
        inv_h[c] = 1.0 / h[c]
        dinv[c] = 4.0 * inv_h[c] * inv_h[c]
    nnx = n_nodes // (nny * nnz)
    for p in range(n_p):
        xi = (x[p, 0] - origin[0]) * inv_h[0]
        yi = (x[p, 1] - origin[1]) * inv_h[1]
        zi = (x[p, 2] - origin[2]) * inv_h[2]
        if not (1.0 <= xi <= nnx - 2.0 and 1.0 <= yi <= nny - 2.0 and 1.0 <= zi <= nnz - 2.0):
            return 1
    for n in range(n_nodes):
        gm[n] = 0.0
        for c in range(3):
            gp[n, c] = 0.0
            gf[n, c] = 0.0
    # 1. particle -> grid
    for p in range(n_p):
        bx, by, bz, wx, wy, wz, dx, dy, dz = _stencil3(x, p, origin, inv_h)
        for a in range(3):
            for b in range(3):
                for cc in range(3):
                    n = ((bx + a) * nny + (by + b)) * nnz + (bz + cc)
                    w = wx[a] * wy[b] * wz[cc]
                    g0 = dx[a] * wy[b] * wz[cc] * inv_h[0]
                    g1 = wx[a] * dy[b] * wz[cc] * inv_h[1]
                    g2 = wx[a] * wy[b] * dz[cc] * inv_h[2]
                    wm = w * m_in[p]
                    gm[n] += wm
                    if apic:
                        u0, u1, u2 = _carried3(v, cp, p, x, origin, h, bx + a, by + b, bz + cc)
                    else:
                        u0, u1, u2 = v[p, 0], v[p, 1], v[p, 2]
                    gp[n, 0] += wm * u0
                    gp[n, 1] += wm * u1
                    gp[n, 2] += wm * u2
                    gf[n, 0] += -vol[p] * (sig[p, 0] * g0 + sig[p, 3] * g1 + sig[p, 5] * g2) + w * fpart[p, 0]
                    gf[n, 1] += (-vol[p] * (sig[p, 3] * g0 + sig[p, 1] * g1 + sig[p, 4] * g2)
                                 + w * (fpart[p, 1] + m_w[p] * gy))
                    gf[n, 2] += -vol[p] * (sig[p, 5] * g0 + sig[p, 4] * g1 + sig[p, 2] * g2) + w * fpart[p, 2]
    # 2. grid update
    _grid_update(gm, gp, gf, gv, ga, fix, dt, damp)
    # 3. grid -> particle velocity, MUSL re-map
    for n in range(n_nodes):
        for c in range(3):
            gp[n, c] = 0.0
    for p in range(n_p):
        bx, by, bz, wx, wy, wz, dx, dy, dz = _stencil3(x, p, origin, inv_h)
        acc0 = 0.0
        acc1 = 0.0
        acc2 = 0.0
        vel0 = 0.0
        vel1 = 0.0
        vel2 = 0.0
        for a in range(3):
            for b in range(3):
                for cc in range(3):
                    n = ((bx + a) * nny + (by + b)) * nnz + (bz + cc)
                    w = wx[a] * wy[b] * wz[cc]
                    acc0 += w * ga[n, 0]
                    acc1 += w * ga[n, 1]
                    acc2 += w * ga[n, 2]
                    vel0 += w * gv[n, 0]
                    vel1 += w * gv[n, 1]
                    vel2 += w * gv[n, 2]
        if apic:
            for k in range(9):
                cp[p, k] = 0.0
            for a in range(3):
                for b in range(3):
                    for cc in range(3):
                        n = ((bx + a) * nny + (by + b)) * nnz + (bz + cc)
                        w = wx[a] * wy[b] * wz[cc]
                        s0 = (origin[0] + (bx + a) * h[0] - x[p, 0]) * dinv[0]
                        s1 = (origin[1] + (by + b) * h[1] - x[p, 1]) * dinv[1]
                        s2 = (origin[2] + (bz + cc) * h[2] - x[p, 2]) * dinv[2]
                        for r in range(3):
                            wv = w * gv[n, r]
                            cp[p, 3 * r] += wv * s0
                            cp[p, 3 * r + 1] += wv * s1
                            cp[p, 3 * r + 2] += wv * s2
            v[p, 0] = vel0
            v[p, 1] = vel1
            v[p, 2] = vel2
        else:
            v[p, 0] = flip * (v[p, 0] + dt * acc0) + (1.0 - flip) * vel0
            v[p, 1] = flip * (v[p, 1] + dt * acc1) + (1.0 - flip) * vel1
            v[p, 2] = flip * (v[p, 2] + dt * acc2) + (1.0 - flip) * vel2
        for a in range(3):
            for b in range(3):
                for cc in range(3):
                    n = ((bx + a) * nny + (by + b)) * nnz + (bz + cc)
                    wm = wx[a] * wy[b] * wz[cc] * m_in[p]
                    if apic:
                        u0, u1, u2 = _carried3(v, cp, p, x, origin, h, bx + a, by + b, bz + cc)
                    else:
                        u0, u1, u2 = v[p, 0], v[p, 1], v[p, 2]
                    gp[n, 0] += wm * u0
                    gp[n, 1] += wm * u1
                    gp[n, 2] += wm * u2
    for n in range(n_nodes):
        for c in range(3):
            if gm[n] > 0.0 and not fix[n, c]:
                gp[n, c] = gp[n, c] / gm[n]
            else:
                gp[n, c] = 0.0
    # 4. velocity gradient, smoothing, stress, volume, position
    lp = np.zeros((n_p, 9))
    for p in range(n_p):
        bx, by, bz, wx, wy, wz, dx, dy, dz = _stencil3(x, p, origin, inv_h)
        for a in range(3):
            for b in range(3):
                for cc in range(3):
                    n = ((bx + a) * nny + (by + b)) * nnz + (bz + cc)
                    g0 = dx[a] * wy[b] * wz[cc] * inv_h[0]
                    g1 = wx[a] * dy[b] * wz[cc] * inv_h[1]
                    g2 = wx[a] * wy[b] * dz[cc] * inv_h[2]
                    for r in range(3):
                        lp[p, 3 * r] += gp[n, r] * g0
                        lp[p, 3 * r + 1] += gp[n, r] * g1
                        lp[p, 3 * r + 2] += gp[n, r] * g2
    for n in range(n_nodes):
        gf[n, 0] = 0.0
        gf[n, 1] = 0.0
        gf[n, 2] = 0.0
        gf[n, 3] = 0.0
    bsize, bsize_z = block_dims3(smooth)
    hsp, hoff = hat_grid3(smooth)
    if hsp > 0.0:
        for p in range(n_p):
            i, j, k, tx, ty, tz = _hat3(x, p, origin, inv_h, hsp, hoff)
            tv = vol[p] * (lp[p, 0] + lp[p, 4] + lp[p, 8])
            for a in range(2):
                for b in range(2):
                    for cc in range(2):
                        wt = _hat_weight(tx, ty, tz, a, b, cc)
                        n = ((i + a) * nny + (j + b)) * nnz + (k + cc)
                        gf[n, 0] += wt * tv
                        gf[n, 1] += wt * vol[p]
    elif smooth == SMOOTH_NODAL:
        for p in range(n_p):
            bx, by, bz, wx, wy, wz, dx, dy, dz = _stencil3(x, p, origin, inv_h)
            trl = lp[p, 0] + lp[p, 4] + lp[p, 8]
            for a in range(3):
                for b in range(3):
                    for cc in range(3):
                        n = ((bx + a) * nny + (by + b)) * nnz + (bz + cc)
                        wv = wx[a] * wy[b] * wz[cc] * vol[p]
                        gf[n, 0] += wv * trl
                        gf[n, 1] += wv
    elif bsize > 0:
        for p in range(n_p):
            tv = vol[p] * (lp[p, 0] + lp[p, 4] + lp[p, 8])
            n = _block3(x, p, origin, inv_h, nny, nnz, bsize, bsize_z)
            gf[n, 0] += tv
            gf[n, 1] += vol[p]
            if smooth == SMOOTH_BLOCK_CELL:
                n = _block3(x, p, origin, inv_h, nny, nnz, 1, 1)
                gf[n, 2] += tv
                gf[n, 3] += vol[p]
    deps = np.zeros(6)
    for p in range(n_p):
        bx, by, bz, wx, wy, wz, dx, dy, dz = _stencil3(x, p, origin, inv_h)
        vel0 = 0.0
        vel1 = 0.0
        vel2 = 0.0
        ev = 0.0
        for a in range(3):
            for b in range(3):
                for cc in range(3):
                    n = ((bx + a) * nny + (by + b)) * nnz + (bz + cc)
                    w = wx[a] * wy[b] * wz[cc]
                    vel0 += w * gv[n, 0]
                    vel1 += w * gv[n, 1]
                    vel2 += w * gv[n, 2]
                    if smooth == SMOOTH_NODAL and gf[n, 1] > 0.0:
                        ev += w * (gf[n, 0] / gf[n, 1])
        trl = lp[p, 0] + lp[p, 4] + lp[p, 8]
        if smooth == SMOOTH_NONE:
            ev = trl
        elif hsp > 0.0:
            i, j, k, tx, ty, tz = _hat3(x, p, origin, inv_h, hsp, hoff)
            for a in range(2):
                for b in range(2):
                    for cc in range(2):
                        n = ((i + a) * nny + (j + b)) * nnz + (k + cc)
                        if gf[n, 1] > 0.0:
                            ev += _hat_weight(tx, ty, tz, a, b, cc) * (gf[n, 0] / gf[n, 1])
        elif bsize > 0:
            n = _block3(x, p, origin, inv_h, nny, nnz, bsize, bsize_z)
            ev = gf[n, 0] / gf[n, 1]
            if smooth == SMOOTH_BLOCK_CELL:
                n = _block3(x, p, origin, inv_h, nny, nnz, 1, 1)
                ev += wcell * (gf[n, 2] / gf[n, 3] - ev)
        corr = (ev - trl) / 3.0
        x[p, 0] += dt * vel0
        x[p, 1] += dt * vel1
        x[p, 2] += dt * vel2
        _jaumann(sig[p], lp[p], dt)
        deps[0] = (lp[p, 0] + corr) * dt
        deps[1] = (lp[p, 4] + corr) * dt
        deps[2] = (lp[p, 8] + corr) * dt
        deps[3] = 0.5 * (lp[p, 1] + lp[p, 3]) * dt
        deps[4] = 0.5 * (lp[p, 5] + lp[p, 7]) * dt
        deps[5] = 0.5 * (lp[p, 2] + lp[p, 6]) * dt
        dgam[p] += stress_update_3d(kind, mp, deps, sig[p])
        vol[p] *= 1.0 + ev * dt
    return 0


contact_numba = _jit(_contact_loop)
step_numba = _jit(_step_loop)


# ----------------------------------------------------------------------------------------------------------------
# NumPy back-end (same operations, same order)
# ----------------------------------------------------------------------------------------------------------------
def contact_numpy(x, v, vol, size, ut, fpart, wp, body, kpen, mu, dt, out):
    """NumPy back-end of :func:`contact_numba` (same arguments; the same loop, not compiled)."""
    _contact_loop(x, v, vol, size, ut, fpart, wp, body, kpen, mu, dt, out)


def _weights_np(x, origin, h, nny, nnz):
    """Nodes (n, 27), weights (n, 27) and gradients (3, n, 27) in the loops' (a, b, c) order."""
    inv_h = 1.0 / h
    bx, wx, dx = bspline_np((x[:, 0] - origin[0]) * inv_h[0])
    by, wy, dy = bspline_np((x[:, 1] - origin[1]) * inv_h[1])
    bz, wz, dz = bspline_np((x[:, 2] - origin[2]) * inv_h[2])
    a, b, c = (i.ravel() for i in np.meshgrid(np.arange(3), np.arange(3), np.arange(3), indexing="ij"))
    nodes = ((bx[:, None] + a) * nny + (by[:, None] + b)) * nnz + (bz[:, None] + c)
    w = wx[:, a] * wy[:, b] * wz[:, c]
    grads = np.stack([dx[:, a] * wy[:, b] * wz[:, c] * inv_h[0], wx[:, a] * dy[:, b] * wz[:, c] * inv_h[1],
                      wx[:, a] * wy[:, b] * dz[:, c] * inv_h[2]])
    return nodes, w, grads


def _block3_np(x, origin, h, nny, nnz, size, size_z):
    """Vectorised :func:`_block3`."""
    cx, cy, cz = (np.floor((x[:, i] - origin[i]) * (1.0 / h[i])).astype(np.int64) // s
                  for i, s in enumerate((size, size, size_z)))
    return (cx * ((nny - 2) // size + 1) + cy) * ((nnz - 2) // size_z + 1) + cz


def _momentum_np(gp, flat, wm, v, cp, offs):
    """Particle → grid momentum ``Σ m_p N (v_p [+ C_p r])`` into ``gp`` (zeroed by the caller) in the loops'
    order (:func:`_carried3`); ``offs`` (3, n, 27) the node-minus-particle offsets r for APIC, None for the
    FLIP/PIC transfer."""
    for c in range(3):
        if offs is None:
            u = v[:, c:c + 1]
        else:
            u = v[:, c:c + 1] + cp[:, 3 * c:3 * c + 1] * offs[0] + cp[:, 3 * c + 1:3 * c + 2] * offs[1] \
                + cp[:, 3 * c + 2:3 * c + 3] * offs[2]
        np.add.at(gp[:, c], flat, (wm * u).ravel())


def step_numpy(x, v, m_in, m_w, vol, sig, dgam, fpart, origin, h, nny, nnz, fix, gy, dt, damp, flip, smooth,
               wcell, kind, mp, gm, gp, gf, gv, ga, apic, cp):
    """NumPy back-end of :func:`step_numba` (same arguments, results and return value)."""
    nnx = gm.shape[0] // (nny * nnz)
    rel = (x - origin) * (1.0 / h)
    upper = np.array([nnx, nny, nnz]) - 2.0
    if not np.all((rel >= 1.0) & (rel <= upper)):
        return 1
    nodes, w, grads = _weights_np(x, origin, h, nny, nnz)
    flat = nodes.ravel()
    gm[:] = 0.0
    gp[:] = 0.0
    gf[:] = 0.0
    wm = w * m_in[:, None]
    np.add.at(gm, flat, wm.ravel())
    offs = None
    if apic:  # node minus particle position, (3, n, 27)
        idx = (nodes // (nny * nnz), (nodes // nnz) % nny, nodes % nnz)
        offs = np.stack([origin[c] + idx[c] * h[c] - x[:, c:c + 1] for c in range(3)])
    _momentum_np(gp, flat, wm, v, cp, offs)
    g0, g1, g2 = grads
    vc = -vol[:, None]
    s = sig
    forces = (vc * (s[:, 0:1] * g0 + s[:, 3:4] * g1 + s[:, 5:6] * g2) + w * fpart[:, 0:1],
              vc * (s[:, 3:4] * g0 + s[:, 1:2] * g1 + s[:, 4:5] * g2) + w * (fpart[:, 1:2] + (m_w * gy)[:, None]),
              vc * (s[:, 5:6] * g0 + s[:, 4:5] * g1 + s[:, 2:3] * g2) + w * fpart[:, 2:3])
    for c in range(3):
        np.add.at(gf[:, c], flat, forces[c].ravel())
    has = gm > 0.0
    safe_m = np.where(has, gm, 1.0)[:, None]
    f = gf[:, :3] - damp * np.abs(gf[:, :3]) * np.sign(gp / safe_m)
    pnew = np.where(fix, 0.0, gp + dt * f)
    ga[:] = np.where(has[:, None], (pnew - gp) / (dt * safe_m), 0.0)
    gv[:] = np.where(has[:, None], pnew / safe_m, 0.0)
    n_p = x.shape[0]
    acc = np.zeros((n_p, 3))
    vel = np.zeros((n_p, 3))
    for k in range(27):
        nk = nodes[:, k]
        acc += w[:, k:k + 1] * ga[nk]
        vel += w[:, k:k + 1] * gv[nk]
    if apic:
        scaled = [offs[c] * (4.0 * (1.0 / h[c]) * (1.0 / h[c])) for c in range(3)]
        cp[:] = 0.0
        for k in range(27):
            nk = nodes[:, k]
            for r in range(3):
                wv = w[:, k] * gv[nk, r]
                for c in range(3):
                    cp[:, 3 * r + c] += wv * scaled[c][:, k]
        v[:] = vel
    else:
        v[:] = flip * (v + dt * acc) + (1.0 - flip) * vel
    gp[:] = 0.0
    _momentum_np(gp, flat, wm, v, cp, offs)
    gp[:] = np.where(has[:, None] & ~fix, gp / safe_m, 0.0)
    lp = np.zeros((n_p, 9))
    for k in range(27):
        nk = nodes[:, k]
        for r in range(3):
            for c in range(3):
                lp[:, 3 * r + c] += gp[nk, r] * grads[c, :, k]
    trl = lp[:, 0] + lp[:, 4] + lp[:, 8]
    gf[:, :4] = 0.0
    hsp, hoff = hat_grid3(smooth)
    if smooth == SMOOTH_NONE:
        ev = trl
    elif hsp > 0.0:
        u = ((x - origin) * (1.0 / h) - hoff) / hsp
        lo = np.floor(u).astype(np.int64)
        t = u - lo
        hats, wts = [], []
        for a in range(2):
            for b in range(2):
                for cc in range(2):
                    hats.append(((lo[:, 0] + a) * nny + (lo[:, 1] + b)) * nnz + (lo[:, 2] + cc))
                    wts.append(np.where(a, t[:, 0], 1.0 - t[:, 0]) * np.where(b, t[:, 1], 1.0 - t[:, 1])
                               * np.where(cc, t[:, 2], 1.0 - t[:, 2]))
        for n, wt in zip(hats, wts):
            np.add.at(gf[:, 0], n, wt * vol * trl)
            np.add.at(gf[:, 1], n, wt * vol)
        ev = np.zeros(n_p)
        for n, wt in zip(hats, wts):
            held = gf[n, 1] > 0.0
            ev = ev + np.where(held, wt * gf[n, 0] / np.where(held, gf[n, 1], 1.0), 0.0)
    elif smooth == SMOOTH_NODAL:
        wv = w * vol[:, None]
        np.add.at(gf[:, 0], flat, (wv * trl[:, None]).ravel())
        np.add.at(gf[:, 1], flat, wv.ravel())
        held = gf[:, 1] > 0.0
        node_ev = np.where(held, gf[:, 0] / np.where(held, gf[:, 1], 1.0), 0.0)
        ev = np.zeros(n_p)
        for k in range(27):
            nk = nodes[:, k]
            ev += np.where(held[nk], w[:, k] * node_ev[nk], 0.0)
    else:
        blk = _block3_np(x, origin, h, nny, nnz, *block_dims3(smooth))
        np.add.at(gf[:, 0], blk, vol * trl)
        np.add.at(gf[:, 1], blk, vol)
        ev = gf[blk, 0] / gf[blk, 1]
        if smooth == SMOOTH_BLOCK_CELL:
            cel = _block3_np(x, origin, h, nny, nnz, 1, 1)
            np.add.at(gf[:, 2], cel, vol * trl)
            np.add.at(gf[:, 3], cel, vol)
            ev = ev + wcell * (gf[cel, 2] / gf[cel, 3] - ev)
    corr = (ev - trl) / 3.0
    x += dt * vel
    deps = np.zeros(6)
    for p in range(n_p):
        _jaumann(sig[p], lp[p], dt)
        deps[0] = (lp[p, 0] + corr[p]) * dt
        deps[1] = (lp[p, 4] + corr[p]) * dt
        deps[2] = (lp[p, 8] + corr[p]) * dt
        deps[3] = 0.5 * (lp[p, 1] + lp[p, 3]) * dt
        deps[4] = 0.5 * (lp[p, 5] + lp[p, 7]) * dt
        deps[5] = 0.5 * (lp[p, 2] + lp[p, 6]) * dt
        dgam[p] += stress_update_3d(kind, mp, deps, sig[p])
    vol *= 1.0 + ev * dt
    return 0
