"""Orientation references ``R_d(t)`` with world angular velocity and acceleration."""

from __future__ import annotations

import abc
from collections.abc import Sequence
from typing import ClassVar, Literal, NamedTuple

import numpy as np
import pinocchio as pin

from ..exceptions import MmplanError
from ..schema import (
    NonNegativeReal,
    PositiveReal,
    Real,
    Section,
    Timing,
    Vector3,
    section_arguments,
)
from .timing import TimingLaw


class OrientationSample(NamedTuple):
    """Orientation at one instant: ``R_d`` (3, 3), ``w_d`` (3,) [rad/s] and ``w_d'`` (3,)
    [rad/s^2], both in world axes (``R_d' = [w_d]x R_d``)."""

    rotation: np.ndarray
    angular_velocity: np.ndarray
    angular_acceleration: np.ndarray


class OrientationReference(abc.ABC):
    """A twice-differentiable orientation trajectory on SO(3); a type of task files has a
    ``Config`` section and is registered in :data:`ORIENTATIONS`."""

    #: Task-file schema of an orientation section of this type.
    Config: ClassVar[type[Section]]

    @classmethod
    def from_config(cls, cfg: Section) -> OrientationReference:
        """Build from a validated section of this type (its fields, but ``type``, as
        keyword arguments)."""
        return cls(**section_arguments(cfg))

    @abc.abstractmethod
    def sample(self, t: float) -> OrientationSample:
        """``(R_d(t), w_d(t), w_d'(t))`` at time ``t`` [s]."""


def rotation_from_rpy(rpy: Sequence[float], name: str = "rpy") -> np.ndarray:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` (URDF convention), (3, 3)."""
    values = np.asarray(rpy, dtype=float)
    if values.shape != (3,) or not np.all(np.isfinite(values)):
        raise MmplanError(f"{name} must be 3 finite angles [rad], got {rpy!r}")
    return pin.rpy.rpyToMatrix(*values)


def unit_axis(axis: Sequence[float], name: str = "axis") -> np.ndarray:
    """``axis / ||axis||``; MmplanError for a zero or non-finite vector."""
    vector = np.asarray(axis, dtype=float)
    if vector.shape != (3,) or not np.all(np.isfinite(vector)) or np.linalg.norm(vector) < 1e-12:
        raise MmplanError(f"{name} must be a non-zero 3-vector, got {axis!r}")
    return vector / np.linalg.norm(vector)


class FixedOrientationConfig(Section):
    """Orientation reference of type ``fixed`` (roll, pitch, yaw about fixed x, y, z)."""

    type: Literal["fixed"] = "fixed"
    rpy: Vector3


class RotationConfig(Section):
    """Orientation reference of type ``rotation``: ``rpy`` turned about a world axis."""

    type: Literal["rotation"] = "rotation"
    rpy: Vector3 = (0.0, 0.0, 0.0)
    axis: Vector3
    angular_rate: Real


class SlerpConfig(Section):
    """Orientation reference of type ``slerp``: geodesic from ``start_rpy`` to ``end_rpy``."""

    type: Literal["slerp"] = "slerp"
    start_rpy: Vector3
    end_rpy: Vector3
    duration: PositiveReal
    start_time: NonNegativeReal = 0.0
    timing: Timing = "quintic"


class FixedOrientation(OrientationReference):
    """``R_d = R(rpy)`` for all t."""

    Config = FixedOrientationConfig

    def __init__(self, rpy: Sequence[float]):
        self.rotation = rotation_from_rpy(rpy)

    def sample(self, t: float) -> OrientationSample:
        return OrientationSample(self.rotation.copy(), np.zeros(3), np.zeros(3))


class Rotation(OrientationReference):
    """``R_d(t) = exp(w t [u]x) R(rpy)``: constant rate ``w`` [rad/s] about the world
    axis ``u`` (``w_d = w u``, ``w_d' = 0``)."""

    Config = RotationConfig

    def __init__(
        self, axis: Sequence[float], angular_rate: float, rpy: Sequence[float] = (0.0, 0.0, 0.0)
    ):
        self.axis = unit_axis(axis)
        self.angular_rate = float(angular_rate)
        self.initial = rotation_from_rpy(rpy)

    def sample(self, t: float) -> OrientationSample:
        w = self.angular_rate * self.axis
        return OrientationSample(pin.exp3(w * t) @ self.initial, w, np.zeros(3))


class Slerp(OrientationReference):
    """Geodesic from ``R0`` to ``R1`` along a timing law ``s(t)``:
    ``R_d = exp(s(t) [phi]x) R0``, ``phi = log(R1 R0^T)`` (world axes), so
    ``w_d = s' phi`` and ``w_d' = s'' phi``.

    Args:
        start_rpy, end_rpy: ``R0``, ``R1`` as roll, pitch, yaw [rad].
        duration, start_time, timing: as :class:`TimingLaw`.
    """

    Config = SlerpConfig

    def __init__(
        self,
        start_rpy: Sequence[float],
        end_rpy: Sequence[float],
        duration: float,
        start_time: float = 0.0,
        timing: str = "quintic",
    ):
        self.start = rotation_from_rpy(start_rpy, "start_rpy")
        self.end = rotation_from_rpy(end_rpy, "end_rpy")
        self.phi = pin.log3(self.end @ self.start.T)
        if np.linalg.norm(self.phi) > np.pi - 1e-6:
            raise MmplanError(
                "slerp start and end orientations are half a turn apart: the geodesic is not unique"
            )
        self.law = TimingLaw(duration, start_time, timing)

    def sample(self, t: float) -> OrientationSample:
        s, ds, dds = self.law(t)
        return OrientationSample(pin.exp3(s * self.phi) @ self.start, ds * self.phi, dds * self.phi)


#: Orientation references by the ``type`` of a pose reference's ``orientation`` section.
ORIENTATIONS: dict[str, type[OrientationReference]] = {
    "fixed": FixedOrientation,
    "rotation": Rotation,
    "slerp": Slerp,
}
