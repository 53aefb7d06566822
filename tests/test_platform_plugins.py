"""Every registered platform plugin against its URDF: A(q) and A' q' by finite differences,
zero contact velocity on ker A from Pinocchio's kinematics, runs that keep A q' = 0 and
stop the base under Eq. (20); the mecanum and car-like specifics and their task files."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from mmplan.cli import main
from mmplan.config import load_task_file
from mmplan.exceptions import ConfigError, PlatformError
from mmplan.model import RobotModel
from mmplan.planner import Planner
from mmplan.platforms import PLATFORMS, CarLike, Omnidirectional, build_platform
from mmplan.result import summarize
from mmplan.robots.wheeled_bases import AckermannBase, CarBase, MecanumBase, SkidSteerBase

from .conftest import CONFIGS, PAPER_URDF, ROBOTS

#: A robot of each plugin (a registered plugin without an entry fails
#: test_every_plugin_is_checked): its URDF and its ``platform`` section.
PLUGIN_ROBOTS = {
    "differential_drive": (PAPER_URDF, {"wheels": ("phi_1", "phi_2")}),
    "omnidirectional": (ROBOTS / "z1_mecanum.urdf", {}),
    "car_like": (ROBOTS / "z1_car_like.urdf", {}),
}
#: Further forms of a plugin (``<type>/<form>``), covered by the row, drift and slip tests.
PLUGIN_FORMS = {
    "differential_drive/skid_steer": (ROBOTS / "z1_skid_steer.urdf", {}),
    "differential_drive/skid_steer_named": (
        ROBOTS / "z1_skid_steer.urdf",
        {"wheels": {"right": ["phi_2", "phi_4"], "left": ["phi_1", "phi_3"]}},
    ),
}
#: Every plugin and form the row, drift and slip tests loop over.
ALL_FORMS = sorted([*PLATFORMS, *PLUGIN_FORMS])
#: Forms with a holonomic row besides the contacts' (Ackermann steering): the drift test
#: covers them here, tests/test_ackermann.py their rows on the constraint manifold.
HOLONOMIC_FORMS = {
    "car_like/ackermann": (ROBOTS / "z1_ackermann.urdf", {"steering": ("delta_l", "delta_r")}),
}
#: The shipped Eq. (20) task file each plugin's run test makes (shortened, coarser dt).
PLUGIN_RUNS = {
    "differential_drive": "z1_position_eq20",
    "omnidirectional": "z1_mecanum_pose_eq20",
    "car_like": "z1_car_like_position_eq20",
}
#: Shipped task files of the new plugins (each Eq. (20) file has an Eq. (13) twin).
SHIPPED = (
    "z1_mecanum_position_eq13",
    "z1_mecanum_position_eq20",
    "z1_mecanum_pose_eq13",
    "z1_mecanum_pose_eq20",
    "z1_car_like_position_eq13",
    "z1_car_like_position_eq20",
    "z1_car_like_pose_eq13",
    "z1_car_like_pose_eq20",
)

_BUILT: dict = {}


def built(name):
    """(model, plugin) of ``PLUGIN_ROBOTS[name]``, built once."""
    if name not in _BUILT:
        urdf, section = {**PLUGIN_ROBOTS, **PLUGIN_FORMS, **HOLONOMIC_FORMS}[name]
        model = RobotModel(urdf)
        cfg = PLATFORMS[name.split("/")[0]].Config(**section)
        platform, notes = build_platform(model, cfg)
        assert notes == []
        _BUILT[name] = (model, platform)
    return _BUILT[name]


def random_state(model, platform, rng):
    q = rng.normal(size=model.nv) * 2
    if isinstance(platform, CarLike):  # keep the steering inside its range
        q[platform.delta_index] = rng.uniform(*platform.steering_range)
    return q, rng.normal(size=model.nv) * 3


def test_every_plugin_is_checked():
    """Each registered plugin has a robot and a run here, a schema and Campion's class."""
    assert set(PLUGIN_ROBOTS) == set(PLATFORMS) == set(PLUGIN_RUNS)
    for name, plugin in PLATFORMS.items():
        assert plugin.type_name == name
        assert plugin.Config().type == name
        assert len(plugin.campion_class) == 2


def contact_material_points(model, platform, q):
    """Each constrained contact as (body joint id, the contact point fixed in that body,
    constrained world directions), from Pinocchio's placements at ``q``."""
    data = model.model.createData()
    pin.forwardKinematics(model.model, data, model.to_pinocchio(q).copy())
    out = []
    for contact in platform.wheel_contacts():
        body = model.model.getJointId(contact.body)
        frame = model.model.getJointId(contact.frame)
        centre = data.oMi[body].act(np.asarray(contact.centre, dtype=float))
        lowest = centre - np.array([0.0, 0.0, contact.radius])
        directions = np.asarray(contact.directions) @ data.oMi[frame].rotation.T
        out.append((body, data.oMi[body].actInv(lowest), directions))
    return out


def contact_fd_jacobian(model, platform, q, h=1e-6):
    """Rows: each constrained direction of each contact point; columns: d/dq_j of the
    point's world position (central differences of Pinocchio's placements)."""
    points = contact_material_points(model, platform, q)
    data = model.model.createData()

    def positions(qq):
        pin.forwardKinematics(model.model, data, model.to_pinocchio(qq).copy())
        return [data.oMi[body].act(local) for body, local, _ in points]

    rows = []
    for j in range(model.nv):
        e = np.zeros(model.nv)
        e[j] = h
        plus, minus = positions(q + e), positions(q - e)
        rows.append(
            np.concatenate(
                [
                    d @ ((p - m) / (2 * h))
                    for (_, _, d), p, m in zip(points, plus, minus, strict=True)
                ]
            )
        )
    return np.array(rows).T


@pytest.mark.parametrize("name", ALL_FORMS)
def test_matrix_by_finite_differences_of_the_urdf(name, rng):
    """A(q) spans the same rows as the contact points' constrained velocities obtained by
    finite differences of the URDF's forward kinematics: same kernel, full row rank."""
    model, platform = built(name)
    for _ in range(5):
        q, _ = random_state(model, platform, rng)
        A = platform.compute_matrix(q)
        C = contact_fd_jacobian(model, platform, q)
        k = platform.num_constraints
        assert A.shape == (k, model.nv)
        assert np.linalg.matrix_rank(A, 1e-9) == k
        assert np.linalg.matrix_rank(C, 1e-6) == k
        assert np.linalg.matrix_rank(np.vstack([A, C]), 1e-6) == k
        null = np.linalg.svd(A)[2][k:].T
        assert np.abs(C @ null).max() < 1e-7


@pytest.mark.parametrize("name", [*ALL_FORMS, *HOLONOMIC_FORMS])
def test_drift_by_finite_differences(name, rng):
    """A'(q, q') q' equals (A(q + h q') - A(q - h q')) q' / 2h."""
    model, platform = built(name)
    h = 1e-6
    for _ in range(20):
        q, v = random_state(model, platform, rng)
        fd = (platform.compute_matrix(q + h * v) - platform.compute_matrix(q - h * v)) @ v / (2 * h)
        assert np.allclose(platform.compute_drift(q, v), fd, atol=1e-6)


def contact_velocities(model, platform, q, v):
    """Constrained velocity components of every contact, from Pinocchio's velocities
    (forward kinematics with q'), not from the plugin's rows."""
    data = model.model.createData()
    pin.forwardKinematics(model.model, data, model.to_pinocchio(q).copy(), v)
    out = []
    for body, local, directions in contact_material_points(model, platform, q):
        twist = data.v[body]
        velocity = data.oMi[body].rotation @ (twist.linear + np.cross(twist.angular, local))
        out.append(directions @ velocity)
    return np.concatenate(out)


@pytest.mark.parametrize("name", ALL_FORMS)
def test_kernel_of_A_does_not_slip(name, rng):
    """For q' in ker A every wheel's contact point has zero velocity along the constrained
    directions; a q' with A q' != 0 makes some contact slip."""
    model, platform = built(name)
    for _ in range(8):
        q, _ = random_state(model, platform, rng)
        A = platform.compute_matrix(q)
        _, _, vt = np.linalg.svd(A)
        k = platform.num_constraints
        v = vt[k:].T @ rng.normal(size=model.nv - k)
        assert np.abs(contact_velocities(model, platform, q, v)).max() < 1e-12
        slipping = v + 0.5 * vt[0]
        assert np.abs(contact_velocities(model, platform, q, slipping)).max() > 1e-3


def short_copy(tmp_path, stem, **simulation):
    data = yaml.safe_load((CONFIGS / f"{stem}.yaml").read_text())
    if "urdf" in data["robot"]:
        data["robot"]["urdf"] = str((CONFIGS / data["robot"]["urdf"]).resolve())
    data["simulation"].update(simulation)
    path = tmp_path / f"{stem}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


RUNS = sorted({*PLUGIN_RUNS.values(), *(s for s in SHIPPED if s.endswith("_eq20"))})


@pytest.mark.parametrize("stem", RUNS)
def test_run_keeps_the_constraints_and_eq20_stops_the_base(tmp_path, stem):
    """Each plugin's Eq. (20) task files (16 s, dt 0.02): ||A q'|| <= 1e-9 after settling
    (t >= 14 s), the tracking error below 1e-4 there, and the base stopped: every platform
    rate (wheels, heading, steering) below 0.1."""
    path = short_copy(tmp_path, stem, duration=16.0, dt=0.02)
    planner = Planner.from_task_file(load_task_file(path))
    expected = {v: k for k, v in PLUGIN_RUNS.items()}.get(stem)
    assert expected is None or planner.platform.type_name == expected
    result = planner.run()
    assert result.status == "ok", result.message
    settled = result.t >= 14.0
    assert result.constraint_residual[settled].max() <= 1e-9
    assert result.error_norm[settled].max() < 1e-4
    rates = np.abs(result.q_dot[settled][:, planner.platform.platform_indices]).max()
    assert rates < 0.1
    assert summarize(result, 1e-4, 0.1)["platform_stopped_at_s"] is not None


@pytest.mark.parametrize("stem", SHIPPED)
def test_shipped_configs_build(stem):
    """Each shipped task file of the new plugins builds the intended plugin."""
    planner = Planner.from_task_file(load_task_file(CONFIGS / f"{stem}.yaml"))
    kind = "car_like" if "_car_like_" in stem else "omnidirectional"
    assert planner.platform.type_name == kind
    assert planner.task.dim == (6 if "_pose_" in stem else 3)


@pytest.mark.parametrize("stem", [s for s in SHIPPED if s.endswith("_eq20")])
def test_eq13_twin_is_the_same_task(stem):
    """The Eq. (13) task file differs from its Eq. (20) twin only in name and generator."""
    a = load_task_file(CONFIGS / f"{stem}.yaml").config.model_dump()
    b = load_task_file(CONFIGS / f"{stem[:-4]}eq13.yaml").config.model_dump()
    assert a["generator"]["type"] == "eq20" and b["generator"]["type"] == "eq13"
    for cfg in (a, b):
        cfg.pop("name")
        cfg["generator"].pop("type")
        cfg["generator"].pop("gamma")
    assert a == b


@pytest.mark.parametrize(
    "base,stem", [(MecanumBase(), "z1_mecanum"), (CarBase(), "z1_car_like")], ids=str
)
def test_shipped_urdfs_are_mmplan_mount_output(tmp_path, base, stem):
    """robots/z1_mecanum.urdf and robots/z1_car_like.urdf are byte for byte what
    ``mmplan mount z1 --base mecanum|car_like`` writes."""
    kinds = {
        MecanumBase: "mecanum",
        CarBase: "car_like",
        SkidSteerBase: "skid_steer",
        AckermannBase: "ackermann",
    }
    kind = kinds[type(base)]
    out = tmp_path / f"{stem}.urdf"
    assert main(["mount", "z1", "--base", kind, "-o", str(out)]) == 0
    assert out.read_text() == (ROBOTS / f"{stem}.urdf").read_text()
    names = RobotModel(out).coordinate_names
    assert names[: len(base.joints)] == base.joints


@pytest.mark.parametrize(
    "argv,text",
    [
        (["--wheelbase", "0.8"], "--wheelbase applies to --base mecanum or car_like only"),
        (["--base", "mecanum", "--steering-limit", "0.5"], "--steering-limit applies to"),
        (["--base", "car_like", "--steering-limit", "1.6"], "steering_limit must be below pi/2"),
        (["--base", "mecanum", "--body-size", "0.6", "0.6", "0.2"], "does not fit between"),
        (["--base", "car_like", "--wheelbase", "-1"], "wheelbase must be a positive number"),
    ],
)
def test_mount_base_options_are_checked(tmp_path, capsys, argv, text):
    """Bad --base option combinations and numbers exit 2 with one line, writing nothing."""
    out = tmp_path / "robot.urdf"
    assert main(["mount", "z1", *argv, "-o", str(out)]) == 2
    assert text in capsys.readouterr().err
    assert not out.exists()


# ----------------------------------------------------------------------------- mecanum
def test_mecanum_rows_are_the_textbook_inverse_kinematics():
    """With rollers at -pi/4 sign(x y) the rows say phi_i' = (v_x -+ v_y -+ (l_x + l_y) w)/r
    (front left, front right, rear left, rear right), v the body-frame twist."""
    model, platform = built("omnidirectional")
    r, lx, ly = 0.1, 0.25, 0.25
    th = 0.7
    vx, vy, w = 0.3, -0.2, 0.5
    q = np.zeros(model.nv)
    q[2] = th
    v = np.zeros(model.nv)
    v[:3] = (math.cos(th) * vx - math.sin(th) * vy, math.sin(th) * vx + math.cos(th) * vy, w)
    v[3:7] = (
        np.array(
            (
                vx - vy - (lx + ly) * w,
                vx + vy + (lx + ly) * w,
                vx + vy - (lx + ly) * w,
                vx - vy + (lx + ly) * w,
            )
        )
        / r
    )
    assert np.allclose(platform.compute_residual(q, v), 0, atol=1e-12)
    assert platform.campion_class == (3, 0)


def test_mecanum_geometry_is_read_from_the_urdf():
    """Radius, wheel positions and axles come from the URDF; roller angles by default."""
    _, platform = built("omnidirectional")
    assert platform.r == pytest.approx(0.1)
    assert np.allclose(
        platform.positions, [[0.25, 0.25], [0.25, -0.25], [-0.25, 0.25], [-0.25, -0.25]]
    )
    assert np.allclose(platform.roller_angles, np.array([-1, 1, 1, -1]) * math.pi / 4)


def test_mecanum_bad_inputs_are_rejected():
    """Conventional wheels (roller angle 0) do not make a holonomic base; a roller angle
    of pi/2 drops the wheel rate; too few wheels; the wrong number of roller angles."""
    model, _ = built("omnidirectional")
    cfg = Omnidirectional.Config
    with pytest.raises(PlatformError, match="do not make the base omnidirectional"):
        build_platform(model, cfg(roller_angles=(0.0, 0.0, 0.0, 0.0)))
    with pytest.raises(PlatformError, match=r"must lie in \(-pi/2, pi/2\)"):
        build_platform(model, cfg(roller_angles=(math.pi / 2, 0.7, 0.7, -0.7)))
    with pytest.raises(PlatformError, match="needs >= 3 wheel joints|needs >= 3 continuous"):
        build_platform(model, cfg(wheels=("phi_1", "phi_2")))
    with pytest.raises(PlatformError, match="roller_angles has 2 values for 4 wheels"):
        build_platform(model, cfg(roller_angles=(0.7, -0.7)))
    with pytest.raises(PlatformError, match="wheel_positions has 1 entries for 4 wheels"):
        build_platform(model, cfg(wheel_positions=((0.25, 0.25),)))
    corners = ((0.25, 0.25), (0.25, -0.25), (-0.25, 0.25), (-0.25, -0.25))
    platform, notes = build_platform(model, cfg(wheel_positions=corners))
    assert notes == [] and np.array_equal(platform.positions, corners)
    moved = ((0.3, 0.25), *corners[1:])  # not where the URDF has phi_1: its contact slips
    with pytest.raises(PlatformError, match="slip along the rollers .*'phi_1' at"):
        build_platform(model, cfg(wheel_positions=moved))
    with pytest.raises(PlatformError, match="'joint1' is not a continuous joint"):
        build_platform(model, cfg(wheels=("phi_1", "phi_2", "phi_3", "joint1")))
    with pytest.raises(PlatformError, match="repeat a joint"):
        build_platform(model, cfg(wheels=("phi_1", "phi_2", "phi_3", "phi_3")))


# ----------------------------------------------------------------------------- car-like
def test_car_geometry_and_rows():
    """Steering delta detected with its URDF range; rear wheels (right, left); straight
    driving at delta = 0 rolls both rear wheels at v / r; turning obeys theta' = v tan(delta)/L."""
    model, platform = built("car_like")
    assert platform.steering == "delta" and platform.wheels == ("phi_1", "phi_2")
    assert platform.steering_range == pytest.approx((-0.6, 0.6))
    assert platform.campion_class == (1, 1)
    front = [c for c in platform.wheel_contacts() if c.body == "delta"]
    assert sorted(c.centre[1] for c in front) == pytest.approx([-0.25, 0.25])  # the tyres
    for contact in front:  # lateral = the tyre cylinders' axis (URDF rpy pi/2 about x: y)
        assert np.allclose(np.abs(contact.directions), [[0, 1, 0]], atol=1e-12)
    r, a, L, speed, delta = 0.1, 0.25, 0.6, 0.4, 0.3
    q = np.zeros(model.nv)
    q[2], q[platform.delta_index] = 1.1, delta
    w = speed * math.tan(delta) / L
    v = np.zeros(model.nv)
    v[:3] = (speed * math.cos(1.1), speed * math.sin(1.1), w)
    v[platform.wheel_indices] = ((speed + a * w) / r, (speed - a * w) / r)
    v[platform.delta_index] = 0.37  # the pivot is on the front axle: delta' moves no contact
    assert np.allclose(platform.compute_residual(q, v), 0, atol=1e-12)
    v[platform.wheel_indices] = ((speed - a * w) / r, (speed + a * w) / r)  # sides swapped
    assert np.abs(platform.compute_residual(q, v)).max() > 1e-3


def test_caster_offset_makes_delta_enter_the_rows(tmp_path, rng):
    """A front axle behind its pivot (caster trail): delta' now moves the front contacts,
    its column is non-zero, and the FD and Pinocchio checks still hold."""
    text = (ROBOTS / "z1_car_like.urdf").read_text()
    old = '<origin xyz="0 -0.25 0" rpy="1.57079632679 0 0"/>'
    assert text.count(old) == 2  # the right front tyre: visual and collision
    text = text.replace(old, '<origin xyz="-0.05 -0.25 0" rpy="1.57079632679 0 0"/>')
    old = '<origin xyz="0 0.25 0" rpy="1.57079632679 0 0"/>'
    text = text.replace(old, '<origin xyz="-0.05 0.25 0" rpy="1.57079632679 0 0"/>')
    path = tmp_path / "caster.urdf"
    path.write_text(text)
    model = RobotModel(path)
    platform, _ = build_platform(model, CarLike.Config())
    q = np.zeros(model.nv)
    assert abs(platform.compute_matrix(q)[3, platform.delta_index]) > 0.04
    for _ in range(5):
        q, v = random_state(model, platform, rng)
        C = contact_fd_jacobian(model, platform, q)
        null = np.linalg.svd(platform.compute_matrix(q))[2][4:].T
        assert np.abs(C @ null).max() < 1e-7
        h = 1e-6
        fd = (platform.compute_matrix(q + h * v) - platform.compute_matrix(q - h * v)) @ v / (2 * h)
        assert np.allclose(platform.compute_drift(q, v), fd, atol=1e-6)


def test_steering_range_check(tmp_path):
    """An initial steering angle outside the range is a ConfigError naming the key; a run
    whose steering leaves the range stops (status diverged) naming joint and range;
    platform.steering_range overrides the URDF's limits and must lie inside (-pi/2, pi/2)."""
    data = yaml.safe_load((CONFIGS / "z1_car_like_position_eq13.yaml").read_text())
    data["robot"]["urdf"] = str(ROBOTS / "z1_car_like.urdf")
    data["simulation"].update(duration=2.0, dt=0.02)
    path = tmp_path / "car.yaml"

    def planner(**changes):
        d = yaml.safe_load(yaml.safe_dump(data))
        for key, value in changes.items():
            section, _, field = key.partition(".")
            d.setdefault(section, {})[field] = value
        path.write_text(yaml.safe_dump(d))
        return Planner.from_task_file(load_task_file(path))

    q = dict(data["initial_state"]["q"])
    with pytest.raises(
        ConfigError, match="steering angle delta = 0.7 rad outside its range"
    ) as info:
        planner(**{"initial_state.q": {**q, "delta": 0.7}})
    assert info.value.key == "initial_state.q"
    kept = planner(**{"initial_state.q_dot": {"delta": 0.5}}).run()  # joint limits on
    assert kept.status == "ok" and np.abs(kept.q[:, 3]).max() <= 0.6 + 1e-6
    result = planner(  # Eq. (13): no damping, joint limits off: the range check stops it
        **{"initial_state.q_dot": {"delta": 0.5}, "limits.enabled": False}
    ).run()
    assert result.status == "diverged"
    assert "steering angle delta" in result.message and "[-0.6, 0.6]" in result.message
    assert np.abs(result.q[:, 3]).max() <= 0.6 + 1e-9
    wide = planner(
        **{"platform.steering_range": [-1.0, 1.0], "initial_state.q": {**q, "delta": 0.7}}
    )
    assert wide.platform.steering_range == (-1.0, 1.0)
    with pytest.raises(ConfigError, match=r"inside \(-pi/2, pi/2\)") as info:
        planner(**{"platform.steering_range": [-2.0, 2.0]})
    assert info.value.key == "platform.steering_range"


def test_car_bad_inputs_name_the_joint(tmp_path):
    """A steering joint that is not vertical, rear wheels that are steered, an unknown
    joint: errors name the joint and the task-file key."""
    model, _ = built("car_like")
    with pytest.raises(PlatformError, match="steering joint 'joint2' axis .* is not vertical"):
        build_platform(model, CarLike.Config(steering="joint2"))
    with pytest.raises(PlatformError, match="repeat a joint"):
        build_platform(model, CarLike.Config(wheels=("phi_1", "phi_1")))
    data = yaml.safe_load((CONFIGS / "z1_car_like_position_eq20.yaml").read_text())
    data["robot"]["urdf"] = str(ROBOTS / "z1_car_like.urdf")
    data["platform"]["steering"] = "steer"
    path = tmp_path / "car.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match="steer") as info:
        Planner.from_task_file(load_task_file(path))
    assert info.value.key == "platform.steering"


# ----------------------------------------------------------------------------- task files
@pytest.mark.parametrize(
    "stem,key,suggestion",
    [
        ("z1_mecanum_position_eq20", "roller_angels", "roller_angles"),
        ("z1_mecanum_position_eq20", "wheel_raduis", "wheel_radius"),
        ("z1_mecanum_position_eq20", "wheel_position", "wheel_positions"),
        ("z1_car_like_position_eq20", "steerign", "steering"),
        ("z1_car_like_position_eq20", "steering_rang", "steering_range"),
        ("z1_car_like_position_eq20", "weels", "wheels"),
    ],
)
def test_misspelt_platform_keys(tmp_path, stem, key, suggestion):
    """A misspelt key of a plugin's section names platform.<key> and the closest key."""
    data = yaml.safe_load((CONFIGS / f"{stem}.yaml").read_text())
    data["platform"][key] = 1
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as info:
        load_task_file(path)
    assert info.value.key == f"platform.{key}"
    assert f"did you mean '{suggestion}'?" in str(info.value)


def test_misspelt_platform_type(tmp_path):
    """A misspelt platform type lists the registered ones and suggests the closest."""
    data = yaml.safe_load((CONFIGS / "z1_mecanum_position_eq20.yaml").read_text())
    data["platform"]["type"] = "omnidirectionl"
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as info:
        load_task_file(path)
    assert "did you mean 'omnidirectional'?" in str(info.value)
    for name in PLATFORMS:
        assert name in str(info.value)


def test_info_lists_the_registered_types(capsys):
    """``mmplan info`` without a target lists every registered platform type."""
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    for name, plugin in PLATFORMS.items():
        assert name in out and plugin.__name__ in out
    assert main(["info", "--json"]) == 0
    import json

    listed = json.loads(capsys.readouterr().out)["platform_types"]
    assert [t["type"] for t in listed] == list(PLATFORMS)
    assert listed[1]["keys"][:2] == ["type", "wheels"]


def test_info_on_a_mecanum_task_file(capsys):
    """A task file of a new plugin: its platform numbers are listed."""
    assert main(["info", str(CONFIGS / "z1_mecanum_position_eq20.yaml"), "--json"]) == 0
    import json

    info = json.loads(capsys.readouterr().out)
    assert info["platform_type"] == "omnidirectional"
    assert info["wheels"] == ["phi_1", "phi_2", "phi_3", "phi_4"]
    assert info["platform_numbers"]["wheel_radius"] == pytest.approx(0.1)


@pytest.mark.parametrize(
    "urdf,kind,first",
    [("z1_mecanum.urdf", "omnidirectional", "phi_1"), ("z1_car_like.urdf", "car_like", "delta")],
)
def test_info_finds_the_platform_type_of_a_urdf(capsys, urdf, kind, first):
    """``mmplan info`` on the shipped URDFs names the platform type that fits and its
    coordinates (the car's steering is platform, not arm)."""
    import json

    assert main(["info", str(ROBOTS / urdf), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["platform_types"][kind] == "fits"
    assert info["platform"][3] == first and first not in info["arm"]
    assert f"platform type {kind}" in info["note"]


# ----------------------------------------------------------------------------- properties
_angle = st.floats(-math.pi, math.pi)
_coord = st.floats(-1.0, 1.0)


@settings(max_examples=25, deadline=None)
@given(
    positions=st.lists(st.tuples(_coord, _coord), min_size=4, max_size=4),
    axles=st.lists(_angle, min_size=4, max_size=4),
    rollers=st.lists(st.floats(-1.2, 1.2), min_size=4, max_size=4),
    seed=st.integers(0, 2**16),
)
def test_mecanum_drift_for_any_geometry(positions, axles, rollers, seed):
    """For any wheel layout, axle directions and roller angles (rank permitting), A' q'
    equals the finite difference of A along q'."""
    model, _ = built("omnidirectional")
    axle = np.array([(math.cos(a), math.sin(a)) for a in axles])
    try:
        platform = Omnidirectional(
            model, ("phi_1", "phi_2", "phi_3", "phi_4"), 0.07, positions, axle, rollers
        )
    except PlatformError:  # a layout that is not omnidirectional
        return
    rng = np.random.default_rng(seed)
    q, v, h = rng.normal(size=model.nv) * 2, rng.normal(size=model.nv) * 3, 1e-6
    fd = (platform.compute_matrix(q + h * v) - platform.compute_matrix(q - h * v)) @ v / (2 * h)
    assert np.allclose(platform.compute_drift(q, v), fd, atol=1e-6)


@settings(max_examples=25, deadline=None)
@given(
    pivot=st.tuples(st.floats(0.3, 1.5), st.floats(-0.2, 0.2)),
    offset=st.tuples(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2)),
    front_axle=_angle,
    sign=st.sampled_from([1.0, -1.0]),
    seed=st.integers(0, 2**16),
)
def test_car_drift_for_any_geometry(pivot, offset, front_axle, sign, seed):
    """For any pivot, caster offset, front axle direction and steering axis sign, A' q'
    (with its theta' delta' term) equals the finite difference of A along q'."""
    model, _ = built("car_like")
    b = np.array((math.cos(front_axle), math.sin(front_axle)))
    try:
        platform = CarLike(
            model,
            "delta",
            ("phi_1", "phi_2"),
            0.1,
            np.array([[0.0, -0.25], [0.0, 0.25]]),
            np.array([[0.0, 1.0], [0.0, 1.0]]),
            np.array(pivot),
            np.array(offset),
            b,
            sign,
            (-0.6, 0.6),
        )
    except PlatformError:  # front axle on the rear axle's line
        return
    rng = np.random.default_rng(seed)
    q, v, h = rng.normal(size=model.nv) * 2, rng.normal(size=model.nv) * 3, 1e-6
    fd = (platform.compute_matrix(q + h * v) - platform.compute_matrix(q - h * v)) @ v / (2 * h)
    assert np.allclose(platform.compute_drift(q, v), fd, atol=1e-6)


@pytest.mark.parametrize("stem", ["z1_mecanum_position_eq20", "z1_car_like_position_eq20"])
def test_wrong_wheel_radius_is_an_error(tmp_path, stem):
    """A wheel_radius other than the wheel cylinders' is an error for every plugin, as for
    the differential drive: the contact check puts the contact r below the wheel centre
    with the configured r, so it cannot see a wrong radius (the wheels would slip)."""
    data = yaml.safe_load((CONFIGS / f"{stem}.yaml").read_text())
    data["robot"]["urdf"] = str(ROBOTS / Path(data["robot"]["urdf"]).name)
    data["platform"]["wheel_radius"] = 0.12  # the URDF's cylinders: 0.1 m
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match="0.12 m differs from the 0.1 m cylinder") as info:
        Planner.from_task_file(load_task_file(path))
    assert info.value.key == "platform.wheel_radius"
    data["platform"]["wheel_radius"] = 0.1  # the URDF's own: accepted
    path.write_text(yaml.safe_dump(data))
    Planner.from_task_file(load_task_file(path))


def test_a_wheel_left_out_of_platform_wheels_is_named():
    """Naming 3 of the mecanum base's 4 wheels leaves the 4th to slide (no row holds it):
    a note names it; with all four (or detected) there is none."""
    model, _ = built("omnidirectional")
    _, notes = build_platform(model, Omnidirectional.Config(wheels=("phi_1", "phi_2", "phi_3")))
    assert len(notes) == 1 and "['phi_4']" in notes[0] and "slide" in notes[0]
    _, notes = build_platform(
        model, Omnidirectional.Config(wheels=("phi_1", "phi_2", "phi_3", "phi_4"))
    )
    assert notes == []
