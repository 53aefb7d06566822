"""meshcat objects of a task file's obstacles (:mod:`mmplan.collision.config`), in the
world frame: each obstacle is one node ``<root>/obstacles/<name>`` placed at its
``xyz``/``rpy``, holding its shape.

Boxes and spheres are three.js primitives of the same size; a cylinder is turned from
three.js's y axis onto the obstacle's local z (:data:`.objects.CYLINDER_Y_TO_Z`); a
capsule is a cylinder with a sphere at each end of its ``length``; a mesh is its file
(STL, OBJ or Collada, read only inside the task file's folder, scale in the node); a
plane is a square thin box of :data:`PLANE_SIZE` whose top face lies in the plane.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .errors import require_meshcat
from .geometry import MESH_FORMATS, MeshRefused, within
from .objects import CYLINDER_Y_TO_Z, rgba_to_hex

#: Colour (RGBA) of the obstacles.
OBSTACLE_RGBA = (0.60, 0.50, 0.40, 0.85)

#: Colour (RGBA) of a plane (see-through: it is usually the floor, under the grid).
PLANE_RGBA = (0.60, 0.60, 0.65, 0.25)

#: Edge length [m] and thickness [m] of the box that shows a plane.
PLANE_SIZE = 8.0
PLANE_THICKNESS = 0.01


def rpy_matrix(rpy) -> np.ndarray:
    """Rotation ``R_z(yaw) R_y(pitch) R_x(roll)`` (URDF's convention), (3, 3)."""
    r, p, y = (float(a) for a in rpy)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def obstacle_pose(obstacle) -> np.ndarray:
    """World placement (4, 4) of an obstacle's node [m]."""
    if obstacle.type == "plane":
        return plane_pose(obstacle.normal, obstacle.offset)
    T = np.eye(4)
    T[:3, :3] = rpy_matrix(obstacle.rpy)
    T[:3, 3] = np.asarray(obstacle.xyz, dtype=float)
    return T


def plane_pose(normal, offset: float) -> np.ndarray:
    """Placement (4, 4) of the box showing ``normal^T x <= offset``: its local z along the
    unit normal, its centre half a thickness below the plane's point nearest the origin."""
    n = np.asarray(normal, dtype=float)
    norm = float(np.linalg.norm(n))
    z = n / norm
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = z * (float(offset) / norm) - z * (PLANE_THICKNESS / 2.0)
    return T


def obstacle_parts(obstacle, folder: Path) -> list[tuple[str, object, np.ndarray]]:
    """``(part name, meshcat object, transform in the obstacle's node (4, 4))`` of one
    obstacle; empty (with a MeshRefused warning) for a mesh that cannot be shown."""
    require_meshcat()
    import meshcat.geometry as g

    rgba = PLANE_RGBA if obstacle.type == "plane" else OBSTACLE_RGBA
    material = g.MeshPhongMaterial(color=rgba_to_hex(rgba), opacity=float(rgba[3]))
    kind = obstacle.type
    if kind == "box":
        return [("box", g.Mesh(g.Box(list(map(float, obstacle.size))), material), np.eye(4))]
    if kind == "sphere":
        return [("sphere", g.Mesh(g.Sphere(float(obstacle.radius)), material), np.eye(4))]
    if kind == "plane":
        box = g.Box([PLANE_SIZE, PLANE_SIZE, PLANE_THICKNESS])
        return [("plane", g.Mesh(box, material), np.eye(4))]
    if kind in ("cylinder", "capsule"):
        radius, length = float(obstacle.radius), float(obstacle.length)
        parts = [("cylinder", g.Mesh(g.Cylinder(length, radius), material), CYLINDER_Y_TO_Z)]
        if kind == "capsule":
            for end, sign in (("cap_top", 1.0), ("cap_bottom", -1.0)):
                T = np.eye(4)
                T[2, 3] = sign * length / 2.0
                parts.append((end, g.Mesh(g.Sphere(radius), material), T))
        return parts
    if kind == "mesh":
        return _mesh_parts(obstacle, folder, material)
    warnings.warn(f"obstacle {obstacle.name!r}: type {kind!r} not drawn", MeshRefused, stacklevel=2)
    return []


def _mesh_parts(obstacle, folder: Path, material) -> list[tuple[str, object, np.ndarray]]:
    import meshcat.geometry as g

    path = Path(folder) / obstacle.path
    fmt = path.suffix.lower().lstrip(".")
    if not (path.is_file() and within(path, [Path(folder)])) or fmt not in MESH_FORMATS:
        warnings.warn(
            f"obstacle {obstacle.name!r}: mesh {obstacle.path!r} is not an "
            f"{'/'.join(MESH_FORMATS)} file inside the task file's folder {folder}; not drawn",
            MeshRefused,
            stacklevel=3,
        )
        return []
    if fmt == "stl":
        geometry = g.StlMeshGeometry.from_file(str(path))
    else:
        geometry = g.MeshGeometry(path.read_text(errors="replace"), fmt)
    scale = np.diag([*map(float, obstacle.scale), 1.0])
    return [("mesh", g.Mesh(geometry, material), scale)]


def obstacle_points(obstacles: Sequence) -> np.ndarray:
    """Points (n, 3) [m] the camera frames: the corners of each obstacle's bounding cube
    (planes and meshes: their node's origin only; a plane's is left out)."""
    points = [np.zeros((0, 3))]
    for obstacle in obstacles:
        if obstacle.type == "plane":
            continue
        centre = np.asarray(obstacle.xyz, dtype=float)
        half = {
            "box": 0.5 * float(np.linalg.norm(getattr(obstacle, "size", (0, 0, 0)))),
            "sphere": float(getattr(obstacle, "radius", 0.0)),
        }.get(obstacle.type)
        if half is None and obstacle.type in ("cylinder", "capsule"):
            half = float(obstacle.radius) + 0.5 * float(obstacle.length)
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        points.append(centre + (half or 0.0) * signs)
    return np.concatenate(points)
