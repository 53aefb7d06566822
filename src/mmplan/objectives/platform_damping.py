"""Platform velocity damping: the ``beta(c) [q_p'; 0]`` term of Eq. (20)."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from ..kernels.generators import UPDATE_NONE, WEIGHT_BETA
from ..schema import PositiveReal
from .objective import Objective, ObjectiveContext, ObjectiveSection
from .switching import damping_weight


class PlatformDampingConfig(ObjectiveSection):
    """``generator.objectives[i]`` of type ``platform_damping``: damp the platform's
    velocity, weighted ``beta(c) = 1 / (gamma (c + 1))`` (Eq. (20))."""

    type: Literal["platform_damping"] = "platform_damping"
    gamma: PositiveReal | None = Field(None, description="gamma of beta(c); None: generator.gamma")


class PlatformDamping(Objective):
    """Null-space acceleration ``a = -[q_p'; 0_r]`` that dissipates the platform's kinetic
    energy ``(1/2) ||q_p'||^2`` (its negative gradient with respect to ``q_p'``), weighted
    ``beta(c) = 1 / (gamma (c + 1))``: it dominates on the reference (c -> 0), where the
    platform stops while the arm tracks. Constant: ``g = 0``, ``d = -[1_p; 0_r]``.

    Args:
        nv: Number of generalised coordinates.
        platform_indices: Indices of ``q_p`` in ``q``, shape (p,).
        gamma: ``gamma`` of the weight (METHOD.md, Eq. (20)).
    """

    type_name = "platform_damping"
    Config = PlatformDampingConfig
    varies = False

    def __init__(self, nv: int, platform_indices: np.ndarray, gamma: float = 1.0):
        if not gamma > 0:
            raise ValueError(f"gamma must be positive, got {gamma}")
        self.mask = np.zeros(nv)
        self.mask[np.asarray(platform_indices, dtype=int)] = 1.0
        self.gamma = float(gamma)
        self.velocity_gain = -self.mask

    def velocity(self, q_dot: np.ndarray) -> np.ndarray:
        """``[q_p'; 0_r]``, shape (nv,) [coordinate units / s]."""
        return self.mask * q_dot

    def energy(self, q_dot: np.ndarray) -> float:
        """``(1/2) ||q_p'||^2`` (unit masses)."""
        return 0.5 * float(np.sum((self.mask * q_dot) ** 2))

    def weight(self, c: float) -> float:
        return damping_weight(c, self.gamma)

    def kernel_form(self) -> tuple[int, int, float] | None:
        """No ``g`` (constant), weighted ``1 / (gamma (c + 1))``."""
        if type(self).weight is not PlatformDamping.weight:
            return None
        return UPDATE_NONE, WEIGHT_BETA, self.gamma

    @classmethod
    def from_config(cls, cfg: ObjectiveSection, context: ObjectiveContext) -> PlatformDamping:
        gamma = getattr(cfg, "gamma", None)
        return cls(
            context.model.nv,
            context.platform.platform_indices,
            context.gamma if gamma is None else gamma,
        )
