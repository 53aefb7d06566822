"""Platform plugins: the paper's Pfaffian matrix, its drift, rolling physics, URDF geometry."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from mmplan.exceptions import PlatformError
from mmplan.platforms import PLATFORMS, DifferentialDrive
from mmplan.platforms.contacts import contact_slip
from mmplan.platforms.wheel_geometry import geometry_mismatches, read_wheel_geometry

from .conftest import CONFIGS, PAPER_URDF

R, A_HALF = 0.075, 0.3


def plugin_instances(model):
    """The paper robot's plugin (every registered plugin is checked on a robot of its own
    in tests/test_platform_plugins.py)."""
    return {"differential_drive": DifferentialDrive(model, ("phi_1", "phi_2"), R, A_HALF)}


def test_every_plugin_is_checked():
    """Each registered platform plugin has a robot in the registry-wide checks."""
    from .test_platform_plugins import PLUGIN_ROBOTS

    assert set(PLUGIN_ROBOTS) == set(PLATFORMS)


def test_matrix_is_the_papers(paper_platform, rng):
    """A(q) equals the paper's 3 x 5 matrix in the platform columns and zeros for the arm."""
    for th in rng.uniform(-7, 7, 5):
        q = np.zeros(7)
        q[2] = th
        expected = np.array(
            [
                [0, 0, 1, -R / (2 * A_HALF), R / (2 * A_HALF), 0, 0],
                [1, 0, 0, -R / 2 * np.cos(th), -R / 2 * np.cos(th), 0, 0],
                [0, 1, 0, -R / 2 * np.sin(th), -R / 2 * np.sin(th), 0, 0],
            ]
        )
        assert np.array_equal(paper_platform.compute_matrix(q), expected)


@pytest.mark.parametrize("name", ["differential_drive"])
def test_drift_matches_finite_differences(paper_model, rng, name):
    """A' q' equals (A(q + h q') - A(q - h q')) q' / 2h for every plugin."""
    platform = plugin_instances(paper_model)[name]
    h = 1e-6
    for _ in range(20):
        q, v = rng.normal(size=7) * 3, rng.normal(size=7) * 5
        fd = (platform.compute_matrix(q + h * v) - platform.compute_matrix(q - h * v)) @ v / (2 * h)
        assert np.allclose(platform.compute_drift(q, v), fd, atol=1e-7)


def wheel_contact_velocities(model, q, v, radius):
    """World velocity of each wheel's contact point (wheel centre - r z), from Pinocchio."""
    data = model.model.createData()
    pin.forwardKinematics(model.model, data, model.to_pinocchio(q), v)
    out = []
    for name in ("phi_1", "phi_2"):
        jid = model.model.getJointId(name)
        placement = data.oMi[jid]
        contact = pin.SE3(np.eye(3), placement.rotation.T @ np.array([0, 0, -radius]))
        twist = data.v[jid]  # local frame of the wheel joint
        local = contact.actInv(twist)
        out.append(placement.rotation @ local.linear)
    return np.array(out)


def test_null_space_of_A_is_rolling_without_slipping(paper_model, paper_platform, rng):
    """Velocities with A q' = 0 give zero contact-point velocity in Pinocchio's kinematics,
    and velocities with A q' != 0 do not (independent check of the Pfaffian rows)."""
    for _ in range(10):
        q = rng.normal(size=7) * 2
        A = paper_platform.compute_matrix(q)
        _, _, vt = np.linalg.svd(A)
        null = vt[3:].T  # (7, 4) basis of ker A
        v = null @ rng.normal(size=4)
        assert np.allclose(A @ v, 0, atol=1e-12)
        assert np.allclose(wheel_contact_velocities(paper_model, q, v, R), 0, atol=1e-12)
        slipping = v + vt[0] * 0.5
        assert np.linalg.norm(wheel_contact_velocities(paper_model, q, slipping, R)) > 1e-3


def test_heading_rate_of_the_papers_wheel_order(paper_platform):
    """theta' = r/(2a) (phi_1' - phi_2'): right wheel forward turns the platform left."""
    q = np.zeros(7)
    v = np.array([0.0, 0.0, R / (2 * A_HALF) * 2.0, 2.0, 0.0, 0.0, 0.0])
    v[0] = R / 2 * 2.0  # x' = r/2 (phi_1' + phi_2') cos(0)
    assert np.allclose(paper_platform.compute_residual(q, v), 0)


def test_urdf_geometry_is_read_and_mismatches_reported(paper_model):
    """The URDF's wheel cylinders give r = 0.075, a = 0.3; other numbers are reported."""
    geometry = read_wheel_geometry(paper_model, ("phi_1", "phi_2"))
    assert geometry.radius == pytest.approx(R)
    assert geometry.half_axle == pytest.approx(A_HALF)
    assert geometry_mismatches(paper_model, ("phi_1", "phi_2"), R, A_HALF) == []
    messages = geometry_mismatches(paper_model, ("phi_1", "phi_2"), 0.1, 0.35)
    assert len(messages) == 3
    assert "wheel_radius 0.1 m differs from the 0.075 m cylinder of wheel 'phi_1'" in messages[0]
    assert "half_axle 0.35 m differs from 0.3 m" in messages[2]


def test_bad_wheels_are_rejected(paper_model):
    """Wheels that are not continuous joints, unknown joints, bad numbers raise clear errors."""
    with pytest.raises(PlatformError, match="'q_1' is not a continuous joint"):
        DifferentialDrive(paper_model, ("phi_1", "q_1"), R, A_HALF)
    with pytest.raises(Exception, match="unknown joint 'wheel'"):
        DifferentialDrive(paper_model, ("phi_1", "wheel"), R, A_HALF)
    with pytest.raises(PlatformError, match="must be positive"):
        DifferentialDrive(paper_model, ("phi_1", "phi_2"), -R, A_HALF)


def variant_urdf(tmp_path, old, new):
    """A copy of the paper's URDF with one text replacement."""
    text = PAPER_URDF.read_text()
    assert old in text
    path = tmp_path / "variant.urdf"
    path.write_text(text.replace(old, new))
    return path


@pytest.mark.parametrize(
    "wheels,old,new",
    [
        (("phi_2", "phi_1"), None, None),  # (left, right): theta' has the wrong sign
        (("phi_1", "phi_2"), 'xyz="0 -0.3 0.075"', 'xyz="-0.2 -0.3 0.075"'),  # axle offset
    ],
    ids=["swapped", "axle-offset"],
)
def test_pfaffian_that_does_not_match_the_urdf_is_rejected(tmp_path, wheels, old, new):
    """Wheels listed (left, right), or an axle not under the platform origin, make the
    wheels slip: building the planner fails, naming them. (A wheel axis along -y is the
    URDF's convention, not an error: tests/test_urdf_conventions.py.)"""
    import yaml

    from mmplan.config import load_task_file
    from mmplan.exceptions import ConfigError
    from mmplan.planner import Planner

    data = yaml.safe_load((CONFIGS / "paper_eq20.yaml").read_text())
    data["robot"]["urdf"] = str(variant_urdf(tmp_path, old, new) if old else PAPER_URDF)
    data["platform"]["wheels"] = list(wheels)
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=r"key 'platform'.*slip.*\(right, left\)"):
        Planner.from_task_file(load_task_file(path))


def test_rolling_slip_is_zero_for_the_paper_robot(paper_model, paper_platform):
    """The shipped robot's Pfaffian matches its URDF: no contact point slips."""
    slip = contact_slip(paper_model, paper_platform)
    assert set(slip) == {"phi_1", "phi_2"} and max(slip.values()) < 1e-12
