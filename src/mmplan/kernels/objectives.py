"""Compiled manipulability ``v = sqrt(det(Jr Jr^T))`` and its gradient ``grad_q v``
(the ``grad_q v`` of Eq. (20)), by the O(r) cumulative-sum form of
:meth:`mmplan.objectives.Manipulability.gradient`: a Cholesky path and, near a
singularity, a Householder QR path. Each equals numpy's result (``np.linalg.cholesky`` /
``np.linalg.qr`` and the explicit Hessian sum) up to round-off; and :func:`weighted_sum`,
Eq. (20)'s weighted sum of the objectives' null-space accelerations
(:mod:`mmplan.objectives`).
"""

from __future__ import annotations

import math

import numpy as np

from .lazy import kernel
from .linalg import cholesky_in_place, cholesky_solve_in_place

#: Relative bound on the squared Cholesky pivots of ``M = Jr Jr^T`` below which
#: :func:`manipulability_gradient` hands over to the QR path. Forming ``M`` squares the
#: condition number: a squared pivot ``p`` of ``M``'s largest diagonal entry costs about
#: ``eps / p`` relative accuracy in ``v`` and ``grad v``, so below this bound the QR
#: factorisation of ``Jr^T`` keeps the digits that ``M`` would lose.
MANIPULABILITY_QR_THRESHOLD = 1e-4


@kernel
def platform_frame_arm_jacobian(J: np.ndarray, R: np.ndarray, arm: np.ndarray) -> np.ndarray:
    """Arm columns of the world-aligned ``[J_v; J_w]`` (6, nv) in the platform frame:
    ``blockdiag(R^T, R^T) J[:, arm]``, (6, r); ``R`` the platform's world rotation."""
    r = arm.size
    Jp = np.empty((6, r))
    for c in range(r):
        col = arm[c]
        for block in range(0, 6, 3):
            for i in range(3):
                Jp[block + i, c] = (
                    R[0, i] * J[block, col]
                    + R[1, i] * J[block + 1, col]
                    + R[2, i] * J[block + 2, col]
                )
    return Jp


@kernel
def gradient_sum(
    Jp: np.ndarray,
    K: np.ndarray,
    rows: np.ndarray,
    chain: np.ndarray,
    v: float,
    chain_coordinates: np.ndarray,
    grad: np.ndarray,
) -> None:
    """``grad[chain_coordinates[i]] = v * sum_j K_j . dJr_j/dq_i`` over the arm chain.

    ``Jp``: platform-frame arm Jacobian (6, r); ``K = M^-1 Jr`` (m, r); ``rows``: task
    rows (m,); ``chain``: chain joints' columns in ``Jp`` (n,), in chain order. With
    ``P = [P_v; P_w]`` the six-row lift of ``K`` (zero outside ``rows``), ``v_j, w_j`` the
    columns of ``Jp``::

        dv/dq_i / v = w_i . ( sum_{j>=i} v_j x P_v,j + sum_{j>i} w_j x P_w,j )
                    + v_i . sum_{j<i} P_v,j x w_j
    """
    n = chain.size
    m = rows.size
    P = np.zeros((6, n))
    for a in range(n):
        for i in range(m):
            P[rows[i], a] = K[i, chain[a]]
    g = np.zeros(n)
    suffix = np.zeros(3)  # sum_{j>=i} v_j x P_v,j + sum_{j>i} w_j x P_w,j
    for a in range(n - 1, -1, -1):
        col = chain[a]
        vx, vy, vz = Jp[0, col], Jp[1, col], Jp[2, col]
        wx, wy, wz = Jp[3, col], Jp[4, col], Jp[5, col]
        px, py, pz = P[0, a], P[1, a], P[2, a]
        suffix[0] += vy * pz - vz * py
        suffix[1] += vz * px - vx * pz
        suffix[2] += vx * py - vy * px
        g[a] = wx * suffix[0] + wy * suffix[1] + wz * suffix[2]
        px, py, pz = P[3, a], P[4, a], P[5, a]
        suffix[0] += wy * pz - wz * py
        suffix[1] += wz * px - wx * pz
        suffix[2] += wx * py - wy * px
    prefix = np.zeros(3)  # sum_{j<i} P_v,j x w_j
    for a in range(n):
        col = chain[a]
        g[a] += Jp[0, col] * prefix[0] + Jp[1, col] * prefix[1] + Jp[2, col] * prefix[2]
        wx, wy, wz = Jp[3, col], Jp[4, col], Jp[5, col]
        px, py, pz = P[0, a], P[1, a], P[2, a]
        prefix[0] += py * wz - pz * wy
        prefix[1] += pz * wx - px * wz
        prefix[2] += px * wy - py * wx
    for a in range(n):
        grad[chain_coordinates[a]] = v * g[a]


@kernel
def manipulability_gradient(
    J: np.ndarray,
    R: np.ndarray,
    arm: np.ndarray,
    rows: np.ndarray,
    chain: np.ndarray,
    chain_coordinates: np.ndarray,
    grad: np.ndarray,
    with_gradient: bool,
) -> float:
    """``v = sqrt(det(Jr Jr^T))`` (pivots of the Cholesky factor of ``M = Jr Jr^T``) and,
    when ``with_gradient``, ``grad_q v`` written into ``grad`` (nv,) at the chain.

    ``Jr`` = ``rows`` of the platform-frame arm Jacobian (see
    :func:`platform_frame_arm_jacobian`). Returns -1 (``grad`` untouched) when ``M`` is
    not safely positive definite (a squared pivot below
    :data:`MANIPULABILITY_QR_THRESHOLD` of ``M``'s largest diagonal entry): the caller
    then uses a QR factorisation of Jr^T.
    """
    Jp = platform_frame_arm_jacobian(J, R, arm)
    m = rows.size
    r = arm.size
    M = np.empty((m, m))
    largest = 0.0
    for i in range(m):
        for j in range(i + 1):
            acc = 0.0
            for c in range(r):
                acc += Jp[rows[i], c] * Jp[rows[j], c]
            M[i, j] = acc
            M[j, i] = acc
        largest = max(largest, M[i, i])
    if not cholesky_in_place(M):
        return -1.0
    v = 1.0
    for i in range(m):
        if not M[i, i] * M[i, i] > MANIPULABILITY_QR_THRESHOLD * largest:
            return -1.0
        v *= M[i, i]
    if with_gradient:
        K = np.empty((m, r))
        column = np.empty(m)
        for c in range(r):
            for i in range(m):
                column[i] = Jp[rows[i], c]
            cholesky_solve_in_place(M, column)
            K[:, c] = column
        gradient_sum(Jp, K, rows, chain, v, chain_coordinates, grad)
    return v


@kernel
def manipulability_gradient_qr(
    J: np.ndarray,
    R: np.ndarray,
    arm: np.ndarray,
    rows: np.ndarray,
    chain: np.ndarray,
    chain_coordinates: np.ndarray,
    grad: np.ndarray,
    with_gradient: bool,
) -> float:
    """The near-singular path of :func:`manipulability_gradient`: Householder QR of
    ``Jr^T = Q R`` (r, m), so that ``M = R^T R`` is never formed (its condition number
    would be squared): ``v = |prod diag R|``, ``K = M^-1 Jr = R^-1 Q^T`` (back
    substitution), then :func:`gradient_sum`. Returns 0 (``grad`` untouched) when the
    task has more rows than the arm has joints or ``v`` is 0. Equals numpy's
    ``np.linalg.qr`` / ``solve_triangular`` result to round-off."""
    Jp = platform_frame_arm_jacobian(J, R, arm)
    m = rows.size
    r = arm.size
    if m > r:
        return 0.0
    A = np.empty((r, m))  # Jr^T, overwritten by R in its top m rows
    for c in range(r):
        for i in range(m):
            A[c, i] = Jp[rows[i], c]
    QT = np.eye(r)  # H_m ... H_1: its first m rows are Q^T
    u = np.empty(r)
    for k in range(m):
        norm = 0.0
        for i in range(k, r):
            norm += A[i, k] * A[i, k]
        norm = math.sqrt(norm)
        if norm == 0.0:
            return 0.0
        alpha = -norm if A[k, k] >= 0.0 else norm
        unorm = 0.0
        for i in range(k, r):
            u[i] = A[i, k]
        u[k] -= alpha
        for i in range(k, r):
            unorm += u[i] * u[i]
        unorm = math.sqrt(unorm)
        if unorm > 0.0:
            for i in range(k, r):
                u[i] /= unorm
            for c in range(k, m):  # A[k:, c] -= 2 u (u . A[k:, c])
                dot = 0.0
                for i in range(k, r):
                    dot += u[i] * A[i, c]
                for i in range(k, r):
                    A[i, c] -= 2.0 * u[i] * dot
            for c in range(r):  # QT[k:, c] -= 2 u (u . QT[k:, c])
                dot = 0.0
                for i in range(k, r):
                    dot += u[i] * QT[i, c]
                for i in range(k, r):
                    QT[i, c] -= 2.0 * u[i] * dot
    v = 1.0
    for i in range(m):
        v *= A[i, i]
    v = abs(v)
    if with_gradient and v > 0.0:
        K = np.empty((m, r))
        for c in range(r):  # R K[:, c] = Q^T[:, c], R upper triangular
            for i in range(m - 1, -1, -1):
                acc = QT[i, c]
                for p in range(i + 1, m):
                    acc -= A[i, p] * K[p, c]
                K[i, c] = acc / A[i, i]
        gradient_sum(Jp, K, rows, chain, v, chain_coordinates, grad)
    return v


@kernel
def weighted_sum(
    weights: np.ndarray,
    state_parts: np.ndarray,
    velocity_gains: np.ndarray,
    q_dot: np.ndarray,
    out: np.ndarray,
) -> None:
    """``out = sum_i w_i (g_i + d_i * q')`` (element-wise in the coordinates): Eq. (20)'s
    ``q0''`` from ``n >= 1`` objectives.

    Args:
        weights: ``w_i``, (n,). state_parts: ``g_i``, (n, nv). velocity_gains: ``d_i``,
            (n, nv). q_dot: ``q'``, (nv,). out: Output ``q0''``, (nv,).

    The sum starts from the first term (no ``0 +``), so the paper's pair
    ``alpha grad v + beta (-q_p')`` equals ``alpha grad v - beta q_p'`` to the bit.
    """
    n, nv = state_parts.shape
    for j in range(nv):
        acc = weights[0] * (state_parts[0, j] + velocity_gains[0, j] * q_dot[j])
        for i in range(1, n):
            acc += weights[i] * (state_parts[i, j] + velocity_gains[i, j] * q_dot[j])
        out[j] = acc
