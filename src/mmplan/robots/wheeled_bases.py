"""Mecanum and car-like bases as URDF, for :func:`mmplan.robots.mount_arm` (``mmplan
mount --base mecanum|car_like``).

Both start with the planar chain of :func:`mmplan.robots.base.planar_root`
(``x_c, y_c, theta`` to ``base_link``, on the floor, x forward, z up) and have every wheel
axle along +y, so that positive wheel angles roll forward:

* :class:`MecanumBase`: wheels ``phi_1`` .. ``phi_4`` (front left, front right, rear
  left, rear right) at ``(+-l, +-a, r)``, ``l`` half the wheelbase; the rollers are not
  joints (their angle is the ``omnidirectional`` plugin's ``roller_angles``, default the
  usual mecanum arrangement ``-pi/4 sign(x y)``). ``base_link`` is under the base centre.
* :class:`CarBase`: driven rear wheels ``phi_1`` (right, y = -a) and ``phi_2`` at
  ``(0, +-a, r)``; steering joint ``delta`` (revolute about +z, range ``+-steering_limit``)
  at ``(wheelbase, 0, r)`` carrying ``steering_link`` with the two front wheels fixed to
  it at ``(0, +-a, 0)`` (turntable steering: one axle pivoting, so both front wheels roll
  without lateral slip for one ``delta``). ``base_link`` is under the rear axle midpoint.

Joint names sort before ``platform_arm_mount``, so the base's coordinates come first in
``q`` (``x_c, y_c, theta, phi_1..4`` and ``x_c, y_c, theta, delta, phi_1, phi_2``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import yourdfpy

from ..exceptions import WheeledBaseError
from .base import (
    BASE_MATERIALS,
    WheeledBase,
    box_inertia,
    check_body_fits,
    check_positive,
    inertial,
    planar_root,
    visual,
)
from .base import transform as _transform


def _materials() -> list[yourdfpy.Material]:
    colours = ((0.25, 0.45, 0.75, 1.0), (0.15, 0.15, 0.15, 1.0), (0.6, 0.6, 0.6, 1.0))
    return [
        yourdfpy.Material(name=name, color=yourdfpy.Color(rgba=np.array(rgba)))
        for name, rgba in zip(BASE_MATERIALS, colours, strict=True)
    ]


def _body(size, centre, mass) -> yourdfpy.Link:
    box = yourdfpy.Geometry(box=yourdfpy.Box(size=np.array(size)))
    return yourdfpy.Link(
        name="base_link",
        inertial=inertial(mass, box_inertia(mass, size), centre),
        visuals=[visual("platform_body", _transform(centre), box, "mmplan_body")],
        collisions=[
            yourdfpy.Collision(name="platform_body", origin=_transform(centre), geometry=box)
        ],
    )


def _wheel_visuals(name: str, r: float, w: float, origin=(0.0, 0.0, 0.0)):
    """Tyre cylinder about y (a URDF cylinder's axis is its z) and a spoke to see it turn."""
    tyre = _transform(origin, (math.pi / 2, 0.0, 0.0))
    cylinder = yourdfpy.Geometry(cylinder=yourdfpy.Cylinder(radius=r, length=w))
    spoke = yourdfpy.Geometry(box=yourdfpy.Box(size=np.array((1.7 * r, w + 0.004, 0.2 * r))))
    visuals = [
        visual(f"{name}_tyre", tyre, cylinder, "mmplan_wheel"),
        visual(f"{name}_spoke", _transform(origin), spoke, "mmplan_joint"),
    ]
    return visuals, [yourdfpy.Collision(name=f"{name}_tyre", origin=tyre, geometry=cylinder)]


def _wheel_link(name: str, r: float, w: float, mass: float) -> yourdfpy.Link:
    visuals, collisions = _wheel_visuals(name, r, w)
    izz, ixx = mass * r * r / 2, mass * (3 * r * r + w * w) / 12
    return yourdfpy.Link(
        name=name,
        inertial=yourdfpy.Inertial(origin=np.eye(4), mass=mass, inertia=np.diag((ixx, izz, ixx))),
        visuals=visuals,
        collisions=collisions,
    )


def _wheel_joint(name: str, child: str, xyz) -> yourdfpy.Joint:
    return yourdfpy.Joint(
        name=name,
        type="continuous",
        parent="base_link",
        child=child,
        origin=_transform(xyz),
        axis=np.array((0.0, 1.0, 0.0)),
    )


@dataclass(frozen=True)
class MecanumBase(WheeledBase):
    """A four-wheel mecanum base [m, kg] (module docstring).

    Attributes:
        wheel_radius: ``r``.
        half_axle: ``a``, wheel centres at ``y = +-a``.
        wheelbase: ``2 l``, wheel centres at ``x = +-l``.
        wheel_width: Width of each wheel cylinder.
        body_size: Body box ``(length, width, height)``.
        body_offset: x of the body centre.
        body_elevation: Height of the body's underside above the floor.
        body_mass, wheel_mass: Masses (the kinematics ignore them).
        name: Name of the composed robot's base part.
    """

    wheel_radius: float = 0.1
    half_axle: float = 0.25
    wheelbase: float = 0.5
    wheel_width: float = 0.04
    body_size: tuple[float, float, float] = (0.6, 0.4, 0.2)
    body_offset: float = 0.0
    body_elevation: float = 0.05
    body_mass: float = 20.0
    wheel_mass: float = 1.0
    name: str = "mecanum"

    #: Coordinates of the base, in Pinocchio's order.
    joints = ("x_c", "y_c", "theta", "phi_1", "phi_2", "phi_3", "phi_4")
    #: Link names of the base.
    links = (
        "world",
        "x_link",
        "y_link",
        "base_link",
        "wheel_front_left",
        "wheel_front_right",
        "wheel_rear_left",
        "wheel_rear_right",
    )
    materials = BASE_MATERIALS
    kind = "a four-wheel mecanum base (platform type omnidirectional)"

    def __post_init__(self) -> None:
        check_positive(
            wheel_radius=self.wheel_radius,
            half_axle=self.half_axle,
            wheelbase=self.wheelbase,
            wheel_width=self.wheel_width,
            **{f"body_size[{i}]": v for i, v in enumerate(self.body_size)},
        )
        check_body_fits(self.body_size[1], self.half_axle, self.wheel_width)

    def header_lines(self) -> list[str]:
        return [
            "    x_c, y_c [m]   planar position of the base centre (prismatic joints from the world)",  # noqa: E501
            "    theta [rad]    platform heading (continuous joint about z)",
            "    phi_1..phi_4   wheel angles (front left, front right, rear left, rear right), "
            "positive = rolling forward; rollers not modelled (platform type omnidirectional)",
            f"  Base: r = {self.wheel_radius:.12g} m, wheels at x = +-{self.wheelbase / 2:.12g}, "
            f"y = +-{self.half_axle:.12g} m.",
        ]

    def robot(self) -> yourdfpy.Robot:
        r, a, ell = self.wheel_radius, self.half_axle, self.wheelbase / 2
        centre = (self.body_offset, 0.0, self.body_elevation + self.body_size[2] / 2)
        links, joints = planar_root("base_link")
        links.append(_body(self.body_size, centre, self.body_mass))
        wheels = (
            ("phi_1", "wheel_front_left", (ell, a, r)),
            ("phi_2", "wheel_front_right", (ell, -a, r)),
            ("phi_3", "wheel_rear_left", (-ell, a, r)),
            ("phi_4", "wheel_rear_right", (-ell, -a, r)),
        )
        for joint, link, xyz in wheels:
            links.append(_wheel_link(link, r, self.wheel_width, self.wheel_mass))
            joints.append(_wheel_joint(joint, link, xyz))
        return yourdfpy.Robot(name=self.name, links=links, joints=joints, materials=_materials())


@dataclass(frozen=True)
class CarBase(WheeledBase):
    """A car-like base with turntable front steering [m, kg, rad] (module docstring).

    Attributes:
        wheel_radius: ``r`` of all four wheels.
        half_axle: ``a``, wheels at ``y = +-a`` on both axles.
        wheelbase: Distance from the rear axle to the steering pivot (front axle).
        steering_limit: Range of ``delta``, ``[-limit, limit]``, below pi/2.
        wheel_width: Width of each wheel cylinder.
        body_size: Body box ``(length, width, height)``.
        body_offset: x of the body centre.
        body_elevation: Height of the body's underside above the floor.
        body_mass, wheel_mass: Masses (the kinematics ignore them).
        name: Name of the composed robot's base part.
    """

    wheel_radius: float = 0.08
    half_axle: float = 0.25
    wheelbase: float = 0.6
    steering_limit: float = 0.6
    wheel_width: float = 0.05
    body_size: tuple[float, float, float] = (0.8, 0.36, 0.15)
    body_offset: float = 0.3
    body_elevation: float = 0.1
    body_mass: float = 25.0
    wheel_mass: float = 1.0
    name: str = "car"

    joints = ("x_c", "y_c", "theta", "delta", "phi_1", "phi_2")
    links = (
        "world",
        "x_link",
        "y_link",
        "base_link",
        "wheel_right",
        "wheel_left",
        "steering_link",
    )
    materials = BASE_MATERIALS
    kind = "a car-like base (platform type car_like)"

    def __post_init__(self) -> None:
        check_positive(
            wheel_radius=self.wheel_radius,
            half_axle=self.half_axle,
            wheelbase=self.wheelbase,
            steering_limit=self.steering_limit,
            wheel_width=self.wheel_width,
            **{f"body_size[{i}]": v for i, v in enumerate(self.body_size)},
        )
        check_body_fits(self.body_size[1], self.half_axle, self.wheel_width)
        if self.steering_limit >= math.pi / 2:
            raise WheeledBaseError(
                f"base steering_limit must be below pi/2, got {self.steering_limit}"
            )

    def header_lines(self) -> list[str]:
        return [
            "    x_c, y_c [m]   planar position of the rear axle midpoint (prismatic joints from the world)",  # noqa: E501
            "    theta [rad]    platform heading (continuous joint about z)",
            f"    delta [rad]    steering angle (revolute about z at x = {self.wheelbase:.12g} m, "
            f"range +-{self.steering_limit:.12g}); front wheels fixed to steering_link",
            "    phi_1 [rad]    right rear wheel angle (y = -a), positive = rolling forward",
            "    phi_2 [rad]    left rear wheel angle  (y = +a), positive = rolling forward",
            f"  Base: r = {self.wheel_radius:.12g} m, a = {self.half_axle:.12g} m, "
            f"wheelbase {self.wheelbase:.12g} m (platform type car_like).",
        ]

    def rear_axle(self) -> tuple[list[yourdfpy.Link], list[yourdfpy.Joint]]:
        """The planar root, the body and the two rear wheels ``phi_1`` (right), ``phi_2``
        (left): what the turntable and the Ackermann forms share."""
        r, a, w = self.wheel_radius, self.half_axle, self.wheel_width
        centre = (self.body_offset, 0.0, self.body_elevation + self.body_size[2] / 2)
        links, joints = planar_root("base_link")
        links.append(_body(self.body_size, centre, self.body_mass))
        for joint, link, y in (("phi_1", "wheel_right", -a), ("phi_2", "wheel_left", a)):
            links.append(_wheel_link(link, r, w, self.wheel_mass))
            joints.append(_wheel_joint(joint, link, (0.0, y, r)))
        return links, joints

    def robot(self) -> yourdfpy.Robot:
        r, a, w = self.wheel_radius, self.half_axle, self.wheel_width
        links, joints = self.rear_axle()
        visuals, collisions = [], []
        for side, y in (("right", -a), ("left", a)):
            v, c = _wheel_visuals(f"front_{side}", r, w, (0.0, y, 0.0))
            visuals += v
            collisions += c
        mass = 2 * self.wheel_mass
        links.append(
            yourdfpy.Link(
                name="steering_link",
                inertial=inertial(mass, (mass * a * a, 1e-3, mass * a * a)),
                visuals=visuals,
                collisions=collisions,
            )
        )
        joints.append(
            yourdfpy.Joint(
                name="delta",
                type="revolute",
                parent="base_link",
                child="steering_link",
                origin=_transform((self.wheelbase, 0.0, r)),
                axis=np.array((0.0, 0.0, 1.0)),
                limit=yourdfpy.Limit(
                    effort=100.0,
                    velocity=2.0,
                    lower=-self.steering_limit,
                    upper=self.steering_limit,
                ),
            )
        )
        return yourdfpy.Robot(name=self.name, links=links, joints=joints, materials=_materials())


@dataclass(frozen=True)
class SkidSteerBase(MecanumBase):
    """A four-wheel skid-steer base [m, kg]: :class:`MecanumBase`'s layout with plain
    wheels (platform type ``differential_drive``, wheels grouped by side: right
    ``phi_2, phi_4``, left ``phi_1, phi_3``); the attributes are :class:`MecanumBase`'s."""

    name: str = "skid_steer"

    kind = "a four-wheel skid-steer base (platform type differential_drive)"

    def header_lines(self) -> list[str]:
        return [
            "    x_c, y_c [m]   planar position of the base centre (prismatic joints from the world)",  # noqa: E501
            "    theta [rad]    platform heading (continuous joint about z)",
            "    phi_1..phi_4   wheel angles (front left, front right, rear left, rear right), "
            "positive = rolling forward; skid steer (platform type differential_drive, "
            "wheels {right: [phi_2, phi_4], left: [phi_1, phi_3]})",
            f"  Base: r = {self.wheel_radius:.12g} m, wheels at x = +-{self.wheelbase / 2:.12g}, "
            f"y = +-{self.half_axle:.12g} m.",
        ]


@dataclass(frozen=True)
class AckermannBase(CarBase):
    """A car with Ackermann steering [m, kg, rad]: :class:`CarBase`'s rear axle and
    numbers, and at ``x = wheelbase`` two hinges ``delta_l`` (y = +a) and ``delta_r``
    (revolute about +z, range ``+-steering_limit``), each carrying a knuckle with its
    front wheel ``phi_3`` (left) / ``phi_4`` (right) spinning about +y (platform type
    ``car_like`` with ``steering: [delta_l, delta_r]``)."""

    name: str = "ackermann"

    joints = ("x_c", "y_c", "theta", "delta_l", "phi_3", "delta_r", "phi_4", "phi_1", "phi_2")  # type: ignore[assignment]
    links = (  # type: ignore[assignment]
        "world",
        "x_link",
        "y_link",
        "base_link",
        "wheel_right",
        "wheel_left",
        "knuckle_left",
        "wheel_front_left",
        "knuckle_right",
        "wheel_front_right",
    )
    kind = "an Ackermann-steered car (platform type car_like, two steering hinges)"

    def header_lines(self) -> list[str]:
        return [
            "    x_c, y_c [m]   planar position of the rear axle midpoint (prismatic joints from the world)",  # noqa: E501
            "    theta [rad]    platform heading (continuous joint about z)",
            "    phi_1, phi_2   right, left rear wheel angles (driven), positive = rolling forward",
            f"    delta_l, delta_r [rad]  steering hinges (revolute about z at x = "
            f"{self.wheelbase:.12g} m, y = +-{self.half_axle:.12g} m, range "
            f"+-{self.steering_limit:.12g}), tied by the Ackermann condition",
            "    phi_3, phi_4   front left, front right wheel angles (each under its hinge)",
            f"  Base: r = {self.wheel_radius:.12g} m, a = {self.half_axle:.12g} m, "
            f"wheelbase {self.wheelbase:.12g} m (platform type car_like, "
            "steering: [delta_l, delta_r]).",
        ]

    def robot(self) -> yourdfpy.Robot:
        r, a, w = self.wheel_radius, self.half_axle, self.wheel_width
        links, joints = self.rear_axle()
        limit = yourdfpy.Limit(
            effort=100.0, velocity=2.0, lower=-self.steering_limit, upper=self.steering_limit
        )
        for side, y, hinge, wheel in (
            ("left", a, "delta_l", "phi_3"),
            ("right", -a, "delta_r", "phi_4"),
        ):
            knuckle = f"knuckle_{side}"
            links.append(yourdfpy.Link(name=knuckle, inertial=inertial(0.2, (1e-3, 1e-3, 1e-3))))
            joints.append(
                yourdfpy.Joint(
                    name=hinge,
                    type="revolute",
                    parent="base_link",
                    child=knuckle,
                    origin=_transform((self.wheelbase, y, r)),
                    axis=np.array((0.0, 0.0, 1.0)),
                    limit=limit,
                )
            )
            links.append(_wheel_link(f"wheel_front_{side}", r, w, self.wheel_mass))
            wheel_joint = _wheel_joint(wheel, f"wheel_front_{side}", (0.0, 0.0, 0.0))
            wheel_joint.parent = knuckle
            joints.append(wheel_joint)
        return yourdfpy.Robot(name=self.name, links=links, joints=joints, materials=_materials())


#: Bases ``mmplan mount --base`` knows besides the differential drive.
WHEELED_BASES = {
    "mecanum": MecanumBase,
    "car_like": CarBase,
    "skid_steer": SkidSteerBase,
    "ackermann": AckermannBase,
}
