"""The drift of a pair's distance from its witness features, in closed form.

``c = d''`` at ``q'' = 0`` along ``q + t q'`` (:mod:`mmplan.collision.constraints`).
Each shape is reduced, near its witness point, to a **core feature** fixed to its body
and an inflation radius ``rho``: a point (a polytope's vertex, a sphere's centre, a
capsule's end centre), a line (a polytope's edge, a capsule's or a cylinder side's
axis) or a face (a polytope's face, a cylinder's cap, a plane). A polytope (box, hull)
is classified by its support set in the outward direction (``n`` for A, ``-n`` for B):
the vertices within :data:`~mmplan.kernels.drift.SUPPORT_TOLERANCE` of the top.

With ``D = d + rho_A + rho_B`` the distance of the cores, ``c_A``, ``c_B`` the closest
core points (``c_B - c_A = D n``) fixed to their bodies, ``dv``, ``da`` the difference
of their velocities and classical accelerations (B minus A, at ``q'' = 0``), ``D = n .
(c_B - c_A)`` holds along the motion for the unit ``n(t)`` of the cores' residual, and
``n'' . n = -|n'|^2`` gives, exactly::

    c = n . da + 2 n' . dv - D |n'|^2

with ``n'`` of the pair of features:

- point-point: ``n' = (I - n n^T) dv / D`` (two spheres: ``c = n . da + |dv_perp|^2 / D``);
- point-line (direction ``e``, ``e' = w_L x e`` of the line's body L):
  ``n' = (dv - (n . dv) n - (e . dv) e) / D - (e' . n) e``;
- point-face (normal fixed to the face's body F): ``n' = w_F x n``;
- line-line: ``n = +-u / |u|``, ``u = e_A x e_B``: ``n' = +-(I - n n^T) u' / |u|``,
  ``u' = (w_A x e_A) x e_B + e_A x (w_B x e_B)``.

A line or face against a face (parallel features, where ``d`` is a minimum over a
segment or polygon and has kinks), two parallel lines, a cylinder's rim, another shape
type, or core points that are not ``D n`` apart: not supported here; those pairs take
the central difference of ``d'`` (:meth:`mmplan.collision.CollisionConstraints.drift`).
"""

from __future__ import annotations

from dataclasses import dataclass

import coal
import numpy as np

from ..kernels import drift as drift_kernels
from .geometry import hull_vertices


@dataclass
class ShapeTable:
    """What the drift kernel reads of each shape (``ns`` shapes).

    Attributes:
        ints: Joint, kind (:data:`mmplan.kernels.drift.SPHERE` ...) and polytope vertex
            count of each shape, (ns, 3).
        floats: Radius and half length [m], placement rotation (row major) and
            translation [m] in its joint's frame, (ns, 14).
        verts: Polytope vertices in the shape's frame, padded (ns, mv, 3) [m].
    """

    ints: np.ndarray
    floats: np.ndarray
    verts: np.ndarray

    def place(self, shape: int, rotation: np.ndarray, translation: np.ndarray) -> None:
        """A new placement of shape ``shape`` in its joint's frame (a moved obstacle)."""
        self.floats[shape, 2:11] = np.asarray(rotation, dtype=float).reshape(9)
        self.floats[shape, 11:14] = translation


def _box_corners(half: np.ndarray) -> np.ndarray:
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    return signs * half


def shape_table(geometry_objects) -> ShapeTable:
    """The :class:`ShapeTable` of Pinocchio geometry objects (``GeometryModel.
    geometryObjects``)."""
    k = drift_kernels
    count = len(geometry_objects)
    ints = np.zeros((count, 3), dtype=np.int64)
    floats = np.zeros((count, 14))
    vertices: dict[int, np.ndarray] = {}
    for i, obj in enumerate(geometry_objects):
        geom = obj.geometry
        ints[i, 0] = obj.parentJoint
        floats[i, 2:11] = np.asarray(obj.placement.rotation).reshape(9)
        floats[i, 11:14] = obj.placement.translation
        if isinstance(geom, coal.Sphere):
            ints[i, 1], floats[i, 0] = k.SPHERE, float(geom.radius)
        elif isinstance(geom, coal.Capsule):
            ints[i, 1], floats[i, :2] = k.CAPSULE, (float(geom.radius), float(geom.halfLength))
        elif isinstance(geom, coal.Cylinder):
            ints[i, 1], floats[i, :2] = k.CYLINDER, (float(geom.radius), float(geom.halfLength))
        elif isinstance(geom, coal.Halfspace):
            ints[i, 1] = k.PLANE
        elif isinstance(geom, coal.Box):
            ints[i, 1] = k.POLYTOPE
            vertices[i] = _box_corners(np.asarray(geom.halfSide, dtype=float))
        elif isinstance(geom, coal.Convex):
            ints[i, 1] = k.POLYTOPE
            vertices[i] = hull_vertices(geom)
    widest = max((v.shape[0] for v in vertices.values()), default=1)
    verts = np.zeros((count, widest, 3))
    for i, v in vertices.items():
        verts[i, : v.shape[0]] = v
        ints[i, 2] = v.shape[0]
    return ShapeTable(ints, floats, verts)


__all__ = ["ShapeTable", "shape_table"]
