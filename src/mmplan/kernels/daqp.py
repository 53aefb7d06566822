"""Compiled calls into DAQP's C library: the bounded QP of :mod:`mmplan.limits.bounded_solve`
built, solved and read back in one call, with no Python in between.

The ``daqp`` wheel's extension module exports DAQP's C functions; this module makes them
known to numba by name (``llvmlite.binding.load_library_permanently`` of that file, then
``numba.types.ExternalFunction``), so the kernels below call them directly and are cached
on disk like every other kernel. They repeat the C calls ``daqp.Model`` makes (daqp
0.11's ``daqp.pyx``), on the same buffers, so the same C code runs on the same data and
every solution is the same to the bit:

- the first solve of a workspace: ``allocate_daqp_settings`` (defaults) and
  ``setup_daqp_main(&qp, work, &setup_time, 0)`` (``Model.setup``);
- every later one: ``daqp_update_ldp(M | v | d | sense, work, &qp)``
  (``Model.update(f=, A=, bupper=, blower=, sense=)``, its flag unread as there);
- then ``daqp_solve(&result, work)`` with a zeroed ``DAQPResult`` on the workspace's
  ``x`` and ``lam`` (``Model.solve``).

A workspace is described by one int64 array (:data:`DESCRIPTOR` fields, ``D_*``): its
sizes, its state and the addresses of its buffers and of the C structs laid out by
:mod:`mmplan.limits.daqp_native` (the fields: :mod:`.daqp_layout`), which owns the
memory (this module imports numba and the library: import it only once that module has
checked the daqp version).
"""

from __future__ import annotations

import importlib.util

import llvmlite.binding as llvm
import numpy as np
from numba import carray, types
from numba.core import cgutils
from numba.extending import intrinsic

from .daqp_layout import (
    ACTIVE,
    D_A,
    D_EQ,
    D_F,
    D_LAM,
    D_LOWER,
    D_M,
    D_N,
    D_PROBLEM,
    D_RESULT,
    D_ROWS,
    D_SENSE,
    D_STATE,
    D_TIME,
    D_UPPER,
    D_WORK,
    D_X,
    DESCRIPTOR,
    EXITFLAG_WORD,
    HARD,
    INF,
    INFEASIBLE,
    KEPT,
    L_A,
    L_A_DRIFT,
    L_ACTIVE,
    L_DRIFT,
    L_FIRST,
    L_INFO,
    L_J,
    L_K,
    L_LC,
    L_LIMITS,
    L_LL,
    L_LOWER,
    L_LV,
    L_M,
    L_NV,
    L_PAIR,
    L_Q0,
    L_RESULT,
    L_UPPER,
    L_WARM,
    NOT_SET_UP,
    RELAXED,
    RESULT_WORDS,
    SETUP_FAILED,
    UPDATE,
    UPPER,
)
from .generators import (
    F_SCALARS,
    H_FBOUNDS,
    S_LIMITS_DT,
    STATUS_BOX,
    STATUS_NOT_ADMITTED,
    extended_rhs,
    fused_evaluation,
)
from .lazy import entry_kernel, kernel
from .limits import qp_fill, qp_finish, qp_rows, viability_box, within_bounds, within_rows

#: The extension module of the ``daqp`` wheel (DAQP's C code linked in).
LIBRARY: str = importlib.util.find_spec("daqp").origin  # type: ignore[union-attr, assignment]
llvm.load_library_permanently(LIBRARY)


@intrinsic
def _pointer(typingctx, address):
    """``(void *) address``: an address (int64) as a C pointer."""

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], cgutils.voidptr_t)

    return types.voidptr(address), codegen


_P = types.voidptr
_allocate_settings = types.ExternalFunction("allocate_daqp_settings", types.void(_P))
_setup = types.ExternalFunction("setup_daqp_main", types.intc(_P, _P, _P, types.intc))
_update = types.ExternalFunction("daqp_update_ldp", types.intc(types.intc, _P, _P))
_solve = types.ExternalFunction("daqp_solve", types.void(_P, _P))
_free_workspace = types.ExternalFunction("free_daqp_workspace", types.void(_P))
_free_ldp = types.ExternalFunction("free_daqp_ldp", types.void(_P))


@kernel
def workspace_solve(desc):
    """Set up (first call) or update the workspace ``desc``, then solve: DAQP's exit
    flag, or :data:`NOT_SET_UP` where the setup failed (then and on every later call,
    as ``daqp.Model`` raises on a model whose setup failed)."""
    if desc[D_STATE] < 0:
        return NOT_SET_UP
    work = _pointer(desc[D_WORK])
    problem = _pointer(desc[D_PROBLEM])
    if desc[D_STATE] == 0:
        _allocate_settings(work)
        if _setup(problem, work, _pointer(desc[D_TIME]), 0) < 0:
            desc[D_STATE] = -1
            return NOT_SET_UP
        desc[D_STATE] = 1
    else:
        _update(UPDATE, work, problem)
    result = carray(_pointer(desc[D_RESULT]), RESULT_WORDS, np.int32)
    for i in range(4, RESULT_WORDS):  # all but the x and lam pointers
        result[i] = 0
    _solve(_pointer(desc[D_RESULT]), work)
    return result[EXITFLAG_WORD]


@kernel
def workspace_free(desc):
    """Free what DAQP allocated for a set-up workspace (``Model.__dealloc__``)."""
    if desc[D_STATE] == 1:
        work = _pointer(desc[D_WORK])
        _free_workspace(work)
        _free_ldp(work)
        desc[D_STATE] = 0


@kernel
def bounded_qp(
    q0, J, b_J, A, b_A, lb, ub, G, row_lower, row_upper, pair, first, warm, q_ddot, slack, active,
    info,
):  # fmt: skip
    """:meth:`mmplan.limits.BoundedSolver._solve` (DAQP on every solve) in one call: the
    hard problem (``pair[0]``) then the relaxed one (``pair[1]``), from ``first`` (1:
    the relaxed one alone), each filled (:func:`~mmplan.kernels.limits.qp_fill`,
    :func:`~mmplan.kernels.limits.qp_rows` for the ``r`` rows ``G``), warm-started from
    ``warm`` (nv,) and solved; the first with an exit flag >= 1 gives ``q_ddot`` (nv,),
    ``slack`` (m,), ``active`` (nv,) and the next ``warm``
    (:func:`~mmplan.kernels.limits.qp_finish`). Returns :data:`HARD` or
    :data:`RELAXED` (the problem solved), :data:`INFEASIBLE` or :data:`SETUP_FAILED`;
    ``info[0]`` is the latest exit flag, ``info[1]`` counts the solves (the solver's
    ``solves``)."""
    nv = q0.size
    m = b_J.size
    r = G.shape[0]
    for relaxed in range(first, 2):
        desc = pair[relaxed]
        n, total, eq = desc[D_N], desc[D_M], desc[D_EQ]
        f = carray(_pointer(desc[D_F]), n, np.float64)
        rows = carray(_pointer(desc[D_A]), (desc[D_ROWS], n), np.float64)
        upper = carray(_pointer(desc[D_UPPER]), total, np.float64)
        lower = carray(_pointer(desc[D_LOWER]), total, np.float64)
        sense = carray(_pointer(desc[D_SENSE]), total, np.int32)
        qp_fill(q0, J, b_J, A, b_A, lb, ub, f, rows, upper, lower, n, INF)
        if r:
            qp_rows(G, row_lower, row_upper, rows, upper, lower, eq, n, INF)
        for c in range(nv):
            sense[c] = warm[c]
        for i in range(n + eq, total):
            sense[i] = 0
        flag = workspace_solve(desc)
        if flag == NOT_SET_UP:
            return SETUP_FAILED
        info[0] = flag
        info[1] += 1
        if flag >= 1:
            x = carray(_pointer(desc[D_X]), n, np.float64)
            lam = carray(_pointer(desc[D_LAM]), total, np.float64)
            for c in range(nv):
                q_ddot[c] = x[c]
            for i in range(m):
                slack[i] = x[nv + i] if n > nv else 0.0
            qp_finish(q_ddot, lam, lower, upper, active, warm, ACTIVE, UPPER)
            return RELAXED if relaxed else HARD
    return INFEASIBLE


@entry_kernel
def bounded_step(
    x, lb, ub, G, row_lower, row_upper, drift, error_rate, error, A_drift, residual, Lv, Ll,
    Lc, q0, J, A, pair, first, warm, b_J, b_A, q_ddot, slack, active, info,
):  # fmt: skip
    """:meth:`mmplan.limits.BoundedSolver.solve_step` in one call: :data:`KEPT` when the
    closed form ``x`` (nv,) keeps the box and rows (nothing else done), else ``b_J, b_A``
    of Eq. (13) (:func:`~mmplan.kernels.generators.extended_rhs`) and
    :func:`bounded_qp`'s return."""
    if within_bounds(x, lb, ub) and within_rows(G, x, row_lower, row_upper):
        return KEPT
    extended_rhs(drift, error_rate, error, A_drift, residual, Lv, Ll, Lc, b_J, b_A)
    return bounded_qp(
        q0, J, b_J, A, b_A, lb, ub, G, row_lower, row_upper, pair, first, warm, q_ddot,
        slack, active, info,
    )  # fmt: skip


@kernel
def fused_step(lane, out, lb, ub, G, row_lower, row_upper, pair):
    """:func:`bounded_step` of a compiled evaluation
    (:class:`mmplan.generators.compiled.FusedEvaluation`): its terms read in place from
    that evaluation's arrays (the layout of
    :meth:`~mmplan.generators.compiled.FusedEvaluation.terms`; ``out`` the output of its
    latest call), every other array at an address of ``lane`` (``L_*`` fields). A
    solved QP's ``q''`` overwrites the closed form in ``out[:nv]`` (a new array of each
    evaluation: the solution needs no copy), its slack and active set go into ``lane``'s
    result and active arrays."""
    nv, m, k = lane[L_NV], lane[L_M], lane[L_K]
    J = carray(_pointer(lane[L_J]), (m, nv), np.float64)
    A = carray(_pointer(lane[L_A]), (k, nv), np.float64)
    drift = carray(_pointer(lane[L_DRIFT]), m, np.float64)
    A_drift = carray(_pointer(lane[L_A_DRIFT]), k, np.float64)
    q0 = carray(_pointer(lane[L_Q0]), nv, np.float64)
    Ll = carray(_pointer(lane[L_LL]), m, np.float64)
    Lv = carray(_pointer(lane[L_LV]), m, np.float64)
    Lc = carray(_pointer(lane[L_LC]), k, np.float64)
    warm = carray(_pointer(lane[L_WARM]), nv, np.int32)
    info = carray(_pointer(lane[L_INFO]), 2, np.int64)
    result = carray(_pointer(lane[L_RESULT]), 2 * m + k, np.float64)
    active = carray(_pointer(lane[L_ACTIVE]), nv, np.bool_)
    return bounded_step(
        out[:nv], lb, ub, G, row_lower, row_upper, drift, out[nv + m : nv + 2 * m],
        out[nv : nv + m], A_drift, out[nv + 2 * m : nv + 2 * m + k], Lv, Ll, Lc, q0, J, A,
        pair, lane[L_FIRST], warm, result[m : 2 * m], result[2 * m :],
        out[:nv], result[:m], active, info,
    )  # fmt: skip


@kernel
def fused_box_step(lane, out, q, q_dot, dt):
    """:func:`fused_step` with the joint limits' box of a step ``dt`` [s] from ``(q, q')``
    (:func:`~mmplan.kernels.limits.viability_box` of ``lane``'s table, into its box
    arrays) and no rows: what the evaluation given no step constraints solves where
    its only limit is :class:`~mmplan.limits.JointLimits`."""
    nv = lane[L_NV]
    lb = carray(_pointer(lane[L_LOWER]), nv, np.float64)
    ub = carray(_pointer(lane[L_UPPER]), nv, np.float64)
    viability_box(q, q_dot, dt, carray(_pointer(lane[L_LIMITS]), (4, nv), np.float64), lb, ub)
    pair = carray(_pointer(lane[L_PAIR]), (2, DESCRIPTOR), np.int64)
    no_rows = carray(_pointer(lane[L_LOWER]), (0, nv), np.float64)  # empty views
    no_bounds = carray(_pointer(lane[L_LOWER]), 0, np.float64)
    return fused_step(lane, out, lb, ub, no_rows, no_bounds, no_bounds, pair)


@entry_kernel
def fused_box_evaluation(
    J6, position, frame_drift, d, d_dot, d_ddot, R, q, q_dot, ints, floats, out, flags, lane
):  # fmt: skip
    """:func:`~mmplan.kernels.generators.fused_evaluation` and, where the joint limits it
    checks the closed form against (``FLAG_CHECK_LIMITS``) do not admit it,
    :func:`fused_box_step` (the box of the same step, ``S_LIMITS_DT``) in the same call:
    one compiled call and its Python fewer for an evaluation with a bound active.
    Returns :func:`~mmplan.kernels.generators.fused_evaluation`'s ``(status, v, c)``,
    with ``status`` ``STATUS_BOX`` plus :func:`fused_box_step`'s return where that ran."""
    status, manip, c = fused_evaluation(
        J6, position, frame_drift, d, d_dot, d_ddot, R, q, q_dot, ints, floats, out, flags
    )  # fmt: skip
    if status != STATUS_NOT_ADMITTED:
        return status, manip, c
    dt = floats[ints[H_FBOUNDS + F_SCALARS] + S_LIMITS_DT]
    return STATUS_BOX + fused_box_step(lane, out, q, q_dot, dt), manip, c
