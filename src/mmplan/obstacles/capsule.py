"""A capsule obstacle along its local z: ``radius`` [m], ``length`` [m] without its caps."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np

from ..schema import PositiveReal
from .cylinder import Cylinder
from .obstacle import DrawnPart, PlacedSection

if TYPE_CHECKING:
    import coal


class CapsuleObstacle(PlacedSection):
    type: Literal["capsule"] = "capsule"
    radius: PositiveReal
    length: PositiveReal


class Capsule(Cylinder):
    """A cylinder of ``radius`` and ``length`` [m] along its local z with a hemisphere at
    each end (drawn as a cylinder and two spheres)."""

    Config = CapsuleObstacle  # type: ignore[assignment]
    shape_kind = "capsule"

    def shape(self, folder: Path, key: str) -> coal.CollisionGeometry:
        import coal  # loaded where a shape is built (validate may need none)

        return coal.Capsule(self.radius, self.length)

    def parts(self) -> list[DrawnPart]:
        parts = super().parts()
        for end, sign in (("cap_top", 1.0), ("cap_bottom", -1.0)):
            T = np.eye(4)
            T[2, 3] = sign * self.length / 2.0
            parts.append(DrawnPart(end, "sphere", (self.radius,), T))
        return parts
