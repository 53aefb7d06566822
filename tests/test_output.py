"""Output files: atomic writes with normal permissions, CSV round trip, no NaN written."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import numpy as np
import pytest

from mmplan.output import write_atomic
from mmplan.planner import Planner
from mmplan.run_folder import read_trajectory, trajectory_csv

from .conftest import CONFIGS


@pytest.fixture(scope="module")
def short_result():
    planner = Planner.from_yaml(CONFIGS / "paper_eq20.yaml")
    planner.duration = 0.5
    return planner.run()


def test_atomic_write_permissions(tmp_path):
    """Files get 0666 less the umask (not mkstemp's 0600) and no temporary file remains."""
    old = os.umask(0o022)
    try:
        write_atomic(tmp_path / "a.txt", "text")
        write_atomic(tmp_path / "b.bin", b"\x00\x01")
    finally:
        os.umask(old)
    for name in ("a.txt", "b.bin"):
        assert stat.S_IMODE(os.stat(tmp_path / name).st_mode) == 0o644
    assert (tmp_path / "a.txt").read_text() == "text"
    assert (tmp_path / "b.bin").read_bytes() == b"\x00\x01"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.bin"]


def test_csv_round_trip(tmp_path, short_result):
    """trajectory.csv holds full double precision: reading it back gives the arrays."""
    path = tmp_path / "trajectory.csv"
    write_atomic(path, trajectory_csv(short_result))
    header, table = read_trajectory(path)
    names, expected = short_result.columns()
    assert header == names
    assert np.array_equal(table, expected)


def test_non_finite_values_are_refused(short_result):
    """A table with a NaN is never turned into CSV text."""
    short_result.q[3, 2] = np.nan
    try:
        with pytest.raises(ValueError, match="non-finite"):
            trajectory_csv(short_result)
    finally:
        short_result.q[3, 2] = 0.0


@pytest.mark.parametrize("case", ["folder in the way", "parent is a file", "no such place"])
def test_unwritable_paths_raise_output_error(tmp_path, case):
    """A path that cannot be written raises OutputError naming it (the CLI's exit 2),
    not a raw OSError."""
    from mmplan.exceptions import OutputError

    (tmp_path / "afile").write_text("x")
    (tmp_path / "adir").mkdir()
    path = {
        "folder in the way": tmp_path / "adir",
        "parent is a file": tmp_path / "afile" / "x.html",
        "no such place": Path("/proc/mmplan-test/x.csv"),
    }[case]
    with pytest.raises(OutputError, match=f"{path}: cannot write"):
        write_atomic(path, "text")


def test_cli_reports_unwritable_html(tmp_path, capsys):
    """`mmplan view RUN --html FOLDER` is a one-line error with exit 2, no traceback."""
    from mmplan.cli import main

    from .conftest import paper_config_copy

    run = tmp_path / "run"
    config = paper_config_copy(tmp_path, duration=0.5)
    assert main(["run", str(config), "--out", str(run), "--no-figures", "--quiet"]) == 0
    (tmp_path / "adir").mkdir()
    assert main(["view", str(run), "--html", str(tmp_path / "adir")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "cannot write" in err and "Traceback" not in err
