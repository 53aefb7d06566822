"""Compiled joint bounds and DAQP buffers of :mod:`mmplan.limits`.

- :func:`viability_bounds`: Del Prete's viability bounds of one step (METHOD.md, "Beyond
  the paper", joint bounds), equal to the numpy form of ``tests/test_limits.py``.
- :func:`within_bounds`, :func:`within_rows`: does the closed form keep every box and row?
- :func:`qp_fill`, :func:`qp_rows`, :func:`qp_finish`: the data of the bounded QP of
  :mod:`mmplan.limits.bounded_solve` in DAQP's buffers, and its active set.
- :func:`viability_box`, :func:`within_step`, :func:`bounded_step`: the same with few
  arguments, and the right-hand side with the QP on the last active set in one call
  (:meth:`mmplan.limits.BoundedSolver.solve_step`).
- :func:`qp_warm`: the same QP solved on the last active set of bounds and accepted only
  where its optimality conditions hold strictly (else DAQP solves it).
- :func:`distance_jacobians`: the collision rows' ``n^T (J_B(p_B) - J_A(p_A))``
  (:mod:`mmplan.collision.distances`).
"""

from __future__ import annotations

import math

import numpy as np

from .generators import extended_rhs
from .lazy import entry_kernel, kernel
from .linalg import cholesky_in_place, cholesky_solve_in_place
from .viability import (  # noqa: F401  (re-exported: the limits' kernels)
    viability_admits,
    viability_bounds,
    viability_box,
)


@kernel
def within_step(x, lb, ub, G, row_lower, row_upper):
    """True when ``x`` (nv,) keeps the box (:func:`within_bounds`) and the rows
    (:func:`within_rows`)."""
    return within_bounds(x, lb, ub) and within_rows(G, x, row_lower, row_upper)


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


@entry_kernel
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
def _free_solve(C, lam, b_J, b_A, x, held, hinv):
    """:func:`qp_warm`'s equality-constrained solve: ``lam <- (C_F H_F^-1 C_F^T)^-1 lam``
    (``lam`` given as ``C x - d``) and ``x_F -= H_F^-1 C_F^T lam`` for the variables not
    ``held``, with one step of refinement (``C x = d`` to round-off); False when
    ``C_F`` lost rank (a Cholesky pivot below ``1e-12`` of the largest diagonal entry)."""
    p, n = C.shape
    m = b_J.size
    S = np.zeros((p, p))
    for i in range(p):
        for j in range(i + 1):
            acc = 0.0
            for c in range(n):
                if not held[c]:
                    acc += C[i, c] * C[j, c] * hinv[c]
            S[i, j] = acc
    scale = 0.0
    for i in range(p):
        scale = max(scale, S[i, i])
    for i in range(p):  # the upper triangle too: cholesky_in_place reads a symmetric S
        for j in range(i):
            S[j, i] = S[i, j]
    if not cholesky_in_place(S, 1e-12 * scale):
        return False
    cholesky_solve_in_place(S, lam)
    for c in range(n):  # x_F = t_F - H_F^-1 C_F^T lam
        if not held[c]:
            ct = 0.0
            for i in range(p):
                ct += C[i, c] * lam[i]
            x[c] -= hinv[c] * ct
    residual = np.empty(p)  # one step of refinement: C x = d to round-off
    for i in range(p):
        acc = b_J[i] if i < m else b_A[i - m]
        for c in range(n):
            acc += C[i, c] * x[c]
        residual[i] = acc
    cholesky_solve_in_place(S, residual)
    for i in range(p):
        lam[i] += residual[i]
    for c in range(n):
        if not held[c]:
            ct = 0.0
            for i in range(p):
                ct += C[i, c] * residual[i]
            x[c] -= hinv[c] * ct
    return True


@kernel
def qp_warm(
    q0,
    J,
    b_J,
    A,
    b_A,
    lb,
    ub,
    G,
    row_lower,
    row_upper,
    weight,
    warm,
    flag_upper,
    q_ddot,
    slack,
    active,
):
    """The bounded QP of :mod:`mmplan.limits.bounded_solve` on a guessed active set:
    the bounds flagged in ``warm`` (nv,) (DAQP sense flags, ``flag_upper`` set: at the
    upper bound) held, the rows ``G`` (r, nv) left free. ``weight`` > 0 is the relaxed
    problem (task slack ``s`` of weight ``W``), 0 the hard one. With ``F`` the free
    variables, ``C`` the equality rows ``[J (I); A]`` and ``H`` the diagonal cost::

        x_F = t_F - H_F^-1 C_F^T lam,   (C_F H_F^-1 C_F^T) lam = C t - d

    (``t``: ``q0''`` and zero slack, the held bounds in place), one Cholesky solve. True,
    with ``q_ddot`` (nv,), ``slack`` (m,), ``active`` (nv,) written and ``warm`` left
    with the active bounds' flags (the next warm start), when it is the QP's
    minimiser: every free variable within its bounds, every row kept and every held
    bound's multiplier of the right sign (``g = H (x - t) + C^T lam``: >= 0 at a lower
    bound, <= 0 at an upper one), with no tolerance, so that DAQP started on the
    same set would stop there at once. False where any fails or ``C_F`` lost rank."""
    m, nv = J.shape
    k = A.shape[0]
    p = m + k
    relaxed = weight > 0.0
    n = nv + m if relaxed else nv
    x = np.empty(n)
    held = np.zeros(n, dtype=np.bool_)
    hinv = np.ones(n)
    for c in range(nv):
        x[c] = q0[c]
        if warm[c] != 0:
            held[c] = True
            x[c] = ub[c] if warm[c] & flag_upper else lb[c]
            if not math.isfinite(x[c]):
                return False
    for c in range(nv, n):
        x[c] = 0.0
        hinv[c] = 1.0 / weight
    C = np.zeros((p, n))
    rhs = np.empty(p)
    for i in range(m):
        for c in range(nv):
            C[i, c] = J[i, c]
        if relaxed:
            C[i, nv + i] = 1.0
        rhs[i] = b_J[i]
    for i in range(k):
        for c in range(nv):
            C[m + i, c] = A[i, c]
        rhs[m + i] = b_A[i]
    for i in range(p):  # C x - d with d = -b
        acc = rhs[i]
        for c in range(n):
            acc += C[i, c] * x[c]
        rhs[i] = acc
    lam = rhs
    if not _free_solve(C, lam, b_J, b_A, x, held, hinv):
        return False
    for c in range(n):
        if held[c]:
            ct = 0.0
            for i in range(p):
                ct += C[i, c] * lam[i]
            g = (x[c] - q0[c]) + ct
            if warm[c] & flag_upper:
                if not g <= 0.0:
                    return False
            elif not g >= 0.0:
                return False
            active[c] = g != 0.0
        elif c < nv:
            if not (lb[c] <= x[c] <= ub[c]):
                return False
            active[c] = False
    r = G.shape[0]
    for i in range(r):
        acc = 0.0
        for c in range(nv):
            acc += G[i, c] * x[c]
        if not (row_lower[i] <= acc <= row_upper[i]):
            return False
    for c in range(nv):
        q_ddot[c] = x[c]
        if not active[c]:
            warm[c] = 0
    for i in range(m):
        slack[i] = x[nv + i] if relaxed else 0.0
    return True


@entry_kernel
def bounded_step(
    lb,
    ub,
    G,
    row_lower,
    row_upper,
    drift,
    error_rate,
    error,
    A_drift,
    residual,
    Lv,
    Ll,
    Lc,
    q0,
    J,
    A,
    weight,
    warm,
    flag_upper,
    b_J,
    b_A,
    q_ddot,
    slack,
    active,
):
    """``b_J, b_A`` of Eq. (13) (:func:`mmplan.kernels.generators.extended_rhs`) of an
    evaluation whose closed form breaks a bound or row, and True when :func:`qp_warm`
    solves its QP on the last active set (``q_ddot, slack, active``; False: DAQP must;
    ``weight < 0``: not tried)."""
    extended_rhs(drift, error_rate, error, A_drift, residual, Lv, Ll, Lc, b_J, b_A)
    if weight < 0.0:  # the last active set not to be tried
        return False
    return qp_warm(
        q0,
        J,
        b_J,
        A,
        b_A,
        lb,
        ub,
        G,
        row_lower,
        row_upper,
        weight,
        warm,
        flag_upper,
        q_ddot,
        slack,
        active,
    )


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
