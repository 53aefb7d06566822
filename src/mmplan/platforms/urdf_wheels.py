"""What a URDF says about wheels beyond a differential drive: joint placements in the
platform frame, joint axes, and wheel cylinders rigidly attached to a joint's body.

Everything is read at the neutral configuration: Pinocchio's placements of the joint
frames (``oMi``), expressed in the frame of the heading joint ``theta`` (the platform
frame: x forward, z up), and yourdfpy's cylinders (a URDF cylinder's axis is its local z).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..exceptions import MmplanError, PlatformError
from ..model import RobotModel
from .platform import RADIUS_KEY
from .wheel_geometry import load_urdf_description, wheel_cylinder_radius

#: Tolerance of "horizontal", "vertical", "parallel" and "coaxial" [m or unit vectors].
GEOMETRY_TOLERANCE = 1e-6


@dataclass(frozen=True)
class PlacedJoint:
    """A joint's frame in the platform frame at the neutral configuration.

    Attributes:
        name: Joint name.
        origin: Frame origin, (3,) [m].
        rotation: Frame orientation, (3, 3).
        axis: Joint axis in the platform frame, (3,) unit (a prismatic joint's direction).
    """

    name: str
    origin: np.ndarray
    rotation: np.ndarray
    axis: np.ndarray


@dataclass(frozen=True)
class RigidWheel:
    """A cylinder fixed to a joint's body (a wheel that does not spin as a joint).

    Attributes:
        link: Link that carries it.
        centre: Cylinder centre in the joint's frame, (3,) [m].
        axis: Cylinder axis in the joint's frame, (3,) unit.
        radius: Cylinder radius [m].
    """

    link: str
    centre: np.ndarray
    axis: np.ndarray
    radius: float


def place_joints(model: RobotModel, names: Iterable[str], theta: str) -> list[PlacedJoint]:
    """Placement and axis of each joint in the frame of ``theta`` (neutral configuration)."""
    pm, data = model.model, model.model.createData()
    q = pin.neutral(pm)
    pin.computeJointJacobians(pm, data, q)
    frame = data.oMi[pm.getJointId(theta)]
    out = []
    for name in names:
        jid = pm.getJointId(name)
        placement = frame.actInv(data.oMi[jid])
        local = pin.getJointJacobian(pm, data, jid, pin.ReferenceFrame.LOCAL)
        motion = local[3:, pm.joints[jid].idx_v]  # rotation axis; a prismatic joint's is 0
        if np.linalg.norm(motion) < 1e-12:
            motion = local[:3, pm.joints[jid].idx_v]
        axis = placement.rotation @ (motion / np.linalg.norm(motion))
        out.append(PlacedJoint(name, placement.translation.copy(), placement.rotation.copy(), axis))
    return out


def wheel_joints(model: RobotModel, exclude: Iterable[str]) -> list[tuple[str, float]]:
    """Continuous joints (not in ``exclude``) whose child link carries a cylinder about
    the joint axis, with that radius [m], in the order of ``q``."""
    urdf = load_urdf_description(model.urdf_path)
    excluded = set(exclude)
    found = []
    for name in model.continuous:
        if name in excluded or name not in urdf.joint_map:
            continue
        radius = wheel_cylinder_radius(urdf, name)
        if radius is not None:
            found.append((name, radius))
    return found


def joints_below(model: RobotModel, joint: str) -> list[str]:
    """Movable joints in the subtree of ``joint`` (Pinocchio's tree)."""
    pm = model.model
    jid = pm.getJointId(joint)
    return [pm.names[j] for j in range(jid + 1, pm.njoints) if jid in _ancestors(pm, j)]


def _ancestors(pm: pin.Model, j: int) -> set[int]:
    out = set()
    while j > 0:
        j = pm.parents[j]
        out.add(j)
    return out


def rigid_wheels(model: RobotModel, joint: str) -> list[RigidWheel]:
    """Cylinders on the links fixed to the child link of ``joint`` (through fixed joints
    only), one per centre (the larger of a visual and its collision), in that joint's
    frame."""
    urdf = load_urdf_description(model.urdf_path)
    if joint not in urdf.joint_map:
        raise PlatformError(f"joint '{joint}' is not a joint of {model.urdf_path}")
    out: list[RigidWheel] = []
    stack = [(urdf.joint_map[joint].child, np.eye(4))]
    while stack:
        link_name, T = stack.pop()
        link = urdf.link_map[link_name]
        for element in list(link.visuals) + list(link.collisions):
            cylinder = element.geometry.cylinder if element.geometry is not None else None
            if cylinder is None:
                continue
            origin = T @ (element.origin if element.origin is not None else np.eye(4))
            wheel = RigidWheel(
                link_name, origin[:3, 3].copy(), origin[:3, 2].copy(), float(cylinder.radius)
            )
            same = [i for i, w in enumerate(out) if np.linalg.norm(w.centre - wheel.centre) < 1e-9]
            if not same:
                out.append(wheel)
            elif wheel.radius > out[same[0]].radius:  # a visual and its collision: the larger
                out[same[0]] = wheel
        for child in urdf.robot.joints:
            if child.parent == link_name and child.type == "fixed":
                origin = child.origin if child.origin is not None else np.eye(4)
                stack.append((child.child, T @ origin))
    return out


def horizontal(vector: np.ndarray, what: str, key: str | None = None) -> np.ndarray:
    """The unit (x, y) of a 3-vector that must lie in the floor plane; PlatformError
    (under task-file ``key``) else."""
    v = np.asarray(vector, dtype=float)
    if abs(v[2]) > GEOMETRY_TOLERANCE * max(1.0, float(np.linalg.norm(v))):
        raise PlatformError(f"{what} {np.round(v, 6).tolist()} is not horizontal", key=key)
    return v[:2] / np.linalg.norm(v[:2])


def cross2(a: np.ndarray, b: np.ndarray) -> float:
    """z of the cross product of two planar vectors, ``a_x b_y - a_y b_x``."""
    return float(a[0] * b[1] - a[1] * b[0])


def rotate_z(v: np.ndarray) -> np.ndarray:
    """``z x v`` for planar ``v``, (2,): ``v`` turned a quarter turn counter-clockwise."""
    return np.array((-v[1], v[0]))


def rot2(angle: float) -> np.ndarray:
    """Planar rotation matrix ``Rz(angle)``, (2, 2)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def unconstrained_wheels(model, found, wheels) -> list[str]:
    """A note naming the wheel-like joints (``found``: continuous joints carrying a
    cylinder about their axis) that are not among the plugin's ``wheels``: no row
    constrains them, so they are planned as arm coordinates and, if they touch the floor,
    slide (naming 3 of a mecanum base's 4 wheels). Empty when every one is a wheel."""
    free = [name for name in found if name not in wheels]
    if not free:
        return []
    return [
        f"wheel-like joint(s) {free} of {model.source_label} are not in platform.wheels: no "
        "row constrains them (planned as arm coordinates); if they touch the floor they slide"
    ]


def wheel_radius(
    model: RobotModel,
    wheels: tuple[str, ...],
    found: Mapping[str, float | None],
    configured: float | None,
) -> float:
    """The wheels' common radius [m]: ``configured`` (platform.wheel_radius) checked
    against every wheel's URDF cylinder about its axis (``found``: joint -> radius or
    None), else that cylinder radius. A mismatch is an error, since the rolling check
    against the URDF cannot see a wrong radius."""
    radii = [found.get(name) for name in wheels]
    radius = configured
    if radius is None:
        known = [r for r in radii if r is not None]
        if len(known) != len(wheels) or max(known) - min(known) > 1e-4:
            raise MmplanError(
                f"wheel_radius not given and wheels {list(wheels)} carry no common "
                "cylinder about their axis in the URDF",
                key=RADIUS_KEY,
            )
        radius = known[0]
    for name, r in zip(wheels, radii, strict=True):
        if r is not None and abs(r - radius) > 1e-4:
            raise PlatformError(
                f"wheel_radius {radius:g} m differs from the {r:g} m cylinder of wheel "
                f"'{name}' in {model.source_label}: the wheels would slip; omit "
                "wheel_radius to use the URDF's",
                key=RADIUS_KEY,
            )
    return radius
