"""Can the robot serve the task, and can its arm alone hold it? Checks before a run starts."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..exceptions import MmplanError, TaskCapacityError, at_key
from ..model import RobotModel
from .task import Task


@dataclass(frozen=True)
class TaskCapacity:
    """What the arm alone can do for the task (structural: the largest rank over sampled
    postures, not the rank at one posture).

    Attributes:
        dim: Task rows ``m``.
        arm_rank: Largest rank of the arm's task Jacobian (the task rows of the frame's
            world-aligned geometric Jacobian, arm columns) over the sampled postures.
        arm_joints: Arm joints that move the task frame.

    Eq. (20)'s platform damping stops the platform only where the arm alone can hold the
    task (``arm_rank == dim``); with ``arm_rank < dim`` the platform has to keep moving
    for the end-effector to follow ``d(t)`` (a 5-joint arm with a 6-D pose task).
    """

    dim: int
    arm_rank: int
    arm_joints: tuple[str, ...]

    @property
    def arm_holds_task(self) -> bool:
        """Whether the arm alone can hold the task (``arm_rank == dim``)."""
        return self.arm_rank >= self.dim

    def note(self, task: Task) -> str:
        """One line for validate / info / run when the arm alone cannot hold the task."""
        return (
            f"the arm alone cannot hold task rows {list(task.component_names)} of frame "
            f"'{task.frame}': its task Jacobian (arm joints {', '.join(self.arm_joints) or 'none'})"
            f" has rank {self.arm_rank} < {self.dim}, so the platform keeps moving (Eq. (20) "
            "stops it only when the arm can do the job)"
        )


def check_task_capacity(
    model: RobotModel,
    task: Task,
    arm_indices: np.ndarray,
    num_constraints: int,
    samples: int = 3,
    seed: int = 0,
    constraint_matrix=None,
) -> TaskCapacity:
    """Raise :class:`TaskCapacityError` when the robot cannot serve the task for
    structural reasons (whatever the posture); return what its arm alone can do.

    Errors:

    * ``m + k > n``: the extended Jacobian ``[J; A]`` of Eq. (13) cannot have full rank;
    * ``[J; A]`` has rank below ``m + k`` at ``samples`` random postures (a z row for a
      planar robot): ``J`` is the task rows of the frame's geometric Jacobian, ``A`` the
      Pfaffian rows ``constraint_matrix(q)`` (when given).

    The arm's rank (:class:`TaskCapacity`) uses the task rows of the world-aligned
    Jacobian's arm columns at the same postures. A posture that happens to be singular is
    not an error here (the run reports it).
    """
    m, n = task.dim, model.nv
    if m + num_constraints > n:
        raise TaskCapacityError(
            f"task '{type(task).__name__}' on frame '{task.frame}' has {m} rows; with "
            f"{num_constraints} platform constraints that exceeds the {n} coordinates"
        )
    rows = np.asarray(task.manipulability_rows, dtype=int)
    support = set(model.frame_support(task.frame_id).tolist())
    chain = np.asarray([int(i) for i in arm_indices if int(i) in support], dtype=int)
    names = tuple(model.coordinate_names[i] for i in chain)
    rng = np.random.default_rng(seed)
    arm_rank, whole_rank, whole = 0, 0, m + (num_constraints if constraint_matrix else 0)
    for _ in range(samples):
        q = rng.uniform(-np.pi, np.pi, n)
        model.update(q)
        J = model.frame_jacobian(task.frame_id)[rows]
        if chain.size:
            arm_rank = max(arm_rank, int(np.linalg.matrix_rank(J[:, chain], tol=1e-9)))
        Jx = np.vstack([J, constraint_matrix(q)]) if constraint_matrix else J
        whole_rank = max(whole_rank, int(np.linalg.matrix_rank(Jx, tol=1e-9)))
        if arm_rank >= m and whole_rank >= whole:
            break
    if whole_rank < whole:
        if chain.size < m:
            arm = f"only {chain.size} arm joints move that frame ({', '.join(names) or 'none'})"
        else:
            arm = f"its Jacobian Jr has rank {arm_rank} < {m} at every sampled posture"
        raise TaskCapacityError(
            f"the robot cannot serve task rows {list(task.component_names)} of frame "
            f"'{task.frame}': [J; A] has rank {whole_rank} < {whole} at every sampled posture"
            f" (the arm alone: {arm})"
        )
    return TaskCapacity(m, arm_rank, names)


def arm_indices(
    model: RobotModel, names: tuple[str, ...] | None, platform_indices: np.ndarray
) -> np.ndarray | None:
    """Indices of the task file's ``arm_joints`` (None: every non-platform coordinate
    serves the task), none of them a platform coordinate; errors under ``arm_joints``."""
    if names is None:
        return None
    with at_key("arm_joints"):
        arm = model.indices(names)
    overlap = set(arm.tolist()) & set(np.asarray(platform_indices).tolist())
    if overlap:
        raise MmplanError(
            f"arm joints {[model.coordinate_names[i] for i in sorted(overlap)]} are "
            "platform coordinates",
            key="arm_joints",
        )
    return arm
