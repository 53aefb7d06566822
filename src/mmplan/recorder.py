"""The recording loop of a run: samples of an integration into a :class:`Result`."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from .exceptions import Diverged, LimitsInfeasible, MmplanError, SingularityError
from .generators import Generator
from .integrators import RollingProjection, integrate
from .interrupts import run_interruptibly
from .platforms import PlatformConstraint
from .result import STATUS_DIVERGED, STATUS_OK, STATUS_SINGULAR, Result
from .tasks import Task

ProgressCallback = Callable[[float, float], None]


class Recorder:
    """Preallocated arrays for the ``n`` samples of a run, filled one sample at a time.

    Args:
        times: Sample times ``t_k = k dt`` [s], shape (n,).
        generator: The generator being integrated (its evaluations are counted through
            :meth:`evaluate` and :meth:`acceleration`).
        task: Its task (the reference is sampled at each ``t_k``).
        platform: Its platform (a coordinate past its range stops the run).
    """

    def __init__(
        self, times: np.ndarray, generator: Generator, task: Task, platform: PlatformConstraint
    ):
        n, nv, m = len(times), generator.nv, task.dim
        self.times = times
        self.generator, self.task, self.platform = generator, task, platform
        self.q, self.q_dot, self.q_ddot = (np.empty((n, nv)) for _ in range(3))
        self.error, self.error_rate, self.reference = (np.empty((n, m)) for _ in range(3))
        self.manipulability, self.residual, self.switching = (np.empty(n) for _ in range(3))
        self.slack, self.bounded = np.zeros(n), np.zeros((n, nv), bool)
        self.count = 0
        self.evaluations = 0
        self.status, self.message = STATUS_OK, ""
        self.diverged_at: float | None = None
        #: the velocity correction after steps that used the bounded solve (None: no limits)
        self.projection = RollingProjection.of(generator, n)
        recordings = (limit.recording(n) for limit in generator.limits)
        self.recordings = [rec for rec in recordings if rec is not None]

    def evaluate(self, t: float, q: np.ndarray, q_dot: np.ndarray, *step: Any):
        """The generator's evaluation, counted (``step``: the step constraints, when the
        integrator passes them)."""
        self.evaluations += 1
        return self.generator.evaluate(t, q, q_dot, *step)

    def acceleration(self, t: float, q: np.ndarray, q_dot: np.ndarray, *step: Any):
        """The generator's stage acceleration, counted."""
        self.evaluations += 1
        return self.generator.acceleration(t, q, q_dot, *step)

    def record(self, k: int, t: float, q: np.ndarray, q_dot: np.ndarray, ev) -> None:
        """Store sample ``k``; raises Diverged for a non-finite acceleration or a
        coordinate past its platform range (a steering angle past its stop)."""
        # A sum is finite only if every term is: one reduction for the NaN check.
        if not math.isfinite(float(ev.q_ddot.sum()) + ev.manipulability):
            raise Diverged(t, "commanded acceleration is not finite")
        outside = self.platform.range_violation(q)
        if outside is not None:
            raise Diverged(t, outside)
        self.q[k], self.q_dot[k], self.q_ddot[k] = q, q_dot, ev.q_ddot
        self.error[k], self.error_rate[k] = ev.error, ev.error_rate
        self.reference[k] = self.task.reference.sample(t).value
        self.manipulability[k] = ev.manipulability
        self.residual[k] = math.hypot(*ev.constraint_residual.tolist())
        self.switching[k] = ev.switching
        self.slack[k] = ev.slack
        if ev.bounded is not None:
            self.bounded[k] = ev.bounded
        for recording in self.recordings:
            recording.sample(k, t, q_dot, ev)
        self.count = k + 1

    def consume(
        self, samples: Iterable, duration: float, progress: ProgressCallback | None = None
    ) -> None:
        """Record every ``(t, q, q', evaluation)`` of ``samples``; a divergence, a lost
        rank or infeasible limits end the run with that status (samples so far kept)."""
        try:
            for k, (t, q, q_dot, ev) in enumerate(samples):
                self.record(k, t, q, q_dot, ev)
                if progress is not None and k % 50 == 0:
                    progress(t, duration)
        except Diverged as exc:
            self.status, self.diverged_at, self.message = STATUS_DIVERGED, float(exc.t), str(exc)
        except SingularityError as exc:
            at = float(self.times[self.count])
            self.status, self.diverged_at, self.message = STATUS_SINGULAR, at, str(exc)
        except LimitsInfeasible as exc:
            self.status, self.diverged_at, self.message = STATUS_DIVERGED, float(exc.t), str(exc)

    @property
    def last_time(self) -> float:
        """Time of the last recorded sample [s] (0 before any)."""
        return float(self.times[self.count - 1]) if self.count else 0.0

    def result(self, **run: Any) -> Result:
        """The :class:`Result` of the samples recorded; ``run``: the fields that describe
        the run rather than its samples (names, indices, dt, duration, wall time, ...)."""
        c = self.count
        limited = bool(self.generator.limits)
        corrections = None if self.projection is None else self.projection.corrections
        return Result(
            t=self.times[:c].copy(),
            q=self.q[:c],
            q_dot=self.q_dot[:c],
            q_ddot=self.q_ddot[:c],
            error=self.error[:c],
            error_rate=self.error_rate[:c],
            reference=self.reference[:c],
            manipulability=self.manipulability[:c],
            constraint_residual=self.residual[:c],
            switching=self.switching[:c],
            status=self.status,
            diverged_at=self.diverged_at,
            message=self.message,
            evaluations=self.evaluations,
            limits=self.generator.joint_limits,
            slack=self.slack[:c] if limited else None,
            bounded=self.bounded[:c] if limited else None,
            projection=None if corrections is None else corrections[:c],
            **{rec.field: rec.result(c) for rec in self.recordings},
            **run,
        )


def warm_up(
    generator: Generator, q0: np.ndarray, q_dot0: np.ndarray, dt: float, **run: Any
) -> None:
    """Load or compile every kernel a run uses before its clock starts: one step of
    ``dt`` [s] from ``(q0, q0')`` (an evaluation, the integrator's stages and, with
    limits, the step constraints and the compiled bounded solve:
    :meth:`~mmplan.generators.Generator.compile_bounded`), in a worker thread so that
    a stop signal during a cold-cache compile stops the run at once
    (:func:`mmplan.interrupts.run_interruptibly`).
    ``run``: the integrator's other arguments (``method``, ``max_speed``, ``surface``,
    ...). An error of the step is left for the run itself to meet and report; the
    solver's warm start is reset afterwards, so the run starts as if none had happened.
    """

    def step() -> None:
        samples = integrate(generator.evaluate, generator.acceleration, q0, q_dot0, dt, dt, **run)
        try:
            for _ in samples:
                pass
            generator.compile_bounded(0.0, q0, q_dot0)
        except MmplanError:
            pass  # the run meets and reports the same error

    run_interruptibly(step)
    if generator.solver is not None:
        generator.solver.reset()


__all__ = ["ProgressCallback", "Recorder", "warm_up"]
