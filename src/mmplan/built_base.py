"""What a planner builds from the sections that do not change between the points of a
sweep: the platform, the task, the arm coordinates and the task-capacity check
(:class:`BuiltBase`), and the limits built on that platform."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .config import TaskFile
from .exceptions import at_key
from .generators.generator import complement
from .limits import limits_from_config
from .model import RobotModel
from .platforms import PlatformConstraint, build_platform
from .references import build_reference
from .tasks import Task, build_task
from .tasks.capacity import TaskCapacity, arm_indices, check_task_capacity

#: Task-file sections the :class:`BuiltBase` of a planner depends on (with the model's).
BASE_SECTIONS = ("robot", "platform", "reference", "task", "arm_joints")


@dataclass(frozen=True)
class BuiltBase:
    """What :data:`BASE_SECTIONS` build: the platform, the task, the arm indices, the
    task-capacity check and their notes. Stateless between runs (every evaluation
    recomputes from ``q``), so a sweep point that changes none of those sections
    reuses them (``base`` of :meth:`mmplan.planner.Planner.from_task_file`)."""

    platform: PlatformConstraint
    task: Task
    arm: np.ndarray | None
    capacity: TaskCapacity
    notes: tuple[str, ...]


def build_base(cfg: TaskFile, model: RobotModel) -> BuiltBase:
    """The :class:`BuiltBase` of ``cfg`` on ``model``, in the order its errors are reported."""
    platform, task, arm, notes = _families(cfg, model)
    return _with_capacity(model, platform, task, arm, notes)


def base_limits(
    cfg: TaskFile, model: RobotModel, path: str | None, platform: PlatformConstraint
) -> tuple:
    """The limits of ``cfg`` (the platform's planar coordinates are free of them; its
    wheels touch a floor plane without colliding)."""
    planar = [model.coordinate_names[i] for i in platform.planar_indices]
    wheels = [model.coordinate_names[i] for i in platform.wheel_indices]
    return limits_from_config(
        model, cfg, path=path, free=planar, ranges=platform.coordinate_ranges(), wheels=wheels
    )


def _families(
    cfg: TaskFile, model: RobotModel
) -> tuple[PlatformConstraint, Task, np.ndarray | None, list[str]]:
    """Platform, task and arm indices of ``cfg`` with the platform's notes."""
    platform, notes = build_platform(model, cfg.platform)
    task = build_task(model, cfg.task, build_reference(cfg.reference))
    return platform, task, arm_indices(model, cfg.arm_joints, platform.platform_indices), notes


def _with_capacity(
    model: RobotModel,
    platform: PlatformConstraint,
    task: Task,
    arm: np.ndarray | None,
    notes: list[str],
) -> BuiltBase:
    """The :class:`BuiltBase` with the task-capacity check (its note added)."""
    served = arm if arm is not None else complement(model.nv, platform.platform_indices)
    with at_key("task"):
        capacity = check_task_capacity(
            model,
            task,
            served,
            platform.num_constraints,
            constraint_matrix=platform.compute_matrix,
        )
    if not capacity.arm_holds_task:
        notes.append(capacity.note(task))
    return BuiltBase(platform, task, arm, capacity, tuple(notes))
