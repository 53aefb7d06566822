"""A mesh obstacle: a mesh file under the task file's folder, ``scale`` per axis.

Its ``path`` is relative to the task file's folder and must stay inside it (by real path:
``..`` and symbolic links resolved), at most :data:`mmplan.mesh_hulls.MAX_MESH_VERTICES`
vertices; the collision model uses its convex hull, the viewer draws the file.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np
from pydantic import Field

from ..exceptions import CollisionError, ConfigError
from ..schema import PositiveReal
from .obstacle import DrawnPart, PlacedObstacle, PlacedSection

if TYPE_CHECKING:
    import coal


class MeshObstacle(PlacedSection):
    """A mesh file under the task file's folder (its convex hull is used)."""

    type: Literal["mesh"] = "mesh"
    path: str = Field(min_length=1)
    scale: tuple[PositiveReal, PositiveReal, PositiveReal] = (1.0, 1.0, 1.0)


class Mesh(PlacedObstacle):
    """The mesh file ``path`` (relative to the task file's folder) scaled by ``scale``."""

    Config = MeshObstacle
    shape_kind = "convex"

    def __init__(
        self,
        name: str,
        path: str,
        scale=(1.0, 1.0, 1.0),
        xyz=(0.0, 0.0, 0.0),
        rpy=(0.0, 0.0, 0.0),
    ):
        super().__init__(name, xyz, rpy)
        self.path = str(path)
        self.scale = tuple(float(s) for s in scale)

    def shape(self, folder: Path, key: str) -> coal.CollisionGeometry:
        """The convex hull of the file; ConfigError names ``<key>.path``."""
        from ..mesh_hulls import mesh_hull  # coal: loaded where a shape is built

        where = f"{key}.path"
        path = mesh_path(self.path, folder, where)
        try:
            return mesh_hull(str(path), self.scale, where)
        except CollisionError as exc:
            raise ConfigError(str(exc).split(": ", 1)[-1], None, where) from None

    def parts(self) -> list[DrawnPart]:
        return [DrawnPart("mesh", "mesh", self.scale, np.eye(4), self.path)]


def mesh_path(name: str, folder: Path, key: str) -> Path:
    """``folder / name``, which must be a file inside ``folder`` by real path."""
    root = Path(os.path.realpath(folder))
    path = Path(os.path.realpath(root / name))
    if path != root and root not in path.parents:
        raise ConfigError(f"mesh {name!r} lies outside the task file's folder {root}", None, key)
    if not path.is_file():
        raise ConfigError(f"mesh {name!r} does not exist (looked for {path})", None, key)
    return path
