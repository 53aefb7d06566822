"""Reference objects from the ``reference`` section of a task file (by its ``type``)."""

from __future__ import annotations

from ..exceptions import MmplanError
from .circle import Circle
from .line import Line
from .orientation import FixedOrientation, OrientationReference, Rotation, Slerp
from .point import Point
from .pose import FixedPose, PoseReference
from .reference import Reference
from .waypoints import Waypoints


def build_reference(cfg) -> Reference:
    """:class:`Reference` of a validated reference section (circle, line, waypoints,
    point, pose, fixed_pose)."""
    kind = cfg.type
    if kind == "circle":
        return Circle(cfg.center, cfg.radius, cfg.angular_rate, cfg.phase, cfg.axes)
    if kind == "line":
        return Line(cfg.start, cfg.end, cfg.duration, cfg.start_time, cfg.timing)
    if kind == "waypoints":
        return Waypoints(cfg.points, cfg.times, cfg.interpolation, cfg.timing)
    if kind == "point":
        return Point(cfg.position)
    if kind == "pose":
        return PoseReference(build_reference(cfg.position), build_orientation(cfg.orientation))
    if kind == "fixed_pose":
        return FixedPose(cfg.xyz, cfg.rpy)
    raise MmplanError(f"unknown reference type '{kind}'")


def build_orientation(cfg) -> OrientationReference:
    """:class:`OrientationReference` of an orientation section (fixed, rotation, slerp)."""
    kind = cfg.type
    if kind == "fixed":
        return FixedOrientation(cfg.rpy)
    if kind == "rotation":
        return Rotation(cfg.axis, cfg.angular_rate, cfg.rpy)
    if kind == "slerp":
        return Slerp(cfg.start_rpy, cfg.end_rpy, cfg.duration, cfg.start_time, cfg.timing)
    raise MmplanError(f"unknown orientation reference type '{kind}'")
