"""Robot model: coordinates, forward kinematics, Jacobian and drift against independent math."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from mmplan.exceptions import FrameNotFound, JointNotFound, RobotLoadError
from mmplan.model import RobotModel

from .conftest import PAPER_URDF

L1 = L2 = 1.0
XR, YR = 0.75, 0.0


def paper_fk(q):
    """The paper's closed-form forward kinematics f1, f2 (METHOD.md)."""
    x, y, th, _, _, q1, q2 = q
    f1 = x + XR * np.cos(th) + YR * np.sin(th) + L1 * np.cos(th + q1) + L2 * np.cos(th + q1 + q2)
    f2 = y + XR * np.sin(th) - YR * np.cos(th) + L1 * np.sin(th + q1) + L2 * np.sin(th + q1 + q2)
    return np.array([f1, f2])


def random_state(rng, nv=7):
    q = rng.uniform(-np.pi, np.pi, nv) * np.array([3, 3, 2, 5, 5, 1, 1])
    return q, rng.normal(size=nv)


def test_coordinates_in_the_papers_order(paper_model):
    """The URDF yields the paper's coordinates, in order, with continuous joints unwrapped."""
    assert paper_model.coordinate_names == ("x_c", "y_c", "theta", "phi_1", "phi_2", "q_1", "q_2")
    assert paper_model.continuous == ("theta", "phi_1", "phi_2")
    assert paper_model.nv == 7


def test_unwrapped_angles_map_to_pinocchio(paper_model):
    """An angle beyond 2 pi maps to the same Pinocchio configuration as its wrapped value."""
    q = np.array([1.0, 2.0, 7.5, -20.0, 13.0, 0.3, -0.2])
    wrapped = q.copy()
    wrapped[2:5] = np.mod(wrapped[2:5], 2 * np.pi)
    a = paper_model.to_pinocchio(q).copy()
    b = paper_model.to_pinocchio(wrapped).copy()
    assert np.allclose(a, b, atol=1e-12)
    assert np.allclose(a[2:4], [np.cos(7.5), np.sin(7.5)])


def test_forward_kinematics_matches_papers_formula(paper_model, rng):
    """Pinocchio's ee position equals the paper's closed-form f(q) at random states."""
    fid = paper_model.frame_id("ee")
    for _ in range(20):
        q, _ = random_state(rng)
        kin = paper_model.frame_kinematics(fid, q)
        assert np.allclose(kin.position[:2], paper_fk(q), atol=1e-12)


def test_jacobian_matches_finite_differences(paper_model, rng):
    """Linear and angular rows of J equal central differences of position and orientation."""
    fid = paper_model.frame_id("ee")
    h = 1e-6
    for _ in range(10):
        q, _ = random_state(rng)
        kin = paper_model.frame_kinematics(fid, q)
        fd = np.zeros((6, 7))
        for i in range(7):
            dq = np.zeros(7)
            dq[i] = h
            plus = paper_model.frame_kinematics(fid, q + dq)
            minus = paper_model.frame_kinematics(fid, q - dq)
            fd[:3, i] = (plus.position - minus.position) / (2 * h)
            fd[3:, i] = pin.log3(plus.rotation @ minus.rotation.T) / (2 * h)
        assert np.allclose(kin.jacobian, fd, atol=1e-7)


def test_jacobian_matches_papers_formula(paper_model, rng):
    """The planar rows of J equal the analytic derivative of the paper's f(q)."""
    fid = paper_model.frame_id("ee")
    q, _ = random_state(rng)
    x, y, th, _, _, q1, q2 = q
    s1, c1 = np.sin(th + q1), np.cos(th + q1)
    s12, c12 = np.sin(th + q1 + q2), np.cos(th + q1 + q2)
    expected = np.array(
        [
            [1, 0, -XR * np.sin(th) - L1 * s1 - L2 * s12, 0, 0, -L1 * s1 - L2 * s12, -L2 * s12],
            [0, 1, XR * np.cos(th) + L1 * c1 + L2 * c12, 0, 0, L1 * c1 + L2 * c12, L2 * c12],
        ]
    )
    assert np.allclose(paper_model.frame_kinematics(fid, q).jacobian[:2], expected, atol=1e-12)


def test_drift_matches_finite_differences(paper_model, rng):
    """J' q' (classical acceleration at q'' = 0) equals d/dt (J q') along q' by differences."""
    fid = paper_model.frame_id("ee")
    h = 1e-6
    for _ in range(10):
        q, v = random_state(rng)
        drift = paper_model.frame_kinematics(fid, q, v).drift
        J_plus = paper_model.frame_kinematics(fid, q + h * v).jacobian
        J_minus = paper_model.frame_kinematics(fid, q - h * v).jacobian
        assert np.allclose(drift, (J_plus - J_minus) @ v / (2 * h), atol=1e-6)


def test_frame_support_is_the_chain(paper_model):
    """The ee frame is moved by x_c, y_c, theta, q_1, q_2 and not by the wheels."""
    support = paper_model.frame_support(paper_model.frame_id("ee"))
    assert [paper_model.coordinate_names[i] for i in support] == [
        "x_c",
        "y_c",
        "theta",
        "q_1",
        "q_2",
    ]


def test_unknown_names_list_valid_ones(paper_model):
    """Unknown joint and frame names raise errors that list the valid names and suggest one."""
    with pytest.raises(JointNotFound, match=r"'q_3'.*did you mean.*valid joints: x_c, y_c"):
        paper_model.index("q_3")
    with pytest.raises(FrameNotFound, match=r"'eef'.*did you mean 'ee'.*valid frames"):
        paper_model.frame_id("eef")


def test_urdf_errors_name_the_file(tmp_path):
    """A missing or malformed URDF raises RobotLoadError naming the file."""
    with pytest.raises(RobotLoadError, match="does not exist"):
        RobotModel(tmp_path / "missing.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/><joint name='j' type='revolute'>")
    with pytest.raises(RobotLoadError, match=str(bad)):
        RobotModel(bad)


def test_paper_urdf_loads_with_yourdfpy():
    """The shipped URDF is also valid for yourdfpy (used by the viewer and wheel checks)."""
    import yourdfpy

    urdf = yourdfpy.URDF.load(str(PAPER_URDF), load_meshes=False, build_scene_graph=False)
    assert set(urdf.joint_map) >= {"x_c", "y_c", "theta", "phi_1", "phi_2", "q_1", "q_2"}
    assert "ee" in urdf.link_map


def test_link_and_joint_sharing_a_name(tmp_path):
    """A frame name used by a link and a joint resolves to the link (no Pinocchio error)."""
    urdf = tmp_path / "dup.urdf"
    urdf.write_text(
        "<robot name='dup'><link name='base'/><link name='tool'/>"
        "<joint name='tool' type='revolute'><parent link='base'/><child link='tool'/>"
        "<origin xyz='1 0 0'/><axis xyz='0 0 1'/>"
        "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>"
    )
    model = RobotModel(urdf)
    frame = model.model.frames[model.frame_id("tool")]
    assert frame.type == pin.FrameType.BODY


def test_urdf_parser_reason_is_in_the_error(tmp_path, capfd):
    """The parser's own reason (urdfdom's C-level stderr) goes into the error message,
    not onto the terminal."""
    bad = tmp_path / "nolimit.urdf"
    bad.write_text(
        "<robot name='b'><link name='a'/><link name='b'/><joint name='j' type='revolute'>"
        "<parent link='a'/><child link='b'/></joint></robot>"
    )
    with pytest.raises(RobotLoadError, match=r"nolimit.urdf: URDF does not load: .*limits"):
        RobotModel(bad)
    assert "Error:" not in capfd.readouterr().err
