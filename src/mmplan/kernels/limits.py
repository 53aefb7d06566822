"""Compiled joint bounds and DAQP buffers of :mod:`mmplan.limits`.

- :func:`viability_bounds`: Del Prete's viability bounds of one step (METHOD.md, "Beyond
  the paper", joint bounds), equal to the numpy form of ``tests/test_limits.py``.
- :func:`within_bounds`, :func:`within_rows`: does the closed form keep every box and row?
- :func:`qp_fill`, :func:`qp_rows`, :func:`qp_finish`: the data of the bounded QP of
  :mod:`mmplan.limits.bounded_solve` in DAQP's buffers, and its active set.
- :func:`distance_jacobians`: the collision rows' ``n^T (J_B(p_B) - J_A(p_A))``
  (:mod:`mmplan.collision.distances`).
"""

from __future__ import annotations

import math

from .lazy import kernel


@kernel
def _upper_bound(q, v, dt, q_max, v_max, a_max):
    """The upper bound of one coordinate (scalars; :mod:`mmplan.limits.joint_limits`)."""
    ub = min(a_max, (v_max - v) / dt)
    if math.isfinite(q_max):
        gap = q_max - q
        ub = min(ub, 2.0 * (gap - dt * v) / (dt * dt))
        disc = a_max * (a_max * dt * dt - 4.0 * dt * v + 8.0 * gap)
        if disc >= 0.0:
            ub = min(ub, (-(2.0 * v + a_max * dt) + math.sqrt(disc)) / (2.0 * dt))
        else:  # cannot stop before q_max any more: brake as hard as allowed
            ub = min(ub, -a_max)
    return ub


@kernel
def viability_bounds(q, q_dot, dt, lower, upper, velocity, acceleration, lb, ub):
    """Del Prete's viability bounds of a step ``dt`` from ``(q, q')`` (METHOD.md, "Beyond
    the paper"; :meth:`mmplan.limits.JointLimits.constraints`): writes ``lb, ub``
    (nv,); where ``lb > ub`` both take the bound that moves away from the nearer limit."""
    for i in range(q.size):
        qi, vi = q[i], q_dot[i]
        u = _upper_bound(qi, vi, dt, upper[i], velocity[i], acceleration[i])
        lo = -_upper_bound(-qi, -vi, dt, -lower[i], velocity[i], acceleration[i])
        if lo > u:  # move away from the nearer limit
            if upper[i] - qi < qi - lower[i]:
                lo = u
            else:
                u = lo
        lb[i] = lo
        ub[i] = u


@kernel
def within_bounds(x, lb, ub):
    """True when ``lb <= x <= ub`` elementwise (and ``x`` is not nan)."""
    for i in range(x.size):
        if not (lb[i] <= x[i] <= ub[i]):
            return False
    return True


@kernel
def qp_fill(q0, J, b_J, A, b_A, lb, ub, f, rows, upper, lower, n, inf):
    """The bounded QP's data (:mod:`mmplan.limits.bounded_solve`) in DAQP's buffers:
    ``f[:nv] = -q0``, ``rows = [J ...; A ...]``, variable bounds clipped to ``inf``
    (DAQP's infinity), equality rows ``-b_J, -b_A``."""
    m, nv = J.shape
    k = A.shape[0]
    for c in range(nv):
        f[c] = -q0[c]
        lower[c] = max(lb[c], -inf)
        upper[c] = min(ub[c], inf)
        for i in range(m):
            rows[i, c] = J[i, c]
        for i in range(k):
            rows[m + i, c] = A[i, c]
    for i in range(m):
        upper[n + i] = -b_J[i]
        lower[n + i] = -b_J[i]
    for i in range(k):
        upper[n + m + i] = -b_A[i]
        lower[n + m + i] = -b_A[i]


@kernel
def qp_finish(x, lam, lower, upper, active, warm, flag_active, flag_upper):
    """Active bounds (``lam != 0``) put exactly on their value, and the DAQP sense flags
    of the next warm start (``flag_active``, plus ``flag_upper`` at an upper bound)."""
    for c in range(x.size):
        active[c] = lam[c] != 0.0
        warm[c] = 0
        if active[c]:
            at_upper = abs(x[c] - upper[c]) <= abs(x[c] - lower[c])
            x[c] = upper[c] if at_upper else lower[c]
            warm[c] = flag_active | flag_upper if at_upper else flag_active


@kernel
def within_rows(G, x, row_lower, row_upper):
    """True when ``row_lower <= G x <= row_upper`` row by row (``G`` (r, nv); False
    for nan)."""
    r, nv = G.shape
    for i in range(r):
        acc = 0.0
        for c in range(nv):
            acc += G[i, c] * x[c]
        if not (row_lower[i] <= acc <= row_upper[i]):
            return False
    return True


@kernel
def qp_rows(G, row_lower, row_upper, rows, upper, lower, first, n, inf):
    """A limit's inequality rows in DAQP's buffers after the equality rows: ``rows[first
    + i, :nv] = G[i]`` (the slack columns stay 0) with bounds clipped to ``inf``."""
    r, nv = G.shape
    for i in range(r):
        for c in range(nv):
            rows[first + i, c] = G[i, c]
        lower[n + first + i] = max(row_lower[i], -inf)
        upper[n + first + i] = min(row_upper[i], inf)


@kernel
def distance_jacobians(J, support, joint_a, joint_b, point_a, point_b, normal, out):
    """``out[i] = n_i^T (J_B(p_B,i) - J_A(p_A,i))`` (r, nv) from the WORLD joint
    Jacobian ``J`` (6, nv): ``n^T J_X(p) = n^T J_v + (p x n)^T J_w`` on the coordinates
    that move the shape's joint (``support[joint]`` (njoints, nv), 1 or 0)."""
    r = normal.shape[0]
    nv = J.shape[1]
    for i in range(r):
        n0, n1, n2 = normal[i, 0], normal[i, 1], normal[i, 2]
        a0, a1, a2 = point_a[i, 0], point_a[i, 1], point_a[i, 2]
        b0, b1, b2 = point_b[i, 0], point_b[i, 1], point_b[i, 2]
        wa3, wa4, wa5 = a1 * n2 - a2 * n1, a2 * n0 - a0 * n2, a0 * n1 - a1 * n0
        wb3, wb4, wb5 = b1 * n2 - b2 * n1, b2 * n0 - b0 * n2, b0 * n1 - b1 * n0
        ja, jb = joint_a[i], joint_b[i]
        for c in range(nv):
            lin = n0 * J[0, c] + n1 * J[1, c] + n2 * J[2, c]
            vb = lin + wb3 * J[3, c] + wb4 * J[4, c] + wb5 * J[5, c]
            va = lin + wa3 * J[3, c] + wa4 * J[4, c] + wa5 * J[5, c]
            out[i, c] = vb * support[jb, c] - va * support[ja, c]
