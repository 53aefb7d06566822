"""What the viewer shows of a run, from Pinocchio forward kinematics of ``Result.q``.

Every sample ``q_i`` (mmplan coordinates, mapped by ``RobotModel.to_pinocchio``) gives the
world placement of each link that carries geometry, of the task frame, and of the
platform; the animation keeps one frame every ``stride`` samples (:func:`frame_stride`),
so a run of ``N`` samples becomes ``ceil(N / stride)`` frames at ``1 / (stride dt)`` frames
per second, frame ``k`` showing sample ``k stride`` at time ``t = k stride dt``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from ..model import RobotModel
from .errors import ViewerError

if TYPE_CHECKING:
    from ..result import Result


def frame_stride(dt: float, max_fps: float | None) -> int:
    """Samples per animation frame: 1 when ``max_fps`` is None or ``1/dt <= max_fps``,
    else ``ceil(1 / (dt max_fps))`` so the animation plays at most ``max_fps`` frames/s."""
    if max_fps is None or dt * max_fps >= 1.0:
        return 1
    if max_fps <= 0:
        raise ViewerError(f"frame rate must be positive, got {max_fps}")
    return int(math.ceil(1.0 / (dt * max_fps) - 1e-9))


def frame_indices(num_samples: int, stride: int) -> np.ndarray:
    """Sample index of each animation frame: ``0, stride, 2 stride, ...`` below
    ``num_samples``, shape (ceil(num_samples / stride),)."""
    return np.arange(0, num_samples, stride, dtype=int)


@dataclass(frozen=True)
class Motion:
    """World placements along a run (``N`` samples).

    Attributes:
        t: Sample times, (N,) [s].
        link_names: Links with geometry, in scene order.
        transforms_world_to_link: (N, L, 4, 4) homogeneous placements [m].
        task_frame: Name of the task frame (end-effector).
        ee_position: Task-frame origin, (N, 3) [m].
        platform_position: Platform origin on the floor ``(x_c, y_c, 0)``, (N, 3) [m].
        reference_position: ``d(t)`` placed in 3D (task components from the reference,
            the others from the end-effector), (N, 3) [m]; None if the task has no
            position rows.
        ellipse_rotation: Axes of the arm's manipulability ellipsoid (columns), (N, 3, 3).
        ellipse_radii: Its semi-axes, the singular values of the arm's task Jacobian
            ``J_r`` (world-aligned rows, arm columns), (N, 3) [m/rad]; 0 on axes the task
            does not control.
    """

    t: np.ndarray
    link_names: tuple[str, ...]
    transforms_world_to_link: np.ndarray
    task_frame: str
    ee_position: np.ndarray
    platform_position: np.ndarray
    reference_position: np.ndarray | None
    ellipse_rotation: np.ndarray
    ellipse_radii: np.ndarray


def compute_motion(
    model: RobotModel,
    result: Result,
    links: Sequence[str],
    task_frame: str,
    task_rows: Sequence[int] | None,
    arm_indices: Sequence[int],
) -> Motion:
    """Forward kinematics of every sample of ``result`` (see :class:`Motion`).

    Args:
        model: The robot the run was planned for.
        result: The run (``q`` of shape (N, nv)).
        links: Link names to place (each must be a Pinocchio frame).
        task_frame: Task frame whose origin is the end-effector.
        task_rows: Per reference component (column of ``Result.reference``), the world
            axis (0, 1, 2 = x, y, z) it is the position along, or -1 for a component
            that is not a position (an orientation); None when unknown.
        arm_indices: Coordinates of the arm (columns of ``J_r``).
    """
    q = np.asarray(result.q, dtype=float)
    if q.ndim != 2 or q.shape[1] != model.nv:
        raise ViewerError(f"run has q of shape {q.shape}, the robot has {model.nv} coordinates")
    n = q.shape[0]
    link_ids = [_frame_id(model, name) for name in links]
    ee_id = _frame_id(model, task_frame)
    arm = np.asarray(arm_indices, dtype=int)
    columns = [] if task_rows is None else [k for k, r in enumerate(task_rows) if 0 <= int(r) < 3]
    rows = [int(task_rows[k]) for k in columns] if task_rows is not None else []
    placements = np.empty((n, len(link_ids), 4, 4))
    ee = np.empty((n, 3))
    rotation = np.tile(np.eye(3), (n, 1, 1))
    radii = np.zeros((n, 3))
    pmodel, pdata = model.model, model.model.createData()
    for i in range(n):
        q_pin = model.to_pinocchio(q[i])
        pin.forwardKinematics(pmodel, pdata, q_pin)
        pin.updateFramePlacements(pmodel, pdata)
        for j, fid in enumerate(link_ids):
            placements[i, j] = pdata.oMf[fid].homogeneous
        ee[i] = pdata.oMf[ee_id].translation
        if rows and arm.size:
            pin.computeJointJacobians(pmodel, pdata, q_pin)
            J = pin.getFrameJacobian(pmodel, pdata, ee_id, pin.LOCAL_WORLD_ALIGNED)
            rotation[i], radii[i] = manipulability_ellipsoid(J[rows][:, arm], rows)
    platform = _platform_position(result, n)
    reference = None
    if task_rows is not None and rows and result.reference.shape == (n, len(task_rows)):
        reference = ee.copy()
        reference[:, rows] = result.reference[:, columns]
    return Motion(
        t=np.asarray(result.t, float),
        link_names=tuple(links),
        transforms_world_to_link=placements,
        task_frame=task_frame,
        ee_position=ee,
        platform_position=platform,
        reference_position=reference,
        ellipse_rotation=rotation,
        ellipse_radii=radii,
    )


def manipulability_ellipsoid(
    jacobian: np.ndarray, rows: Sequence[int]
) -> tuple[np.ndarray, np.ndarray]:
    """Axes and semi-axes of ``{J_r x : ||x|| <= 1}`` in the world.

    ``J_r = U diag(sigma) V^T`` (task rows ``rows`` of the world-aligned linear Jacobian,
    arm columns, (m, r)): the ellipsoid has semi-axes ``sigma_k`` [m/rad] along ``U``'s
    columns (embedded in the world axes ``rows``; its volume factor ``prod sigma_k`` is
    the manipulability ``sqrt(det(J_r J_r^T))``). Returns ``(R, radii)``: a rotation
    (3, 3) whose columns are the axes (completed to a right-handed frame) and (3,) radii,
    0 along the axes the task does not control.
    """
    rows = list(rows)
    U, sigma, _ = np.linalg.svd(jacobian, full_matrices=True)
    m = len(rows)
    axes = np.zeros((3, 3))
    radii = np.zeros(3)
    for k in range(m):
        axes[rows, k] = U[:, k]
        radii[k] = sigma[k] if k < sigma.size else 0.0
    others = [a for a in range(3) if a not in rows]
    for k, axis in zip(range(m, 3), others, strict=False):
        axes[axis, k] = 1.0
    if np.linalg.det(axes) < 0:
        axes[:, -1] *= -1.0
    return axes, radii


def _platform_position(result: Result, n: int) -> np.ndarray:
    """``(x_c, y_c, 0)`` from the platform's first two coordinates, (N, 3) [m]."""
    out = np.zeros((n, 3))
    idx = np.asarray(result.platform_indices, dtype=int)
    if idx.size >= 2:
        out[:, 0] = result.q[:, idx[0]]
        out[:, 1] = result.q[:, idx[1]]
    return out


def _frame_id(model: RobotModel, name: str) -> int:
    if not model.model.existFrame(name):
        raise ViewerError(f"{model.urdf_path}: no Pinocchio frame for link or frame '{name}'")
    return int(model.model.getFrameId(name))
