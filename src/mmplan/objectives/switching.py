"""Switching function ``c`` of Eq. (21) and the null-space weights of Eq. (20)."""

from __future__ import annotations

import math
from dataclasses import dataclass


def switching_function(error_norm: float, error_rate_norm: float) -> float:
    """``c = s / (1 + s)``, ``s = ||(||e||, ||e'||)||`` (Eq. (21)); 0 on the reference,
    tends to 1 far from it."""
    s = math.hypot(error_norm, error_rate_norm)
    return s / (1.0 + s)


def manipulability_weight(c: float) -> float:
    """``alpha(c) = c / (c + 1)`` of Eq. (20)."""
    return c / (c + 1.0)


def damping_weight(c: float, gamma: float) -> float:
    """``beta(c) = 1 / (gamma (c + 1))`` of Eq. (20)."""
    return 1.0 / (gamma * (c + 1.0))


@dataclass(frozen=True)
class PaperWeights:
    """Weights of Eq. (20): ``q0'' = alpha(c) grad v - beta(c) [q_p'; 0]`` with
    ``alpha = c / (c + 1)`` and ``beta = 1 / (gamma (c + 1))``, as one callable
    ``c -> (alpha, beta)`` (each objective of :mod:`mmplan.objectives` gives its own)."""

    gamma: float = 1.0

    def __post_init__(self) -> None:
        if not self.gamma > 0:
            raise ValueError(f"gamma must be positive, got {self.gamma}")

    def __call__(self, c: float) -> tuple[float, float]:
        return manipulability_weight(c), damping_weight(c, self.gamma)
