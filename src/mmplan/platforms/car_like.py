"""Car-like platform, class (1,1): a steered front axle and two driven rear wheels.

Coordinates ``q_p = (x_c, y_c, theta, delta, phi_r, phi_l)``: the platform pose, the
steering angle ``delta`` (a revolute joint about the vertical, axis sign ``s = +-1``) and
the rear wheel angles. All geometry is read in the platform frame at ``delta = 0``: rear
wheel centres ``c_r, c_l`` on one axle of direction ``a`` (their midpoint ``m``), each
wheel rolling along ``f_i = a_i x z`` (``a_i`` its joint axis); the steering pivot ``p``;
the front wheels, cylinders fixed to the steering link (not joints), on one axle of
direction ``b`` through ``p + d`` (``d`` from the pivot to the front axle midpoint). With
``R = Rz(theta)``, ``V = (x_c', y_c')`` and ``S = Rz(s delta)``, four rows::

    rear axle, no lateral slip:   (R a) . V + (m x a)_z theta'                      = 0
    rolling, rear wheel i:        (R f_i) . V + (c_i x f_i)_z theta' - r phi_i'       = 0
    front axle, no lateral slip:  (R S b) . V + ((p + S d) x S b)_z theta'
                                  + s (d x b)_z delta'                              = 0

(the front row is the contact velocity of the steered axle along its own lateral
direction ``S b``; both front wheels on that axle then satisfy it). ``A`` depends on
``theta`` and ``delta``; its drift, with ``psi' = theta' + s delta'``::

    A' q' = ( theta' (z x R a) . V,  theta' (z x R f_i) . V,
              psi' (z x R S b) . V + s theta' delta' (p x (z x S b))_z ).

Range: the steering angle must stay in ``[lo, hi]`` (``platform.steering_range``, else
the steering joint's URDF limits), a sub-interval of ``(-pi/2, pi/2)``. The planner does
not yet bound it while planning (a joint-limits QP is future work); it checks it: a task
file whose initial state lies outside is rejected, and a run that leaves it stops with
status ``diverged`` and a message naming the joint and the range.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np
from pydantic import Field, field_validator

from ..exceptions import PlatformError
from ..kernels.generators import PLATFORM_CAR_LIKE
from ..kernels.steering import car_like_rows
from ..model import RobotModel
from ..schema import PositiveReal, Real
from .ackermann import build_ackermann
from .contacts import contact_slip
from .platform import (
    RADIUS_KEY,
    ROLLING_TOLERANCE,
    WHEELS_KEY,
    PlatformConstraint,
    PlatformSection,
    WheelContact,
    check_wheel_joints,
    compiled_rows_match,
)
from .steering import SteeringGeometry
from .urdf_wheels import (
    GEOMETRY_TOLERANCE,
    cross2,
    horizontal,
    joints_below,
    place_joints,
    rigid_wheels,
    rot2,
    rotate_z,
    unconstrained_wheels,
    wheel_joints,
    wheel_radius,
)


class CarLikeConfig(PlatformSection):
    """``platform`` of type ``car_like`` (front-steered, rear-driven, class (1,1))."""

    type: Literal["car_like"] = "car_like"
    steering: str | tuple[str, str] | None = Field(
        None,
        description="steering joint (revolute about the vertical), or the two hinges "
        "[left, right] of Ackermann steering; None: detected (one joint)",
    )
    wheels: tuple[str, str] | None = Field(
        None, description="driven rear wheel joints (right, left); None: detected"
    )
    wheel_radius: PositiveReal | None = Field(
        None, description="rear wheel r [m]; None: from the URDF"
    )
    steering_range: tuple[Real, Real] | None = Field(
        None, description="[lo, hi] of the steering angle [rad]; None: the URDF's limits"
    )

    @field_validator("steering_range")
    @classmethod
    def _inside_quarter_turns(cls, value):
        if value is not None and not (-math.pi / 2 < value[0] < value[1] < math.pi / 2):
            raise ValueError(
                f"steering range [{value[0]:g}, {value[1]:g}] rad must be an interval inside "
                "(-pi/2, pi/2)"
            )
        return value


class CarLike(PlatformConstraint):
    """Pfaffian rows of a car-like base (see the module docstring).

    Args:
        model: The robot model that holds the coordinates.
        steering: Steering joint name.
        wheels: Driven rear wheel joints (right, left).
        wheel_radius: Rear wheel ``r`` [m].
        rear_centres: ``c_r, c_l`` in the platform frame, (2, 2) [m].
        rear_axles: ``a_r, a_l``, the joint axes in the platform frame, (2, 2), unit.
        pivot: Steering pivot ``p``, (2,) [m].
        front_offset: ``d``, pivot to front axle midpoint at ``delta = 0``, (2,) [m].
        front_axle: ``b`` at ``delta = 0``, (2,), unit.
        steering_sign: ``s``, +1 when the steering axis points up.
        steering_range: ``(lo, hi)`` [rad].
        front_wheels: Front wheel contacts for :meth:`wheel_contacts`: (centre in the
            steering joint's frame (3,), radius, lateral direction in that frame (3,)).
        x, y, theta: Names of the planar platform coordinates.
    """

    type_name = "car_like"
    Config = CarLikeConfig
    campion_class = (1, 1)

    def __init__(
        self,
        model: RobotModel,
        steering: str,
        wheels: tuple[str, str],
        wheel_radius: float,
        rear_centres: np.ndarray,
        rear_axles: np.ndarray,
        pivot: np.ndarray,
        front_offset: np.ndarray,
        front_axle: np.ndarray,
        steering_sign: float,
        steering_range: tuple[float, float],
        front_wheels: Sequence[tuple[np.ndarray, float, np.ndarray]] = (),
        x: str = "x_c",
        y: str = "y_c",
        theta: str = "theta",
    ):
        if len(wheels) != 2:
            raise PlatformError(
                f"a car-like base needs 2 driven rear wheels, got {list(wheels)}", key=WHEELS_KEY
            )
        if not wheel_radius > 0:
            raise PlatformError(
                f"wheel_radius must be positive, got {wheel_radius}", key=RADIUS_KEY
            )
        if len(set(wheels)) != len(wheels):
            raise PlatformError(f"wheel joints {list(wheels)} repeat a joint", key=WHEELS_KEY)
        check_wheel_joints(model, wheels)
        model.index(steering)
        lo, hi = (float(v) for v in steering_range)
        if not (-math.pi / 2 < lo < hi < math.pi / 2):
            raise PlatformError(
                f"steering range [{lo:g}, {hi:g}] rad of joint '{steering}' must be an interval "
                "inside (-pi/2, pi/2)"
            )
        self.nv = model.nv
        self.r = float(wheel_radius)
        self.steering, self.wheels = steering, tuple(wheels)
        self.steering_range = (lo, hi)
        self.x_index, self.y_index, self.theta_index = (int(model.index(n)) for n in (x, y, theta))
        self.delta_index = int(model.index(steering))
        self.wheel_indices = model.indices(list(wheels))
        self.platform_indices = np.array(
            [self.x_index, self.y_index, self.theta_index, self.delta_index, *self.wheel_indices],
            dtype=int,
        )
        self.c = np.asarray(rear_centres, dtype=float).reshape(2, 2)
        axles = np.asarray(rear_axles, dtype=float).reshape(2, 2)
        self.f = np.column_stack((axles[:, 1], -axles[:, 0]))  # f_i = a_i x z
        lateral = self.c[1] - self.c[0]
        self.a = lateral / np.linalg.norm(lateral)
        for name, axle in zip(wheels, axles, strict=True):
            if abs(cross2(axle, self.a)) > GEOMETRY_TOLERANCE:
                raise PlatformError(
                    f"rear wheel '{name}' axle {np.round(axle, 6).tolist()} is not along the "
                    f"line through both rear wheel centres {np.round(self.a, 6).tolist()}"
                )
        self.m = 0.5 * (self.c[0] + self.c[1])
        self.p = np.asarray(pivot, dtype=float).reshape(2)
        self.d = np.asarray(front_offset, dtype=float).reshape(2)
        self.b = np.asarray(front_axle, dtype=float).reshape(2)
        self.s = 1.0 if steering_sign > 0 else -1.0
        self.front_wheels = list(front_wheels)
        self._names = model.coordinate_names
        self._theta_name = theta
        self._k_delta = self.s * cross2(self.d, self.b)
        self._rear_theta = np.array(
            [cross2(self.m, self.a), *(cross2(c, f) for c, f in zip(self.c, self.f, strict=True))]
        )
        self._matrix = np.zeros((4, self.nv))
        self._matrix[:3, self.theta_index] = self._rear_theta
        self._matrix[1, self.wheel_indices[0]] = -self.r
        self._matrix[2, self.wheel_indices[1]] = -self.r
        self._matrix[3, self.delta_index] = self._k_delta
        for delta in (lo, 0.5 * (lo + hi), hi):
            q = np.zeros(self.nv)
            q[self.delta_index] = delta
            if np.linalg.matrix_rank(self.compute_matrix(q)[:, self.platform_indices], 1e-9) < 4:
                raise PlatformError(
                    f"car-like rows of steering joint '{steering}' lose rank at delta = "
                    f"{delta:g} rad: the front axle lies on the rear axle's line"
                )

    @property
    def num_constraints(self) -> int:
        return 4

    def kernel_form(self) -> tuple | None:
        """``(PLATFORM_CAR_LIKE, (x, y, theta, delta), constants, rows)`` (see
        :meth:`PlatformConstraint.kernel_form`; the constants those of
        :func:`mmplan.kernels.steering.car_like_rows`): the compiled evaluation forms
        these rows and their drift with the operations of the two methods below, their
        products by the same BLAS routines. Used only where, on this machine, the
        compiled rows equal the methods' to the bit at a few states (else None: the
        methods are called)."""
        cls = type(self)
        methods = (cls.compute_matrix, cls.compute_drift, cls._front)
        if methods != (CarLike.compute_matrix, CarLike.compute_drift, CarLike._front):
            return None
        constants = np.concatenate([self.a, *self.f, self.p, self.d, self.b, [self.s]])
        columns = (self.x_index, self.y_index, self.theta_index, self.delta_index)
        if not compiled_rows_match(self, car_like_rows, columns, constants, [self.delta_index]):
            return None
        return PLATFORM_CAR_LIKE, columns, constants, self._matrix.copy()

    def _front(self, delta: float) -> tuple[np.ndarray, np.ndarray]:
        """``S b`` and ``p + S d`` in the platform frame."""
        S = rot2(self.s * delta)
        return S @ self.b, self.p + S @ self.d

    def compute_matrix(self, q: np.ndarray) -> np.ndarray:
        """``A(q)``, shape (4, nv): rear lateral, rolling right, rolling left, front
        lateral."""
        th, delta = float(q[self.theta_index]), float(q[self.delta_index])
        R = rot2(th)
        n, P = self._front(delta)
        A = self._matrix.copy()
        xy = [self.x_index, self.y_index]
        A[0, xy] = R @ self.a
        A[1, xy] = R @ self.f[0]
        A[2, xy] = R @ self.f[1]
        A[3, xy] = R @ n
        A[3, self.theta_index] = cross2(P, n)
        return A

    def compute_drift(self, q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
        """``A'(q, q') q'``, shape (4,) (module docstring)."""
        th, delta = float(q[self.theta_index]), float(q[self.delta_index])
        R = rot2(th)
        n, _ = self._front(delta)
        V = np.array((float(q_dot[self.x_index]), float(q_dot[self.y_index])))
        w, dd = float(q_dot[self.theta_index]), float(q_dot[self.delta_index])
        psi = w + self.s * dd
        return np.array(
            (
                w * (rotate_z(R @ self.a) @ V),
                w * (rotate_z(R @ self.f[0]) @ V),
                w * (rotate_z(R @ self.f[1]) @ V),
                psi * (rotate_z(R @ n) @ V) + self.s * w * dd * cross2(self.p, rotate_z(n)),
            )
        )

    def wheel_contacts(self) -> list[WheelContact]:
        """Rear wheels roll without slipping (all 3 directions); each front wheel, fixed
        to the steering link, does not slide along its axle."""
        rear = [WheelContact(name, np.zeros(3), self.r, name, np.eye(3)) for name in self.wheels]
        front = [
            WheelContact(self.steering, centre, radius, self.steering, lateral[None, :])
            for centre, radius, lateral in self.front_wheels
        ]
        return rear + front

    def range_violation(self, q: np.ndarray) -> str | None:
        """A message when ``delta`` leaves ``[lo, hi]`` (by more than 1e-9 rad)."""
        delta = float(q[self.delta_index])
        lo, hi = self.steering_range
        if lo - 1e-9 <= delta <= hi + 1e-9:
            return None
        return (
            f"steering angle {self.steering} = {delta:.4g} rad outside its range "
            f"[{lo:.4g}, {hi:.4g}] rad (platform.steering_range or the joint's URDF limits)"
        )

    def describe(self) -> dict[str, float | str | list]:
        return {
            "wheel_radius": self.r,
            "steering": self.steering,
            "steering_range": list(self.steering_range),
            "wheelbase": float(abs(np.dot(self.p + self.d - self.m, self.f[0]))),
        }

    def steering_geometry(self) -> SteeringGeometry:
        """The turntable: one steered line, the front axle through ``p + S d`` along
        ``S b``."""
        return SteeringGeometry(
            np.array([self.delta_index]), self.m.copy(), self.a.copy(), self.p[None].copy(),
            self.d[None].copy(), self.b[None].copy(), np.array([self.s]), self.steering_range,
        )  # fmt: skip

    def coordinate_ranges(self) -> dict[str, tuple[float, float]]:
        """The steering joint's ``[lo, hi]`` [rad] (the joint limits bound it there)."""
        return {self.steering: self.steering_range}

    @classmethod
    def from_config(  # type: ignore[override]
        cls, model: RobotModel, cfg: CarLikeConfig
    ) -> tuple[CarLike, list[str]]:
        """Steering joint and rear wheels (named or detected), their placements and axes
        from the URDF, the front wheels from the cylinders fixed to the steering link, the
        range from ``steering_range`` or the URDF; rows checked against the URDF's
        kinematics (:func:`~mmplan.platforms.contacts.contact_slip`)."""
        if isinstance(cfg.steering, (tuple, list)):
            return build_ackermann(model, cfg)  # type: ignore[return-value]
        planar = (cfg.x, cfg.y, cfg.theta)
        for name in planar:
            model.index(name)
        found = dict(wheel_joints(model, exclude=planar))
        steering = cfg.steering if cfg.steering is not None else _detect_steering(model, cfg)
        model.index(steering)
        placed_steering = place_joints(model, [steering], cfg.theta)[0]
        axis = placed_steering.axis
        if abs(abs(axis[2]) - 1.0) > GEOMETRY_TOLERANCE:
            raise PlatformError(
                f"steering joint '{steering}' axis {np.round(axis, 6).tolist()} is not vertical "
                "in the platform frame"
            )
        rear, wheels = _rear_wheels(model, cfg, found, steering)
        notes = unconstrained_wheels(model, dict.fromkeys(rear), wheels)
        radius = wheel_radius(model, wheels, found, cfg.wheel_radius)
        placed = place_joints(model, wheels, cfg.theta)
        centres = np.array([p.origin[:2] for p in placed])
        axles = np.array(
            [horizontal(p.axis, f"axis of wheel joint '{p.name}'", WHEELS_KEY) for p in placed]
        )
        b, offset, front_contacts = _front_axle(model, steering, placed_steering)
        lo_hi = cfg.steering_range
        if lo_hi is None:
            lo_hi = _urdf_limits(model, steering)
        platform = cls(
            model,
            steering,
            wheels,
            radius,
            centres,
            axles,
            placed_steering.origin[:2],
            offset,
            b,
            1.0 if axis[2] > 0 else -1.0,
            lo_hi,
            front_contacts,
            cfg.x,
            cfg.y,
            cfg.theta,
        )
        slip = contact_slip(model, platform)
        if max(slip.values()) > ROLLING_TOLERANCE:
            worst = ", ".join(f"'{k}' at {v:.3g} m/s" for k, v in slip.items())
            raise PlatformError(
                f"the car-like constraints do not match {model.source_label}: for motions they "
                f"allow, the wheel contacts slip ({worst} per unit |q'|); check that wheels "
                f"{list(wheels)} are listed (right, left), steering joint '{steering}' and the "
                f"planar joints {cfg.x}, {cfg.y}, {cfg.theta}"
            )
        return platform, notes


def _rear_wheels(
    model: RobotModel, cfg: CarLikeConfig, found: dict, steering: str
) -> tuple[list[str], tuple[str, str]]:
    """The wheel joints not under the steering joint, and the driven rear pair (right,
    left): ``platform.wheels``, else the two of them ordered by their y."""
    steered = set(joints_below(model, steering))
    spinning = sorted(steered & set(found))
    if spinning:
        raise PlatformError(
            f"wheel joint(s) {spinning} spin under steering joint '{steering}': car_like "
            "takes the front wheels as fixed to the steering link (lock them with "
            "robot.locked_joints)",
            key=WHEELS_KEY,
        )
    rear = [n for n in found if n not in steered]
    if cfg.wheels is not None:
        for name in cfg.wheels:
            model.index(name)
            if name in steered:
                raise PlatformError(
                    f"wheel joint '{name}' hangs under steering joint '{steering}': "
                    "platform.wheels are the driven rear wheels",
                    key=WHEELS_KEY,
                )
        return rear, (cfg.wheels[0], cfg.wheels[1])
    if len(rear) == 2:
        ys = [p.origin[1] for p in place_joints(model, rear, cfg.theta)]
        return rear, ((rear[0], rear[1]) if ys[0] < ys[1] else (rear[1], rear[0]))
    raise PlatformError(
        f"wheel detection in {model.source_label}: a car-like base needs 2 driven rear "
        f"wheels (continuous joints carrying a cylinder, not under '{steering}'), "
        f"found {rear}; name them in platform.wheels"
    )


def _front_axle(
    model: RobotModel, steering: str, placed_steering
) -> tuple[np.ndarray, np.ndarray, list[tuple[np.ndarray, float, np.ndarray]]]:
    """The front axle of the cylinders fixed to the steering link: its direction ``b``
    (2,), the offset ``d`` (2,) [m] from the pivot to its midpoint at ``delta = 0``, and
    each front wheel's contact (centre and lateral direction in the steering joint's
    frame, radius)."""
    Rs = placed_steering.rotation
    front = [  # cylinders about a horizontal axis: the front wheels
        w for w in rigid_wheels(model, steering) if abs((Rs @ w.axis)[2]) < GEOMETRY_TOLERANCE
    ]
    if not front:
        raise PlatformError(
            f"no front wheel under steering joint '{steering}': car_like needs a cylinder "
            "on the steering link (or a link fixed to it)"
        )
    front_axles = [horizontal(Rs @ w.axis, f"axis of front wheel on '{w.link}'") for w in front]
    b = front_axles[0]
    centres_front = np.array([(placed_steering.origin + Rs @ w.centre)[:2] for w in front])
    for w, axle, centre in zip(front, front_axles, centres_front, strict=True):
        off = centre - centres_front[0]
        if abs(cross2(axle, b)) > GEOMETRY_TOLERANCE or abs(cross2(off, b)) > 1e-6:
            raise PlatformError(
                f"front wheel on link '{w.link}' is not on one axle with the front wheel on "
                f"'{front[0].link}': both must slide along the same line"
            )
    offset = centres_front.mean(axis=0) - placed_steering.origin[:2]
    lateral = Rs.T @ np.array([b[0], b[1], 0.0])  # in the steering joint's frame
    return b, offset, [(w.centre, w.radius, lateral) for w in front]


def _detect_steering(model: RobotModel, cfg) -> str:
    """The one revolute joint (not planar, not a wheel) about the vertical that carries
    a cylinder on its link."""
    planar = {cfg.x, cfg.y, cfg.theta}
    vertical = []
    candidates = [n for n in model.coordinate_names if n not in planar]
    for placed in place_joints(model, candidates, cfg.theta):
        if abs(abs(placed.axis[2]) - 1.0) > GEOMETRY_TOLERANCE:
            continue
        if _is_revolute(model, placed.name) and rigid_wheels(model, placed.name):
            vertical.append(placed.name)
    if len(vertical) != 1:
        raise PlatformError(
            f"steering detection in {model.source_label}: expected 1 revolute joint about the "
            f"vertical carrying a wheel cylinder, found {vertical}; name it in "
            "platform.steering"
        )
    return vertical[0]


def _is_revolute(model: RobotModel, name: str) -> bool:
    joint = model.model.joints[model.model.getJointId(name)]
    return joint.nv == 1 and "R" in joint.shortname().replace("JointModel", "")[:2]


def _urdf_limits(model: RobotModel, steering: str) -> tuple[float, float]:
    """``[lower, upper]`` of the steering joint from the URDF (Pinocchio's limits)."""
    pm = model.model
    jid = pm.getJointId(steering)
    if steering in model.continuous:
        raise PlatformError(
            f"steering joint '{steering}' is continuous (no range): give "
            "platform.steering_range or make it a revolute joint with limits"
        )
    iq = pm.joints[jid].idx_q
    return float(pm.lowerPositionLimit[iq]), float(pm.upperPositionLimit[iq])
