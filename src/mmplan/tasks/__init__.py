"""Primary tasks ``f(q) = d(t)``, registered by their ``task.type`` in :data:`TASKS`."""

from __future__ import annotations

from ..exceptions import at_key
from ..model import RobotModel
from ..references import Reference
from .pose_task import PoseTask, PoseTaskConfig
from .position_task import PositionTask, PositionTaskConfig
from .task import Task, TaskSection, TaskState

#: Tasks by the ``task.type`` name used in task files (a new task: its file and one line).
TASKS: dict[str, type[Task]] = {"position": PositionTask, "pose": PoseTask}


def build_task(model: RobotModel, cfg: TaskSection, reference: Reference) -> Task:
    """The task of a validated ``task`` section, tracking ``reference``; errors carry
    their task-file key (``task`` unless a more precise one)."""
    with at_key("task"):
        return TASKS[cfg.type].from_config(model, cfg, reference)


__all__ = [
    "TASKS",
    "PoseTask",
    "PoseTaskConfig",
    "PositionTask",
    "PositionTaskConfig",
    "Task",
    "TaskSection",
    "TaskState",
    "build_task",
]
