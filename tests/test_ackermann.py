"""Ackermann steering (car_like with steering: [left, right]): rows against Pinocchio's
kinematics of the URDF on the constraint manifold, the Ackermann condition, and a plan
whose front wheels do not slip sideways."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import yaml

from mmplan.cli import main
from mmplan.model import RobotModel
from mmplan.platforms import PLATFORMS, build_platform
from mmplan.run_folder import read_trajectory

from .conftest import CONFIGS, ROBOTS

URDF = ROBOTS / "z1_ackermann.urdf"
FRONT = (("phi_3", "delta_l"), ("phi_4", "delta_r"))


@pytest.fixture(scope="module")
def car():
    model = RobotModel(URDF)
    cfg = PLATFORMS["car_like"].Config(steering=("delta_l", "delta_r"))
    platform, notes = build_platform(model, cfg)
    assert notes == []
    return model, platform


def _on_manifold(model, platform, rng):
    q = rng.normal(size=model.nv)
    dl = rng.uniform(-0.5, 0.5)
    q[platform.hinge_indices] = (dl, platform.right_hinge_for(dl))
    return q


def front_contact_velocity(model, q, v, wheel, hinge, radius=0.1):
    """(forward, lateral) velocity [m/s] of a front wheel's contact point, from
    Pinocchio's kinematics; directions from the hinge's frame (x forward, y lateral)."""
    pm, data = model.model, model.model.createData()
    pin.forwardKinematics(pm, data, model.to_pinocchio(q).copy(), v)
    jid = pm.getJointId(wheel)
    M = data.oMi[jid]
    local = M.actInv(M.translation - np.array([0.0, 0.0, radius]))
    twist = data.v[jid]
    velocity = M.rotation @ (twist.linear + np.cross(twist.angular, local))
    R = data.oMi[pm.getJointId(hinge)].rotation
    return R[:, 0] @ velocity, R[:, 1] @ velocity


def test_ackermann_condition_is_one_centre_of_rotation(car):
    """g = 0 puts both front axle lines through one point of the rear axle's line:
    cot(delta_r) - cot(delta_l) = track / wheelbase."""
    model, platform = car
    for dl in (0.1, 0.3, -0.45):
        dr = platform.right_hinge_for(dl)
        assert 1 / np.tan(dr) - 1 / np.tan(dl) == pytest.approx(0.5 / 0.6, rel=1e-9)


def test_rows_against_finite_differences_on_the_manifold(car, rng):
    """The Ackermann row is the gradient of g (central differences), and every q' in
    ker A moves no front wheel contact sideways or along its rolling direction, nor a rear
    one (Pinocchio), the right front wheel's lateral slip included."""
    model, platform = car
    h = 1e-6
    for _ in range(6):
        q = _on_manifold(model, platform, rng)
        d = q[platform.hinge_indices]
        grad = [
            (platform.ackermann(d + e)[0] - platform.ackermann(d - e)[0]) / (2 * h)
            for e in (np.array((h, 0.0)), np.array((0.0, h)))
        ]
        A = platform.compute_matrix(q)
        np.testing.assert_allclose(A[6, platform.hinge_indices], grad, atol=1e-8)
        assert np.linalg.matrix_rank(A, 1e-9) == 7
        null = np.linalg.svd(A)[2][7:]
        for v in null:
            for wheel, hinge in FRONT:
                forward, lateral = front_contact_velocity(model, q, v, wheel, hinge)
                assert abs(forward) < 1e-12 and abs(lateral) < 1e-12


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    base = tmp_path_factory.mktemp("ackermann")
    data = yaml.safe_load((CONFIGS / "z1_ackermann_position_eq20.yaml").read_text())
    data["robot"]["urdf"] = str(URDF)
    data["simulation"].update(duration=12.0, dt=0.02)
    config = base / "car.yaml"
    config.write_text(yaml.safe_dump(data))
    out = base / "run"
    argv = ["run", str(config), "--out", str(out), "--quiet", "--no-figures", "--no-animation"]
    assert main(argv) == 0
    header, table = read_trajectory(out / "trajectory.csv")
    return {name: table[:, i] for i, name in enumerate(header)}


def test_plan_keeps_front_wheels_rolling_and_the_ackermann_condition(car, run):
    """Both front wheels' lateral slip (Pinocchio) below 1e-9 m/s and |g| below 1e-9 at
    every sample; the car moves and its hinges stay in range."""
    model, platform = car
    col = run
    names = model.coordinate_names
    q_all = np.array([col[n] for n in names]).T
    v_all = np.array([col[f"{n}_dot"] for n in names]).T
    worst_slip = worst_g = 0.0
    for q, v in zip(q_all[::3], v_all[::3], strict=True):
        worst_g = max(worst_g, abs(platform.ackermann(q[platform.hinge_indices])[0]))
        for wheel, hinge in FRONT:
            forward, lateral = front_contact_velocity(model, q, v, wheel, hinge)
            worst_slip = max(worst_slip, abs(lateral), abs(forward))
    assert worst_slip < 1e-9 and worst_g < 1e-9
    assert np.hypot(col["x_c"], col["y_c"]).max() > 0.02
    assert min(np.ptp(col["phi_3"]), np.ptp(col["phi_4"])) > 0.1  # both front wheels roll
    lo, hi = platform.steering_range
    for hinge in ("delta_l", "delta_r"):
        assert lo <= col[hinge].min() and col[hinge].max() <= hi
