"""A sphere obstacle of ``radius`` [m] about its position."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np

from ..schema import PositiveReal
from .obstacle import DrawnPart, PlacedObstacle, PlacedSection

if TYPE_CHECKING:
    import coal


class SphereObstacle(PlacedSection):
    type: Literal["sphere"] = "sphere"
    radius: PositiveReal


class Sphere(PlacedObstacle):
    """A sphere of ``radius`` [m]."""

    Config = SphereObstacle
    shape_kind = "sphere"

    def __init__(self, name: str, radius: float, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)):
        super().__init__(name, xyz, rpy)
        self.radius = float(radius)

    def shape(self, folder: Path, key: str) -> coal.CollisionGeometry:
        import coal  # loaded where a shape is built (validate may need none)

        return coal.Sphere(self.radius)

    def parts(self) -> list[DrawnPart]:
        return [DrawnPart("sphere", "sphere", (self.radius,), np.eye(4))]

    def bounding_radius(self) -> float:
        return self.radius
