"""An independent collision check of sampled states, on the URDF's own meshes.

It shares nothing with the constraint's geometry but the adjacency rule: Pinocchio's
own URDF reader (``pinocchio.buildGeomFromUrdf``) loads the ``<collision>`` elements,
meshes as triangle BVHs (not hulls), and coal's boolean collision test decides, pair by
pair and sample by sample, whether the shapes overlap (a distance < 0). Adjacent links
(:func:`mmplan.collision.pairs.body_graph`: same body, or parent and child bridging
bodies without shapes) and the ``skip`` link pairs are not checked. Slow (BVH against
BVH): meant for tests and reports, not for the planner's steps.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..model import RobotModel
from ..obstacles import build_obstacles
from ..robots.library import package_dirs as erd_dirs
from .pairs import body_graph


@dataclass
class CheckReport:
    """Result of :func:`check_states`.

    Attributes:
        samples: Number of states checked.
        pairs: Link pairs checked.
        contacts: ``{(link_a, link_b): [sample indices in contact]}``.
    """

    samples: int
    pairs: list[tuple[str, str]]
    contacts: dict[tuple[str, str], list[int]] = field(default_factory=dict)

    @property
    def collision_free(self) -> bool:
        return not self.contacts

    def samples_in_contact(self) -> list[int]:
        """Sorted indices of the samples with at least one contact."""
        return sorted({i for hits in self.contacts.values() for i in hits})


def urdf_geometry(robot: RobotModel, package_dirs: Sequence[str] = ()) -> pin.GeometryModel:
    """The URDF's collision geometry as Pinocchio reads it (meshes as BVHs)."""
    dirs = [*package_dirs, *robot.source_dirs, *erd_dirs()]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return pin.buildGeomFromUrdf(robot.model, robot.urdf_path, pin.COLLISION, package_dirs=dirs)


def check_states(
    robot: RobotModel,
    states: Iterable[np.ndarray],
    skip: Iterable[Sequence[str]] = (),
    package_dirs: Sequence[str] = (),
    obstacles: Sequence = (),
    folder: str | os.PathLike[str] = ".",
    ground: Iterable[str] = (),
) -> CheckReport:
    """Check every state (mmplan coordinates, (nv,) each) for self-collision and, with
    ``obstacles`` (validated task-file entries, mesh paths under ``folder``), for
    collision with them; ``ground``: links that may touch a plane (the wheels)."""
    model = robot.model
    gm = urdf_geometry(robot, package_dirs)
    link_of = [model.frames[g.parentFrame].name for g in gm.geometryObjects]
    joints = [g.parentJoint for g in gm.geometryObjects]
    graph = body_graph(model, set(joints))
    skipped = {frozenset(p) for p in skip}
    names: list[tuple[str, str]] = []
    for a in range(len(joints)):
        for b in range(a + 1, len(joints)):
            ja, jb = joints[a], joints[b]
            pair = frozenset((link_of[a], link_of[b]))
            if ja == jb or jb in graph.get(ja, ()) or pair in skipped:
                continue
            gm.addCollisionPair(pin.CollisionPair(a, b))
            names.append((link_of[a], link_of[b]))
    names += _add_obstacles(gm, link_of, obstacles, Path(folder), set(ground), skipped)
    data, gd = model.createData(), pin.GeometryData(gm)
    report = CheckReport(0, names)
    for i, q in enumerate(states):
        report.samples += 1
        pin.computeCollisions(model, data, gm, gd, robot.to_pinocchio(np.asarray(q, float)), False)
        for k, result in enumerate(gd.collisionResults):
            if result.isCollision():
                report.contacts.setdefault(names[k], []).append(i)
    return report


def _add_obstacles(gm, link_of, obstacles, folder: Path, ground: set, skipped: set) -> list:
    """Obstacles as world shapes of ``gm``, paired with every robot shape; their names."""
    robot_shapes = len(link_of)
    names = []
    for i, obstacle in enumerate(build_obstacles(obstacles)):
        geom = obstacle.shape(folder, f"obstacles[{i}]")
        placement = obstacle.placement()
        index = gm.addGeometryObject(pin.GeometryObject(obstacle.name, 0, 0, placement, geom))
        for a in range(robot_shapes):
            link = link_of[a]
            if (obstacle.ground and link in ground) or frozenset((link, obstacle.name)) in skipped:
                continue
            gm.addCollisionPair(pin.CollisionPair(a, index))
            names.append((obstacle.name, link))
    return names
