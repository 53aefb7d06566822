"""Reference trajectory interface: ``d(t)`` and its first two time derivatives."""

from __future__ import annotations

import abc
from typing import NamedTuple

import numpy as np


class ReferenceSample(NamedTuple):
    """Reference at one instant: ``d``, ``d'``, ``d''``, each shape (m,) [task units, /s, /s^2]."""

    value: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


class Reference(abc.ABC):
    """A twice-differentiable reference trajectory ``d(t)`` in an m-dimensional task space."""

    #: Task-space dimension ``m``.
    dim: int

    @abc.abstractmethod
    def sample(self, t: float) -> ReferenceSample:
        """``(d(t), d'(t), d''(t))`` at time ``t`` [s]."""
