"""CLI: `mmplan run` and `mmplan validate` on the paper configs and on bad input."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from mmplan.cli import main

from .conftest import CONFIGS, PAPER_URDF, paper_config_copy

COORDS = ("x_c", "y_c", "theta", "phi_1", "phi_2", "q_1", "q_2")
SUMMARY_KEYS = {
    "status",
    "diverged_at",
    "steps",
    "wall_time_s",
    "us_per_step",
    "real_time_factor",
    "tracking_start_s",
    "tracking_error_max",
    "tracking_error_rms",
    "wheel_speed_mean",
    "wheel_speed_max",
    "manipulability_min",
    "manipulability_max",
    "constraint_residual_max",
    "platform_stopped_at_s",
    "tracking_threshold",
}


def read_csv(path):
    with open(path) as handle:
        rows = list(csv.reader(handle))
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.mark.parametrize("name", ["paper_eq13", "paper_eq20"])
def test_run_paper_configs(tmp_path, name, capsys):
    """`mmplan run` on both paper configs exits 0 and writes its three data files,
    consistent with each other (figures and animation are tested in their own files)."""
    out = tmp_path / "out"
    config = str(CONFIGS / f"{name}.yaml")
    assert main(["run", config, "--out", str(out), "--no-figures", "--no-animation"]) == 0
    header, table = read_csv(out / "trajectory.csv")
    expected = ["t"] + [f"{c}{s}" for c in COORDS for s in ("", "_dot", "_ddot")]
    assert header[: len(expected)] == expected
    assert header[len(expected) :] == [
        "e_1",
        "e_2",
        "d_1",
        "d_2",
        "manipulability",
        "wheel_speed_norm",
        "constraint_residual",
    ]
    assert table.shape == (3001, len(header)) and np.all(np.isfinite(table))
    col = {h: table[:, i] for i, h in enumerate(header)}
    assert np.allclose(col["wheel_speed_norm"], np.hypot(col["phi_1_dot"], col["phi_2_dot"]))
    summary = json.loads((out / "summary.json").read_text())
    assert SUMMARY_KEYS <= set(summary)
    assert summary["status"] == "ok" and summary["steps"] == 3000
    assert summary["manipulability_min"] == pytest.approx(col["manipulability"].min())
    assert summary["constraint_residual_max"] == pytest.approx(col["constraint_residual"].max())
    resolved = yaml.safe_load((out / "config.resolved.yaml").read_text())
    assert resolved["generator"]["type"] == name.split("_")[1]
    assert "tracking_error_max" in capsys.readouterr().out


def test_validate(tmp_path, capsys):
    """`mmplan validate` checks a file without running it or writing anything."""
    assert main(["validate", str(CONFIGS / "paper_eq20.yaml")]) == 0
    assert "valid" in capsys.readouterr().out


def bad_configs(tmp_path):
    good = yaml.safe_load((CONFIGS / "paper_eq20.yaml").read_text())
    good["robot"]["urdf"] = str(PAPER_URDF)

    def variant(mutate):
        data = yaml.safe_load(yaml.safe_dump(good))
        mutate(data)
        return data

    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='b'><link name='a'>")
    return {
        "malformed YAML": ("robot: [\n", "malformed YAML"),
        "unknown key": (variant(lambda d: d["generator"].update(gama=1.0)), "generator.gama"),
        "wrong type": (
            variant(lambda d: d["simulation"].update(duration="x")),
            "simulation.duration",
        ),
        "non-positive gain": (
            variant(lambda d: d["generator"]["gains"].update(Lc=0)),
            "generator.gains.Lc",
        ),
        "non-positive dt": (variant(lambda d: d["simulation"].update(dt=0)), "simulation.dt"),
        "unknown joint": (
            variant(lambda d: d["initial_state"]["q"].update(q_9=0)),
            "valid joints: x_c",
        ),
        "unknown frame": (variant(lambda d: d["task"].update(frame="hand")), "valid frames:"),
        "URDF does not load": (
            variant(lambda d: d["robot"].update(urdf=str(broken))),
            "robot.urdf",
        ),
        "missing URDF": (variant(lambda d: d["robot"].update(urdf="nope.urdf")), "does not exist"),
    }


@pytest.mark.parametrize(
    "case",
    [
        "malformed YAML",
        "unknown key",
        "wrong type",
        "non-positive gain",
        "non-positive dt",
        "unknown joint",
        "unknown frame",
        "URDF does not load",
        "missing URDF",
    ],
)
@pytest.mark.parametrize("command", ["run", "validate"])
def test_bad_input_exits_2_and_writes_nothing(tmp_path, capsys, case, command):
    """Each bad input: exit status 2, a one-line error naming the file and key, no output."""
    data, expected = bad_configs(tmp_path)[case]
    path = tmp_path / "task.yaml"
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    out = tmp_path / "out"
    argv = [command, str(path)] + (["--out", str(out)] if command == "run" else [])
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {path}") and expected in err
    assert "Traceback" not in err
    assert not out.exists()


def test_missing_task_file(tmp_path, capsys):
    """A task file that does not exist: exit 2 and its path in the message."""
    assert main(["run", str(tmp_path / "none.yaml")]) == 2
    assert "none.yaml: task file does not exist" in capsys.readouterr().err


def test_diverged_run_writes_its_files_and_exits_3(tmp_path, capsys):
    """A diverging run: distinct exit status 3, files written up to the divergence, no NaN."""
    config = paper_config_copy(tmp_path, "paper_eq13", duration=10.0, max_speed=5.0)
    out = tmp_path / "out"
    argv = ["run", str(config), "--out", str(out), "--no-figures", "--no-animation"]
    assert main(argv) == 3
    assert "diverged" in capsys.readouterr().err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "diverged" and 0 < summary["diverged_at"] < 10
    header, table = read_csv(out / "trajectory.csv")
    assert np.all(np.isfinite(table)) and table[-1, 0] < summary["diverged_at"]
    assert "NaN" not in (out / "summary.json").read_text()
    assert not list(out.glob(".*.tmp"))


def test_console_script_runs(tmp_path):
    """The installed `python -m mmplan` entry point works in a subprocess."""
    done = subprocess.run(
        [sys.executable, "-m", "mmplan", "validate", str(CONFIGS / "paper_eq13.yaml")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
