"""A saved run read back for export, and what an export samples from it.

:func:`load_plan` reads a run folder (``trajectory.csv``, ``summary.json``,
``config.resolved.yaml``, checked by :func:`mmplan.run_folder.load_run_dir`), rebuilds the
robot, task and platform from the config, and :meth:`SavedPlan.sample` evaluates at the
times of a :class:`~.resample.Clock`:

- ``q``, ``q'``, ``q''`` of every coordinate (quintic Hermite, :mod:`.resample`);
- the platform's planar twist in its own frame (what a base controller consumes,
  ``cmd_vel``): forward and lateral speed and yaw rate

      v_x = x' cos(theta) + y' sin(theta),  v_y = -x' sin(theta) + y' cos(theta),
      w_z = theta'   [m/s, m/s, rad/s]

  (for a differential drive ``v_y = 0``: it is the rolling constraint's residual);
- the platform's pose (the world placement of the link that ``theta`` moves, the base
  frame), the planned end-effector pose (forward kinematics of the task frame) and the
  reference pose: ``d(t)`` of the task's reference; for a position task the components
  it does not control (and the orientation) are the end-effector's, as in the viewer.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..exceptions import MmplanError, RunFileError
from ..planner import Planner
from ..robots.wheels import PLATFORM_LINK, ROOT_JOINT
from ..run_folder import TRAJECTORY, load_run_dir
from .resample import Clock, quintic_hermite


@dataclass(frozen=True)
class Samples:
    """A plan at the times of a clock (``K`` samples).

    Attributes:
        q, q_dot, q_ddot: (K, nv) [m or rad, /s, /s^2], every coordinate.
        twist: (K, 3) platform ``(v_x, v_y, w_z)`` in its own frame [m/s, m/s, rad/s].
        base_pose: (K, 4, 4) world placement of the base frame.
        ee_pose: (K, 4, 4) world placement of the task frame (planned).
        reference_pose: (K, 4, 4) the reference pose (module docstring).
    """

    q: np.ndarray
    q_dot: np.ndarray
    q_ddot: np.ndarray
    twist: np.ndarray
    base_pose: np.ndarray
    ee_pose: np.ndarray
    reference_pose: np.ndarray


@dataclass(frozen=True)
class SavedPlan:
    """A run folder read back.

    Attributes:
        directory: The run folder.
        name: The run's name (task file ``name``, else the folder's).
        planner: The :class:`mmplan.planner.Planner` rebuilt from its config.
        t: (N,) sample times [s]; q, q_dot, q_ddot: (N, nv) from ``trajectory.csv``.
        coordinate_names: The ``nv`` coordinates (URDF joint names).
        arm_indices: Arm coordinates ``q_r``.
        planar_indices: Indices of ``(x, y, theta)`` of the platform.
        base_frame: Name of the link ``theta`` moves (the platform's frame; the URDF's
            root link on a ``planar_root`` robot, :func:`child_link`).
        task_frame: Name of the task (end-effector) frame.
    """

    directory: Path
    name: str
    planner: Planner
    t: np.ndarray
    q: np.ndarray
    q_dot: np.ndarray
    q_ddot: np.ndarray
    coordinate_names: tuple[str, ...]
    arm_indices: np.ndarray
    planar_indices: tuple[int, int, int]
    base_frame: str
    task_frame: str

    @property
    def t_end(self) -> float:
        """Time of the last sample [s]."""
        return float(self.t[-1])

    def sample(self, clock: Clock) -> Samples:
        """Everything an export writes, at ``clock.times`` (see the module docstring)."""
        q, v, a = quintic_hermite(self.t, self.q, self.q_dot, self.q_ddot, clock.times)
        ix, iy, ith = self.planar_indices
        c, s = np.cos(q[:, ith]), np.sin(q[:, ith])
        twist = np.stack(
            [v[:, ix] * c + v[:, iy] * s, -v[:, ix] * s + v[:, iy] * c, v[:, ith]], axis=1
        )
        model = self.planner.model
        task = self.planner.task
        pmodel, pdata = model.model, model.model.createData()
        base_id = pmodel.getFrameId(self.base_frame)
        ee_id = pmodel.getFrameId(self.task_frame)
        K = len(clock.times)
        base = np.empty((K, 4, 4))
        ee = np.empty((K, 4, 4))
        ref = np.empty((K, 4, 4))
        for k in range(K):
            pin.framesForwardKinematics(pmodel, pdata, model.to_pinocchio(q[k]))
            base[k] = pdata.oMf[base_id].homogeneous
            ee[k] = pdata.oMf[ee_id].homogeneous
            ref[k] = task.reference_transform(float(clock.times[k]), ee[k])
        for name, values in (("q", q), ("q_dot", v), ("q_ddot", a), ("ee pose", ee)):
            if not np.all(np.isfinite(values)):
                raise MmplanError(f"{self.directory}: resampled {name} is not finite")
        return Samples(q, v, a, twist, base, ee, ref)


def load_plan(directory: str | os.PathLike[str]) -> SavedPlan:
    """Read a run folder for export (RunFileError / ConfigError name the file at fault)."""
    directory = Path(directory)
    saved = load_run_dir(directory)
    csv = directory / TRAJECTORY
    if len(saved.table) == 0:
        raise RunFileError(csv, "holds no samples to export")
    planner = saved.planner
    model = planner.model
    q, q_dot, q_ddot = saved.motion()
    t = saved.table[:, 0]
    if len(t) > 1 and np.any(np.diff(t) <= 0):
        raise RunFileError(csv, "sample times do not increase")
    cfg = saved.loaded.config.platform
    planar = tuple(model.index(getattr(cfg, axis)) for axis in ("x", "y", "theta"))
    return SavedPlan(
        directory=directory,
        name=saved.loaded.config.name or directory.name,
        planner=planner,
        t=t,
        q=q,
        q_dot=q_dot,
        q_ddot=q_ddot,
        coordinate_names=tuple(model.coordinate_names),
        arm_indices=np.asarray(planner.generator.arm_indices, dtype=int),
        planar_indices=(planar[0], planar[1], planar[2]),
        base_frame=child_link(model, cfg.theta),
        task_frame=model.model.frames[planner.task.frame_id].name,
    )


def child_link(model, joint: str) -> str:
    """The link that joint ``joint`` moves (the first body frame after it in Pinocchio).
    On a ``planar_root`` robot that is mmplan's own ``platform_link``, which the robot's
    URDF (and so its ``robot_state_publisher``) lacks: then the URDF's root link, fixed
    below it (TIAGo's ``base_footprint``), whose own pose the export then publishes."""
    pmodel = model.model
    joint_id = pmodel.getJointId(joint)
    bodies = [
        f for f in pmodel.frames if f.type == pin.FrameType.BODY and f.parentJoint == joint_id
    ]
    if not bodies:
        raise MmplanError(f"{model.urdf_path}: joint '{joint}' moves no link")
    if bodies[0].name == PLATFORM_LINK and pmodel.existFrame(ROOT_JOINT):
        root = pmodel.getFrameId(ROOT_JOINT)
        for frame in bodies:
            if frame.parentFrame == root:
                return str(frame.name)
    return str(bodies[0].name)
