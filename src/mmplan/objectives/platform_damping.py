"""Platform velocity damping: the ``[q_p'; 0_r]`` term of Eq. (20)."""

from __future__ import annotations

import numpy as np


class PlatformDamping:
    """Null-space acceleration ``-[q_p'; 0_r]`` that dissipates the platform's kinetic
    energy ``(1/2) ||q_p'||^2`` (its negative gradient with respect to ``q_p'``).

    Args:
        nv: Number of generalised coordinates.
        platform_indices: Indices of ``q_p`` in ``q``, shape (p,).
    """

    def __init__(self, nv: int, platform_indices: np.ndarray):
        self.mask = np.zeros(nv)
        self.mask[np.asarray(platform_indices, dtype=int)] = 1.0

    def velocity(self, q_dot: np.ndarray) -> np.ndarray:
        """``[q_p'; 0_r]``, shape (nv,) [coordinate units / s]."""
        return self.mask * q_dot

    def energy(self, q_dot: np.ndarray) -> float:
        """``(1/2) ||q_p'||^2`` (unit masses)."""
        return 0.5 * float(np.sum((self.mask * q_dot) ** 2))
