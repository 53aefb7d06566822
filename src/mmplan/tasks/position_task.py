"""Position of a frame's origin, in all three world axes or a subset (the paper: x, y)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np

from ..exceptions import FrameNotFound, MmplanError
from ..model import RobotModel
from ..references import PoseReference, Reference
from .task import Task, TaskSection, TaskState

AXES = ("x", "y", "z")


class PositionTaskConfig(TaskSection):
    """``task`` of type ``position``: world coordinates of a frame's origin."""

    type: Literal["position"] = "position"
    components: tuple[Literal["x", "y", "z"], ...] = ("x", "y", "z")


class PositionTask(Task):
    """``f(q)`` = selected world coordinates of frame ``frame``'s origin [m].

    ``J`` is the matching rows of the world-aligned (LOCAL_WORLD_ALIGNED) linear Jacobian;
    ``J' q'`` the same rows of the frame's classical acceleration at ``q'' = 0``.

    Args:
        model: Robot model.
        frame: Name of the task frame (end-effector).
        reference: ``d(t)``, of dimension ``len(components)``.
        components: World axes tracked, default ``("x", "y", "z")``.
    """

    Config = PositionTaskConfig

    def __init__(
        self,
        model: RobotModel,
        frame: str,
        reference: Reference,
        components: Sequence[str] = AXES,
    ):
        unknown = [c for c in components if c not in AXES]
        if unknown or len(set(components)) != len(components) or not components:
            raise MmplanError(
                f"position task components must be distinct names among {AXES}, "
                f"got {list(components)}",
                key="task.components",
            )
        self.frame = frame
        try:
            self.frame_id = model.frame_id(frame)
        except FrameNotFound as exc:
            exc.key = "task.frame"
            raise
        self.component_names = tuple(components)
        self.rows = np.array([AXES.index(c) for c in components], dtype=int)
        # Consecutive rows (x, y / x, y, z) are read as a slice: a view, not a copy.
        first = int(self.rows[0])
        consecutive = np.array_equal(self.rows, np.arange(first, first + len(self.rows)))
        self._rows = slice(first, first + len(self.rows)) if consecutive else self.rows
        self.manipulability_rows = self.rows
        self.dim = len(self.rows)
        if reference.dim != self.dim:
            raise MmplanError(
                f"reference has dimension {reference.dim}, task components "
                f"{list(components)} need {self.dim}",
                key="reference",
            )
        self.reference = reference

    @classmethod
    def from_config(  # type: ignore[override]
        cls, model: RobotModel, cfg: PositionTaskConfig, reference: Reference
    ) -> PositionTask:
        if isinstance(reference, PoseReference):
            raise MmplanError(f"reference of type pose needs task type pose, got {cfg.type}")
        return cls(model, cfg.frame, reference, cfg.components)

    def value(self, model: RobotModel) -> np.ndarray:
        return model.frame_placement(self.frame_id).translation[self.rows]  # a copy

    def reference_transform(self, t: float, placement: np.ndarray) -> np.ndarray:
        """``placement`` with the tracked position components set to ``d(t)``."""
        T = np.array(placement, dtype=float)
        T[self.rows, 3] = self.reference.sample(t).value
        return T

    def kernel_form(self) -> tuple[slice | np.ndarray, np.ndarray] | None:
        """``(selector, rows)``: the compiled evaluation computes :meth:`compute`'s terms
        (a subclass that changes :meth:`compute` has none)."""
        if type(self).compute is not PositionTask.compute:
            return None
        return self._rows, self.rows

    def compute(self, model: RobotModel, q_dot: np.ndarray, t: float) -> TaskState:
        d, d_dot, d_ddot = self.reference.sample(t)
        f = model.frame_placement(self.frame_id).translation[self._rows]
        J = model.frame_jacobian(self.frame_id)[self._rows]  # (m, nv)
        drift = model.frame_drift(self.frame_id)[self._rows]  # J' q', (m,)
        return TaskState(f - d, J @ q_dot - d_dot, J, drift - d_ddot)
