"""Primary tasks ``f(q) = d(t)``."""

from .position_task import PositionTask
from .task import Task, TaskState

__all__ = ["PositionTask", "Task", "TaskState"]
