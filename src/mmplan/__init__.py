"""mmplan: whole-body motion planning for mobile manipulators with nonholonomic platforms.

Implements the acceleration-level pseudo-inverse with Pfaffian constraints (Eq. (13)) and
the vibration-reducing null-space generator (Eq. (20)) of Pajak (2015); see METHOD.md.
"""

from .config import LoadedTaskFile, TaskFile, load_task_file
from .exceptions import (
    ConfigError,
    FrameNotFound,
    JointNotFound,
    MmplanError,
    PlatformError,
    RobotLoadError,
    SingularityError,
)
from .generators import Gains, Generator, VibrationReduction
from .model import RobotModel
from .planner import Planner
from .platforms import DifferentialDrive, PlatformConstraint
from .references import Circle, Reference
from .result import Result, summarize
from .step import Controller
from .tasks import PositionTask, Task

__version__ = "0.1.0"

__all__ = [
    "Circle",
    "ConfigError",
    "Controller",
    "DifferentialDrive",
    "FrameNotFound",
    "Gains",
    "Generator",
    "JointNotFound",
    "LoadedTaskFile",
    "MmplanError",
    "Planner",
    "PlatformConstraint",
    "PlatformError",
    "PositionTask",
    "Reference",
    "Result",
    "RobotLoadError",
    "RobotModel",
    "SingularityError",
    "Task",
    "TaskFile",
    "VibrationReduction",
    "load_task_file",
    "summarize",
]
