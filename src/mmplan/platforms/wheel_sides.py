"""Skid steer: a differential drive with any number of wheels per side.

Every wheel on a side turns at the same forward rate as that side's first wheel (the
rows ``s_k phi_k' - s_j phi_j' = 0`` that :class:`~mmplan.platforms.DifferentialDrive`
appends to its three), and the base does not slide sideways at the platform origin (the
centre of the wheels, where :func:`mmplan.robots.wheels.plant_planar_root` and the
skid-steer base put it). Each wheel's contact point then has zero velocity along the
platform's x axis when ``a`` is half the lateral distance between the two sides (the
geometric track); its lateral slip while turning is the skid of a skid-steer base.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from pydantic import Field

from ..exceptions import PlatformError
from ..model import RobotModel
from ..robots.urdf_tree import read_urdf
from ..schema import Section
from .platform import WHEELS_KEY
from .urdf_wheels import place_joints
from .wheel_geometry import wheel_cylinder_radius

#: Lateral positions of one side's wheels may differ by this much [m].
SIDE_TOLERANCE = 1e-4


class WheelSides(Section):
    """``platform.wheels`` of a skid-steer base: the wheel joints of each side (right:
    ``y < 0`` in the platform frame), the first of each side leading the others."""

    right: tuple[str, ...] = Field(min_length=1, description="right wheel joints (y < 0)")
    left: tuple[str, ...] = Field(min_length=1, description="left wheel joints (y > 0)")


def wheel_like_joints(model: RobotModel, exclude: Iterable[str] = ()) -> list[str]:
    """Continuous joints of ``model`` (not in ``exclude``) whose child link carries a
    cylinder about the joint axis, in the order of ``q`` (read without yourdfpy)."""
    urdf = read_urdf(model.urdf_path)
    excluded = set(exclude)
    return [
        name
        for name in model.continuous
        if name not in excluded
        and name in urdf.joint_map
        and wheel_cylinder_radius(urdf, name) is not None
    ]


def wheels_by_side(
    model: RobotModel, names: Iterable[str], theta: str
) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """``names`` grouped (right, left) by the sign of their centre's y in the frame of
    ``theta`` (neutral configuration); PlatformError for a wheel on the centre line."""
    right: list[str] = []
    left: list[str] = []
    for placed in place_joints(model, names, theta):
        y = float(placed.origin[1])
        if abs(y) < SIDE_TOLERANCE:
            raise PlatformError(
                f"wheel joint '{placed.name}' of {model.source_label} is on the platform's "
                "centre line (y = 0): no side; name the wheels in platform.wheels",
                key=WHEELS_KEY,
            )
        (right if y < 0 else left).append(placed.name)
    if not right or not left:
        raise PlatformError(
            f"wheel detection in {model.source_label}: wheels {list(names)} are not on both "
            "sides of the platform; name them in platform.wheels {right: [...], left: [...]}",
            key=WHEELS_KEY,
        )
    return tuple(right), tuple(left)


def side_half_track(
    model: RobotModel, right: Iterable[str], left: Iterable[str], theta: str
) -> float:
    """Half the lateral distance between the two sides [m], from the wheel centres in the
    frame of ``theta``; PlatformError when one side's wheels are not in one line."""
    sides = []
    for names in (right, left):
        ys = np.array([p.origin[1] for p in place_joints(model, names, theta)])
        if ys.max() - ys.min() > SIDE_TOLERANCE:
            raise PlatformError(
                f"wheels {list(names)} of {model.source_label} are not in one line "
                f"(y = {np.round(ys, 6).tolist()} m in the platform frame)",
                key=WHEELS_KEY,
            )
        sides.append(float(ys.mean()))
    return 0.5 * (sides[1] - sides[0])
