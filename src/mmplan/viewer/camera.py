"""Where the viewer's camera starts: framing everything a run shows.

meshcat's default camera is a three.js ``PerspectiveCamera`` with a vertical field of
view of :data:`FOV_DEG` that orbits the scene origin. mmplan moves the scene instead (the
``/meshcat`` node and the floor grid are shifted by ``-t``) and puts the camera at
``D u`` from the origin, ``u`` a unit viewing direction (behind-left, above), with right
and up axes ``r``, ``v``. A point ``p`` of the run (a corner of a robot visual's bounding
cube at some frame, a point of the reference, end-effector or platform path) is at
``a = (p - c).r``, ``b = (p - c).u`` from a reference point ``c``; with the target
``t = c + s r + s' v`` it is in view when

    |a - s| <= tan(h/2) (D - b)   (and likewise along v with tan(v/2)),

``v`` the vertical field of view and ``h`` the horizontal one for the narrowest aspect
ratio allowed for (:data:`MIN_ASPECT`). A shift ``s`` exists for every pair of points iff
``D >= (a_i - a_j) / (2 tan) + (b_i + b_j) / 2``, so the closest view is

    D = max_i (a_i / (2 tan) + b_i / 2) + max_j (b_j / 2 - a_j / (2 tan)),

the larger over both axes; ``s`` then centres the points on screen. ``D`` is enlarged by
:data:`MARGIN` and kept below the camera's far plane.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

#: meshcat's camera: vertical field of view [deg] and far clipping distance [m].
FOV_DEG = 75.0
FAR = 100.0

#: Narrowest width / height of the browser pane the framing allows for (4:3; a narrower,
#: portrait pane crops the sides).
MIN_ASPECT = 4.0 / 3.0

#: Distance factor beyond the tight fit (room around the run).
MARGIN = 1.08

#: Direction from the target to the camera, in the world (x, y, z): behind-left, above.
VIEW_DIRECTION = (-0.3, -0.6, 1.0)

#: Smallest size [m] framed: a cube of this edge about the run's centre is always in view
#: (a robot that barely moves is not filled edge to edge).
MIN_EXTENT = 0.5

#: Radius [m] assumed for a mesh visual around its origin (meshes are not opened here).
MESH_RADIUS = 0.1

_CUBE = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)


def shape_radius(kind: str, size: Sequence[float]) -> float:
    """Radius [m] of a sphere about a visual's origin that holds it: box half-diagonal,
    cylinder ``sqrt(r^2 + (l/2)^2)``, sphere ``r``, mesh :data:`MESH_RADIUS`."""
    if kind == "box":
        return 0.5 * float(np.linalg.norm(size))
    if kind == "cylinder":
        return math.hypot(float(size[0]), 0.5 * float(size[1]))
    if kind == "sphere":
        return float(size[0])
    return MESH_RADIUS


def cube_corners(centres: np.ndarray, radius: float) -> np.ndarray:
    """The 8 corners of the cube of half-edge ``radius`` about each of ``centres``
    (n, 3): (8 n, 3) [m]; the cube holds the sphere of that radius."""
    c = np.asarray(centres, dtype=float).reshape(-1, 3)
    return (c[:, None, :] + radius * _CUBE[None, :, :]).reshape(-1, 3)


def camera_basis(direction: Sequence[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit ``u`` (towards the camera), ``r`` (right) and ``v`` (up on screen) of a camera
    looking along ``-u`` with the world z axis up."""
    u = np.asarray(direction, dtype=float)
    u = u / np.linalg.norm(u)
    r = np.cross(np.array([0.0, 0.0, 1.0]), u)
    r = r / np.linalg.norm(r)
    return u, r, np.cross(u, r)


def fit_view(
    points: np.ndarray,
    direction: Sequence[float] = VIEW_DIRECTION,
    fov_deg: float = FOV_DEG,
    aspect: float = MIN_ASPECT,
) -> tuple[np.ndarray, float]:
    """Target ``t`` (3,) [m] and distance ``D`` [m] of the closest view of ``points``
    (n, 3) [m] along ``direction`` with the points centred (module docstring), before
    :data:`MARGIN`."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    centre = 0.5 * (p.min(axis=0) + p.max(axis=0))
    u, r, v = camera_basis(direction)
    tan_v = math.tan(math.radians(fov_deg) / 2)
    tans = (tan_v * aspect, tan_v)
    rel = p - centre
    b = rel @ u
    coords = (rel @ r, rel @ v)
    distance = float(b.max()) + 1e-3  # in front of every point
    for a, tan in zip(coords, tans, strict=True):
        need = float(np.max(a / (2 * tan) + b / 2) + np.max(b / 2 - a / (2 * tan)))
        distance = max(distance, need)
    shift = []
    for a, tan in zip(coords, tans, strict=True):
        depth = tan * (distance - b)  # > 0; a point's screen coordinate is (a - s) / depth
        low, high = float(np.max(a - depth)), float(np.min(a + depth))  # feasible s
        for _ in range(60):  # centre the points: max (a - s) / depth = -min (...)
            mid = 0.5 * (low + high)
            ndc = (a - mid) / depth
            low, high = (mid, high) if ndc.max() + ndc.min() > 0 else (low, mid)
        shift.append(0.5 * (low + high))
    return centre + shift[0] * r + shift[1] * v, distance


def frame_points(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Target ``t`` (3,) [m] (the scene is shifted by ``-t``) and camera offset ``D u``
    (3,) [m] (world axes) that frame ``points`` (n, 3) and a cube of edge
    :data:`MIN_EXTENT` about their centre, with :data:`MARGIN`, below the far plane."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    centre = 0.5 * (p.min(axis=0) + p.max(axis=0))
    target, distance = fit_view(np.vstack([p, cube_corners(centre, 0.5 * MIN_EXTENT)]))
    u, _, _ = camera_basis(VIEW_DIRECTION)
    return target, min(MARGIN * distance, 0.9 * FAR) * u
