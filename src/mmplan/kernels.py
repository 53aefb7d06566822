"""Compiled inner loops of the generators (numba), for online rates.

A generator evaluation is a handful of tiny dense operations (matrices of a few rows and
at most a few dozen columns). In numpy each costs about a microsecond of call overhead,
whatever its size; here the whole chain of them is one compiled call. Every function is
plain loops over the given shapes, generic in the number of coordinates ``nv``, task
rows ``m``, constraints ``k`` and arm joints ``r``; the math is that of METHOD.md:

- :func:`solve_extended`: Eq. (13) / (20) solution ``q'' = q0'' - Jx^T G^-1 (b + Jx q0'')``
  with ``G = Jx Jx^T + lambda^2 I`` by Cholesky, no inverse.
- :func:`manipulability_gradient`: ``v = sqrt(det(Jr Jr^T))`` and ``grad_q v`` (the
  ``grad_q v`` of Eq. (20)) by the O(r) cumulative-sum form of
  :meth:`mmplan.objectives.Manipulability.gradient`.
- :func:`extended_rhs`: ``b = [b_J; b_A]`` of Eq. (13) on its own (the bounded solve of
  :mod:`mmplan.limits` needs it outside :func:`solve_extended`).
- :func:`viability_bounds`, :func:`within_bounds`, :func:`qp_fill`, :func:`qp_finish`:
  the joint bounds of :mod:`mmplan.limits` and the buffers of its DAQP solve.
- :func:`weighted_difference`: Eq. (20)'s ``q0'' = alpha grad v - beta [q_p'; 0]``.
- :func:`euler_pair`, :func:`rk4_combine`, :func:`hold`, :func:`state_within`: the vector
  arithmetic of :mod:`mmplan.integrators` (RK4 stages and update, sampled-data hold,
  the divergence check).

Compiled on first use and cached on disk (``cache=True``), IEEE arithmetic (no
fastmath): results equal numpy's up to the order of floating-point sums. numba itself is
imported on the first call of any kernel (:func:`_load`), not with this module, so that
commands that plan nothing (``mmplan validate``, ``--version``) do not pay for it.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any

import numpy as np


class _Deferred:
    """A kernel before numba is loaded: its first call (or attribute use) replaces every
    deferred kernel of this module by its ``numba.njit`` dispatcher, so later calls
    through ``kernels.<name>`` reach the compiled code directly."""

    def __init__(self, fn: Callable[..., Any]):
        self.py_func = fn
        functools.update_wrapper(self, fn)

    def __call__(self, *args: Any) -> Any:
        return _load()[self.py_func.__name__](*args)

    def __getattr__(self, name: str) -> Any:
        return getattr(_load()[self.py_func.__name__], name)


_loaded = False


def _load() -> dict[str, Any]:
    """Import numba and wrap every deferred kernel (compilation itself stays lazy,
    per signature, as numba does); returns the module's globals."""
    global _loaded
    names = globals()
    if not _loaded:
        import numba

        from .interrupts import guard_numba

        guard_numba()  # a stop signal during a kernel's load is raised after it
        jit = numba.njit(cache=True, nogil=True)
        for name, value in list(names.items()):
            if isinstance(value, _Deferred):
                names[name] = jit(value.py_func)
        _loaded = True
    return names


def _jit(fn: Callable[..., Any]) -> Any:
    return _Deferred(fn)


#: Relative bound on the squared Cholesky pivots of ``G = Jx Jx^T + lambda^2 I`` below
#: which :func:`solve_extended` reports a rank loss instead of a meaningless solution.
RANK_TOLERANCE = 1e-12

#: Relative bound on the squared Cholesky pivots of ``M = Jr Jr^T`` below which
#: :func:`manipulability_gradient` hands over to the QR path. Forming ``M`` squares the
#: condition number: a squared pivot ``p`` of ``M``'s largest diagonal entry costs about
#: ``eps / p`` relative accuracy in ``v`` and ``grad v`` (on the paper's arm, with the
#: former bound 1e-12: 1.7e-7 at ``v`` = 1e-4, 1.6e-4 at ``v`` = 2e-6); with 1e-4 the
#: Cholesky path keeps ``grad v`` within 1.4e-12 and the QR path takes over below
#: ``v`` ~ 1e-2 (issue 10).
MANIPULABILITY_QR_THRESHOLD = 1e-4


@_jit
def cholesky_in_place(G: np.ndarray, min_pivot: float = 0.0) -> bool:
    """Overwrite the lower triangle of the symmetric (s, s) ``G`` with ``L``, ``G = L L^T``.

    Returns False, leaving ``G`` partly overwritten, when a squared pivot is not above
    ``min_pivot`` (``G`` not positive definite, numerically rank-deficient, or not
    finite); with ``min_pivot = 0`` this is LAPACK's ``dpotrf`` test.
    """
    s = G.shape[0]
    for j in range(s):
        d = G[j, j]
        for p in range(j):
            d -= G[j, p] * G[j, p]
        if not d > min_pivot:
            return False
        d = math.sqrt(d)
        G[j, j] = d
        for i in range(j + 1, s):
            acc = G[i, j]
            for p in range(j):
                acc -= G[i, p] * G[j, p]
            G[i, j] = acc / d
    return True


@_jit
def cholesky_solve_in_place(L: np.ndarray, y: np.ndarray) -> None:
    """``y <- (L L^T)^-1 y`` for the lower factor of :func:`cholesky_in_place`, (s,)."""
    s = L.shape[0]
    for i in range(s):  # L z = y
        acc = y[i]
        for p in range(i):
            acc -= L[i, p] * y[p]
        y[i] = acc / L[i, i]
    for i in range(s - 1, -1, -1):  # L^T x = z
        acc = y[i]
        for p in range(i + 1, s):
            acc -= L[p, i] * y[p]
        y[i] = acc / L[i, i]


@_jit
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


@_jit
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


@_jit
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


@_jit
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


@_jit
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


@_jit
def weighted_difference(
    alpha: float, x: np.ndarray, beta: float, mask: np.ndarray, y: np.ndarray
) -> None:
    """``x <- alpha x - beta (mask * y)`` in place, all (n,): Eq. (20)'s
    ``q0'' = alpha grad v - beta [q_p'; 0]`` with ``mask`` selecting ``q_p``."""
    for i in range(x.size):
        x[i] = alpha * x[i] - beta * (mask[i] * y[i])


# ------------------------------------------------------------------ integrator arithmetic
@_jit
def euler_pair(q, u, v, a, h: float, q_out, v_out) -> None:
    """``q_out = q + h u``, ``v_out = v + h a``: an RK4 stage state (``u`` the previous
    stage's velocity). Outputs are passed in (cheaper than returning a tuple)."""
    for i in range(q.size):
        q_out[i] = q[i] + h * u[i]
        v_out[i] = v[i] + h * a[i]


@_jit
def rk4_combine(q, v, v2, v3, v4, a1, a2, a3, a4, dt: float, q_out, v_out) -> None:
    """``q_out = q + dt/6 (v + v4 + 2 (v2 + v3))``, ``v_out = v + dt/6 (a1 + a4 +
    2 (a2 + a3))``: the RK4 update from the four stage slopes."""
    sixth = dt / 6.0
    for i in range(q.size):
        q_out[i] = q[i] + sixth * (v[i] + v4[i] + 2.0 * (v2[i] + v3[i]))
        v_out[i] = v[i] + sixth * (a1[i] + a4[i] + 2.0 * (a2[i] + a3[i]))


@_jit
def hold(q, v, a, dt: float, q_out, v_out) -> None:
    """``q_out = q + dt v + dt^2/2 a``, ``v_out = v + dt a``: ``a`` held over ``dt``."""
    half_dt_sq = 0.5 * dt * dt
    for i in range(q.size):
        q_out[i] = q[i] + dt * v[i] + half_dt_sq * a[i]
        v_out[i] = v[i] + dt * a[i]


@_jit
def state_within(q: np.ndarray, v: np.ndarray, max_speed: float) -> bool:
    """True if every ``q_i, v_i`` is finite and every ``|v_i| <= max_speed``."""
    for i in range(q.size):
        if not math.isfinite(q[i]):
            return False
    for i in range(v.size):
        if not abs(v[i]) <= max_speed:  # also False for NaN
            return False
    return True


@_jit
def extended_rhs(drift, error_rate, error, A_drift, residual, Lv, Ll, Lc, b_J, b_A) -> None:
    """``b`` of Eq. (13) split into its task and Pfaffian rows:
    ``b_J = J' q' - d'' + Lv e' + Ll e`` (m,) and ``b_A = A' q' + Lc A q'`` (k,), written
    into ``b_J`` and ``b_A`` (``drift`` is ``J' q' - d''``, ``residual`` is ``A q'``)."""
    for i in range(b_J.size):
        b_J[i] = drift[i] + Lv[i] * error_rate[i] + Ll[i] * error[i]
    for i in range(b_A.size):
        b_A[i] = A_drift[i] + Lc[i] * residual[i]


@_jit
def _upper_bound(q, v, dt, q_max, v_max, a_max):
    """The upper bound of one coordinate (scalars; module docstring)."""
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


@_jit
def viability_bounds(q, q_dot, dt, lower, upper, velocity, acceleration, lb, ub):
    """Del Prete's viability bounds of a step ``dt`` from ``(q, q')`` (METHOD.md, "Joint
    bounds"; :meth:`mmplan.limits.JointLimits.acceleration_bounds`): writes ``lb, ub``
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


@_jit
def within_bounds(x, lb, ub):
    """True when ``lb <= x <= ub`` elementwise (and ``x`` is not nan)."""
    for i in range(x.size):
        if not (lb[i] <= x[i] <= ub[i]):
            return False
    return True


@_jit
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


@_jit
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
