"""Locked joints of a robot under composition: fingers, grippers, a TIAGo's head.

A locked joint becomes a fixed joint whose origin is ``origin * M(value)``, ``M`` the
joint's motion at ``value`` [rad or m] (Rodrigues' formula about the unit axis for a
revolute or continuous joint, a translation along it for a prismatic one); a joint that
mimics a locked joint is locked at ``multiplier * value + offset``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import yourdfpy

from ..exceptions import JointNotFound, MountError

#: Task-file key of an unusable locked posture.
LOCKED_KEY = "robot.locked_joints"


def joint_motion(joint: yourdfpy.Joint, value: float) -> np.ndarray:
    """Transform of a 1-dof joint at ``value`` (after its origin), (4, 4)."""
    axis = np.asarray(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=float)
    axis = axis / np.linalg.norm(axis)
    M = np.eye(4)
    if joint.type in ("revolute", "continuous"):
        K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        M[:3, :3] = np.eye(3) + math.sin(value) * K + (1 - math.cos(value)) * K @ K
    elif joint.type == "prismatic":
        M[:3, 3] = value * axis
    else:
        raise MountError(
            f"joint '{joint.name}' of type {joint.type} cannot be locked", key=LOCKED_KEY
        )
    return M


def lock_joints(robot: yourdfpy.Robot, locked: Mapping[str, float], where: str) -> dict[str, float]:
    """Turn ``locked`` joints (and joints mimicking them) of ``robot`` into fixed joints at
    their posture, in place; returns every locked joint and its value.

    Raises:
        JointNotFound: a locked name that is not a movable joint of the robot.
        MountError: a posture outside the joint's limits.
    """
    joints = {j.name: j for j in robot.joints}
    movable = [j.name for j in robot.joints if j.type != "fixed"]
    values = {}
    for name, value in locked.items():
        if name not in joints or joints[name].type == "fixed":
            raise JointNotFound(name, movable, what="movable joint", where=where)
        values[name] = float(value)
    changed = True
    while changed:  # mimic followers of locked joints, transitively
        changed = False
        for joint in robot.joints:
            if joint.mimic is not None and joint.name not in values and joint.mimic.joint in values:
                mimic = joint.mimic
                multiplier = 1.0 if mimic.multiplier is None else mimic.multiplier
                offset = 0.0 if mimic.offset is None else mimic.offset
                values[joint.name] = multiplier * values[mimic.joint] + offset
                changed = True
    for name, value in values.items():
        joint = joints[name]
        limit = joint.limit
        bounded = (
            joint.type != "continuous"
            and limit is not None
            and limit.lower is not None
            and limit.upper is not None
        )
        if bounded and not (limit.lower - 1e-12 <= value <= limit.upper + 1e-12):
            raise MountError(
                f"locked joint '{name}' of {where}: posture {value:g} outside its limits "
                f"[{limit.lower:g}, {limit.upper:g}]",
                key=LOCKED_KEY,
            )
        origin = joint.origin if joint.origin is not None else np.eye(4)
        joint.origin = origin @ joint_motion(joint, value)
        joint.type, joint.axis, joint.limit, joint.mimic = "fixed", None, None, None
        joint.dynamics = joint.calibration = joint.safety_controller = None
    return values
