"""The bounded least-squares problem behind Eq. (20) / (13), solved by DAQP.

METHOD.md ("Beyond the paper"): Eq. (20)'s acceleration is the minimiser of
``1/2 ||x - q0''||^2`` subject to ``Jx x = -b``, Eq. (13)'s the same with ``q0'' = 0``.
With the limits' box and rows (:class:`mmplan.limits.StepConstraints`) it becomes the
QP::

    min_x  1/2 ||x - q0''||^2
    s.t.   A x = -b_A            (Pfaffian rows: hard, the wheels never slip)
           J x = -b_J            (task rows)
           lb <= x <= ub         (limit box: hard)
           g_lo <= G x <= g_hi   (limit rows: hard; their number r may change per step)

solved with hard task rows first; only when that is infeasible (the bounds do not let
the task's error dynamics hold) are the task rows relaxed through a slack ``s``::

    min_{x,s} 1/2 ||x - q0''||^2 + W/2 ||s||^2
    s.t.  A x = -b_A,  J x + s = -b_J,  lb <= x <= ub,  g_lo <= G x <= g_hi

The limit rows are never traded against the task. Only when even the relaxed problem is
infeasible (the rows ask more than the box and the Pfaffian rows allow: a pair closing
faster than the joints can brake) does a first phase find the rows' least violation
that the box and the Pfaffian rows allow, ``sigma`` (r,) of::

    min_{x,sigma} 1/2 ||sigma||^2 + MU/2 ||x - q0''||^2
    s.t.  A x = -b_A,  lb <= x <= ub,  g_lo <= G x + sigma <= g_hi

and the problem above is solved again with the rows moved by it, ``g_lo - max(sigma, 0)
<= G x <= g_hi - min(sigma, 0)``, still hard (the strongest the joints can do, whatever
the task asks; :attr:`BoundedSolution.lowered` says by how much).

With a damped inverse (``generator.damping = lambda > 0``) the relaxed form with
``W = 1/lambda^2`` is used whenever a bound is active: it is exactly the damped
task-priority solution of METHOD.md when no bound is active, so the two agree.

DAQP (dual active-set, dense; Arnstrom et al., IEEE TAC 2022) solves each QP; the
active bounds of the previous solve warm-start the next. One DAQP workspace is kept per
row count ``r`` (set up the first time a count is met, updated afterwards). Where
:func:`mmplan.limits.daqp_native.available` says so (daqp 0.11, checked once per
process), the check of the closed form, ``b`` of Eq. (13), the QP's data, DAQP's hard
then relaxed solves and the active set are one compiled call
(:func:`mmplan.kernels.daqp.bounded_step`) making the C calls ``daqp.Model`` makes, so
every solution keeps its bits; otherwise each solve goes through ``daqp.Model``.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..exceptions import LimitsInfeasible
from ..kernels import generators as generator_kernels
from ..kernels import limits as limit_kernels
from ..kernels.daqp_layout import (
    ACTIVE,
    DESCRIPTOR,
    EQUALITY,
    HARD,
    INF,
    INFEASIBLE,
    KEPT,
    RELAXED,
    SETUP_FAILED,
    UPPER,
)
from .daqp_model import ModelProblem as _Problem


def setup_failure(t: float) -> LimitsInfeasible:
    """The error of a bounded step whose QP workspace DAQP could not set up, at ``t`` [s]
    (at its first solve: DAQP's flag -6, the equality rows of its initial working set
    dependent, such as a platform row on two coordinates whose bounds both pin them, or
    a bound with lower > upper); the workspace stays unusable, as
    ``daqp.Model`` keeps it, so the run stops here, with this error instead of
    ``daqp.Model``'s RuntimeError."""
    return LimitsInfeasible(
        t,
        "the QP solver (DAQP) could not set up the bounded step: the rows it starts from "
        "(the task's, the platform's and the bounds that pin a coordinate, lower = upper) "
        "are linearly dependent, or a bound's lower end exceeds its upper one",
    )


#: Weight of ``||x - q0''||^2`` beside ``||sigma||^2`` in the first phase (it only makes
#: its solution unique: the rows' least violation is found to about ``MU |x|`` [m/s^2]).
MU = 1e-6

#: Allowance [relative to ``max(1, |bound|)``] of the moved rows in the second phase, so
#: that the first phase's solution stays feasible in it (DAQP's primal tolerance).
LOWERED_TOLERANCE = 1e-6


class BoundedSolution(NamedTuple):
    """A solve of the bounded problem."""

    q_ddot: np.ndarray  # (nv,)
    slack: np.ndarray  # (m,) s = -b_J - J x (zeros when the task rows hold)
    active: np.ndarray  # (nv,) bool: bounds active at the solution
    lowered: np.ndarray | None = None  # (r,) sigma the rows were moved by (None: not moved)


class BoundedSolver:
    """Solves the module's QP for fixed sizes ``nv, m, k`` (DAQP workspaces and buffers
    reused from call to call, one per number of limit rows; the previous active bounds
    warm-start the next solve).

    Args:
        nv, m, k: Coordinates, task rows, Pfaffian rows.
        slack_weight: ``W`` of the relaxed problem (used when the hard one is infeasible).
        damping: ``lambda`` of the generator's damped inverse; > 0 always relaxes the
            task rows with ``W = 1/lambda^2``.
        last_active_set: Try the last active bounds first (one compiled call, accepted
            only where they give the minimiser; DAQP through ``daqp.Model`` otherwise,
            so slower than the compiled DAQP path of :attr:`native`). Its round-off
            differs from DAQP's (about 1e-14 a solve), which the shipped plans that ride
            a bound amplify (to 1e-2 and more at their end), so it is off by default:
            every solve by DAQP, to the bit as before.
    """

    def __init__(
        self,
        nv: int,
        m: int,
        k: int,
        slack_weight: float = 1e6,
        damping: float = 0.0,
        last_active_set: bool = False,
    ):
        self.nv, self.m, self.k = nv, m, k
        self.weight = 1.0 / damping**2 if damping > 0 else float(slack_weight)
        self.always_relaxed = damping > 0
        self.last_active_set = bool(last_active_set)
        self._problems: dict[tuple[int, int], Any] = {}  # _Problem or NativeProblem
        self._warm = np.zeros(nv, dtype=np.int32)
        self._info = np.zeros(2, dtype=np.int64)  # the latest exit flag, the solves
        self.warm_solves = 0  # solves ended on the last active set (no DAQP call)
        self._last_solution = BoundedSolution(np.zeros(nv), np.zeros(m), np.zeros(nv, bool))
        self._no_rows = np.zeros((0, nv))
        self._no_bounds = np.zeros(0)
        self._open_lower, self._open_upper = np.full(nv, -np.inf), np.full(nv, np.inf)
        self._native: bool | None = None  # DAQP called from compiled code (None: not asked)
        self._pairs: dict[int, np.ndarray] = {}  # per row count: the two workspaces' descriptors
        self._ready: dict[int, np.ndarray] = {}  # those of _pairs whose workspaces are made
        self._first = 1 if self.always_relaxed else 0  # the hard problem (0) tried first

    @property
    def solves(self) -> int:
        """DAQP solves so far (the compiled calls count them too)."""
        return int(self._info[1])

    @solves.setter
    def solves(self, value: int) -> None:
        self._info[1] = value

    @property
    def _flag(self) -> int:
        """DAQP's exit flag of the latest solve."""
        return int(self._info[0])

    @_flag.setter
    def _flag(self, value: int) -> None:
        self._info[0] = value

    @property
    def native(self) -> bool:
        """True when DAQP is called from compiled code
        (:func:`mmplan.limits.daqp_native.available`, asked at the first use)."""
        if self._native is None:
            from .daqp_native import available

            self._native = available()
        return self._native

    def _problem(self, relaxed: int, rows: int) -> Any:
        """The workspace of the hard (0) or relaxed (1) problem with ``rows`` limit
        rows: a :class:`~mmplan.limits.daqp_native.NativeProblem` (its descriptor a row
        of :meth:`_pair`'s array) where :attr:`native`, else a :class:`_Problem`."""
        problem: Any = self._problems.get((relaxed, rows))
        if problem is None:
            nv, m, k = self.nv, self.m, self.k
            if relaxed:
                H = np.diag(np.r_[np.ones(nv), np.full(m, self.weight)])
            else:
                H = np.eye(nv)
            if self.native:
                from .daqp_native import NativeProblem

                desc = self._descriptors(rows)[relaxed]
                problem = NativeProblem(H, nv, m + k, rows, desc)
            else:
                problem = _Problem(H, nv, m + k, rows)
            if relaxed:
                problem.A[:m, nv : nv + m] = np.eye(m)
            self._problems[(relaxed, rows)] = problem
        return problem

    def _descriptors(self, rows: int) -> np.ndarray:
        """Where the hard and the relaxed workspace with ``rows`` limit rows keep their
        descriptors: (2, :data:`~mmplan.kernels.daqp.DESCRIPTOR`), zero until made."""
        pair = self._pairs.get(rows)
        if pair is None:
            pair = self._pairs[rows] = np.zeros((2, DESCRIPTOR), dtype=np.int64)
        return pair

    def _pair(self, rows: int) -> np.ndarray:
        """:meth:`_descriptors` with the workspaces a compiled solve uses made (the hard
        one only where it is solved; :attr:`native` only)."""
        pair = self._ready.get(rows)
        if pair is None:
            for relaxed in range(self._first, 2):
                self._problem(relaxed, rows)
            pair = self._ready[rows] = self._descriptors(rows)
        return pair

    def reset(self) -> None:
        """Forget the warm start (a run starts from the same state of the solver each
        time, so repeated runs are identical to the last bit)."""
        self._warm[:] = 0

    def solve_step(
        self, t, x, q0, task, A, A_drift, residual, Lv, Ll, Lc, step
    ) -> BoundedSolution | None:
        """The bounded solve of an evaluation whose closed form is ``x`` (nv,): None when
        ``x`` keeps the box and rows of ``step`` (a
        :class:`~mmplan.limits.StepConstraints`; the closed form stands, bit for bit),
        else the QP's solution with ``b_J, b_A`` of Eq. (13) from the task terms
        ``task`` (``jacobian, drift, error, error_rate``), ``A`` (k, nv), ``A_drift``,
        ``residual = A q'`` (k,) and the gains ``Lv, Ll`` (m,), ``Lc`` (k,). Where
        :attr:`native`, one compiled call (:func:`mmplan.kernels.daqp.bounded_step`)
        does it all, up to an infeasible relaxed problem; with :attr:`last_active_set`,
        one (:func:`mmplan.kernels.limits.bounded_step`) checks the closed form and,
        where it breaks a bound, solves on the last active set, DAQP only where that is
        not the minimiser."""
        lb, ub, G, row_lower, row_upper = self._step_data(step)
        if self.native and not self.last_active_set:
            from ..kernels import daqp as daqp_kernels

            b_J, b_A = np.empty(self.m), np.empty(self.k)
            solution = self._new_solution()
            status = daqp_kernels.bounded_step(
                x, lb, ub, G, row_lower, row_upper, task.drift, task.error_rate, task.error,
                A_drift, residual, Lv, Ll, Lc, q0, task.jacobian, A, self._pair(step.rows),
                self._first, self._warm, b_J, b_A, *solution[:3], self._info,
            )  # fmt: skip
            return self._native_outcome(
                status, solution, t, q0, task.jacobian, b_J, A, b_A, lb, ub, step
            )
        if step.rows:
            if limit_kernels.within_step(x, lb, ub, G, row_lower, row_upper):
                return None
        elif limit_kernels.within_bounds(x, lb, ub):
            return None
        b_J, b_A = np.empty(self.m), np.empty(self.k)
        if not self.last_active_set:  # b of Eq. (13) alone, then DAQP
            generator_kernels.extended_rhs(
                task.drift, task.error_rate, task.error, A_drift, residual, Lv, Ll, Lc, b_J, b_A
            )
        else:
            solution = self._new_solution()
            if limit_kernels.bounded_step(
                lb, ub, G, row_lower, row_upper, task.drift, task.error_rate, task.error,
                A_drift, residual, Lv, Ll, Lc, q0, task.jacobian, A, self._warm_weight(),
                self._warm, UPPER, b_J, b_A, *solution[:3],
            ):  # fmt: skip
                self.warm_solves += 1
                return solution
        if not step.rows:
            G = row_lower = row_upper = None
        return self.solve(
            t, q0, task.jacobian, b_J, A, b_A, lb, ub, G, row_lower, row_upper, warm_tried=True
        )

    def _step_data(self, step):
        """``(lb, ub, G, row_lower, row_upper)`` of ``step``, open sides and no rows as
        arrays (``-inf`` / ``inf``, (0, nv))."""
        lb = self._open_lower if step.lower is None else step.lower
        ub = self._open_upper if step.upper is None else step.upper
        if step.rows:
            return lb, ub, step.G, step.row_lower, step.row_upper
        return lb, ub, self._no_rows, self._no_bounds, self._no_bounds

    def _native_outcome(
        self, status, solution, t=0.0, q0=None, J=None, b_J=None, A=None, b_A=None, lb=None,
        ub=None, step=None,
    ) -> BoundedSolution | None:  # fmt: skip
        """What a compiled bounded solve's ``status`` (:data:`mmplan.kernels.daqp.KEPT`
        ...) means: the closed form stands (None), ``solution``, neither problem
        feasible (:meth:`_infeasible`, from the QP's data), a workspace not set up
        (``daqp.Model``'s error)."""
        if status == KEPT:
            return None
        if status == HARD or status == RELAXED:
            return solution
        if status == SETUP_FAILED:
            raise setup_failure(t)
        G, row_lower, row_upper = self._step_data(step)[2:]  # no rows: (0, nv)
        return self._infeasible(t, q0, J, b_J, A, b_A, lb, ub, G, row_lower, row_upper)

    def _warm_weight(self) -> float:
        """``weight`` of :func:`~mmplan.kernels.limits.bounded_step`: ``W`` (relaxed), 0
        (hard) or -1 (the last active set not tried)."""
        if not self.last_active_set:
            return -1.0
        return self.weight if self.always_relaxed else 0.0

    def _new_solution(self) -> BoundedSolution:
        """New arrays for a solution on the last active set to be written into."""
        return BoundedSolution(np.empty(self.nv), np.zeros(self.m), np.empty(self.nv, np.bool_))

    def solve(
        self,
        t: float,
        q0: np.ndarray,
        J: np.ndarray,
        b_J: np.ndarray,
        A: np.ndarray,
        b_A: np.ndarray,
        lb: np.ndarray,
        ub: np.ndarray,
        G: np.ndarray | None = None,
        row_lower: np.ndarray | None = None,
        row_upper: np.ndarray | None = None,
        warm_tried: bool = False,
    ) -> BoundedSolution:
        """The QP's solution for ``q0''`` (nv,), ``J`` (m, nv), ``b_J`` (m,), ``A``
        (k, nv), ``b_A`` (k,), box ``lb, ub`` (nv,) and optional rows ``G`` (r, nv) with
        ``row_lower, row_upper`` (r,); raises LimitsInfeasible if even the relaxed
        problem has no solution (the limits contradict the Pfaffian rows). ``warm_tried``:
        the last active set was tried already (:meth:`solve_step`)."""
        solution = self._solve(t, q0, J, b_J, A, b_A, lb, ub, G, row_lower, row_upper, warm_tried)
        if solution is not None:
            return solution
        return self._infeasible(t, q0, J, b_J, A, b_A, lb, ub, G, row_lower, row_upper)

    def _infeasible(self, t, q0, J, b_J, A, b_A, lb, ub, G, row_lower, row_upper):
        """:meth:`solve` where neither problem is feasible (DAQP's flag in ``_flag``):
        with rows, the first phase's least violation and the problem again with the rows
        moved by it (module docstring); without, LimitsInfeasible."""
        flag = self._flag
        if G is not None and G.shape[0]:
            assert row_lower is not None and row_upper is not None  # rows come with bounds
            sigma, x = self._least_violation(t, q0, A, b_A, lb, ub, G, row_lower, row_upper)
            tol = LOWERED_TOLERANCE * np.maximum(1.0, np.abs(row_lower))
            lower = row_lower - np.maximum(sigma, 0.0) - tol
            tol = LOWERED_TOLERANCE * np.maximum(1.0, np.abs(row_upper))
            upper = row_upper - np.minimum(sigma, 0.0) + tol
            solution = self._solve(t, q0, J, b_J, A, b_A, lb, ub, G, lower, upper)
            if solution is not None:
                return solution._replace(lowered=sigma)
            # round-off left the moved rows just out of reach: the first phase's answer
            active = (x <= lb) | (x >= ub)
            return BoundedSolution(x, -b_J - J @ x, active, sigma)
        raise LimitsInfeasible(
            t, f"the QP solver (DAQP) returned exit flag {flag} with the task relaxed"
        )

    def _solve(self, t, q0, J, b_J, A, b_A, lb, ub, G, row_lower, row_upper, warm_tried=False):
        """The hard problem's solution, else the relaxed one's, else None (the exit
        flag in ``_flag``); each first on the last active set (:meth:`_warm_solve`),
        then by DAQP (where :attr:`native` and the last active set is not tried: one
        compiled call, :func:`mmplan.kernels.daqp.bounded_qp`)."""
        nv, m = self.nv, self.m
        rows = 0 if G is None else G.shape[0]
        if self.native and not self.last_active_set:
            from ..kernels import daqp as daqp_kernels

            if not rows:
                G, row_lower, row_upper = self._no_rows, self._no_bounds, self._no_bounds
            solution = self._new_solution()
            status = daqp_kernels.bounded_qp(
                q0, J, b_J, A, b_A, lb, ub, G, row_lower, row_upper, self._pair(rows),
                self._first, self._warm, *solution[:3], self._info,
            )  # fmt: skip
            if status == SETUP_FAILED:
                raise setup_failure(t)
            return solution if status != INFEASIBLE else None
        for relaxed in (1,) if self.always_relaxed else (0, 1):
            if not warm_tried and self._warm_solve(
                q0, J, b_J, A, b_A, lb, ub, G, row_lower, row_upper, relaxed
            ):
                return self._last_solution
            warm_tried = False
            problem = self._problem(relaxed, rows)
            n = problem.H.shape[0]
            limit_kernels.qp_fill(
                q0,
                J,
                b_J,
                A,
                b_A,
                lb,
                ub,
                problem.f,
                problem.A,
                problem.upper,
                problem.lower,
                n,
                INF,
            )
            if rows:
                limit_kernels.qp_rows(
                    G,
                    row_lower,
                    row_upper,
                    problem.A,
                    problem.upper,
                    problem.lower,
                    problem.equalities,
                    n,
                    INF,
                )
            try:
                x, _, flag, info = problem.solve(self._warm)
            except RuntimeError as exc:  # daqp.Model's: its setup failed, now or before
                raise setup_failure(t) from exc
            self.solves += 1
            self._flag = flag
            if flag >= 1:
                x = np.array(x)
                slack = x[nv : nv + m] if n > nv else np.zeros(m)
                q_ddot = x[:nv].copy()
                active = np.empty(nv, dtype=np.bool_)
                lam = np.asarray(info["lam"], dtype=float)
                limit_kernels.qp_finish(
                    q_ddot, lam, problem.lower, problem.upper, active, self._warm, ACTIVE, UPPER
                )
                return BoundedSolution(q_ddot, slack, active)
        return None

    def _warm_solve(self, q0, J, b_J, A, b_A, lb, ub, G, row_lower, row_upper, relaxed):
        """True when the QP's minimiser is the one on the last active bounds with the
        rows free (:func:`mmplan.kernels.limits.qp_warm`, in ``_last_solution``): the solve DAQP
        would end at once from that warm start, in one compiled call."""
        if not self.last_active_set or (relaxed and not self.always_relaxed):
            return False
        if G is None:
            G, row_lower, row_upper = self._no_rows, self._no_bounds, self._no_bounds
        weight = self.weight if relaxed else 0.0
        solution = self._new_solution()
        hit = limit_kernels.qp_warm(
            q0, J, b_J, A, b_A, lb, ub, G, row_lower, row_upper, weight, self._warm, UPPER,
            *solution[:3],
        )  # fmt: skip
        if hit:
            self.warm_solves += 1
            self._last_solution = solution
        return hit

    def _least_violation(self, t, q0, A, b_A, lb, ub, G, row_lower, row_upper):
        """The first phase (module docstring): ``(sigma, x)``, the least the rows (r,)
        must move for the box and the Pfaffian rows to keep them and an acceleration
        (nv,) that does, clipped to the box; raises LimitsInfeasible when even the box
        and the Pfaffian rows contradict each other."""
        import daqp

        nv, k, r = self.nv, A.shape[0], G.shape[0]
        n = nv + r
        H = np.diag(np.r_[np.full(nv, MU), np.ones(r)])
        f = np.r_[-MU * q0, np.zeros(r)]
        rows = np.zeros((k + r, n))
        rows[:k, :nv] = A
        rows[k:, :nv] = G
        rows[k:, nv:] = np.eye(r)
        upper = np.r_[np.minimum(ub, INF), np.full(r, INF), -b_A]
        lower = np.r_[np.maximum(lb, -INF), np.full(r, -INF), -b_A]
        upper = np.r_[upper, np.minimum(row_upper, INF)]
        lower = np.r_[lower, np.maximum(row_lower, -INF)]
        sense = np.zeros(n + k + r, dtype=np.int32)
        sense[n : n + k] = EQUALITY
        x, _, flag, _ = daqp.solve(H, f, rows, upper, lower, sense)
        self.solves += 1
        if flag < 1:
            raise LimitsInfeasible(
                t,
                f"the QP solver (DAQP) returned exit flag {flag}: the limits' box contradicts "
                "the Pfaffian rows",
            )
        x = np.array(x, dtype=float)
        return x[nv:], np.clip(x[:nv], lb, ub)


__all__ = ["BoundedSolution", "BoundedSolver"]
