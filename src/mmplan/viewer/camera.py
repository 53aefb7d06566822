"""Where the viewer's camera starts: framing the bounding box of everything a run shows.

meshcat's default camera is a three.js ``PerspectiveCamera`` with a vertical field of
view of :data:`FOV_DEG` that orbits the scene origin from a fixed spot. mmplan moves the
scene instead (the ``/meshcat`` node and the floor grid are shifted by ``-c``, ``c`` the
centre of the box ``[lo, hi]`` of the run) and puts the camera at ``D u`` from the origin,
``u`` a unit viewing direction (behind-left, above). ``D`` is the smallest distance at
which every corner ``p`` of the box (relative to ``c``) projects inside the view:

    D >= p.u + |p.r| / tan(h/2),   D >= p.u + |p.v| / tan(v/2),

with ``r``, ``v`` the camera's right and up axes, ``v`` the vertical field of view and
``h`` the horizontal one for the narrowest aspect ratio assumed (:data:`MIN_ASPECT`), then
``D`` is enlarged by :data:`MARGIN` and kept below the camera's far plane.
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

#: Distance factor beyond the tight fit (room around the box).
MARGIN = 1.08

#: Direction from the box centre to the camera, in the world (x, y, z): behind-left, above.
VIEW_DIRECTION = (-0.3, -0.6, 1.0)

#: Smallest box edge [m] framed (a robot that barely moves is not filled edge to edge).
MIN_EXTENT = 0.5

#: Radius [m] assumed for a mesh visual around its origin (meshes are not opened here).
MESH_RADIUS = 0.1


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


def sphere_bounds(centres: np.ndarray, radii: float | np.ndarray) -> np.ndarray:
    """Box ``[[lo], [hi]]`` (2, 3) [m] of spheres with ``centres`` (..., 3), ``radii`` (...)."""
    c = np.asarray(centres, dtype=float).reshape(-1, 3)
    r = np.broadcast_to(np.asarray(radii, dtype=float), np.shape(centres)[:-1]).reshape(-1, 1)
    return np.stack([(c - r).min(axis=0), (c + r).max(axis=0)])


def camera_basis(direction: Sequence[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit ``u`` (towards the camera), ``r`` (right) and ``v`` (up on screen) of a camera
    looking along ``-u`` with the world z axis up."""
    u = np.asarray(direction, dtype=float)
    u = u / np.linalg.norm(u)
    r = np.cross(np.array([0.0, 0.0, 1.0]), u)
    r = r / np.linalg.norm(r)
    return u, r, np.cross(u, r)


def fit_view(
    lo: np.ndarray,
    hi: np.ndarray,
    direction: Sequence[float] = VIEW_DIRECTION,
    fov_deg: float = FOV_DEG,
    aspect: float = MIN_ASPECT,
) -> tuple[np.ndarray, float]:
    """Target ``t`` (3,) [m] and distance ``D`` [m] of the tightest view of the box
    ``[lo, hi]`` along ``direction`` (module docstring), before :data:`MARGIN`."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    centre = 0.5 * (lo + hi)
    u, r, v = camera_basis(direction)
    tan_v = math.tan(math.radians(fov_deg) / 2)
    tans = (tan_v * aspect, tan_v)
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    p = signs * (0.5 * (hi - lo))  # corners relative to the centre, (8, 3)
    b = p @ u
    distance = float(b.max()) + 1e-3  # in front of every corner
    coords = [p @ r, p @ v]
    for a, tan in zip(coords, tans, strict=True):
        pair = (a[:, None] - a[None, :]) / (2 * tan) + 0.5 * (b[:, None] + b[None, :])
        distance = max(distance, float(pair.max()))
    shift = []
    for a, tan in zip(coords, tans, strict=True):
        depth = tan * (distance - b)  # > 0; a corner's screen coordinate is (a - s) / depth
        low, high = float(np.max(a - depth)), float(np.min(a + depth))  # feasible s
        for _ in range(60):  # centre the projection: max (a - s) / depth = -min (...)
            mid = 0.5 * (low + high)
            ndc = (a - mid) / depth
            low, high = (mid, high) if ndc.max() + ndc.min() > 0 else (low, mid)
        shift.append(0.5 * (low + high))
    return centre + shift[0] * r + shift[1] * v, distance


def frame_box(bounds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Target ``t`` (3,) [m] (the scene is shifted by ``-t``) and camera offset ``D u``
    (3,) [m] (world axes) that frame ``bounds`` (2, 3), grown to at least
    :data:`MIN_EXTENT` per axis, with :data:`MARGIN` and below the far plane."""
    lo, hi = np.asarray(bounds[0], dtype=float), np.asarray(bounds[1], dtype=float)
    centre = 0.5 * (lo + hi)
    half = np.maximum(0.5 * (hi - lo), 0.5 * MIN_EXTENT)
    target, distance = fit_view(centre - half, centre + half)
    u, _, _ = camera_basis(VIEW_DIRECTION)
    return target, min(MARGIN * distance, 0.9 * FAR) * u
