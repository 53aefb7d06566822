"""Compiled per-step parts of the collision rows (:mod:`mmplan.collision`).

- :func:`joint_frames`: forward kinematics of a chain of one-coordinate joints
  (revolute or prismatic about a fixed axis of the joint frame), the world rotation and
  position of every joint; the bounding-sphere prefilter reads them.
- :func:`sphere_candidates`: the prefilter itself: each pair's bounding-sphere lower
  bound of its distance and the pairs below the detection distance.
- :func:`distance_bounds`: ``lb_d`` of :func:`mmplan.collision.constraints.distance_bounds`
  elementwise (the same operations in the same order: the same bits).
- :func:`central_drift`: the drift of a central difference of ``d'`` and the pairs
  where it has a kink (:meth:`mmplan.collision.CollisionConstraints.drift`).
"""

from __future__ import annotations

import math

from .lazy import entry_kernel

#: ``kind`` of :func:`joint_frames`: rotation about the axis.
REVOLUTE = 0

#: ``kind`` of :func:`joint_frames`: translation along the axis.
PRISMATIC = 1


@entry_kernel
def joint_frames(q, parent, kind, axis, index, R0, p0, R, p, W):
    """World rotation ``R[j]`` (3, 3) and position ``p[j]`` (3,) of joints ``j >= 1``
    at coordinates ``q``: ``M_j = M_parent[j] * M0_j * exp(axis_j q[index[j]])``, with
    ``M0_j = (R0[j], p0[j])`` the joint's placement in its parent's frame and the motion
    a rotation (Rodrigues) or a translation along the unit ``axis[j]`` of the joint frame.
    ``R[0]``, ``p[0]`` (the world) are the caller's (identity, zero). Parents come before
    their children (Pinocchio's joint order). ``W`` (3, 3): scratch."""
    for j in range(1, parent.shape[0]):
        i = parent[j]
        # pose of the joint frame before its motion: M_parent * M0 (W, p[j])
        for r in range(3):
            for k in range(3):
                W[r, k] = (
                    R[i, r, 0] * R0[j, 0, k] + R[i, r, 1] * R0[j, 1, k] + R[i, r, 2] * R0[j, 2, k]
                )
            p[j, r] = p[i, r] + (
                R[i, r, 0] * p0[j, 0] + R[i, r, 1] * p0[j, 1] + R[i, r, 2] * p0[j, 2]
            )
        x = q[index[j]]
        u0, u1, u2 = axis[j, 0], axis[j, 1], axis[j, 2]
        if kind[j] == REVOLUTE:
            c, s = math.cos(x), math.sin(x)
            t = 1.0 - c
            M00, M01, M02 = c + t * u0 * u0, t * u0 * u1 - s * u2, t * u0 * u2 + s * u1
            M10, M11, M12 = t * u0 * u1 + s * u2, c + t * u1 * u1, t * u1 * u2 - s * u0
            M20, M21, M22 = t * u0 * u2 - s * u1, t * u1 * u2 + s * u0, c + t * u2 * u2
            for r in range(3):
                w0, w1, w2 = W[r, 0], W[r, 1], W[r, 2]
                R[j, r, 0] = w0 * M00 + w1 * M10 + w2 * M20
                R[j, r, 1] = w0 * M01 + w1 * M11 + w2 * M21
                R[j, r, 2] = w0 * M02 + w1 * M12 + w2 * M22
        else:
            for r in range(3):
                R[j, r, 0], R[j, r, 1], R[j, r, 2] = W[r, 0], W[r, 1], W[r, 2]
                p[j, r] += x * (W[r, 0] * u0 + W[r, 1] * u1 + W[r, 2] * u2)


@entry_kernel
def sphere_candidates(
    R,
    p,
    joint,
    center,
    radius,
    pair_a,
    pair_b,
    plane,
    plane_normal,
    plane_offset,
    detection,
    world,
    gap,
    out,
):
    """The bounding-sphere prefilter: ``gap[k]`` (npairs,) the lower bound of pair k's
    distance, ``|c_B - c_A| - r_A - r_B`` with the sphere centres ``c = R[joint] center
    + p[joint]`` (``world`` (nshapes, 3) receives them), or for a plane B (the half-space
    ``n^T x <= offset``) ``n^T c_A - offset - r_A``; ``out[:count]`` the pairs with
    ``gap < detection`` in order. Returns ``count``."""
    for g in range(joint.shape[0]):
        j = joint[g]
        for r in range(3):
            world[g, r] = (
                R[j, r, 0] * center[g, 0] + R[j, r, 1] * center[g, 1] + R[j, r, 2] * center[g, 2]
            ) + p[j, r]
    count = 0
    for k in range(pair_a.shape[0]):
        a, b = pair_a[k], pair_b[k]
        if plane[b]:
            height = (
                world[a, 0] * plane_normal[b, 0]
                + world[a, 1] * plane_normal[b, 1]
                + world[a, 2] * plane_normal[b, 2]
            )
            value = height - plane_offset[b] - radius[a]
        else:
            d0 = world[b, 0] - world[a, 0]
            d1 = world[b, 1] - world[a, 1]
            d2 = world[b, 2] - world[a, 2]
            value = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2) - radius[a] - radius[b]
        gap[k] = value
        if value < detection:
            out[count] = k
            count += 1
    return count


@entry_kernel
def distance_bounds(d, d_dot, dt, d_s, a_d, out):
    """``out[i] = lb_d`` of pair i (the viability and one-step bounds of
    :func:`mmplan.collision.constraints.distance_bounds`, in its operation order)."""
    for i in range(d.shape[0]):
        v = d_dot[i]
        gap = d[i] - d_s[i]
        one_step = 2.0 * (-gap - dt * v) / (dt * dt)
        a = a_d
        if v < 0.0 and gap > 0.0 and v * v > 2.0 * a_d * gap:
            a = v * v / (2.0 * gap)
        disc = a * (a * dt * dt + 4.0 * dt * v + 8.0 * gap)
        if disc >= 0.0:
            viable = (a * dt - 2.0 * v - math.sqrt(max(disc, 0.0))) / (2.0 * dt)
        else:
            viable = -v / dt
        out[i] = max(one_step, viable)


@entry_kernel
def central_drift(rate_plus, rate_minus, d_dot, h, tolerance, c, kink):
    """``c[i] = (rate_plus[i] - rate_minus[i]) / (2 h)`` and ``kink[i]``: the one-sided
    differences of ``d'`` disagree, ``|rate_plus - 2 d' + rate_minus| / h > tolerance +
    0.1 |c|``. Returns the number of kinks."""
    count = 0
    for i in range(c.shape[0]):
        c[i] = (rate_plus[i] - rate_minus[i]) / (2.0 * h)
        kink[i] = abs(rate_plus[i] - 2.0 * d_dot[i] + rate_minus[i]) / h > tolerance + 0.1 * abs(
            c[i]
        )
        count += kink[i]
    return count
