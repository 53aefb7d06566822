"""Task interface: the primary task ``f(q) = d(t)`` and its error dynamics terms."""

from __future__ import annotations

import abc
from typing import ClassVar, NamedTuple

import numpy as np

from ..model import RobotModel
from ..references import Reference
from ..schema import Section


class TaskSection(Section):
    """What every ``task`` section declares (each task's ``Config`` extends it with its
    ``type: Literal["<name>"]``): its type and the task frame."""

    type: str
    frame: str


class TaskState(NamedTuple):
    """Everything Eq. (13) needs from the primary task at one state, shape m = task dim.

    With ``e'' = J q'' + drift`` the first block of ``b`` in Eq. (13) is
    ``drift + Lv e' + Ll e``.

    Attributes:
        error: ``e = f(q) - d(t)``, (m,).
        error_rate: ``e' = J q' - d'(t)``, (m,).
        jacobian: ``J = df/dq``, (m, nv).
        drift: ``J' q' - d''(t)``, (m,).
    """

    error: np.ndarray
    error_rate: np.ndarray
    jacobian: np.ndarray
    drift: np.ndarray


class Task(abc.ABC):
    """A primary task on one frame of the robot.

    Subclasses read the frame's kinematics from the model after ``model.update(q, q')``.
    A task type of task files is a subclass with a ``Config`` section and
    :meth:`from_config`, registered in :data:`mmplan.tasks.TASKS`.
    """

    #: Task-file schema of the ``task`` section.
    Config: ClassVar[type[TaskSection]]

    #: Task-space dimension ``m``.
    dim: int
    #: Name of the task frame in the robot model.
    frame: str
    #: Desired trajectory ``d(t)`` of the task value, sampled by ``compute``.
    reference: Reference
    #: Pinocchio id of the task frame.
    frame_id: int
    #: Rows of the frame's world-aligned geometric Jacobian ``[J_v; J_w]`` whose arm
    #: columns define the arm's manipulability (Yoshikawa), shape (m_v,).
    manipulability_rows: np.ndarray
    #: Names of the task components, e.g. ("x", "y"), used for error columns.
    component_names: tuple[str, ...]

    @classmethod
    def from_config(cls, model: RobotModel, cfg: TaskSection, reference: Reference) -> Task:
        """Build from a validated ``task`` section and its reference; errors carry their
        task-file key (``task.frame``, ``task.components``, ``reference``)."""
        raise NotImplementedError(f"task {cls.__name__} has no from_config")

    @abc.abstractmethod
    def compute(self, model: RobotModel, q_dot: np.ndarray, t: float) -> TaskState:
        """Task error, error rate, Jacobian and drift at time ``t`` [s]."""

    @abc.abstractmethod
    def value(self, model: RobotModel) -> np.ndarray:
        """Task-space value ``f(q)`` after ``model.update``, shape (m,)."""

    def kernel_form(self) -> tuple[slice | np.ndarray, np.ndarray] | None:
        """What the compiled evaluation (:mod:`mmplan.generators.compiled`) needs of a
        task whose error is rows of the frame's position: ``(selector, rows)``, the
        selector of those rows of the (6, nv) frame Jacobian as :meth:`compute` applies
        it, and the rows (m,). None (the default): no compiled form, the generator
        calls :meth:`compute` (and hands its terms to the compiled call where the
        platform and the objectives have one)."""
        return None

    def reference_transform(self, t: float, placement: np.ndarray) -> np.ndarray:
        """The reference at ``t`` [s] as a world transform (4, 4) [m]: the task frame's
        ``placement`` (4, 4) with what the task tracks replaced by ``d(t)`` (by default
        nothing: a copy of ``placement``)."""
        return np.array(placement, dtype=float)
