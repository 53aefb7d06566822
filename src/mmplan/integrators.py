"""Time integration of ``q'' = g(t, q, q')``, sampled every ``dt`` in every mode.

- ``rk4``: classical fixed-step Runge-Kutta 4 on the state ``(q, q')``.
- ``sampled``: sampled-data control as a 100 Hz online planner runs it: the acceleration
  computed at each sample is held over the sample (exact double integration).
- ``adaptive``: embedded Runge-Kutta (scipy's DOP853 by default) with ``rtol/atol``;
  states at the sample times come from its dense output. Given a ``surface`` (the sign
  changes of Eq. (20)'s ``det Jr``, where ``q''`` jumps), each crossing is located and the
  integrator restarted there (:mod:`mmplan.events`), so that it converges.

Each integrator yields ``(t, q, q', eval)`` per sample, where ``eval`` is the generator's
evaluation at that sample, and stops at the first state that is not finite or whose
speed exceeds ``max_speed`` (raising :class:`Diverged` with the time it happened).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

from . import kernels
from .exceptions import MmplanError

INTEGRATORS = ("rk4", "sampled", "adaptive")


class Diverged(MmplanError):
    """The state stopped being finite or exceeded the speed bound at time ``t``."""

    def __init__(self, t: float, reason: str):
        self.t = t
        self.reason = reason
        super().__init__(f"run diverged at t = {t:.4f} s: {reason}")


def check_state(t: float, q: np.ndarray, q_dot: np.ndarray, max_speed: float) -> None:
    """Raise Diverged if ``(q, q')`` is not finite or ``max |q'| > max_speed``."""
    if kernels.state_within(q, q_dot, max_speed):
        return
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(q_dot))):
        raise Diverged(t, "state is not finite")
    speed = float(np.max(np.abs(q_dot)))
    raise Diverged(t, f"max |q'| = {speed:.3g} exceeds max_speed = {max_speed:g}")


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

    (the vector arithmetic is compiled: :mod:`mmplan.kernels`).
    """
    half = 0.5 * dt
    n = q.size
    q2, v2, q3, v3, q4, v4, q_next, v_next = (np.empty(n) for _ in range(8))
    kernels.euler_pair(q, v, v, a1, half, q2, v2)
    a2 = acceleration(t + half, q2, v2)
    kernels.euler_pair(q, v2, v, a2, half, q3, v3)
    a3 = acceleration(t + half, q3, v3)
    kernels.euler_pair(q, v3, v, a3, dt, q4, v4)
    a4 = acceleration(t + dt, q4, v4)
    kernels.rk4_combine(q, v, v2, v3, v4, a1, a2, a3, a4, dt, q_next, v_next)
    return q_next, v_next


def sampled_step(
    q: np.ndarray, v: np.ndarray, a: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """Sampled-data step: ``a`` held over ``dt`` (exact double integration),
    ``q + dt q' + dt^2/2 a``, ``q' + dt a``; new arrays."""
    q_next, v_next = np.empty(q.size), np.empty(q.size)
    kernels.hold(q, v, a, dt, q_next, v_next)
    return q_next, v_next


def sample_times(duration: float, dt: float) -> np.ndarray:
    """``0, dt, 2 dt, ..., duration`` (the last sample at or before ``duration``)."""
    n = int(np.floor(duration / dt + 1e-9))
    return np.arange(n + 1) * dt


def integrate(
    evaluate: Callable[[float, np.ndarray, np.ndarray], Any],
    acceleration: Callable[[float, np.ndarray, np.ndarray], np.ndarray],
    q0: np.ndarray,
    q_dot0: np.ndarray,
    duration: float,
    dt: float,
    method: str = "rk4",
    max_speed: float = 1e3,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    surface: Callable[[np.ndarray], float] | None = None,
    begin_step: Callable[[np.ndarray, np.ndarray, float], None] | None = None,
) -> Iterator[tuple[float, np.ndarray, np.ndarray, Any]]:
    """Yield ``(t_k, q_k, q'_k, evaluation_k)`` for every sample ``t_k = k dt``.

    Args:
        evaluate: Full generator evaluation (with ``.q_ddot``) at a sample.
        acceleration: Acceleration only, for intermediate stages.
        method: One of ``INTEGRATORS``.
        surface: ``adaptive`` only: ``s(q)`` whose sign changes mark jumps of the
            right-hand side (:func:`mmplan.events.manipulability_surface`); None: none.
        begin_step: Called as ``begin_step(q_k, q'_k, dt)`` before each sample's
            evaluation (joint limits: :meth:`mmplan.generators.Generator.begin_step`),
            so every evaluation inside the step (RK4's stages, the adaptive solver's
            sub-steps) uses the bounds of the step actually taken. With it, ``adaptive``
            integrates each sample interval on its own (the bounds change at samples),
            locating ``surface`` crossings inside each interval when one is given.
    """
    times = sample_times(duration, dt)
    q, q_dot = np.array(q0, dtype=float), np.array(q_dot0, dtype=float)
    check_state(0.0, q, q_dot, max_speed)
    if begin_step is not None:
        evaluate = _anchored(evaluate, begin_step, dt)
    if method == "rk4":
        yield from _rk4(evaluate, acceleration, q, q_dot, times, dt, max_speed)
    elif method == "sampled":
        yield from _sampled(evaluate, q, q_dot, times, dt, max_speed)
    elif method == "adaptive" and begin_step is not None:
        yield from _adaptive_per_sample(
            evaluate, acceleration, q, q_dot, times, max_speed, rtol, atol, surface
        )
    elif method == "adaptive" and surface is not None:
        yield from _adaptive_events(
            evaluate, acceleration, q, q_dot, times, max_speed, rtol, atol, surface
        )
    elif method == "adaptive":
        yield from _adaptive(evaluate, acceleration, q, q_dot, times, max_speed, rtol, atol)
    else:
        raise MmplanError(f"unknown integrator '{method}', expected one of {INTEGRATORS}")


def _anchored(evaluate, begin_step, dt):
    """``evaluate`` preceded by ``begin_step(q, q', dt)`` (a sample starts a step)."""

    def anchored(t, q, v):
        begin_step(q, v, dt)
        return evaluate(t, q, v)

    return anchored


def _rk4(evaluate, acceleration, q, v, times, dt, max_speed):
    last = len(times) - 1
    for k, t in enumerate(times):
        ev = evaluate(t, q, v)
        yield t, q, v, ev
        if k == last:
            return
        q, v = rk4_step(acceleration, t, q, v, dt, ev.q_ddot)
        check_state(times[k + 1], q, v, max_speed)


def _sampled(evaluate, q, v, times, dt, max_speed):
    last = len(times) - 1
    for k, t in enumerate(times):
        ev = evaluate(t, q, v)
        yield t, q, v, ev
        if k == last:
            return
        q, v = sampled_step(q, v, ev.q_ddot, dt)
        check_state(times[k + 1], q, v, max_speed)


def _adaptive(evaluate, acceleration, q, v, times, max_speed, rtol, atol):
    n = q.size

    def rhs(t, y):
        return np.concatenate([y[n:], acceleration(t, y[:n], y[n:])])

    yield times[0], q, v, evaluate(times[0], q, v)
    if len(times) == 1:
        return
    import scipy.integrate  # here, not at import: start-up stays short

    solver = scipy.integrate.DOP853(
        rhs, times[0], np.concatenate([q, v]), times[-1], rtol=rtol, atol=atol
    )
    k = 1
    while k < len(times):
        message = solver.step()
        if solver.status == "failed":
            raise Diverged(solver.t, f"adaptive integrator failed: {message}")
        dense = solver.dense_output()
        while k < len(times) and times[k] <= solver.t + 1e-12:
            y = dense(times[k]) if times[k] < solver.t else solver.y
            qk, vk = y[:n].copy(), y[n:].copy()
            check_state(times[k], qk, vk, max_speed)
            yield times[k], qk, vk, evaluate(times[k], qk, vk)
            k += 1
        if not np.all(np.isfinite(solver.y)):
            raise Diverged(solver.t, "state is not finite")


def _adaptive_events(evaluate, acceleration, q, v, times, max_speed, rtol, atol, surface):
    from .events import adaptive_with_events

    n = q.size

    def rhs(t, y):
        return np.concatenate([y[n:], acceleration(t, y[:n], y[n:])])

    yield times[0], q, v, evaluate(times[0], q, v)
    if len(times) == 1:
        return
    y0 = np.concatenate([q, v])
    for t, y in adaptive_with_events(rhs, y0, times, rtol, atol, surface, n, Diverged):
        qk, vk = y[:n].copy(), y[n:].copy()
        check_state(t, qk, vk, max_speed)
        yield t, qk, vk, evaluate(t, qk, vk)


def _adaptive_per_sample(evaluate, acceleration, q, v, times, max_speed, rtol, atol, surface):
    """``adaptive`` restarted at every sample: the right-hand side is smooth inside a
    sample interval (the joint bounds are fixed there) and may jump at its ends; with a
    ``surface``, its crossings inside an interval are located as in ``_adaptive_events``."""
    import scipy.integrate

    from .events import adaptive_with_events

    n = q.size

    def rhs(t, y):
        return np.concatenate([y[n:], acceleration(t, y[:n], y[n:])])

    y = np.concatenate([q, v])
    for k, t in enumerate(times):
        qk, vk = y[:n].copy(), y[n:].copy()
        if k:
            check_state(t, qk, vk, max_speed)
        yield t, qk, vk, evaluate(t, qk, vk)
        if k == len(times) - 1:
            return
        if surface is not None:
            span = times[k : k + 2]
            steps = adaptive_with_events(rhs, y, span, rtol, atol, surface, n, Diverged)
            y = list(steps)[-1][1]  # the state at times[k + 1]
            continue
        solver = scipy.integrate.DOP853(rhs, t, y, times[k + 1], rtol=rtol, atol=atol)
        while solver.status == "running":
            message = solver.step()
            if solver.status == "failed":
                raise Diverged(solver.t, f"adaptive integrator failed: {message}")
            if not np.all(np.isfinite(solver.y)):
                raise Diverged(solver.t, "state is not finite")
        y = solver.y
