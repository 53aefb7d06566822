"""Real arms on the differential-drive base and a whole mobile manipulator (TIAGo): the
shipped task files, their acceptance numbers, finite-difference checks of J, J' q' and
grad v on each arm, and bad task files that must name the item at fault."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from mmplan.config import load_task_file
from mmplan.exceptions import ConfigError
from mmplan.planner import Planner
from mmplan.result import summarize

from .conftest import CONFIGS, PAPER_URDF

ARMS = ("panda", "ur5", "z1", "xarm7", "tiago")
SHIPPED = sorted(
    p.stem
    for p in CONFIGS.glob("*.yaml")
    if p.stem.split("_")[0] in ARMS and p.stem.split("_")[1] in ("position", "pose")
)
#: The one run per arm of the test suite (the other configs are built, not run).
ACCEPTANCE = (
    "panda_pose_eq20",
    "ur5_position_eq20",
    "z1_position_eq20",
    "xarm7_position_eq20",
    "tiago_position_eq20",
)


def _planner(stem: str) -> Planner:
    return Planner.from_task_file(load_task_file(CONFIGS / f"{stem}.yaml"))


def test_every_arm_ships_eq20_and_eq13_configs():
    """Each arm has Eq. (20) task files with an Eq. (13) twin for comparison."""
    for arm in ARMS:
        eq20 = [s for s in SHIPPED if s.startswith(arm + "_") and s.endswith("_eq20")]
        assert eq20, arm
        for stem in eq20:
            assert stem[:-4] + "eq13" in SHIPPED


@pytest.mark.parametrize("stem", [s for s in SHIPPED if s.endswith("_eq20")])
def test_eq13_twin_is_the_same_task(stem):
    """The Eq. (13) config differs from its Eq. (20) twin only in name and generator."""
    a = load_task_file(CONFIGS / f"{stem}.yaml").config.model_dump()
    b = load_task_file(CONFIGS / f"{stem[:-4]}eq13.yaml").config.model_dump()
    assert a["generator"]["type"] == "eq20" and b["generator"]["type"] == "eq13"
    for cfg in (a, b):
        cfg.pop("name")
        cfg["generator"].pop("type")
        cfg["generator"].pop("gamma")
    assert a == b


@pytest.mark.parametrize("stem", SHIPPED)
def test_shipped_configs_build(stem):
    """Every shipped arm config validates and builds: base first, arm after, task rows."""
    planner = _planner(stem)
    names = planner.model.coordinate_names
    assert names[:3] == ("x_c", "y_c", "theta")
    assert planner.task.dim == (6 if "_pose_" in stem else 3)
    assert len(planner.generator.arm_indices) >= planner.task.dim


@pytest.mark.parametrize("stem", ACCEPTANCE)
def test_acceptance_run(stem):
    """RK4, dt 0.01, Eq. (20): after settling (t >= 15 s) ||e|| < 1e-4, ||A q'|| < 1e-9
    (< 1e-4 over the run) and the wheel-speed norm below 0.1 rad/s."""
    planner = _planner(stem)
    assert planner.integrator == "rk4" and planner.dt == 0.01
    result = planner.run()
    summary = summarize(result, 1e-4, 0.1)
    assert result.status == "ok", result.message
    assert summary["tracking_start_s"] is not None and summary["tracking_start_s"] < 15.0
    settled = result.t >= 15.0
    assert result.error_norm[settled].max() < 1e-4
    assert result.constraint_residual[settled].max() < 1e-9  # issue 5: after settling
    assert result.constraint_residual.max() < 1e-4  # issue 2's bound over the whole run
    assert summary["platform_stopped_at_s"] is not None
    assert result.wheel_speed_norm[settled].max() < 0.1
    assert np.all(np.isfinite(result.q)) and np.all(np.isfinite(result.manipulability))


def _random_state(planner, rng):
    q = planner.q0.copy()
    q[:3] += rng.uniform(-0.5, 0.5, 3)
    arm = planner.generator.arm_indices
    q[arm] += rng.uniform(-0.3, 0.3, arm.size)
    return q, rng.uniform(-0.5, 0.5, q.size), rng.uniform(-0.5, 0.5, q.size)


@pytest.mark.parametrize("stem", [s for s in SHIPPED if s.endswith("_eq20")])
def test_task_jacobian_and_drift_by_finite_differences(stem, rng):
    """e' = J q' - d' and e'' = J q'' + drift along q(t) = q + v t + a t^2/2, each arm."""
    planner = _planner(stem)
    model, task = planner.model, planner.task
    q0, v, a = _random_state(planner, rng)
    t0, h = 1.7, 1e-4

    def state(t):
        tau = t - t0
        q, q_dot = q0 + v * tau + 0.5 * a * tau * tau, v + a * tau
        model.update(q, q_dot)
        return task.compute(model, q_dot, t)

    s0, sp, sm = state(t0), state(t0 + h), state(t0 - h)
    assert np.allclose(s0.error_rate, (sp.error - sm.error) / (2 * h), atol=1e-7)
    accel = (sp.error_rate - sm.error_rate) / (2 * h)
    assert np.allclose(s0.jacobian @ a + s0.drift, accel, atol=1e-6)


@pytest.mark.parametrize("stem", [s for s in SHIPPED if s.endswith("_eq20")])
def test_manipulability_gradient_by_finite_differences(stem, rng):
    """The analytic grad v of each arm matches central differences in arm coordinates
    and is zero in platform coordinates."""
    planner = _planner(stem)
    model, manip, frame = planner.model, planner.generator.manipulability, planner.task.frame_id
    q, _, _ = _random_state(planner, rng)

    def value(qq):
        model.update(qq)
        return manip.value(model.frame_jacobian(frame))

    model.update(q)
    v, grad = manip.gradient(model.frame_jacobian(frame))
    assert v > 1e-4
    h = 1e-6
    fd = np.zeros(model.nv)
    for i in planner.generator.arm_indices:
        step = np.zeros(model.nv)
        step[i] = h
        fd[i] = (value(q + step) - value(q - step)) / (2 * h)
    assert np.allclose(grad, fd, atol=1e-7 * max(1.0, np.abs(fd).max()))
    assert not grad[planner.platform.platform_indices].any()


# ------------------------------------------------------------------------- bad inputs
def _write(tmp_path, data, name="task.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def _panda(tmp_path, **changes):
    data = yaml.safe_load((CONFIGS / "panda_position_eq20.yaml").read_text())
    for dotted, value in changes.items():
        node = data
        *parents, last = dotted.split("__")
        for key in parents:
            node = node[key]
        node[last] = value
    return _write(tmp_path, data)


def _error(path) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        Planner.from_task_file(load_task_file(path))
    return info.value


def test_missing_arm_urdf_is_named(tmp_path):
    """An arm URDF that does not exist: key robot.arm, the path named."""
    error = _error(_panda(tmp_path, robot__arm="arms/none.urdf"))
    assert error.key == "robot.arm" and "none.urdf: arm URDF file does not exist" in str(error)


def test_arm_urdf_that_does_not_load_is_named(tmp_path):
    """An arm URDF that is not a robot: key robot.arm, 'does not load'."""
    (tmp_path / "broken.urdf").write_text("<robot name='b'><link name='a'></robot>")
    error = _error(_panda(tmp_path, robot__arm="broken.urdf"))
    assert error.key == "robot.arm" and "broken.urdf: URDF does not load" in str(error)


def test_unknown_catalogue_arm_is_named(tmp_path):
    """An unknown arm name lists the catalogue with a suggestion."""
    error = _error(_panda(tmp_path, robot__arm="pandas"))
    assert error.key == "robot.arm" and "did you mean 'panda'" in str(error)


def test_unknown_end_effector_frame_is_named(tmp_path):
    """An end-effector frame the arm lacks: key task.frame, named with a suggestion."""
    error = _error(_panda(tmp_path, task__frame="panda_hand_tpc"))
    assert error.key == "task.frame" and "unknown frame 'panda_hand_tpc'" in str(error)
    assert "did you mean 'panda_hand_tcp'" in str(error)


def test_wheels_that_are_not_continuous_joints_are_named(tmp_path):
    """Wheel joints that are revolute arm joints: key platform.wheels, the joint named."""
    error = _error(_panda(tmp_path, platform__wheels=["panda_joint1", "phi_2"]))
    assert error.key == "platform.wheels"
    assert "wheel joint 'panda_joint1' is not a continuous joint" in str(error)


@pytest.mark.parametrize(
    "mount, key",
    [
        ({"xyz": [0.2, 0.0]}, "robot.mount.xyz.2"),
        ({"xyz": [0.2, 0.0, "up"]}, "robot.mount.xyz.2"),
        ({"xyz": [0.2, 0.0, 0.3], "rpy": [0.0, ".nan", 0.0]}, "robot.mount.rpy.1"),
        ({"xyz": [0.2, 0.0, 0.3], "yaw": 1.0}, "robot.mount.yaw"),
    ],
)
def test_invalid_mount_pose_is_named(tmp_path, mount, key):
    """A mount that is not a pose (missing, non-numeric or NaN entries, unknown keys)."""
    error = _error(_panda(tmp_path, robot__mount=mount))
    assert error.key == key


def test_invalid_locked_joint_is_named(tmp_path):
    """Locking a joint the arm lacks: key robot.locked_joints, the joint named."""
    error = _error(_panda(tmp_path, robot__locked_joints={"panda_finger_joint9": 0.0}))
    assert error.key == "robot.locked_joints" and "'panda_finger_joint9'" in str(error)


def test_pose_task_larger_than_the_robot_can_serve(tmp_path):
    """A 6-D pose task on the paper's robot (n = 7, k = 3): m + k > n, key task."""
    data = yaml.safe_load((CONFIGS / "paper_eq20.yaml").read_text())
    data["robot"]["urdf"] = str(PAPER_URDF)
    data["task"] = {"type": "pose", "frame": "ee"}
    data["reference"] = {"type": "fixed_pose", "xyz": [4.0, 3.0, 0.4]}
    error = _error(_write(tmp_path, data))
    assert error.key == "task" and "6 rows" in str(error)
    assert "exceeds the 7 coordinates" in str(error)


def test_task_rows_the_arm_cannot_move(tmp_path):
    """On the planar SCARA a 3-D task has more rows than arm joints, and an (x, z) task
    has a rank-deficient Jr at every posture."""
    data = yaml.safe_load((CONFIGS / "paper_eq20.yaml").read_text())
    data["robot"]["urdf"] = str(PAPER_URDF)
    data["task"]["components"] = ["x", "y", "z"]
    data["reference"] = {"type": "point", "position": [4.0, 3.0, 0.4]}
    error = _error(_write(tmp_path, data))
    assert error.key == "task" and "only 2 arm joints move that frame (q_1, q_2)" in str(error)
    data["task"]["components"] = ["x", "z"]  # two joints, but none moves the tool in z
    data["reference"] = {"type": "point", "position": [4.0, 0.4]}
    error = _error(_write(tmp_path, data))
    assert error.key == "task" and "rank 1 < 2" in str(error)


def test_pose_task_with_position_reference_is_named(tmp_path):
    """task.type pose with a circle reference: the mismatch is named under task."""
    data = yaml.safe_load((CONFIGS / "panda_position_eq20.yaml").read_text())
    data["task"] = {"type": "pose", "frame": "panda_hand_tcp"}
    error = _error(_write(tmp_path, data))
    assert error.key == "task" and "needs a pose reference" in str(error)


def test_planar_root_without_wheels_is_named(tmp_path):
    """planar_root on an arm alone (no wheels to detect): the detection says what it saw."""
    from mmplan.robots.library import arm_spec, example_robot_urdf

    data = yaml.safe_load((CONFIGS / "tiago_position_eq20.yaml").read_text())
    data["robot"] = {"urdf": str(example_robot_urdf(arm_spec("panda").urdf)), "planar_root": True}
    error = _error(_write(tmp_path, data))
    assert error.key == "robot.urdf" and "wheel detection" in str(error)


def test_unknown_key_in_a_union_member_is_rejected_with_suggestion(tmp_path):
    """check_unknown_keys picks the member by its type: a typo in a line reference."""
    data = yaml.safe_load((CONFIGS / "panda_position_eq20.yaml").read_text())
    data["reference"] = {"type": "line", "start": [0, 0, 1], "end": [1, 0, 1], "duraton": 2.0}
    with pytest.raises(ConfigError, match="did you mean 'duration'") as info:
        load_task_file(_write(tmp_path, data))
    assert info.value.key == "reference.duraton"


def test_locked_joints_on_a_plain_urdf(tmp_path):
    """robot: {urdf, locked_joints} fixes a joint of any URDF: one coordinate fewer."""
    data = yaml.safe_load((CONFIGS / "ur5_position_eq20.yaml").read_text())
    data["robot"] = {
        "urdf": str(CONFIGS.parent / "robots" / "ur5_diffdrive.urdf"),
        "locked_joints": {"wrist_3_joint": 0.3},
    }
    data["initial_state"]["q"].pop("wrist_3_joint")
    planner = Planner.from_task_file(load_task_file(_write(tmp_path, data)))
    assert "wrist_3_joint" not in planner.model.coordinate_names
    assert planner.model.nv == 10
    data["robot"]["locked_joints"] = {"wrist_9_joint": 0.0}
    error = _error(_write(tmp_path, data, "bad.yaml"))
    assert error.key == "robot.locked_joints" and "'wrist_9_joint'" in str(error)
