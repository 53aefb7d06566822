"""Circle traversed at constant angular rate, in any plane of the task space."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..exceptions import DimensionError, MmplanError
from .reference import Reference, ReferenceSample


class Circle(Reference):
    """``d(t) = c + R (cos(w t + p) u + sin(w t + p) v)`` (the paper's task: c = (4, 3),
    R = 0.4 m, w = 1 rad/s, u = (1, 0), v = (0, 1)).

    Args:
        center: ``c``, shape (m,) [m].
        radius: ``R`` [m].
        angular_rate: ``w`` [rad/s] (negative runs clockwise).
        phase: ``p`` [rad].
        axes: Orthonormal in-plane directions ``(u, v)``, each shape (m,); default the
            first two task axes.
    """

    def __init__(
        self,
        center: Sequence[float],
        radius: float,
        angular_rate: float = 1.0,
        phase: float = 0.0,
        axes: Sequence[Sequence[float]] | None = None,
    ):
        self.center = np.asarray(center, dtype=float)
        self.dim = self.center.shape[0]
        if self.dim < 2:
            raise MmplanError(f"a circle needs a task space of dimension >= 2, got {self.dim}")
        if axes is None:
            u = np.zeros(self.dim)
            v = np.zeros(self.dim)
            u[0], v[1] = 1.0, 1.0
        else:
            u, v = (np.asarray(a, dtype=float) for a in axes)
            for name, axis in (("u", u), ("v", v)):
                if axis.shape != (self.dim,):
                    raise DimensionError(f"circle axis {name}", (self.dim,), axis.shape)
            u = u / np.linalg.norm(u)
            v = v - (v @ u) * u  # Gram-Schmidt: keep the plane, make the axes orthonormal
            if np.linalg.norm(v) < 1e-9:
                raise MmplanError("circle axes are parallel")
            v = v / np.linalg.norm(v)
        self.u, self.v = u, v
        self.radius = float(radius)
        self.angular_rate = float(angular_rate)
        self.phase = float(phase)

    def sample(self, t: float) -> ReferenceSample:
        w = self.angular_rate
        angle = w * t + self.phase
        cos, sin = np.cos(angle), np.sin(angle)
        radial = self.radius * (cos * self.u + sin * self.v)
        tangent = self.radius * (-sin * self.u + cos * self.v)
        return ReferenceSample(self.center + radial, w * tangent, -(w * w) * radial)
