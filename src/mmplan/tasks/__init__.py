"""Primary tasks ``f(q) = d(t)``."""

from .pose_task import PoseTask
from .position_task import PositionTask
from .task import Task, TaskState

__all__ = ["PoseTask", "PositionTask", "Task", "TaskState"]
