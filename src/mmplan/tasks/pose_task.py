"""Full pose of a frame (6-D): position and orientation, the orientation error on SO(3).

Error, with ``p, R`` the frame's world position and orientation and ``p_d, R_d`` the
reference (world angular velocities ``w``, ``w_d``: ``R' = [w]x R``)::

    e = (e_p, e_o),   e_p = p - p_d,   e_o = log(R_e),   R_e = R R_d^T

``R_e' = [w_e]x R_e`` with ``w_e = w - R_e w_d``, hence

    e_o'  = L(e_o) w_e,              L(phi) = J_l(phi)^-1 = I - [phi]x / 2 + a(th) [phi]x^2
    e_o'' = L J_w q'' + L (J_w' q' - [w_e]x R_e w_d - R_e w_d') + L' w_e

with ``th = ||phi||``, ``a(th) = 1/th^2 - (1 + cos th) / (2 th sin th)`` (``J_l`` the left
Jacobian of SO(3)) and ``L' = -[phi']x / 2 + b(th) (phi . phi') [phi]x^2
+ a(th) ([phi']x [phi]x + [phi]x [phi']x)``, ``b = a'(th) / th``, ``phi' = e_o'``. So the
task Jacobian is ``[J_v; L J_w]`` and the drift ``[J_v' q' - p_d''; ...]`` as above, and
``e'' = J q'' + drift`` holds exactly (checked by finite differences in the tests): the
error dynamics of Eqs. (13) and (20) then apply to all six rows. ``e_o`` is defined for
orientation errors below half a turn (``th < pi``: at pi the log map jumps to the
opposite axis, so a run that gets there stops as singular).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
import pinocchio as pin

from ..exceptions import FrameNotFound, MmplanError, SingularityError
from ..model import RobotModel
from ..references import PoseReference, Reference
from .task import Task, TaskSection, TaskState

COMPONENTS = ("x", "y", "z", "rx", "ry", "rz")
_SERIES_BELOW = 0.1  # [rad]: series of a(th), b(th) below, closed forms above


_EYE3 = np.eye(3)
_EYE3.flags.writeable = False


def skew(v: np.ndarray) -> np.ndarray:
    """``[v]x``, (3, 3), with ``[v]x u = v x u``."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def log_coefficients(theta: float) -> tuple[float, float]:
    """``a(th) = 1/th^2 - (1 + cos th)/(2 th sin th)`` and ``b(th) = a'(th)/th``;
    series ``a = 1/12 + th^2/720 + th^4/30240 + th^6/1209600``,
    ``b = 1/360 + th^2/7560 + th^4/201600 + th^6/5987520`` near 0 (the closed form of
    ``b`` loses digits to cancellation there, about 1e-16 / th^4)."""
    if theta < _SERIES_BELOW:
        t2 = theta * theta
        return (
            1.0 / 12 + t2 / 720 + t2 * t2 / 30240 + t2**3 / 1209600,
            1.0 / 360 + t2 / 7560 + t2 * t2 / 201600 + t2**3 / 5987520,
        )
    half_cot = 1.0 / np.tan(0.5 * theta)
    a = 1.0 / theta**2 - half_cot / (2 * theta)
    half_sin = np.sin(0.5 * theta)
    b = -2.0 / theta**4 + half_cot / (2 * theta**3) + 1.0 / (4 * theta**2 * half_sin**2)
    return float(a), float(b)


def inverse_left_jacobian(phi: np.ndarray) -> np.ndarray:
    """``L(phi) = J_l(phi)^-1``, (3, 3): ``d/dt log(R) = L(log R) w`` for ``R' = [w]x R``."""
    a, _ = log_coefficients(float(np.linalg.norm(phi)))
    P = skew(phi)
    return _inverse_left_jacobian(a, P, P @ P)


def inverse_left_jacobian_rate(phi: np.ndarray, phi_dot: np.ndarray) -> np.ndarray:
    """``d/dt L(phi)`` along ``phi'``, (3, 3)."""
    a, b = log_coefficients(float(np.linalg.norm(phi)))
    P = skew(phi)
    return _inverse_left_jacobian_rate(a, b, phi, P, P @ P, phi_dot)


def _inverse_left_jacobian(a: float, P: np.ndarray, PP: np.ndarray) -> np.ndarray:
    """``L = I - P / 2 + a P^2`` from ``a(|phi|)`` (:func:`log_coefficients`), ``P =
    [phi]x`` and ``PP = P @ P`` (the parts :meth:`PoseTask.compute` shares with ``L'``)."""
    return _EYE3 - 0.5 * P + a * PP


def _inverse_left_jacobian_rate(a, b, phi, P, PP, phi_dot) -> np.ndarray:
    """``L' = -[phi']x / 2 + b (phi . phi') P^2 + a ([phi']x P + P [phi']x)`` from the
    parts of :func:`_inverse_left_jacobian` and ``b(|phi|)``."""
    dP = skew(phi_dot)
    return -0.5 * dP + b * float(phi @ phi_dot) * PP + a * (dP @ P + P @ dP)


class PoseTaskConfig(TaskSection):
    """``task`` of type ``pose``: a frame's position and orientation (6-D, log map)."""

    type: Literal["pose"] = "pose"


class PoseTask(Task):
    """``f(q)`` = the pose of frame ``frame``: error ``(p - p_d, log(R R_d^T))`` [m, rad].

    Args:
        model: Robot model.
        frame: Task frame (end-effector).
        reference: A :class:`~mmplan.references.PoseReference` (dimension 6).
    """

    Config = PoseTaskConfig
    reference: PoseReference

    def __init__(self, model: RobotModel, frame: str, reference: Reference):
        if not isinstance(reference, PoseReference):
            raise MmplanError(
                f"a pose task needs a pose reference (type pose or fixed_pose), got "
                f"{type(reference).__name__} of dimension {reference.dim}"
            )
        self.frame = frame
        try:
            self.frame_id = model.frame_id(frame)
        except FrameNotFound as exc:
            exc.key = "task.frame"
            raise
        self.component_names = COMPONENTS
        self.manipulability_rows = np.arange(6)
        self.dim = 6
        self.reference = reference

    @classmethod
    def from_config(  # type: ignore[override]
        cls, model: RobotModel, cfg: PoseTaskConfig, reference: Reference
    ) -> PoseTask:
        return cls(model, cfg.frame, reference)

    def value(self, model: RobotModel) -> np.ndarray:
        """``(p, log R)`` of the frame, (6,)."""
        placement = model.frame_placement(self.frame_id)
        return np.concatenate([placement.translation, pin.log3(placement.rotation)])

    def reference_transform(self, t: float, placement: np.ndarray) -> np.ndarray:
        """The reference pose ``(R_d(t), p_d(t))`` (``placement`` is not needed)."""
        sample = self.reference.sample_pose(t)
        T = np.array(placement, dtype=float)
        T[:3, :3] = sample.rotation
        T[:3, 3] = sample.position
        return T

    def compute(self, model: RobotModel, q_dot: np.ndarray, t: float) -> TaskState:
        p_d, dp_d, ddp_d, R_d, w_d, dw_d = self.reference.sample_pose(t)
        placement = model.frame_placement(self.frame_id)
        J6 = model.frame_jacobian(self.frame_id)  # (6, nv), [J_v; J_w] world-aligned
        drift6 = model.frame_drift(self.frame_id)  # [J_v' q'; J_w' q']
        R_e = placement.rotation @ R_d.T
        phi = pin.log3(R_e)
        theta = math.sqrt(float(phi.dot(phi)))  # np.linalg.norm's arithmetic
        if theta > np.pi - 1e-6:
            raise SingularityError(  # a run stops with status "singular", samples kept
                f"orientation error of frame '{self.frame}' reached half a turn at t = {t:.4f} s:"
                " the log map is not defined there"
            )
        w = J6[3:] @ q_dot
        Rw_d = R_e @ w_d
        w_e = w - Rw_d
        # L and dL as inverse_left_jacobian(_rate) compute them, the shared parts once
        a, b = log_coefficients(theta)
        P = skew(phi)
        PP = P @ P
        L = _inverse_left_jacobian(a, P, PP)
        phi_dot = L @ w_e
        dL = _inverse_left_jacobian_rate(a, b, phi, P, PP, phi_dot)

        error = np.concatenate([placement.translation - p_d, phi])
        error_rate = np.concatenate([J6[:3] @ q_dot - dp_d, phi_dot])
        jacobian = np.vstack([J6[:3], L @ J6[3:]])
        drift_o = L @ (drift6[3:] - cross(w_e, Rw_d) - R_e @ dw_d) + dL @ w_e
        drift = np.concatenate([drift6[:3] - ddp_d, drift_o])
        return TaskState(error, error_rate, jacobian, drift)


def cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``u x v`` for 3-vectors, (3,): ``np.cross``'s arithmetic (each component one
    difference of two products), without its general-shape overhead."""
    u0, u1, u2 = u.tolist()
    v0, v1, v2 = v.tolist()
    return np.array((u1 * v2 - u2 * v1, u2 * v0 - u0 * v2, u0 * v1 - u1 * v0))
