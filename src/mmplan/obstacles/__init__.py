"""Obstacles of a task file's ``obstacles`` list (world shapes the robot keeps away
from), registered by their ``type`` in :data:`OBSTACLES`: box, cylinder, capsule, sphere,
mesh and plane. Each is a :class:`Obstacle` with its ``Config`` section; the collision
model reads its coal shape and placement, the viewer its drawn parts."""

from .box import Box, BoxObstacle
from .capsule import Capsule, CapsuleObstacle
from .cylinder import Cylinder, CylinderObstacle
from .mesh import Mesh, MeshObstacle
from .obstacle import OBSTACLE_RGBA, DrawnPart, Obstacle, PlacedObstacle, PlacedSection
from .plane import PLANE_RGBA, PLANE_SIZE, PLANE_THICKNESS, Plane, PlaneObstacle
from .registry import OBSTACLES, build_obstacle, build_obstacles
from .sphere import Sphere, SphereObstacle

__all__ = [
    "OBSTACLES",
    "OBSTACLE_RGBA",
    "PLANE_RGBA",
    "PLANE_SIZE",
    "PLANE_THICKNESS",
    "Box",
    "BoxObstacle",
    "Capsule",
    "CapsuleObstacle",
    "Cylinder",
    "CylinderObstacle",
    "DrawnPart",
    "Mesh",
    "MeshObstacle",
    "Obstacle",
    "PlacedObstacle",
    "PlacedSection",
    "Plane",
    "PlaneObstacle",
    "Sphere",
    "SphereObstacle",
    "build_obstacle",
    "build_obstacles",
]
