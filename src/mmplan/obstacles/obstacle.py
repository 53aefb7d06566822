"""Obstacle interface: a shape of the task file's world that the robot keeps away from.

An obstacle type of task files is a subclass of :class:`Obstacle` with a ``Config``
section (``type: Literal["<name>"]``), registered in :data:`mmplan.obstacles.OBSTACLES`.
The rest of mmplan reads an obstacle only through this interface: the collision model
(:mod:`mmplan.collision.obstacles`) its coal :meth:`~Obstacle.shape` and world
:meth:`~Obstacle.placement`, the viewer (:mod:`mmplan.viewer.obstacles`) its
:meth:`~Obstacle.parts` (neutral :class:`DrawnPart` descriptions it turns into meshcat
geometry), its node :meth:`~Obstacle.pose` and :meth:`~Obstacle.bounding_radius`.
"""

from __future__ import annotations

import abc
from pathlib import Path
from typing import TYPE_CHECKING, ClassVar, NamedTuple

import numpy as np
import pinocchio as pin
from pydantic import Field

from ..schema import Section, Vector3, section_arguments

if TYPE_CHECKING:
    import coal

#: Colour (RGBA) the viewer draws an obstacle in.
OBSTACLE_RGBA = (0.60, 0.50, 0.40, 0.85)


class DrawnPart(NamedTuple):
    """One part of an obstacle as the viewer draws it, placed in the obstacle's node.

    Attributes:
        name: Part name (the viewer's node ``<obstacle>/<name>``).
        primitive: ``box`` (``size``: full edge lengths [m]), ``sphere`` (``size``:
            ``(radius,)`` [m]), ``cylinder`` (``size``: ``(radius, length)`` [m], along
            the local z) or ``mesh`` (``size``: the scale; ``mesh``: the file name,
            relative to the task file's folder).
        size: As ``primitive`` says.
        transform: Placement of the part in the obstacle's node, (4, 4) [m].
        mesh: The mesh file name (``mesh`` parts only).
    """

    name: str
    primitive: str
    size: tuple[float, ...]
    transform: np.ndarray
    mesh: str | None = None


class Obstacle(abc.ABC):
    """A shape fixed in the world (the controller may move it between steps,
    :meth:`mmplan.step.Controller.set_obstacle_pose`).

    Attributes:
        name: Its unique name (task file ``name``).
    """

    #: Task-file schema of an ``obstacles`` entry of this type.
    Config: ClassVar[type[Section]]
    #: Kind of its shape in the collision model (:class:`mmplan.collision.CollisionObject`).
    shape_kind: ClassVar[str]
    #: Whether it is a floor the platform stands on: its pairs with the wheels are not
    #: checked.
    ground: ClassVar[bool] = False
    #: Colour (RGBA) the viewer draws it in.
    rgba: ClassVar[tuple[float, float, float, float]] = OBSTACLE_RGBA

    name: str

    @classmethod
    def from_config(cls, cfg: Section) -> Obstacle:
        """Build from a validated section of this type (its fields, but ``type``, as
        keyword arguments)."""
        return cls(**section_arguments(cfg))

    @abc.abstractmethod
    def shape(self, folder: Path, key: str) -> coal.CollisionGeometry:
        """Its coal shape in its own frame; ``folder``: the task file's (files are read
        inside it). ConfigError names ``key`` (``obstacles[i]``) or one of its fields."""

    @abc.abstractmethod
    def placement(self) -> pin.SE3:
        """World placement of its shape's frame [m]."""

    @abc.abstractmethod
    def parts(self) -> list[DrawnPart]:
        """What the viewer draws, in the frame of its node (:meth:`pose`)."""

    def pose(self) -> np.ndarray:
        """World placement (4, 4) of the viewer's node [m] (default: :meth:`placement`)."""
        return self.placement().homogeneous

    def bounding_radius(self) -> float | None:
        """Radius [m] of a sphere about its node's origin that holds it, for the camera
        (0: its origin only; None: unbounded, left out)."""
        return 0.0


class PlacedSection(Section):
    """Name and world pose of an obstacle [m, rad]."""

    name: str = Field(min_length=1, max_length=100)
    xyz: Vector3 = (0.0, 0.0, 0.0)
    rpy: Vector3 = (0.0, 0.0, 0.0)


class PlacedObstacle(Obstacle):
    """An obstacle at the world pose ``xyz`` [m], ``rpy`` [rad] (URDF's roll, pitch, yaw)."""

    def __init__(self, name: str, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)):
        self.name = name
        self.xyz = tuple(float(v) for v in xyz)
        self.rpy = tuple(float(v) for v in rpy)

    def placement(self) -> pin.SE3:
        rotation = pin.rpy.rpyToMatrix(*self.rpy)
        return pin.SE3(rotation, np.array(self.xyz, dtype=float))


__all__ = [
    "OBSTACLE_RGBA",
    "DrawnPart",
    "Obstacle",
    "PlacedObstacle",
    "PlacedSection",
]
