"""Base class of the objectives family: one term of Eq. (20)'s null-space acceleration.

Eq. (20) projects ``q0''`` into the null space of ``[J; A]``; mmplan writes it as a
weighted sum of objectives::

    q0'' = sum_i w_i(c) a_i(q, q'),   a_i = g_i + d_i * q'   (element-wise)

with ``c`` the switching value of Eq. (21). Each objective gives its weight schedule
``w_i(c)`` (:meth:`Objective.weight`) and its acceleration split into a state-dependent
part ``g_i`` (:meth:`Objective.update`, written into a buffer row; constant objectives
write nothing) and a constant diagonal velocity gain ``d_i`` (:attr:`Objective.velocity_gain`).
The generator combines them in one compiled call
(:func:`mmplan.kernels.objectives.combine`). The paper's pair is
:class:`~mmplan.objectives.ManipulabilityAscent` (``g = grad_q v``, ``w = c/(c+1)``)
and :class:`~mmplan.objectives.PlatformDamping` (``d = -[1_p; 0_r]``,
``w = 1/(gamma (c+1))``).

A new objective is one subclass in a file of this package (its ``type_name``, its
``Config`` section, :meth:`Objective.from_config`) plus one line in
:data:`mmplan.objectives.OBJECTIVES`; a task file lists it under ``generator.objectives``.
"""

from __future__ import annotations

import abc
from typing import ClassVar, NamedTuple

import numpy as np

from ..model import RobotModel
from ..platforms import PlatformConstraint
from ..schema import Section
from ..tasks import Task
from .manipulability import Manipulability


class ObjectiveContext(NamedTuple):
    """What a generator knows when it builds its objectives.

    Attributes:
        model: Robot model. task: Primary task. platform: Pfaffian constraint plugin.
        manipulability: The arm's manipulability of the task frame (shared with the
            generator, which records ``v``).
        arm_indices: Arm coordinates ``q_r``, (r,).
        gamma: ``generator.gamma`` of Eq. (21)'s damping weight.
    """

    model: RobotModel
    task: Task
    platform: PlatformConstraint
    manipulability: Manipulability
    arm_indices: np.ndarray
    gamma: float


class ObjectiveSection(Section):
    """What every item of ``generator.objectives`` declares: its type (each objective's
    ``Config`` extends it with ``type: Literal["<type_name>"]``)."""

    type: str = ""


class Objective(abc.ABC):
    """One weighted term ``w(c) a(q, q')`` of Eq. (20)'s ``q0''`` (module docstring).

    Attributes:
        velocity_gain: ``d``, the constant diagonal gain of ``a`` on ``q'``, (nv,)
            (zeros when ``a`` does not depend on ``q'``).
        varies: Whether ``g`` depends on the state (False: ``g = 0``, :meth:`update` is
            never called).
    """

    #: ``type`` of the objective in ``generator.objectives``.
    type_name: ClassVar[str]
    #: Task-file schema of its section.
    Config: ClassVar[type[ObjectiveSection]]

    velocity_gain: np.ndarray
    varies: bool = True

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
        """Write ``g`` (nv,) into ``out`` at the state of the last ``model.update(q, q')``
        (``error, error_rate``: the task's ``e, e'``); return the arm's manipulability
        ``v`` where computing ``g`` gave it (the generator records it), else None.
        Default: nothing to write (a constant objective)."""
        return None

    def kernel_form(self) -> tuple | None:
        """``(update, weight, parameter)`` codes of the compiled evaluation
        (:mod:`mmplan.kernels.generators`: ``UPDATE_*``, ``WEIGHT_*``) where it computes
        this objective's ``g`` and ``w(c)`` itself, followed by its float and integer
        data where its update reads any; None (the default): no compiled form, the
        generator calls :meth:`update` and :meth:`weight` in Python."""
        return None

    @abc.abstractmethod
    def weight(self, c: float) -> float:
        """``w(c)``, the weight at switching value ``c`` in ``[0, 1)``."""

    @classmethod
    def from_config(cls, cfg: ObjectiveSection, context: ObjectiveContext) -> Objective | None:
        """The objective of a validated section, or None where it has nothing to act on
        for this robot (it drops out of the sum)."""
        raise NotImplementedError(f"objective type {cls.type_name!r} has no from_config")
