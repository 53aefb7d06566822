"""Time integration of ``q'' = g(t, q, q')``, sampled every ``dt`` in every mode.

- ``rk4``: classical fixed-step Runge-Kutta 4 on the state ``(q, q')``.
- ``sampled``: sampled-data control as a 100 Hz online planner runs it: the acceleration
  computed at each sample is held over the sample (exact double integration).
- ``adaptive``: embedded Runge-Kutta (scipy's DOP853) with ``rtol/atol``; states at the
  sample times come from its dense output. Given a ``surface`` (the sign changes of
  Eq. (20)'s ``det Jr``, where ``q''`` jumps), each crossing is located and the
  integrator restarted there (:mod:`mmplan.events`), so that it converges.

Each integrator yields ``(t, q, q', eval)`` per sample, where ``eval`` is the generator's
evaluation at that sample, and stops at the first state that is not finite or whose
speed exceeds ``max_speed`` (raising :class:`~mmplan.exceptions.Diverged` with the time
it happened). Given ``constraints`` (limits), each sample's step constraints are
computed once and passed to every evaluation inside the step. Given a ``projection``
(:class:`RollingProjection`), the velocity after a ``rk4`` or ``adaptive`` step in which
the bounded solve was used is projected back onto the null space of the Pfaffian matrix.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

from .events import adaptive_with_events
from .exceptions import Diverged, MmplanError
from .kernels import integrators as integrator_kernels

INTEGRATORS = ("rk4", "sampled", "adaptive")

#: ``g(t, q, q')`` -> ``q''`` (or an evaluation with ``.q_ddot``).
Acceleration = Callable[[float, np.ndarray, np.ndarray], Any]


def check_state(t: float, q: np.ndarray, q_dot: np.ndarray, max_speed: float) -> None:
    """Raise Diverged if ``(q, q')`` is not finite or ``max |q'| > max_speed``."""
    if integrator_kernels.state_within(q, q_dot, max_speed):
        return
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(q_dot))):
        raise Diverged(t, "state is not finite")
    speed = float(np.max(np.abs(q_dot)))
    raise Diverged(t, f"max |q'| = {speed:.3g} exceeds max_speed = {max_speed:g}")


#: ``||A q'||`` [m/s] above which a step that used the bounded solve is corrected: an
#: order below the 1e-10 m/s the tests hold, above what RK4 leaves on the shipped plans
#: without limits binding (2e-13 to 1e-11). A smaller correction would only perturb a
#: plan whose bounds switch: 3.5e-12 m/s corrections moved z1_position_eq20's joints by
#: 5.5e-5 rad.
ROLLING_TOLERANCE = 1e-11


class RollingProjection:
    """Minimum-norm correction of ``q'`` onto the null space of the Pfaffian matrix
    ``A(q)`` after a step in which the bounded solve of the limits was used::

        q' <- q' - A^T (A A^T)^-1 A q'

    (the bounded solve's metric is the Euclidean one, ``1/2 ||x - q0''||^2``, so is the
    correction's). Each solve keeps ``A q'' = -b_A`` to about 1e-9, but an RK4 step (or
    an adaptive one) combines stage accelerations whose active set may change inside the
    step, which left ``||A q'||`` at up to 2.5e-6 m/s where the closed form keeps it at
    rounding; the correction restores ``A(q) q' = 0`` at the state the step reaches,
    when ``||A q'||`` exceeds ``tolerance``. A step that met only the closed form is
    left as it is, bit for bit (the paper's plan).

    Args:
        matrix: ``A(q)``, shape (k, nv) (the platform's ``compute_matrix``).
        solves: The number of bounded solves so far (the generator's solver's count):
            a step is checked when it changed during the step.
        samples: Record the correction of each step at the index of the sample it
            reaches (:attr:`corrections`, shape (samples,)); None: totals only.
        tolerance: ``||A q'||`` [m/s] at or below which nothing is corrected.

    Attributes:
        steps: Steps corrected.
        correction_max: Largest ``||dq'||`` of a correction [coordinate units/s].
        residual_max: Largest ``||A q'||`` at the end of a step that used the bounded
            solve, before any correction [m/s].
        last_correction: ``||dq'||`` of the latest step (0.0: it was not corrected).
        corrections: (samples,) ``||dq'||`` of the step that reached each sample (0.0:
            not corrected), when ``samples`` is given.
    """

    def __init__(
        self,
        matrix: Callable[[np.ndarray], np.ndarray],
        solves: Callable[[], int],
        samples: int | None = None,
        tolerance: float = ROLLING_TOLERANCE,
    ):
        self._matrix, self._solves = matrix, solves
        self.tolerance = float(tolerance)
        self._mark = 0
        self.steps = 0
        self.correction_max = 0.0
        self.residual_max = 0.0
        self.last_correction = 0.0
        self.corrections = None if samples is None else np.zeros(samples)

    @classmethod
    def of(cls, generator: Any, samples: int | None = None) -> RollingProjection | None:
        """The correction of ``generator``'s plans (its platform's ``A(q)``, its bounded
        solver's count); None when it has no bounded solver (no limit: nothing to
        correct) or its platform no Pfaffian rows."""
        solver = getattr(generator, "solver", None)
        if solver is None or generator.platform.num_constraints == 0:
            return None
        return cls(generator.platform.compute_matrix, lambda: solver.solves, samples)

    def begin(self) -> None:
        """Mark the start of a step (before its first evaluation)."""
        self._mark = self._solves()

    def end(self, q: np.ndarray, v: np.ndarray, k: int | None = None) -> np.ndarray:
        """``q'`` at the end of the step to ``(q, q')`` (sample ``k``): ``v`` itself when
        no bounded solve was used since :meth:`begin` or ``||A q'|| <= tolerance``, else
        a corrected new array."""
        self.last_correction = 0.0
        if self._solves() == self._mark:
            return v
        A = self._matrix(q)
        residual = A @ v
        size = float(np.sqrt(residual @ residual))
        self.residual_max = max(self.residual_max, size)
        if not size > self.tolerance:
            return v
        try:
            dv = A.T @ np.linalg.solve(A @ A.T, residual)
        except np.linalg.LinAlgError:
            return v  # A lost rank: the next evaluation reports it
        size = float(np.sqrt(dv @ dv))
        self.steps += 1
        self.last_correction = size
        self.correction_max = max(self.correction_max, size)
        if self.corrections is not None and k is not None:
            self.corrections[k] = size
        return v - dv


class RK4:
    """Classical Runge-Kutta 4 steps of ``(q, q')' = (q', g(t, q, q'))`` for states of
    size ``n``, with the stage states in one block allocated once (:meth:`step` per
    step: three compiled stage calls, one compiled update with the divergence check,
    one allocation for the result)."""

    def __init__(self, n: int):
        self.n = n
        # rows q2, v2, q3, v3, q4, v4, a1, a2, a3 (mmplan.kernels.integrators.rk4_stage)
        self._work = np.empty((9, n))
        self._q2, self._v2, self._q3, self._v3, self._q4, self._v4 = self._work[:6]

    def step(
        self,
        acceleration: Callable[[float, np.ndarray, np.ndarray], np.ndarray],
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        dt: float,
        a1: np.ndarray,
        max_speed: float = math.inf,
    ) -> tuple[np.ndarray, np.ndarray, bool]:
        """``(q(t+dt), q'(t+dt), within)`` as :func:`rk4_step` computes them (new
        arrays), ``within``: finite and every ``|q'_i| <= max_speed`` (else
        :func:`check_state` says why). The stage states handed to ``acceleration`` are
        this object's buffers, rewritten at the next stage: it must not keep them."""
        half = 0.5 * dt
        work = self._work
        stage = integrator_kernels.rk4_stage
        stage(q, v, a1, half, 0, work)
        a2 = acceleration(t + half, self._q2, self._v2)
        stage(q, v, a2, half, 1, work)
        a3 = acceleration(t + half, self._q3, self._v3)
        stage(q, v, a3, dt, 2, work)
        a4 = acceleration(t + dt, self._q4, self._v4)
        out = np.empty((2, self.n))
        within = integrator_kernels.rk4_finish(q, v, a4, dt, work, out, max_speed)
        return out[0], out[1], within


def rk4_step(
    acceleration: Callable[[float, np.ndarray, np.ndarray], np.ndarray],
    t: float,
    q: np.ndarray,
    v: np.ndarray,
    dt: float,
    a1: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """One classical Runge-Kutta 4 step of ``(q, q')' = (q', g(t, q, q'))`` from ``t``.

    ``a1 = g(t, q, q')`` is given (the sample's own evaluation); three more evaluations
    at ``t + dt/2`` (twice) and ``t + dt``. Returns new arrays ``(q(t+dt), q'(t+dt))``::

        q(t+dt)  = q  + dt/6 (q' + q'_4 + 2 (q'_2 + q'_3))
        q'(t+dt) = q' + dt/6 (a_1 + a_4 + 2 (a_2 + a_3))

    (the vector arithmetic is compiled: :mod:`mmplan.kernels.integrators`; a loop of
    steps reuses one :class:`RK4`).
    """
    q_next, v_next, _ = RK4(q.size).step(acceleration, t, q, v, dt, a1)
    return q_next, v_next


def sampled_step(
    q: np.ndarray, v: np.ndarray, a: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """Sampled-data step: ``a`` held over ``dt`` (exact double integration),
    ``q + dt q' + dt^2/2 a``, ``q' + dt a``; new arrays."""
    q_next, v_next = np.empty((2, q.size))
    integrator_kernels.hold(q, v, a, dt, q_next, v_next)
    return q_next, v_next


def sample_times(duration: float, dt: float) -> np.ndarray:
    """``0, dt, 2 dt, ..., duration`` (the last sample at or before ``duration``)."""
    n = int(np.floor(duration / dt + 1e-9))
    return np.arange(n + 1) * dt


def integrate(
    evaluate: Callable[..., Any],
    acceleration: Callable[..., np.ndarray],
    q0: np.ndarray,
    q_dot0: np.ndarray,
    duration: float,
    dt: float,
    method: str = "rk4",
    max_speed: float = 1e3,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    surface: Callable[[np.ndarray], float] | None = None,
    constraints: Callable[[np.ndarray, np.ndarray, float], Any] | None = None,
    projection: RollingProjection | None = None,
) -> Iterator[tuple[float, np.ndarray, np.ndarray, Any]]:
    """Yield ``(t_k, q_k, q'_k, evaluation_k)`` for every sample ``t_k = k dt``.

    Args:
        evaluate: Full generator evaluation (with ``.q_ddot``) at a sample,
            ``evaluate(t, q, q')``, or ``evaluate(t, q, q', step)`` with ``constraints``.
        acceleration: Acceleration only, for intermediate stages (same arguments).
        method: One of ``INTEGRATORS``.
        surface: ``adaptive`` only: ``s(q)`` whose sign changes mark jumps of the
            right-hand side (:meth:`mmplan.generators.Generator.jump_surface`); None: none.
        constraints: ``constraints(q_k, q'_k, dt) -> step`` (limits:
            :meth:`mmplan.generators.Generator.step_constraints`), computed once per
            sample and passed as ``step`` to every evaluation inside the step (RK4's
            stages, the adaptive solver's sub-steps), so all use the constraints of the
            step actually taken. With it, ``adaptive`` integrates each sample interval on
            its own (the constraints change at samples).
        projection: ``rk4`` and ``adaptive`` with ``constraints``: the correction of
            ``q'`` after a step that used the bounded solve (:class:`RollingProjection`;
            None: none). ``sampled`` holds ``q''`` as a robot's loop does and is never
            corrected (its ``A q'`` drifts by the hold's O(dt^2) with or without limits).
    """
    times = sample_times(duration, dt)
    q, q_dot = np.array(q0, dtype=float), np.array(q_dot0, dtype=float)
    check_state(0.0, q, q_dot, max_speed)
    sample = _Sample(evaluate, acceleration, constraints, dt)
    if method == "rk4":
        yield from _rk4(sample, q, q_dot, times, dt, max_speed, projection)
    elif method == "sampled":
        yield from _sampled(sample, q, q_dot, times, dt, max_speed)
    elif method == "adaptive" and constraints is not None:
        yield from _adaptive_per_sample(
            sample, q, q_dot, times, max_speed, rtol, atol, surface, projection
        )
    elif method == "adaptive":
        yield from _adaptive(sample, q, q_dot, times, max_speed, rtol, atol, surface)
    else:
        raise MmplanError(f"unknown integrator '{method}', expected one of {INTEGRATORS}")


class _Sample:
    """The evaluation and stage acceleration of one sample's step: with
    ``constraints``, bound to the step constraints computed at the sample's state."""

    def __init__(self, evaluate, acceleration, constraints, dt: float):
        self._evaluate, self._acceleration = evaluate, acceleration
        self._constraints, self._dt = constraints, dt

    def at(self, q: np.ndarray, v: np.ndarray) -> tuple[Acceleration, Acceleration]:
        """``(evaluate, acceleration)`` for the step starting at ``(q, q')``."""
        if self._constraints is None:
            return self._evaluate, self._acceleration
        step = self._constraints(q, v, self._dt)
        evaluate, acceleration = self._evaluate, self._acceleration
        return (
            lambda t, qq, vv: evaluate(t, qq, vv, step),
            lambda t, qq, vv: acceleration(t, qq, vv, step),
        )


def rhs_of(acceleration: Acceleration, n: int) -> Callable[[float, np.ndarray], np.ndarray]:
    """``y' = (q', g(t, q, q'))`` for the state ``y = (q, q')`` (2n,), as DOP853 takes it."""

    def rhs(t, y):
        return np.concatenate([y[n:], acceleration(t, y[:n], y[n:])])

    return rhs


def _rk4(sample, q, v, times, dt, max_speed, projection):
    last = len(times) - 1
    rk4 = RK4(q.size)
    for k, t in enumerate(times):
        if projection is not None:
            projection.begin()
        evaluate, acceleration = sample.at(q, v)
        ev = evaluate(t, q, v)
        yield t, q, v, ev
        if k == last:
            return
        q, v_step, within = rk4.step(acceleration, t, q, v, dt, ev.q_ddot, max_speed)
        v = v_step if projection is None else projection.end(q, v_step, k + 1)
        if not within or v is not v_step:
            check_state(times[k + 1], q, v, max_speed)


def _sampled(sample, q, v, times, dt, max_speed):
    last = len(times) - 1
    for k, t in enumerate(times):
        evaluate, _ = sample.at(q, v)
        ev = evaluate(t, q, v)
        yield t, q, v, ev
        if k == last:
            return
        q, v = sampled_step(q, v, ev.q_ddot, dt)
        check_state(times[k + 1], q, v, max_speed)


def _adaptive(sample, q, v, times, max_speed, rtol, atol, surface):
    """One adaptive integration over the whole run (its right-hand side is the same
    function throughout), restarted only at ``surface`` crossings."""
    n = q.size
    evaluate, acceleration = sample.at(q, v)
    yield times[0], q, v, evaluate(times[0], q, v)
    if len(times) == 1:
        return
    y0 = np.concatenate([q, v])
    rhs = rhs_of(acceleration, n)
    for t, y in adaptive_with_events(rhs, y0, times, rtol, atol, surface, n):
        qk, vk = y[:n].copy(), y[n:].copy()
        check_state(t, qk, vk, max_speed)
        yield t, qk, vk, evaluate(t, qk, vk)


def _adaptive_per_sample(sample, q, v, times, max_speed, rtol, atol, surface, projection):
    """``adaptive`` restarted at every sample: the right-hand side is smooth inside a
    sample interval (its step constraints are fixed there) and may jump at its ends;
    ``surface`` crossings inside an interval are located as in ``_adaptive``."""
    n = q.size
    y = np.concatenate([q, v])
    for k, t in enumerate(times):
        qk, vk = y[:n].copy(), y[n:].copy()
        if k:
            check_state(t, qk, vk, max_speed)
        if projection is not None:
            projection.begin()
        evaluate, acceleration = sample.at(qk, vk)
        yield t, qk, vk, evaluate(t, qk, vk)
        if k == len(times) - 1:
            return
        span = times[k : k + 2]
        steps = adaptive_with_events(rhs_of(acceleration, n), y, span, rtol, atol, surface, n)
        y = list(steps)[-1][1]  # the state at times[k + 1]
        if projection is not None:
            v_end = y[n:]
            v_next = projection.end(y[:n], v_end, k + 1)
            if v_next is not v_end:
                y = np.concatenate([y[:n], v_next])
