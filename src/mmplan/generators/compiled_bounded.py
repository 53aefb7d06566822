"""The bounded solve of a compiled evaluation in one compiled call
(:func:`mmplan.kernels.daqp.fused_step`, :func:`~mmplan.kernels.daqp.fused_box_step`).

Where the generator has a :class:`~mmplan.generators.compiled.FusedEvaluation` and its
bounded solver calls DAQP from compiled code
(:attr:`mmplan.limits.BoundedSolver.native`), everything after the closed form is one
call: the check of the closed form against the step's box and rows, ``b`` of Eq. (13)
read from the evaluation's arrays, the QP's data, DAQP's hard then relaxed solves and
the active set. Where the only limit is :class:`~mmplan.limits.JointLimits` and the
evaluation is given no step constraints, that call computes the box too (the same
kernel as :meth:`~mmplan.limits.JointLimits.constraints`), and once this lane is built
(by a run's warm-up, :meth:`~mmplan.generators.Generator.compile_bounded`, or at the
first closed form the box does not admit) the evaluation's own call runs it where its
check fails (:func:`mmplan.kernels.daqp.fused_box_evaluation`): an evaluation costs
one compiled call whether a bound is active or not. The arrays the call reads and
writes, and those of the evaluation, are passed as addresses in one int64 table
(``L_*`` fields of :mod:`mmplan.kernels.daqp`), kept alive here: a compiled call costs
about 50 ns a numpy argument, about as much as the QP's data.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..kernels import daqp_layout as layout
from ..kernels.daqp_layout import HARD
from ..limits import JointLimits, StepConstraints
from .evaluation import Evaluation, new_tuple

Generator = Any  # mmplan.generators.Generator (not imported: it imports this module)


class FusedBounded:
    """The compiled bounded solve of one generator's compiled evaluation (module
    docstring); the evaluation's output (``q''``, :attr:`FusedEvaluation.out`),
    :attr:`active` (nv,) and :attr:`result` ``[s (m), b_J (m), b_A (k)]`` hold the
    latest solution."""

    def __init__(self, generator: Generator, fused: Any):
        solver = generator.solver
        self.solver, self.fused = solver, fused
        nv, m, k = generator.nv, generator.m, generator.k
        self.nv, self.m, self.k = nv, m, k
        limits = generator.limits
        box = len(limits) == 1 and type(limits[0]) is JointLimits
        self.limits_table = limits[0].table if box else None
        self.box = box  # the box of a step given none computed in the call
        self.lower, self.upper = np.zeros(nv), np.zeros(nv)
        self.result = np.zeros(2 * m + k)
        self.active = np.zeros(nv, dtype=np.bool_)
        pair = solver._pair(0)
        lane = np.zeros(layout.LANE, dtype=np.int64)
        lane[layout.L_NV], lane[layout.L_M], lane[layout.L_K], lane[layout.L_N] = nv, m, k, fused.n
        lane[layout.L_FIRST] = solver._first
        arrays = {
            layout.L_J: fused._J,
            layout.L_A: fused._A,
            layout.L_DRIFT: fused._drift,
            layout.L_A_DRIFT: fused._A_drift,
            layout.L_Q0: fused._q0,
            layout.L_LL: fused.gains[0],
            layout.L_LV: fused.gains[1],
            layout.L_LC: fused.gains[2],
            layout.L_LOWER: self.lower,
            layout.L_UPPER: self.upper,
            layout.L_PAIR: pair,
            layout.L_WARM: solver._warm,
            layout.L_INFO: solver._info,
            layout.L_RESULT: self.result,
            layout.L_ACTIVE: self.active,
        }
        if box:
            arrays[layout.L_LIMITS] = self.limits_table
        for field, array in arrays.items():
            assert array.flags.c_contiguous
            lane[field] = array.ctypes.data
        self._alive = tuple(arrays.values())  # what the addresses point to
        self.lane = lane
        from ..kernels import daqp as kernels

        self._kernels = kernels
        #: The evaluation and, where the box does not admit its closed form, the box's
        #: solve in one call (:meth:`FusedEvaluation.__call__`'s ``box``).
        self.box_evaluation = kernels.fused_box_evaluation

    @classmethod
    def build(cls, generator: Generator, fused: Any) -> FusedBounded | None:
        """The compiled bounded solve of ``generator``'s ``fused`` evaluation, or None
        (no limits, no compiled evaluation, or DAQP not callable from compiled code:
        :attr:`~mmplan.limits.BoundedSolver.native`)."""
        solver = generator.solver
        if solver is None or fused is None or not solver.native:
            return None
        return cls(generator, fused)

    def joins(self) -> bool:
        """Whether the evaluation may solve this box in its own call (the box of the
        joint limits, and the solver not asked to try its last active set first)."""
        return self.box and not self.solver.last_active_set

    def solve(self, q: np.ndarray, q_dot: np.ndarray, dt: float, step) -> int:
        """One compiled call after :attr:`fused`'s latest: :data:`~mmplan.kernels.daqp.KEPT`
        when its closed form keeps ``step`` (None: the joint limits' box of a step
        ``dt`` [s] from ``(q, q')``, :attr:`box` only), ``HARD`` or ``RELAXED`` when the
        QP's solution is in the evaluation's output (:meth:`solution`), else what
        :meth:`fallback` takes."""
        kd = self._kernels
        if step is None:
            return kd.fused_box_step(self.lane, self.fused.out, q, q_dot, dt)
        lb, ub, G, row_lower, row_upper = self.solver._step_data(step)
        pair = self.solver._pair(step.rows)
        return kd.fused_step(self.lane, self.fused.out, lb, ub, G, row_lower, row_upper, pair)

    def evaluation(self, closed: Evaluation, status: int) -> Evaluation:
        """The evaluation of a solve that returned ``status`` ``HARD`` (``||s||`` = 0) or
        ``RELAXED``: ``closed``, the evaluation's closed form (its ``q''`` a view of the
        output the QP's solution overwrote), with ``||s||`` and the active bounds (a
        new array)."""
        s = self.result[: self.m]
        slack = 0.0 if status == HARD else math.sqrt(float(s @ s))
        return new_tuple(Evaluation, (*closed[:6], slack, self.active.copy()))

    def fallback(self, t: float, status: int, step):
        """What a solve that returned ``INFEASIBLE`` or ``SETUP_FAILED`` means (``step``
        as given to :meth:`solve`):
        the solver's answer from the QP's data (the first phase with rows), its
        LimitsInfeasible or ``daqp.Model``'s error."""
        if step is None:
            step = StepConstraints(self.lower.copy(), self.upper.copy())
        lb, ub = self.solver._step_data(step)[:2]
        J, _, A, _, q0 = self.fused.terms()
        m = self.m
        b_J, b_A = self.result[m : 2 * m].copy(), self.result[2 * m :].copy()
        return self.solver._native_outcome(status, None, t, q0, J, b_J, A, b_A, lb, ub, step)
