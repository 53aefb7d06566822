"""mmplan: whole-body motion planning for mobile manipulators with nonholonomic platforms.

Implements the acceleration-level pseudo-inverse with Pfaffian constraints (Eq. (13)) and
the vibration-reducing null-space generator (Eq. (20)) of Pajak (2015); see METHOD.md.
"""

from typing import TYPE_CHECKING, Any

from .lazy_names import lazy_attribute

if TYPE_CHECKING:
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
    from .generators import Gains, Generator, PseudoInverse, VibrationReduction
    from .model import RobotModel
    from .planner import Planner
    from .platforms import DifferentialDrive, PlatformConstraint
    from .references import Circle, Reference
    from .result import Result, summarize
    from .step import Controller
    from .tasks import PositionTask, Task

#: Where each public name lives; imported on first use (PEP 562), so that ``import mmplan``
#: and ``mmplan --version`` do not load Pinocchio, numba or matplotlib.
_LAZY = {
    "Circle": "references",
    "ConfigError": "exceptions",
    "Controller": "step",
    "DifferentialDrive": "platforms",
    "FrameNotFound": "exceptions",
    "Gains": "generators",
    "Generator": "generators",
    "JointNotFound": "exceptions",
    "LoadedTaskFile": "config",
    "MmplanError": "exceptions",
    "Planner": "planner",
    "PlatformConstraint": "platforms",
    "PlatformError": "exceptions",
    "PositionTask": "tasks",
    "PseudoInverse": "generators",
    "Reference": "references",
    "Result": "result",
    "RobotLoadError": "exceptions",
    "RobotModel": "model",
    "SingularityError": "exceptions",
    "Task": "tasks",
    "TaskFile": "config",
    "VibrationReduction": "generators",
    "load_task_file": "config",
    "summarize": "result",
}


def __getattr__(name: str) -> Any:
    return lazy_attribute(globals(), _LAZY, name)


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
    "PseudoInverse",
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
