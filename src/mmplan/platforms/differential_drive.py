"""Differential-drive platform, class (2,0): two fixed coaxial wheels, Eq. of Section 4."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field

from ..exceptions import MmplanError, PlatformError, at_key
from ..kernels.generators import PLATFORM_DIFFERENTIAL_DRIVE
from ..model import RobotModel
from ..schema import PositiveReal
from .contacts import contact_slip
from .platform import (
    RADIUS_KEY,
    ROLLING_TOLERANCE,
    WHEELS_KEY,
    PlatformConstraint,
    PlatformSection,
    WheelContact,
    check_wheel_joints,
)
from .urdf_wheels import unconstrained_wheels
from .wheel_geometry import (
    check_wheel_radius,
    geometry_mismatches,
    read_wheel_geometry,
    wheel_axis_signs,
)
from .wheel_sides import WheelSides, side_half_track, wheel_like_joints, wheels_by_side


class DifferentialDriveConfig(PlatformSection):
    """``platform`` of type ``differential_drive`` (class (2,0))."""

    type: Literal["differential_drive"] = "differential_drive"
    wheels: tuple[str, str] | WheelSides | None = Field(  # type: ignore[assignment]
        None,
        description="(right, left) wheel joints, or {right: [...], left: [...]} for a "
        "skid-steer base; None: detected in the URDF (grouped by side)",
    )
    wheel_radius: PositiveReal | None = Field(None, description="r [m]; None: from the URDF")
    half_axle: PositiveReal | None = Field(None, description="a [m]; None: from the URDF")
    track_width: PositiveReal | None = Field(
        None, description="2 a [m], the effective track of a skid-steer base; None: half_axle"
    )


@dataclass(frozen=True)
class DifferentialDriveGeometry:
    """Wheel radius ``r`` [m] and half axle ``a`` [m] (wheel centres at ``y = -a, +a``)."""

    wheel_radius: float
    half_axle: float


class DifferentialDrive(PlatformConstraint):
    """Pfaffian constraints of a differential drive (one holonomic, two nonholonomic rows).

    With ``q_p = (x_c, y_c, theta, phi_1, phi_2)``, ``phi_1`` the right wheel (``y = -a``)
    and ``phi_2`` the left wheel, both positive when rolling forward::

        [ 0 0 1  -r/(2a)         r/(2a)       ]
        [ 1 0 0  -r/2 cos(th)   -r/2 cos(th)  ] q_p' = 0
        [ 0 1 0  -r/2 sin(th)   -r/2 sin(th)  ]

    i.e. ``theta' = r/(2a) (phi_1' - phi_2')`` and
    ``(x_c', y_c') = r/2 (phi_1' + phi_2') (cos th, sin th)``.

    A URDF may give a wheel's joint axis along the platform's ``-y`` (a common convention
    for the left wheel): a positive angle of that joint then rolls backward. Its sign
    ``s_i = -1`` in ``wheel_signs`` keeps the coordinate in the URDF's convention and
    multiplies its columns: the matrix above with ``phi_i'`` replaced by ``s_i phi_i'``
    (``s = (1, 1)``, the default, is the paper's matrix, bit for bit).

    Args:
        model: The robot model that holds the coordinates.
        x, y, theta: Names of the planar platform coordinates.
        wheels: Names of the (right, left) wheel joints.
        wheel_radius: ``r`` [m].
        half_axle: ``a`` [m], half the distance between the wheel contact points.
        wheel_signs: ``(s_1, s_2)``, each +1 or -1: the sign of the (right, left) wheel's
            joint axis along the platform's y axis (see
            :func:`mmplan.platforms.wheel_geometry.wheel_axis_signs`).
        followers: The other wheels of a skid-steer base (:mod:`mmplan.platforms.
            wheel_sides`), each ``(joint, side, s_k)``: side 0 follows the right wheel,
            1 the left, by the constant row ``s_k phi_k' - s_j phi_j' = 0``.
    """

    type_name = "differential_drive"
    Config = DifferentialDriveConfig
    campion_class = (2, 0)

    def __init__(
        self,
        model: RobotModel,
        wheels: tuple[str, str],
        wheel_radius: float,
        half_axle: float,
        x: str = "x_c",
        y: str = "y_c",
        theta: str = "theta",
        wheel_signs: tuple[float, float] = (1.0, 1.0),
        followers: tuple[tuple[str, int, float], ...] = (),
    ):
        if len(wheels) != 2:
            raise PlatformError(
                f"differential drive needs 2 wheel joints, got {list(wheels)}", key=WHEELS_KEY
            )
        if not (wheel_radius > 0 and half_axle > 0):
            raise PlatformError(
                f"wheel_radius and half_axle must be positive, got {wheel_radius}, {half_axle}",
                key=RADIUS_KEY,
            )
        check_wheel_joints(model, wheels)
        if len(wheel_signs) != 2 or any(s not in (1.0, -1.0) for s in wheel_signs):
            raise PlatformError(f"wheel_signs must be two of +1 / -1, got {list(wheel_signs)}")
        self.nv = model.nv
        self.wheel_signs = (float(wheel_signs[0]), float(wheel_signs[1]))
        self.r = float(wheel_radius)
        self.a = float(half_axle)
        self.x_index, self.y_index, self.theta_index = (int(model.index(n)) for n in (x, y, theta))
        self.wheel_indices = model.indices(list(wheels))
        self.platform_indices = np.array(
            [self.x_index, self.y_index, self.theta_index, *self.wheel_indices], dtype=int
        )
        self.coordinate_names: tuple[str, ...] = (x, y, theta, *wheels)
        self._names = model.coordinate_names
        self._wheel_columns = tuple(int(i) for i in self.wheel_indices)
        self._matrix = np.zeros((3, self.nv))
        self._matrix[0, self.theta_index] = 1.0
        s1, s2 = self.wheel_signs
        self._matrix[0, self.wheel_indices] = (
            -s1 * self.r / (2 * self.a),
            s2 * self.r / (2 * self.a),
        )
        self._matrix[1, self.x_index] = 1.0
        self._matrix[2, self.y_index] = 1.0
        self.followers = tuple((str(n), int(side), float(sk)) for n, side, sk in followers)
        if self.followers:
            self._add_followers(model)

    def _add_followers(self, model: RobotModel) -> None:
        """Append the constant rows of the skid-steer wheels (``followers``)."""
        names = [name for name, _, _ in self.followers]
        check_wheel_joints(model, names)
        rows = np.zeros((len(names), self.nv))
        for row, (name, side, sign) in zip(rows, self.followers, strict=True):
            row[int(model.index(name))] = sign
            row[self._wheel_columns[side]] = -self.wheel_signs[side]
        self._matrix = np.vstack([self._matrix, rows])
        self.wheel_indices = np.concatenate([self.wheel_indices, model.indices(names)])
        self.platform_indices = np.concatenate([self.platform_indices, model.indices(names)])
        self.coordinate_names = (*self.coordinate_names, *names)

    @property
    def num_constraints(self) -> int:
        return 3 + len(self.followers)

    def kernel_form(self) -> tuple | None:
        """``(PLATFORM_DIFFERENTIAL_DRIVE, (theta, right, left), (s_1, s_2, r/2), rows)``
        (see :meth:`PlatformConstraint.kernel_form`): the compiled evaluation forms these
        rows and their drift with the arithmetic of the two methods below."""
        if (type(self).compute_matrix, type(self).compute_drift) != (
            DifferentialDrive.compute_matrix,
            DifferentialDrive.compute_drift,
        ):
            return None

        right, left = self._wheel_columns
        s1, s2 = self.wheel_signs
        columns = (self.theta_index, right, left)
        return PLATFORM_DIFFERENTIAL_DRIVE, columns, (s1, s2, 0.5 * self.r), self._matrix.copy()

    def compute_matrix(self, q: np.ndarray) -> np.ndarray:
        """``A(q)``, shape (3, nv), a new array; only the wheel columns of rows 2, 3
        depend on theta."""
        half_r = 0.5 * self.r
        th = float(q[self.theta_index])
        A = self._matrix.copy()
        right, left = self._wheel_columns
        c, s = -half_r * math.cos(th), -half_r * math.sin(th)
        s1, s2 = self.wheel_signs
        A[1, right], A[1, left] = s1 * c, s2 * c
        A[2, right], A[2, left] = s1 * s, s2 * s
        return A

    def compute_drift(self, q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
        """``A' q' = (0, r/2 sin(th) th' s, -r/2 cos(th) th' s)``,
        ``s = s_1 phi_1' + s_2 phi_2'``."""
        th = float(q[self.theta_index])
        right, left = self._wheel_columns
        s1, s2 = self.wheel_signs
        wheels = s1 * float(q_dot[right]) + s2 * float(q_dot[left])
        w = 0.5 * self.r * float(q_dot[self.theta_index]) * wheels
        drift = np.array((0.0, w * math.sin(th), -w * math.cos(th)))
        return np.concatenate([drift, np.zeros(len(self.followers))]) if self.followers else drift

    def geometry(self) -> DifferentialDriveGeometry:
        return DifferentialDriveGeometry(self.r, self.a)

    def wheel_contacts(self) -> list[WheelContact]:
        """Both wheels roll without slipping: zero contact velocity in all 3 directions
        (wheel centres at their joint origins). A skid-steer base: every wheel's contact
        along the platform's x and z axes, and no sideways slide of the platform origin
        (a point on the floor, radius 0, of the ``theta`` body)."""
        if not self.followers:
            return [
                WheelContact(self._names[i], np.zeros(3), self.r, self._names[i], np.eye(3))
                for i in self._wheel_columns
            ]
        theta = self._names[self.theta_index]
        along = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
        contacts = [
            WheelContact(self._names[int(i)], np.zeros(3), self.r, theta, along)
            for i in self.wheel_indices
        ]
        sideways = np.array([[0.0, 1.0, 0.0]])
        return [*contacts, WheelContact(theta, np.zeros(3), 0.0, theta, sideways)]

    def describe(self) -> dict[str, float | str | list]:
        if self.followers:
            right = [self._names[self._wheel_columns[0]]]
            left = [self._names[self._wheel_columns[1]]]
            for name, side, _ in self.followers:
                (right if side == 0 else left).append(name)
            return {"wheel_radius": self.r, "half_axle": self.a, "right": right, "left": left}
        return {"wheel_radius": self.r, "half_axle": self.a}

    @classmethod
    def from_config(  # type: ignore[override]
        cls, model: RobotModel, cfg: DifferentialDriveConfig
    ) -> tuple[DifferentialDrive, list[str]]:
        """Differential drive from its config; radius / half axle default to the URDF's.
        A radius other than the wheel cylinders' is an error
        (:func:`~mmplan.platforms.wheel_geometry.check_wheel_radius`), a half axle other
        than the URDF's a returned message. Each wheel's sign (its joint axis along +y or
        -y of the platform, :func:`~mmplan.platforms.wheel_geometry.wheel_axis_signs`)
        keeps its angle in the URDF's convention. The Pfaffian is checked against the
        URDF's kinematics: wheels must roll without slipping for every motion it allows
        (:func:`~mmplan.platforms.contacts.contact_slip`)."""
        for name in (cfg.x, cfg.y, cfg.theta):
            model.index(name)
        planar = (cfg.x, cfg.y, cfg.theta)
        right, left = _sides(model, cfg)
        if len(right) > 1 or len(left) > 1:
            return _skid_steer(cls, model, cfg, right, left)
        wheels = (right[0], left[0])
        check_wheel_joints(model, wheels)
        signs = wheel_axis_signs(model, wheels, cfg.theta)
        radius, half_axle = cfg.wheel_radius, cfg.half_axle
        if cfg.track_width is not None:
            half_axle = 0.5 * cfg.track_width
        notes: list[str] = []
        if radius is None or half_axle is None:
            urdf = read_wheel_geometry(model, wheels)
            if radius is None:
                if urdf.radius is None:
                    raise MmplanError(
                        f"wheel_radius not given and wheels {list(wheels)} carry no common "
                        "cylinder about their axis in the URDF",
                        key=RADIUS_KEY,
                    )
                radius = urdf.radius
            if half_axle is None:
                half_axle = urdf.half_axle
        if cfg.wheel_radius is not None:
            check_wheel_radius(model, wheels, radius)
        platform = cls(
            model,
            wheels,
            radius,
            half_axle,
            cfg.x,
            cfg.y,
            cfg.theta,
            (signs[0], signs[1]),
        )
        _check_rolling(model, platform, wheels, half_axle, planar)
        notes += geometry_mismatches(model, wheels, radius, half_axle)
        if cfg.wheels is not None:  # detected: every wheel-like joint is a wheel
            notes += unconstrained_wheels(model, wheel_like_joints(model, planar), wheels)
        return platform, notes


def _sides(model: RobotModel, cfg: DifferentialDriveConfig) -> tuple[tuple[str, ...], ...]:
    """(right, left) wheel joints of ``cfg.wheels``, or detected: two wheel-like joints
    as :func:`mmplan.robots.wheels.detect_wheels` finds them, more grouped by side."""
    planar = (cfg.x, cfg.y, cfg.theta)
    if isinstance(cfg.wheels, WheelSides):
        return cfg.wheels.right, cfg.wheels.left
    if cfg.wheels is not None:
        return (cfg.wheels[0],), (cfg.wheels[1],)
    found = wheel_like_joints(model, planar)
    if len(found) > 2:
        with at_key(WHEELS_KEY):
            return wheels_by_side(model, found, cfg.theta)
    from ..robots.wheels import detect_wheels  # yourdfpy: only when not named

    with at_key(WHEELS_KEY):
        detected = detect_wheels(model.urdf_path, exclude=planar)
    return (detected.joints[0],), (detected.joints[1],)


def _skid_steer(
    cls, model: RobotModel, cfg: DifferentialDriveConfig, right, left
) -> tuple[DifferentialDrive, list[str]]:
    """A skid-steer base (:mod:`mmplan.platforms.wheel_sides`): radius from the wheels'
    cylinders unless given, ``a`` = ``track_width / 2``, else ``half_axle``, else half the
    lateral distance between the sides; checked against the URDF's kinematics unless an
    effective track other than the wheels' is given (then a note says they slip)."""
    wheels = (*right, *left)
    check_wheel_joints(model, wheels)
    signs = dict(zip(wheels, wheel_axis_signs(model, wheels, cfg.theta), strict=True))
    urdf = read_wheel_geometry(model, wheels)
    radius = cfg.wheel_radius if cfg.wheel_radius is not None else urdf.radius
    if radius is None:
        raise MmplanError(
            f"wheel_radius not given and wheels {list(wheels)} carry no common "
            "cylinder about their axis in the URDF",
            key=RADIUS_KEY,
        )
    check_wheel_radius(model, wheels, radius)
    geometric = side_half_track(model, right, left, cfg.theta)
    given = cfg.half_axle if cfg.track_width is None else 0.5 * cfg.track_width
    half_axle = geometric if given is None else given
    followers = tuple((n, 0, signs[n]) for n in right[1:]) + tuple(
        (n, 1, signs[n]) for n in left[1:]
    )
    platform = cls(
        model,
        (right[0], left[0]),
        radius,
        half_axle,
        cfg.x,
        cfg.y,
        cfg.theta,
        (signs[right[0]], signs[left[0]]),
        followers,
    )
    notes = unconstrained_wheels(model, wheel_like_joints(model, (cfg.x, cfg.y, cfg.theta)), wheels)
    if abs(half_axle - geometric) > 1e-4:
        notes.append(
            f"track width {2 * half_axle:g} m differs from {2 * geometric:g} m between the "
            f"wheels of {model.source_label}: an effective track, the wheels slip when turning"
        )
        return platform, notes
    _check_rolling(model, platform, wheels, half_axle, planar=(cfg.x, cfg.y, cfg.theta))
    return platform, notes


def _check_rolling(model, platform, wheels, half_axle, planar) -> None:
    """PlatformError when the rows let a wheel's contact slip (URDF kinematics)."""
    slip = contact_slip(model, platform)
    if max(slip.values()) > ROLLING_TOLERANCE:
        worst = ", ".join(f"'{k}' at {v:.3g} m/s" for k, v in slip.items())
        x, y, theta = planar
        raise PlatformError(
            f"the differential-drive constraints do not match {model.source_label}: for "
            f"motions they allow, the wheel contact points slip ({worst} per unit |q'|); "
            f"check that wheels {list(wheels)} are listed (right, left), "
            f"half_axle = {half_axle:g} m, and the planar joints {x}, {y}, {theta}"
        )
