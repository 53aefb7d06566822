"""Circle traversed at constant angular rate, in any plane of the task space."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np

from ..exceptions import DimensionError, MmplanError
from ..schema import PositiveReal, Real, Section
from .reference import Reference, ReferenceSample


class CircleConfig(Section):
    """``reference`` of type ``circle``."""

    type: Literal["circle"] = "circle"
    center: tuple[Real, ...]
    radius: PositiveReal
    angular_rate: Real = 1.0
    phase: Real = 0.0
    axes: tuple[tuple[Real, ...], tuple[Real, ...]] | None = None


class Circle(Reference):
    """``d(t) = c + R (cos(w t + p) u + sin(w t + p) v)`` (the paper's task: c = (4, 3),
    R = 0.4 m, w = 1 rad/s, u = (1, 0), v = (0, 1)). Parameters are fixed at construction.

    Args:
        center: ``c``, shape (m,) [m].
        radius: ``R`` [m].
        angular_rate: ``w`` [rad/s] (negative runs clockwise).
        phase: ``p`` [rad].
        axes: Orthonormal in-plane directions ``(u, v)``, each shape (m,); default the
            first two task axes.
    """

    Config = CircleConfig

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
            raise MmplanError(
                f"circle center has {self.dim} coordinate(s): a circle needs 2 or more "
                "(one per task component)"
            )
        if axes is None:
            u = np.zeros(self.dim)
            v = np.zeros(self.dim)
            u[0], v[1] = 1.0, 1.0
        else:
            u, v = (np.asarray(a, dtype=float) for a in axes)
            for name, axis in (("u", u), ("v", v)):
                if axis.shape != (self.dim,):
                    raise DimensionError(f"circle axis {name}", (self.dim,), axis.shape)
                if not np.linalg.norm(axis) > 1e-12:
                    raise MmplanError(f"circle axis {name} is the zero vector")
            u = u / np.linalg.norm(u)
            v = v - (v @ u) * u  # Gram-Schmidt: keep the plane, make the axes orthonormal
            if np.linalg.norm(v) < 1e-9:
                raise MmplanError("circle axes are parallel")
            v = v / np.linalg.norm(v)
        self.u, self.v = u, v
        self.radius = float(radius)
        self.angular_rate = float(angular_rate)
        self.phase = float(phase)
        self._basis = np.stack([self.center, self.radius * u, self.radius * v])  # (3, m)
        self._coefficients = np.zeros((3, 3))
        self._coefficients[0, 0] = 1.0
        self._last_t: float | None = None
        self._last: ReferenceSample | None = None

    def sample(self, t: float) -> ReferenceSample:
        """``(d, d', d'')`` as one product ``C(t) @ [c; R u; R v]`` (scalar trigonometry
        and a single small numpy call: this runs once per generator evaluation).

        The arrays are read-only, and the last sample is returned again for the same
        ``t`` (a run samples each time twice: the generator and the recorded ``d``).
        """
        if t == self._last_t and self._last is not None:
            return self._last
        w = self.angular_rate
        angle = w * t + self.phase
        cos, sin = math.cos(angle), math.sin(angle)
        C = self._coefficients  # rows: d, d', d'' in the basis (c, R u, R v)
        C[0, 1], C[0, 2] = cos, sin
        C[1, 1], C[1, 2] = -w * sin, w * cos
        C[2, 1], C[2, 2] = -w * w * cos, -w * w * sin
        rows = C @ self._basis
        rows.flags.writeable = False
        self._last_t, self._last = t, ReferenceSample(rows[0], rows[1], rows[2])
        return self._last
