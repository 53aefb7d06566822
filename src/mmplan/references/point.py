"""A fixed point: regulation instead of tracking."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np

from ..exceptions import MmplanError
from ..schema import Real, Section
from .reference import Reference, ReferenceSample


class PointConfig(Section):
    """``reference`` of type ``point``: a fixed position."""

    type: Literal["point"] = "point"
    position: tuple[Real, ...]


class Point(Reference):
    """``d(t) = p`` for all t (``d' = d'' = 0``).

    Args:
        position: ``p``, shape (m,) [m].
    """

    Config = PointConfig

    def __init__(self, position: Sequence[float] | np.ndarray):
        self.position = np.asarray(position, dtype=float)
        if self.position.ndim != 1 or self.position.size == 0:
            raise MmplanError(f"point position must be a non-empty vector, got {position!r}")
        self.dim = self.position.size
        self._zero = np.zeros(self.dim)

    def sample(self, t: float) -> ReferenceSample:
        return ReferenceSample(self.position.copy(), self._zero.copy(), self._zero.copy())
