"""Mounting URDF arms on the differential-drive base (mmplan.robots.mount)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from mmplan.exceptions import JointNotFound, MmplanError, RobotLoadError
from mmplan.model import RobotModel
from mmplan.platforms.wheel_geometry import read_wheel_geometry
from mmplan.robots import (
    ARMS,
    BASE_JOINTS,
    BaseDescription,
    BaseError,
    MountError,
    MountPose,
    arm_spec,
    mount_arm,
    package_dirs,
)
from mmplan.robots.library import example_robot_urdf, resolve_package_uri

from .conftest import ROBOTS

ARM_JOINTS = {
    "panda": [f"panda_joint{i}" for i in range(1, 8)],
    "ur5": [
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ],
    "z1": [f"joint{i}" for i in range(1, 7)],
    "xarm7": [f"joint{i}" for i in range(1, 8)],
}


def _compose(tmp_path, arm, **kwargs):
    path = tmp_path / f"{arm}.urdf"
    mount_arm(BaseDescription(), arm, output=path, **kwargs)
    return path


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_coordinates_base_first_then_arm(tmp_path, arm):
    """Pinocchio orders the composed robot x_c, y_c, theta, phi_1, phi_2, then the arm."""
    model = RobotModel(_compose(tmp_path, arm))
    assert model.coordinate_names == (*BASE_JOINTS, *ARM_JOINTS[arm])
    assert set(model.continuous) >= {"theta", "phi_1", "phi_2"}


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_shipped_urdfs_are_regenerated_byte_for_byte(arm):
    """robots/<arm>_diffdrive.urdf is exactly what mount_arm produces from the defaults,
    and two compositions give the same bytes."""
    text = mount_arm(BaseDescription(), arm)
    assert text == mount_arm(BaseDescription(), arm)
    assert (ROBOTS / f"{arm}_diffdrive.urdf").read_text() == text


def test_wheel_geometry_of_the_base_is_readable(tmp_path):
    """The base's wheel cylinders give r and a back (as the platform plugin reads them)."""
    base = BaseDescription(wheel_radius=0.12, half_axle=0.3)
    path = tmp_path / "b.urdf"
    mount_arm(base, "ur5", output=path)
    geometry = read_wheel_geometry(RobotModel(path), ("phi_1", "phi_2"))
    assert geometry.radius == pytest.approx(0.12)
    assert geometry.half_axle == pytest.approx(0.3)


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_tool_pose_is_mount_times_arm_forward_kinematics(tmp_path, arm, rng):
    """At base pose (x, y, theta) the tool frame is T_base * T_mount * FK_arm(q_arm)."""
    pose = MountPose((0.2, -0.05, 0.3), (0.1, -0.2, 0.4))
    model = RobotModel(_compose(tmp_path, arm, mount_pose=pose))
    spec = arm_spec(arm)
    alone = pin.buildModelFromUrdf(str(example_robot_urdf(spec.urdf)))
    data = alone.createData()
    q_arm = rng.uniform(-1.0, 1.0, len(ARM_JOINTS[arm]))
    q_alone = pin.neutral(alone)
    for name, value in zip(ARM_JOINTS[arm], q_arm, strict=True):
        q_alone[alone.joints[alone.getJointId(name)].idx_q] = value
    for name, value in spec.locked.items():
        if alone.existJointName(name):
            q_alone[alone.joints[alone.getJointId(name)].idx_q] = value
    pin.framesForwardKinematics(alone, data, q_alone)
    arm_tool = data.oMf[alone.getFrameId(spec.ee_frame, pin.BODY)]
    has_world = alone.existFrame("world", pin.BODY)
    world_root = data.oMf[alone.getFrameId("world", pin.BODY)] if has_world else pin.SE3.Identity()

    x, y, th = 0.7, -0.4, 0.9
    q = np.concatenate([[x, y, th, 0.3, -0.2], q_arm])
    model.update(q)
    tool = model.frame_placement(model.frame_id(spec.ee_frame))
    base = pin.SE3(pin.rpy.rpyToMatrix(0, 0, th), np.array([x, y, 0.0]))
    mount = pin.SE3(pin.rpy.rpyToMatrix(*pose.rpy), np.array(pose.xyz))
    expected = base * mount * world_root.inverse() * arm_tool
    assert np.allclose(tool.translation, expected.translation, atol=1e-9)
    assert np.allclose(tool.rotation, expected.rotation, atol=1e-9)


def test_panda_fingers_are_locked_at_their_posture(tmp_path):
    """Panda fingers are not coordinates and sit at the locked opening (0.04 m default)."""
    for opening in (0.04, 0.01):
        path = _compose(tmp_path, "panda", locked_joints={"panda_finger_joint1": opening})
        model = RobotModel(path)
        assert not any("finger" in n for n in model.coordinate_names)
        model.update(np.zeros(model.nv))
        hand = model.frame_placement(model.frame_id("panda_hand"))
        left = model.frame_placement(model.frame_id("panda_leftfinger"))
        right = model.frame_placement(model.frame_id("panda_rightfinger"))
        # finger_joint2 mimics finger_joint1, so both fingers open by the same amount
        assert (hand.inverse() * left).translation[1] == pytest.approx(opening)
        assert (hand.inverse() * right).translation[1] == pytest.approx(-opening)


def test_meshes_resolve_against_package_dirs():
    """Every package:// mesh of the composed Panda resolves to an existing file."""
    text = (ROBOTS / "panda_diffdrive.urdf").read_text()
    uris = sorted(set(part.split('"')[0] for part in text.split('filename="')[1:]))
    assert uris and all(u.startswith("package://example-robot-data/") for u in uris)
    dirs = package_dirs()
    assert all(resolve_package_uri(u, dirs) is not None for u in uris)


def test_user_arm_with_relative_meshes_and_clashing_names(tmp_path):
    """A user URDF: relative meshes become absolute, a 'base_link' of the arm is renamed."""
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "l.stl").write_text("solid x\nendsolid x\n")
    (tmp_path / "arm.urdf").write_text("""<robot name="toy">
  <link name="base_link">
    <visual><geometry><mesh filename="meshes/l.stl"/></geometry></visual></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base_link"/><child link="tip"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>""")
    text = mount_arm(BaseDescription(), tmp_path / "arm.urdf")
    assert f'filename="{(tmp_path / "meshes" / "l.stl").resolve()}"' in text
    assert '<link name="arm_base_link">' in text
    model = RobotModel(_write(tmp_path / "c.urdf", text))
    assert model.coordinate_names == (*BASE_JOINTS, "j1")


def _write(path, text):
    path.write_text(text)
    return path


def test_missing_and_broken_arm_urdfs_are_named(tmp_path):
    """A missing arm file, a file that is not a URDF and an unknown arm name are named."""
    with pytest.raises(RobotLoadError, match="nope.urdf: arm URDF file does not exist"):
        mount_arm(BaseDescription(), tmp_path / "nope.urdf")
    (tmp_path / "bad.urdf").write_text("<robot name='x'><link name='a'>")
    with pytest.raises(RobotLoadError, match="bad.urdf: URDF does not load"):
        mount_arm(BaseDescription(), tmp_path / "bad.urdf")
    with pytest.raises(RobotLoadError, match="unknown arm 'pandaa' \\(did you mean 'panda'"):
        mount_arm(BaseDescription(), "pandaa")


@pytest.mark.parametrize(
    "pose, message",
    [
        ({"xyz": [0, 0]}, "mount.xyz must be 3 finite numbers"),
        ({"xyz": [0, 0, float("nan")]}, "mount.xyz must be 3 finite numbers"),
        ({"xyz": [0, 0, 0], "rpy": ["a", 0, 0]}, "mount.rpy must be 3 numbers"),
        ({"xyz": [0, 0, 0], "yaw": 1}, "unknown keys \\['yaw'\\]"),
        (np.diag([2.0, 1.0, 1.0, 1.0]), "not a rigid transform"),
        ("up", "mount must be"),
    ],
)
def test_invalid_mount_poses_are_rejected(pose, message):
    """A mount that is not a pose (wrong length, NaN, non-rigid matrix) is a MountError."""
    with pytest.raises(MountError, match=message):
        mount_arm(BaseDescription(), "ur5", mount_pose=pose)


def test_mount_pose_from_matrix_round_trips():
    """A 4x4 rigid transform gives back its xyz and rpy."""
    pose = MountPose((0.1, 0.2, 0.3), (0.3, -0.4, 2.5))
    again = MountPose.parse(pose.matrix())
    assert np.allclose(again.xyz, pose.xyz) and np.allclose(again.rpy, pose.rpy)


def test_bad_locked_joints_are_named():
    """Locking a joint the arm lacks, or outside its limits, names the joint."""
    with pytest.raises(
        JointNotFound,
        match="unknown movable joint 'panda_finger_joint3' of arm example-robot-data:panda",
    ):
        mount_arm(BaseDescription(), "panda", locked_joints={"panda_finger_joint3": 0.0})
    with pytest.raises(MountError, match="'panda_finger_joint1'.*outside its limits"):
        mount_arm(BaseDescription(), "panda", locked_joints={"panda_finger_joint1": 0.5})


def test_locking_an_arm_joint_removes_that_coordinate(tmp_path):
    """A locked arm joint becomes fixed at its posture: one coordinate less, same pose."""
    path = _compose(tmp_path, "ur5", locked_joints={"wrist_3_joint": 0.5})
    model = RobotModel(path)
    assert model.coordinate_names == (*BASE_JOINTS, *ARM_JOINTS["ur5"][:-1])
    full = RobotModel(_compose(tmp_path, "ur5"))
    q = np.zeros(full.nv)
    q[-1] = 0.5
    full.update(q)
    model.update(np.zeros(model.nv))
    a = full.frame_placement(full.frame_id("tool0"))
    b = model.frame_placement(model.frame_id("tool0"))
    assert np.allclose(a.homogeneous, b.homogeneous, atol=1e-12)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"wheel_radius": -0.1}, "wheel_radius must be a positive number"),
        ({"half_axle": 0.1}, "does not fit between the wheels"),
        ({"body_offset": math.inf}, "body_offset must be a finite number"),
    ],
)
def test_invalid_base_descriptions(kwargs, message):
    """Base numbers that make no base are BaseErrors naming the number."""
    with pytest.raises(BaseError, match=message):
        BaseDescription(**kwargs)
    assert issubclass(BaseError, MmplanError)


# ------------------------------------------------------- whole mobile manipulators
def _toy_mobile(tmp_path, left_axis="0 -1 0", right_type="continuous", x=0.2, name="toy.urdf"):
    """A chassis with two wheels (radius 0.08, centres at x, y = -/+0.2) and a 2-link arm;
    the left wheel's axis may point along -y."""

    def wheel(side, y, axis, kind):
        return f"""
  <link name="{side}_wheel"><visual><origin rpy="1.5707963267948966 0 0"/>
    <geometry><cylinder radius="0.08" length="0.03"/></geometry></visual></link>
  <joint name="{side}_wheel_joint" type="{kind}"><parent link="chassis"/>
    <child link="{side}_wheel"/><origin xyz="{x} {y} 0.08"/><axis xyz="{axis}"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>"""

    text = f"""<robot name="toy_mobile">
  <link name="chassis"><visual><geometry><box size="0.5 0.3 0.1"/></geometry></visual></link>
  {wheel("right", -0.2, "0 1 0", right_type)}{wheel("left", 0.2, left_axis, "continuous")}
  <link name="l1"/><link name="l2"/>
  <joint name="j1" type="revolute"><parent link="chassis"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>"""
    path = tmp_path / name
    path.write_text(text)
    return path


def test_planar_root_detects_wheels_and_keeps_a_reversed_axis(tmp_path):
    """Wheels are found (right: y < 0), a -y axis is kept as the URDF writes it (its sign
    goes into the Pfaffian, issue 10), and platform_link sits on the floor under the axle
    midpoint."""
    from mmplan.robots.wheels import add_planar_root, detect_wheels

    source = _toy_mobile(tmp_path)
    found = detect_wheels(source)
    assert found.joints == ("right_wheel_joint", "left_wheel_joint")
    assert found.radius == pytest.approx(0.08) and found.half_axle == pytest.approx(0.2)
    out = tmp_path / "planar.urdf"
    text = add_planar_root(source, output=out)
    assert "axes along -y (kept: positive angles roll backward): left_wheel_joint" in text
    model = RobotModel(out)
    assert model.coordinate_names[:3] == ("x_c", "y_c", "theta")
    data = model.model.createData()
    pin.forwardKinematics(model.model, data, pin.neutral(model.model))
    for name, y in (("right_wheel_joint", -0.2), ("left_wheel_joint", 0.2)):
        placement = data.oMi[model.model.getJointId(name)]
        assert np.allclose(placement.translation, [0.0, y, 0.08], atol=1e-12)
        model.update(np.zeros(model.nv))
        wheel_link = model.frame_id(name.replace("_joint", ""))
        axis = model.frame_jacobian(wheel_link)[3:, model.index(name)]  # world axis
        assert np.allclose(axis, [0, 1 if name.startswith("right") else -1, 0], atol=1e-12)
    assert detect_wheels(out).joints == found.joints


def test_planar_root_rejects_wheels_that_are_not_continuous(tmp_path):
    """Named wheels that are revolute joints are a PlatformError naming the joint."""
    from mmplan.exceptions import PlatformError
    from mmplan.robots.wheels import add_planar_root

    source = _toy_mobile(tmp_path, right_type="revolute")
    with pytest.raises(PlatformError, match="'right_wheel_joint' is a revolute joint"):
        add_planar_root(source, wheels=("right_wheel_joint", "left_wheel_joint"))
    with pytest.raises(PlatformError, match="found \\['left_wheel_joint'\\]"):
        add_planar_root(source)


def test_planar_root_checks_wheel_order_and_axes(tmp_path):
    """(left, right) instead of (right, left), and wheels not along y, are named."""
    from mmplan.exceptions import PlatformError
    from mmplan.robots.wheels import add_planar_root

    with pytest.raises(PlatformError, match="must be \\(right, left\\)"):
        add_planar_root(_toy_mobile(tmp_path), wheels=("left_wheel_joint", "right_wheel_joint"))
    skewed = _toy_mobile(tmp_path, left_axis="0.6 0.8 0", name="skew.urdf")
    with pytest.raises(MmplanError, match="left_wheel_joint"):
        add_planar_root(skewed)


def test_mount_help_names_every_base(capsys):
    """`mmplan --help` and `mmplan mount --help` name the bases --base offers."""
    from mmplan.cli import main
    from mmplan.robots.wheeled_bases import WHEELED_BASES

    for argv in (["--help"], ["mount", "--help"]):
        with pytest.raises(SystemExit):
            main(argv)
        text = " ".join(capsys.readouterr().out.split())
        for base in WHEELED_BASES:
            assert base in text, (argv, base)
