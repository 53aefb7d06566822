"""Pose references: a position reference and an orientation reference (6-D tasks)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Annotated, Any, ClassVar, Literal, NamedTuple

import numpy as np
import pinocchio as pin

from ..exceptions import MmplanError
from ..schema import ByRegistry, Section, Vector3, section_arguments
from .circle import Circle
from .line import Line
from .orientation import ORIENTATIONS, FixedOrientation, OrientationReference
from .point import Point
from .reference import Reference, ReferenceSample
from .waypoints import Waypoints

#: Position references by type: the task file's ``reference`` types of a point's path,
#: and what the ``position`` of a pose reference may be.
POSITION_REFERENCES: dict[str, type[Reference]] = {
    "circle": Circle,
    "line": Line,
    "waypoints": Waypoints,
    "point": Point,
}


class PoseReferenceConfig(Section):
    """``reference`` of type ``pose``: a position and an orientation reference."""

    type: Literal["pose"] = "pose"
    position: Annotated[Any, ByRegistry(POSITION_REFERENCES, "circle", "position reference")]
    orientation: Annotated[Any, ByRegistry(ORIENTATIONS, None, "orientation reference")]


class FixedPoseConfig(Section):
    """``reference`` of type ``fixed_pose``: a constant position and orientation."""

    type: Literal["fixed_pose"] = "fixed_pose"
    xyz: Vector3
    rpy: Vector3 = (0.0, 0.0, 0.0)


class PoseSample(NamedTuple):
    """Pose at one instant: position ``p_d`` (3,) [m] with ``p_d'``, ``p_d''`` and the
    orientation ``R_d`` (3, 3) with world ``w_d``, ``w_d'``."""

    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    rotation: np.ndarray
    angular_velocity: np.ndarray
    angular_acceleration: np.ndarray


class PoseReference(Reference):
    """``(p_d(t), R_d(t))``. As a :class:`Reference` of dimension 6 it samples
    ``(p_d, log(R_d))``, ``(p_d', w_d)``, ``(p_d'', w_d')`` (the recorded reference
    columns ``d_1..d_6``; the rotation vector is for display, the pose task uses
    :meth:`sample_pose`).

    Args:
        position: A 3-D position reference.
        orientation: An orientation reference.
    """

    Config: ClassVar[type[Section]] = PoseReferenceConfig
    dim = 6

    def __init__(self, position: Reference, orientation: OrientationReference):
        if position.dim != 3:
            raise MmplanError(
                f"a pose reference needs a 3-D position reference, got dimension {position.dim}"
            )
        self.position = position
        self.orientation = orientation

    @classmethod
    def from_config(cls, cfg: PoseReferenceConfig) -> PoseReference:  # type: ignore[override]
        """The position and orientation references of a ``pose`` section, by their type."""
        position = POSITION_REFERENCES[cfg.position.type].from_config(cfg.position)
        return cls(position, ORIENTATIONS[cfg.orientation.type].from_config(cfg.orientation))

    def sample_pose(self, t: float) -> PoseSample:
        p, dp, ddp = self.position.sample(t)
        R, w, dw = self.orientation.sample(t)
        return PoseSample(p, dp, ddp, R, w, dw)

    def sample(self, t: float) -> ReferenceSample:
        p, dp, ddp, R, w, dw = self.sample_pose(t)
        return ReferenceSample(
            np.concatenate([p, pin.log3(R)]), np.concatenate([dp, w]), np.concatenate([ddp, dw])
        )


class FixedPose(PoseReference):
    """A constant pose: position ``xyz`` [m], orientation ``rpy`` [rad]."""

    Config = FixedPoseConfig

    @classmethod
    def from_config(cls, cfg: Section) -> FixedPose:
        return cls(**section_arguments(cfg))

    def __init__(self, xyz: Sequence[float], rpy: Sequence[float] = (0.0, 0.0, 0.0)):
        position = np.asarray(xyz, dtype=float)
        if position.shape != (3,):
            raise MmplanError(f"fixed pose xyz must be 3 numbers, got {position.tolist()}")
        super().__init__(Point(position), FixedOrientation(rpy))
