"""The collision rows of a robot from a ``collision`` section and an ``obstacles`` list:
shapes, obstacles, the robot's SRDF (or the catalogue arm's), pairs, constraint."""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from pathlib import Path

from ..model import RobotModel
from .config import CollisionConfig
from .constraints import CollisionConstraints
from .geometry import CollisionModel
from .obstacles import add_obstacles
from .pairs import catalogue_srdf, mounted_rename, read_srdf, select_pairs, srdf_link_names


def wheel_links(robot: RobotModel, wheel_joints: Iterable[str]) -> tuple[str, ...]:
    """Child links of the wheel joints (their contact with a floor plane is no collision)."""
    model = robot.model
    wanted = set(wheel_joints)
    return tuple(
        f.name
        for f in model.frames
        if f.type.name == "BODY" and model.names[f.parentJoint] in wanted
    )


def build_collision(
    robot: RobotModel,
    config: CollisionConfig,
    obstacles: Sequence = (),
    folder: str | os.PathLike[str] = ".",
    srdf: str | os.PathLike[str] | None = None,
    arm: str | None = None,
    wheel_joints: Iterable[str] = (),
) -> CollisionConstraints:
    """:class:`CollisionConstraints` of ``robot`` under ``config``.

    Args:
        obstacles: Validated obstacles (:func:`mmplan.collision.config.parse_obstacles`).
        folder: The task file's folder (mesh obstacles resolve under it).
        srdf: The robot's SRDF; default the catalogue arm ``arm``'s, when it has one.
        wheel_joints: The platform's wheel joints (their links may touch a floor plane).
    """
    collision = CollisionModel(robot, geometry=config.geometry)
    add_obstacles(collision, obstacles, Path(folder))
    path = Path(srdf) if srdf is not None else (catalogue_srdf(arm) if arm else None)
    disabled = []
    if path is not None:
        rename = mounted_rename(srdf_link_names(path), collision.links) if srdf is None else {}
        disabled = read_srdf(path, collision.links, rename)
    selection = select_pairs(
        collision,
        self_collision=config.self,
        disabled=disabled,
        ignore=config.ignore,
        ground_links=wheel_links(robot, wheel_joints),
    )
    return CollisionConstraints(
        robot,
        collision,
        selection,
        security_distance=config.security_distance,
        self_security_distance=config.self_security_distance,
        detection_distance=config.detection_distance,
        deceleration=config.deceleration,
    )
