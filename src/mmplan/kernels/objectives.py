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

#: Scratch of :func:`gradient_sum_into`: this many floats per chain joint, plus 6.
GRADIENT_SUM_WORK = 7


@kernel
def platform_frame_arm_jacobian(J: np.ndarray, R: np.ndarray, arm: np.ndarray) -> np.ndarray:
    """Arm columns of the world-aligned ``[J_v; J_w]`` (6, nv) in the platform frame:
    ``blockdiag(R^T, R^T) J[:, arm]``, (6, r); ``R`` the platform's world rotation."""
    Jp = np.empty((6, arm.size))
    platform_frame_arm_jacobian_into(J, R, arm, Jp)
    return Jp


@kernel
def platform_frame_arm_jacobian_into(J, R, arm, Jp) -> None:
    """:func:`platform_frame_arm_jacobian` written into ``Jp`` (6, r)."""
    r = arm.size
    for c in range(r):
        col = arm[c]
        for block in range(0, 6, 3):
            for i in range(3):
                Jp[block + i, c] = (
                    R[0, i] * J[block, col]
                    + R[1, i] * J[block + 1, col]
                    + R[2, i] * J[block + 2, col]
                )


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
    work = np.empty(GRADIENT_SUM_WORK * n + 6)
    gradient_sum_into(Jp, K, rows, chain, v, chain_coordinates, grad, work)


@kernel
def gradient_sum_into(Jp, K, rows, chain, v, chain_coordinates, grad, work) -> None:
    """:func:`gradient_sum` with its temporaries in ``work``
    (``GRADIENT_SUM_WORK * n + 6`` floats, n the chain's joints)."""
    n = chain.size
    m = rows.size
    P = work[: 6 * n].reshape((6, n))
    g = work[6 * n : 7 * n]
    suffix = work[7 * n : 7 * n + 3]  # sum_{j>=i} v_j x P_v,j + sum_{j>i} w_j x P_w,j
    prefix = work[7 * n + 3 : 7 * n + 6]  # sum_{j<i} P_v,j x w_j
    P[:, :] = 0.0
    g[:] = 0.0
    suffix[:] = 0.0
    prefix[:] = 0.0
    for a in range(n):
        for i in range(m):
            P[rows[i], a] = K[i, chain[a]]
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
    work = np.empty(manipulability_work_size(arm.size, rows.size, chain.size))
    return manipulability_gradient_into(
        J, R, arm, rows, chain, chain_coordinates, grad, with_gradient, work
    )


@kernel
def manipulability_work_size(r: int, m: int, n: int) -> int:
    """Floats of scratch that :func:`manipulability_gradient_into` and
    :func:`manipulability_gradient_qr_into` need for ``r`` arm joints, ``m`` task rows
    and ``n`` chain joints: ``Jp`` (6, r), then either path's temporaries (the larger),
    then :func:`gradient_sum_into`'s."""
    cholesky = m * m + m * r + m
    qr = r * m + r * r + r + m * r
    return 6 * r + max(cholesky, qr) + GRADIENT_SUM_WORK * n + 6


@kernel
def manipulability_gradient_into(
    J, R, arm, rows, chain, chain_coordinates, grad, with_gradient, work
) -> float:
    """:func:`manipulability_gradient` with its temporaries in ``work``
    (:func:`manipulability_work_size` floats)."""
    m = rows.size
    r = arm.size
    Jp = work[: 6 * r].reshape((6, r))
    platform_frame_arm_jacobian_into(J, R, arm, Jp)
    M = work[6 * r : 6 * r + m * m].reshape((m, m))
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
        start = 6 * r + m * m
        K = work[start : start + m * r].reshape((m, r))
        column = work[start + m * r : start + m * r + m]
        for c in range(r):
            for i in range(m):
                column[i] = Jp[rows[i], c]
            cholesky_solve_in_place(M, column)
            for i in range(m):
                K[i, c] = column[i]
        rest = work[work.size - GRADIENT_SUM_WORK * chain.size - 6 :]
        gradient_sum_into(Jp, K, rows, chain, v, chain_coordinates, grad, rest)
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
    work = np.empty(manipulability_work_size(arm.size, rows.size, chain.size))
    return manipulability_gradient_qr_into(
        J, R, arm, rows, chain, chain_coordinates, grad, with_gradient, work
    )


@kernel
def manipulability_gradient_qr_into(
    J, R, arm, rows, chain, chain_coordinates, grad, with_gradient, work
) -> float:
    """:func:`manipulability_gradient_qr` with its temporaries in ``work``
    (:func:`manipulability_work_size` floats)."""
    m = rows.size
    r = arm.size
    Jp = work[: 6 * r].reshape((6, r))
    platform_frame_arm_jacobian_into(J, R, arm, Jp)
    if m > r:
        return 0.0
    start = 6 * r
    A = work[start : start + r * m].reshape((r, m))  # Jr^T, overwritten by R in its top m rows
    for c in range(r):
        for i in range(m):
            A[c, i] = Jp[rows[i], c]
    start += r * m
    QT = work[start : start + r * r].reshape((r, r))  # H_m ... H_1: its first m rows are Q^T
    for i in range(r):
        for c in range(r):
            QT[i, c] = 1.0 if i == c else 0.0
    start += r * r
    u = work[start : start + r]
    start += r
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
        K = work[start : start + m * r].reshape((m, r))
        for c in range(r):  # R K[:, c] = Q^T[:, c], R upper triangular
            for i in range(m - 1, -1, -1):
                acc = QT[i, c]
                for p in range(i + 1, m):
                    acc -= A[i, p] * K[p, c]
                K[i, c] = acc / A[i, i]
        rest = work[work.size - GRADIENT_SUM_WORK * chain.size - 6 :]
        gradient_sum_into(Jp, K, rows, chain, v, chain_coordinates, grad, rest)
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
