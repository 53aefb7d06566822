"""Mesh files as coal shapes: a file's triangles (``coal.BVHModel``) and their convex
hull (``coal.Convex``), checked for size. Shared by the robot's collision model
(:mod:`mmplan.collision.geometry`) and the mesh obstacles (:mod:`mmplan.obstacles.mesh`).
"""

from __future__ import annotations

import functools
from pathlib import Path

import coal
import numpy as np

from .exceptions import CollisionError

#: Most vertices of one mesh turned into a hull (a TIAGo mesh has about 20,000).
MAX_MESH_VERTICES = 200_000


@functools.lru_cache(maxsize=256)
def mesh_hull(path: str, scale: tuple[float, float, float], what: str) -> coal.Convex:
    """Convex hull (``coal.Convex``) of the mesh file ``path`` scaled by ``scale``, built
    once per process for each file and scale (a file changed meanwhile is not re-read;
    the same hull object is shared by the models that use it). Raises CollisionError
    naming ``what`` for a file that does not load, has no vertices or more than
    :data:`MAX_MESH_VERTICES`."""
    bvh = load_mesh(path, scale, what)
    try:
        bvh.buildConvexHull(True, "Qt")
    except Exception as exc:  # qhull failure: flat or degenerate mesh
        raise CollisionError(f"{what}: mesh {path}: no convex hull ({exc})") from None
    return bvh.convex


def load_mesh(path: str, scale: tuple[float, float, float], what: str) -> coal.BVHModelBase:
    """The mesh file as a coal BVH model (triangles), checked for size."""
    if not Path(path).is_file():
        raise CollisionError(f"{what}: mesh {path} does not exist")
    try:
        bvh = coal.MeshLoader().load(path, np.asarray(scale, dtype=float))
    except Exception as exc:  # assimp's text
        raise CollisionError(f"{what}: mesh {path} does not load: {exc}") from None
    n = int(bvh.num_vertices)
    if n == 0:
        raise CollisionError(f"{what}: mesh {path} has no vertices")
    if n > MAX_MESH_VERTICES:
        raise CollisionError(f"{what}: mesh {path} has {n} vertices (at most {MAX_MESH_VERTICES})")
    return bvh


__all__ = ["MAX_MESH_VERTICES", "load_mesh", "mesh_hull"]
