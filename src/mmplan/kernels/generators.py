"""Compiled inner loops of the generators, Eq. (13) and Eq. (20).

- :func:`solve_extended`: Eq. (13) / (20) solution ``q'' = q0'' - Jx^T G^-1 (b + Jx q0'')``
  with ``G = Jx Jx^T + lambda^2 I`` by Cholesky, no inverse.
- :func:`extended_rhs`: ``b = [b_J; b_A]`` of Eq. (13) on its own (the bounded solve of
  :mod:`mmplan.limits` needs it outside :func:`solve_extended`).

Plain loops over the given shapes (``nv`` coordinates, ``m`` task rows, ``k``
constraints); each equals numpy's result up to the order of floating-point sums.
"""

from __future__ import annotations

import numpy as np

from .lazy import kernel
from .linalg import cholesky_in_place, cholesky_solve_in_place

#: Relative bound on the squared Cholesky pivots of ``G = Jx Jx^T + lambda^2 I`` below
#: which :func:`solve_extended` reports a rank loss instead of a meaningless solution.
RANK_TOLERANCE = 1e-12


@kernel
def solve_extended(
    J: np.ndarray,
    task_drift: np.ndarray,
    error: np.ndarray,
    error_rate: np.ndarray,
    A: np.ndarray,
    constraint_drift: np.ndarray,
    q_dot: np.ndarray,
    Ll: np.ndarray,
    Lv: np.ndarray,
    Lc: np.ndarray,
    q0: np.ndarray,
    damping_sq: float,
    q_ddot: np.ndarray,
    residual: np.ndarray,
) -> bool:
    """Eq. (13) / (20): ``q'' = q0'' - Jx^T (Jx Jx^T + lambda^2 I)^-1 (b + Jx q0'')``.

    ``Jx = [J; A]`` ((m+k), nv) and ``b = [J' q' - d'' + Lv e' + Ll e;
    A' q' + Lc A q']``; with ``q0'' = 0`` this is Eq. (13)'s ``-Jx# b``.

    Args:
        J: Task Jacobian (m, nv). task_drift: ``J' q' - d''`` (m,). error, error_rate:
            ``e, e'`` (m,). A: Pfaffian matrix (k, nv). constraint_drift: ``A' q'`` (k,).
            q_dot: (nv,). Ll, Lv: (m,) gains; Lc: (k,). q0: null-space acceleration (nv,).
        damping_sq: ``lambda^2``.
        q_ddot: Output, (nv,). residual: Output ``A q'``, (k,).

    Returns:
        False when ``G`` is numerically rank-deficient (a squared Cholesky pivot at most
        ``RANK_TOLERANCE`` times ``G``'s largest diagonal entry: ``Jx`` lost rank, its
        condition number is about 1e6 or more), outputs undefined.
    """
    m, nv = J.shape
    k = A.shape[0]
    s = m + k
    Jx = np.empty((s, nv))
    Jx[:m] = J
    Jx[m:] = A
    rhs = np.empty(s)
    for i in range(m):
        rhs[i] = task_drift[i] + Lv[i] * error_rate[i] + Ll[i] * error[i]
    for i in range(k):
        acc = 0.0
        for c in range(nv):
            acc += A[i, c] * q_dot[c]
        residual[i] = acc
        rhs[m + i] = constraint_drift[i] + Lc[i] * acc
    G = np.empty((s, s))
    for i in range(s):
        acc = 0.0
        for c in range(nv):
            acc += Jx[i, c] * q0[c]
        rhs[i] += acc
        for j in range(i + 1):
            acc = 0.0
            for c in range(nv):
                acc += Jx[i, c] * Jx[j, c]
            G[i, j] = acc
            G[j, i] = acc
        G[i, i] += damping_sq
    largest = 0.0
    for i in range(s):
        largest = max(largest, G[i, i])
    if not cholesky_in_place(G, RANK_TOLERANCE * largest):
        return False
    cholesky_solve_in_place(G, rhs)
    for c in range(nv):
        acc = 0.0
        for i in range(s):
            acc += Jx[i, c] * rhs[i]
        q_ddot[c] = q0[c] - acc
    return True


@kernel
def extended_rhs(drift, error_rate, error, A_drift, residual, Lv, Ll, Lc, b_J, b_A) -> None:
    """``b`` of Eq. (13) split into its task and Pfaffian rows:
    ``b_J = J' q' - d'' + Lv e' + Ll e`` (m,) and ``b_A = A' q' + Lc A q'`` (k,), written
    into ``b_J`` and ``b_A`` (``drift`` is ``J' q' - d''``, ``residual`` is ``A q'``)."""
    for i in range(b_J.size):
        b_J[i] = drift[i] + Lv[i] * error_rate[i] + Ll[i] * error[i]
    for i in range(b_A.size):
        b_A[i] = A_drift[i] + Lc[i] * residual[i]
