"""meshcat objects of a task file's obstacles (:mod:`mmplan.obstacles`), in the world
frame: each obstacle is one node ``<root>/obstacles/<name>`` placed at its
:meth:`~mmplan.obstacles.Obstacle.pose`, holding its drawn parts
(:meth:`~mmplan.obstacles.Obstacle.parts`).

Each part is drawn as a URDF visual of the same kind (:mod:`.objects`: boxes and spheres
as three.js primitives of the same size, a cylinder turned from three.js's y axis onto
the part's local z, a mesh its file with the scale in its node), in the obstacle's
colour; a mesh file is read only inside the task file's folder (STL, OBJ or Collada).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..obstacles import DrawnPart, Obstacle, build_obstacle
from .errors import require_meshcat
from .geometry import MESH_FORMATS, MeshRefused, VisualShape, within
from .objects import visual_node_transform, visual_object


def obstacle_pose(obstacle) -> np.ndarray:
    """World placement (4, 4) of an obstacle's node [m]."""
    return build_obstacle(obstacle).pose()


def obstacle_parts(obstacle, folder: Path) -> list[tuple[str, object, np.ndarray]]:
    """``(part name, meshcat object, transform in the obstacle's node (4, 4))`` of one
    obstacle (a validated ``obstacles`` entry or an Obstacle): each drawn part as the
    viewer draws a URDF visual (:func:`.objects.visual_object`); a mesh that cannot be
    shown is left out with a MeshRefused warning."""
    require_meshcat()
    built = build_obstacle(obstacle)
    out = []
    for part in built.parts():
        shape = _visual(built, part, Path(folder))
        if shape is not None:
            out.append((part.name, visual_object(shape), visual_node_transform(shape)))
    return out


def _visual(obstacle: Obstacle, part: DrawnPart, folder: Path) -> VisualShape | None:
    """The part as a visual shape of the obstacle's colour (a mesh: its file inside
    ``folder``, else None with a MeshRefused warning)."""
    path = None
    if part.mesh is not None:
        path = folder / part.mesh
        fmt = path.suffix.lower().lstrip(".")
        if not (path.is_file() and within(path, [folder])) or fmt not in MESH_FORMATS:
            warnings.warn(
                f"obstacle {obstacle.name!r}: mesh {part.mesh!r} is not an "
                f"{'/'.join(MESH_FORMATS)} file inside the task file's folder {folder}; "
                "not drawn",
                MeshRefused,
                stacklevel=4,
            )
            return None
    return VisualShape(
        link=obstacle.name,
        name=part.name,
        kind=part.primitive,
        transform_link_to_visual=np.asarray(part.transform, dtype=float),
        size=tuple(float(s) for s in part.size),
        rgba=obstacle.rgba,
        has_material=True,
        mesh_path=path,
    )


def obstacle_points(obstacles: Sequence) -> np.ndarray:
    """Points (n, 3) [m] the camera frames: the corners of each obstacle's bounding cube
    (:meth:`~mmplan.obstacles.Obstacle.bounding_radius` about its node's origin; an
    unbounded one, a plane, is left out)."""
    points = [np.zeros((0, 3))]
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    for entry in obstacles:
        obstacle = build_obstacle(entry)
        half = obstacle.bounding_radius()
        if half is None:
            continue
        points.append(obstacle.pose()[:3, 3] + half * signs)
    return np.concatenate(points)
