"""Compiled analytic drift of the collision rows (:mod:`mmplan.collision.drift`).

- :func:`joint_motion`: the WORLD twist ``V_j`` of every joint and its time derivative
  ``A_j`` at ``q'' = 0`` (spatial acceleration), from the WORLD joint Jacobian.
- :func:`analytic_drift`: each pair's core features, the drift ``c`` of its distance
  and whether the pair has a supported pair of features.

Shape kinds (:data:`SPHERE` ...) and feature types (:data:`POINT` ...) are documented in
:mod:`mmplan.collision.drift`.
"""

from __future__ import annotations

import math

from .lazy import entry_kernel, kernel

#: Shape kinds of the table (``kind``).
UNSUPPORTED, SPHERE, CAPSULE, CYLINDER, POLYTOPE, PLANE = 0, 1, 2, 3, 4, 5

#: Core feature types.
NONE, POINT, LINE, FACE = 0, 1, 2, 3

#: A hull vertex within this [m] of the support height is in the support set.
SUPPORT_TOLERANCE = 1e-7

#: Witness points this close [m] to a capsule's or cylinder's end are at the end.
END_TOLERANCE = 1e-9

#: Largest ``|(c_B - c_A) - D n|`` [m] of a consistent pair of core features.
CORE_TOLERANCE = 1e-6

#: Largest ``|n . e|`` of a line feature perpendicular to the normal.
ORTHOGONAL_TOLERANCE = 1e-6

#: Smallest ``|e_A x e_B|`` of two lines that are not parallel.
PARALLEL_TOLERANCE = 1e-3


@entry_kernel
def joint_motion(q_dot, J, joints, V, A):
    """``V[j]`` (6,) = ``(v_o, w)``: the WORLD twist of joint ``j`` (velocity of the body
    point at the world origin, angular velocity) and ``A[j]`` (6,) its time derivative
    at ``q'' = 0``: ``V_j = V_parent + S_j q'_k``, ``A_j = A_parent + (V_j x S_j) q'_k``
    with ``S_j = J[:, k]``, ``(parent, k) = joints[j]`` (the motion cross product
    ``(v, w) x (v2, w2) = (w x v2 + v x w2, w x w2)``; ``d S_j / dt = V_j x S_j``). Row 0
    (the world) is zero; parents come first."""
    for r in range(6):
        V[0, r] = 0.0
        A[0, r] = 0.0
    for j in range(1, joints.shape[0]):
        i, k = joints[j, 0], joints[j, 1]
        s = q_dot[k]
        for r in range(6):
            V[j, r] = V[i, r] + J[r, k] * s
        vx, vy, vz, wx, wy, wz = V[j, 0], V[j, 1], V[j, 2], V[j, 3], V[j, 4], V[j, 5]
        sx, sy, sz, tx, ty, tz = J[0, k], J[1, k], J[2, k], J[3, k], J[4, k], J[5, k]
        A[j, 0] = A[i, 0] + (wy * sz - wz * sy + vy * tz - vz * ty) * s
        A[j, 1] = A[i, 1] + (wz * sx - wx * sz + vz * tx - vx * tz) * s
        A[j, 2] = A[i, 2] + (wx * sy - wy * sx + vx * ty - vy * tx) * s
        A[j, 3] = A[i, 3] + (wy * tz - wz * ty) * s
        A[j, 4] = A[i, 4] + (wz * tx - wx * tz) * s
        A[j, 5] = A[i, 5] + (wx * ty - wy * tx) * s


@kernel
def _feature(shape, point, out_dir, shape_int, shape_float, Rs, ps, verts, core, line):
    """Core feature of shape ``shape`` at its witness ``point`` (3,) with the outward
    unit direction ``out_dir`` (3,) (toward the other shape), world pose ``(Rs, ps)``:
    returns ``(type, rho)`` and writes the core point ``core`` (3,) and, for a line, its
    unit direction ``line`` (3,) (world). ``NONE``: not supported here."""
    k = shape_int[shape, 1]
    # the witness and outward direction in the shape's frame
    pl0 = pl1 = pl2 = 0.0
    ul0 = ul1 = ul2 = 0.0
    for r in range(3):
        dp = point[r] - ps[r]
        pl0 += Rs[r, 0] * dp
        pl1 += Rs[r, 1] * dp
        pl2 += Rs[r, 2] * dp
        ul0 += Rs[r, 0] * out_dir[r]
        ul1 += Rs[r, 1] * out_dir[r]
        ul2 += Rs[r, 2] * out_dir[r]
    if k == SPHERE:
        for r in range(3):
            core[r] = ps[r]
        return POINT, shape_float[shape, 0]
    if k == PLANE:
        for r in range(3):
            core[r] = point[r]
        return FACE, 0.0
    if k == CAPSULE:
        rad, half = shape_float[shape, 0], shape_float[shape, 1]
        s = pl2 - rad * ul2  # axial coordinate of the core point
        if abs(s) < half - END_TOLERANCE:
            for r in range(3):
                core[r] = point[r] - rad * out_dir[r]
                line[r] = Rs[r, 2]
            return LINE, rad
        end = half if s > 0.0 else -half
        for r in range(3):
            core[r] = ps[r] + Rs[r, 2] * end
        return POINT, rad
    if k == CYLINDER:
        rad, half = shape_float[shape, 0], shape_float[shape, 1]
        radial = math.sqrt(pl0 * pl0 + pl1 * pl1)
        if abs(pl2) < half - END_TOLERANCE and abs(ul2) < ORTHOGONAL_TOLERANCE:
            for r in range(3):
                core[r] = point[r] - rad * out_dir[r]
                line[r] = Rs[r, 2]
            return LINE, rad
        if radial < rad - END_TOLERANCE and abs(ul2) > 1.0 - ORTHOGONAL_TOLERANCE:
            for r in range(3):
                core[r] = point[r]
            return FACE, 0.0
        return NONE, 0.0
    if k == POLYTOPE:
        return _polytope_feature(shape, point, ul0, ul1, ul2, shape_int, verts, Rs, ps, core, line)
    return NONE, 0.0


@kernel
def _polytope_feature(shape, point, ul0, ul1, ul2, shape_int, verts, Rs, ps, core, line):
    """:func:`_feature` of a box or hull: its support set in the outward direction
    ``(ul0, ul1, ul2)`` of the shape's frame is one vertex (``POINT``), vertices on one
    line (``LINE``, along the set's farthest two) or else a ``FACE``."""
    m = shape_int[shape, 2]
    top = -math.inf
    for i in range(m):
        h = verts[shape, i, 0] * ul0 + verts[shape, i, 1] * ul1 + verts[shape, i, 2] * ul2
        if h > top:
            top = h
    first, count = -1, 0
    for i in range(m):
        h = verts[shape, i, 0] * ul0 + verts[shape, i, 1] * ul1 + verts[shape, i, 2] * ul2
        if h >= top - SUPPORT_TOLERANCE:
            count += 1
            if first < 0:
                first = i
    if count == 1:
        for r in range(3):
            core[r] = (
                ps[r]
                + Rs[r, 0] * verts[shape, first, 0]
                + Rs[r, 1] * verts[shape, first, 1]
                + Rs[r, 2] * verts[shape, first, 2]
            )
        return POINT, 0.0
    # the support set's farthest vertex from the first: the edge (or a face's diagonal)
    far, best = first, 0.0
    for i in range(m):
        h = verts[shape, i, 0] * ul0 + verts[shape, i, 1] * ul1 + verts[shape, i, 2] * ul2
        if h >= top - SUPPORT_TOLERANCE:
            e0 = verts[shape, i, 0] - verts[shape, first, 0]
            e1 = verts[shape, i, 1] - verts[shape, first, 1]
            e2 = verts[shape, i, 2] - verts[shape, first, 2]
            dist = e0 * e0 + e1 * e1 + e2 * e2
            if dist > best:
                far, best = i, dist
    length = math.sqrt(best)
    if length < SUPPORT_TOLERANCE:
        return NONE, 0.0
    e0 = (verts[shape, far, 0] - verts[shape, first, 0]) / length
    e1 = (verts[shape, far, 1] - verts[shape, first, 1]) / length
    e2 = (verts[shape, far, 2] - verts[shape, first, 2]) / length
    for i in range(m):  # a support vertex off the edge's line: a face
        h = verts[shape, i, 0] * ul0 + verts[shape, i, 1] * ul1 + verts[shape, i, 2] * ul2
        if h >= top - SUPPORT_TOLERANCE:
            f0 = verts[shape, i, 0] - verts[shape, first, 0]
            f1 = verts[shape, i, 1] - verts[shape, first, 1]
            f2 = verts[shape, i, 2] - verts[shape, first, 2]
            along = f0 * e0 + f1 * e1 + f2 * e2
            off = f0 * f0 + f1 * f1 + f2 * f2 - along * along
            if off > SUPPORT_TOLERANCE * SUPPORT_TOLERANCE:
                for r in range(3):
                    core[r] = point[r]
                return FACE, 0.0
    for r in range(3):
        core[r] = point[r]
        line[r] = Rs[r, 0] * e0 + Rs[r, 1] * e1 + Rs[r, 2] * e2
    return LINE, 0.0


@kernel
def _cross(a, b, out):
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@kernel
def _point_motion(V, A, j, x, v, a):
    """Velocity ``v`` and classical acceleration ``a`` (3,) at ``q'' = 0`` of the world
    point ``x`` (3,) fixed to joint ``j``'s body: ``v = v_o + w x x``, ``a = a_o + dw x x
    + w x v`` (twist ``V[j]``, its derivative ``A[j]``)."""
    wx, wy, wz = V[j, 3], V[j, 4], V[j, 5]
    v[0] = V[j, 0] + wy * x[2] - wz * x[1]
    v[1] = V[j, 1] + wz * x[0] - wx * x[2]
    v[2] = V[j, 2] + wx * x[1] - wy * x[0]
    a[0] = A[j, 0] + A[j, 4] * x[2] - A[j, 5] * x[1] + wy * v[2] - wz * v[1]
    a[1] = A[j, 1] + A[j, 5] * x[0] - A[j, 3] * x[2] + wz * v[0] - wx * v[2]
    a[2] = A[j, 2] + A[j, 3] * x[1] - A[j, 4] * x[0] + wx * v[1] - wy * v[0]


@kernel
def _pair_features(pair, n, point_a, point_b, shape_int, shape_float, verts, R, p, scratch):
    """:func:`_feature` of both shapes of ``pair`` (2,) at their witness points (normal
    ``n`` from A to B; joint frames ``(R, p)``): ``(type_a, type_b, rho_a, rho_b)``, the
    core points in ``scratch[4], scratch[5]``, line directions in ``scratch[6], [7]``."""
    Rs = scratch[0:3]
    ps = scratch[3]
    ca, cb = scratch[4], scratch[5]
    la, lb = scratch[6], scratch[7]
    out = scratch[12]
    types = (NONE, NONE)
    rho_a = rho_b = 0.0
    for side in range(2):
        s = pair[side]
        j = shape_int[s, 0]
        for r in range(3):  # the shape's world pose: joint frame * placement
            ps[r] = p[j, r]
            for k in range(3):
                ps[r] += R[j, r, k] * shape_float[s, 11 + k]
                acc = 0.0
                for m in range(3):
                    acc += R[j, r, m] * shape_float[s, 2 + 3 * m + k]
                Rs[r, k] = acc
        sign = 1.0 if side == 0 else -1.0
        for r in range(3):
            out[r] = sign * n[r]
        if side == 0:
            t, rho_a = _feature(s, point_a, out, shape_int, shape_float, Rs, ps, verts, ca, la)
            types = (t, NONE)
        else:
            t, rho_b = _feature(s, point_b, out, shape_int, shape_float, Rs, ps, verts, cb, lb)
            types = (types[0], t)
    return types[0], types[1], rho_a, rho_b


@kernel
def _normal_rate(ta, tb, n, D, dv0, dv1, dv2, n_dv, V, A, ja, jb, scratch):
    """The normal's rate ``n'`` into ``scratch[13]`` for core features ``ta, tb`` a
    distance ``D`` apart (relative velocity ``dv`` of the core points, ``n_dv = n . dv``;
    twists ``V``, their rates ``A``; bodies ``ja, jb``); False where the pair is not one
    of the isolated cases (then :func:`analytic_drift` leaves its NaN). The point motions
    ``scratch[8:12]`` are those of the core points on return."""
    ps = scratch[3]
    ca, cb = scratch[4], scratch[5]
    la, lb = scratch[6], scratch[7]
    va, aa, vb, ab = scratch[8], scratch[9], scratch[10], scratch[11]
    out, dn = scratch[12], scratch[13]
    if ta == POINT and tb == POINT:
        if D <= CORE_TOLERANCE:
            return False
        dn[0] = (dv0 - n_dv * n[0]) / D
        dn[1] = (dv1 - n_dv * n[1]) / D
        dn[2] = (dv2 - n_dv * n[2]) / D
    elif (ta == POINT and tb == LINE) or (ta == LINE and tb == POINT):
        if D <= CORE_TOLERANCE:
            return False
        e = lb if tb == LINE else la
        jl = jb if tb == LINE else ja
        if abs(n[0] * e[0] + n[1] * e[1] + n[2] * e[2]) > ORTHOGONAL_TOLERANCE:
            return False
        # e' = w x e of the line's body; n' = (dv_perp - D (e' . n) e) / D
        wx, wy, wz = V[jl, 3], V[jl, 4], V[jl, 5]
        de0 = wy * e[2] - wz * e[1]
        de1 = wz * e[0] - wx * e[2]
        de2 = wx * e[1] - wy * e[0]
        e_dv = e[0] * dv0 + e[1] * dv1 + e[2] * dv2
        de_n = de0 * n[0] + de1 * n[1] + de2 * n[2]
        dn[0] = (dv0 - n_dv * n[0] - e_dv * e[0]) / D - de_n * e[0]
        dn[1] = (dv1 - n_dv * n[1] - e_dv * e[1]) / D - de_n * e[1]
        dn[2] = (dv2 - n_dv * n[2] - e_dv * e[2]) / D - de_n * e[2]
    elif (ta == POINT and tb == FACE) or (ta == FACE and tb == POINT):
        jf = jb if tb == FACE else ja  # the normal is fixed to the face's body
        wx, wy, wz = V[jf, 3], V[jf, 4], V[jf, 5]
        dn[0] = wy * n[2] - wz * n[1]
        dn[1] = wz * n[0] - wx * n[2]
        dn[2] = wx * n[1] - wy * n[0]
    elif ta == LINE and tb == LINE:
        _cross(la, lb, out)  # u = e_A x e_B
        norm = math.sqrt(out[0] ** 2 + out[1] ** 2 + out[2] ** 2)
        if norm < PARALLEL_TOLERANCE:
            return False
        sign = 1.0 if out[0] * n[0] + out[1] * n[1] + out[2] * n[2] > 0.0 else -1.0
        # u' = (w_A x e_A) x e_B + e_A x (w_B x e_B), into va / vb (free now)
        for r in range(3):
            aa[r] = V[ja, 3 + r]
            ab[r] = V[jb, 3 + r]
        _cross(aa, la, va)
        _cross(va, lb, ps)
        _cross(ab, lb, vb)
        _cross(la, vb, va)
        for r in range(3):
            out[r] = ps[r] + va[r]
        u_n = out[0] * n[0] + out[1] * n[1] + out[2] * n[2]
        for r in range(3):
            dn[r] = sign * (out[r] - u_n * n[r]) / norm
        # the lines' directions must be perpendicular to the normal
        if (
            abs(n[0] * la[0] + n[1] * la[1] + n[2] * la[2]) > ORTHOGONAL_TOLERANCE
            or abs(n[0] * lb[0] + n[1] * lb[1] + n[2] * lb[2]) > ORTHOGONAL_TOLERANCE
        ):
            return False
        # the accelerations were overwritten: recompute them
        _point_motion(V, A, ja, ca, va, aa)
        _point_motion(V, A, jb, cb, vb, ab)
    else:
        return False  # a line or face against a face: not isolated features
    return True


@entry_kernel
def analytic_drift(
    q_dot, J, joints, index, pairs, distance, point_a, point_b, normal,
    shape_int, shape_float, verts, R, p, motion, scratch, c,
):  # fmt: skip
    """Drift ``c[i]`` [m/s^2] of pair ``index[i]`` (shapes ``pairs[index[i]]``, coal's
    ``distance``, witness points and ``normal``), NaN where its core features are not a
    supported, consistent pair (the caller then differences ``d'``), at ``q'`` (nv,)
    with the WORLD joint Jacobian ``J`` (6, nv), joint frames ``(R, p)`` (nj, 3, 3),
    (nj, 3) and ``joints`` (nj, 2): parent and coordinate of each joint. Shapes
    (:class:`mmplan.collision.drift.ShapeTable`): ``shape_int`` (ns, 3) joint, kind,
    vertex count; ``shape_float`` (ns, 14) radius, half length, placement rotation (row
    major) and translation in the joint's frame; ``verts`` (ns, mv, 3). ``motion`` (2,
    nj, 6), ``scratch`` (14, 3): work space. Returns how many pairs are supported."""
    V, A = motion[0], motion[1]
    joint_motion(q_dot, J, joints, V, A)
    ca, cb = scratch[4], scratch[5]  # core points (:func:`_pair_features`)
    va, aa, vb, ab = scratch[8], scratch[9], scratch[10], scratch[11]
    dn = scratch[13]  # n' (:func:`_normal_rate`)
    good = 0
    for i in range(index.shape[0]):
        c[i] = math.nan
        n = normal[i]
        ta, tb, rho_a, rho_b = _pair_features(
            pairs[index[i]], n, point_a[i], point_b[i], shape_int, shape_float, verts, R, p, scratch
        )
        if ta == NONE or tb == NONE:
            continue
        D = distance[i] + rho_a + rho_b
        # consistency: the core points are D n apart
        gap = 0.0
        for r in range(3):
            e = cb[r] - ca[r] - D * n[r]
            gap += e * e
        if math.sqrt(gap) > CORE_TOLERANCE:
            continue
        ja, jb = shape_int[pairs[index[i], 0], 0], shape_int[pairs[index[i], 1], 0]
        _point_motion(V, A, ja, ca, va, aa)
        _point_motion(V, A, jb, cb, vb, ab)
        dv0, dv1, dv2 = vb[0] - va[0], vb[1] - va[1], vb[2] - va[2]
        n_dv = n[0] * dv0 + n[1] * dv1 + n[2] * dv2
        if not _normal_rate(ta, tb, n, D, dv0, dv1, dv2, n_dv, V, A, ja, jb, scratch):
            continue
        n_da = n[0] * (ab[0] - aa[0]) + n[1] * (ab[1] - aa[1]) + n[2] * (ab[2] - aa[2])
        dn_dv = dn[0] * dv0 + dn[1] * dv1 + dn[2] * dv2
        dn2 = dn[0] * dn[0] + dn[1] * dn[1] + dn[2] * dn[2]
        c[i] = n_da + 2.0 * dn_dv - D * dn2
        good += 1
    return good
