"""Robot building as one pass, for a task file's ``robot`` section that needs a URDF
composed by mmplan:

1. read the sources (:mod:`mmplan.robots.sources`: the arm's or the whole robot's URDF,
   their mesh names resolved);
2. compose (:mod:`mmplan.robots.mount`: base, arm, mount pose, :mod:`mmplan.robots.locks`);
3. add the planar root ``x_c, y_c, theta`` when the robot has none
   (:mod:`mmplan.robots.wheels`);
4. write once (:mod:`mmplan.robots.urdf_write`);
5. load in Pinocchio (:mod:`mmplan.robots.loading`, which caches the text).

A robot given as a plain URDF file skips steps 1 to 4 (and never imports yourdfpy).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import NamedTuple

from .base import BaseDescription
from .locks import lock_joints
from .mount import mount_arm
from .sources import read_source, resolve_arm, root_link
from .urdf_base import mount_on_urdf
from .urdf_write import write_urdf
from .wheels import add_planar_root


class Composed(NamedTuple):
    """A composed URDF: its ``text``, the ``stem`` of its cache file name and the
    ``source`` messages name (the user's file or catalogue name and what mmplan did)."""

    text: str
    stem: str
    source: str


def base_from_config(cfg) -> BaseDescription:
    """:class:`BaseDescription` of a ``robot.base`` section."""
    return BaseDescription(
        wheel_radius=cfg.wheel_radius,
        half_axle=cfg.half_axle,
        wheel_width=cfg.wheel_width,
        body_size=tuple(cfg.body_size),
        body_offset=cfg.body_offset,
        body_elevation=cfg.body_elevation,
        name=cfg.name,
    )


def compose_mounted(
    cfg, resolve: Callable[[str], Path], package_dirs: Sequence[str | os.PathLike[str]] = ()
) -> Composed:
    """Steps 1, 2 and 4 for ``robot: {arm, base, mount, locked_joints}`` (``package_dirs``:
    extra folders for ``package://`` mesh names)."""
    mount = None if cfg.mount is None else {"xyz": cfg.mount.xyz, "rpy": cfg.mount.rpy}
    relative_to = resolve(".")
    base = base_from_config(cfg.base)
    text = mount_arm(
        base, cfg.arm, mount, cfg.locked_joints, relative_to=relative_to, package_dirs=package_dirs
    )
    source = resolve_arm(cfg.arm, relative_to)
    shown = str(source.path) if source.label == source.path.name else source.label
    return Composed(text, Path(cfg.arm).stem, f"{shown} (mounted by mmplan)")


def compose_whole(
    cfg, path: Path, label: str, shown: str, wheels: tuple[str, str] | None
) -> Composed:
    """Steps 1 to 4 for ``robot: {urdf, planar_root, locked_joints}`` (``path`` the URDF
    found, ``label`` its name in headers, ``shown`` its name in messages)."""
    if cfg.planar_root:
        text = add_planar_root(path, cfg.locked_joints, wheels=wheels, label=label)
        return Composed(text, f"{path.stem}_planar", f"{shown} (with mmplan's planar root)")
    robot = read_source(path)
    values = lock_joints(robot, dict(cfg.locked_joints), label)
    root_link(robot, str(path))
    text = write_urdf(robot, f" {label} with locked joints {sorted(values)} ")
    return Composed(text, f"{path.stem}_locked", f"{shown} (with locked joints)")


def compose_on_base_urdf(
    base_urdf: str,
    link: str | None,
    arm: str,
    mount: Mapping[str, Sequence[float]] | None,
    resolve: Callable[[str], Path],
    locked_joints: Mapping[str, float] | None = None,
    prefix: str | None = None,
    wheels: tuple[str, str] | None = None,
    package_dirs: Sequence[str] = (),
) -> Composed:
    """Steps 1 to 4 for ``robot: {base: {urdf, link}, arm, mount: {xyz, rpy}}``: the arm on
    the user's base URDF (:func:`mmplan.robots.urdf_base.mount_on_urdf`); task-file paths
    are relative to the task file (``resolve``)."""
    mount = mount or {}
    text = mount_on_urdf(
        resolve(base_urdf),
        link,
        arm,
        tuple(mount.get("xyz", (0.0, 0.0, 0.0))),
        tuple(mount.get("rpy", (0.0, 0.0, 0.0))),
        prefix=prefix,
        locked_joints=locked_joints,
        wheels=wheels,
        package_dirs=[resolve(d) for d in package_dirs],
        relative_to=resolve("."),
    )
    stem = f"{Path(arm).stem}_on_{Path(base_urdf).stem}"
    return Composed(text, stem, f"{arm} on {resolve(base_urdf)} (mounted by mmplan)")
