"""The 6-D pose task: orientation error log(R R_d^T), its Jacobian and drift by finite
differences (e'' = J q'' + drift), at large, small and zero orientation errors."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from mmplan.exceptions import MmplanError, SingularityError
from mmplan.model import RobotModel
from mmplan.references import Circle, FixedPose, PoseReference, Rotation, Slerp
from mmplan.tasks import PoseTask
from mmplan.tasks.pose_task import (
    _SERIES_BELOW,
    inverse_left_jacobian,
    inverse_left_jacobian_rate,
    log_coefficients,
)

from .conftest import ROBOTS

FRAME = "panda_hand_tcp"


@pytest.fixture(scope="module")
def panda():
    return RobotModel(ROBOTS / "panda_diffdrive.urdf")


def _task_along_path(model, task, q0, v, a):
    """TaskState along q(t) = q0 + v t + a t^2 / 2 (so q' = v + a t, q'' = a)."""

    def state(t):
        q, q_dot = q0 + v * t + 0.5 * a * t * t, v + a * t
        model.update(q, q_dot)
        return task.compute(model, q_dot, t)

    return state


def _check_derivatives(state, a, h=1e-4, tol=1e-6):
    s0, sp, sm = state(0.0), state(h), state(-h)
    rate_fd = (sp.error - sm.error) / (2 * h)
    accel_fd = (sp.error_rate - sm.error_rate) / (2 * h)
    scale = 1.0 + np.abs(accel_fd).max()
    assert np.allclose(s0.error_rate, rate_fd, atol=tol)
    assert np.allclose(s0.jacobian @ a + s0.drift, accel_fd, atol=tol * scale)
    return s0


def _reference_at(model, q, delta_rpy, moving=True):
    """A pose reference whose orientation is the frame's at q turned by delta_rpy."""
    model.update(q)
    M = model.frame_placement(model.frame_id(FRAME))
    R_d = pin.rpy.rpyToMatrix(*delta_rpy) @ M.rotation
    rpy = pin.rpy.matrixToRpy(R_d)
    if not moving:
        return FixedPose(M.translation + 0.05, rpy)
    position = Circle(M.translation, 0.1, 0.8, 0.2, axes=((1, 0, 0), (0, 0.6, 0.8)))
    return PoseReference(position, Rotation([0.3, -0.5, 1.0], 0.4, rpy))


@pytest.mark.parametrize(
    "delta",
    [
        (0.9, -1.2, 1.1),  # about 1.9 rad
        (0.3, 0.2, -0.1),  # moderate
        (0.03, -0.06, 0.03),  # inside the series branch of a(th), b(th)
        (0.0, 0.0, 0.0),  # zero orientation error at t = 0
    ],
)
def test_pose_error_jacobian_and_drift_by_finite_differences(panda, rng, delta):
    """e' = J q' - d' and e'' = J q'' + drift hold for the SO(3) log error (moving ref)."""
    q0 = rng.uniform(-1.0, 1.0, panda.nv)
    v = rng.uniform(-1.0, 1.0, panda.nv)
    a = rng.uniform(-1.0, 1.0, panda.nv)
    task = PoseTask(panda, FRAME, _reference_at(panda, q0, delta))
    s0 = _check_derivatives(_task_along_path(panda, task, q0, v, a), a)
    assert np.linalg.norm(s0.error[3:]) == pytest.approx(np.linalg.norm(delta), rel=0.3, abs=1e-9)


def test_pose_error_with_fixed_pose_reference(panda, rng):
    """Against a fixed pose the drift is the frame's own (d' = d'' = 0), still exact."""
    q0 = rng.uniform(-1.0, 1.0, panda.nv)
    v, a = rng.uniform(-1.0, 1.0, (2, panda.nv))
    task = PoseTask(panda, FRAME, _reference_at(panda, q0, (0.2, 0.1, -0.3), moving=False))
    _check_derivatives(_task_along_path(panda, task, q0, v, a), a)


def test_error_is_position_difference_and_log_of_relative_rotation(panda, rng):
    """e = (p - p_d, log(R R_d^T)): zero on the reference, the rotation vector otherwise."""
    q = rng.uniform(-1.0, 1.0, panda.nv)
    panda.update(q)
    M = panda.frame_placement(panda.frame_id(FRAME))
    on = PoseTask(panda, FRAME, FixedPose(M.translation, pin.rpy.matrixToRpy(M.rotation)))
    assert np.allclose(on.compute(panda, np.zeros(panda.nv), 0.0).error, 0.0, atol=1e-12)
    R_d = pin.exp3(np.array([0.0, 0.0, -0.4])) @ M.rotation  # frame is +0.4 rad about z
    off = PoseTask(panda, FRAME, FixedPose(M.translation - [0.1, 0, 0], pin.rpy.matrixToRpy(R_d)))
    e = off.compute(panda, np.zeros(panda.nv), 0.0).error
    assert np.allclose(e, [0.1, 0, 0, 0, 0, 0.4], atol=1e-12)


def test_log_coefficients_are_continuous_at_the_series_switch():
    """a(th) and b(th) from the series and the closed forms agree at the switch point."""
    below = log_coefficients(_SERIES_BELOW * (1 - 1e-9))
    above = log_coefficients(_SERIES_BELOW * (1 + 1e-9))
    assert below == pytest.approx(above, rel=1e-8)
    assert log_coefficients(0.0) == pytest.approx((1 / 12, 1 / 360))


def test_inverse_left_jacobian_maps_angular_velocity_to_log_rate(rng):
    """d/dt log(R(t)) = L(log R) w for R' = [w]x R, and L' matches its finite difference."""
    phi = rng.normal(size=3)
    phi *= 1.3 / np.linalg.norm(phi)
    w = rng.normal(size=3)
    h = 1e-6
    R = pin.exp3(phi)
    log_rate = (pin.log3(pin.exp3(w * h) @ R) - pin.log3(pin.exp3(-w * h) @ R)) / (2 * h)
    assert np.allclose(inverse_left_jacobian(phi) @ w, log_rate, atol=1e-7)
    phi_dot = rng.normal(size=3)
    L_plus, L_minus = (inverse_left_jacobian(phi + k * h * phi_dot) for k in (1, -1))
    dL = (L_plus - L_minus) / (2 * h)
    assert np.allclose(inverse_left_jacobian_rate(phi, phi_dot), dL, atol=1e-7)


def test_pose_task_needs_a_pose_reference(panda):
    """A 3-D position reference for a pose task is an error naming what is needed."""
    with pytest.raises(MmplanError, match="needs a pose reference"):
        PoseTask(panda, FRAME, Circle([0, 0, 0], 0.1))


def test_unknown_pose_frame_is_named(panda):
    """A pose task on a frame the robot lacks names the frame."""
    with pytest.raises(MmplanError, match="unknown frame 'panda_hand_tpc'"):
        PoseTask(panda, "panda_hand_tpc", FixedPose([0, 0, 0]))


def test_half_turn_orientation_error_is_reported(panda):
    """At an orientation error of pi the log map is undefined: a SingularityError (a run
    stops with status singular, keeping its samples), never NaN."""
    q = np.zeros(panda.nv)
    panda.update(q)
    M = panda.frame_placement(panda.frame_id(FRAME))
    R_d = M.rotation @ pin.exp3(np.array([np.pi, 0.0, 0.0]))
    task = PoseTask(panda, FRAME, FixedPose(M.translation, pin.rpy.matrixToRpy(R_d)))
    with pytest.raises(SingularityError, match="half a turn"):
        task.compute(panda, np.zeros(panda.nv), 0.0)


def test_slerp_reference_with_pose_task_is_exact(panda, rng):
    """The pose task with a slerp orientation reference mid-motion passes the same check."""
    q0 = rng.uniform(-1.0, 1.0, panda.nv)
    v, a = rng.uniform(-1.0, 1.0, (2, panda.nv))
    panda.update(q0)
    M = panda.frame_placement(panda.frame_id(FRAME))
    rpy = pin.rpy.matrixToRpy(M.rotation)
    reference = PoseReference(Circle(M.translation, 0.1), Slerp(rpy, rpy + 0.5, 2.0, -1.0))
    task = PoseTask(panda, FRAME, reference)
    _check_derivatives(_task_along_path(panda, task, q0, v, a), a)


def _compute_as_written_first(task, model, q_dot, t):
    """PoseTask.compute as first written (np.cross, np.linalg.norm, L and dL by their
    functions): the arithmetic its faster form must keep to the bit."""
    p_d, dp_d, ddp_d, R_d, w_d, dw_d = task.reference.sample_pose(t)
    placement = model.frame_placement(task.frame_id)
    J6 = model.frame_jacobian(task.frame_id)
    drift6 = model.frame_drift(task.frame_id)
    R_e = placement.rotation @ R_d.T
    phi = pin.log3(R_e)
    w = J6[3:] @ q_dot
    Rw_d = R_e @ w_d
    w_e = w - Rw_d
    L = inverse_left_jacobian(phi)
    phi_dot = L @ w_e
    dL = inverse_left_jacobian_rate(phi, phi_dot)
    error = np.concatenate([placement.translation - p_d, phi])
    error_rate = np.concatenate([J6[:3] @ q_dot - dp_d, phi_dot])
    jacobian = np.vstack([J6[:3], L @ J6[3:]])
    drift_o = L @ (drift6[3:] - np.cross(w_e, Rw_d) - R_e @ dw_d) + dL @ w_e
    drift = np.concatenate([drift6[:3] - ddp_d, drift_o])
    return error, error_rate, jacobian, drift


@pytest.mark.parametrize("delta", [(0.9, -1.2, 1.1), (0.3, 0.2, -0.1), (0.03, -0.06, 0.03)])
def test_compute_keeps_its_first_arithmetic_to_the_bit(panda, rng, delta):
    """compute (norm and log coefficients once, the cross product written out) gives
    the bits of the form first written, at random states, both log-coefficient branches
    included: the shipped pose plans do not move."""
    from mmplan.tasks.pose_task import cross

    for _ in range(100):
        u, w = rng.standard_normal((2, 3)) * rng.choice([1e-9, 1.0, 1e3])
        assert np.array_equal(cross(u, w), np.cross(u, w))
    q0 = rng.uniform(-1.0, 1.0, panda.nv)
    task = PoseTask(panda, FRAME, _reference_at(panda, q0, delta))
    for _ in range(60):
        q = q0 + rng.uniform(-0.3, 0.3, panda.nv)
        v = rng.uniform(-1.0, 1.0, panda.nv)
        t = rng.uniform(0.0, 10.0)
        panda.update(q, v)
        got = task.compute(panda, v, t)
        for a, b in zip(got, _compute_as_written_first(task, panda, v, t), strict=True):
            assert np.array_equal(a, b)
