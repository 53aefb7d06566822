"""A robot's collision geometry on Pinocchio's geometry module and coal.

Every ``<collision>`` element of the URDF (``<visual>`` with ``geometry="visual"``) becomes
one ``pinocchio.GeometryObject`` on the joint that moves its link, with its placement in
that joint's frame: primitives as they are (``box``, ``cylinder`` along the local z,
``sphere``), meshes as the convex hull of their vertices (``coal.Convex``, built once per
file and scale). A hull contains its mesh, so a clearance measured on hulls is a
clearance of the meshes. Mesh file names go through the viewer's sandbox
(:func:`mmplan.mesh_paths.resolve_mesh_path`): only files inside the robot's own
folders are read.

Locked joints need nothing here: mmplan writes them into the URDF it loads as fixed
joints (:mod:`mmplan.robots.loading`), so the geometry of a locked link follows the
reduced model by construction. Obstacles (:mod:`mmplan.collision.obstacles`) hang on
joint 0 (the world, a zero Jacobian).
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from ..exceptions import CollisionError, RobotLoadError, ViewerError
from ..mesh_hulls import MAX_MESH_VERTICES, load_mesh, mesh_hull  # noqa: F401 (re-exported)
from ..mesh_paths import package_dirs, resolve_mesh_path
from ..model import RobotModel
from ..platforms.wheel_geometry import load_urdf_description

#: ``geometry`` values: which URDF elements give the collision shapes.
GEOMETRY_SOURCES = ("collision", "visual")


@dataclass(frozen=True)
class CollisionObject:
    """One shape of the collision model, in the order of ``geometry_model``.

    Attributes:
        name: Unique geometry name (``<link>/<i>``, or the obstacle's name).
        link: Link that carries it (the obstacle's name for an obstacle).
        joint: Pinocchio joint that moves it (0: the world).
        kind: ``box``, ``cylinder``, ``capsule``, ``sphere``, ``convex`` (a mesh's hull)
            or ``plane`` (a half-space, obstacles only).
        obstacle: True for an obstacle of the task file.
        center: Centre of its bounding sphere in the joint frame, (3,) [m].
        radius: Radius of its bounding sphere [m] (``inf`` for a plane): the smallest
            about ``center`` that contains the shape, where known (hull vertices,
            cylinder and capsule ends), else half the diagonal of its AABB.
        ground: True for an obstacle the platform stands on (a floor plane,
            :attr:`mmplan.obstacles.Obstacle.ground`): not paired with the wheels.
    """

    name: str
    link: str
    joint: int
    kind: str
    obstacle: bool
    center: np.ndarray
    radius: float
    ground: bool = False


class CollisionModel:
    """The collision shapes of a robot (and of its obstacles) as a ``pin.GeometryModel``.

    Args:
        robot: The robot, loaded by mmplan (its URDF is the file Pinocchio loaded).
        geometry: ``collision`` (the URDF's ``<collision>`` elements) or ``visual``.
        package_dirs: Extra folders for ``package://`` names (default: the robot's
            ``source_dirs``, where a composed robot's meshes are).

    Attributes:
        geometry_model: ``pin.GeometryModel`` (one object per shape, no pairs).
        objects: :class:`CollisionObject` per geometry, same order.
        links: Every link name of the URDF, in file order.
        links_without_geometry: Links with no shape of the chosen kind.
    """

    def __init__(
        self,
        robot: RobotModel,
        geometry: str = "collision",
        package_dirs: tuple[str, ...] | None = None,
    ):
        if geometry not in GEOMETRY_SOURCES:
            raise CollisionError(
                f"collision geometry must be one of {', '.join(GEOMETRY_SOURCES)}, got {geometry!r}"
            )
        self.robot = robot
        self.geometry = geometry
        self.geometry_model = pin.GeometryModel()
        self.objects: list[CollisionObject] = []
        extra = robot.source_dirs if package_dirs is None else package_dirs
        self.links, elements = _read_elements(robot.urdf_path, geometry)
        for link, origin, shape in elements:
            self._add_link_shape(link, origin, shape, extra)
        carried = {o.link for o in self.objects}
        self.links_without_geometry = tuple(n for n in self.links if n not in carried)

    # ----------------------------------------------------------------- building
    def _add_link_shape(self, link: str, origin: np.ndarray, shape, extra) -> None:
        model = self.robot.model
        if not model.existFrame(link, pin.BODY):
            return  # a link Pinocchio merged away (none in practice)
        frame_id = model.getFrameId(link, pin.BODY)
        frame = model.frames[frame_id]
        placement = frame.placement * pin.SE3(origin[:3, :3], origin[:3, 3])
        kind, geom = self._coal_shape(link, shape, extra)
        count = sum(1 for o in self.objects if o.link == link)
        name = f"{link}/{count}"
        self.add(name, link, frame.parentJoint, placement, kind, geom, frame=frame_id)

    def _coal_shape(self, link: str, shape, extra) -> tuple[str, coal.CollisionGeometry]:
        if shape.box is not None:
            return "box", coal.Box(*map(float, shape.box.size))
        if shape.cylinder is not None:
            return "cylinder", coal.Cylinder(
                float(shape.cylinder.radius), float(shape.cylinder.length)
            )
        if shape.sphere is not None:
            return "sphere", coal.Sphere(float(shape.sphere.radius))
        if shape.mesh is not None:
            search = package_dirs(self.robot.urdf_path, extra)
            try:
                path = resolve_mesh_path(shape.mesh.filename, self.robot.urdf_path, search)
            except ViewerError as exc:
                raise CollisionError(f"link '{link}': {exc}") from None
            scale = shape.mesh.scale
            scale3 = (1.0, 1.0, 1.0) if scale is None else tuple(np.broadcast_to(scale, (3,)))
            return "convex", mesh_hull(str(path), tuple(map(float, scale3)), f"link '{link}'")
        raise CollisionError(
            f"{self.robot.source_label}: link '{link}': a {self.geometry} element without a "
            "box, cylinder, sphere or mesh"
        )

    def add(
        self,
        name: str,
        link: str,
        joint: int,
        placement: pin.SE3,
        kind: str,
        geom: coal.CollisionGeometry,
        obstacle: bool = False,
        frame: int = 0,
        ground: bool = False,
    ) -> int:
        """Add one shape (placement in joint ``joint``'s frame, ``frame`` its Pinocchio
        parent frame; ``ground``: a floor the wheels may touch); returns its index."""
        if isinstance(geom, coal.Halfspace):  # unbounded
            center, radius = np.zeros(3), float("inf")
        else:
            geom.computeLocalAABB()
            local = np.asarray(geom.aabb_center, dtype=float)
            center = placement.act(local)
            radius = float(geom.aabb_radius)  # half the AABB's diagonal
            radius = min(radius, _enclosing_radius(geom, local))
        obj = pin.GeometryObject(name, joint, frame, placement, geom)
        index = self.geometry_model.addGeometryObject(obj)
        self.objects.append(
            CollisionObject(name, link, joint, kind, obstacle, center, radius, ground)
        )
        return index

    # ----------------------------------------------------------------- queries
    @property
    def count(self) -> int:
        """Number of shapes."""
        return len(self.objects)

    def link_objects(self, link: str) -> list[int]:
        """Indices of the shapes carried by ``link`` (or obstacle ``link``)."""
        return [i for i, o in enumerate(self.objects) if o.link == link]


def _read_elements(urdf_path: str, geometry: str):
    """``(links, [(link, origin (4, 4), yourdfpy Geometry)])`` of the URDF's elements."""
    try:
        urdf = load_urdf_description(os.fspath(urdf_path))
    except RobotLoadError as exc:
        raise CollisionError(str(exc)) from None
    links = tuple(link.name for link in urdf.robot.links)
    elements = []
    for link in urdf.robot.links:
        for element in link.collisions if geometry == "collision" else link.visuals:
            origin = np.eye(4) if element.origin is None else np.asarray(element.origin, float)
            if element.geometry is not None:
                elements.append((link.name, origin, element.geometry))
    return links, elements


def hull_vertices(hull: coal.Convex) -> np.ndarray:
    """The vertices (n, 3) [m] of a convex hull in its shape's frame."""
    return np.array(hull.points(), dtype=float).reshape(-1, 3)


def _enclosing_radius(geom: coal.CollisionGeometry, center: np.ndarray) -> float:
    """Radius [m] of a sphere about ``center`` (the shape's frame, (3,)) that contains
    ``geom``: its farthest hull vertex, cylinder rim or capsule cap (about the shape's
    origin, the centre of its AABB); ``inf`` where unknown (the AABB's is used)."""
    if isinstance(geom, coal.Convex):
        return float(np.max(np.linalg.norm(hull_vertices(geom) - center, axis=1)))
    if isinstance(geom, coal.Cylinder):
        r, h = float(geom.radius), float(geom.halfLength)
        return float(np.hypot(r, h)) + float(np.linalg.norm(center))
    if isinstance(geom, coal.Capsule):
        return float(geom.radius) + float(geom.halfLength) + float(np.linalg.norm(center))
    return float("inf")
