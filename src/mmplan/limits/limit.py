"""Base class of the limits family: bounds on the commanded acceleration ``q''``."""

from __future__ import annotations

import abc

import numpy as np


class Limit(abc.ABC):
    """A limit restricts the acceleration a generator may command over one step.

    A subclass turns the state at the start of the step actually integrated,
    ``(q, q')`` and its length ``dt``, into box bounds ``lb <= q'' <= ub`` (shape (nv,)
    each, [coordinate unit / s^2], ``-inf`` / ``inf`` where a coordinate is free) such
    that every acceleration profile inside them over the step keeps the limit at the
    step's end and leaves a way to keep it for the whole future (viability).
    """

    @abc.abstractmethod
    def acceleration_bounds(
        self, q: np.ndarray, q_dot: np.ndarray, dt: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """``(lb, ub)`` for a step of ``dt`` [s] from ``(q, q')``, new arrays (nv,)."""
