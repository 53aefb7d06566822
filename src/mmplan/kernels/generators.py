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

from .hypot import python_norm
from .lazy import entry_kernel, inline_kernel, kernel
from .linalg import cholesky_in_place, cholesky_solve_in_place, copy_rows
from .objectives import manipulability_gradient_into, manipulability_gradient_qr_into
from .steering import ackermann_rows, car_like_rows, steering_update
from .viability import viability_admits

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
    s = m + A.shape[0]
    Jx, rhs, G = np.empty((s, nv)), np.empty(s), np.empty((s, s))
    return solve_extended_into(
        J, task_drift, error, error_rate, A, constraint_drift, q_dot, Ll, Lv, Lc, q0,
        damping_sq, q_ddot, residual, Jx, rhs, G,
    )  # fmt: skip


@kernel
def solve_extended_into(
    J, task_drift, error, error_rate, A, constraint_drift, q_dot, Ll, Lv, Lc, q0,
    damping_sq, q_ddot, residual, Jx, rhs, G,
) -> bool:  # fmt: skip
    """:func:`solve_extended` with its temporaries given: ``Jx`` (m + k, nv), ``rhs``
    (m + k,) and ``G`` (m + k, m + k), overwritten."""
    m, nv = J.shape
    k = A.shape[0]
    s = m + k
    for i in range(m):
        for c in range(nv):
            Jx[i, c] = J[i, c]
    for i in range(k):
        for c in range(nv):
            Jx[m + i, c] = A[i, c]
    for i in range(m):
        rhs[i] = task_drift[i] + Lv[i] * error_rate[i] + Ll[i] * error[i]
    for i in range(k):
        acc = 0.0
        for c in range(nv):
            acc += A[i, c] * q_dot[c]
        residual[i] = acc
        rhs[m + i] = constraint_drift[i] + Lc[i] * acc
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
#: writes): sizes, the platform's code and six columns, then the bounds of the parts of
#: ``ints`` (``I_PARTS + 1`` offsets from ``H_IBOUNDS``) and of ``floats`` (``F_PARTS + 1``
#: offsets from ``H_FBOUNDS``): part ``i`` is ``buffer[bounds[i]:bounds[i + 1]]``.
H_NV, H_M, H_K, H_N, H_PLATFORM, H_C0, H_C1, H_C2, H_C3, H_C4, H_C5 = range(11)
H_COLUMNS = 6
#: Parts of ``ints``: the task rows (m), the arm coordinates (r), the manipulability rows,
#: the chain's columns and coordinates, each objective's update and weight code (n each),
#: the objectives' integer data (concatenated) and the bounds of each objective's data
#: (``n + 1`` offsets into the float data, then ``n + 1`` into the integer data).
(I_ROWS, I_ARM, I_MROWS, I_CHAIN, I_CHAIN_COORDINATES, I_UPDATES, I_WEIGHTS, I_ODATA,
 I_OBOUNDS) = range(9)  # fmt: skip
I_PARTS = 9
#: Parts of ``floats``: the scalars (``S_*``), ``Ll, Lv`` (m), ``Lc`` (k), each
#: objective's weight parameter (n), the platform's constants, then rows of nv: the
#: constant Pfaffian rows (k), ``A`` (k), the objectives' ``g_i`` (n) and ``d_i`` (n), the
#: task Jacobian (m), the joint limits' table (4, or none); then ``J q'`` (m, written by
#: numpy each call), the task drift (m), ``A' q'`` (k), ``q0''`` (nv), the weights (n),
#: the objectives' float data (concatenated), then the call's scratch: the solve's
#: ``Jx, rhs, G`` (:func:`solve_extended_into`) and the manipulability's
#: (:func:`~mmplan.kernels.objectives.manipulability_work_size`), so that the call
#: allocates nothing.
(F_SCALARS, F_LL, F_LV, F_LC, F_WPARAMS, F_PLATFORM, F_PFAFFIAN, F_A, F_G, F_D, F_J,
 F_TABLE, F_JQ, F_DRIFT, F_A_DRIFT, F_Q0, F_WEIGHTS, F_ODATA, F_WORK) = range(19)  # fmt: skip
F_PARTS = 19
H_IBOUNDS = H_C0 + H_COLUMNS
H_FBOUNDS = H_IBOUNDS + I_PARTS + 1
HEADER = H_FBOUNDS + F_PARTS + 1
#: ``floats`` scalars: ``lambda^2``, the step [s] of the joint limits' check.
S_DAMPING_SQ, S_LIMITS_DT = range(2)
#: Platform codes: a differential drive (columns theta, right, left; constants
#: ``s_1, s_2, r / 2``), an omnidirectional base (columns x, y, theta; constants the
#: roller directions' ``u_x`` (k) then ``u_y`` (k)), a car-like base (columns x, y,
#: theta, delta; constants those of :func:`mmplan.kernels.steering.car_like_rows`), an
#: Ackermann-steered base (columns x, y, theta and the left and right hinges; constants
#: those of :func:`mmplan.kernels.steering.ackermann_rows`).
PLATFORM_DIFFERENTIAL_DRIVE, PLATFORM_OMNIDIRECTIONAL, PLATFORM_CAR_LIKE = 1, 2, 3
PLATFORM_ACKERMANN = 4
#: The steered bases, whose rows :func:`steered_platform_rows` forms before the call.
STEERED_PLATFORMS = (PLATFORM_CAR_LIKE, PLATFORM_ACKERMANN)
#: Update codes of an objective's ``g``: none (a constant objective), ``grad_q v``, the
#: steering objective's (its data that of :func:`mmplan.kernels.steering.steering_update`).
UPDATE_NONE, UPDATE_MANIPULABILITY, UPDATE_STEERING = 0, 1, 2
#: Weight codes: ``c / (c + 1)`` (Eq. (20)'s alpha), ``1 / (p (c + 1))`` (beta, p = gamma),
#: 1.
WEIGHT_ALPHA, WEIGHT_BETA, WEIGHT_ONE = 1, 2, 3
#: Bits of :func:`fused_evaluation`'s ``flags``: compute ``v`` where no objective gives
#: it; check the closed form against the joint limits; the task's terms are given.
FLAG_RECORD, FLAG_CHECK_LIMITS, FLAG_GIVEN_TASK = 1, 2, 4
#: The status :func:`fused_evaluation` returns: ``G`` lost rank; the closed form (checked
#: against the joint limits where asked, and admitted); a closed form they do not admit.
STATUS_SINGULAR, STATUS_CLOSED_FORM, STATUS_NOT_ADMITTED = 0, 1, 2
#: :func:`mmplan.kernels.daqp.fused_box_evaluation`'s status where it solved the box's
#: step after a closed form not admitted: this plus that step's return (``KEPT``,
#: ``HARD``, ``RELAXED``, ``INFEASIBLE``, ``SETUP_FAILED`` of
#: :mod:`mmplan.kernels.daqp_layout`).
STATUS_BOX = 10


@entry_kernel
def fused_evaluation(
    J6: np.ndarray,
    position: np.ndarray,
    frame_drift: np.ndarray,
    d: np.ndarray,
    d_dot: np.ndarray,
    d_ddot: np.ndarray,
    R: np.ndarray,
    q: np.ndarray,
    q_dot: np.ndarray,
    ints: np.ndarray,
    floats: np.ndarray,
    out: np.ndarray,
    flags: int,
) -> tuple:
    """One evaluation of Eq. (13) / (20) past the kinematics, on a platform with a
    compiled form, with compiled objectives: a position task's terms (or those given),
    the Pfaffian rows and their drift, ``c`` of Eq. (21), each objective's ``g_i`` and
    weight, ``q0''`` and the solve, in the arithmetic (and the order of it) of the Python
    path it replaces; then, where asked, the joint limits' check of the closed form.

    Args:
        J6: The task frame's world-aligned Jacobian ``[J_v; J_w]`` (6, nv).
        position: Frame origin (3,). frame_drift: ``[J_v' q'; J_w' q']`` (6,).
        d, d_dot, d_ddot: Reference samples (m,). R: Platform rotation (3, 3).
            With ``FLAG_GIVEN_TASK`` (a task without a compiled form, its terms from its
            own ``compute``): ``position`` is ``e``, ``frame_drift`` the task drift
            ``J' q' - d''``, ``d`` is ``e'`` (m each), ``d_dot`` the frame origin (3,;
            read by the steering objective only), ``d_ddot`` unread, and the task
            Jacobian is already in part ``F_J``.
        q, q_dot: State (nv,).
        ints, floats: What :class:`mmplan.generators.compiled.FusedEvaluation` packed
            (layout above): part ``F_JQ`` holds ``J q'`` of the task rows as numpy
            computes it (its BLAS order of the sum).
        out: Output ``[q''; e; e'; A q']``, (nv + 2 m + k,).
        flags: ``FLAG_RECORD``: compute ``v`` where no objective gives it (else nan);
            ``FLAG_CHECK_LIMITS``: check ``q''`` against the joint limits' table for a
            step of ``S_LIMITS_DT`` (:func:`mmplan.kernels.limits.viability_admits`);
            ``FLAG_GIVEN_TASK``: the task's terms are given (above).

    Returns:
        ``(status, v, c)``: ``STATUS_SINGULAR`` where ``G`` lost rank
        (:func:`solve_extended`; ``out`` undefined), else ``STATUS_CLOSED_FORM``, or
        ``STATUS_NOT_ADMITTED`` where checked and the limits do not admit ``q''``.
    """
    nv, m, k = ints[H_NV], ints[H_M], ints[H_K]
    arm, mrows = _ints(ints, I_ARM), _ints(ints, I_MROWS)
    chain, chain_coordinates = _ints(ints, I_CHAIN), _ints(ints, I_CHAIN_COORDINATES)
    updates, weight_codes = _ints(ints, I_UPDATES), _ints(ints, I_WEIGHTS)
    scalars, constants = _floats(floats, ints, F_SCALARS), _floats(floats, ints, F_PLATFORM)
    Ll, Lv = _floats(floats, ints, F_LL), _floats(floats, ints, F_LV)
    Lc, weight_params = _floats(floats, ints, F_LC), _floats(floats, ints, F_WPARAMS)
    pfaffian, A = _rows(floats, ints, F_PFAFFIAN, nv), _rows(floats, ints, F_A, nv)
    state_parts, velocity_gains = _rows(floats, ints, F_G, nv), _rows(floats, ints, F_D, nv)
    J, task_drift = _rows(floats, ints, F_J, nv), _floats(floats, ints, F_DRIFT)
    A_drift, q0 = _floats(floats, ints, F_A_DRIFT), _floats(floats, ints, F_Q0)
    weights = _floats(floats, ints, F_WEIGHTS)
    work, s = _floats(floats, ints, F_WORK), m + k
    Jx, rhs = work[: s * nv].reshape((s, nv)), work[s * nv : s * nv + s]
    G, manip_work = work[s * nv + s : s * (nv + s + 1)].reshape((s, s)), work[s * (nv + s + 1) :]
    q_ddot, error = out[:nv], out[nv : nv + m]
    error_rate, residual = out[nv + m : nv + 2 * m], out[nv + 2 * m : nv + 2 * m + k]
    if flags & FLAG_GIVEN_TASK:  # e, e', the drift in place of the frame's terms
        for i in range(m):
            error[i] = position[i]
            error_rate[i] = d[i]
            task_drift[i] = frame_drift[i]
    else:
        rows, jq = _ints(ints, I_ROWS), _floats(floats, ints, F_JQ)
        _task_terms(
            J6, jq, position, frame_drift, d, d_dot, d_ddot, rows, error, error_rate, task_drift, J
        )
    _platform_rows(q, q_dot, ints, constants, pfaffian, A, A_drift)
    origin = d_dot if flags & FLAG_GIVEN_TASK else position
    manip, c = _objectives(
        J6,
        origin,
        R,
        q,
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
        _floats(floats, ints, F_ODATA),
        _ints(ints, I_ODATA),
        _ints(ints, I_OBOUNDS),
        manip_work,
    )
    if manip != manip and flags & FLAG_RECORD:
        manip = _manipulability(J6, R, arm, mrows, chain, chain_coordinates, q0, False, manip_work)
    if not solve_extended_into(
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
        scalars[S_DAMPING_SQ],
        q_ddot,
        residual,
        Jx,
        rhs,
        G,
    ):
        return STATUS_SINGULAR, manip, c
    if flags & FLAG_CHECK_LIMITS:
        table = _rows(floats, ints, F_TABLE, nv)
        if not viability_admits(q, q_dot, scalars[S_LIMITS_DT], table, q_ddot):
            return STATUS_NOT_ADMITTED, manip, c
    return STATUS_CLOSED_FORM, manip, c


@inline_kernel
def _ints(ints: np.ndarray, part: int) -> np.ndarray:
    """Part ``part`` of ``ints`` (a view)."""
    return ints[ints[H_IBOUNDS + part] : ints[H_IBOUNDS + part + 1]]


@inline_kernel
def _floats(floats: np.ndarray, ints: np.ndarray, part: int) -> np.ndarray:
    """Part ``part`` of ``floats`` (a view)."""
    return floats[ints[H_FBOUNDS + part] : ints[H_FBOUNDS + part + 1]]


@inline_kernel
def _rows(floats: np.ndarray, ints: np.ndarray, part: int, nv: int) -> np.ndarray:
    """Part ``part`` of ``floats`` as rows of ``nv`` (a view)."""
    start, stop = ints[H_FBOUNDS + part], ints[H_FBOUNDS + part + 1]
    return floats[start:stop].reshape(((stop - start) // nv, nv))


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
def _platform_rows(q, q_dot, ints, constants, pfaffian, A, A_drift) -> None:
    """``A(q)`` and ``A' q'`` of the platform whose code and columns are in the header
    of ``ints`` (``H_PLATFORM``, ``H_C0`` ...)."""
    c0, c1, c2 = ints[H_C0], ints[H_C1], ints[H_C2]
    platform = ints[H_PLATFORM]
    if platform == PLATFORM_DIFFERENTIAL_DRIVE:
        s1, s2, half_r = constants[0], constants[1], constants[2]
        _differential_drive(q, q_dot, c0, c1, c2, s1, s2, half_r, pfaffian, A, A_drift)
    elif platform == PLATFORM_OMNIDIRECTIONAL:
        k = A.shape[0]
        ux, uy = constants[:k], constants[k : 2 * k]
        _omnidirectional(q, q_dot, c0, c1, c2, ux, uy, pfaffian, A, A_drift)
    # a steered base's rows are formed before the call (steered_platform_rows)


@kernel
def steered_platform_rows(q: np.ndarray, q_dot: np.ndarray, ints, floats) -> None:
    """``A(q)`` and ``A' q'`` of a steered base (``PLATFORM_CAR_LIKE``,
    ``PLATFORM_ACKERMANN``) into parts ``F_A``, ``F_A_DRIFT`` of ``floats``: a call of
    its own before :func:`fused_evaluation`, so that the evaluations of other bases do
    not compile these rows (their BLAS products add about a third to a first run's
    compile)."""
    nv = ints[H_NV]
    constants = _floats(floats, ints, F_PLATFORM)
    pfaffian, A = _rows(floats, ints, F_PFAFFIAN, nv), _rows(floats, ints, F_A, nv)
    A_drift = _floats(floats, ints, F_A_DRIFT)
    c0, c1, c2, c3 = ints[H_C0], ints[H_C1], ints[H_C2], ints[H_C3]
    if ints[H_PLATFORM] == PLATFORM_CAR_LIKE:
        car_like_rows(q, q_dot, c0, c1, c2, c3, constants, pfaffian, A, A_drift)
    else:
        ackermann_rows(q, q_dot, c0, c1, c2, c3, ints[H_C4], constants, pfaffian, A, A_drift)


@kernel
def _differential_drive(q, q_dot, theta, right, left, s1, s2, half_r, pfaffian, A, A_drift) -> None:
    """``A(q)`` and ``A' q'`` of :class:`mmplan.platforms.DifferentialDrive` (its
    ``compute_matrix`` and ``compute_drift``, the same operations in the same order)."""
    k = A.shape[0]
    copy_rows(pfaffian, A)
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
def _omnidirectional(q, q_dot, x, y, theta, ux, uy, pfaffian, A, A_drift) -> None:
    """``A(q)`` and ``A' q'`` of :class:`mmplan.platforms.Omnidirectional` (its
    ``compute_matrix`` and ``compute_drift``, the same operations in the same order):
    columns x, y hold ``R(theta) u_i``, the drift is ``theta' (z x R u_i) . (x', y')``."""
    k = A.shape[0]
    copy_rows(pfaffian, A)
    th = q[theta]
    c, s = math.cos(th), math.sin(th)
    vx, vy, w = q_dot[x], q_dot[y], q_dot[theta]
    for i in range(k):
        rx = c * ux[i] - s * uy[i]
        ry = s * ux[i] + c * uy[i]
        A[i, x] = rx
        A[i, y] = ry
        A_drift[i] = w * (-ry * vx + rx * vy)


@kernel
def _objectives(
    J6,
    position,
    R,
    q,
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
    fdata,
    idata,
    bounds,
    work,
) -> tuple:
    """``(v, c)`` and ``q0'' = sum_i w_i(c) (g_i + d_i q')`` into ``q0``
    (:meth:`mmplan.generators.VibrationReduction.null_space_acceleration`; no objective:
    ``q0'' = 0``, ``v`` and ``c`` nan); objective ``i``'s data are
    ``fdata[bounds[i]:bounds[i + 1]]`` and ``idata[bounds[n + 1 + i]:bounds[n + 2 + i]]``,
    ``position`` the task frame's origin (the steering objective's), ``work`` the
    manipulability's scratch."""
    n, nv = state_parts.shape
    manip = math.nan
    if n == 0:
        q0[:] = 0.0
        return manip, math.nan
    s = python_norm((python_norm(error), python_norm(error_rate)))
    c = s / (1.0 + s)
    for i in range(n):
        if updates[i] == UPDATE_MANIPULABILITY:
            grad = state_parts[i]
            v = _manipulability(J6, R, arm, mrows, chain, chain_coordinates, grad, True, work)
            if v == 0.0:
                grad[:] = 0.0
            if manip != manip:
                manip = v
        elif updates[i] == UPDATE_STEERING:
            own = fdata[bounds[i] : bounds[i + 1]]
            own_ints = idata[bounds[n + 1 + i] : bounds[n + 2 + i]]
            steering_update(position, error, q, own, own_ints, state_parts[i])
        if weight_codes[i] == WEIGHT_ALPHA:
            weights[i] = c / (c + 1.0)
        elif weight_codes[i] == WEIGHT_ONE:
            weights[i] = 1.0
        else:
            weights[i] = 1.0 / (weight_params[i] * (c + 1.0))
    for j in range(nv):
        acc = weights[0] * (state_parts[0, j] + velocity_gains[0, j] * q_dot[j])
        for i in range(1, n):
            acc += weights[i] * (state_parts[i, j] + velocity_gains[i, j] * q_dot[j])
        q0[j] = acc
    return manip, c


@kernel
def _manipulability(J6, R, arm, rows, chain, coordinates, grad, with_gradient, work) -> float:
    """``v`` (and ``grad_q v`` into ``grad``): the Cholesky path, QR near a singularity
    (:meth:`mmplan.objectives.Manipulability.gradient`), in the scratch ``work``."""
    v = manipulability_gradient_into(
        J6, R, arm, rows, chain, coordinates, grad, with_gradient, work
    )  # fmt: skip
    if v >= 0.0:
        return v
    return manipulability_gradient_qr_into(
        J6, R, arm, rows, chain, coordinates, grad, with_gradient, work
    )  # fmt: skip
