"""Compiled inner loops of the generators, Eq. (13) and Eq. (20).

- :func:`solve_extended`: Eq. (13) / (20) solution ``q'' = q0'' - Jx^T G^-1 (b + Jx q0'')``
  with ``G = Jx Jx^T + lambda^2 I`` by Cholesky, no inverse.
- :func:`extended_rhs`: ``b = [b_J; b_A]`` of Eq. (13) on its own (the bounded solve of
  :mod:`mmplan.limits` needs it outside :func:`solve_extended`).

Plain loops over the given shapes (``nv`` coordinates, ``m`` task rows, ``k``
constraints); each equals numpy's result up to the order of floating-point sums.
"""

from __future__ import annotations

import math

import numpy as np

from .lazy import kernel
from .linalg import cholesky_in_place, cholesky_solve_in_place
from .objectives import manipulability_gradient, manipulability_gradient_qr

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


# ---------------------------------------------------------------- the fused evaluation
#: ``ints`` header of :func:`fused_evaluation` (the layout :mod:`mmplan.generators.compiled`
#: writes): sizes, the platform's columns, then the index arrays one after the other.
H_NV, H_M, H_K, H_N, H_R, H_MM, H_NCH, H_THETA, H_RIGHT, H_LEFT = range(10)
HEADER = 10
#: Update codes of an objective's ``g``: none (a constant objective), ``grad_q v``.
UPDATE_NONE, UPDATE_MANIPULABILITY = 0, 1
#: Weight codes: ``c / (c + 1)`` (Eq. (20)'s alpha), ``1 / (p (c + 1))`` (beta, p = gamma).
WEIGHT_ALPHA, WEIGHT_BETA = 1, 2


@kernel
def python_norm(x: np.ndarray) -> float:
    """``math.hypot(*x)`` to the bit: CPython's ``vector_norm`` (lossless scaling and
    squaring, compensated sums, one differential correction), for finite ``x``; nan if
    ``x`` holds a nan, inf if it holds an inf."""
    n = x.size
    big = 0.0
    found_nan = False
    for i in range(n):
        a = abs(x[i])
        found_nan |= a != a
        big = max(big, a)
    if math.isinf(big):
        return big
    if found_nan:
        return math.nan
    if big == 0.0 or n <= 1:
        return big
    _, max_e = math.frexp(big)
    outer = 1.0
    if max_e < -1023:  # a subnormal largest entry: CPython divides by DBL_MIN first
        outer = 2.2250738585072014e-308
        _, max_e = math.frexp(big / outer)
    scale = math.ldexp(1.0, -max_e)
    csum, frac1, frac2 = 1.0, 0.0, 0.0
    for i in range(n):
        v = (abs(x[i]) / outer if outer != 1.0 else abs(x[i])) * scale
        hi, lo = _two_product(v, v)
        s = csum + hi
        frac1 += lo
        frac2 += hi - (s - csum)
        csum = s
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    hi, lo = _two_product(-h, h)
    s = csum + hi
    frac1 += lo
    frac2 += hi - (s - csum)
    csum = s
    v = csum - 1.0 + (frac1 + frac2)
    h += v / (2.0 * h)
    return outer * (h / scale) if outer != 1.0 else h / scale


@kernel
def _two_product(a: float, b: float) -> tuple:
    """``(fl(a b), a b - fl(a b))``, exactly (Veltkamp's split and Dekker's product;
    no overflow for the scaled entries of :func:`python_norm`)."""
    p = a * b
    factor = 134217729.0  # 2^27 + 1
    t = factor * a
    a_hi = t - (t - a)
    a_lo = a - a_hi
    t = factor * b
    b_hi = t - (t - b)
    b_lo = b - b_hi
    err = ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo
    return p, err


@kernel
def fused_evaluation(
    J6: np.ndarray,
    jq: np.ndarray,
    position: np.ndarray,
    frame_drift: np.ndarray,
    d: np.ndarray,
    d_dot: np.ndarray,
    d_ddot: np.ndarray,
    R: np.ndarray,
    q: np.ndarray,
    q_dot: np.ndarray,
    ints: np.ndarray,
    params: np.ndarray,
    mats: np.ndarray,
    work: np.ndarray,
    out: np.ndarray,
    record: bool,
) -> bool:
    """One evaluation of Eq. (13) / (20) past the kinematics, for a position task on a
    differential drive with compiled objectives: the task terms, the Pfaffian rows and
    their drift, ``c`` of Eq. (21), each objective's ``g_i`` and weight, ``q0''`` and the
    solve, in the arithmetic (and the order of it) of the Python path it replaces.

    Args:
        J6: The task frame's world-aligned Jacobian ``[J_v; J_w]`` (6, nv).
        jq: ``J q'`` of the task rows (m,), as numpy computes it (its BLAS order).
        position: Frame origin (3,). frame_drift: ``[J_v' q'; J_w' q']`` (6,).
        d, d_dot, d_ddot: Reference samples (m,). R: Platform rotation (3, 3).
        q, q_dot: State (nv,).
        ints, params, mats, work: What :class:`mmplan.generators.compiled.FusedEvaluation`
            packed at build time (layout in its docstring).
        out: Output ``[q''; e; e'; A q'; v; c]``, (nv + 2 m + k + 2,).
        record: Compute ``v`` where no objective gives it (else nan).

    Returns:
        False where ``G`` lost rank (:func:`solve_extended`).
    """
    nv, m, k, n = ints[H_NV], ints[H_M], ints[H_K], ints[H_N]
    i_sizes = np.array((m, ints[H_R], ints[H_MM], ints[H_NCH], ints[H_NCH], n, n))
    rows, arm, mrows = (
        _part(ints, HEADER, i_sizes, 0),
        _part(ints, HEADER, i_sizes, 1),
        _part(ints, HEADER, i_sizes, 2),
    )
    chain, chain_coordinates = _part(ints, HEADER, i_sizes, 3), _part(ints, HEADER, i_sizes, 4)
    updates, weight_codes = _part(ints, HEADER, i_sizes, 5), _part(ints, HEADER, i_sizes, 6)
    p_sizes = np.array((m, m, k, n))
    Ll, Lv, Lc = (
        _part(params, 4, p_sizes, 0),
        _part(params, 4, p_sizes, 1),
        _part(params, 4, p_sizes, 2),
    )
    weight_params = _part(params, 4, p_sizes, 3)
    pfaffian, A, state_parts = mats[0:k], mats[k : 2 * k], mats[2 * k : 2 * k + n]
    velocity_gains, J = mats[2 * k + n : 2 * k + 2 * n], mats[2 * k + 2 * n : 2 * k + 2 * n + m]
    w_sizes = np.array((m, m, k, nv, n))
    task_drift, A_drift = _part(work, 0, w_sizes, 1), _part(work, 0, w_sizes, 2)
    q0, weights = _part(work, 0, w_sizes, 3), _part(work, 0, w_sizes, 4)
    o_sizes = np.array((nv, m, m, k))
    q_ddot, error = _part(out, 0, o_sizes, 0), _part(out, 0, o_sizes, 1)
    error_rate, residual = _part(out, 0, o_sizes, 2), _part(out, 0, o_sizes, 3)
    s1, s2, half_r, damping_sq = params[0], params[1], params[2], params[3]
    theta, right, left = ints[H_THETA], ints[H_RIGHT], ints[H_LEFT]
    _task_terms(
        J6, jq, position, frame_drift, d, d_dot, d_ddot, rows, error, error_rate, task_drift, J
    )
    _differential_drive(q, q_dot, theta, right, left, s1, s2, half_r, pfaffian, A, A_drift)
    manip, c = _objectives(
        J6,
        R,
        q_dot,
        arm,
        mrows,
        chain,
        chain_coordinates,
        updates,
        weight_codes,
        weight_params,
        state_parts,
        velocity_gains,
        weights,
        error,
        error_rate,
        q0,
    )
    if manip != manip and record:
        manip = _manipulability(J6, R, arm, mrows, chain, chain_coordinates, q0, False)
    out[nv + 2 * m + k] = manip
    out[nv + 2 * m + k + 1] = c
    return solve_extended(
        J,
        task_drift,
        error,
        error_rate,
        A,
        A_drift,
        q_dot,
        Ll,
        Lv,
        Lc,
        q0,
        damping_sq,
        q_ddot,
        residual,
    )


@kernel
def _part(buffer: np.ndarray, start: int, sizes: np.ndarray, which: int) -> np.ndarray:
    """``buffer``'s part ``which`` of the consecutive parts of ``sizes`` from ``start``."""
    offset = start
    for i in range(which):
        offset += sizes[i]
    return buffer[offset : offset + sizes[which]]


@kernel
def _task_terms(
    J6, jq, position, frame_drift, d, d_dot, d_ddot, rows, error, error_rate, task_drift, J
) -> None:
    """A position task's rows: ``e = f - d``, ``e' = J q' - d'``, ``J' q' - d''`` and ``J``
    (:meth:`mmplan.tasks.PositionTask.compute`)."""
    nv = J6.shape[1]
    for i in range(rows.size):
        row = rows[i]
        error[i] = position[row] - d[i]
        error_rate[i] = jq[i] - d_dot[i]
        task_drift[i] = frame_drift[row] - d_ddot[i]
        for c in range(nv):
            J[i, c] = J6[row, c]


@kernel
def _differential_drive(q, q_dot, theta, right, left, s1, s2, half_r, pfaffian, A, A_drift) -> None:
    """``A(q)`` and ``A' q'`` of :class:`mmplan.platforms.DifferentialDrive` (its
    ``compute_matrix`` and ``compute_drift``, the same operations in the same order)."""
    k, nv = A.shape
    for i in range(k):
        for c in range(nv):
            A[i, c] = pfaffian[i, c]
    th = q[theta]
    cos_th, sin_th = math.cos(th), math.sin(th)
    cc, ss = -half_r * cos_th, -half_r * sin_th
    A[1, right], A[1, left] = s1 * cc, s2 * cc
    A[2, right], A[2, left] = s1 * ss, s2 * ss
    w = half_r * q_dot[theta] * (s1 * q_dot[right] + s2 * q_dot[left])
    A_drift[0] = 0.0
    A_drift[1] = w * sin_th
    A_drift[2] = -w * cos_th
    for i in range(3, k):
        A_drift[i] = 0.0


@kernel
def _objectives(
    J6,
    R,
    q_dot,
    arm,
    mrows,
    chain,
    chain_coordinates,
    updates,
    weight_codes,
    weight_params,
    state_parts,
    velocity_gains,
    weights,
    error,
    error_rate,
    q0,
) -> tuple:
    """``(v, c)`` and ``q0'' = sum_i w_i(c) (g_i + d_i q')`` into ``q0``
    (:meth:`mmplan.generators.VibrationReduction.null_space_acceleration`; no objective:
    ``q0'' = 0``, ``v`` and ``c`` nan)."""
    n, nv = state_parts.shape
    manip = math.nan
    if n == 0:
        q0[:] = 0.0
        return manip, math.nan
    s = python_norm(np.array((python_norm(error), python_norm(error_rate))))
    c = s / (1.0 + s)
    for i in range(n):
        if updates[i] == UPDATE_MANIPULABILITY:
            grad = state_parts[i]
            v = _manipulability(J6, R, arm, mrows, chain, chain_coordinates, grad, True)
            if v == 0.0:
                grad[:] = 0.0
            if manip != manip:
                manip = v
        if weight_codes[i] == WEIGHT_ALPHA:
            weights[i] = c / (c + 1.0)
        else:
            weights[i] = 1.0 / (weight_params[i] * (c + 1.0))
    for j in range(nv):
        acc = weights[0] * (state_parts[0, j] + velocity_gains[0, j] * q_dot[j])
        for i in range(1, n):
            acc += weights[i] * (state_parts[i, j] + velocity_gains[i, j] * q_dot[j])
        q0[j] = acc
    return manip, c


@kernel
def _manipulability(J6, R, arm, rows, chain, chain_coordinates, grad, with_gradient) -> float:
    """``v`` (and ``grad_q v`` into ``grad``): the Cholesky path, QR near a singularity
    (:meth:`mmplan.objectives.Manipulability.gradient`)."""
    v = manipulability_gradient(J6, R, arm, rows, chain, chain_coordinates, grad, with_gradient)
    if v >= 0.0:
        return v
    return manipulability_gradient_qr(
        J6, R, arm, rows, chain, chain_coordinates, grad, with_gradient
    )
