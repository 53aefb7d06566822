"""``mmplan vibration``: the paper's numbers, outputs, run folders and exit-2 errors."""

from __future__ import annotations

import json
import shutil

import pytest
import yaml

from mmplan.cli import main

from .conftest import CONFIGS


def test_paper_eq20_vibrates_ten_times_less_than_eq13(tmp_path):
    """On the paper's example Eq. (20)'s tracking-stage RMS is >= 10x below Eq. (13)'s."""
    out = tmp_path / "v"
    args = [str(CONFIGS / "paper_eq13.yaml"), str(CONFIGS / "paper_eq20.yaml")]
    assert main(["vibration", *args, "--out", str(out), "--quiet"]) == 0
    data = json.loads((out / "vibration.json").read_text())
    eq13, eq20 = data["runs"]
    for run in data["runs"]:
        assert {
            "name",
            "generator",
            "window_s",
            "ee_vibration_rms_m",
            "ee_vibration_peak_m",
            "dominant_frequency_hz",
        } <= set(run)
        assert (out / run["csv"]).is_file()
    assert eq13["window_s"] == eq20["window_s"]
    assert eq13["ee_vibration_rms_m"] >= 10 * eq20["ee_vibration_rms_m"]
    assert 5.0 <= eq13["modes_hz"][1] <= 15.0
    for name in ("vibration_time.png", "vibration_psd.png"):
        assert (out / "figures" / name).stat().st_size > 1000
    assert "paper_eq20" in (out / "report.html").read_text()


def short_task(tmp_path, vibration=None, name="task.yaml", duration=2.0):
    data = yaml.safe_load((CONFIGS / "paper_eq20.yaml").read_text())
    data["robot"]["urdf"] = str(CONFIGS / data["robot"]["urdf"])
    data["simulation"]["duration"] = duration
    if vibration is not None:
        data["vibration"] = vibration
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(
    ("vibration", "key"),
    [
        ({"stiffness": 0.0}, "vibration.stiffness"),
        ({"stiffness": -5.0}, "vibration.stiffness"),
        ({"contacts": ["wheel_rigth"]}, "vibration.contacts"),
        ({"contacts": ["wheel_right", "wheel_left", "link_2"]}, "vibration.contacts"),
        ({"frequncy": 10.0}, "vibration.frequncy"),
        ({"floor": {"sed": 3}}, "vibration.floor.sed"),
        ({"floor": {"wavelength_min": 20.0}}, "vibration.floor.wavelength_min"),
        ({"dt": 0.05}, "vibration.dt"),
        ({"dt": 1e-9}, "vibration.dt"),
        ({"coordinates": ["yaw"]}, "vibration.coordinates.0"),
        ({"stiffness": [1e4, 1e4]}, "vibration.stiffness"),
        ({"mount": {"joint": "q_7", "stiffness": 1e4}}, "vibration.mount.joint"),
        ({"mount": {"joint": "y_c", "stiffness": 1e4}}, "vibration.mount.joint"),
        ({"mount": {"joint": "q_1", "stiffness": 0}}, "vibration.mount.stiffness"),
        ({"mount": {"joint": "q_1", "stifness": 1e4}}, "vibration.mount.stifness"),
        # springs too soft to carry the robot (sag beyond the springs' range), or so stiff
        # that 1 ms cannot resolve their modes (84 kHz; a 5e7 N m/rad mount: 4 kHz)
        ({"stiffness": 1.0}, "vibration.stiffness"),
        ({"stiffness": 140.0}, "vibration.stiffness"),  # Newton finds no equilibrium
        ({"stiffness": 1e12}, "vibration.dt"),
        ({"mount": {"joint": "q_1", "stiffness": 5e7}}, "vibration.dt"),
    ],
)
def test_bad_vibration_section_is_exit_2_naming_the_key(tmp_path, capsys, vibration, key):
    """Bad input is an exit-2 error naming the key, before anything is written."""
    out = tmp_path / "out"
    assert main(["vibration", str(short_task(tmp_path, vibration)), "--out", str(out)]) == 2
    assert f"key '{key}'" in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize(
    "key",
    [
        "coordinates",
        "contacts",
        "casters",
        "stiffness",
        "damping",
        "frequency",
        "damping_ratio",
        "dt",
        "inertial",
        "floor",
    ],
)
def test_vibration_key_misspelling(tmp_path, capsys, key):
    """A misspelt vibration key is reported with the intended one."""
    assert (
        main(["vibration", str(short_task(tmp_path, {key + "x": 1})), "--out", str(tmp_path / "o")])
        == 2
    )
    assert f"did you mean '{key}'" in capsys.readouterr().err


@pytest.mark.parametrize(
    "key",
    [
        "enabled",
        "seed",
        "roughness",
        "reference_wavenumber",
        "waviness",
        "wavelength_min",
        "wavelength_max",
        "length",
    ],
)
def test_floor_key_misspelling(tmp_path, capsys, key):
    """A misspelt vibration.floor key is reported with the intended one."""
    task = short_task(tmp_path, {"floor": {key + "x": 1}})
    assert main(["vibration", str(task), "--out", str(tmp_path / "o")]) == 2
    assert f"did you mean '{key}'" in capsys.readouterr().err


def test_run_folder_input_and_missing_config(tmp_path, capsys):
    """A run folder is executed like its task file; without its config it is exit 2."""
    task = short_task(tmp_path, {"floor": {"seed": 4}})
    run_dir = tmp_path / "run"
    assert (
        main(["run", str(task), "--out", str(run_dir), "--quiet", "--no-figures", "--no-animation"])
        == 0
    )
    out_a, out_b = tmp_path / "a", tmp_path / "b"
    assert main(["vibration", str(task), "--out", str(out_a), "--quiet"]) == 0
    assert main(["vibration", str(run_dir), "--out", str(out_b), "--quiet"]) == 0
    a = json.loads((out_a / "vibration.json").read_text())["runs"][0]
    b = json.loads((out_b / "vibration.json").read_text())["runs"][0]
    assert b["ee_vibration_rms_whole_m"] == pytest.approx(a["ee_vibration_rms_whole_m"], rel=1e-6)
    shutil.copytree(run_dir, tmp_path / "bare")
    (tmp_path / "bare" / "config.resolved.yaml").unlink()
    capsys.readouterr()
    assert main(["vibration", str(tmp_path / "bare"), "--out", str(tmp_path / "c")]) == 2
    assert "config.resolved.yaml" in capsys.readouterr().err


def test_dynamic_divergence_is_reported(tmp_path, capsys):
    """A run whose chassis leaves the springs' range is reported (exit 3), no NaN: a
    floor of metres-high bumps (springs too soft to carry the robot at all are refused
    before planning, exit 2: test_bad_vibration_section_is_exit_2_naming_the_key)."""
    task = short_task(tmp_path, {"floor": {"roughness": 1000.0}}, duration=0.5)
    out = tmp_path / "out"
    assert main(["vibration", str(task), "--out", str(out), "--quiet"]) == 3
    assert "dynamic divergence" in capsys.readouterr().err
    text = (out / "vibration.json").read_text()
    assert "NaN" not in text and json.loads(text)["runs"][0]["status"] == "diverged"


def test_compliant_mount_runs(tmp_path):
    """vibration.mount adds two compliant coordinates, written to the CSV."""
    task = short_task(tmp_path, {"mount": {"joint": "q_1", "stiffness": 2e4}}, duration=1.0)
    out = tmp_path / "out"
    assert main(["vibration", str(task), "--out", str(out), "--quiet"]) == 0
    run = json.loads((out / "vibration.json").read_text())["runs"][0]
    assert run["coordinates"] == ["heave", "roll", "pitch", "arm_mount_roll", "arm_mount_pitch"]
    assert len(run["modes_hz"]) == 5
    header = (out / run["csv"]).read_text().splitlines()[0].split(",")
    assert header[:6] == ["t", "heave", "roll", "pitch", "arm_mount_roll", "arm_mount_pitch"]


@pytest.mark.parametrize("key", ["joint", "stiffness", "damping"])
def test_mount_key_misspelling(tmp_path, capsys, key):
    """A misspelt vibration.mount key is reported with the intended one."""
    mount = {"joint": "q_1", "stiffness": 1e4, key + "x": 1}
    task = short_task(tmp_path, {"mount": mount})
    assert main(["vibration", str(task), "--out", str(tmp_path / "o")]) == 2
    assert f"did you mean '{key}'" in capsys.readouterr().err


def test_compare_folder_stands_for_its_runs(tmp_path):
    """A 'mmplan compare' folder is executed run by run."""
    a = short_task(tmp_path, name="a.yaml", duration=1.0)
    data = yaml.safe_load(a.read_text())
    data["name"], data["generator"]["type"] = "b13", "eq13"
    data["generator"].pop("gamma", None)
    b = tmp_path / "b.yaml"
    b.write_text(yaml.safe_dump(data))
    compared = tmp_path / "cmp"
    assert main(["compare", str(a), str(b), "--out", str(compared), "--quiet",
                 "--no-animation"]) == 0  # fmt: skip
    assert main(["vibration", str(compared), "--out", str(tmp_path / "v"), "--quiet"]) == 0
    runs = json.loads((tmp_path / "v" / "vibration.json").read_text())["runs"]
    assert [r["generator"] for r in runs] == ["eq20", "eq13"]
