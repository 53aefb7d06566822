"""Stored verdicts of `mmplan validate` (mmplan.verdicts): a file validated before and
unchanged in everything it depends on is answered from the store, and anything that
changed (a byte of the URDF even with its size and time kept, a file appearing where a
path was looked up) validates it again; errors are never stored."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

from .conftest import PAPER_URDF, ROOT, paper_config_copy

MARK = "replayed from the store\n"


def validate(tmp_path: Path, *argv: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "XDG_CACHE_HOME": str(tmp_path / "c")}
    return subprocess.run(
        [sys.executable, "-m", "mmplan.cli", "validate", *argv],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )


def entries(tmp_path: Path) -> list[Path]:
    return sorted((tmp_path / "c" / "mmplan" / "validate").glob("*.json"))


def mark_stored(tmp_path: Path) -> None:
    """Replace the stored output by :data:`MARK`, to tell a replay from a validation."""
    (entry,) = entries(tmp_path)
    data = json.loads(entry.read_text())
    data["output"] = [["stdout", MARK]]
    entry.write_text(json.dumps(data))


def test_a_second_validate_replays_the_first(tmp_path):
    config = paper_config_copy(tmp_path)
    first = validate(tmp_path, str(config))
    assert first.returncode == 0, first.stderr
    second = validate(tmp_path, str(config))
    assert (second.returncode, second.stdout, second.stderr) == (0, first.stdout, first.stderr)
    mark_stored(tmp_path)
    assert validate(tmp_path, str(config)).stdout == MARK


def test_a_changed_urdf_byte_is_seen_with_its_size_and_time_kept(tmp_path):
    urdf = tmp_path / "robot.urdf"
    shutil.copy(PAPER_URDF, urdf)
    config = paper_config_copy(tmp_path)
    config.write_text(config.read_text().replace(str(PAPER_URDF), str(urdf)))
    assert validate(tmp_path, str(config)).returncode == 0
    mark_stored(tmp_path)
    before = urdf.stat()
    text = urdf.read_text()
    assert 'name="q_1"' in text
    urdf.write_text(text.replace('name="q_1"', 'name="q_9"'))  # same size
    os.utime(urdf, ns=(before.st_atime_ns, before.st_mtime_ns))
    done = validate(tmp_path, str(config))
    assert done.returncode == 2 and MARK not in done.stdout, done.stdout + done.stderr
    assert "q_1" in done.stderr


def test_a_file_appearing_where_a_path_was_looked_up_is_seen(tmp_path):
    """`urdf: unicycle_scara` with no such file beside the task file is the packaged
    robot; a file of that name put there later is what the task file means then."""
    config = paper_config_copy(tmp_path)
    config.write_text(config.read_text().replace(str(PAPER_URDF), "unicycle_scara"))
    assert validate(tmp_path, str(config)).returncode == 0
    mark_stored(tmp_path)
    (tmp_path / "unicycle_scara").write_text("<robot name='broken'>")
    done = validate(tmp_path, str(config))
    assert done.returncode == 2 and MARK not in done.stdout, done.stdout + done.stderr


def test_errors_and_no_cache_store_nothing(tmp_path):
    config = paper_config_copy(tmp_path)
    broken = tmp_path / "broken.yaml"
    broken.write_text(config.read_text().replace("gamma: 1.0", "gamma: -1.0"))
    for _ in range(2):
        done = validate(tmp_path, str(broken))
        assert done.returncode == 2 and "generator.gamma" in done.stderr, done.stderr
    assert entries(tmp_path) == []
    assert validate(tmp_path, "--no-cache", str(config)).returncode == 0
    assert entries(tmp_path) == []


def test_other_code_or_environment_validates_again(tmp_path):
    """An entry is named by the environment, and holds the modules that ran: a module
    file of another size or time (an upgraded library) is a miss."""
    config = paper_config_copy(tmp_path)
    assert validate(tmp_path, str(config)).returncode == 0
    mark_stored(tmp_path)
    (entry,) = entries(tmp_path)
    data = json.loads(entry.read_text())
    data["modules"][0][2] += 1
    entry.write_text(json.dumps(data))
    assert validate(tmp_path, str(config)).stdout != MARK
    mark_stored(tmp_path)  # the entry the validation stored again
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "XDG_CACHE_HOME": str(tmp_path / "c")}
    env["ROS_PACKAGE_PATH"] = str(tmp_path)
    done = subprocess.run(
        [sys.executable, "-m", "mmplan.cli", "validate", str(config)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert done.returncode == 0 and done.stdout != MARK
