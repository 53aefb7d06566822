"""Switching function ``c`` of Eq. (21) and the null-space weights of Eq. (20)."""

from __future__ import annotations

import math
from dataclasses import dataclass


def switching_function(error_norm: float, error_rate_norm: float) -> float:
    """``c = s / (1 + s)``, ``s = ||(||e||, ||e'||)||`` (Eq. (21)); 0 on the reference,
    tends to 1 far from it."""
    s = math.hypot(error_norm, error_rate_norm)
    return s / (1.0 + s)


@dataclass(frozen=True)
class PaperWeights:
    """Weights of Eq. (20): ``q0'' = alpha(c) grad v - beta(c) [q_p'; 0]`` with
    ``alpha = c / (c + 1)`` and ``beta = 1 / (gamma (c + 1))``.

    Replace with any object that has ``__call__(c) -> (alpha, beta)``.
    """

    gamma: float = 1.0

    def __post_init__(self) -> None:
        if not self.gamma > 0:
            raise ValueError(f"gamma must be positive, got {self.gamma}")

    def __call__(self, c: float) -> tuple[float, float]:
        return c / (c + 1.0), 1.0 / (self.gamma * (c + 1.0))
