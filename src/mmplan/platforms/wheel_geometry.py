"""Wheel radius and half axle as a URDF describes them (cylinders on the wheel links)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from ..exceptions import PlatformError, RobotLoadError
from ..model import RobotModel
from ..robots.urdf_tree import read_urdf
from .platform import RADIUS_KEY, WHEELS_KEY

if TYPE_CHECKING:
    import yourdfpy


@dataclass(frozen=True)
class UrdfWheelGeometry:
    """What the URDF says: each wheel's cylinder radius [m] (None if it has no cylinder
    about the joint axis) and half the distance between the wheel joints' origins (the
    wheel centres), as placed at the neutral configuration [m]."""

    radii: tuple[float | None, ...]
    half_axle: float

    @property
    def radius(self) -> float | None:
        """Common radius, or None when a wheel has none or they differ by > 0.1 mm."""
        if any(r is None for r in self.radii):
            return None
        radii = [float(r) for r in self.radii if r is not None]
        return radii[0] if max(radii) - min(radii) < 1e-4 else None


def load_urdf_description(urdf_path: str, filename_handler=None) -> yourdfpy.URDF:
    """Parse a URDF's structure (no meshes) with yourdfpy; RobotLoadError names the file.

    ``filename_handler``: yourdfpy's mesh-name hook (default: yourdfpy's own). The file
    is read strictly and its tree checked first (:func:`mmplan.robots.urdf_tree.read_urdf`),
    since yourdfpy recovers from malformed XML."""
    import yourdfpy

    read_urdf(urdf_path)
    options = {} if filename_handler is None else {"filename_handler": filename_handler}
    try:
        return yourdfpy.URDF.load(
            urdf_path,
            build_scene_graph=False,
            load_meshes=False,
            build_collision_scene_graph=False,
            load_collision_meshes=False,
            **options,
        )
    except Exception as exc:
        raise RobotLoadError(f"{urdf_path}: URDF does not parse: {exc}") from None


def wheel_cylinder_radius(urdf: Any, joint_name: str) -> float | None:
    """Radius of the largest cylinder on the joint's child link whose axis is the joint
    axis (visual or collision); None when there is none. ``urdf``: a yourdfpy.URDF or a
    :class:`mmplan.robots.urdf_tree.UrdfTree` (the same ``joint_map`` / ``link_map``)."""
    joint = urdf.joint_map[joint_name]
    link = urdf.link_map[joint.child]
    axis = np.asarray(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=float)
    axis = axis / np.linalg.norm(axis)
    best = None
    for element in list(link.visuals) + list(link.collisions):
        cylinder = element.geometry.cylinder if element.geometry is not None else None
        if cylinder is None:
            continue
        origin = element.origin if element.origin is not None else np.eye(4)
        cylinder_axis = origin[:3, 2]  # a URDF cylinder's axis is its local z
        if abs(abs(float(cylinder_axis @ axis)) - 1.0) < 1e-3:
            best = max(best or 0.0, float(cylinder.radius))
    return best


def read_wheel_geometry(model: RobotModel, wheels: Sequence[str]) -> UrdfWheelGeometry:
    """Wheel radii from the URDF's cylinders and the half axle from the wheel joints'
    placements at the neutral configuration."""
    urdf = read_urdf(model.urdf_path)  # no yourdfpy: `mmplan validate` stays fast
    radii = tuple(wheel_cylinder_radius(urdf, w) for w in wheels)
    data = model.model.createData()
    pin.forwardKinematics(model.model, data, pin.neutral(model.model))
    centres = [data.oMi[model.model.getJointId(w)].translation for w in wheels]
    half_axle = 0.5 * float(np.linalg.norm(centres[0] - centres[-1]))
    return UrdfWheelGeometry(radii, half_axle)


def geometry_mismatches(
    model: RobotModel,
    wheels: Sequence[str],
    wheel_radius: float,
    half_axle: float,
    tolerance: float = 1e-4,
) -> list[str]:
    """Messages for each number that disagrees with the URDF by more than ``tolerance`` [m]."""
    urdf = read_wheel_geometry(model, wheels)
    messages = []
    for name, r in zip(wheels, urdf.radii, strict=True):
        if r is not None and abs(r - wheel_radius) > tolerance:
            messages.append(
                f"wheel_radius {wheel_radius:g} m differs from the {r:g} m cylinder of wheel "
                f"'{name}' in {model.source_label}"
            )
    if abs(urdf.half_axle - half_axle) > tolerance:
        messages.append(
            f"half_axle {half_axle:g} m differs from {urdf.half_axle:g} m, half the distance "
            f"between wheels {', '.join(wheels)} in {model.source_label}"
        )
    return messages


def wheel_axis_signs(
    model: RobotModel, wheels: Sequence[str], theta: str = "theta", tolerance: float = 1e-6
) -> tuple[float, ...]:
    """Sign of each wheel joint's axis along the platform's y axis: +1 when the axis is
    ``+y`` (a positive angle rolls forward), -1 when it is ``-y`` (the URDF convention of
    many left wheels: a positive angle rolls backward).

    The axis is the joint's world angular velocity per unit rate at the neutral
    configuration (Pinocchio's Jacobian column), expressed in the frame of joint
    ``theta`` (the platform frame: x forward, z up).

    Raises:
        PlatformError: a wheel axis that is not along the platform's y axis (it names the
            joint and the axis).
    """
    pin_model = model.model
    data = pin_model.createData()
    q = pin.neutral(pin_model)
    pin.computeJointJacobians(pin_model, data, q)
    R = data.oMi[pin_model.getJointId(theta)].rotation
    signs = []
    for name in wheels:
        joint_id = pin_model.getJointId(name)
        J = pin.getJointJacobian(pin_model, data, joint_id, pin.LOCAL_WORLD_ALIGNED)
        axis = R.T @ J[3:, pin_model.joints[joint_id].idx_v]
        axis = axis / np.linalg.norm(axis)
        if abs(abs(axis[1]) - 1.0) > tolerance:
            raise PlatformError(
                f"wheel joint '{name}' of {model.source_label}: axis "
                f"{np.round(axis, 6).tolist()} in the platform frame ('{theta}') is not along "
                "its y axis",
                key=WHEELS_KEY,
            )
        signs.append(1.0 if axis[1] > 0 else -1.0)
    return tuple(signs)


def check_wheel_radius(
    model: RobotModel, wheels: Sequence[str], wheel_radius: float, tolerance: float = 1e-4
) -> None:
    """PlatformError when ``wheel_radius`` [m] differs by more than ``tolerance`` from the
    cylinder (about the joint axis) of a wheel link that has one.

    The no-slip check (:func:`mmplan.platforms.differential_drive.rolling_slip`) puts the
    contact point ``r`` below the wheel centre with the configured ``r``, so it cannot see
    a wrong radius; this makes a wrong radius an error, as a wrong half axle is."""
    urdf = read_wheel_geometry(model, wheels)
    for name, r in zip(wheels, urdf.radii, strict=True):
        if r is not None and abs(r - wheel_radius) > tolerance:
            raise PlatformError(
                f"wheel_radius {wheel_radius:g} m differs from the {r:g} m cylinder of wheel "
                f"'{name}' in {model.source_label}: the wheels would slip; omit wheel_radius "
                "to use the URDF's",
                key=RADIUS_KEY,
            )
