"""An arm mounted on the user's own base URDF (``mmplan mount ARM --on BASE.urdf --at
LINK``): the same pass as :mod:`mmplan.robots.pipeline`, with the base read from a file.

1. Read both sources (:func:`mmplan.robots.sources.read_source`: each one's mesh names
   resolved relative to its own file, ``package://`` names kept where they resolve).
2. Compose: the arm (locked, an empty ``world`` root folded, :func:`mmplan.robots.mount.
   read_arm`) hangs from ``LINK`` by the fixed joint ``platform_arm_mount`` at
   ``T = [Rz(yaw) Ry(pitch) Rx(roll), xyz]``; arm link or joint names that the base uses
   are refused, naming them, or prefixed; materials of the same name are merged when
   they are the same (colour and texture) and the arm's renamed when they differ.
3. The base's two wheels are detected (or named) among its continuous joints and the
   planar root ``x_c, y_c, theta`` added (:func:`mmplan.robots.wheels.plant_planar_root`),
   so the result runs as a ``differential_drive`` robot as is.
4. Written once, and checked to load in Pinocchio.

Inertias, limits and every other element of both sources are kept as they are.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import yourdfpy

from ..exceptions import MountError, RobotLoadError, did_you_mean
from ..output import write_atomic
from .base import MOUNT_JOINT
from .mount import MountPose, attach_arm, load_check, read_arm, rename_arm
from .sources import read_source, resolve_arm
from .urdf_write import format_numbers, write_urdf
from .wheels import (
    PLANAR_JOINTS,
    PLATFORM_LINK,
    ROOT_JOINT,
    check_no_planar_names,
    planar_lines,
    plant_planar_root,
)


def mount_on_urdf(
    base_urdf: str | os.PathLike[str],
    link: str | None,
    arm: str | os.PathLike[str],
    xyz: Sequence[float] = (0.0, 0.0, 0.0),
    rpy: Sequence[float] = (0.0, 0.0, 0.0),
    prefix: str | None = None,
    locked_joints: Mapping[str, float] | None = None,
    wheels: tuple[str, str] | None = None,
    name: str | None = None,
    package_dirs: Sequence[str | os.PathLike[str]] = (),
    relative_to: Path | None = None,
    output: str | os.PathLike[str] | None = None,
) -> str:
    """URDF text of ``arm`` mounted on the base URDF ``base_urdf`` (module docstring).

    Args:
        base_urdf: The base's URDF file (relative to ``relative_to``, default the working
            folder); it has two wheels and no planar joints.
        link: Base link the arm hangs from; default the base's root link.
        arm: Arm URDF path (relative to ``relative_to``) or catalogue name.
        xyz, rpy: Pose of the arm's root in ``link`` [m], [rad].
        prefix: Prefix of the arm's names that the base uses (None: refuse them).
        locked_joints: Arm joints to lock [rad or m]; default the catalogue's gripper.
        wheels: The base's (right, left) wheel joints; default detected.
        name: Robot name; default ``<arm>_<base robot name>``.
        package_dirs: Extra folders for ``package://NAME/...`` mesh names.
        output: File to write (atomically), optional.

    Raises:
        RobotLoadError: a source that does not exist or load, or already has planar joints.
        MountError: an unknown link, clashing names, an invalid pose or posture.
        PlatformError: the base's wheels not found or not coaxial.
        CompositionError: the composed URDF does not load in Pinocchio.
    """
    folder = relative_to or Path.cwd()
    base_path = folder / Path(os.path.expanduser(os.fspath(base_urdf)))
    if not base_path.is_file():
        raise RobotLoadError(f"{base_path}: base URDF file does not exist")
    robot = read_source(base_path, package_dirs)
    check_no_planar_names(robot, str(base_path))
    links = [item.name for item in robot.links]
    link = link or _root(robot)
    if link not in links:
        raise MountError(
            f"{base_path}: no link '{link}' to mount the arm on{did_you_mean(link, links)}; "
            f"links: {', '.join(links)}",
            key="robot.base",
        )
    source = resolve_arm(arm, relative_to)
    pose = MountPose.parse({"xyz": xyz, "rpy": rpy})
    parts = read_arm(source, locked_joints, package_dirs)
    taken_links = [*links, "world", "x_link", "y_link", PLATFORM_LINK]
    taken_joints = [j.name for j in robot.joints] + [*PLANAR_JOINTS, MOUNT_JOINT, ROOT_JOINT]
    rename_arm(parts, taken_links, taken_joints, prefix)
    merge_materials(robot, parts.robot, prefix or "arm_")
    robot.name = name or f"{Path(source.label.split(':')[-1]).stem}_{robot.name}"
    attach_arm(robot, parts, link, pose)
    arm_joints = [j.name for j in parts.robot.joints if j.type != "fixed"]
    detected, backward = plant_planar_root(robot, str(base_path), wheels, exclude=arm_joints)
    lines = planar_lines(detected, backward, parts.locked)
    header = _header(robot.name, parts.where, base_path.name, link, pose, lines, arm_joints)
    text = write_urdf(robot, header)
    load_check(text, f"{parts.where} on {base_path}")
    if output is not None:
        write_atomic(Path(output), text)
    return text


def _header(name, where, base, link, pose, planar, arm_joints) -> str:
    """Header comment of the composed URDF (no machine path: the base by file name)."""
    return "\n".join(
        [
            "",
            f"  {name}: {where} mounted on {base} at link '{link}' by mmplan.robots.mount_on_urdf.",
            f"  Mount ({MOUNT_JOINT}): xyz = {format_numbers(pose.xyz)}, "
            f"rpy = {format_numbers(pose.rpy)}.",
            *planar,
            f"  Arm joints: {', '.join(arm_joints)}.",
            "  Meshes: package://example-robot-data/... resolve against mmplan.robots.package_dirs().",  # noqa: E501
            "",
        ]
    )


def _root(robot: yourdfpy.Robot) -> str:
    children = {j.child for j in robot.joints}
    return next(item.name for item in robot.links if item.name not in children)


def _signature(material: yourdfpy.Material) -> tuple:
    rgba = None if material.color is None else tuple(np.round(material.color.rgba, 9))
    texture = None if material.texture is None else material.texture.filename
    return (rgba, texture)


def _materials(robot: yourdfpy.Robot) -> dict[str, yourdfpy.Material]:
    """Materials of ``robot`` by name: top-level ones, then those defined in visuals."""
    found = {m.name: m for m in robot.materials}
    for item in robot.links:
        for visual in item.visuals:
            material = visual.material
            if material is not None and material.name and material.name not in found:
                if material.color is not None or material.texture is not None:
                    found[material.name] = material
    return found


def merge_materials(base: yourdfpy.Robot, arm: yourdfpy.Robot, prefix: str) -> dict[str, str]:
    """Add the arm's top-level materials to ``base``'s: one of the same name and the same
    colour and texture is merged (dropped from the arm), one that differs is renamed
    ``<prefix><name>`` (in the arm's visuals too). Returns the renaming."""
    own = _materials(base)
    renamed = {}
    for name, material in _materials(arm).items():
        if name in own and _signature(own[name]) != _signature(material):
            new = prefix + name
            while new in own:
                new = prefix + new
            renamed[name] = new
    for material in arm.materials:
        material.name = renamed.get(material.name, material.name)
    for item in arm.links:
        for visual in item.visuals:
            if visual.material is not None and visual.material.name in renamed:
                visual.material.name = renamed[visual.material.name]
    names = {m.name for m in base.materials}
    base.materials += [m for m in arm.materials if m.name not in names]
    return renamed
