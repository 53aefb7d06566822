"""Platform-constraint plugin interface: Pfaffian rows ``A(q)`` and their drift ``A' q'``."""

from __future__ import annotations

import abc

import numpy as np


class PlatformConstraint(abc.ABC):
    """Rolling constraints of a wheeled platform in Pfaffian form, ``A(q) q' = 0``.

    A plugin knows which generalised coordinates belong to the platform
    (:attr:`platform_indices`, the ``q_p`` of METHOD.md); the arm coordinates are the rest.
    Rows are expressed in the robot model's velocity coordinates (``nv`` columns), so
    ``A(q) = [A~(q_p) 0]`` up to a column permutation.
    """

    #: Indices of the platform coordinates ``q_p`` in ``q``, shape (p,).
    platform_indices: np.ndarray
    #: Indices of the wheel coordinates in ``q``, shape (w,).
    wheel_indices: np.ndarray

    @property
    @abc.abstractmethod
    def num_constraints(self) -> int:
        """Number of Pfaffian rows ``k``."""

    @abc.abstractmethod
    def compute_matrix(self, q: np.ndarray) -> np.ndarray:
        """Pfaffian matrix ``A(q)``, shape (k, nv)."""

    @abc.abstractmethod
    def compute_drift(self, q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
        """Drift ``A'(q, q') q'`` = ``(d/dt A(q)) q'``, shape (k,)."""

    def compute_residual(self, q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
        """Constraint velocity ``A(q) q'``, shape (k,) (0 when the wheels roll)."""
        return self.compute_matrix(q) @ q_dot
