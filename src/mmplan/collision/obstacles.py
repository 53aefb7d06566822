"""Obstacles of a task file as coal shapes on joint 0 (the world) of a collision model.

A mesh obstacle's ``path`` is relative to the task file's folder and must stay inside it
(by real path: ``..`` and symbolic links resolved), at most
:data:`mmplan.collision.geometry.MAX_MESH_VERTICES` vertices; its convex hull is used.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin

from ..exceptions import CollisionError, ConfigError
from .geometry import CollisionModel, mesh_hull


def obstacle_placement(obstacle) -> pin.SE3:
    """World pose of an obstacle (``xyz``, ``rpy``)."""
    rotation = pin.rpy.rpyToMatrix(*map(float, obstacle.rpy))
    return pin.SE3(rotation, np.array(obstacle.xyz, dtype=float))


def obstacle_shape(obstacle, folder: Path, key: str) -> coal.CollisionGeometry:
    """The coal shape of one obstacle (placement apart); ConfigError names ``key``."""
    kind = obstacle.type
    if kind == "box":
        return coal.Box(*map(float, obstacle.size))
    if kind == "cylinder":
        return coal.Cylinder(float(obstacle.radius), float(obstacle.length))
    if kind == "capsule":
        return coal.Capsule(float(obstacle.radius), float(obstacle.length))
    if kind == "sphere":
        return coal.Sphere(float(obstacle.radius))
    if kind == "plane":
        n = np.array(obstacle.normal, dtype=float)
        norm = float(np.linalg.norm(n))
        return coal.Halfspace(n / norm, float(obstacle.offset) / norm)
    if kind == "mesh":
        path = mesh_path(obstacle.path, folder, f"{key}.path")
        try:
            return mesh_hull(str(path), tuple(map(float, obstacle.scale)), f"{key}.path")
        except CollisionError as exc:
            raise ConfigError(str(exc).split(": ", 1)[-1], None, f"{key}.path") from None
    raise ConfigError(f"unknown obstacle type {kind!r}", None, f"{key}.type")


def mesh_path(name: str, folder: Path, key: str) -> Path:
    """``folder / name``, which must be a file inside ``folder`` by real path."""
    root = Path(os.path.realpath(folder))
    path = Path(os.path.realpath(root / name))
    if path != root and root not in path.parents:
        raise ConfigError(f"mesh {name!r} lies outside the task file's folder {root}", None, key)
    if not path.is_file():
        raise ConfigError(f"mesh {name!r} does not exist (looked for {path})", None, key)
    return path


def add_obstacles(collision: CollisionModel, obstacles: Sequence, folder: Path) -> list[int]:
    """Add ``obstacles`` (validated :mod:`mmplan.collision.config` entries) to
    ``collision`` on joint 0; returns their shape indices. ``folder``: the task file's."""
    taken = set(collision.links)
    out = []
    for i, obstacle in enumerate(obstacles):
        key = f"obstacles[{i}]"
        if obstacle.name in taken:
            raise ConfigError(
                f"obstacle name {obstacle.name!r} is a link of the robot", None, f"{key}.name"
            )
        geom = obstacle_shape(obstacle, folder, key)
        kind = "convex" if obstacle.type == "mesh" else obstacle.type
        placement = pin.SE3.Identity() if kind == "plane" else obstacle_placement(obstacle)
        out.append(
            collision.add(obstacle.name, obstacle.name, 0, placement, kind, geom, obstacle=True)
        )
    return out
