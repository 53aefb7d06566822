"""Obstacles of a task file (:mod:`mmplan.obstacles`) as coal shapes on joint 0 (the
world) of a collision model: each obstacle's own shape, kind and placement."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ..exceptions import ConfigError
from ..obstacles import build_obstacle
from .geometry import CollisionModel


def add_obstacles(collision: CollisionModel, obstacles: Sequence, folder: Path) -> list[int]:
    """Add ``obstacles`` (validated ``obstacles`` entries,
    :func:`mmplan.collision.config.parse_obstacles`, or :class:`mmplan.obstacles.Obstacle`
    objects) to ``collision`` on joint 0; returns their shape indices. ``folder``: the
    task file's (mesh files are read inside it)."""
    taken = set(collision.links)
    out = []
    for i, entry in enumerate(obstacles):
        obstacle = build_obstacle(entry)
        key = f"obstacles[{i}]"
        if obstacle.name in taken:
            raise ConfigError(
                f"obstacle name {obstacle.name!r} is a link of the robot", None, f"{key}.name"
            )
        geom = obstacle.shape(Path(folder), key)
        out.append(
            collision.add(
                obstacle.name,
                obstacle.name,
                0,
                obstacle.placement(),
                obstacle.shape_kind,
                geom,
                obstacle=True,
                ground=obstacle.ground,
            )
        )
    return out
