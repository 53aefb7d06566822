"""The steering objective: the steering angles of a curvature invert the car-like rows,
the pure-pursuit curvature is the circle's, the PD term is the potential's gradient, it
drops out where nothing steers, and an Ackermann car steers round a 90-degree turn."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from mmplan.config import load_task_file
from mmplan.exceptions import ConfigError
from mmplan.model import RobotModel
from mmplan.objectives import Steering
from mmplan.planner import Planner
from mmplan.platforms import PLATFORMS, build_platform

from .conftest import CONFIGS, ROBOTS
from .test_ackermann import FRONT, front_contact_velocity

TURN = CONFIGS / "z1_ackermann_turn_eq20.yaml"


@pytest.fixture(scope="module", params=["turntable", "ackermann"])
def car(request):
    """A car-like platform of each form, on its packaged URDF."""
    if request.param == "turntable":
        model = RobotModel(ROBOTS / "z1_car_like.urdf")
        cfg = PLATFORMS["car_like"].Config()
    else:
        model = RobotModel(ROBOTS / "z1_ackermann.urdf")
        cfg = PLATFORMS["car_like"].Config(steering=("delta_l", "delta_r"))
    return model, build_platform(model, cfg)[0]


def _rot(theta: float) -> np.ndarray:
    return np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])


@pytest.mark.parametrize("kappa", [-1.2, -0.4, 0.0, 0.25, 0.8])
def test_angles_of_a_curvature_invert_the_rows(car, kappa):
    """At delta*(kappa), every base motion the rows allow with the steering held turns
    about one centre: the rear axle midpoint m moves along the heading with
    theta' = kappa v (Pfaffian null space, any heading); Ackermann hinges keep g = 0."""
    model, platform = car
    geo = platform.steering_geometry()
    angles = geo.angles(kappa)
    theta = 0.7
    q = np.zeros(model.nv)
    q[geo.indices], q[platform.theta_index] = angles, theta
    A = platform.compute_matrix(q)
    free = [i for i in range(model.nv) if i not in set(geo.indices.tolist())]
    null = np.linalg.svd(A[:, free])[2][np.linalg.matrix_rank(A[:, free], 1e-10) :]
    planar = [free.index(i) for i in platform.planar_indices]
    motion = null[np.argmax(np.linalg.norm(null[:, planar], axis=1))]
    V, w = motion[planar[:2]], motion[planar[2]]
    R = _rot(theta)
    m = R @ geo.point
    v_m = V + w * np.array((-m[1], m[0]))
    forward = (R @ geo.forward) @ v_m
    assert abs(forward) > 1e-3
    assert abs((R @ geo.lateral) @ v_m) < 1e-12
    assert w / forward == pytest.approx(kappa, abs=1e-10)
    if len(angles) == 2:
        assert abs(platform.ackermann(angles)[0]) < 1e-14
    L = 0.6  # the packaged cars' wheelbase; bicycle form for the turntable
    if len(angles) == 1:
        assert angles[0] == pytest.approx(math.atan(L * kappa), abs=1e-12)


def _steering(car) -> tuple[Steering, RobotModel]:
    model, platform = car
    frame = model.frame_id("gripperStator")
    steering = Steering(
        platform.steering_geometry(), platform.planar_indices, model.nv, frame, ("x", "y", "z")
    )
    return steering, model


def test_curvature_is_the_circle_through_the_target(car, rng):
    """kappa is that of the circle tangent to the heading at m through the planar target
    d_xy = f_xy - e_xy: its centre m + a / kappa lies 1 / |kappa| from the target."""
    steering, model = _steering(car)
    geo = steering.geometry
    for _ in range(10):
        q = rng.uniform(-0.4, 0.4, model.nv)
        error = rng.uniform(-1.5, 1.5, 3) + np.array([-1.0, 0.0, 0.0])  # the target ahead
        model.update(q)
        kappa = steering.curvature(model, q, error)
        target = model.frame_placement(steering.frame_id).translation[:2] - error[:2]
        R = _rot(q[steering.itheta])
        m = q[[steering.ix, steering.iy]] + R @ geo.point
        if np.sum((target - m) ** 2) < steering.lookahead_sq:
            continue
        centre = m + (R @ geo.lateral) / kappa
        assert np.linalg.norm(target - centre) == pytest.approx(1 / abs(kappa), rel=1e-9)


def test_pd_term_is_the_potentials_negative_gradient(car, rng):
    """g = -dU/d delta (central differences) for U = k_p/2 ||delta - delta*||^2 with
    delta* frozen, zero elsewhere; d = -k_d on the steering coordinates only; delta*
    stays within the range less the margin."""
    steering, model = _steering(car)
    idx = steering.indices
    for _ in range(5):
        q = rng.uniform(-0.3, 0.3, model.nv)
        error = rng.normal(size=3)
        model.update(q)
        target = steering.target_angles(model, q, error)
        lo, hi = steering.bounds
        assert np.all((lo <= target) & (target <= hi))
        out = np.zeros(model.nv)
        steering.update(model, 0.0, q, np.zeros(model.nv), error, np.zeros(3), out)

        def potential(x, target=target):
            return 0.5 * steering.stiffness * np.sum((x[idx] - target) ** 2)

        h = 1e-6
        fd = np.array(
            [-(potential(q + h * e) - potential(q - h * e)) / (2 * h) for e in np.eye(model.nv)]
        )
        np.testing.assert_allclose(out, fd, atol=1e-8)
    gain = np.zeros(model.nv)
    gain[idx] = -steering.damping
    assert np.array_equal(steering.velocity_gain, gain)


def test_steering_drops_out_where_nothing_steers(tmp_path):
    """Listed on the paper's differential drive, it builds nothing: the plan is the
    default plan to the bit."""
    data = yaml.safe_load((CONFIGS / "paper_eq20.yaml").read_text())
    data["robot"]["urdf"] = str((CONFIGS / data["robot"]["urdf"]).resolve())
    data["simulation"]["duration"] = 2.0
    plain = tmp_path / "plain.yaml"
    plain.write_text(yaml.safe_dump(data))
    data["generator"]["objectives"] = [
        {"type": "manipulability"},
        {"type": "platform_damping"},
        {"type": "steering"},
    ]
    listed = tmp_path / "listed.yaml"
    listed.write_text(yaml.safe_dump(data))
    a = Planner.from_task_file(load_task_file(plain))
    b = Planner.from_task_file(load_task_file(listed))
    assert len(b.generator.objectives) == 2
    ra, rb = a.run(), b.run()
    assert np.array_equal(ra.q, rb.q) and np.array_equal(ra.q_ddot, rb.q_ddot)


@pytest.fixture(scope="module")
def turn():
    planner = Planner.from_task_file(load_task_file(TURN))
    return planner, planner.run()


def test_an_ackermann_car_steers_round_a_90_degree_turn(turn):
    """configs/z1_ackermann_turn_eq20.yaml: the base turns by 90 degrees, the tool is
    tracked (max ||e|| < 1e-3 after the 2 s approach), both hinges vary over more than
    0.2 rad within the steering range, and the platform stops at the end."""
    planner, result = turn
    assert result.status == "ok", result.message
    theta = result.q[:, planner.platform.theta_index]
    assert theta[-1] - theta[0] > math.pi / 2 - 0.1
    assert result.error_norm[result.t >= 2.0].max() < 1e-3
    hinges = planner.platform.hinge_indices
    lo, hi = planner.platform.steering_range
    assert np.all(np.ptp(result.q[:, hinges], axis=0) > 0.2)
    assert lo <= result.q[:, hinges].min() and result.q[:, hinges].max() <= hi
    assert result.wheel_speed_norm[-1] < 0.1


def test_the_turn_keeps_the_front_wheels_rolling_and_the_ackermann_condition(turn):
    """Both front wheels' slip (Pinocchio's kinematics of the URDF) below 1e-9 m/s and
    |g| below 1e-9 at every fifth sample of the turn."""
    planner, result = turn
    model, platform = planner.model, planner.platform
    worst_slip = worst_g = 0.0
    for q, v in zip(result.q[::5], result.q_dot[::5], strict=True):
        worst_g = max(worst_g, abs(platform.ackermann(q[platform.hinge_indices])[0]))
        for wheel, hinge in FRONT:
            forward, lateral = front_contact_velocity(model, q, v, wheel, hinge)
            worst_slip = max(worst_slip, abs(lateral), abs(forward))
    assert worst_slip < 1e-9 and worst_g < 1e-9


def test_a_margin_wider_than_the_range_is_a_keyed_error(tmp_path):
    """A steering margin that leaves no range is an error under its objective's key."""
    data = yaml.safe_load((CONFIGS / "z1_ackermann_position_eq20.yaml").read_text())
    data["robot"]["urdf"] = str(ROBOTS / "z1_ackermann.urdf")
    data["generator"]["objectives"] = [{"type": "steering", "margin": 0.7}]
    path = tmp_path / "car.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=r"margin in \[0, 0.6\)") as err:
        Planner.from_task_file(load_task_file(path))
    assert err.value.key == "generator.objectives.0"
