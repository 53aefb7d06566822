"""The composing step of robot building: an arm mounted on a base mmplan builds.

The composed robot is the base (a :class:`mmplan.robots.base.WheeledBase`) with the arm's
root link attached to ``base_link`` by the fixed joint :data:`MOUNT_JOINT` at the mount
pose ``T = [Rz(yaw) Ry(pitch) Rx(roll), xyz]``. Its coordinates, in Pinocchio's order,
are the base's (``x_c, y_c, theta, phi_1, phi_2`` for the differential drive) then the
arm's joints (the locked ones removed, :mod:`mmplan.robots.locks`).

* An empty ``world`` root link of the arm (UR5, Z1, xArm7) is dropped and its fixed joint
  folded into the mount; any other arm link or joint whose name the base uses is
  renamed ``<prefix><name>``; a joint named like a link (Z1's ``gripperStator``) is
  renamed ``<name>_joint`` so that every frame name is unambiguous.
* Mesh names are made valid from any folder (:mod:`mmplan.robots.sources`).
* Same inputs give the same bytes (:mod:`mmplan.robots.urdf_write`); the header names
  the arm by its catalogue name or file name, never a machine path.

urdfdom (hence Pinocchio) orders the children of a link by joint name, so the mount
joint's name sorts after the wheels' for the base's coordinates to come first in ``q``;
:func:`mount_arm` checks the order. The arm's own joints keep Pinocchio's depth-first
order, whatever order the arm's URDF declares them in (example-robot-data's so101 and
baxter declare them leaf-first).
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
import yourdfpy

from ..exceptions import CompositionError, MountError, RobotLoadError
from ..output import write_atomic
from .base import MOUNT_JOINT, WheeledBase, transform
from .locks import lock_joints
from .sources import ArmSource, read_source, resolve_arm, root_link
from .urdf_write import rpy_of, write_urdf

__all__ = [
    "MOUNT_JOINT",
    "CompositionError",
    "MountError",
    "MountPose",
    "ArmParts",
    "check_coordinate_order",
    "compose_arm",
    "mount_arm",
    "read_arm",
]


@dataclass(frozen=True)
class MountPose:
    """Pose of the arm's root link in ``base_link``: ``xyz`` [m] and ``rpy`` [rad] (URDF
    convention, fixed axes x, y, z)."""

    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @classmethod
    def parse(cls, value) -> MountPose:
        """From a MountPose, a mapping ``{xyz, rpy}``, a 4x4 transform or ``(xyz, rpy)``;
        MountError names what is wrong."""
        if isinstance(value, MountPose):
            return value
        if isinstance(value, Mapping):
            unknown = set(value) - {"xyz", "rpy"}
            if unknown:
                raise MountError(f"mount has unknown keys {sorted(unknown)}; valid: xyz, rpy")
            if "xyz" not in value:
                raise MountError("mount needs 'xyz'")
            return cls(
                _vector3(value["xyz"], "mount.xyz"),
                _vector3(value.get("rpy", (0.0, 0.0, 0.0)), "mount.rpy"),
            )
        array = np.asarray(value, dtype=object)
        if array.shape == (4, 4):
            T = np.asarray(value, dtype=float)
            R = T[:3, :3]
            if (
                not np.all(np.isfinite(T))
                or np.abs(R.T @ R - np.eye(3)).max() > 1e-9
                or np.linalg.det(R) < 0
                or np.abs(T[3] - (0, 0, 0, 1)).max() > 1e-12
            ):
                raise MountError(
                    "mount transform is not a rigid transform (rotation not orthonormal)"
                )
            return cls((float(T[0, 3]), float(T[1, 3]), float(T[2, 3])), rpy_of(R))
        if isinstance(value, Sequence) and not isinstance(value, str) and len(value) == 2:
            return cls(_vector3(value[0], "mount.xyz"), _vector3(value[1], "mount.rpy"))
        raise MountError(f"mount must be {{xyz: [x, y, z], rpy: [r, p, y]}}, got {value!r}")

    def matrix(self) -> np.ndarray:
        """Homogeneous transform, (4, 4)."""
        return transform(self.xyz, self.rpy)


def _vector3(value, name: str) -> tuple[float, float, float]:
    try:
        out = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise MountError(f"{name} must be 3 numbers, got {value!r}") from None
    if len(out) != 3 or not all(math.isfinite(v) for v in out):
        raise MountError(f"{name} must be 3 finite numbers, got {value!r}")
    x, y, z = out
    return (x, y, z)


@dataclass
class ArmParts:
    """An arm read and locked, ready to be attached: its ``robot`` (renamed in place by
    :func:`rename_arm`), its ``root`` link, the ``fold`` transform (4, 4) of a dropped
    ``world`` root, the ``locked`` postures and ``where`` (for messages)."""

    source: ArmSource
    robot: yourdfpy.Robot
    root: str
    fold: np.ndarray
    locked: dict[str, float]
    where: str


def read_arm(
    source: ArmSource,
    locked_joints: Mapping[str, float] | None = None,
    package_dirs: Sequence[str | os.PathLike[str]] = (),
) -> ArmParts:
    """Read an arm (found by :func:`mmplan.robots.sources.resolve_arm`), lock its joints
    (default: the catalogue's gripper posture; ``{}`` locks nothing) and drop an empty
    ``world`` root link whose one fixed joint is folded into :attr:`ArmParts.fold`."""
    robot = read_source(source.path, package_dirs)
    where = f"arm {source.label}"
    if not robot.links:
        raise RobotLoadError(f"{source.path}: URDF has no links")
    locked = dict(source.default_locked if locked_joints is None else locked_joints)
    values = lock_joints(robot, locked, where)
    root = root_link(robot, str(source.path))
    fold = np.eye(4)
    root_obj = next(link for link in robot.links if link.name == root)
    out_of_root = [j for j in robot.joints if j.parent == root]
    empty = root_obj.inertial is None and not root_obj.visuals and not root_obj.collisions
    if root == "world" and empty and len(out_of_root) == 1 and out_of_root[0].type == "fixed":
        joint = out_of_root[0]
        fold = joint.origin if joint.origin is not None else np.eye(4)
        robot.links = [link for link in robot.links if link.name != root]
        robot.joints = [j for j in robot.joints if j is not joint]
        root = joint.child
    return ArmParts(source, robot, root, fold, values, where)


def rename_arm(
    arm: ArmParts, links: Sequence[str], joints: Sequence[str], prefix: str | None
) -> None:
    """Rename, in place, the arm's links named like one of ``links`` and joints named like
    one of ``joints`` to ``<prefix><name>``, and a joint named like an arm link to
    ``<name>_joint``. MountError names the clashing names when ``prefix`` is None or
    leaves a clash."""
    link_names = {link.name: link.name for link in arm.robot.links}
    joint_names = {j.name: j.name for j in arm.robot.joints}
    clashing = [n for n in link_names if n in links] + [n for n in joint_names if n in joints]
    if clashing and prefix is None:
        raise MountError(
            f"{arm.where}: link or joint names {clashing} clash with the base's; rename "
            "them in a URDF or give a prefix (mmplan mount --prefix)",
            key="robot.arm",
        )
    prefix = prefix or ""
    for old in link_names:
        if old in links:
            link_names[old] = prefix + old
    for old in joint_names:
        if old in joints:
            joint_names[old] = prefix + old
        elif old in link_names:  # Z1's fixed joint 'gripperStator' -> link 'gripperStator'
            joint_names[old] = f"{old}_joint"
    taken = set(links) | set(joints)
    clashes = [n for n in list(link_names.values()) + list(joint_names.values()) if n in taken]
    if clashes:
        raise MountError(
            f"{arm.where}: names {clashes} clash with the base even with prefix '{prefix}'"
        )
    for link in arm.robot.links:
        link.name = link_names[link.name]
    for joint in arm.robot.joints:
        joint.name = joint_names[joint.name]
        joint.parent, joint.child = link_names[joint.parent], link_names[joint.child]
        if joint.mimic is not None:
            joint.mimic.joint = joint_names.get(joint.mimic.joint, joint.mimic.joint)
    arm.root = link_names[arm.root]


def attach_arm(composed: yourdfpy.Robot, arm: ArmParts, link: str, pose: MountPose) -> None:
    """Append the arm's links and joints to ``composed``, its root hanging from ``link`` by
    the fixed joint :data:`MOUNT_JOINT` at ``pose`` (then the dropped root's fold)."""
    origin = pose.matrix() @ arm.fold
    composed.links += arm.robot.links
    composed.joints.append(
        yourdfpy.Joint(name=MOUNT_JOINT, type="fixed", parent=link, child=arm.root, origin=origin)
    )
    composed.joints += arm.robot.joints


def compose_arm(
    base: WheeledBase, arm: ArmParts, pose: MountPose, name: str | None, prefix: str
) -> tuple[yourdfpy.Robot, str]:
    """The base and the arm as one ``Robot`` and its header comment: the arm's clashing
    names prefixed (:func:`rename_arm`), the arm's materials added unless the base has
    them, the coordinate order checked (:func:`check_coordinate_order`)."""
    rename_arm(arm, base.links, (*base.joints, MOUNT_JOINT), prefix)
    composed = base.robot()
    composed.name = name or f"{Path(arm.source.label.split(':')[-1]).stem}_{base.name}"
    attach_arm(composed, arm, "base_link", pose)
    own = {m.name for m in composed.materials}
    composed.materials += [
        m for m in arm.robot.materials if m.name not in own and m.name not in base.materials
    ]
    declared = [j.name for j in arm.robot.joints if j.type != "fixed"]
    arm_joints = check_coordinate_order(write_urdf(composed), base.joints, declared, arm.where)
    header = base.header(composed.name, arm.where, arm_joints, (pose.xyz, pose.rpy), arm.locked)
    return composed, header


def mount_arm(
    base: WheeledBase,
    arm_urdf: str | os.PathLike[str],
    mount_pose=None,
    locked_joints: Mapping[str, float] | None = None,
    name: str | None = None,
    prefix: str = "arm_",
    output: str | os.PathLike[str] | None = None,
    relative_to: Path | None = None,
    package_dirs: Sequence[str | os.PathLike[str]] = (),
) -> str:
    """Compose the base and an arm into one URDF; return its text (and write ``output``).

    Args:
        base: The wheeled base (:class:`mmplan.robots.BaseDescription`, or one of
            :data:`mmplan.robots.wheeled_bases.WHEELED_BASES`).
        arm_urdf: URDF path, or a catalogue name of :data:`mmplan.robots.ARMS`.
        mount_pose: :class:`MountPose`, ``{xyz, rpy}`` or a 4x4 transform of the arm's
            root in ``base_link``; default the base's ``default_mount()``.
        locked_joints: Joint postures to lock [rad or m]; default the catalogue's gripper
            posture (an explicit mapping replaces it; ``{}`` locks nothing).
        name: Robot name; default ``<arm>_<base.name>``.
        prefix: Prefix for arm names that clash with the base's.
        output: File to write (atomically), optional.
        relative_to: Folder of a relative ``arm_urdf`` (default the working folder).
        package_dirs: Extra folders for the arm's ``package://`` mesh names.

    Raises:
        RobotLoadError: the arm does not exist or does not parse.
        MountError: an invalid mount pose or locked posture.
        JointNotFound: a locked joint that the arm does not have.
    """
    source = resolve_arm(arm_urdf, relative_to)
    pose = MountPose.parse(mount_pose if mount_pose is not None else base.default_mount())
    arm = read_arm(source, locked_joints, package_dirs)
    composed, header = compose_arm(base, arm, pose, name, prefix)
    text = write_urdf(composed, header)
    if output is not None:
        write_atomic(Path(output), text)
    return text


def load_check(urdf_text: str, where: str) -> pin.Model:
    """The Pinocchio model of ``urdf_text``; CompositionError when it does not load."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return pin.buildModelFromXML(urdf_text)
    except Exception as exc:
        raise CompositionError(
            f"{where}: composed URDF does not load in Pinocchio: {exc}"
        ) from None


def check_coordinate_order(
    urdf_text: str, first: Sequence[str], rest: Sequence[str], where: str
) -> list[str]:
    """Build the Pinocchio model of ``urdf_text``, check that its coordinates are ``first``
    (the base's, in that order) followed by the joints ``rest`` in any order, and return
    those in Pinocchio's order (depth first from the root, children by joint name: not
    necessarily the order in which the URDF declares them).

    Raises:
        CompositionError: the text does not load, or its coordinates are not those.
    """
    model = load_check(urdf_text, where)
    names = [model.names[j] for j in range(1, model.njoints) if model.joints[j].nv > 0]
    head, tail = names[: len(first)], names[len(first) :]
    if head != list(first) or sorted(tail) != sorted(rest):
        raise CompositionError(
            f"{where}: Pinocchio orders the coordinates {names}; expected {list(first)} "
            f"first, then the arm's joints {sorted(rest)}"
        )
    return tail
