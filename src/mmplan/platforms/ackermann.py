"""Ackermann steering: ``car_like`` with ``steering: [left_hinge, right_hinge]``.

Coordinates ``q_p = (x_c, y_c, theta, delta_l, delta_r, phi_r, phi_l, phi_fl, phi_fr)``:
the platform pose, the two steering hinges (revolute about the vertical, axis signs
``s_i``), the driven rear wheels and the front wheels, each spinning about its own joint
under its hinge. Geometry in the platform frame at ``delta = 0``: rear axle through ``m``
along ``a``, rear wheel centres ``c_i`` rolling along ``f_i``; hinge pivots ``h_i``,
front wheel centres ``h_i + e_i`` (``e_i`` along the wheel's axle ``b_i``), rolling along
``F_i = b_i x z``. With ``R = Rz(theta)``, ``S_i = Rz(s_i delta_i)``, ``V = (x_c', y_c')``
and, for a front direction ``u`` of wheel ``i``, the steered contact row::

    rho_i(u) q' = (R S_i u) . V + ((h_i + S_i e_i) x S_i u)_z theta' + s_i (e_i x u)_z delta_i'

the seven rows are::

    rear axle, no lateral slip:    (R a) . V + (m x a)_z theta'                 = 0
    rolling, rear wheel i:         (R f_i) . V + (c_i x f_i)_z theta' - r phi_i'  = 0
    rolling, front wheel i:        rho_i(F_i) q' - r_f phi_fi'                   = 0
    front left, no lateral slip:   rho_l(b_l) q'                                 = 0
    Ackermann (holonomic):         dg/d delta_l delta_l' + dg/d delta_r delta_r' = 0

with ``g = P_l Q_r - P_r Q_l``, ``P_i = ((h_i - m) x n_i)_z``, ``Q_i = (a x n_i)_z``,
``n_i = S_i b_i``: ``g = 0`` says both front axle lines meet the rear axle's line in one
point (one instantaneous centre of rotation), so the right front wheel's lateral slip,
not a row, vanishes with the others. ``g`` is kept at acceleration level by its row and
drift ``d^2g/d delta_l^2 delta_l'^2 + 2 d^2g/(d delta_l d delta_r) delta_l' delta_r' +
d^2g/d delta_r^2 delta_r'^2`` (``d^2g/d delta_i^2 = -g``); the initial hinge angles must
satisfy it. Drifts of the steered rows: ``(theta' + s_i delta_i') (z x R S_i u) . V +
s_i delta_i' theta' (h_i x (z x S_i u))_z``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..exceptions import PlatformError
from ..kernels.generators import PLATFORM_ACKERMANN
from ..kernels.steering import ackermann_rows
from ..model import RobotModel
from .contacts import contact_slip
from .platform import (
    RADIUS_KEY,
    ROLLING_TOLERANCE,
    WHEELS_KEY,
    PlatformConstraint,
    WheelContact,
    compiled_rows_match,
)
from .steering import SteeringGeometry
from .urdf_wheels import (
    GEOMETRY_TOLERANCE,
    cross2,
    horizontal,
    joints_below,
    place_joints,
    rot2,
    rotate_z,
    unconstrained_wheels,
    wheel_joints,
    wheel_radius,
)

#: Task-file key of the steering joints.
STEERING_KEY = "platform.steering"


class Ackermann(PlatformConstraint):
    """Pfaffian rows of an Ackermann-steered car (module docstring).

    Args:
        model: The robot model that holds the coordinates.
        hinges: Steering hinge joints (left, right).
        rear: Driven rear wheel joints (right, left).
        front: Front wheel joints (left, right), each under its hinge.
        radii: ``(r, r_f)``, rear and front wheel radius [m].
        rear_centres: ``c_r, c_l``, (2, 2) [m]; rear_axles: their joint axes, (2, 2), unit.
        pivots: ``h_l, h_r``, (2, 2) [m]; offsets: ``e_l, e_r``, (2, 2) [m].
        front_axles: ``b_l, b_r``, the front wheels' joint axes at ``delta = 0``, (2, 2).
        signs: ``(s_l, s_r)``, +1 for a hinge axis pointing up.
        steering_range: ``(lo, hi)`` of both hinges [rad].
        frames: Each front wheel's (forward, lateral) directions in its hinge's frame,
            (2, 2, 3), for :meth:`wheel_contacts`.
        x, y, theta: Names of the planar platform coordinates.
    """

    type_name = "car_like"
    campion_class = (1, 1)

    def __init__(
        self,
        model: RobotModel,
        hinges: tuple[str, str],
        rear: tuple[str, str],
        front: tuple[str, str],
        radii: tuple[float, float],
        rear_centres: np.ndarray,
        rear_axles: np.ndarray,
        pivots: np.ndarray,
        offsets: np.ndarray,
        front_axles: np.ndarray,
        signs: tuple[float, float],
        steering_range: tuple[float, float],
        frames: np.ndarray,
        x: str = "x_c",
        y: str = "y_c",
        theta: str = "theta",
    ):
        if not (radii[0] > 0 and radii[1] > 0):
            raise PlatformError(f"wheel radii must be positive, got {list(radii)}", key=RADIUS_KEY)
        lo, hi = (float(v) for v in steering_range)
        if not (-math.pi / 2 < lo < hi < math.pi / 2):
            raise PlatformError(
                f"steering range [{lo:g}, {hi:g}] rad of hinges {list(hinges)} must be an "
                "interval inside (-pi/2, pi/2)"
            )
        self.nv = model.nv
        self.hinges, self.rear, self.front = tuple(hinges), tuple(rear), tuple(front)
        self.r, self.r_front = float(radii[0]), float(radii[1])
        self.steering_range = (lo, hi)
        self.x_index, self.y_index, self.theta_index = (int(model.index(n)) for n in (x, y, theta))
        self.hinge_indices = model.indices(list(hinges))
        self.wheel_indices = model.indices([*rear, *front])
        self.platform_indices = np.array(
            [
                self.x_index,
                self.y_index,
                self.theta_index,
                *self.hinge_indices,
                *self.wheel_indices,
            ],
            dtype=int,
        )
        self.c = np.asarray(rear_centres, dtype=float).reshape(2, 2)
        axles = np.asarray(rear_axles, dtype=float).reshape(2, 2)
        self.f = np.column_stack((axles[:, 1], -axles[:, 0]))
        lateral = self.c[1] - self.c[0]
        self.a = lateral / np.linalg.norm(lateral)
        self.m = 0.5 * (self.c[0] + self.c[1])
        self.h = np.asarray(pivots, dtype=float).reshape(2, 2)
        self.e = np.asarray(offsets, dtype=float).reshape(2, 2)
        self.b = np.asarray(front_axles, dtype=float).reshape(2, 2)
        self.F = np.column_stack((self.b[:, 1], -self.b[:, 0]))
        self.s = np.array([1.0 if v > 0 else -1.0 for v in signs])
        self.frames = np.asarray(frames, dtype=float).reshape(2, 2, 3)
        self._names = model.coordinate_names
        self._matrix = np.zeros((7, self.nv))
        self._matrix[0, self.theta_index] = cross2(self.m, self.a)
        for i in range(2):
            self._matrix[1 + i, self.theta_index] = cross2(self.c[i], self.f[i])
            self._matrix[1 + i, self.wheel_indices[i]] = -self.r
            self._matrix[3 + i, self.wheel_indices[2 + i]] = -self.r_front

    @property
    def num_constraints(self) -> int:
        return 7

    def kernel_form(self) -> tuple | None:
        """``(PLATFORM_ACKERMANN, (x, y, theta, left, right), constants, rows)`` (see
        :meth:`PlatformConstraint.kernel_form`; the constants those of
        :func:`mmplan.kernels.steering.ackermann_rows`, the hinges' indices the columns):
        the compiled evaluation forms these rows and their drift with the operations of
        the methods below, their products by the same BLAS routines. Used only where, on
        this machine, the compiled rows equal the methods' to the bit at a few states
        (else None: the methods are called)."""
        cls = type(self)
        methods = (cls.compute_matrix, cls.compute_drift, cls._steered, cls.ackermann)
        own = (Ackermann.compute_matrix, Ackermann.compute_drift, Ackermann._steered)
        if methods != (*own, Ackermann.ackermann):
            return None
        vectors = [self.a, *self.f, *self.F, *self.b, *self.h, *self.e, self.m, self.s]
        constants = np.concatenate(vectors)
        left, right = (int(j) for j in self.hinge_indices)
        columns = (self.x_index, self.y_index, self.theta_index, left, right)
        if not compiled_rows_match(self, ackermann_rows, columns, constants, [left, right]):
            return None
        return PLATFORM_ACKERMANN, columns, constants, self._matrix.copy()

    def _steered(self, i: int, u: np.ndarray, th: float, delta: float):
        """``(R S u, ((h + S e) x S u)_z, s (e x u)_z)`` of front wheel ``i``."""
        S = rot2(self.s[i] * delta)
        n = S @ u
        return rot2(th) @ n, cross2(self.h[i] + S @ self.e[i], n), self.s[i] * cross2(self.e[i], u)

    def ackermann(
        self, deltas: Sequence[float] | np.ndarray
    ) -> tuple[float, np.ndarray, np.ndarray]:
        """``g``, its gradient (2,) and Hessian (2, 2) in ``(delta_l, delta_r)``."""
        n = [rot2(self.s[i] * deltas[i]) @ self.b[i] for i in range(2)]
        P = [cross2(self.h[i] - self.m, n[i]) for i in range(2)]
        Q = [cross2(self.a, n[i]) for i in range(2)]
        dP = [self.s[i] * cross2(self.h[i] - self.m, rotate_z(n[i])) for i in range(2)]
        dQ = [self.s[i] * cross2(self.a, rotate_z(n[i])) for i in range(2)]
        g = P[0] * Q[1] - P[1] * Q[0]
        grad = np.array((dP[0] * Q[1] - P[1] * dQ[0], P[0] * dQ[1] - dP[1] * Q[0]))
        mixed = dP[0] * dQ[1] - dP[1] * dQ[0]
        return g, grad, np.array([[-g, mixed], [mixed, -g]])

    def compute_matrix(self, q: np.ndarray) -> np.ndarray:
        """``A(q)``, shape (7, nv): rear lateral, rear rolling (right, left), front
        rolling (left, right), front left lateral, Ackermann."""
        th = float(q[self.theta_index])
        deltas = [float(q[j]) for j in self.hinge_indices]
        A = self._matrix.copy()
        xy = [self.x_index, self.y_index]
        R = rot2(th)
        A[0, xy] = R @ self.a
        A[1, xy], A[2, xy] = R @ self.f[0], R @ self.f[1]
        for row, i, u in ((3, 0, self.F[0]), (4, 1, self.F[1]), (5, 0, self.b[0])):
            A[row, xy], A[row, self.theta_index], A[row, self.hinge_indices[i]] = self._steered(
                i, u, th, deltas[i]
            )
        A[6, self.hinge_indices] = self.ackermann(deltas)[1]
        return A

    def compute_drift(self, q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
        """``A'(q, q') q'``, shape (7,) (module docstring)."""
        th = float(q[self.theta_index])
        deltas = [float(q[j]) for j in self.hinge_indices]
        rates = np.array([float(q_dot[j]) for j in self.hinge_indices])
        V = np.array((float(q_dot[self.x_index]), float(q_dot[self.y_index])))
        w = float(q_dot[self.theta_index])
        R = rot2(th)
        out = np.zeros(7)
        out[0] = w * (rotate_z(R @ self.a) @ V)
        out[1], out[2] = (w * (rotate_z(R @ f) @ V) for f in self.f)
        for row, i, u in ((3, 0, self.F[0]), (4, 1, self.F[1]), (5, 0, self.b[0])):
            n = rot2(self.s[i] * deltas[i]) @ u
            dd = self.s[i] * rates[i]
            out[row] = (w + dd) * (rotate_z(R @ n) @ V) + dd * w * cross2(self.h[i], rotate_z(n))
        out[6] = rates @ self.ackermann(deltas)[2] @ rates
        return out

    def wheel_contacts(self) -> list[WheelContact]:
        """Rear wheels roll without slipping (3 directions); the front wheels roll (their
        forward direction, in the hinge's frame) and the left one does not slide along
        its axle (the right one's lateral slip vanishes with ``g = 0``)."""
        contacts = [WheelContact(n, np.zeros(3), self.r, n, np.eye(3)) for n in self.rear]
        for i, (wheel, hinge) in enumerate(zip(self.front, self.hinges, strict=True)):
            directions = self.frames[i] if i == 0 else self.frames[i][:1]
            contacts.append(WheelContact(wheel, np.zeros(3), self.r_front, hinge, directions))
        return contacts

    def range_violation(self, q: np.ndarray) -> str | None:
        """A message when a hinge leaves ``[lo, hi]`` (by more than 1e-9 rad)."""
        lo, hi = self.steering_range
        for name, j in zip(self.hinges, self.hinge_indices, strict=True):
            delta = float(q[j])
            if not lo - 1e-9 <= delta <= hi + 1e-9:
                return (
                    f"steering angle {name} = {delta:.4g} rad outside its range "
                    f"[{lo:.4g}, {hi:.4g}] rad (platform.steering_range or the URDF limits)"
                )
        g = self.ackermann([float(q[j]) for j in self.hinge_indices])[0]
        if abs(g) > 1e-6:
            return (
                f"steering hinges {list(self.hinges)} violate the Ackermann condition "
                f"(g = {g:.3g} m^2): start them on it (right hinge from the left one)"
            )
        return None

    def steering_geometry(self) -> SteeringGeometry:
        """Both hinges: each front wheel's axle line through ``h_i + S_i e_i`` along
        ``S_i b_i`` (angles for one curvature meet the Ackermann condition)."""
        return SteeringGeometry(
            np.asarray(self.hinge_indices, dtype=int).copy(), self.m.copy(), self.a.copy(),
            self.h.copy(), self.e.copy(), self.b.copy(), self.s.copy(), self.steering_range,
        )  # fmt: skip

    def coordinate_ranges(self) -> dict[str, tuple[float, float]]:
        """Both hinges' ``[lo, hi]`` [rad]."""
        return dict.fromkeys(self.hinges, self.steering_range)

    def describe(self) -> dict[str, float | str | list]:
        return {
            "wheel_radius": self.r,
            "front_wheel_radius": self.r_front,
            "steering": list(self.hinges),
            "steering_range": list(self.steering_range),
            "wheelbase": float(abs(np.dot(0.5 * (self.h[0] + self.h[1]) - self.m, self.f[0]))),
        }

    def right_hinge_for(self, delta_l: float) -> float:
        """The right hinge angle [rad] that satisfies ``g = 0`` for ``delta_l`` (Newton
        from ``delta_l``)."""
        d = np.array((delta_l, delta_l), dtype=float)
        for _ in range(50):
            g, grad, _ = self.ackermann(d)
            if abs(g) < 1e-15:
                break
            d[1] -= g / grad[1]
        return float(d[1])


def build_ackermann(model: RobotModel, cfg) -> tuple[Ackermann, list[str]]:
    """:class:`Ackermann` of a ``car_like`` section with ``steering: [left, right]``:
    the hinges' placements, the one wheel-like joint under each (its front wheel), the
    driven rear pair (``platform.wheels`` or the other two, by y), radii from the
    cylinders, the range from ``steering_range`` or both hinges' URDF limits; rows
    checked against the URDF's kinematics."""
    planar = (cfg.x, cfg.y, cfg.theta)
    for name in planar:
        model.index(name)
    hinges = (cfg.steering[0], cfg.steering[1])
    if len(set(hinges)) != 2:
        raise PlatformError(f"steering hinges {list(hinges)} must be two joints", key=STEERING_KEY)
    found = dict(wheel_joints(model, exclude=planar))
    placed_hinges = place_joints(model, hinges, cfg.theta)
    if placed_hinges[0].origin[1] <= placed_hinges[1].origin[1]:
        raise PlatformError(
            f"platform.steering {list(hinges)} must be (left, right): '{hinges[0]}' is not "
            f"left of '{hinges[1]}'",
            key=STEERING_KEY,
        )
    front = (_front_wheel(model, hinges[0], found), _front_wheel(model, hinges[1], found))
    rear = _rear_pair(model, cfg, [n for n in found if n not in front])
    notes = unconstrained_wheels(model, found, (*rear, *front))
    radius = wheel_radius(model, rear, found, cfg.wheel_radius)
    front_radius = wheel_radius(model, front, found, None)
    placed_rear = place_joints(model, rear, cfg.theta)
    placed_front = place_joints(model, front, cfg.theta)
    pivots = np.array([p.origin[:2] for p in placed_hinges])
    b = np.array(
        [horizontal(p.axis, f"axis of wheel joint '{p.name}'", WHEELS_KEY) for p in placed_front]
    )
    offsets = np.array([p.origin[:2] for p in placed_front]) - pivots
    frames = []
    for i, hinge in enumerate(placed_hinges):
        if abs(abs(hinge.axis[2]) - 1.0) > GEOMETRY_TOLERANCE:
            raise PlatformError(
                f"steering hinge '{hinge.name}' axis {np.round(hinge.axis, 6).tolist()} is not "
                "vertical in the platform frame",
                key=STEERING_KEY,
            )
        if abs(cross2(offsets[i], b[i])) > 1e-6:
            raise PlatformError(
                f"front wheel '{front[i]}' centre is not on its axle line through hinge "
                f"'{hinge.name}' (offset {np.round(offsets[i], 6).tolist()} m)",
                key=STEERING_KEY,
            )
        forward = np.array((b[i][1], -b[i][0], 0.0))
        lateral = np.array((b[i][0], b[i][1], 0.0))
        frames.append(np.array([hinge.rotation.T @ forward, hinge.rotation.T @ lateral]))
    limits = [_urdf_range(model, h) for h in hinges]
    lo_hi = cfg.steering_range or (max(lo for lo, _ in limits), min(hi for _, hi in limits))
    signs = (float(placed_hinges[0].axis[2]), float(placed_hinges[1].axis[2]))
    rear_axles = np.array(
        [horizontal(p.axis, f"axis of wheel joint '{p.name}'", WHEELS_KEY) for p in placed_rear]
    )
    platform = Ackermann(
        model, hinges, rear, front, (radius, front_radius),
        np.array([p.origin[:2] for p in placed_rear]), rear_axles,
        pivots, offsets, b, signs, lo_hi,
        np.array(frames), *planar,
    )  # fmt: skip
    slip = contact_slip(model, platform)
    if max(slip.values()) > ROLLING_TOLERANCE:
        worst = ", ".join(f"'{k}' at {v:.3g} m/s" for k, v in slip.items())
        raise PlatformError(
            f"the Ackermann constraints do not match {model.source_label}: for motions they "
            f"allow, the wheel contacts slip ({worst} per unit |q'|); check platform.wheels "
            f"{list(rear)} (right, left) and platform.steering {list(hinges)} (left, right)"
        )
    return platform, notes


def _front_wheel(model: RobotModel, hinge: str, found: dict) -> str:
    """The one wheel-like joint under steering hinge ``hinge``."""
    model.index(hinge)
    under = [n for n in joints_below(model, hinge) if n in found]
    if len(under) != 1:
        raise PlatformError(
            f"steering hinge '{hinge}' carries {len(under)} wheel joint(s) {under}: an "
            "Ackermann hinge carries one front wheel spinning about its own joint",
            key=STEERING_KEY,
        )
    return under[0]


def _rear_pair(model: RobotModel, cfg, rear: list[str]) -> tuple[str, str]:
    """The driven rear wheels (right, left): ``platform.wheels``, else the two wheel-like
    joints not under a hinge, ordered by their y."""
    if cfg.wheels is not None:
        for name in cfg.wheels:
            model.index(name)
        return (cfg.wheels[0], cfg.wheels[1])
    if len(rear) != 2:
        raise PlatformError(
            f"wheel detection in {model.source_label}: an Ackermann car needs 2 driven rear "
            f"wheels (wheel-like joints not under a hinge), found {rear}; name them in "
            "platform.wheels",
            key=WHEELS_KEY,
        )
    ys = [p.origin[1] for p in place_joints(model, rear, cfg.theta)]
    return (rear[0], rear[1]) if ys[0] < ys[1] else (rear[1], rear[0])


def _urdf_range(model: RobotModel, hinge: str) -> tuple[float, float]:
    """``[lower, upper]`` of a hinge from the URDF (Pinocchio's limits)."""
    if hinge in model.continuous:
        raise PlatformError(
            f"steering hinge '{hinge}' is continuous (no range): give platform.steering_range",
            key=STEERING_KEY,
        )
    pm = model.model
    iq = pm.joints[pm.getJointId(hinge)].idx_q
    return float(pm.lowerPositionLimit[iq]), float(pm.upperPositionLimit[iq])
