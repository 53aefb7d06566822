"""Skid steer: a four-wheel differential drive (wheels grouped by side) planned and
exported; contact velocities from Pinocchio's kinematics of the URDF, not mmplan's rows."""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin
import pytest
import yaml

from mmplan.cli import main
from mmplan.model import RobotModel
from mmplan.platforms import PLATFORMS, build_platform
from mmplan.run_folder import read_trajectory

from .conftest import CONFIGS, ROBOTS

URDF = ROBOTS / "z1_skid_steer.urdf"
WHEELS = {"right": ["phi_2", "phi_4"], "left": ["phi_1", "phi_3"]}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A 14 s run of configs/z1_skid_steer_position_eq20.yaml (dt 0.02) and its bag."""
    base = tmp_path_factory.mktemp("skid")
    data = yaml.safe_load((CONFIGS / "z1_skid_steer_position_eq20.yaml").read_text())
    data["robot"]["urdf"] = str(URDF)
    data["simulation"].update(duration=14.0, dt=0.02)
    config = base / "skid.yaml"
    config.write_text(yaml.safe_dump(data))
    out = base / "run"
    argv = ["run", str(config), "--out", str(out), "--quiet", "--no-figures", "--no-animation"]
    assert main(argv) == 0
    header, table = read_trajectory(out / "trajectory.csv")
    return out, {name: table[:, i] for i, name in enumerate(header)}


def test_wheels_are_detected_by_side_and_named_alike():
    """Detection groups the four wheels by side as the task file names them."""
    model = RobotModel(URDF)
    detected, notes = build_platform(model, PLATFORMS["differential_drive"].Config())
    named, _ = build_platform(model, PLATFORMS["differential_drive"].Config(wheels=WHEELS))
    assert notes == []
    assert detected.describe() == named.describe()
    assert detected.describe()["right"] == WHEELS["right"]
    assert detected.num_constraints == 5
    assert detected.describe()["half_axle"] == pytest.approx(0.25)


def test_wheel_like_joints_left_out_are_named():
    """Two wheels of a four-wheel base named: the other two are the note naming them
    (here the rows also let the named off-centre wheels slip: an error)."""
    from mmplan.exceptions import PlatformError
    from mmplan.platforms.urdf_wheels import unconstrained_wheels
    from mmplan.platforms.wheel_sides import wheel_like_joints

    model = RobotModel(URDF)
    found = wheel_like_joints(model, ("x_c", "y_c", "theta"))
    assert found == ["phi_1", "phi_2", "phi_3", "phi_4"]
    (note,) = unconstrained_wheels(model, found, ("phi_2", "phi_1"))
    assert "['phi_3', 'phi_4']" in note and "platform.wheels" in note
    cfg = PLATFORMS["differential_drive"].Config(wheels=("phi_2", "phi_1"))
    with pytest.raises(PlatformError, match="slip"):
        build_platform(model, cfg)


def test_effective_track_is_a_note():
    model = RobotModel(URDF)
    cfg = PLATFORMS["differential_drive"].Config(wheels=WHEELS, track_width=0.7)
    platform, notes = build_platform(model, cfg)
    assert platform.describe()["half_axle"] == 0.35
    assert any("track width 0.7 m differs from 0.5 m" in n for n in notes)


def test_both_wheels_of_a_side_turn_together_and_roll(run):
    """Each side's wheels turn at one rate; the base turns and drives; every wheel's
    contact point has zero velocity along the platform's x (rolling) and z, and the
    platform origin none sideways, from Pinocchio's kinematics, at every sample."""
    out, col = run
    for a, b in (("phi_1", "phi_3"), ("phi_2", "phi_4")):
        np.testing.assert_allclose(col[f"{a}_dot"], col[f"{b}_dot"], atol=1e-9)
        assert np.abs(col[f"{a}_dot"]).max() > 0.1
    assert np.ptp(col["theta"]) > 0.05 and np.abs(col["x_c"]).max() > 0.05
    model = RobotModel(URDF)
    pm, data = model.model, model.model.createData()
    names = model.coordinate_names
    q_all = np.array([col[n] for n in names]).T
    v_all = np.array([col[f"{n}_dot"] for n in names]).T
    theta = pm.getJointId("theta")
    worst = 0.0
    for q, v in zip(q_all[::5], v_all[::5], strict=True):
        pin.forwardKinematics(pm, data, model.to_pinocchio(q).copy(), v)
        R = data.oMi[theta].rotation
        for wheel in ("phi_1", "phi_2", "phi_3", "phi_4"):
            jid = pm.getJointId(wheel)
            M = data.oMi[jid]
            point = M.translation - np.array([0.0, 0.0, 0.1])  # r below the centre
            local = M.actInv(point)
            twist = data.v[jid]
            velocity = M.rotation @ (twist.linear + np.cross(twist.angular, local))
            worst = max(worst, abs(R[:, 0] @ velocity), abs(R[:, 2] @ velocity))
        base = data.oMi[theta].rotation @ data.v[theta].linear
        worst = max(worst, abs(R[:, 1] @ base))
    assert worst < 1e-9
    summary = json.loads((out / "summary.json").read_text())
    assert summary["platform_stopped_at_s"] is not None


def test_exported_joint_states_carry_all_four_wheels(run, tmp_path):
    """/joint_states of `mmplan export` names and moves every wheel."""
    from .test_export import read_bag

    out, col = run
    bag = tmp_path / "skid.bag"
    assert main(["export", str(out), "-o", str(bag), "--quiet"]) == 0
    states = read_bag(bag)["/joint_states"][1]
    names = list(states[0][1].name)
    assert {"phi_1", "phi_2", "phi_3", "phi_4"} <= set(names)
    last = np.array(states[-1][1].position)
    for wheel in ("phi_1", "phi_2", "phi_3", "phi_4"):
        assert last[names.index(wheel)] == pytest.approx(col[wheel][-1], abs=1e-9)
        assert abs(col[wheel][-1]) > 0.1
