"""Paths through waypoints at given times: a C2 spline or straight segments."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np

from ..exceptions import MmplanError
from ..schema import NonNegativeReal, Real, Section, Timing
from .reference import Reference, ReferenceSample
from .timing import TimingLaw


class WaypointsConfig(Section):
    """``reference`` of type ``waypoints``: ``points[i]`` reached at ``times[i]`` [s]."""

    type: Literal["waypoints"] = "waypoints"
    points: tuple[tuple[Real, ...], ...]
    times: tuple[NonNegativeReal, ...]
    interpolation: Literal["spline", "segments"] = "spline"
    timing: Timing = "quintic"


class Waypoints(Reference):
    """``d(t_i) = p_i`` for waypoints ``p_0..p_N`` at strictly increasing times ``t_i``.

    * ``interpolation="spline"``: the clamped cubic spline through the waypoints (zero
      velocity at ``t_0`` and ``t_N``), twice continuously differentiable in between.
    * ``interpolation="segments"``: straight segments, each along a :class:`TimingLaw`
      (the path stops at every waypoint; corners are exact).

    Before ``t_0`` the reference rests at ``p_0``, after ``t_N`` at ``p_N``.

    Args:
        points: ``(N+1, m)`` waypoints [m], N >= 1.
        times: ``(N+1,)`` times [s].
        interpolation: ``"spline"`` or ``"segments"``.
        timing: Timing law of each segment (``segments`` only).
    """

    Config = WaypointsConfig

    def __init__(
        self,
        points: Sequence[Sequence[float]],
        times: Sequence[float],
        interpolation: str = "spline",
        timing: str = "quintic",
    ):
        try:
            self.points = np.asarray(points, dtype=float)
        except ValueError:
            raise MmplanError("waypoints must all have the same dimension") from None
        self.times = np.asarray(times, dtype=float)
        if self.points.ndim != 2 or self.points.shape[0] < 2 or self.points.shape[1] < 1:
            raise MmplanError(
                f"waypoints need at least 2 points of dimension >= 1, got shape {self.points.shape}"
            )
        if self.times.shape != (self.points.shape[0],):
            raise MmplanError(
                f"waypoints: {self.points.shape[0]} points but {self.times.size} times"
            )
        if np.any(np.diff(self.times) <= 0):
            raise MmplanError(f"waypoint times must increase strictly, got {self.times.tolist()}")
        if interpolation not in ("spline", "segments"):
            raise MmplanError(
                f"unknown waypoint interpolation '{interpolation}'; valid: spline, segments"
            )
        self.dim = self.points.shape[1]
        self.interpolation = interpolation
        self._zero = np.zeros(self.dim)
        if interpolation == "spline":
            import scipy.interpolate  # here, not at import: start-up stays short

            self._spline = scipy.interpolate.CubicSpline(
                self.times, self.points, axis=0, bc_type="clamped"
            )
            self._d1 = self._spline.derivative(1)
            self._d2 = self._spline.derivative(2)
        else:
            self._laws = [
                TimingLaw(t1 - t0, t0, timing)
                for t0, t1 in zip(self.times[:-1], self.times[1:], strict=True)
            ]

    def sample(self, t: float) -> ReferenceSample:
        if t <= self.times[0]:
            return ReferenceSample(self.points[0].copy(), self._zero.copy(), self._zero.copy())
        if t >= self.times[-1]:
            return ReferenceSample(self.points[-1].copy(), self._zero.copy(), self._zero.copy())
        if self.interpolation == "spline":
            return ReferenceSample(self._spline(t), self._d1(t), self._d2(t))
        i = int(np.searchsorted(self.times, t, side="right")) - 1
        s, ds, dds = self._laws[i](t)
        delta = self.points[i + 1] - self.points[i]
        return ReferenceSample(self.points[i] + s * delta, ds * delta, dds * delta)
