"""A plane obstacle: the half-space ``normal^T x <= offset`` below it (a floor).

The viewer shows it as a square thin box of :data:`PLANE_SIZE` whose top face lies in
the plane, see-through (it is usually the floor, under the grid).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np
import pinocchio as pin
from pydantic import Field, model_validator

from ..schema import Real, Section, Vector3
from .obstacle import DrawnPart, Obstacle

if TYPE_CHECKING:
    import coal

#: Colour (RGBA) of a plane (see-through: it is usually the floor, under the grid).
PLANE_RGBA = (0.60, 0.60, 0.65, 0.25)

#: Edge length [m] and thickness [m] of the box that shows a plane.
PLANE_SIZE = 8.0
PLANE_THICKNESS = 0.01


class PlaneObstacle(Section):
    """The half-space ``normal^T x <= offset`` (``normal`` need not be unit)."""

    type: Literal["plane"] = "plane"
    name: str = Field(min_length=1, max_length=100)
    normal: Vector3 = (0.0, 0.0, 1.0)
    offset: Real = 0.0

    @model_validator(mode="after")
    def _nonzero(self) -> PlaneObstacle:
        if not math.hypot(*self.normal) > 1e-9:
            raise ValueError("normal must not be zero")
        return self


class Plane(Obstacle):
    """The half-space ``normal^T x <= offset`` [m]; it cannot be moved, and the wheels
    may touch it."""

    Config = PlaneObstacle
    shape_kind = "plane"
    ground = True
    rgba = PLANE_RGBA

    def __init__(self, name: str, normal=(0.0, 0.0, 1.0), offset: float = 0.0):
        self.name = name
        self.normal = tuple(float(v) for v in normal)
        self.offset = float(offset)

    def shape(self, folder: Path, key: str) -> coal.CollisionGeometry:
        import coal  # loaded where a shape is built (validate may need none)

        n = np.array(self.normal, dtype=float)
        norm = float(np.linalg.norm(n))
        return coal.Halfspace(n / norm, self.offset / norm)

    def placement(self) -> pin.SE3:
        """The identity: the half-space holds its own normal and offset."""
        return pin.SE3.Identity()

    def pose(self) -> np.ndarray:
        """Placement (4, 4) of the box showing it: its local z along the unit normal, its
        centre half a thickness below the plane's point nearest the origin."""
        n = np.asarray(self.normal, dtype=float)
        norm = float(np.linalg.norm(n))
        z = n / norm
        helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        x = np.cross(helper, z)
        x /= np.linalg.norm(x)
        T = np.eye(4)
        T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
        T[:3, 3] = z * (self.offset / norm) - z * (PLANE_THICKNESS / 2.0)
        return T

    def parts(self) -> list[DrawnPart]:
        return [DrawnPart("plane", "box", (PLANE_SIZE, PLANE_SIZE, PLANE_THICKNESS), np.eye(4))]

    def bounding_radius(self) -> None:
        return None
