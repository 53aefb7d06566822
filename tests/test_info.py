"""``mmplan info`` (joints, frames, wheels, platform vs arm) and ``mmplan mount``."""

from __future__ import annotations

import json

import pytest

from mmplan.cli import main
from mmplan.model import RobotModel
from mmplan.robots import BASE_JOINTS, BaseDescription, mount_arm

from .conftest import CONFIGS, PAPER_URDF, ROBOTS


def _json(capsys, *argv):
    assert main(["info", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_info_on_the_paper_urdf(capsys):
    """The paper's URDF: wheels phi_1/phi_2 detected with r, a; platform and arm split."""
    info = _json(capsys, str(PAPER_URDF))
    assert info["wheels"] == {
        "right": "phi_1",
        "left": "phi_2",
        "radius": 0.075,
        "half_axle": pytest.approx(0.3),
    }
    assert info["platform"] == list(BASE_JOINTS) and info["arm"] == ["q_1", "q_2"]
    assert "ee" in info["frames"]
    assert {j["name"]: j["type"] for j in info["joints"]}["theta"] == "continuous"


def test_info_on_a_mounted_arm(capsys):
    """robots/panda_diffdrive.urdf: locked fingers are fixed joints, arm is the 7 joints."""
    info = _json(capsys, str(ROBOTS / "panda_diffdrive.urdf"))
    joints = {j["name"]: j for j in info["joints"]}
    assert joints["panda_finger_joint1"]["type"] == "fixed"
    assert joints["panda_joint4"]["limits"] == pytest.approx([-3.0718, -0.0698])
    assert info["arm"] == [f"panda_joint{i}" for i in range(1, 8)]


def test_info_on_catalogue_robots(capsys):
    """An arm name has no wheels; TIAGo has wheels but no planar coordinates yet."""
    arm = _json(capsys, "ur5")
    assert arm["wheels"] is None and arm["platform"] is None and len(arm["arm"]) == 6
    tiago = _json(capsys, "tiago")
    assert tiago["wheels"]["right"] == "wheel_right_joint"
    assert tiago["wheels"]["radius"] == pytest.approx(0.0985)
    assert "planar_root: true" in tiago["note"]
    assert "wheel_left_joint" not in tiago["arm"]


def test_info_on_a_task_file(capsys):
    """A task file: coordinates with roles, the platform numbers, task and generator."""
    info = _json(capsys, str(CONFIGS / "tiago_position_eq20.yaml"))
    roles = {c["name"]: c["role"] for c in info["coordinates"]}
    assert roles["x_c"] == "platform" and roles["wheel_left_joint"] == "wheel"
    assert roles["torso_lift_joint"] == "arm" and "head_1_joint" not in roles
    assert info["wheels"] == ["wheel_right_joint", "wheel_left_joint"]
    assert info["half_axle"] == pytest.approx(0.2022)
    assert info["task"] == {
        "type": "PositionTask",
        "frame": "arm_tool_link",
        "components": ["x", "y", "z"],
        "dim": 3,
    }
    assert info["generator"] == "eq20"


def test_info_text_output(capsys):
    """Without --json the same facts are printed as text."""
    assert main(["info", str(CONFIGS / "panda_pose_eq20.yaml")]) == 0
    out = capsys.readouterr().out
    assert "task: PoseTask of frame 'panda_hand_tcp', 6 rows (x, y, z, rx, ry, rz)" in out
    assert "platform: x_c, y_c, theta, phi_1, phi_2 (3 Pfaffian rows; r = 0.1 m, a = 0.25 m)" in out


def test_info_on_a_mecanum_urdf_does_not_ask_for_a_wheel_pair(capsys):
    """A URDF another platform type fits is not told to name a (right, left) pair."""
    assert main(["info", str(ROBOTS / "z1_mecanum.urdf")]) == 0
    out = capsys.readouterr().out
    assert "platform types that fit: omnidirectional" in out
    assert "(right, left)" not in out and "not a differential-drive pair" in out


def test_info_on_nothing_is_an_error(capsys):
    """A target that is neither a file nor a catalogue name exits 2 naming it."""
    assert main(["info", "no_such_robot"]) == 2
    assert "no_such_robot: no such file" in capsys.readouterr().err


def test_mount_command_writes_the_composed_urdf(tmp_path, capsys):
    """mmplan mount ARM -o FILE writes exactly what mount_arm composes, loadable."""
    out = tmp_path / "robots" / "xarm7_custom.urdf"
    argv = [
        "mount",
        "xarm7",
        "-o",
        str(out),
        "--xyz",
        "0.2",
        "0",
        "0.25",
        "--rpy",
        "0",
        "0",
        "0.5",
        "--wheel-radius",
        "0.12",
        "--half-axle",
        "0.3",
    ]
    assert main(argv) == 0
    expected = mount_arm(
        BaseDescription(wheel_radius=0.12, half_axle=0.3),
        "xarm7",
        {"xyz": (0.2, 0.0, 0.25), "rpy": (0.0, 0.0, 0.5)},
    )
    assert out.read_text() == expected
    assert RobotModel(out).coordinate_names[:5] == BASE_JOINTS


def test_mount_command_regenerates_the_shipped_panda(tmp_path):
    """mmplan mount panda with defaults reproduces robots/panda_diffdrive.urdf byte for byte."""
    out = tmp_path / "panda.urdf"
    assert main(["mount", "panda", "-o", str(out)]) == 0
    assert out.read_bytes() == (ROBOTS / "panda_diffdrive.urdf").read_bytes()


def test_mount_command_planar_root_regenerates_tiago(tmp_path):
    """mmplan mount --planar-root tiago with the head locked reproduces robots/tiago_planar.urdf."""
    out = tmp_path / "tiago.urdf"
    argv = [
        "mount",
        "--planar-root",
        "tiago",
        "-o",
        str(out),
        "--lock",
        "head_1_joint=0",
        "--lock",
        "head_2_joint=0",
    ]
    assert main(argv) == 0
    assert out.read_bytes() == (ROBOTS / "tiago_planar.urdf").read_bytes()


@pytest.mark.parametrize(
    "argv, message",
    [
        (["mount", "pandaa"], "unknown arm 'pandaa'"),
        (["mount", "panda", "--lock", "panda_joint9=0"], "'panda_joint9'"),
        (["mount", "panda", "--half-axle", "0.1"], "does not fit between the wheels"),
        (["mount", "panda", "--xyz", "0", "0", "nan"], "mount.xyz must be 3 finite numbers"),
    ],
)
def test_mount_command_bad_inputs(tmp_path, capsys, argv, message):
    """Bad mount inputs exit 2 with the item named and write nothing."""
    out = tmp_path / "x.urdf"
    assert main([*argv, "-o", str(out)]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_info_on_a_file_that_is_neither_urdf_nor_task(tmp_path, capsys):
    """`mmplan info x.csv` says it is not a URDF or task file (not "URDF does not load")."""
    other = tmp_path / "x.csv"
    other.write_text("t,x\n0,1\n")
    assert main(["info", str(other)]) == 2
    err = capsys.readouterr().err
    assert f"{other}: not a URDF or task file" in err and ".urdf" in err and ".yaml" in err
    assert "does not load" not in err


def test_info_json_into_a_closed_pipe_exits_quietly():
    """`mmplan info --json ... | head -1`: the reader closes the pipe; mmplan exits 0 with
    nothing on stderr (no BrokenPipeError traceback; handled in mmplan.cli.main)."""
    import subprocess
    import sys

    child = subprocess.Popen(
        [sys.executable, "-m", "mmplan", "info", "--json", str(ROBOTS / "panda_diffdrive.urdf")],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    assert child.stdout is not None and child.stderr is not None
    child.stdout.close()  # before mmplan writes anything: every write hits a closed pipe
    err = child.stderr.read().decode()
    assert child.wait(timeout=120) == 0
    assert err == ""


def test_mount_rpy_without_xyz_uses_the_default_position(tmp_path):
    """--rpy alone turns the arm at the base's default mount position (was ignored)."""
    out = tmp_path / "r.urdf"
    assert main(["mount", "panda", "--rpy", "0.1", "0.2", "0.3", "-o", str(out)]) == 0
    base = BaseDescription()
    xyz, _ = base.default_mount()
    expected = mount_arm(base, "panda", {"xyz": xyz, "rpy": (0.1, 0.2, 0.3)})
    assert out.read_text() == expected
    assert out.read_text() != (ROBOTS / "panda_diffdrive.urdf").read_text()


@pytest.mark.parametrize("value", ["inf", "nan", "1e999"])
def test_mount_rejects_non_finite_rpy(tmp_path, capsys, value):
    """--rpy 0 0 inf (with or without --xyz) exits 2 naming the rpy; nothing written."""
    out = tmp_path / "r.urdf"
    assert main(["mount", "panda", "--rpy", "0", "0", value, "-o", str(out)]) == 2
    assert "mount.rpy must be 3 finite numbers" in capsys.readouterr().err
    assert not out.exists()


def test_mount_output_folder_is_created_and_reported(tmp_path, capsys):
    """-o into a missing folder creates it (as run --out does) and says so; a file in the
    way, or -o naming a folder, is exit 2 before composing."""
    out = tmp_path / "new" / "deeper" / "r.urdf"
    assert main(["mount", "panda", "-o", str(out)]) == 0
    assert f"wrote {out} (created folder {tmp_path / 'new'})" in capsys.readouterr().out
    assert out.is_file()
    assert main(["mount", "panda", "-o", str(out)]) == 0
    assert "created folder" not in capsys.readouterr().out
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["mount", "panda", "-o", str(blocker / "r.urdf")]) == 2
    assert f"-o {blocker / 'r.urdf'}: {blocker} exists and is not a folder" in (
        capsys.readouterr().err
    )
    assert main(["mount", "panda", "-o", str(tmp_path)]) == 2
    assert "is a folder" in capsys.readouterr().err


def test_mount_planar_root_refuses_a_mount_pose(capsys):
    """--xyz/--rpy with --planar-root (which mounts nothing) is an error, not ignored."""
    assert main(["mount", "--planar-root", "tiago", "--rpy", "0", "0", "1"]) == 2
    assert "--planar-root" in capsys.readouterr().err
