"""Reference trajectories ``d(t)``, registered by their task-file ``type`` in
:data:`REFERENCES` (orientations of a pose reference in :data:`ORIENTATIONS`)."""

from .circle import Circle, CircleConfig
from .factory import REFERENCES, build_reference
from .line import Line, LineConfig
from .orientation import (
    ORIENTATIONS,
    FixedOrientation,
    FixedOrientationConfig,
    OrientationReference,
    OrientationSample,
    Rotation,
    RotationConfig,
    Slerp,
    SlerpConfig,
)
from .point import Point, PointConfig
from .pose import (
    POSITION_REFERENCES,
    FixedPose,
    FixedPoseConfig,
    PoseReference,
    PoseReferenceConfig,
    PoseSample,
)
from .reference import Reference, ReferenceSample
from .timing import TimingLaw
from .waypoints import Waypoints, WaypointsConfig

__all__ = [
    "ORIENTATIONS",
    "POSITION_REFERENCES",
    "REFERENCES",
    "Circle",
    "CircleConfig",
    "FixedOrientationConfig",
    "FixedPoseConfig",
    "LineConfig",
    "PointConfig",
    "PoseReferenceConfig",
    "RotationConfig",
    "SlerpConfig",
    "WaypointsConfig",
    "build_reference",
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
