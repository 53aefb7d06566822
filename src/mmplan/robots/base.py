"""A differential-drive base as URDF: planar coordinates, two wheels, a body box.

The chain is the one of ``robots/unicycle_scara.urdf`` (Pajak 2015, Section 4)::

    world -x_c (prismatic, x)-> x_link -y_c (prismatic, y)-> y_link
          -theta (continuous, z)-> base_link
    base_link -phi_1 (continuous, +y, at y = -a, z = r)-> wheel_right
    base_link -phi_2 (continuous, +y, at y = +a, z = r)-> wheel_left

``base_link`` lies on the floor under the axle midpoint, x forward, z up, so that both
wheels roll forward for positive ``phi_1', phi_2'`` and ``theta' = r/(2a) (phi_1' - phi_2')``
(the Pfaffian matrix of :class:`mmplan.platforms.DifferentialDrive`).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import yourdfpy

from ..exceptions import WheeledBaseError
from .urdf_write import format_number, format_numbers

#: Coordinate (joint) names of the base, in Pinocchio's order.
BASE_JOINTS = ("x_c", "y_c", "theta", "phi_1", "phi_2")
#: Link names of the base; arm links with these names are renamed when mounting.
BASE_LINKS = ("world", "x_link", "y_link", "base_link", "wheel_right", "wheel_left")
#: Material names of the base.
BASE_MATERIALS = ("mmplan_body", "mmplan_wheel", "mmplan_joint")
#: Name of the fixed joint base_link -> arm root. urdfdom (hence Pinocchio) orders the
#: children of a link by joint name, so this name must sort after the wheels' (``phi_*``)
#: for the base's coordinates to come before the arm's in ``q``.
MOUNT_JOINT = "platform_arm_mount"


def check_positive(**numbers: float) -> None:
    """Raise WheeledBaseError naming the first of ``numbers`` that is not a positive number."""
    for key, value in numbers.items():
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise WheeledBaseError(f"base {key} must be a positive number, got {value!r}")


def check_body_fits(width: float, half_axle: float, wheel_width: float) -> None:
    """Raise WheeledBaseError when a body ``width`` [m] does not fit between wheels at
    ``y = +-half_axle`` of width ``wheel_width``."""
    inner = half_axle - 0.5 * wheel_width
    if width / 2 > inner + 1e-12:
        raise WheeledBaseError(
            f"base body width {width} m does not fit between the wheels "
            f"(inner faces at +/-{inner:g} m)"
        )


class BodyOnWheels:
    """The body box of a wheeled base and where an arm goes on it (a mixin of the base
    descriptions; needs ``body_size``, ``body_offset`` and ``body_elevation``)."""

    body_size: tuple[float, float, float]
    body_offset: float
    body_elevation: float

    @property
    def body_top(self) -> float:
        """Height of the body's top face above the floor [m]."""
        return self.body_elevation + self.body_size[2]

    def default_mount(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """``(xyz, rpy)`` of an arm on the body's top, a quarter of its length ahead of
        the body's centre."""
        return ((self.body_offset + 0.25 * self.body_size[0], 0.0, self.body_top), (0.0, 0.0, 0.0))


class WheeledBase(BodyOnWheels, ABC):
    """What composing reads of a base built by mmplan (:func:`mmplan.robots.mount_arm`):
    its coordinate, link and material names, its URDF parts and its header comment. The
    arm hangs from ``base_link`` by :data:`MOUNT_JOINT`.

    Attributes:
        name: Name of the base (the composed robot is ``<arm>_<name>``).
        joints: Coordinates of the base, in Pinocchio's order.
        links: Link names of the base (arm links with these names are prefixed).
        materials: Material names of the base (the arm's of these names are dropped).
        kind: What the header calls the base ("a differential-drive base").
    """

    name: str
    joints: tuple[str, ...]
    links: tuple[str, ...]
    materials: tuple[str, ...] = BASE_MATERIALS
    kind: str

    @abstractmethod
    def robot(self) -> yourdfpy.Robot:
        """The base alone: links, joints (planar chain first) and materials."""

    @abstractmethod
    def header_lines(self) -> list[str]:
        """The coordinate lines of the header, then one ``Base:`` line of its numbers."""

    def header(
        self,
        name: str,
        where: str,
        arm_joints: Sequence[str],
        pose: tuple[Sequence[float], Sequence[float]],
        locked: Mapping[str, float],
    ) -> str:
        """Header comment of a composed URDF: ``name`` of the robot, ``where`` the arm
        comes from, its coordinates in Pinocchio's order, the mount ``pose`` (xyz [m],
        rpy [rad]) and the ``locked`` postures [rad or m]."""
        xyz, rpy = pose
        lines = self.header_lines()
        locks = ", ".join(f"{k} = {format_number(v)}" for k, v in sorted(locked.items()))
        return "\n".join(
            [
                "",
                f"  {name}: {where} mounted on {self.kind} by mmplan.robots.mount_arm.",
                "  Generalised coordinates, in Pinocchio's order:",
                *lines[:-1],
                f"    arm [rad/m]    {', '.join(arm_joints)}",
                lines[-1],
                f"  Mount ({MOUNT_JOINT}): xyz = {format_numbers(xyz)}, "
                f"rpy = {format_numbers(rpy)}.",
                f"  Locked joints: {locks or 'none'}.",
                "  Meshes: package://example-robot-data/... resolve against mmplan.robots.package_dirs().",  # noqa: E501
                "",
            ]
        )


@dataclass(frozen=True)
class BaseDescription(WheeledBase):
    """Geometry of a differential-drive base [m, kg].

    Attributes:
        wheel_radius: ``r``.
        half_axle: ``a``, half the distance between the wheel mid-planes.
        wheel_width: Width of each wheel cylinder.
        body_size: Body box ``(length, width, height)``.
        body_offset: x of the body centre in ``base_link`` (forward of the axle).
        body_elevation: Height of the body's underside above the floor.
        body_mass: Mass of the body (for a complete URDF; the kinematics ignore it).
        wheel_mass: Mass of one wheel.
        name: Name of the composed robot.
    """

    wheel_radius: float = 0.1
    half_axle: float = 0.25
    wheel_width: float = 0.04
    body_size: tuple[float, float, float] = (0.6, 0.4, 0.2)
    body_offset: float = 0.1
    body_elevation: float = 0.05
    body_mass: float = 30.0
    wheel_mass: float = 1.0
    name: str = "diffdrive"

    def __post_init__(self) -> None:
        numbers = {
            "wheel_radius": self.wheel_radius,
            "half_axle": self.half_axle,
            "wheel_width": self.wheel_width,
            "body_mass": self.body_mass,
            "wheel_mass": self.wheel_mass,
            **{f"body_size[{i}]": v for i, v in enumerate(self.body_size)},
        }
        check_positive(**numbers)
        if len(self.body_size) != 3:
            raise WheeledBaseError(
                f"base body_size must be (length, width, height), got {self.body_size}"
            )
        for key in ("body_offset", "body_elevation"):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise WheeledBaseError(f"base {key} must be a finite number, got {value!r}")
        if self.body_elevation < 0:
            raise WheeledBaseError(f"base body_elevation must be >= 0, got {self.body_elevation}")
        check_body_fits(self.body_size[1], self.half_axle, self.wheel_width)

    joints = BASE_JOINTS
    links = BASE_LINKS
    kind = "a differential-drive base"

    def header_lines(self) -> list[str]:
        return [
            "    x_c, y_c [m]   planar position of the axle midpoint (prismatic joints from the world)",  # noqa: E501
            "    theta [rad]    platform heading (continuous joint about z)",
            "    phi_1 [rad]    right wheel angle (y = -a), positive = rolling forward",
            "    phi_2 [rad]    left wheel angle  (y = +a), positive = rolling forward",
            f"  Base: r = {format_number(self.wheel_radius)} m, "
            f"a = {format_number(self.half_axle)} m, body "
            f"{' x '.join(format_number(v) for v in self.body_size)} m "
            f"at x = {format_number(self.body_offset)} m.",
        ]

    def robot(self) -> yourdfpy.Robot:
        return base_robot(self)


# ----------------------------------------------------------------------------- URDF parts
def transform(xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Homogeneous transform of a URDF origin: ``T = [Rz(y) Ry(p) Rx(r), xyz]``, (4, 4)."""
    r, p, y = (float(v) for v in rpy)
    cr, sr, cp, sp = math.cos(r), math.sin(r), math.cos(p), math.sin(p)
    cy, sy = math.cos(y), math.sin(y)
    T = np.eye(4)
    T[:3, :3] = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    T[:3, 3] = [float(v) for v in xyz]
    return T


def inertial(mass: float, diag, xyz=(0.0, 0.0, 0.0)) -> yourdfpy.Inertial:
    """Inertial of ``mass`` [kg] with principal moments ``diag`` [kg m^2] at ``xyz`` [m]."""
    return yourdfpy.Inertial(origin=transform(xyz), mass=float(mass), inertia=np.diag(diag))


def box_inertia(mass: float, size) -> tuple[float, float, float]:
    """Principal moments [kg m^2] of a solid box of ``mass`` [kg] and ``size`` (3,) [m]:
    ``I_xx = m (l_y^2 + l_z^2) / 12`` and cyclically."""
    lx, ly, lz = size
    return (mass * (ly**2 + lz**2) / 12, mass * (lx**2 + lz**2) / 12, mass * (lx**2 + ly**2) / 12)


def visual(name, origin, geometry, material) -> yourdfpy.Visual:
    """Visual ``name`` of ``geometry`` at ``origin`` (4, 4) in the named ``material``."""
    return yourdfpy.Visual(
        name=name, origin=origin, geometry=geometry, material=yourdfpy.Material(name=material)
    )


def planar_root(platform_link: str) -> tuple[list[yourdfpy.Link], list[yourdfpy.Joint]]:
    """The planar chain ``world -x_c-> x_link -y_c-> y_link -theta-> platform_link``:
    links ``world``, ``x_link``, ``y_link`` (tiny inertia) and joints ``x_c``, ``y_c``
    (prismatic, +-1000 m) and ``theta`` (continuous about z), in that order."""
    tiny = inertial(0.001, (1e-6, 1e-6, 1e-6))
    big = yourdfpy.Limit(effort=1000.0, velocity=10.0, lower=-1000.0, upper=1000.0)
    links = [
        yourdfpy.Link(name="world"),
        yourdfpy.Link(name="x_link", inertial=tiny),
        yourdfpy.Link(name="y_link", inertial=tiny),
    ]
    chain = (
        ("x_c", "prismatic", "world", "x_link", (1.0, 0.0, 0.0), big),
        ("y_c", "prismatic", "x_link", "y_link", (0.0, 1.0, 0.0), big),
        ("theta", "continuous", "y_link", platform_link, (0.0, 0.0, 1.0), None),
    )
    joints = [
        yourdfpy.Joint(
            name=name,
            type=kind,
            parent=parent,
            child=child,
            origin=np.eye(4),
            axis=np.array(axis),
            limit=limit,
        )
        for name, kind, parent, child, axis, limit in chain
    ]
    return links, joints


def _wheel_link(base: BaseDescription, side: str, sign: float) -> yourdfpy.Link:
    """Wheel ``wheel_<side>`` (``sign`` -1 right, +1 left): a solid cylinder about y of
    mass ``m``, ``I_yy = m r^2 / 2``, ``I_xx = I_zz = m (3 r^2 + w^2) / 12``, and a spoke."""
    r, w = base.wheel_radius, base.wheel_width
    wheel_izz = base.wheel_mass * r * r / 2
    wheel_ixx = base.wheel_mass * (3 * r * r + w * w) / 12
    # a URDF cylinder's axis is its local z: roll it by pi/2 onto the wheel axis y
    tyre = transform(rpy=(math.pi / 2, 0.0, 0.0))
    cylinder = yourdfpy.Geometry(cylinder=yourdfpy.Cylinder(radius=r, length=w))
    spoke = yourdfpy.Geometry(box=yourdfpy.Box(size=np.array((1.7 * r, 0.004, 0.2 * r))))
    return yourdfpy.Link(
        name=f"wheel_{side}",
        inertial=yourdfpy.Inertial(
            origin=np.eye(4),
            mass=base.wheel_mass,
            inertia=np.diag((wheel_ixx, wheel_izz, wheel_ixx)),
        ),
        visuals=[
            visual(f"wheel_{side}_tyre", tyre, cylinder, "mmplan_wheel"),
            visual(
                f"wheel_{side}_spoke",
                transform((0.0, sign * (w / 2 + 0.001), 0.0)),
                spoke,
                "mmplan_joint",
            ),
        ],
        collisions=[yourdfpy.Collision(name=f"wheel_{side}_tyre", origin=tyre, geometry=cylinder)],
    )


def base_robot(base: BaseDescription) -> yourdfpy.Robot:
    """The base alone as a yourdfpy ``Robot`` (links, joints, materials), see module doc."""
    r, a = base.wheel_radius, base.half_axle
    length, width, height = base.body_size
    body_centre = (base.body_offset, 0.0, base.body_elevation + height / 2)
    body = yourdfpy.Link(
        name="base_link",
        inertial=inertial(base.body_mass, box_inertia(base.body_mass, base.body_size), body_centre),
        visuals=[
            visual(
                "platform_body",
                transform(body_centre),
                yourdfpy.Geometry(box=yourdfpy.Box(size=np.array(base.body_size))),
                "mmplan_body",
            )
        ],
        collisions=[
            yourdfpy.Collision(
                name="platform_body",
                origin=transform(body_centre),
                geometry=yourdfpy.Geometry(box=yourdfpy.Box(size=np.array(base.body_size))),
            )
        ],
    )
    links, joints = planar_root("base_link")
    links.append(body)
    links += [_wheel_link(base, side, sign) for side, sign in (("right", -1.0), ("left", 1.0))]
    joints += [
        yourdfpy.Joint(
            name="phi_1",
            type="continuous",
            parent="base_link",
            child="wheel_right",
            origin=transform((0.0, -a, r)),
            axis=np.array((0.0, 1.0, 0.0)),
        ),
        yourdfpy.Joint(
            name="phi_2",
            type="continuous",
            parent="base_link",
            child="wheel_left",
            origin=transform((0.0, a, r)),
            axis=np.array((0.0, 1.0, 0.0)),
        ),
    ]
    colours = zip(
        BASE_MATERIALS,
        ((0.25, 0.45, 0.75, 1.0), (0.15, 0.15, 0.15, 1.0), (0.6, 0.6, 0.6, 1.0)),
        strict=True,
    )
    materials = [
        yourdfpy.Material(name=name, color=yourdfpy.Color(rgba=np.array(rgba)))
        for name, rgba in colours
    ]
    return yourdfpy.Robot(name=base.name, links=links, joints=joints, materials=materials)
