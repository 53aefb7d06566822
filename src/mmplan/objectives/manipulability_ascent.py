"""Manipulability ascent: the ``alpha(c) grad_q v`` term of Eq. (20)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from ..kernels.generators import UPDATE_MANIPULABILITY, WEIGHT_ALPHA
from ..model import RobotModel
from .manipulability import Manipulability
from .objective import Objective, ObjectiveContext, ObjectiveSection
from .switching import manipulability_weight


class ManipulabilityAscentConfig(ObjectiveSection):
    """``generator.objectives[i]`` of type ``manipulability``: raise the arm's
    manipulability ``v``, weighted ``alpha(c) = c / (c + 1)`` (Eq. (20))."""

    type: Literal["manipulability"] = "manipulability"


class ManipulabilityAscent(Objective):
    """``a = grad_q v(q)``, the gradient of the arm's Yoshikawa manipulability
    (:meth:`~mmplan.objectives.Manipulability.gradient`), weighted
    ``alpha(c) = c / (c + 1)``: it acts far from the reference (c -> 1) and fades on it.

    Args:
        manipulability: The task frame's :class:`~mmplan.objectives.Manipulability`.
        frame_id: Pinocchio id of the task frame.
    """

    type_name = "manipulability"
    Config = ManipulabilityAscentConfig

    def __init__(self, manipulability: Manipulability, frame_id: int):
        self.manipulability = manipulability
        self.frame_id = frame_id
        self.velocity_gain = np.zeros(manipulability.nv)

    def update(
        self,
        model: RobotModel,
        t: float,
        q: np.ndarray,
        q_dot: np.ndarray,
        error: np.ndarray,
        error_rate: np.ndarray,
        out: np.ndarray,
    ) -> float | None:
        """``grad_q v`` into ``out``; returns ``v``."""
        return self.manipulability.gradient_into(model.frame_jacobian(self.frame_id), out)

    def weight(self, c: float) -> float:
        return manipulability_weight(c)

    def kernel_form(self) -> tuple[int, int, float] | None:
        """``grad_q v`` of the generator's manipulability, weighted ``c / (c + 1)``."""
        cls = type(self)
        if (cls.update, cls.weight) != (ManipulabilityAscent.update, ManipulabilityAscent.weight):
            return None
        return UPDATE_MANIPULABILITY, WEIGHT_ALPHA, 0.0

    @classmethod
    def from_config(cls, cfg: ObjectiveSection, context: ObjectiveContext) -> ManipulabilityAscent:
        return cls(context.manipulability, context.task.frame_id)
