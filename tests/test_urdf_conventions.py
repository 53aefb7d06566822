"""Any real URDF, correctly (issue 10): joint order, wheel-axis signs, named wheels of a
whole mobile manipulator, whether the arm alone can hold the task, the user's file in
messages and the built URDF's hash, pi in mmplan mount, the wheel radius against the URDF,
and the numerical honesty of the integrators and the manipulability gradient."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math

import numpy as np
import pinocchio as pin
import pytest
import yaml

from mmplan.cli import main
from mmplan.config import LoadedTaskFile, load_task_file, validate_task_data
from mmplan.exceptions import ConfigError
from mmplan.model import RobotModel
from mmplan.planner import Planner
from mmplan.robots.library import example_robot_urdf

from .conftest import CONFIGS, PAPER_URDF, ROOT

LEAF_FIRST = """<robot name="leaf_first"><link name="b"/><link name="l1"/><link name="l2"/>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.3 0 0"/>
<axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<joint name="j1" type="revolute"><parent link="b"/><child link="l1"/><axis xyz="0 0 1"/>
<limit lower="-3" upper="3" effort="1" velocity="1"/></joint></robot>"""


def _planner(data: dict, tmp_path) -> Planner:
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(data))
    return Planner.from_task_file(load_task_file(path))


# ------------------------------------------------------------------ 1. joint order
def test_leaf_first_urdf_mounts(tmp_path, capsys):
    """A URDF declaring its joints leaf first (the issue's file) mounts: Pinocchio's order
    (j1, j2) follows the base, and the header lists it."""
    arm = tmp_path / "leaf_first.urdf"
    arm.write_text(LEAF_FIRST)
    out = tmp_path / "x.urdf"
    assert main(["mount", str(arm), "-o", str(out)]) == 0, capsys.readouterr().err
    model = RobotModel(out)
    assert model.coordinate_names == ("x_c", "y_c", "theta", "phi_1", "phi_2", "j1", "j2")
    assert "arm [rad/m]    j1, j2" in out.read_text()
    data = {
        "robot": {"arm": str(arm)},
        "task": {"type": "position", "frame": "l2", "components": ["x", "y"]},
        "reference": {"type": "point", "position": [1.0, 0.5]},
        "simulation": {"duration": 1.0},
    }
    # Through robot.arm: no error under robot.mount. The frame l2 sits on j2's axis, so
    # the arm alone moves it along one direction only, which is reported.
    planner = _planner(data, tmp_path)
    assert any("has rank 1 < 2" in note for note in planner.notes)
    assert planner.model.coordinate_names[5:] == ("j1", "j2")


def test_composition_errors_are_blamed_on_robot_arm():
    """A composed URDF that does not load or order is the arm's fault (robot.arm), not
    the mount pose's (robot.mount), which the user may never have written."""
    from mmplan.config import MountedRobotConfig
    from mmplan.robots.loading import robot_error_key
    from mmplan.robots.mount import CompositionError, MountError

    cfg = MountedRobotConfig(arm="x.urdf")
    assert robot_error_key(cfg, CompositionError("arm x.urdf: ...")) == "robot.arm"
    assert robot_error_key(cfg, MountError("mount needs 'xyz'")) == "robot.mount"


def _plan_point(arm: str, frame: str, locked: dict, q: dict, **sections) -> Planner:
    """A short position task: the frame moves 0.2 m from where it starts (``sections``:
    more task-file sections)."""
    data = {
        **sections,
        "robot": {"arm": arm, "locked_joints": locked},
        "task": {"type": "position", "frame": frame},
        "reference": {"type": "point", "position": [0.0, 0.0, 0.0]},
        "initial_state": {"q": q},
        "simulation": {"duration": 1.0, "dt": 0.05},
    }
    loaded = LoadedTaskFile(validate_task_data(data, "task.yaml"), None)
    planner = Planner.from_task_file(loaded)
    planner.model.update(planner.q0)
    start = planner.model.frame_placement(planner.task.frame_id).translation
    data["reference"]["position"] = (start + (0.15, 0.1, 0.05)).tolist()
    return Planner.from_task_file(LoadedTaskFile(validate_task_data(data, "task.yaml"), None))


def test_so101_and_baxter_right_arm_mount_and_plan():
    """example-robot-data's so101 and baxter (both declared leaf first) mount, and a short
    position task on so101's gripper and baxter's right gripper plans without slip."""
    so101 = example_robot_urdf("so_arm_description/urdf/so101.urdf")
    baxter = example_robot_urdf("baxter_description/urdf/baxter.urdf")
    left = ("left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2")
    fingers = ("l_gripper_l_finger_joint", "l_gripper_r_finger_joint")
    fingers += ("r_gripper_l_finger_joint", "r_gripper_r_finger_joint")
    # baxter's own collision meshes overlap at rest (right_upper_elbow_visual 51 mm into
    # right_lower_elbow; its SRDF is not in example-robot-data): a start in contact is an
    # error (tests/test_collision_*), so this test of the joint order plans without them.
    no_collision = {"collision": {"enabled": False}}
    cases = [
        (str(so101), "gripper_frame_link", {"gripper": 0.0}, {"elbow_flex": 0.8}, {}),
        (
            str(baxter),
            "right_gripper",
            dict.fromkeys(("head_pan", *left, *fingers), 0.0),
            {"right_s1": -0.5, "right_e1": 1.0, "right_w1": 0.5},
            no_collision,
        ),
    ]
    for arm, frame, locked, q, sections in cases:
        planner = _plan_point(arm, frame, locked, q, **sections)
        assert planner.capacity is not None and planner.capacity.arm_holds_task
        result = planner.run()
        assert result.status == "ok", result.message
        assert result.error_norm[-1] < 0.8 * result.error_norm[0]
        assert result.constraint_residual.max() < 1e-9


# ------------------------------------------------------------- 2./3. wheel conventions
def _wheel(side, y, axis, r=0.08, x=0.2, z=0.08):
    return f"""
  <link name="{side}_wheel"><visual><origin rpy="1.5707963267948966 0 0"/>
    <geometry><cylinder radius="{r}" length="0.03"/></geometry></visual></link>
  <joint name="{side}_wheel_joint" type="continuous"><parent link="chassis"/>
    <child link="{side}_wheel"/><origin xyz="{x} {y} {z}"/><axis xyz="{axis}"/></joint>"""


_ARM = """
  <link name="l1"/><link name="l2"/><link name="ee"/>
  <joint name="j1" type="revolute"><parent link="chassis"/><child link="l1"/>
    <origin xyz="0.3 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="ee_joint" type="fixed"><parent link="l2"/><child link="ee"/>
    <origin xyz="0.5 0 0"/></joint>"""

_OWN_ROOT = """
  <link name="world"/><link name="x_link"/><link name="y_link"/><link name="footprint"/>
  <joint name="x_c" type="prismatic"><parent link="world"/><child link="x_link"/>
    <axis xyz="1 0 0"/><limit lower="-100" upper="100" effort="1" velocity="1"/></joint>
  <joint name="y_c" type="prismatic"><parent link="x_link"/><child link="y_link"/>
    <axis xyz="0 1 0"/><limit lower="-100" upper="100" effort="1" velocity="1"/></joint>
  <joint name="theta" type="continuous"><parent link="y_link"/><child link="footprint"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="footprint_joint" type="fixed"><parent link="footprint"/><child link="chassis"/>
    <origin xyz="-0.2 0 0"/></joint>"""


def _mobile(tmp_path, name, own_root=False, casters=False) -> str:
    """A chassis with wheels r = 0.08 at x = 0.2, y = -/+0.2 (the left one's axis along
    -y), optional casters (continuous joints with cylinders), and a 2-link planar arm;
    with ``own_root`` it carries its own x_c, y_c, theta (as planar_root would add them)."""
    body = '<link name="chassis"><visual><geometry><box size="0.5 0.3 0.1"/></geometry>'
    body += "</visual></link>" + _wheel("right", -0.2, "0 1 0") + _wheel("left", 0.2, "0 -1 0")
    if casters:
        body += _wheel("caster_front", 0.0, "0 1 0", r=0.04, x=0.45, z=0.04)
        body += _wheel("caster_back", 0.0, "0 1 0", r=0.04, x=-0.05, z=0.04)
    path = tmp_path / name
    path.write_text(f'<robot name="toy">{_OWN_ROOT if own_root else ""}{body}{_ARM}</robot>')
    return str(path)


def _mobile_task(urdf: str, planar_root: bool, **platform) -> dict:
    return {
        "robot": {"urdf": urdf, "planar_root": planar_root},
        "platform": {"type": "differential_drive", **platform},
        "task": {"type": "position", "frame": "ee", "components": ["x", "y"]},
        "reference": {"type": "circle", "center": [1.5, 0.8], "radius": 0.2},
        "initial_state": {"q": {"j1": 0.5, "j2": -1.0}},
        "simulation": {"duration": 4.0, "dt": 0.02},
    }


def _replayed_slip(user: RobotModel, names, q, q_dot, radius) -> float:
    """Largest wheel contact-point speed [m/s] when the run's coordinates (by name) are
    replayed on the user's URDF."""
    columns = [list(names).index(n) for n in user.coordinate_names]
    data = user.model.createData()
    worst = 0.0
    for qk, vk in zip(q[:, columns], q_dot[:, columns], strict=True):
        pin.forwardKinematics(user.model, data, user.to_pinocchio(qk), vk)
        for wheel in ("right_wheel_joint", "left_wheel_joint"):
            jid = user.model.getJointId(wheel)
            offset = data.oMi[jid].rotation.T @ np.array([0.0, 0.0, -radius])
            twist = data.v[jid]
            worst = max(
                worst, float(np.linalg.norm(twist.linear + np.cross(twist.angular, offset)))
            )
    return worst


def test_wheel_axis_along_minus_y_keeps_the_users_sign(tmp_path, capsys):
    """A left wheel with axis (0, -1, 0): planar_root and the same robot written with its
    own x_c, y_c, theta give the same plan; its angle has the user's sign (negative when
    rolling forward) and replayed on the user's URDF the wheels roll without slip."""
    planar = _planner(_mobile_task(_mobile(tmp_path, "toy.urdf"), True), tmp_path)
    own_urdf = _mobile(tmp_path, "toy_root.urdf", own_root=True)
    own = _planner(_mobile_task(own_urdf, False), tmp_path)
    assert planar.platform.wheel_signs == own.platform.wheel_signs == (1.0, -1.0)
    a, b = planar.run(), own.run()
    assert a.status == b.status == "ok"
    columns = [own.model.index(n) for n in planar.model.coordinate_names]
    assert np.abs(a.q - b.q[:, columns]).max() < 1e-12
    right, left = (planar.model.index(n) for n in ("right_wheel_joint", "left_wheel_joint"))
    forward = a.q_dot[:, 0] * np.cos(a.q[:, 2]) + a.q_dot[:, 1] * np.sin(a.q[:, 2])
    moving = np.abs(forward) > 1e-3
    assert moving.any()
    assert np.all(np.sign(a.q_dot[moving, right]) == np.sign(forward[moving]))
    assert np.all(np.sign(a.q_dot[moving, left]) == -np.sign(forward[moving]))
    slip = _replayed_slip(RobotModel(own_urdf), planar.model.coordinate_names, a.q, a.q_dot, 0.08)
    assert slip < 1e-6
    assert main(["info", str(tmp_path / "toy.urdf")]) == 0
    assert "axis along -y (a positive angle rolls backward; kept, in its sign): left_wheel" in (
        capsys.readouterr().out
    )


@pytest.mark.parametrize("signs", [(1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)])
def test_signed_wheel_columns_and_drift(paper_model, rng, signs):
    """With wheel signs, A(q) is the paper's matrix with each wheel column times its sign,
    and A' q' matches central differences of A(q) along q'."""
    from mmplan.platforms import DifferentialDrive

    plain = DifferentialDrive(paper_model, ("phi_1", "phi_2"), 0.075, 0.3)
    signed = DifferentialDrive(paper_model, ("phi_1", "phi_2"), 0.075, 0.3, wheel_signs=signs)
    scale = np.ones(7)
    scale[3:5] = signs
    h = 1e-6
    for _ in range(10):
        q, v = rng.normal(size=7) * 3, rng.normal(size=7) * 5
        assert np.array_equal(signed.compute_matrix(q), plain.compute_matrix(q) * scale)
        fd = (signed.compute_matrix(q + h * v) - signed.compute_matrix(q - h * v)) @ v / (2 * h)
        assert np.allclose(signed.compute_drift(q, v), fd, atol=1e-7)
    with pytest.raises(Exception, match="wheel_signs must be two of"):
        DifferentialDrive(paper_model, ("phi_1", "phi_2"), 0.075, 0.3, wheel_signs=(1.0, 0.5))


def test_reversed_wheel_axis_on_the_paper_robot_only_negates_that_wheel(tmp_path):
    """The paper's robot with its right wheel's axis written along -y plans exactly the
    paper's motion, with phi_1 (angle, rate, acceleration) of the opposite sign."""
    text = PAPER_URDF.read_text()
    old = 'xyz="0 -0.3 0.075" rpy="0 0 0"/><axis xyz="0 1 0"/>'
    assert text.count(old) == 1
    flipped = tmp_path / "flipped.urdf"
    flipped.write_text(text.replace(old, old.replace('"0 1 0"', '"0 -1 0"')))
    data = yaml.safe_load((CONFIGS / "paper_eq20.yaml").read_text())
    data["simulation"]["duration"] = 3.0
    data["robot"]["urdf"] = str(PAPER_URDF)
    reference = _planner(data, tmp_path).run()
    data["robot"]["urdf"] = str(flipped)
    planner = _planner(data, tmp_path)
    assert planner.platform.wheel_signs == (-1.0, 1.0)
    result = planner.run()
    signs = np.ones(7)
    signs[3] = -1.0
    for field in ("q", "q_dot", "q_ddot"):
        assert np.abs(getattr(result, field) * signs - getattr(reference, field)).max() < 1e-12


def test_planar_root_honours_platform_wheels(tmp_path, capsys):
    """Casters (continuous joints with cylinders) defeat detection; naming the wheels in
    platform.wheels, or with mmplan mount --planar-root --wheels, builds the robot."""
    urdf = _mobile(tmp_path, "casters.urdf", casters=True)
    with pytest.raises(ConfigError, match="in platform.wheels"):
        _planner(_mobile_task(urdf, True), tmp_path)
    wheels = ["right_wheel_joint", "left_wheel_joint"]
    data = _mobile_task(urdf, True, wheels=wheels)
    data["simulation"]["duration"] = 1.0
    planner = _planner(data, tmp_path)
    assert [planner.model.coordinate_names[i] for i in planner.platform.wheel_indices] == wheels
    result = planner.run()
    assert result.status == "ok"
    casters = planner.model.indices(["caster_front_wheel_joint", "caster_back_wheel_joint"])
    assert np.all(result.q[:, casters] == 0.0)  # free casters keep their initial angle
    out = tmp_path / "planar.urdf"
    assert main(["mount", "--planar-root", urdf, "-o", str(out)]) == 2
    assert "--wheels RIGHT LEFT" in capsys.readouterr().err
    assert main(["mount", "--planar-root", urdf, "--wheels", *wheels, "-o", str(out)]) == 0
    assert "Wheels (right, left): right_wheel_joint, left_wheel_joint" in out.read_text()
    assert main(["mount", "--planar-root", urdf, "--wheels", *wheels[::-1], "-o", str(out)]) == 2
    assert "must be (right, left)" in capsys.readouterr().err


# ------------------------------------------------------ 5. can the arm hold the task
def _so100_pose_task(tmp_path):
    data = {
        "name": "so100_pose",
        "robot": {"arm": str(example_robot_urdf("so_arm_description/urdf/so100.urdf"))},
        "task": {"type": "pose", "frame": "gripper"},
        "reference": {"type": "fixed_pose", "xyz": [0.5, 0.0, 0.4]},
        "initial_state": {"q": {"shoulder_lift": 0.5, "elbow_flex": -0.5}},  # in range
        "simulation": {"duration": 0.2, "dt": 0.05},
    }
    path = tmp_path / "so100.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_arm_that_cannot_hold_the_task_is_reported(tmp_path, capsys):
    """A 5-joint arm (so100) with a 6-D pose task is served by the whole robot (no error)
    but not by the arm alone: validate, info and run say so, summary.json records it; the
    paper's arm holds its task."""
    path = _so100_pose_task(tmp_path)
    assert main(["validate", str(path)]) == 0
    captured = capsys.readouterr()
    assert "the arm alone cannot hold the task (rank 5 of 6)" in captured.out
    assert "the arm alone cannot hold task rows" in captured.err and "rank 5 < 6" in captured.err
    assert main(["info", str(path)]) == 0
    assert "arm alone holds the task: no (rank of the arm's task Jacobian 5 of 6)" in (
        capsys.readouterr().out
    )
    out = tmp_path / "run"
    assert (
        main(["run", str(path), "--out", str(out), "--quiet", "--no-figures", "--no-animation"])
        == 0
    )
    summary = json.loads((out / "summary.json").read_text())
    assert summary["arm_holds_task"] is False and summary["arm_task_rank"] == 5
    assert summary["task_dim"] == 6
    assert any("cannot hold" in w for w in summary["warnings"])
    paper = Planner.from_yaml(CONFIGS / "paper_eq20.yaml").provenance()
    assert paper["arm_holds_task"] is True and paper["arm_task_rank"] == paper["task_dim"] == 2


# ------------------------------------------------- 6. user's file, built URDF's hash
def test_messages_name_the_users_file_and_summary_records_the_built_urdf(tmp_path):
    """An error about a planar-root robot names the user's URDF, not the cached composed
    one; summary.json records the built URDF's path and SHA-256 and the user's file."""
    urdf = _mobile(tmp_path, "toy.urdf")
    data = _mobile_task(urdf, True, wheel_radius=0.1)
    with pytest.raises(ConfigError) as info:
        _planner(data, tmp_path)
    assert info.value.key == "platform.wheel_radius"
    assert urdf in str(info.value) and ".cache" not in str(info.value)
    assert "mmplan-robots" not in str(info.value)
    path = tmp_path / "toy_task.yaml"
    data = _mobile_task(urdf, True)
    data["simulation"]["duration"] = 0.1
    path.write_text(yaml.safe_dump(data))
    out = tmp_path / "run"
    assert (
        main(["run", str(path), "--out", str(out), "--quiet", "--no-figures", "--no-animation"])
        == 0
    )
    built = json.loads((out / "summary.json").read_text())["robot_urdf"]
    assert built["source"].startswith(urdf)
    text = open(built["path"], "rb").read()
    assert hashlib.sha256(text).hexdigest() == built["sha256"]
    assert b"planar coordinates added by mmplan" in text


# --------------------------------------------------------------------- 7. pi in mount
def test_mount_rpy_accepts_expressions_of_pi(tmp_path, capsys):
    """mmplan mount --rpy 0 0 pi/2 (and -pi/2, and --lock J=pi/4) as task files accept;
    a word that is no expression is exit 2 naming the option."""
    arm = tmp_path / "leaf_first.urdf"
    arm.write_text(LEAF_FIRST)
    out = tmp_path / "x.urdf"
    assert main(["mount", str(arm), "--rpy", "0", "0", "pi/2", "-o", str(out)]) == 0
    assert "rpy = 0 0 1.57079632679" in out.read_text()
    argv = ["mount", str(arm), "--rpy", "0", "0", "-pi/2", "--lock", "j2=pi/4", "-o", str(out)]
    assert main(argv) == 0
    assert "rpy = 0 0 -1.57079632679" in out.read_text() and "j2 = 0.785398163397" in (
        out.read_text()
    )
    with pytest.raises(SystemExit) as exit_info:
        main(["mount", str(arm), "--rpy", "0", "0", "half_pi", "-o", str(out)])
    assert exit_info.value.code == 2
    assert "argument --rpy: not a number or an expression of pi" in capsys.readouterr().err


# ------------------------------------------------------------ 8. wheel radius vs URDF
def test_wrong_wheel_radius_of_a_mounted_robot_is_an_error(tmp_path):
    """platform.wheel_radius 0.09 on a base whose wheel cylinders are 0.1 m: an error
    under platform.wheel_radius (a wrong half_axle already was), not a warning."""
    data = yaml.safe_load((CONFIGS / "panda_position_eq20.yaml").read_text())
    data["platform"] = {"type": "differential_drive", "wheel_radius": 0.09}
    with pytest.raises(ConfigError, match="wheel_radius 0.09 m differs from the 0.1 m") as info:
        _planner(data, tmp_path)
    assert info.value.key == "platform.wheel_radius"


# ------------------------------------------------- 9. integration and manipulability
def test_event_location_integrates_a_jump_exactly():
    """q'' = sign(q) (a jump at q = 0, repelling as Eq. (20)'s at a singularity), from
    q = -1, q' = 1.5: the exact solution is piecewise quadratic; with event location the
    adaptive integrator matches it to 1e-11, without it only to about 1e-9."""
    from mmplan.events import adaptive_with_events

    def rhs(t, y):
        return np.array([y[1], 1.0 if y[0] > 0 else -1.0])

    def exact(t):
        # q = -1 + 1.5 t - t^2/2 until q = 0 at t_e (1.5^2 - 2 = 0.25 > 0: it crosses)
        t_e = 1.5 - math.sqrt(0.25)
        if t <= t_e:
            return -1 + 1.5 * t - 0.5 * t * t
        v_e = 1.5 - t_e
        s = t - t_e
        return v_e * s + 0.5 * s * s

    times = np.arange(0, 31) * 0.1
    located = list(adaptive_with_events(rhs, [-1.0, 1.5], times, 1e-10, 1e-12, lambda q: q[0], 1))
    error = max(abs(y[0] - exact(t)) for t, y in located)
    assert len(located) == 30 and error < 1e-11
    import scipy.integrate

    plain = scipy.integrate.solve_ivp(
        rhs, (0, 3), [-1.0, 1.5], "DOP853", times, rtol=1e-10, atol=1e-12
    )
    assert max(abs(plain.y[0] - [exact(t) for t in times])) > 10 * error


def _paper(duration: float, integrator: str, rtol: float = 1e-8, dt: float = 0.01) -> Planner:
    planner = Planner.from_yaml(CONFIGS / "paper_eq20.yaml")
    return dataclasses.replace(
        planner, duration=duration, dt=dt, integrator=integrator, rtol=rtol, atol=1e-2 * rtol
    )


def test_adaptive_integration_converges_across_the_singularity_crossings():
    """Paper example, first 1.2 s (q_2 crosses 0 at 0.90 s, where q'' jumps): against
    rtol 1e-11 the adaptive error falls by more than 1000 x from rtol 1e-6 to the default
    1e-8, to below 1e-7 (measured 1.5e-5 and 2.5e-9; without event location 1.6e-5 and
    7.1e-7, a factor of 23). RK4 at dt = 0.01 is off by 1.3e-2 there."""
    reference = _paper(1.2, "adaptive", 1e-11).run().q
    errors = [
        np.abs(_paper(1.2, "adaptive", tol).run().q - reference).max() for tol in (1e-6, 1e-8)
    ]
    assert errors[1] < 1e-7
    assert errors[0] > 1000 * errors[1]
    assert np.abs(_paper(1.2, "rk4").run().q - reference).max() > 5e-3


def test_manipulability_gradient_is_accurate_near_the_qr_threshold(paper_model, rng):
    """On the paper's arm v = l1 l2 |sin q_2| (l1 = l2 = 1): at v = 1e-4 and 2e-6 the value
    and gradient match the closed form to 1e-9 and central differences to 1e-6 (the
    Cholesky path lost 1.7e-7 and 1.6e-4 there before switching to QR earlier)."""
    from mmplan.objectives.manipulability import Manipulability

    frame = paper_model.frame_id("ee")
    manip = Manipulability(paper_model, frame, np.array([0, 1]), np.array([5, 6]))
    for v in (1e-4, 2e-6):
        for _ in range(10):
            q = rng.uniform(-np.pi, np.pi, 7)
            q[6] = math.asin(v) * rng.choice([-1.0, 1.0])
            paper_model.update(q)
            value, grad = manip.gradient(paper_model.frame_jacobian(frame))
            exact = np.zeros(7)
            exact[6] = math.copysign(math.cos(q[6]), q[6])
            assert abs(value - v) < 1e-9 * v
            assert np.abs(grad - exact).max() < 1e-9
            h = 0.1 * v
            fd = np.zeros(7)
            for i in (5, 6):
                dq = np.zeros(7)
                dq[i] = h
                paper_model.update(q + dq)
                plus = manip.value(paper_model.frame_jacobian(frame))
                paper_model.update(q - dq)
                fd[i] = (plus - manip.value(paper_model.frame_jacobian(frame))) / (2 * h)
            assert np.abs(grad - fd).max() < 1e-6


def test_docs_state_the_integrators_and_jr_honestly():
    """The documentation (README.md and docs/) no longer calls RK4 exact and gives its
    measured error; it labels manipulability_min as sampled and states when the platform
    stops; METHOD.md says what Jr is in the code."""
    pages = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    readme = " ".join(" ".join(page.read_text().split()) for page in pages)
    assert "an exact integration of the continuous plan" not in readme
    assert "0.106 rad" in readme and "sampled minimum" in readme
    assert "the arm alone can hold the task" in readme
    from mmplan.comparison import WINDOW_METRICS
    from mmplan.report import SUMMARY_ROWS

    for rows in (SUMMARY_ROWS, WINDOW_METRICS):
        assert dict(rows)["manipulability_min"] == "min manipulability (sampled)"
    method = " ".join((ROOT / "docs" / "METHOD.md").read_text().split())
    assert "platform frame" in method and "0.214" in method


def test_compiled_qr_path_equals_numpys(rng):
    """kernels.manipulability_gradient_qr (Householder QR of Jr^T, back substitution)
    equals numpy's QR and solve, then the same gradient sum, on the Panda base (7 arm
    joints, 3 and 6 rows) and the paper's arm, at random postures and with the elbow
    almost straight."""
    from mmplan import kernels

    panda = RobotModel(ROOT / "robots" / "panda_diffdrive.urdf")
    cases = [(panda, "panda_hand_tcp", rows) for rows in ([0, 1, 2], [0, 1, 2, 3, 4, 5])]
    cases.append((RobotModel(PAPER_URDF), "ee", [0, 1]))
    for model, frame_name, rows in cases:
        frame = model.frame_id(frame_name)
        arm = np.arange(5, model.nv, dtype=np.int64)
        rows64 = np.asarray(rows, dtype=np.int64)
        chain = np.arange(arm.size, dtype=np.int64)
        for k in range(8):
            q = rng.uniform(-np.pi, np.pi, model.nv)
            if k % 2:  # near a singularity: the elbow straight (panda_joint4, q_2 = 0)
                q[8 if model.nv == 12 else 6] = 1e-5 * rng.normal()
            model.update(q)
            J = model.frame_jacobian(frame)
            Rb = model.data.oMi[model.model.getJointId("theta")].rotation
            grad = np.zeros(model.nv)
            v = kernels.manipulability_gradient_qr(J, Rb, arm, rows64, chain, arm, grad, True)
            Jp = kernels.platform_frame_arm_jacobian(J, Rb, arm)
            Q, R = np.linalg.qr(Jp[rows].T)
            expected = abs(np.prod(np.diag(R)))
            twin = np.zeros(model.nv)
            kernels.gradient_sum(Jp, np.linalg.solve(R, Q.T), rows64, chain, expected, arm, twin)
            assert v == pytest.approx(expected, rel=1e-10, abs=1e-300)
            assert np.allclose(grad, twin, rtol=1e-8, atol=1e-12)


def test_event_location_survives_accumulating_crossings():
    """q'' = -sign(q) - q' crosses q = 0 ever faster and then chatters along it (an
    attracting surface, unlike Eq. (20)'s): event location still returns every sample,
    finite and on plain DOP853's solution, for at most twice plain DOP853's right-hand
    side calls (measured 14116 against 14057 over 10 s)."""
    import scipy.integrate

    from mmplan.events import adaptive_with_events

    calls = [0]

    def rhs(t, y):
        calls[0] += 1
        return np.array([y[1], -np.sign(y[0]) - y[1]])

    times = np.arange(0, 41) * 0.25
    out = list(adaptive_with_events(rhs, [1.0, 0.0], times, 1e-8, 1e-10, lambda q: q[0], 1))
    located = calls[0]
    calls[0] = 0
    plain = scipy.integrate.solve_ivp(
        rhs, (0, 10), [1.0, 0.0], "DOP853", times, rtol=1e-8, atol=1e-10
    )
    assert [t for t, _ in out] == pytest.approx(times[1:].tolist())
    assert all(np.all(np.isfinite(y)) for _, y in out)
    assert np.abs(np.array([y for _, y in out]) - plain.y[:, 1:].T).max() < 1e-3
    assert located < 2 * calls[0]
