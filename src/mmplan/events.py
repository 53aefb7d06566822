"""Adaptive (DOP853) integration, across the jumps of Eq. (20)'s right-hand side.

Eq. (20) uses ``grad v`` of ``v = |det Jr_c|`` (an arm chain with as many joints as task
rows: the paper's SCARA arm, ``v = l1 l2 |sin q_2|``). Where ``s(q) = det Jr_c`` changes
sign, ``grad v`` flips and ``q''`` jumps (on the paper's example three times, between
the samples at 0.89 and 0.90 s, 4.32 and 4.33 s, 4.76 and 4.77 s). An embedded
Runge-Kutta step that straddles such a jump mixes the two sides, and its error estimate
is meaningless there: the error falls only slowly as the tolerances shrink.
:func:`adaptive_with_events` locates each crossing and restarts the integrator at it,
so that every accepted step sees one smooth right-hand side:

1. take a DOP853 step ``[t0, t1]``; if ``s`` keeps its sign, accept it;
2. otherwise reject it, find ``t_e`` with ``s(q(t_e)) = 0`` on the step's dense output
   (Brent's method) and integrate again from ``(t0, y0)`` to ``t_e - delta``
   (``delta`` = :data:`EVENT_GAP` relative; a step of that integration that still
   crosses locates ``t_e`` better, from less mixed stages);
3. bridge ``[t_e - delta, t_e + delta]`` with one Euler step (error O(delta)) and repeat
   from 1 with a fresh solver (its step-size history restarts on the new side).

The crossing is transversal (``grad v`` points away from the singular surface on both
sides: no sliding), so each event is crossed once. Samples ``t_k = k dt`` come from the
accepted steps' dense outputs. Without a surface (the generator's
:meth:`~mmplan.generators.Generator.jump_surface` is None) this is plain DOP853 sampled
the same way. Every DOP853 segment runs through :func:`dop853_steps`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator

import numpy as np

from .exceptions import Diverged

#: Half the gap bridged at a located crossing ``t_e``, relative to ``max(1, |t_e|)`` [s]:
#: the integration stops this much before ``t_e`` (every stage on the old side) and
#: restarts as much after it (every stage on the new side).
EVENT_GAP = 1e-12

#: Most crossings located within one solver step before the step is accepted as is.
MAX_RELOCATIONS = 50

#: Most crossings handled between two samples: beyond it (crossings that accumulate, as
#: a chattering or sliding motion along the surface makes them) event location pauses
#: until the next sample, and steps are accepted as plain DOP853 takes them.
MAX_EVENTS_PER_SAMPLE = 20

Surface = Callable[[np.ndarray], float]
Rhs = Callable[[float, np.ndarray], np.ndarray]


def dop853_steps(
    rhs: Rhs, t0: float, y0: np.ndarray, t_end: float, rtol: float, atol: float
) -> Iterator[tuple[float, np.ndarray, object]]:
    """The accepted steps of scipy's DOP853 for ``y' = rhs(t, y)`` from ``(t0, y0)`` to
    ``t_end``: yields ``(t_start, y_start, solver)`` after each, the solver at the step's
    end (``solver.t``, ``solver.y``, ``solver.dense_output()``). Raises Diverged when the
    solver fails or its state stops being finite."""
    import scipy.integrate  # here, not at import: start-up stays short

    solver = scipy.integrate.DOP853(rhs, t0, y0, t_end, rtol=rtol, atol=atol)
    while solver.status == "running":
        t_start, y_start = solver.t, solver.y.copy()
        message = solver.step()
        if solver.status == "failed":
            raise Diverged(solver.t, f"adaptive integrator failed: {message}")
        if not np.all(np.isfinite(solver.y)):
            raise Diverged(solver.t, "state is not finite")
        yield t_start, y_start, solver


def _side(value: float) -> int:
    return 0 if value == 0.0 or not math.isfinite(value) else (1 if value > 0 else -1)


def adaptive_with_events(
    rhs: Rhs,
    y0: np.ndarray,
    times: np.ndarray,
    rtol: float,
    atol: float,
    surface: Surface | None,
    n: int,
) -> Iterator[tuple[float, np.ndarray]]:
    """Yield ``(t_k, y(t_k))`` for ``times[1:]``, ``y = (q, q')`` of ``y' = rhs(t, y)``,
    restarting DOP853 at every sign change of ``surface(q)`` (``q = y[:n]``; None: no
    surface, plain DOP853). Raises Diverged when the solver fails."""
    sign = (lambda q: 0.0) if surface is None else surface
    t_end = float(times[-1])
    t, y = float(times[0]), np.array(y0, dtype=float)
    k = 1
    side = _side(sign(y[:n]))
    events = 0  # crossings handled since the last sample
    while True:
        segment: Iterator | None = dop853_steps(rhs, t, y, t_end, rtol, atol)
        at_event = False
        relocations = 0
        while segment is not None:
            crossing = None
            for t0, y_start, solver in segment:
                now = _side(sign(solver.y[:n]))
                tracking = events < MAX_EVENTS_PER_SAMPLE and relocations < MAX_RELOCATIONS
                if side != 0 and now == -side and tracking:
                    # Reject the step: it mixed both sides. Integrate again to just before
                    # the crossing (a better located one if that step crosses too).
                    relocations += 1
                    at_event = True
                    t_e = _crossing(sign, solver.dense_output(), t0, solver.t, n)
                    crossing = (t0, y_start, t_e - EVENT_GAP * max(1.0, abs(t_e)))
                    break
                dense = solver.dense_output() if solver.t > t0 else None
                while k < len(times) and times[k] <= solver.t + 1e-12:
                    yk = dense(times[k]) if dense is not None and times[k] < solver.t else solver.y
                    yield float(times[k]), yk.copy()
                    k += 1
                    events = 0
                if now != 0:
                    side = now
            if crossing is None:  # the segment reached its end
                t, y, segment = solver.t, solver.y.copy(), None
            elif crossing[2] > crossing[0]:
                segment = dop853_steps(rhs, crossing[0], crossing[1], crossing[2], rtol, atol)
            else:  # the crossing is at the step's start
                t, y, segment = crossing[0], crossing[1], None
        if at_event and t < t_end:
            t, y, k, events = yield from _bridge(rhs, t, y, t_end, times, k, events)
            side = _side(sign(y[:n]))
        if k >= len(times) or t >= t_end - 1e-12:
            return


def _bridge(rhs: Rhs, t: float, y: np.ndarray, t_end: float, times, k: int, events: int):
    """Cross the gap at the surface with one Euler step (its error, and that of the
    other side's right-hand side over it, are O(gap) ~ 1e-12), yielding the samples in
    it; returns ``(t, y, k, events)`` on the far side, where a fresh solver restarts."""
    gap = min(2.0 * EVENT_GAP * max(1.0, abs(t)), t_end - t)
    y = y + gap * rhs(t, y)
    t += gap
    events += 1
    while k < len(times) and times[k] <= t + 1e-12:
        yield float(times[k]), y.copy()
        k += 1
        events = 0
    return t, y, k, events


def _crossing(surface: Surface, dense, t0: float, t1: float, n: int) -> float:
    """Root of ``surface(q(t))`` in ``[t0, t1]`` on a step's dense output (Brent)."""
    import scipy.optimize

    def g(t: float) -> float:
        return surface(dense(t)[:n])

    g0, g1 = g(t0), g(t1)
    if not (g0 * g1 < 0):  # the step's end points disagree with the dense output
        return t1
    return float(scipy.optimize.brentq(g, t0, t1, xtol=1e-15, rtol=4 * np.finfo(float).eps))
