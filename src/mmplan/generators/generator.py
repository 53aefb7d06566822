"""The generator family (base class :class:`Generator`) and Eq. (13)'s
acceleration-level pseudo-inverse with Pfaffian constraints (:class:`PseudoInverse`)."""

from __future__ import annotations

import abc
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from ..exceptions import Diverged, MmplanError, SingularityError
from ..kernels import generators as generator_kernels
from ..kernels.daqp_layout import HARD, KEPT, RELAXED
from ..limits import BoundedSolver, JointLimits, Limit, StepConstraints, combine
from ..model import RobotModel
from ..objectives import Manipulability, Objective
from ..platforms import PlatformConstraint
from ..tasks import Task, TaskState
from .compiled import FusedEvaluation
from .compiled_bounded import FusedBounded
from .evaluation import Evaluation

RECORD, CHECK_LIMITS = generator_kernels.FLAG_RECORD, generator_kernels.FLAG_CHECK_LIMITS
SINGULAR, CLOSED_FORM = generator_kernels.STATUS_SINGULAR, generator_kernels.STATUS_CLOSED_FORM
BOX = generator_kernels.STATUS_BOX


@dataclass(frozen=True)
class Gains:
    """Diagonal gains of the imposed error dynamics (METHOD.md):
    ``e'' + Lv e' + Ll e = 0`` and ``(A q')' + Lc (A q') = 0``.

    Each is a positive scalar or a sequence of positive per-row values [1/s^2, 1/s, 1/s].
    Defaults are the paper's: ``Ll = 1, Lv = 2, Lc = 3``.
    """

    Ll: float | Sequence[float] = 1.0
    Lv: float | Sequence[float] = 2.0
    Lc: float | Sequence[float] = 3.0
    _arrays: dict[str, np.ndarray] = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        for name in ("Ll", "Lv", "Lc"):
            value = np.atleast_1d(np.asarray(getattr(self, name), dtype=float))
            if value.ndim != 1 or not np.all(np.isfinite(value)) or np.any(value <= 0):
                raise MmplanError(f"gain {name} must be positive, got {getattr(self, name)}")
            self._arrays[name] = value

    def vector(self, name: str, size: int) -> np.ndarray:
        """Gain ``name`` broadcast to shape (size,)."""
        value = self._arrays[name]
        if value.size not in (1, size):
            raise MmplanError(f"gain {name} has {value.size} values, expected 1 or {size}")
        return np.broadcast_to(value, (size,)).copy()


class Generator(abc.ABC):
    """The generator family: an acceleration ``q''`` that imposes the error dynamics of
    Eq. (13) on the task and the Pfaffian rows, plus a null-space acceleration ``q0''``::

        q'' = -Jx# b + (I - Jx# Jx) q0'' = q0'' - Jx^T G^-1 (b + Jx q0'')

    with ``Jx = [J; A]``, ``b = [J' q' - d'' + Lv (J q' - d') + Ll e;  A' q' + Lc A q']``
    and ``G = Jx Jx^T + lambda^2 I``: one Cholesky solve of an (m+k)-square system.
    ``lambda = 0`` is the paper's exact pseudo-inverse; ``lambda > 0`` damps the task rows
    only (METHOD.md, "Beyond the paper"): ``A q'' = -b_A`` stays exact, the task is
    solved in the null space of ``A`` with ``Jt^T (Jt Jt^T + lambda^2 I)^-1``,
    ``Jt = J N_A``. A subclass gives ``q0''`` (:meth:`null_space_acceleration`):
    :class:`PseudoInverse` none (Eq. (13)), :class:`~mmplan.generators.VibrationReduction`
    Eq. (20).

    With ``limits`` (:class:`~mmplan.limits.Limit`), the closed form is computed first
    and returned, bit for bit, whenever it satisfies the step's constraints
    (:class:`~mmplan.limits.StepConstraints`: every limit's box and rows, combined);
    otherwise the bounded least-squares problem of :mod:`mmplan.limits.bounded_solve` is
    solved (DAQP). The step's constraints are an argument of :meth:`evaluate` (the
    integrators compute them once per sample with :meth:`step_constraints`, so RK4's
    stages and adaptive sub-steps share those of the step actually taken); without one,
    those of a step of ``limits_dt`` from the evaluated state.

    Args:
        model: Robot model.
        task: Primary task with its reference.
        platform: Pfaffian constraint plugin.
        gains: ``Ll, Lv, Lc``.
        damping: ``lambda`` of the damped pseudo-inverse [same units as ``Jx``].
        arm_indices: Arm coordinates ``q_r`` (default: every coordinate not the platform's).
        limits: Limits to respect, in priority order (empty or None: the paper's
            unbounded generator; one Limit alone is taken as a sequence of one); limits
            that restrict nothing are dropped, one with an ``nv`` must match the model.
        limits_dt: Step [s] of the constraints of an evaluation given none.
        slack_weight: ``W`` of the task slack when the limits force relaxing the task.
    """

    name: str

    def __init__(
        self,
        model: RobotModel,
        task: Task,
        platform: PlatformConstraint,
        gains: Gains | None = None,
        damping: float = 0.0,
        arm_indices: np.ndarray | None = None,
        limits: Sequence[Limit] = (),
        limits_dt: float = 0.01,
        slack_weight: float = 1e6,
    ):
        if not damping >= 0:
            raise MmplanError(f"damping must be >= 0, got {damping}")
        gains = gains or Gains()
        self.model = model
        self.task = task
        self.platform = platform
        if arm_indices is None:
            arm_indices = complement(model.nv, platform.platform_indices)
        self.arm_indices = np.asarray(arm_indices, dtype=int)
        self.m = task.dim
        self.k = platform.num_constraints
        self.nv = model.nv
        if self.m + self.k > self.nv:
            raise MmplanError(
                f"task dimension {self.m} + {self.k} constraints exceed the {self.nv} "
                "coordinates: the extended Jacobian cannot have full row rank"
            )
        self.Ll = gains.vector("Ll", self.m)
        self.Lv = gains.vector("Lv", self.m)
        self.Lc = gains.vector("Lc", self.k)
        self.damping = float(damping)
        self.manipulability = Manipulability.of(
            model,
            task.frame_id,
            task.manipulability_rows,
            self.arm_indices,
            platform.platform_indices,
        )
        self._damping_sq = self.damping**2
        self._zero_q0 = np.zeros(self.nv)
        if not (np.isfinite(limits_dt) and limits_dt > 0):
            raise MmplanError(f"limits_dt must be a positive step [s], got {limits_dt}")
        self.limits = self._checked_limits(limits)
        self.limits_dt = float(limits_dt)
        # no limit reads the model: an evaluation given no step checks its closed form
        # against them (Limit.admits) before it builds their constraints
        self._model_free = all(limit.model_free for limit in self.limits)
        self.solver = (
            BoundedSolver(self.nv, self.m, self.k, slack_weight, self.damping)
            if self.limits
            else None
        )
        self._fused: FusedEvaluation | None | bool = False  # False: not built yet
        self._fused_bounded: FusedBounded | None | Literal[False] = False  # its bounded solve

    # -------------------------------------------------------------------- limits
    def _checked_limits(self, limits: Sequence[Limit] | None) -> tuple[Limit, ...]:
        """``limits`` as a tuple of those that restrict something (checked types and
        sizes)."""
        if limits is None:
            return ()
        if isinstance(limits, Limit):
            limits = (limits,)
        for limit in limits:
            if not isinstance(limit, Limit):
                raise MmplanError(f"limits must be Limit objects, got {type(limit).__name__}")
            nv = getattr(limit, "nv", self.nv)
            if nv != self.nv:
                raise MmplanError(f"limits cover {nv} coordinates, the model has {self.nv}")
        return tuple(limit for limit in limits if limit.restricts)

    @property
    def joint_limits(self) -> JointLimits | None:
        """The :class:`~mmplan.limits.JointLimits` among :attr:`limits` (None: none)."""
        return next((lim for lim in self.limits if isinstance(lim, JointLimits)), None)

    def compile_bounded(self, t: float, q: np.ndarray, q_dot: np.ndarray) -> None:
        """Build the compiled bounded solve of a compiled evaluation whose joint limits'
        box it solves in the evaluation's own call, and compile that call (one
        evaluation at ``(t, q, q')`` that checks nothing: no QP is solved, no state
        changes): a run's warm-up (:func:`mmplan.recorder.warm_up`) does it before its
        clock starts, so that no kernel compiles when a bound first becomes active."""
        if self._fused is False:
            self._fused = FusedEvaluation.build(self)
        fused = self._fused
        if not isinstance(fused, FusedEvaluation) or not fused.checks_limits:
            return
        lane = self._lane(fused)
        if lane is not None and lane.joins():
            fused(t, q, q_dot, 0, lane)

    def _lane(self, fused: FusedEvaluation) -> FusedBounded | None:
        """The compiled bounded solve of ``fused``, built on first use (and again for a
        rebuilt evaluation); None where there is none (:meth:`FusedBounded.build`)."""
        lane = self._fused_bounded
        if lane is False or (lane is not None and lane.fused is not fused):
            lane = self._fused_bounded = FusedBounded.build(self, fused)
        return lane

    def step_constraints(
        self, q: np.ndarray, q_dot: np.ndarray, dt: float | None = None
    ) -> StepConstraints | None:
        """What every limit asks of ``q''`` for a step of ``dt`` [s] (default
        ``limits_dt``) from ``(q, q')``, combined (:func:`mmplan.limits.combine`);
        None without limits."""
        if not self.limits:
            return None
        dt = self.limits_dt if dt is None else dt
        model = self.model
        return combine([limit.constraints(model, q, q_dot, dt) for limit in self.limits], self.nv)

    def jump_surface(self) -> Callable[[np.ndarray], float] | None:
        """``s(q)`` whose sign changes mark jumps of the right-hand side ``q''`` (the
        adaptive integrator restarts there, :mod:`mmplan.events`); None: it has none."""
        return None

    def kernel_objectives(self) -> Sequence[Objective] | None:
        """The objectives whose weighted sum is :meth:`null_space_acceleration`, for the
        compiled evaluation (:mod:`mmplan.generators.compiled`; empty: ``q0'' = 0``);
        None (the default): this generator's ``q0''`` has no compiled form."""
        return None

    @abc.abstractmethod
    def null_space_acceleration(
        self,
        t: float,
        q: np.ndarray,
        q_dot: np.ndarray,
        error: np.ndarray,
        error_rate: np.ndarray,
        record: bool = True,
    ) -> tuple[np.ndarray | None, float, float]:
        """``(q0'', v, c)`` at the state of the last ``model.update``: the null-space
        acceleration (None: zero), the arm's manipulability (nan where only recorded and
        ``record`` is false) and the switching value (nan where not defined)."""

    # -------------------------------------------------------------------- closed form
    @staticmethod
    def _singular(t: float) -> SingularityError:
        return SingularityError(
            f"extended Jacobian [J; A] lost rank at t = {t:.4f} s; set generator.damping"
            " > 0 for a damped pseudo-inverse"
        )

    def evaluate(
        self, t: float, q: np.ndarray, q_dot: np.ndarray, step: StepConstraints | None = None
    ) -> Evaluation:
        """Commanded acceleration and the recorded quantities at ``(t, q, q')``.

        One kinematics update, the task and platform terms, then Eq. (13) / (20) in one
        compiled call (:func:`mmplan.kernels.generators.solve_extended`): ``G = Jx Jx^T``
        is factored by Cholesky, no inverse is formed (``lambda > 0``: the task-priority
        damped form of :meth:`_task_priority`). Where the task, the platform and the
        objectives all have a compiled form, everything past Pinocchio is one compiled
        call instead (:class:`~mmplan.generators.compiled.FusedEvaluation`), with the
        same numbers to the bit. With limits, a closed form that breaks
        ``step`` (as :meth:`step_constraints` returns it; None: those of a step of
        ``limits_dt`` from ``(q, q')``) is replaced by the bounded solve (``slack``,
        ``bounded`` recorded). Returned arrays are new.
        """
        return self._evaluate(t, q, q_dot, step, True)

    def acceleration(
        self, t: float, q: np.ndarray, q_dot: np.ndarray, step: StepConstraints | None = None
    ) -> np.ndarray:
        """Commanded acceleration ``q''`` at ``(t, q, q')``, shape (nv,) (the RK4 stages:
        nothing is computed only to be recorded); ``step`` as in :meth:`evaluate`."""
        return self._evaluate(t, q, q_dot, step, False).q_ddot

    def _evaluate(self, t, q, q_dot, step: StepConstraints | None, record: bool) -> Evaluation:
        """:meth:`evaluate`; with ``record=False`` what is only recorded (Eq. (13)'s
        manipulability) is left nan."""
        if step is None and self.solver is not None and not self._model_free:
            step = self.step_constraints(q, q_dot)
        fused = self._fused
        if fused is False:
            fused = self._fused = FusedEvaluation.build(self)
        if fused is not None:
            return self._evaluate_fused(fused, t, q, q_dot, step, record)
        self.model.update(q, q_dot)
        ts = self.task.compute(self.model, q_dot, t)
        platform = self.platform
        q0, manip, c = self.null_space_acceleration(t, q, q_dot, ts.error, ts.error_rate, record)
        A = platform.compute_matrix(q)
        A_drift = platform.compute_drift(q, q_dot)
        q0 = self._zero_q0 if q0 is None else q0
        if self.damping > 0:
            q_ddot, residual = self._task_priority(ts, A, A_drift, q_dot, q0, t)
        else:
            q_ddot = np.empty(self.nv)
            residual = np.empty(self.k)
            if not generator_kernels.solve_extended(
                ts.jacobian,
                ts.drift,
                ts.error,
                ts.error_rate,
                A,
                A_drift,
                q_dot,
                self.Ll,
                self.Lv,
                self.Lc,
                q0,
                self._damping_sq,
                q_ddot,
                residual,
            ):
                raise self._failure(t, ts.jacobian, ts.drift)
        step = self._step_to_check(q, q_dot, q_ddot, step)
        if step is None:  # no limit, or model-free limits that admit it: the closed form
            return Evaluation(q_ddot, ts.error, ts.error_rate, manip, residual, c)
        return self._bounded(t, q_ddot, q0, ts, A, A_drift, residual, step, manip, c)

    def _evaluate_fused(self, fused, t, q, q_dot, step, record) -> Evaluation:
        """:meth:`_evaluate` by one compiled call (:class:`FusedEvaluation`), the same
        numbers to the bit; the limits and the errors as the Python path (a call that
        checks the joint limits itself has :meth:`_step_to_check`'s answer, and, once
        their box's compiled solve is built, solves it in the same call where needed)."""
        check = step is None and fused.checks_limits
        flags = (RECORD if record else 0) | (CHECK_LIMITS if check else 0)
        lane = self._fused_bounded
        box = lane if check and lane and lane.fused is fused and lane.joins() else None
        closed, status = fused(t, q, q_dot, flags, box)
        if status == CLOSED_FORM and (check or self.solver is None):
            return closed
        if status == SINGULAR:
            J, drift = fused.terms()[:2]
            raise self._failure(t, J, drift)
        if status >= BOX:  # the box's solve ran in the same call
            assert box is not None
            bounded, solved = box, status - BOX
        else:
            lane = self._lane(fused)
            if lane is None or (step is None and not lane.box) or lane.solver.last_active_set:
                step = (
                    self.step_constraints(q, q_dot)
                    if check
                    else self._step_to_check(q, q_dot, closed.q_ddot, step)
                )
                if step is None:  # checked before the terms are copied out
                    return closed
                q_ddot, error, error_rate, manip, residual, c = closed[:6]
                J, drift, A, A_drift, q0 = fused.terms()
                ts = TaskState(error, error_rate, J, drift)
                return self._bounded(t, q_ddot, q0, ts, A, A_drift, residual, step, manip, c)
            bounded, solved = lane, lane.solve(q, q_dot, self.limits_dt, step)  # one call
        if solved == KEPT:  # no limit active: the closed form, bit for bit
            return closed
        if solved == HARD or solved == RELAXED:
            return bounded.evaluation(closed, solved)
        sol = bounded.fallback(t, solved, step)
        return self._outcome(sol, *closed[:6])

    def _failure(self, t: float, J: np.ndarray, drift: np.ndarray) -> MmplanError:
        """The error of a solve whose ``G`` failed its pivot test: Diverged when the task
        Jacobian ``J`` or drift is not finite (inf / nan fails the test too, but that is
        no lost rank), else the singularity."""
        if not (np.isfinite(J).all() and np.isfinite(drift).all()):
            return Diverged(t, "numeric overflow: the task Jacobian or drift is not finite")
        return self._singular(t)

    def _step_to_check(self, q, q_dot, q_ddot, step) -> StepConstraints | None:
        """The step constraints the closed form ``q_ddot`` is to be checked against (those
        given, else those of a step of ``limits_dt`` from ``(q, q')``), or None where it
        stands as it is: no limit, or every (model-free) limit admits it without building
        its box."""
        if self.solver is None:
            return None
        if step is None:
            dt = self.limits_dt
            if all(limit.admits(q, q_dot, dt, q_ddot) for limit in self.limits):
                return None
            step = self.step_constraints(q, q_dot)
        return step

    def _bounded(self, t, q_ddot, q0, ts, A, A_drift, residual, step, manip, c) -> Evaluation:
        """The closed form ``q_ddot`` where it keeps ``step`` (bit for bit), else the
        bounded solve's minimiser (``slack`` and the active set recorded)."""
        assert self.solver is not None
        sol = self.solver.solve_step(
            t, q_ddot, q0, ts, A, A_drift, residual, self.Lv, self.Ll, self.Lc, step
        )
        return self._outcome(sol, q_ddot, ts.error, ts.error_rate, manip, residual, c)

    @staticmethod
    def _outcome(sol, q_ddot, error, error_rate, manip, residual, c) -> Evaluation:
        """The evaluation of a bounded solve ``sol`` (None: no limit active, the closed
        form ``q_ddot`` bit for bit)."""
        if sol is None:
            return Evaluation(q_ddot, error, error_rate, manip, residual, c)
        slack = math.sqrt(float(sol.slack @ sol.slack))
        return Evaluation(sol.q_ddot, error, error_rate, manip, residual, c, slack, sol.active)

    def _rhs(self, ts, A_drift, residual) -> tuple[np.ndarray, np.ndarray]:
        """``b = [b_J; b_A]`` of Eq. (13): ``b_J = J' q' - d'' + Lv e' + Ll e`` (m,),
        ``b_A = A' q' + Lc A q'`` (k,) (one compiled call)."""
        b_J, b_A = np.empty(self.m), np.empty(self.k)
        generator_kernels.extended_rhs(
            ts.drift,
            ts.error_rate,
            ts.error,
            A_drift,
            residual,
            self.Lv,
            self.Ll,
            self.Lc,
            b_J,
            b_A,
        )
        return b_J, b_A

    def _task_priority(self, ts, A, A_drift, q_dot, q0, t):
        """Damped inverse of the task rows only (METHOD.md)::

            x_A = -A# b_A,  N_A = I - A# A,  x0 = x_A + N_A q0''
            Jt  = J N_A,    q'' = x0 + Jt^T (Jt Jt^T + lambda^2 I)^-1 (-b_J - J x0)

        so ``A q'' = -b_A`` for every ``lambda``. Returns ``(q'', A q')``."""
        residual = A @ q_dot
        b_J, b_A = self._rhs(ts, A_drift, residual)
        AAt = A @ A.T
        try:
            ok = np.linalg.cond(AAt) < 1e12
        except np.linalg.LinAlgError:
            ok = False
        if not ok:
            raise self._singular(t)
        A_pinv = A.T @ np.linalg.inv(AAt)
        N_A = np.eye(self.nv) - A_pinv @ A
        x0 = -A_pinv @ b_A + N_A @ q0
        J = ts.jacobian
        Jt = J @ N_A
        G = Jt @ Jt.T + self._damping_sq * np.eye(self.m)
        q_ddot = x0 + Jt.T @ np.linalg.solve(G, -b_J - J @ x0)
        return q_ddot, residual


class PseudoInverse(Generator):
    """Eq. (13): ``q'' = -Jx# b``, the acceleration-level pseudo-inverse with no
    null-space term (``q0'' = 0``); arguments as :class:`Generator`."""

    name = "eq13"

    def kernel_objectives(self) -> Sequence[Objective] | None:
        """None: ``q0'' = 0`` (a subclass that changes :meth:`null_space_acceleration`
        has no compiled form)."""
        if type(self).null_space_acceleration is not PseudoInverse.null_space_acceleration:
            return None
        return ()

    def null_space_acceleration(
        self,
        t: float,
        q: np.ndarray,
        q_dot: np.ndarray,
        error: np.ndarray,
        error_rate: np.ndarray,
        record: bool = True,
    ) -> tuple[np.ndarray | None, float, float]:
        """``(None, v, nan)``: Eq. (13) has no null-space term and no switching value;
        ``v`` is computed only to be recorded (``record``; nan otherwise)."""
        if not record:
            return None, float("nan"), float("nan")
        jacobian = self.model.frame_jacobian(self.task.frame_id)
        return None, self.manipulability.value(jacobian), float("nan")


def complement(n: int, indices: np.ndarray) -> np.ndarray:
    """``0..n-1`` without ``indices``, sorted, shape (n - len(unique indices),): what
    ``np.setdiff1d(np.arange(n), indices)`` gives, without its import of numpy.ma (a
    start-up cost of ``mmplan validate``)."""
    keep = np.ones(n, dtype=bool)
    keep[np.asarray(indices, dtype=int)] = False
    return np.flatnonzero(keep)
