"""Can the arm serve the task? Structural checks before a run starts."""

from __future__ import annotations

import numpy as np

from ..exceptions import MmplanError
from ..model import RobotModel
from .task import Task


class TaskCapacityError(MmplanError):
    """A task with more rows than the robot (or its arm) can serve."""


def check_task_capacity(
    model: RobotModel,
    task: Task,
    arm_indices: np.ndarray,
    num_constraints: int,
    samples: int = 3,
    seed: int = 0,
) -> None:
    """Raise :class:`TaskCapacityError` when the task cannot be served for structural
    reasons (whatever the posture):

    * ``m + k > n``: the extended Jacobian ``[J; A]`` of Eq. (13) cannot have full rank;
    * fewer arm joints move the task frame than the task has rows;
    * ``Jr`` (task rows of the arm Jacobian, the matrix of ``v = sqrt(det(Jr Jr^T))``) has
      rank below ``m`` at ``samples`` random postures (e.g. a z row for a planar arm).

    A posture that happens to be singular is not an error here (the run reports it).
    """
    m, n = task.dim, model.nv
    if m + num_constraints > n:
        raise TaskCapacityError(
            f"task '{type(task).__name__}' on frame '{task.frame}' has {m} rows; with "
            f"{num_constraints} platform constraints that exceeds the {n} coordinates"
        )
    rows = np.asarray(task.manipulability_rows, dtype=int)
    support = set(model.frame_support(task.frame_id).tolist())
    chain = [int(i) for i in arm_indices if int(i) in support]
    if len(chain) < m:
        names = [model.coordinate_names[i] for i in chain]
        raise TaskCapacityError(
            f"task on frame '{task.frame}' has {m} rows {list(task.component_names)} but only "
            f"{len(chain)} arm joints move that frame ({', '.join(names) or 'none'})"
        )
    rng = np.random.default_rng(seed)
    best = 0
    for _ in range(samples):
        q = rng.uniform(-np.pi, np.pi, n)
        model.update(q)
        Jr = model.frame_jacobian(task.frame_id)[np.ix_(rows, np.asarray(chain, dtype=int))]
        best = max(best, int(np.linalg.matrix_rank(Jr, tol=1e-9)))
        if best >= m:
            return
    raise TaskCapacityError(
        f"the arm cannot serve task rows {list(task.component_names)} of frame '{task.frame}':"
        f" its Jacobian Jr has rank {best} < {m} at every sampled posture"
    )
