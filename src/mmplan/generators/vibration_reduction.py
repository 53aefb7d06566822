"""Vibration-reducing null-space generator, Eq. (20)-(21)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..kernels import generators as generator_kernels
from ..model import RobotModel
from ..objectives import PaperWeights, PlatformDamping, switching_function
from ..platforms import PlatformConstraint
from ..tasks import Task
from .generator import Gains, Generator


class VibrationReduction(Generator):
    """Eq. (20): ``q'' = -Jx# b + (I - Jx# Jx) q0''`` with

        q0'' = alpha(c) grad_q v(q) - beta(c) [q_p'; 0_r],
        alpha = c/(c+1), beta = 1/(gamma (c+1)),  c = s/(1+s), s = ||(||e||, ||e'||)||.

    Far from ``d(t)`` (c -> 1) the null space raises the arm's manipulability; on the
    reference (c -> 0) it damps the platform, which stops while the arm tracks.

    Args:
        gamma: Coefficient of the damping weight (default 1.0, METHOD.md).
        weights: Replaces ``(alpha, beta)``: a callable ``c -> (alpha, beta)``.
        limit_options: ``limits``, ``limits_dt``, ``slack_weight`` of :class:`Generator`.
        Other arguments as :class:`Generator`.
    """

    name = "eq20"

    def __init__(
        self,
        model: RobotModel,
        task: Task,
        platform: PlatformConstraint,
        gains: Gains | None = None,
        damping: float = 0.0,
        arm_indices: np.ndarray | None = None,
        gamma: float = 1.0,
        weights: Callable[[float], tuple[float, float]] | None = None,
        **limit_options,
    ):
        super().__init__(model, task, platform, gains, damping, arm_indices, **limit_options)
        self.weights = weights if weights is not None else PaperWeights(gamma)
        self.gamma = gamma
        self.damping_term = PlatformDamping(model.nv, platform.platform_indices)

    def null_space_acceleration(self, t, q, q_dot, error, error_rate, record=True):
        """``(q0'', v, c)`` of Eq. (20)-(21) at the state of the last ``model.update``."""
        c = switching_function(math.hypot(*error.tolist()), math.hypot(*error_rate.tolist()))
        alpha, beta = self.weights(c)
        manip, grad = self.manipulability.gradient(self.model.frame_jacobian(self.task.frame_id))
        # q0'' = alpha grad v - beta [q_p'; 0], in place in grad (one compiled call).
        generator_kernels.weighted_difference(alpha, grad, beta, self.damping_term.mask, q_dot)
        return grad, manip, c

    def jump_surface(self) -> Callable[[np.ndarray], float] | None:
        """``s(q) = det Jr_c`` when the arm chain is square (see
        :meth:`mmplan.objectives.Manipulability.signed_volume`): ``grad v`` and so ``q''``
        jump where it changes sign. None for a redundant arm (``v`` is smooth there)."""
        model, manip, frame = self.model, self.manipulability, self.task.frame_id
        model.update(np.zeros(model.nv))
        if manip.signed_volume(model.frame_jacobian(frame)) is None:
            return None

        def surface(q: np.ndarray) -> float:
            model.update(q)
            value = manip.signed_volume(model.frame_jacobian(frame))
            return 0.0 if value is None else value

        return surface
