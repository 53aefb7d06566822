"""A cylinder obstacle along its local z: ``radius``, ``length`` [m], centred on its pose."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np

from ..schema import PositiveReal
from .obstacle import DrawnPart, PlacedObstacle, PlacedSection

if TYPE_CHECKING:
    import coal


class CylinderObstacle(PlacedSection):
    type: Literal["cylinder"] = "cylinder"
    radius: PositiveReal
    length: PositiveReal


class Cylinder(PlacedObstacle):
    """A cylinder of ``radius`` and ``length`` [m] along its local z."""

    Config = CylinderObstacle
    shape_kind = "cylinder"

    def __init__(
        self, name: str, radius: float, length: float, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)
    ):
        super().__init__(name, xyz, rpy)
        self.radius, self.length = float(radius), float(length)

    def shape(self, folder: Path, key: str) -> coal.CollisionGeometry:
        import coal  # loaded where a shape is built (validate may need none)

        return coal.Cylinder(self.radius, self.length)

    def parts(self) -> list[DrawnPart]:
        return [DrawnPart("cylinder", "cylinder", (self.radius, self.length), np.eye(4))]

    def bounding_radius(self) -> float:
        return self.radius + 0.5 * self.length
