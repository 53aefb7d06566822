"""Reference trajectories ``d(t)``."""

from .circle import Circle
from .line import Line
from .orientation import (
    FixedOrientation,
    OrientationReference,
    OrientationSample,
    Rotation,
    Slerp,
)
from .point import Point
from .pose import FixedPose, PoseReference, PoseSample
from .reference import Reference, ReferenceSample
from .timing import TimingLaw
from .waypoints import Waypoints

__all__ = [
    "Circle",
    "FixedOrientation",
    "FixedPose",
    "Line",
    "OrientationReference",
    "OrientationSample",
    "Point",
    "PoseReference",
    "PoseSample",
    "Reference",
    "ReferenceSample",
    "Rotation",
    "Slerp",
    "TimingLaw",
    "Waypoints",
]
