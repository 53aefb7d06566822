"""Straight segment traversed along a timing law."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np

from ..exceptions import DimensionError
from ..schema import NonNegativeReal, PositiveReal, Real, Section, Timing
from .reference import Reference, ReferenceSample
from .timing import TimingLaw


class LineConfig(Section):
    """``reference`` of type ``line``: ``start`` to ``end`` along a timing law."""

    type: Literal["line"] = "line"
    start: tuple[Real, ...]
    end: tuple[Real, ...]
    duration: PositiveReal
    start_time: NonNegativeReal = 0.0
    timing: Timing = "quintic"


class Line(Reference):
    """``d(t) = p0 + s(t) (p1 - p0)``, ``s`` a :class:`TimingLaw` (rest at both ends).

    Args:
        start: ``p0``, shape (m,) [m].
        end: ``p1``, shape (m,) [m].
        duration: Time from ``p0`` to ``p1`` [s].
        start_time: When the motion starts [s]; ``d = p0`` before.
        timing: ``"quintic"`` (default) or ``"cubic"``.
    """

    Config = LineConfig

    def __init__(
        self,
        start: Sequence[float],
        end: Sequence[float],
        duration: float,
        start_time: float = 0.0,
        timing: str = "quintic",
    ):
        self.start = np.asarray(start, dtype=float)
        self.end = np.asarray(end, dtype=float)
        if self.start.ndim != 1 or self.start.size == 0:
            raise DimensionError("line start", (self.start.size or 1,), self.start.shape)
        if self.end.shape != self.start.shape:
            raise DimensionError("line end", self.start.shape, self.end.shape)
        self.dim = self.start.size
        self.law = TimingLaw(duration, start_time, timing)
        self._delta = self.end - self.start

    def sample(self, t: float) -> ReferenceSample:
        s, ds, dds = self.law(t)
        return ReferenceSample(self.start + s * self._delta, ds * self._delta, dds * self._delta)
