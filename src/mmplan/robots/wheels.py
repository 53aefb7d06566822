"""Whole mobile manipulators from URDF: wheel detection and the planar root.

A URDF of a whole mobile manipulator (TIAGo...) describes its wheels as joints but has no
planar coordinates. :func:`add_planar_root` adds ``x_c, y_c, theta`` at its root, so that
the differential-drive plugin applies: ``world -x_c-> x_link -y_c-> y_link -theta->
platform_link -(fixed)-> <root>``, with ``platform_link`` on the floor under the wheel
axle's midpoint, x forward, z up.

Wheels are detected as continuous joints whose child link carries a cylinder about the
joint axis (visual or collision, as :mod:`mmplan.platforms.wheel_geometry` reads them);
right and left are told apart by the side (y < 0 is right) in the platform frame.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yourdfpy

from ..exceptions import PlatformError, RobotLoadError
from ..output import write_atomic
from ..platforms.wheel_geometry import wheel_cylinder_radius
from .base import planar_root, transform
from .locks import lock_joints
from .sources import load_urdf, read_source, root_link
from .urdf_write import format_number, write_urdf

PLANAR_JOINTS = ("x_c", "y_c", "theta")
PLATFORM_LINK = "platform_link"
ROOT_JOINT = "platform_root_joint"


@dataclass(frozen=True)
class DetectedWheels:
    """Two wheels found in a URDF.

    Attributes:
        right, left: Wheel joint names (right: y < 0 in the platform frame).
        radius: Common cylinder radius ``r`` [m].
        half_axle: Half the distance between the wheel centres ``a`` [m].
        midpoint: Axle midpoint in the platform (or root) link, (3,) [m].
        axes: Each wheel's joint axis in that link, (2, 3) (right, left).
        candidates: Every continuous joint carrying a cylinder about its axis.
    """

    right: str
    left: str
    radius: float
    half_axle: float
    midpoint: np.ndarray
    axes: np.ndarray
    candidates: tuple[str, ...]
    sides: tuple[tuple[str, ...], tuple[str, ...]] | None = None

    @property
    def joints(self) -> tuple[str, str]:
        """``(right, left)``, the order of ``platform.wheels``."""
        return (self.right, self.left)

    @property
    def all_joints(self) -> tuple[str, ...]:
        """Every wheel, the order of :attr:`axes`: ``(right, left)``, or a skid-steer
        base's right side then its left (:attr:`sides`)."""
        return self.joints if self.sides is None else (*self.sides[0], *self.sides[1])


def _robot_of(urdf) -> yourdfpy.Robot:
    if isinstance(urdf, yourdfpy.Robot):
        return urdf
    if isinstance(urdf, yourdfpy.URDF):
        return urdf.robot
    return load_urdf(Path(urdf)).robot


def neutral_transform(robot: yourdfpy.Robot, frame_link: str, joint_name: str) -> np.ndarray:
    """Transform of joint ``joint_name``'s frame in link ``frame_link`` with every joint at
    zero (``frame_link`` an ancestor of the joint), (4, 4)."""
    by_child = {j.child: j for j in robot.joints}
    joints = {j.name: j for j in robot.joints}
    joint = joints[joint_name]
    T = joint.origin if joint.origin is not None else np.eye(4)
    link = joint.parent
    while link != frame_link:
        if link not in by_child:
            raise RobotLoadError(f"joint '{joint_name}' does not hang below link '{frame_link}'")
        up = by_child[link]
        T = (up.origin if up.origin is not None else np.eye(4)) @ T
        link = up.parent
    return T


def detect_wheels(
    urdf, exclude: Iterable[str] = PLANAR_JOINTS, frame_link: str | None = None
) -> DetectedWheels:
    """Find the two wheels of a differential drive in a URDF (path, URDF or Robot), or
    the wheels of a skid-steer base grouped by side (:attr:`DetectedWheels.sides`).

    Args:
        urdf: The description.
        exclude: Joints never taken as wheels (the planar coordinates: ``theta``'s child
            link may carry a cylinder about z).
        frame_link: Platform link in which sides are read; default the child of ``theta``
            if the URDF has one, else the root link.

    Raises:
        PlatformError: fewer than two candidates, more that do not group by side, or
            radii that differ; the message
            lists the continuous joints seen.
    """
    robot = _robot_of(urdf)
    excluded = set(exclude)
    joints = {j.name: j for j in robot.joints}
    if frame_link is None:
        theta = joints.get("theta")
        frame_link = theta.child if theta is not None else root_link(robot, robot.name)
    wrapper = _Wrapper(robot)
    continuous = [j.name for j in robot.joints if j.type == "continuous" and j.name not in excluded]
    found = []
    for name in continuous:
        radius = wheel_cylinder_radius(wrapper, name)
        if radius is not None:
            found.append((name, radius))
    if len(found) > 2:
        sides = _by_side(robot, frame_link, found, joints)
        if sides is not None:
            return sides
    if len(found) != 2:
        raise PlatformError(
            f"wheel detection in '{robot.name}': expected 2 continuous joints whose child link "
            f"carries a cylinder about the joint axis, found {[n for n, _ in found]} "
            f"(continuous joints: {continuous}); name them (right, left) in platform.wheels "
            "(mmplan mount --planar-root: --wheels RIGHT LEFT)"
        )
    (n1, r1), (n2, r2) = found
    if abs(r1 - r2) > 1e-4:
        raise PlatformError(f"wheels '{n1}' and '{n2}' have different radii {r1:g}, {r2:g} m")
    T1, T2 = (neutral_transform(robot, frame_link, n) for n in (n1, n2))
    axes = []
    for joint, T in ((joints[n1], T1), (joints[n2], T2)):
        axis = np.asarray(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=float)
        axes.append(T[:3, :3] @ (axis / np.linalg.norm(axis)))
    c1, c2 = T1[:3, 3], T2[:3, 3]
    if c1[1] > c2[1]:
        (n1, c1, a1), (n2, c2, a2) = (n2, c2, axes[1]), (n1, c1, axes[0])
    else:
        a1, a2 = axes
    return DetectedWheels(
        n1,
        n2,
        float(r1),
        0.5 * float(np.linalg.norm(c2 - c1)),
        0.5 * (c1 + c2),
        np.array([a1, a2]),
        tuple(n for n, _ in found),
    )


def _by_side(robot, frame_link, found, joints) -> DetectedWheels | None:
    """The wheels of a skid-steer base grouped by the sign of their centre's y in
    ``frame_link`` (None when a side is empty or a wheel is on the centre line, or the
    radii differ); the midpoint is the centroid of the wheel centres."""
    radii = [r for _, r in found]
    if max(radii) - min(radii) > 1e-4:
        return None
    placed = []
    for name, _ in found:
        T = neutral_transform(robot, frame_link, name)
        joint = joints[name]
        axis = np.asarray(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=float)
        placed.append((name, T[:3, 3], T[:3, :3] @ (axis / np.linalg.norm(axis))))
    right = [p for p in placed if p[1][1] < -1e-4]
    left = [p for p in placed if p[1][1] > 1e-4]
    if not right or not left or len(right) + len(left) != len(placed):
        return None
    ordered = right + left
    centres = np.array([p[1] for p in ordered])
    half = 0.5 * float(np.mean([p[1][1] for p in left]) - np.mean([p[1][1] for p in right]))
    return DetectedWheels(
        right[0][0],
        left[0][0],
        float(radii[0]),
        half,
        centres.mean(axis=0),
        np.array([p[2] for p in ordered]),
        tuple(n for n, _ in found),
        (tuple(p[0] for p in right), tuple(p[0] for p in left)),
    )


class _Wrapper:
    """Just enough of yourdfpy.URDF (joint_map, link_map) for wheel_cylinder_radius."""

    def __init__(self, robot: yourdfpy.Robot):
        self.joint_map = {j.name: j for j in robot.joints}
        self.link_map = {link.name: link for link in robot.links}


def add_planar_root(
    urdf_path: str | os.PathLike[str],
    locked_joints: Mapping[str, float] | None = None,
    wheels: tuple[str, str] | None = None,
    output: str | os.PathLike[str] | None = None,
    label: str | None = None,
    package_dirs: Sequence[str | os.PathLike[str]] = (),
) -> str:
    """URDF text of a whole mobile manipulator with ``x_c, y_c, theta`` added at the root
    (:func:`plant_planar_root`); locked joints become fixed (:func:`lock_joints`), mesh
    names are resolved (:mod:`mmplan.robots.sources`).

    Raises:
        RobotLoadError: the URDF does not exist / load, or already has the planar joints.
        PlatformError: wheels not found, not continuous, or not coaxial along y.
    """
    path = Path(urdf_path)
    robot = read_source(path, package_dirs)
    label = label or path.name
    check_no_planar_names(robot, str(path))
    locked_values = lock_joints(robot, dict(locked_joints or {}), label)
    detected, backward = plant_planar_root(robot, str(path), wheels)
    header = "\n".join(
        [
            "",
            f"  {robot.name}: {label} with planar coordinates added by mmplan.robots.add_planar_root.",  # noqa: E501
            *planar_lines(detected, backward, locked_values),
            "",
        ]
    )
    text = write_urdf(robot, header)
    if output is not None:
        write_atomic(Path(output), text)
    return text


def check_no_planar_names(robot: yourdfpy.Robot, where: str) -> None:
    """RobotLoadError when ``robot`` already has a link or joint the planar root adds."""
    names = {j.name for j in robot.joints} | {link.name for link in robot.links}
    taken = set(PLANAR_JOINTS) | {"world", "x_link", "y_link", PLATFORM_LINK, ROOT_JOINT}
    if names & taken:
        raise RobotLoadError(
            f"{where}: already has {sorted(names & taken)}; give it as "
            "robot.urdf without planar_root"
        )


def named_wheels(
    robot: yourdfpy.Robot, wheels: tuple[str, str], root: str, where: str
) -> DetectedWheels:
    """The wheels ``(right, left)`` named by the user, checked; PlatformError names a
    wheel that is no joint, not continuous, or on the wrong side."""
    joints = {j.name: j for j in robot.joints}
    for name in wheels:
        if name not in joints:
            movable = [j.name for j in robot.joints if j.type != "fixed"]
            raise PlatformError(
                f"wheel joint '{name}' is not a joint of {where}; "
                f"movable joints: {', '.join(movable)}"
            )
        if joints[name].type != "continuous":
            raise PlatformError(
                f"wheel joint '{name}' is a {joints[name].type} joint in "
                f"{where}, not a continuous joint"
            )
    detected = detect_wheels(robot, exclude=set(joints) - set(wheels), frame_link=root)
    if detected.joints != tuple(wheels):
        raise PlatformError(
            f"platform.wheels {list(wheels)} must be (right, left); the "
            f"right wheel (y < 0) is '{detected.right}'"
        )
    return detected


def plant_planar_root(
    robot: yourdfpy.Robot,
    where: str,
    wheels: tuple[str, str] | None = None,
    exclude: Iterable[str] = (),
) -> tuple[DetectedWheels, list[str]]:
    """Add, in place, ``world -x_c-> x_link -y_c-> y_link -theta-> platform_link
    -(fixed)-> <root>`` with ``platform_link`` on the floor under the axle midpoint; returns
    the wheels (named, or detected among the continuous joints not in ``exclude``) and
    those whose axis points along -y.

    The wheels must be coaxial along the root's y axis. Their joints are kept as the URDF
    writes them: a wheel whose axis points along -y (a positive angle rolls backward)
    keeps its axis, so its angle and rate in a run are in the URDF's convention; the
    differential-drive plugin reads the sign
    (:func:`mmplan.platforms.wheel_geometry.wheel_axis_signs`).
    """
    root = root_link(robot, where)
    if wheels is None:
        detected = detect_wheels(robot, (*PLANAR_JOINTS, *exclude), frame_link=root)
    else:
        detected = named_wheels(robot, wheels, root, where)
    backward = []
    for name, axis in zip(detected.all_joints, detected.axes, strict=True):
        if abs(abs(axis[1]) - 1.0) > 1e-6:
            raise PlatformError(
                f"wheel joint '{name}' axis {np.round(axis, 6).tolist()} is not "
                f"along the y axis of root link '{root}'"
            )
        if axis[1] < 0:
            backward.append(name)
    mid = detected.midpoint
    floor = mid[2] - detected.radius
    root_links, root_joints = planar_root(PLATFORM_LINK)
    tiny = root_links[1].inertial
    robot.links = [*root_links, yourdfpy.Link(name=PLATFORM_LINK, inertial=tiny)] + robot.links
    robot.joints = [
        *root_joints,
        yourdfpy.Joint(
            name=ROOT_JOINT,
            type="fixed",
            parent=PLATFORM_LINK,
            child=root,
            origin=transform((-mid[0], -mid[1], -floor)),
        ),
    ] + robot.joints
    return detected, backward


def planar_lines(
    detected: DetectedWheels, backward: Sequence[str], locked: Mapping[str, float]
) -> list[str]:
    """Header lines of a planar root: the coordinates, the wheels and the locked joints."""
    flipped = (
        f"; axes along -y (kept: positive angles roll backward): {', '.join(backward)}"
        if backward
        else ""
    )
    locks = ", ".join(f"{k} = {format_number(v)}" for k, v in sorted(locked.items()))
    return [
        "  x_c, y_c [m], theta [rad]: pose of platform_link (floor, under the axle midpoint).",
        f"  Wheels (right, left): {detected.right}, {detected.left}; "
        f"r = {format_number(detected.radius)} m, a = {format_number(detected.half_axle)} m"
        f"{flipped}.",
        f"  Locked joints: {locks or 'none'}.",
    ]
