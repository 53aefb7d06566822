"""Vibration-reducing null-space generator, Eq. (20)-(21)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from ..exceptions import MmplanError
from ..kernels import objectives as objective_kernels
from ..model import RobotModel
from ..objectives import (
    Objective,
    ObjectiveContext,
    ObjectiveSection,
    build_objectives,
    default_sections,
    switching_function,
)
from ..platforms import PlatformConstraint
from ..tasks import Task
from .generator import Gains, Generator


class VibrationReduction(Generator):
    """Eq. (20): ``q'' = -Jx# b + (I - Jx# Jx) q0''`` with ``q0''`` the weighted sum of
    the objectives (:mod:`mmplan.objectives`)::

        q0'' = sum_i w_i(c) a_i(q, q'),   c = s/(1+s),  s = ||(||e||, ||e'||)||  (Eq. (21))

    The default objectives are the paper's pair, ``q0'' = alpha(c) grad_q v(q) - beta(c)
    [q_p'; 0_r]`` with ``alpha = c/(c+1)``, ``beta = 1/(gamma (c+1))``: far from ``d(t)``
    (c -> 1) the null space raises the arm's manipulability; on the reference (c -> 0) it
    damps the platform, which stops while the arm tracks. A car-like base adds its
    steering toward the reference (:class:`~mmplan.objectives.Steering`; it drops out on
    a platform that does not steer).

    Args:
        gamma: Coefficient of the damping weight (default 1.0, METHOD.md).
        objectives: The terms of ``q0''``: built :class:`~mmplan.objectives.Objective`
            objects or their task-file sections (built here); None: the default list
            (:func:`mmplan.objectives.default_sections`).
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
        objectives: Sequence[Objective | ObjectiveSection] | None = None,
        **limit_options,
    ):
        super().__init__(model, task, platform, gains, damping, arm_indices, **limit_options)
        self.gamma = gamma
        context = ObjectiveContext(
            model, task, platform, self.manipulability, self.arm_indices, float(gamma)
        )
        sections = default_sections() if objectives is None else objectives
        self.objectives = build_objectives(sections, context)
        if not self.objectives:
            listed = [getattr(item, "type", type(item).__name__) for item in sections]
            raise MmplanError(
                f"Eq. (20) needs at least one objective that acts on this robot; {listed} "
                "all drop out (steering needs a platform that steers)",
                key="generator.objectives",
            )
        n = len(self.objectives)
        # g_i of constant objectives stays 0; the varying ones write their rows (views
        # kept here) each evaluation. The sum keeps the listed order.
        self._state_parts = np.zeros((n, model.nv))
        self._velocity_gains = np.array([o.velocity_gain for o in self.objectives], dtype=float)
        self._weights = np.empty(n)
        self._updates = tuple(
            (self._state_parts[i], o.update) for i, o in enumerate(self.objectives) if o.varies
        )
        self._weight_of = tuple(enumerate(o.weight for o in self.objectives))

    def kernel_objectives(self) -> Sequence[Objective] | None:
        """:attr:`objectives` (a subclass that changes :meth:`null_space_acceleration`
        has no compiled form)."""
        if type(self).null_space_acceleration is not VibrationReduction.null_space_acceleration:
            return None
        return self.objectives

    def null_space_acceleration(self, t, q, q_dot, error, error_rate, record=True):
        """``(q0'', v, c)`` of Eq. (20)-(21) at the state of the last ``model.update``:
        each varying objective writes its ``g_i``, each gives its weight, and one
        compiled call sums them (:func:`mmplan.kernels.objectives.weighted_sum`)."""
        c = switching_function(math.hypot(*error.tolist()), math.hypot(*error_rate.tolist()))
        manip = None
        model = self.model
        for row, update in self._updates:
            value = update(model, t, q, q_dot, error, error_rate, row)
            if manip is None:
                manip = value
        weights = self._weights
        for i, weight in self._weight_of:
            weights[i] = weight(c)
        q0 = np.empty(self.nv)
        objective_kernels.weighted_sum(weights, self._state_parts, self._velocity_gains, q_dot, q0)
        if manip is None:
            manip = (
                self.manipulability.value(model.frame_jacobian(self.task.frame_id))
                if record
                else float("nan")
            )
        return q0, manip, c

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
