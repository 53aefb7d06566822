"""Mount a URDF arm on a differential-drive base: one composed, reproducible URDF.

The composed robot is the base of :mod:`mmplan.robots.base` with the arm's root link
attached to ``base_link`` by the fixed joint ``platform_arm_mount`` at the mount pose
``T = [Rz(yaw) Ry(pitch) Rx(roll), xyz]``. Its coordinates, in Pinocchio's order, are
``x_c, y_c, theta, phi_1, phi_2`` then the arm's joints (the locked ones removed).

* Locked joints (fingers, grippers) become fixed joints whose origin is
  ``origin * M(value)``, ``M`` the joint's motion at ``value`` [rad or m]; a joint that
  mimics a locked joint is locked at ``multiplier * value + offset``.
* An empty ``world`` root link of the arm (UR5, Z1, xArm7) is dropped and its fixed joint
  folded into the mount; any other arm link or joint whose name the base uses is
  renamed ``<prefix><name>``; a joint named like a link (Z1's ``gripperStator``) is
  renamed ``<name>_joint`` so that every frame name is unambiguous.
* Mesh names ``package://...`` are kept (resolve them with
  :func:`mmplan.robots.library.package_dirs`); relative mesh paths are made absolute.
* Same inputs give the same bytes: numbers are written with 12 significant digits and
  the header names the arm by its catalogue name or file name, never a machine path.
"""

from __future__ import annotations

import copy
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yourdfpy
from lxml import etree

from ..exceptions import JointNotFound, MmplanError, RobotLoadError
from ..model import load_pinocchio_model
from ..output import write_atomic
from ..platforms.wheel_geometry import load_urdf_description
from .base import BASE_JOINTS, BASE_LINKS, BASE_MATERIALS, BaseDescription, base_robot, transform
from .library import arm_spec, example_robot_urdf, is_catalogue_name

#: Name of the fixed joint base_link -> arm root. urdfdom (hence Pinocchio) orders the
#: children of a link by joint name, so this name must sort after ``phi_2`` for the wheels
#: to come before the arm in ``q``; :func:`mount_arm` checks the order. The arm's own
#: joints keep Pinocchio's depth-first order, whatever order the arm's URDF declares them
#: in (example-robot-data's so101 and baxter declare them leaf-first).
MOUNT_JOINT = "platform_arm_mount"


class MountError(MmplanError):
    """A mount pose or locked-joint posture that cannot be used (names the item)."""


class CompositionError(MountError):
    """An arm whose composed URDF does not load or order as expected (a fault of the arm's
    URDF, not of the mount pose: task files report it under ``robot.arm``)."""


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
            return cls((float(T[0, 3]), float(T[1, 3]), float(T[2, 3])), _rpy_of(R))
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


def _rpy_of(R: np.ndarray) -> tuple[float, float, float]:
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if abs(math.cos(pitch)) < 1e-12:  # gimbal lock: put everything into yaw
        return (0.0, pitch, math.atan2(-R[0, 1], R[1, 1]))
    return (math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0]))


@dataclass(frozen=True)
class ArmSource:
    """Where an arm comes from: its URDF file and the name written into the header."""

    path: Path
    label: str
    default_locked: dict[str, float]
    ee_frame: str | None


def resolve_arm(arm: str | os.PathLike[str], relative_to: Path | None = None) -> ArmSource:
    """A catalogue name (``panda``) or a URDF path (relative to ``relative_to``)."""
    text = os.fspath(arm)
    if is_catalogue_name(text) and not (relative_to or Path.cwd()).joinpath(text).is_file():
        spec = arm_spec(text)
        return ArmSource(
            example_robot_urdf(spec.urdf),
            f"example-robot-data:{spec.name}",
            dict(spec.locked),
            spec.ee_frame,
        )
    path = Path(os.path.expanduser(text))
    if not path.is_absolute() and relative_to is not None:
        path = relative_to / path
    if not path.is_file():
        raise RobotLoadError(f"{path}: arm URDF file does not exist")
    return ArmSource(path.resolve(), path.name, {}, None)


def load_urdf(path: Path) -> yourdfpy.URDF:
    """Parse a URDF's structure with yourdfpy (no meshes) after checking that Pinocchio
    loads it (yourdfpy recovers from malformed XML); RobotLoadError names the file."""
    load_pinocchio_model(str(path))
    return load_urdf_description(str(path), filename_handler=_keep_filename)


def root_link(robot: yourdfpy.Robot, where: str) -> str:
    """The one link that is no joint's child; RobotLoadError when there is not exactly one."""
    children = {j.child for j in robot.joints}
    roots = [link.name for link in robot.links if link.name not in children]
    if len(roots) != 1:
        raise RobotLoadError(f"{where}: URDF must have exactly one root link, found {roots}")
    return roots[0]


# ----------------------------------------------------------------------------- locking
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
        raise MountError(f"joint '{joint.name}' of type {joint.type} cannot be locked")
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
                f"[{limit.lower:g}, {limit.upper:g}]"
            )
        origin = joint.origin if joint.origin is not None else np.eye(4)
        joint.origin = origin @ joint_motion(joint, value)
        joint.type, joint.axis, joint.limit, joint.mimic = "fixed", None, None, None
        joint.dynamics = joint.calibration = joint.safety_controller = None
    return values


# ----------------------------------------------------------------------------- writing
def _num(value: float) -> str:
    value = float(value)
    if abs(value) < 1e-14:
        return "0"
    text = f"{value:.12g}"
    return "0" if text == "-0" else text


class _Writer(yourdfpy.URDF):
    """yourdfpy's writer with numbers rounded to 12 significant digits (same bytes for
    the same inputs, no 1e-17 noise from matrix round trips)."""

    def _write_origin(self, xml_parent, origin):
        if origin is None:
            return
        xyz = origin[:3, 3]
        rpy = _rpy_of(origin[:3, :3])
        etree.SubElement(
            xml_parent,
            "origin",
            attrib={"xyz": " ".join(_num(v) for v in xyz), "rpy": " ".join(_num(v) for v in rpy)},
        )


def _keep_filename(fname: str) -> str:
    return fname


def write_urdf(robot: yourdfpy.Robot, header: str = "") -> str:
    """URDF text of a yourdfpy ``Robot`` (pretty-printed, rounded numbers, header comment)."""
    writer = _Writer(
        robot=robot,
        build_scene_graph=False,
        load_meshes=False,
        build_collision_scene_graph=False,
        load_collision_meshes=False,
        filename_handler=_keep_filename,
    )
    root = writer._write_robot(robot)
    for element in root.iter():
        for key in (
            "xyz",
            "size",
            "rgba",
            "scale",
            "ixx",
            "ixy",
            "ixz",
            "iyy",
            "iyz",
            "izz",
            "value",
            "radius",
            "length",
            "lower",
            "upper",
            "effort",
            "velocity",
            "multiplier",
            "offset",
            "damping",
            "friction",
        ):
            text = element.get(key)
            if text is None or key == "xyz" and element.tag == "origin":
                continue
            try:
                element.set(key, " ".join(_num(float(v)) for v in text.split()))
            except ValueError:
                pass
    if header:
        root.insert(0, etree.Comment(header))
    body = etree.tostring(root, pretty_print=True, encoding="unicode")
    return '<?xml version="1.0"?>\n' + body


def _rewrite_meshes(robot: yourdfpy.Robot, arm_dir: Path) -> None:
    for link in robot.links:
        for element in list(link.visuals) + list(link.collisions):
            mesh = element.geometry.mesh if element.geometry is not None else None
            if mesh is None or mesh.filename is None:
                continue
            name = mesh.filename
            if name.startswith("file://"):
                name = name[len("file://") :]
            if "://" not in name and not os.path.isabs(name):
                mesh.filename = str((arm_dir / name).resolve())


def mount_arm(
    base: BaseDescription,
    arm_urdf: str | os.PathLike[str],
    mount_pose=None,
    locked_joints: Mapping[str, float] | None = None,
    name: str | None = None,
    prefix: str = "arm_",
    output: str | os.PathLike[str] | None = None,
    relative_to: Path | None = None,
) -> str:
    """Compose the base and an arm into one URDF; return its text (and write ``output``).

    Args:
        base: The differential-drive base.
        arm_urdf: URDF path, or a catalogue name of :data:`mmplan.robots.ARMS`.
        mount_pose: :class:`MountPose`, ``{xyz, rpy}`` or a 4x4 transform of the arm's
            root in ``base_link``; default :meth:`BaseDescription.default_mount`.
        locked_joints: Joint postures to lock [rad or m]; default the catalogue's gripper
            posture (an explicit mapping replaces it; ``{}`` locks nothing).
        name: Robot name; default ``<arm>_<base.name>``.
        prefix: Prefix for arm names that clash with the base's.
        output: File to write (atomically), optional.
        relative_to: Folder of a relative ``arm_urdf`` (default the working folder).

    Raises:
        RobotLoadError: the arm does not exist or does not parse.
        MountError: an invalid mount pose or locked posture.
        JointNotFound: a locked joint that the arm does not have.
    """
    source = resolve_arm(arm_urdf, relative_to)
    # another base (mmplan.robots.wheeled_bases) brings its own parts and header lines
    base_joints = getattr(base, "joints", BASE_JOINTS)
    base_links = getattr(base, "links", BASE_LINKS)
    pose = MountPose.parse(mount_pose if mount_pose is not None else base.default_mount())
    arm = copy.deepcopy(load_urdf(source.path).robot)
    where = f"arm {source.label}"
    if not arm.links:
        raise RobotLoadError(f"{source.path}: URDF has no links")
    locked = dict(source.default_locked if locked_joints is None else locked_joints)
    locked_values = lock_joints(arm, locked, where)
    root = root_link(arm, str(source.path))
    mount = pose.matrix()

    # Drop an empty 'world' root with a single fixed joint: fold that joint into the mount.
    root_obj = next(link for link in arm.links if link.name == root)
    out_of_root = [j for j in arm.joints if j.parent == root]
    empty = root_obj.inertial is None and not root_obj.visuals and not root_obj.collisions
    if root == "world" and empty and len(out_of_root) == 1 and out_of_root[0].type == "fixed":
        joint = out_of_root[0]
        mount = mount @ (joint.origin if joint.origin is not None else np.eye(4))
        arm.links = [link for link in arm.links if link.name != root]
        arm.joints = [j for j in arm.joints if j is not joint]
        root = joint.child

    link_names = {link.name: link.name for link in arm.links}
    for old in link_names:
        if old in base_links:
            link_names[old] = prefix + old
    joint_names = {j.name: j.name for j in arm.joints}
    for old in joint_names:
        if old in base_joints or old == MOUNT_JOINT:
            joint_names[old] = prefix + old
        elif old in link_names:  # Z1's fixed joint 'gripperStator' -> link 'gripperStator'
            joint_names[old] = f"{old}_joint"
    taken = set(base_links) | set(base_joints) | {MOUNT_JOINT}
    clashes = [n for n in list(link_names.values()) + list(joint_names.values()) if n in taken]
    if clashes:
        raise MountError(
            f"{where}: names {clashes} clash with the base even with prefix '{prefix}'"
        )
    for link in arm.links:
        link.name = link_names[link.name]
    for joint in arm.joints:
        joint.name = joint_names[joint.name]
        joint.parent, joint.child = link_names[joint.parent], link_names[joint.child]
        if joint.mimic is not None:
            joint.mimic.joint = joint_names.get(joint.mimic.joint, joint.mimic.joint)
    root = link_names[root]
    _rewrite_meshes(arm, source.path.parent)

    composed = base.robot() if hasattr(base, "robot") else base_robot(base)
    composed.name = name or f"{Path(source.label.split(':')[-1]).stem}_{base.name}"
    composed.links += arm.links
    composed.joints.append(
        yourdfpy.Joint(name=MOUNT_JOINT, type="fixed", parent="base_link", child=root, origin=mount)
    )
    composed.joints += arm.joints
    own = {m.name for m in composed.materials}
    composed.materials += [
        m for m in arm.materials if m.name not in own and m.name not in BASE_MATERIALS
    ]

    declared = [j.name for j in arm.joints if j.type != "fixed"]
    arm_joints = check_coordinate_order(write_urdf(composed), base_joints, declared, where)
    header = "\n".join(
        [
            "",
            f"  {composed.name}: {where} mounted on a differential-drive base "
            "by mmplan.robots.mount_arm.",
            "  Generalised coordinates, in Pinocchio's order:",
            "    x_c, y_c [m]   planar position of the axle midpoint (prismatic joints from the world)",  # noqa: E501
            "    theta [rad]    platform heading (continuous joint about z)",
            "    phi_1 [rad]    right wheel angle (y = -a), positive = rolling forward",
            "    phi_2 [rad]    left wheel angle  (y = +a), positive = rolling forward",
            f"    arm [rad/m]    {', '.join(arm_joints)}",
            f"  Base: r = {_num(base.wheel_radius)} m, a = {_num(base.half_axle)} m, body "
            f"{' x '.join(_num(v) for v in base.body_size)} m at x = {_num(base.body_offset)} m.",
            f"  Mount ({MOUNT_JOINT}): xyz = {' '.join(_num(v) for v in pose.xyz)}, "
            f"rpy = {' '.join(_num(v) for v in pose.rpy)}.",
            "  Locked joints: "
            + (", ".join(f"{k} = {_num(v)}" for k, v in sorted(locked_values.items())) or "none")
            + ".",
            "  Meshes: package://example-robot-data/... resolve against mmplan.robots.package_dirs().",  # noqa: E501
            "",
        ]
    )
    if hasattr(base, "header"):  # another base (mmplan.robots.wheeled_bases) says its own
        header = base.header(composed.name, where, arm_joints, pose, locked_values)
    text = write_urdf(composed, header.replace("--", "- -"))
    if output is not None:
        write_atomic(Path(output), text)
    return text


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
    import warnings

    import pinocchio as pin

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            model = pin.buildModelFromXML(urdf_text)
    except Exception as exc:
        raise CompositionError(
            f"{where}: composed URDF does not load in Pinocchio: {exc}"
        ) from None
    names = [model.names[j] for j in range(1, model.njoints) if model.joints[j].nv > 0]
    head, tail = names[: len(first)], names[len(first) :]
    if head != list(first) or sorted(tail) != sorted(rest):
        raise CompositionError(
            f"{where}: Pinocchio orders the coordinates {names}; expected {list(first)} "
            f"first, then the arm's joints {sorted(rest)}"
        )
    return tail
