"""A box obstacle: ``size`` its full edge lengths [m], centred on its pose."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np

from ..schema import PositiveReal
from .obstacle import DrawnPart, PlacedObstacle, PlacedSection

if TYPE_CHECKING:
    import coal


class BoxObstacle(PlacedSection):
    type: Literal["box"] = "box"
    size: tuple[PositiveReal, PositiveReal, PositiveReal]


class Box(PlacedObstacle):
    """A box of full edge lengths ``size`` (3,) [m] along its local axes."""

    Config = BoxObstacle
    shape_kind = "box"

    def __init__(self, name: str, size, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)):
        super().__init__(name, xyz, rpy)
        self.size = tuple(float(s) for s in size)

    def shape(self, folder: Path, key: str) -> coal.CollisionGeometry:
        import coal  # loaded where a shape is built (validate may need none)

        return coal.Box(*self.size)

    def parts(self) -> list[DrawnPart]:
        return [DrawnPart("box", "box", self.size, np.eye(4))]

    def bounding_radius(self) -> float:
        return 0.5 * float(np.linalg.norm(self.size))
