"""``mmplan export``: the ROS 2 bag read back with rosbags' reader (topics, types, counts,
exact stamps, values equal to trajectory.csv), the resampled CSV, quintic Hermite
resampling, and bad input failing with exit 2 and nothing written."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from mmplan.cli import main
from mmplan.exceptions import MmplanError
from mmplan.export import make_clock, quintic_hermite
from mmplan.run_folder import read_trajectory

from .conftest import CONFIGS, PAPER_URDF, paper_config_copy

DT = 0.01
DURATION = 1.0
TOPICS = {
    "/joint_states": "sensor_msgs/msg/JointState",
    "/cmd_vel": "geometry_msgs/msg/Twist",
    "/tf": "tf2_msgs/msg/TFMessage",
    "/mmplan/ee_pose": "geometry_msgs/msg/PoseStamped",
    "/mmplan/reference_pose": "geometry_msgs/msg/PoseStamped",
    "/arm_controller/joint_trajectory": "trajectory_msgs/msg/JointTrajectory",
}


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    """A 1 s run of the paper's Eq. (20) task (101 samples)."""
    base = tmp_path_factory.mktemp("export")
    config = paper_config_copy(base, duration=DURATION, dt=DT)
    out = base / "run"
    assert main(["run", str(config), "--out", str(out), "--quiet", "--no-figures",
                 "--no-animation"]) == 0  # fmt: skip
    return out


@pytest.fixture(scope="module")
def csv(run_dir):
    header, table = read_trajectory(run_dir / "trajectory.csv")
    return {name: table[:, i] for i, name in enumerate(header)}


def read_bag(path: Path):
    """Per topic: (connection type, [(stamp_ns, message), ...])."""
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    topics: dict[str, tuple[str, list]] = {}
    order = []
    with Reader(path) as reader:
        for connection in reader.connections:
            topics[connection.topic] = (connection.msgtype, [])
        for connection, stamp, raw in reader.messages():
            message = store.deserialize_cdr(raw, connection.msgtype)
            topics[connection.topic][1].append((stamp, message))
            order.append(stamp)
        assert reader.message_count == len(order)
    assert np.all(np.diff(order) >= 0)  # the bag replays in stamp order
    return topics


def stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def test_bag_at_the_runs_rate_holds_trajectory_csv(run_dir, csv, tmp_path):
    bag = tmp_path / "plan.bag"
    assert main(["export", str(run_dir), "--format", "rosbag2", "-o", str(bag), "--quiet"]) == 0
    assert (bag / "metadata.yaml").is_file() and (bag / "plan.bag.mcap").is_file()
    assert "storage_identifier: mcap" in (bag / "metadata.yaml").read_text()
    topics = read_bag(bag)
    assert {t: kind for t, (kind, _) in topics.items()} == TOPICS
    n = len(csv["t"])
    period = round(DT * 1e9)
    for topic, (_, messages) in topics.items():
        expected = 1 if topic.endswith("joint_trajectory") else n
        assert len(messages) == expected, topic
    names = ["x_c", "y_c", "theta", "phi_1", "phi_2", "q_1", "q_2"]
    joint_states = topics["/joint_states"][1]
    stamps = np.array([s for s, _ in joint_states])
    assert np.all(stamps == np.arange(n) * period)  # epoch 0, exact multiples
    for k, (stamp, msg) in enumerate(joint_states):
        assert stamp_ns(msg.header.stamp) == stamp
        assert list(msg.name) == names
        np.testing.assert_allclose(msg.position, [csv[j][k] for j in names], rtol=0, atol=1e-12)
        np.testing.assert_allclose(
            msg.velocity, [csv[f"{j}_dot"][k] for j in names], rtol=0, atol=1e-12
        )
    # cmd_vel: the platform twist of the CSV, and the diff drive's r (phi_1' + phi_2') / 2
    theta, xd, yd = csv["theta"], csv["x_c_dot"], csv["y_c_dot"]
    forward = xd * np.cos(theta) + yd * np.sin(theta)
    lateral = -xd * np.sin(theta) + yd * np.cos(theta)
    twist = np.array([[m.linear.x, m.linear.y, m.angular.z] for _, m in topics["/cmd_vel"][1]])
    np.testing.assert_allclose(twist[:, 0], forward, rtol=0, atol=1e-12)
    np.testing.assert_allclose(twist[:, 1], lateral, rtol=0, atol=1e-12)
    np.testing.assert_allclose(twist[:, 2], csv["theta_dot"], rtol=0, atol=1e-12)
    wheels = 0.075 / 2 * (csv["phi_1_dot"] + csv["phi_2_dot"])
    # ... up to the rolling constraints' residual ||A q'|| (the mean of the two rolling rows)
    assert np.all(np.abs(twist[:, 0] - wheels) <= csv["constraint_residual"] + 1e-12)
    assert np.all(np.abs(twist[:, 1]) <= csv["constraint_residual"] + 1e-12)
    # /tf: odom -> base_link at (x_c, y_c, 0), yaw theta
    for k, (stamp, msg) in enumerate(topics["/tf"][1]):
        (tf,) = msg.transforms
        assert (tf.header.frame_id, tf.child_frame_id) == ("odom", "base_link")
        assert stamp_ns(tf.header.stamp) == stamp
        r = tf.transform.rotation
        yaw = 2 * math.atan2(r.z, r.w)
        assert abs(math.remainder(yaw - theta[k], 2 * math.pi)) < 1e-12
        p = tf.transform.translation
        np.testing.assert_allclose([p.x, p.y, p.z], [csv["x_c"][k], csv["y_c"][k], 0], atol=1e-12)
    # poses: the planned EE = d + e, the reference = d (the task is x, y)
    for topic, columns in (("/mmplan/ee_pose", ("e", "d")), ("/mmplan/reference_pose", ("d",))):
        for k, (_, msg) in enumerate(topics[topic][1]):
            assert msg.header.frame_id == "odom"
            xy = [sum(csv[f"{c}_{i}"][k] for c in columns) for i in (1, 2)]
            np.testing.assert_allclose([msg.pose.position.x, msg.pose.position.y], xy, atol=1e-12)
    # the arm's trajectory: one message, every sample of q_1, q_2
    ((stamp, trajectory),) = topics["/arm_controller/joint_trajectory"][1]
    assert stamp == 0 and list(trajectory.joint_names) == ["q_1", "q_2"]
    assert len(trajectory.points) == n
    for k, point in enumerate(trajectory.points):
        assert stamp_ns(point.time_from_start) == k * period
        for field, suffix in (
            ("positions", ""),
            ("velocities", "_dot"),
            ("accelerations", "_ddot"),
        ):
            values = [csv[f"q_{i}{suffix}"][k] for i in (1, 2)]
            np.testing.assert_allclose(getattr(point, field), values, rtol=0, atol=1e-12)


def test_bag_at_another_rate_and_epoch(run_dir, csv, tmp_path):
    bag = tmp_path / "slow"
    args = ["export", str(run_dir), "-o", str(bag), "--rate", "20", "--epoch", "1765800000.25"]
    args += ["--trajectory-topic", "/arm/follow", "--base-frame", "base_footprint", "--quiet"]
    assert main(args) == 0
    topics = read_bag(bag)
    assert "/arm/follow" in topics
    joint_states = topics["/joint_states"][1]
    epoch, period = 1_765_800_000_250_000_000, 50_000_000
    assert [s for s, _ in joint_states] == [epoch + k * period for k in range(21)]
    assert all(stamp_ns(m.header.stamp) == s for s, m in joint_states)
    rows = np.arange(0, len(csv["t"]), 5)  # 20 Hz: every 5th sample of the 100 Hz run
    q = np.array([m.position for _, m in joint_states])
    np.testing.assert_allclose(q[:, 5], csv["q_1"][rows], rtol=0, atol=1e-12)
    tf = topics["/tf"][1][3][1].transforms[0]
    assert tf.child_frame_id == "base_footprint"
    ((stamp, trajectory),) = topics["/arm/follow"][1]
    assert stamp == epoch and stamp_ns(trajectory.header.stamp) == epoch
    assert stamp_ns(trajectory.points[-1].time_from_start) == 20 * period


def test_epoch_now_stamps_from_the_current_time(run_dir, tmp_path):
    import time

    before = time.time_ns()
    out = tmp_path / "now.csv"
    assert main(["export", str(run_dir), "--format", "csv", "--epoch", "now", "-o", str(out)]) == 0
    after = time.time_ns()
    with open(out) as handle:
        handle.readline()
        first = int(handle.readline().split(",")[1])
    assert before <= first <= after


def test_csv_export_resamples_consistently(run_dir, csv, tmp_path):
    same = tmp_path / "same.csv"
    assert main(["export", str(run_dir), "--format", "csv", "-o", str(same), "--quiet"]) == 0
    header, table = read_trajectory(same)
    assert header[:5] == ["t", "stamp_ns", "x_c", "x_c_dot", "x_c_ddot"]
    assert header[-3:] == ["cmd_vx", "cmd_vy", "cmd_wz"]
    for name in ("q_1", "q_2_dot", "phi_1_ddot", "theta"):
        np.testing.assert_allclose(table[:, header.index(name)], csv[name], rtol=0, atol=1e-12)
    fine = tmp_path / "fine.csv"
    assert main(["export", str(run_dir), "--format", "csv", "--rate", "1000", "-o", str(fine),
                 "--quiet"]) == 0  # fmt: skip
    header, table = read_trajectory(fine)
    assert len(table) == 1001
    np.testing.assert_array_equal(table[:, 1], np.arange(1001) * 1_000_000)
    for name in ("q_1", "theta", "phi_2"):
        # the 100 Hz samples are hit exactly
        np.testing.assert_allclose(table[::10, header.index(name)], csv[name], rtol=0, atol=1e-12)
    # between samples, q' and q'' are the derivatives of the resampled q (central
    # differences at h = 1e-6 s: truncation h^2 q^(3) / 6, about 1e-10 on this run)
    names = ["x_c", "y_c", "theta", "phi_1", "phi_2", "q_1", "q_2"]
    data = [np.stack([csv[n + s] for n in names], axis=1) for s in ("", "_dot", "_ddot")]
    times = np.linspace(0.0013, 0.9987, 37)
    h = 1e-6
    q_p, v_p, _ = quintic_hermite(csv["t"], *data, times + h)
    q_m, v_m, _ = quintic_hermite(csv["t"], *data, times - h)
    _, v, a = quintic_hermite(csv["t"], *data, times)
    np.testing.assert_allclose((q_p - q_m) / (2 * h), v, rtol=0, atol=1e-7)
    np.testing.assert_allclose((v_p - v_m) / (2 * h), a, rtol=0, atol=1e-6)
    # the 1000 Hz CSV holds that spline
    q_csv, _, a_csv = quintic_hermite(csv["t"], *data, table[:, 0])
    np.testing.assert_allclose(table[:, header.index("q_1")], q_csv[:, 5], rtol=0, atol=1e-12)
    np.testing.assert_allclose(table[:, header.index("q_2_ddot")], a_csv[:, 6], rtol=0, atol=1e-12)


def test_quintic_hermite_is_exact_on_quintics(rng):
    coeffs = rng.normal(size=(6, 3))
    t = np.cumsum(rng.uniform(0.05, 0.2, size=12)) - 0.1

    def poly(x, d):
        out = np.zeros((len(x), 3))
        for k in range(d, 6):
            out += math.factorial(k) / math.factorial(k - d) * np.outer(x ** (k - d), coeffs[k])
        return out

    times = np.sort(rng.uniform(t[0], t[-1], size=50))
    q, v, a = quintic_hermite(t, poly(t, 0), poly(t, 1), poly(t, 2), times)
    np.testing.assert_allclose(q, poly(times, 0), atol=1e-12)
    np.testing.assert_allclose(v, poly(times, 1), atol=1e-10)
    np.testing.assert_allclose(a, poly(times, 2), atol=1e-9)
    with pytest.raises(MmplanError, match="leave the run"):
        quintic_hermite(t, poly(t, 0), poly(t, 1), poly(t, 2), [t[-1] + 0.1])


def test_clock_stamps_are_exact_multiples():
    clock = make_clock(2.0, 30.0, epoch_ns=7)
    assert clock.period_ns == 33_333_333 and len(clock.times) == 61
    assert np.all(np.diff(clock.stamps_ns) == 33_333_333) and clock.stamps_ns[0] == 7
    for bad in (0.0, -1.0, math.inf, math.nan, 3e9):
        with pytest.raises(MmplanError, match="rate"):
            make_clock(1.0, bad)


def test_pose_task_bag_has_the_reference_orientation(tmp_path):
    import yaml

    data = yaml.safe_load((CONFIGS / "panda_pose_eq20.yaml").read_text())
    data["simulation"].update(duration=0.1, dt=0.01)
    config = tmp_path / "panda.yaml"
    config.write_text(yaml.safe_dump(data))
    out, bag = tmp_path / "run", tmp_path / "panda.bag"
    assert main(["run", str(config), "--out", str(out), "--quiet", "--no-figures",
                 "--no-animation"]) == 0  # fmt: skip
    assert main(["export", str(out), "-o", str(bag), "--quiet"]) == 0
    header, table = read_trajectory(out / "trajectory.csv")
    col = {name: table[:, i] for i, name in enumerate(header)}
    topics = read_bag(bag)
    for k, (_, msg) in enumerate(topics["/mmplan/reference_pose"][1]):
        o = msg.pose.orientation
        R = pin.Quaternion(o.w, o.x, o.y, o.z).toRotationMatrix()
        expected = pin.exp3(np.array([col[f"d_{i}"][k] for i in (4, 5, 6)]))
        np.testing.assert_allclose(R, expected, atol=1e-12)
        p = msg.pose.position
        np.testing.assert_allclose(
            [p.x, p.y, p.z], [col[f"d_{i}"][k] for i in (1, 2, 3)], atol=1e-12
        )
    for k, (_, msg) in enumerate(topics["/mmplan/ee_pose"][1]):
        p = msg.pose.position
        ee = [col[f"d_{i}"][k] + col[f"e_{i}"][k] for i in (1, 2, 3)]
        np.testing.assert_allclose([p.x, p.y, p.z], ee, atol=1e-12)
    ((_, trajectory),) = topics["/arm_controller/joint_trajectory"][1]
    assert list(trajectory.joint_names) == [f"panda_joint{i}" for i in range(1, 8)]
    assert len(topics["/joint_states"][1][0][1].name) == 12  # x_c, y_c, theta, 2 wheels, 7


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--rate", "0"], "not a rate"),
        (["--rate", "nan"], "not a rate"),
        (["--epoch", "-3"], "not an epoch"),
        (["--epoch", "1.0000000001"], "finer than 1 ns"),
        (["--format", "bag"], "invalid choice"),
    ],
)
def test_bad_options_exit_2(run_dir, tmp_path, capsys, extra, message):
    out = tmp_path / "x.bag"
    with pytest.raises(SystemExit) as exit_info:
        main(["export", str(run_dir), "-o", str(out), *extra])
    assert exit_info.value.code == 2
    assert message in capsys.readouterr().err and not out.exists()


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--trajectory-topic", "arm"], "not a ROS 2 topic name"),
        (["--trajectory-topic", "/cmd_vel"], "already uses that topic"),
        (["--base-frame", "base link"], "not a frame name"),
        (["--odom-frame", "base_link"], "/tf needs two frames"),
        (["--base-frame", "odom"], "/tf needs two frames"),
    ],
)
def test_bad_names_exit_2(run_dir, tmp_path, capsys, extra, message):
    out = tmp_path / "x.bag"
    assert main(["export", str(run_dir), "-o", str(out), *extra]) == 2
    assert message in capsys.readouterr().err and not out.exists()


def test_bad_run_folders_exit_2_and_write_nothing(run_dir, tmp_path, capsys):
    bag = tmp_path / "x.bag"
    assert main(["export", str(tmp_path / "nowhere"), "-o", str(bag)]) == 2
    assert "no such run folder" in capsys.readouterr().err and not bag.exists()
    bag.mkdir()
    assert main(["export", str(run_dir), "-o", str(bag)]) == 2
    assert "exists" in capsys.readouterr().err and not any(bag.iterdir())
    (tmp_path / "file").write_text("")
    assert main(["export", str(run_dir), "-o", str(tmp_path / "file" / "x.bag")]) == 2
    assert "file is a file, not a folder" in capsys.readouterr().err
    broken = tmp_path / "broken"
    broken.mkdir()
    for name in ("summary.json", "config.resolved.yaml"):
        (broken / name).write_bytes((run_dir / name).read_bytes())
    (broken / "trajectory.csv").write_text((run_dir / "trajectory.csv").read_text()[:-200])
    assert main(["export", str(broken), "--format", "csv", "-o", str(tmp_path / "a.csv")]) == 2
    assert "trajectory.csv" in capsys.readouterr().err
    assert not (tmp_path / "a.csv").exists() and not list(tmp_path.glob(".*.tmp"))


def test_mcap_file_reads_with_an_independent_reader(run_dir, csv, tmp_path):
    """The MCAP container (CRCs, ros2 profile, ros2msg schemas, CDR messages) decodes with
    the mcap library's own ROS 2 decoder, as ROS 2's MCAP storage plugin reads it."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    bag = tmp_path / "independent"
    assert main(["export", str(run_dir), "-o", str(bag), "--quiet"]) == 0
    with open(bag / "independent.mcap", "rb") as handle:
        reader = make_reader(handle, validate_crcs=True, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        assert summary is not None
        schemas = {c.topic: summary.schemas[c.schema_id] for c in summary.channels.values()}
        assert {t: s.name for t, s in schemas.items()} == TOPICS
        assert {s.encoding for s in schemas.values()} == {"ros2msg"}
        assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
        positions = []
        decoded_messages = reader.iter_decoded_messages(topics=["/joint_states"])
        for _schema, _channel, message, decoded in decoded_messages:
            assert message.log_time == len(positions) * 10_000_000
            positions.append(decoded.position[5])
    np.testing.assert_allclose(positions, csv["q_1"], rtol=0, atol=1e-12)


def test_a_diverged_run_exports_up_to_its_last_sample(tmp_path):
    config = paper_config_copy(tmp_path, duration=DURATION, dt=DT, max_speed=0.5)
    out, bag = tmp_path / "run", tmp_path / "diverged.bag"
    assert main(["run", str(config), "--out", str(out), "--quiet", "--no-figures",
                 "--no-animation"]) == 3  # fmt: skip
    header, table = read_trajectory(out / "trajectory.csv")
    assert 1 < len(table) < 101
    assert main(["export", str(out), "-o", str(bag), "--quiet"]) == 0
    joint_states = read_bag(bag)["/joint_states"][1]
    assert len(joint_states) == len(table)
    np.testing.assert_allclose(
        joint_states[-1][1].position[5], table[-1, header.index("q_1")], rtol=0, atol=1e-12
    )


def test_clock_ends_inside_the_run_when_the_period_is_rounded():
    # 1/7 s rounds to 142857143 ns: 210 periods are 30.00000003 s, past a 30 s run.
    for t_end, rate in ((30.0, 7.0), (30.0, 3.0), (29.999999999999996, 100.0), (2.0, 30.0)):
        clock = make_clock(t_end, rate)
        assert clock.times[-1] <= t_end + 1e-12
        assert clock.times[-1] + clock.period_ns / 1e9 > t_end + 1e-12  # none left out


def test_export_at_a_rate_whose_period_is_rounded(run_dir, tmp_path):
    out = tmp_path / "x.csv"
    assert main(["export", str(run_dir), "--format", "csv", "--rate", "7", "-o", str(out),
                 "--quiet"]) == 0  # fmt: skip
    header, table = read_trajectory(out)
    assert table[-1, 0] <= 1.0 and np.isfinite(table).all()


def test_clock_refuses_too_many_samples_and_stamps_past_int64():
    with pytest.raises(MmplanError, match="samples"):
        make_clock(1e6, 1e9)  # 1e15 samples: refused before any allocation
    with pytest.raises(MmplanError, match="--epoch"):
        make_clock(1.0, 100.0, epoch_ns=2**63 - 10**8)


@pytest.mark.parametrize("epoch", ["2147483647", "100000000000", "1e13"])
def test_epochs_a_bag_or_int64_cannot_hold_exit_2(run_dir, tmp_path, capsys, epoch):
    out = tmp_path / "x.bag"
    assert main(["export", str(run_dir), "-o", str(out), "--epoch", epoch, "--quiet"]) == 2
    assert "--epoch" in capsys.readouterr().err and not out.exists()


def test_planar_root_robot_bag_publishes_its_own_root_link(tmp_path):
    """On a planar_root robot /tf names the URDF's own root link (a robot_state_publisher
    of that URDF knows it), with that link's pose, not mmplan's added platform_link. Here
    the paper robot without its planar joints, its axle 0.1 m ahead of its root link."""
    import re

    import yaml

    text = PAPER_URDF.read_text()
    for joint in ("x_c", "y_c", "theta"):
        text = re.sub(rf'\s*<joint name="{joint}".*?</joint>', "", text, flags=re.S)
    for link in ("world", "x_link", "y_link"):
        text = re.sub(rf'\s*<link name="{link}"\s*/>', "", text)
        text = re.sub(rf'\s*<link name="{link}">.*?</link>', "", text, flags=re.S)
    text = text.replace('xyz="0 -0.3 0.075"', 'xyz="0.1 -0.3 0.075"')
    text = text.replace('xyz="0 0.3 0.075"', 'xyz="0.1 0.3 0.075"')
    urdf = tmp_path / "rooted.urdf"
    urdf.write_text(text)
    data = yaml.safe_load(paper_config_copy(tmp_path, duration=0.1).read_text())
    data["robot"] = {"urdf": str(urdf), "planar_root": True}
    config = tmp_path / "rooted.yaml"
    config.write_text(yaml.safe_dump(data))
    out, bag = tmp_path / "run", tmp_path / "rooted_bag"
    assert main(["run", str(config), "--out", str(out), "--quiet", "--no-figures",
                 "--no-animation"]) == 0  # fmt: skip
    assert main(["export", str(out), "-o", str(bag), "--quiet"]) == 0
    header, table = read_trajectory(out / "trajectory.csv")
    col = {name: table[:, i] for i, name in enumerate(header)}
    messages = read_bag(bag)["/tf"][1]
    assert len(messages) == len(table)
    for k, (_, msg) in enumerate(messages):
        (transform,) = msg.transforms
        assert (transform.header.frame_id, transform.child_frame_id) == ("odom", "base_link")
        th = col["theta"][k]  # base_link sits 0.1 m behind the axle midpoint (the platform)
        p = transform.transform.translation
        expected = [col["x_c"][k] - 0.1 * math.cos(th), col["y_c"][k] - 0.1 * math.sin(th)]
        np.testing.assert_allclose([p.x, p.y], expected, atol=1e-12)
        assert abs(p.z + 0.0) < 1e-12
