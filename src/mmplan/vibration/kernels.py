"""Compiled arithmetic of one step of :func:`mmplan.vibration.simulate.simulate`.

:func:`contact_kinematics` is :meth:`CompliantModel.contact_kinematics` and
:func:`midpoint_step` the linearly implicit midpoint update of :mod:`.simulate` after
the RNEA / CRBA calls; they equal the numpy form (``tests/test_vibration.py`` checks
it) and replace some forty numpy calls of about a microsecond each per step.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ..interrupts import guard_numba

guard_numba()  # a stop signal during a kernel's load is raised after it
_jit = numba.njit(cache=True, nogil=True)


@_jit
def contact_kinematics(q_c, slots, points, z0, heights, G):
    """Fill ``heights`` (C,) with ``z_i(q_c)`` and ``G`` (C, n_c) with ``dz_i/dq_c``;
    ``slots`` (3,) holds the index in ``q_c`` of heave, roll, pitch (-1: not compliant)."""
    h = q_c[slots[0]] if slots[0] >= 0 else 0.0
    phi = q_c[slots[1]] if slots[1] >= 0 else 0.0
    psi = q_c[slots[2]] if slots[2] >= 0 else 0.0
    cf, sf, cp, sp = math.cos(phi), math.sin(phi), math.cos(psi), math.sin(psi)
    for i in range(points.shape[0]):
        x, y, z = points[i, 0], points[i, 1], points[i, 2]
        inner = z * cp - x * sp
        heights[i] = z0 + h + y * sf + cf * inner
        if slots[0] >= 0:
            G[i, slots[0]] = 1.0
        if slots[1] >= 0:
            G[i, slots[1]] = y * cf - sf * inner
        if slots[2] >= 0:
            G[i, slots[2]] = cf * (-z * sp - x * cp)


@_jit
def midpoint_step(
    q_c, v_c, a_prev, M, idx, bias, floor, floor_rate, slots, points, z0, k, c, rest,
    joint_k, joint_c, h, force,
):  # fmt: skip
    """One linearly implicit midpoint step (:mod:`.simulate`), in place on ``q_c``,
    ``v_c``, ``a_prev`` (n_c,); ``M`` the CRBA matrix (upper triangle), ``idx`` (n_c,)
    the compliant coordinates' ascending indices in it; ``bias`` = ``M_ca q_a'' + h_c``
    (n_c,); ``floor``, ``floor_rate`` (C,) [m, m/s]; ``joint_k``, ``joint_c`` (n_c,) the
    torsional springs on the coordinates themselves (a compliant mount; 0 elsewhere);
    ``force`` (C,) receives the contact forces [N]. Returns ``max |q_c|`` after the step
    (inf when a coordinate is not finite), for the divergence check."""
    nc = q_c.shape[0]
    C = points.shape[0]
    q_p = np.empty(nc)
    v_p = np.empty(nc)
    for j in range(nc):
        q_p[j] = q_c[j] + 0.5 * h * v_c[j]
        v_p[j] = v_c[j] + 0.5 * h * a_prev[j]
    heights = np.empty(C)
    G = np.zeros((C, nc))
    contact_kinematics(q_p, slots, points, z0, heights, G)
    A = np.empty((nc, nc))
    rhs = np.empty(nc)
    for r in range(nc):
        for s in range(nc):
            i, j = (r, s) if r <= s else (s, r)
            A[r, s] = M[idx[i], idx[j]]
    for r in range(nc):
        rhs[r] = -bias[r] - joint_k[r] * q_p[r] - joint_c[r] * (v_p[r] - 0.5 * h * a_prev[r])
        A[r, r] += 0.5 * h * joint_c[r] + 0.25 * h * h * joint_k[r]
    for i in range(C):
        rate = 0.0
        dz_prev = 0.0
        for j in range(nc):
            rate += G[i, j] * v_p[j]
            dz_prev += G[i, j] * a_prev[j]
        f = k[i] * (rest[i] - heights[i] + floor[i]) + c[i] * (floor_rate[i] - rate)
        force[i] = f
        for r in range(nc):
            rhs[r] += G[i, r] * (f + 0.5 * h * c[i] * dz_prev)
            for s in range(nc):
                A[r, s] += G[i, r] * G[i, s] * (0.5 * h * c[i] + 0.25 * h * h * k[i])
    a = np.linalg.solve(A, rhs)
    largest = 0.0
    for j in range(nc):
        q_c[j] += h * (v_c[j] + 0.5 * h * a[j])
        v_c[j] += h * a[j]
        a_prev[j] = a[j]
        if not (math.isfinite(q_c[j]) and math.isfinite(v_c[j])):
            return math.inf
        largest = max(largest, abs(q_c[j]))
    return largest
