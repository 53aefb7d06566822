"""All-or-nothing output of `mmplan vibration`, `export`, `example` and `plot`: a real
SIGTERM to a real `mmplan vibration`, failures and stop signals injected midway through
the others; an older output stays byte-identical, nothing half-written or temporary is
left, exit 128 + N with one line and no traceback, a second writer is refused."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from mmplan.cli import Stopped, main
from mmplan.output import FolderLock

from .conftest import paper_config_copy
from .test_faults import finish, start, temporaries, wait_for


def tree(folder: Path) -> dict[str, bytes]:
    """``{relative path: bytes}`` of every file under ``folder``."""
    return {
        str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


def dead_pid() -> int:
    """The id of a process that has ended."""
    done = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True,
        text=True,
        check=True,
    )
    return int(done.stdout)


def stop_after(count: int, signum: int = signal.SIGTERM):
    """A wrapper making the ``count``-th call of a function raise :class:`Stopped`
    (what mmplan.cli's handler raises on ``signum``) after the earlier ones ran."""
    calls = {"n": 0}

    def wrap(function):
        def wrapped(*args, **kwargs):
            calls["n"] += 1
            if calls["n"] >= count:
                raise Stopped(signum)
            return function(*args, **kwargs)

        return wrapped

    return wrap


def check_stopped(code: int, stderr: str, signum: int = signal.SIGTERM) -> None:
    assert code == 128 + signum, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and "nothing half-written" in lines[0], stderr
    assert "Traceback" not in stderr


# ------------------------------------------------------------------ vibration
def sigterm_while_building(process: subprocess.Popen, out: Path, what: str) -> tuple[int, str]:
    """Send SIGTERM to ``process`` once its hidden folder beside ``out`` exists; its exit
    status and stderr (the process is killed if it outlives the wait)."""
    try:
        wait_for(lambda: any(".tmp-" in n for n in temporaries(out)), what=what)
        process.send_signal(signal.SIGTERM)
        code, _, stderr = finish(process)
    finally:
        if process.poll() is None:
            process.kill()
    return code, stderr


@pytest.fixture(scope="module")
def old_vibration(tmp_path_factory):
    """A complete `mmplan vibration` output of a 0.5 s plan."""
    folder = tmp_path_factory.mktemp("vibration")
    config = paper_config_copy(folder, duration=0.5)
    out = folder / "v"
    assert main(["vibration", str(config), "--out", str(out), "--quiet"]) == 0
    assert (out / "vibration.json").is_file()
    return out


def test_vibration_sigterm_leaves_the_older_output(tmp_path, old_vibration):
    """A real SIGTERM to a real `mmplan vibration` while it plans: exit 143, one line, the
    older output in --out byte-identical, no temporary folder or lock left."""
    out = tmp_path / "v"
    shutil.copytree(old_vibration, out)
    before = tree(out)
    config = paper_config_copy(tmp_path, duration=300.0)
    process = start("vibration", str(config), "--out", str(out), "--quiet")
    code, stderr = sigterm_while_building(process, out, "the output folder")
    check_stopped(code, stderr)
    assert tree(out) == before and temporaries(out) == []


def test_vibration_output_is_replaced_whole_and_locked(tmp_path, old_vibration):
    """A second vibration into an older output replaces it whole (vibration.json marks it
    as mmplan's); a failure midway (here while writing the figures) leaves the older one;
    another mmplan holding the lock is refused at once (exit 2); an --out that holds an
    input is refused."""
    out = tmp_path / "v"
    shutil.copytree(old_vibration, out)
    (out / "stale.txt").write_text("from an older version")
    before = tree(out)
    config = paper_config_copy(tmp_path, duration=0.3)
    import mmplan.figures.export as export

    real_render = export.render
    export.render = stop_after(2, signal.SIGINT)(real_render)
    try:
        assert main(["vibration", str(config), "--out", str(out), "--quiet"]) == 130
    finally:
        export.render = real_render
    assert tree(out) == before and temporaries(out) == []
    lock = FolderLock(out).acquire()
    try:
        assert main(["vibration", str(config), "--out", str(out), "--quiet"]) == 2
    finally:
        lock.release()
    assert tree(out) == before
    assert main(["vibration", str(config), "--out", str(out), "--quiet"]) == 0
    assert not (out / "stale.txt").exists() and (out / "vibration.json").is_file()
    inside = out / "task.yaml"
    shutil.copy(config, inside)
    after = tree(out)
    assert main(["vibration", str(inside), "--out", str(out), "--quiet"]) == 2
    assert tree(out) == after


# ------------------------------------------------------------------ export
@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("export")
    out = folder / "run"
    config = paper_config_copy(folder, duration=0.3)
    assert main(["run", str(config), "--out", str(out), "--quiet", "--no-figures"]) == 0
    return out


def test_export_bag_stopped_midway_leaves_nothing(run_dir, tmp_path, capsys, monkeypatch):
    """SIGTERM (the Stopped it raises) while the bag is being written: exit 143, no bag
    folder, no temporary; a stale temporary bag of a killed export is removed by the
    next export, which completes."""
    import mmplan.export.rosbag2 as rosbag2

    bag = tmp_path / "plan.bag"
    real_write = rosbag2._write

    def write_then_stop(path, *args):
        real_write(path, *args)
        assert (path / "metadata.yaml").is_file()  # a whole bag existed, not yet in place
        raise Stopped(signal.SIGTERM)

    monkeypatch.setattr(rosbag2, "_write", write_then_stop)
    code = main(["export", str(run_dir), "-o", str(bag), "--quiet"])
    check_stopped(code, capsys.readouterr().err)
    assert not bag.exists() and temporaries(bag) == []
    monkeypatch.setattr(rosbag2, "_write", real_write)
    stale = tmp_path / f".plan.bag.tmp-{dead_pid()}-00ff"
    stale.mkdir()
    (stale / "metadata.yaml").write_text("half")
    assert main(["export", str(run_dir), "-o", str(bag), "--quiet"]) == 0
    assert sorted(p.name for p in bag.iterdir()) == ["metadata.yaml", "plan.bag.mcap"]
    assert temporaries(bag) == []


def test_export_csv_is_locked_and_cleans_stale_temporaries(run_dir, tmp_path, capsys):
    """The CSV export: a stop while writing leaves the older CSV byte-identical and no
    temporary; a killed export's temporary file is removed; while another mmplan writes
    the same file a second export fails at once (exit 2) naming it."""
    import mmplan.output as output

    csv = tmp_path / "plan.csv"
    assert main(["export", str(run_dir), "--format", "csv", "-o", str(csv), "--quiet"]) == 0
    before = csv.read_bytes()
    real_replace = output.os.replace
    output.os.replace = stop_after(1)(real_replace)
    try:
        code = main(["export", str(run_dir), "--format", "csv", "--rate", "50", "-o", str(csv)])
    finally:
        output.os.replace = real_replace
    check_stopped(code, capsys.readouterr().err)
    assert csv.read_bytes() == before and temporaries(csv) == []
    stale = tmp_path / f".plan.csv.tmp-{dead_pid()}-abc_12.tmp"
    stale.write_text("half a csv")
    lock = FolderLock(csv).acquire()
    try:
        assert main(["export", str(run_dir), "--format", "csv", "-o", str(csv)]) == 2
        assert "being written by another mmplan" in capsys.readouterr().err
    finally:
        lock.release()
    assert stale.exists() and csv.read_bytes() == before
    assert main(["export", str(run_dir), "--format", "csv", "-o", str(csv), "--quiet"]) == 0
    assert temporaries(csv) == []


# ------------------------------------------------------------------ example
def test_example_stopped_midway_writes_no_half_folder(tmp_path, capsys, monkeypatch):
    """A stop after two of the example's files were written: exit 143 and no folder at
    all (not half of one); an empty folder is filled whole; a non-empty one is refused."""
    import mmplan.commands.example as example

    out = tmp_path / "paper"
    monkeypatch.setattr(example, "write_atomic", stop_after(3)(example.write_atomic))
    code = main(["example", "paper", "--out", str(out), "--quiet"])
    check_stopped(code, capsys.readouterr().err)
    assert not out.exists() and temporaries(out) == []
    monkeypatch.undo()
    out.mkdir()
    assert main(["example", "paper", "--out", str(out), "--quiet"]) == 0
    assert (out / "README.md").is_file() and temporaries(out) == []
    other = tmp_path / "mine"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    assert main(["example", "paper", "--out", str(other), "--quiet"]) == 2
    assert "not empty" in capsys.readouterr().err
    assert [p.name for p in other.iterdir()] == ["notes.txt"]


# ------------------------------------------------------------------ plot
@pytest.fixture(scope="module")
def comparison(tmp_path_factory):
    """A `mmplan compare` folder of two 0.5 s runs, with its figures and report."""
    folder = tmp_path_factory.mktemp("plot")
    configs = [
        paper_config_copy(folder, "paper_eq13", duration=0.5),
        paper_config_copy(folder, "paper_eq20", duration=0.5),
    ]
    out = folder / "cmp"
    assert main(["compare", *map(str, configs), "--out", str(out), "--quiet"]) == 0
    return out


def test_plot_redraw_in_place_is_all_or_nothing(comparison, tmp_path, capsys, monkeypatch):
    """`mmplan plot DIR` on a comparison stopped after its first figure file: exit 143,
    every file of DIR (figures, report, runs) byte-identical. Completed, it swaps in new
    figures and report whole and keeps every run file's bytes."""
    import mmplan.figures.export as export

    out = tmp_path / "cmp"
    shutil.copytree(comparison, out)
    (out / "figures" / "wheel_speed.png").write_bytes(b"an older figure")
    (out / "report.html").write_text("an older report")
    before = tree(out)
    monkeypatch.setattr(export, "write_atomic", stop_after(2)(export.write_atomic))
    code = main(["plot", str(out), "--quiet", "--stage-start", "0.1"])
    check_stopped(code, capsys.readouterr().err)
    assert tree(out) == before and temporaries(out) == []
    monkeypatch.undo()
    assert main(["plot", str(out), "--quiet"]) == 0
    after = tree(out)
    assert after.keys() == before.keys()
    changed = {k for k in after if after[k] != before[k]}
    assert "report.html" in changed and "figures/wheel_speed.png" in changed
    assert all(k.startswith("figures/") or k == "report.html" for k in changed)
    assert temporaries(out) == []


def test_plot_run_folder_and_out_are_all_or_nothing(comparison, tmp_path, capsys, monkeypatch):
    """A run folder's redraw stopped midway leaves its figures/ byte-identical; `--out`
    is refused when it holds other files than plot's own (exit 2, untouched)."""
    import mmplan.figures.export as export

    run = tmp_path / "run"
    shutil.copytree(comparison / "paper_eq20", run)
    (run / "figures").mkdir()
    (run / "figures" / "wheel_speed.png").write_bytes(b"an older figure")
    before = tree(run)
    monkeypatch.setattr(export, "write_atomic", stop_after(2)(export.write_atomic))
    code = main(["plot", str(run), "--quiet"])
    check_stopped(code, capsys.readouterr().err)
    assert tree(run) == before and temporaries(run / "figures") == []
    monkeypatch.undo()
    assert main(["plot", str(run), "--quiet"]) == 0
    assert (run / "figures" / "wheel_speed.png").read_bytes() != b"an older figure"
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("mine")
    assert main(["plot", str(comparison), "--out", str(mine), "--quiet"]) == 2
    assert "holds other files" in capsys.readouterr().err
    assert tree(mine) == {"notes.txt": b"mine"}
    assert main(["plot", str(comparison), "--out", str(tmp_path / "redrawn"), "--quiet"]) == 0
    assert main(["plot", str(comparison), "--out", str(tmp_path / "redrawn"), "--quiet"]) == 0
    assert sorted(os.listdir(tmp_path / "redrawn")) == ["figures", "report.html"]


def test_real_sigterm_to_plot_leaves_the_comparison(comparison, tmp_path):
    """A real SIGTERM to a real `mmplan plot DIR` while it draws (its temporary folder
    exists, the figures are being rendered): exit 143, one line, DIR byte-identical."""
    out = tmp_path / "cmp"
    shutil.copytree(comparison, out)
    before = tree(out)
    process = start("plot", str(out), "--quiet")
    code, stderr = sigterm_while_building(process, out, "the redraw folder")
    check_stopped(code, stderr)
    assert tree(out) == before and temporaries(out) == []


def test_out_holding_the_task_file_is_refused(tmp_path, capsys):
    """`mmplan run out/x/task.yaml --out out/x` on an older run folder: exit 2 before
    planning (replacing the folder whole would delete the task file), nothing changed."""
    out = tmp_path / "out"
    config = paper_config_copy(tmp_path, duration=0.2)
    assert main(["run", str(config), "--out", str(out), "--quiet", "--no-figures"]) == 0
    inside = out / "task.yaml"
    shutil.copy(config, inside)
    before = tree(out)
    assert main(["run", str(inside), "--out", str(out), "--quiet", "--no-figures"]) == 2
    assert "holds the input" in capsys.readouterr().err
    assert tree(out) == before and temporaries(out) == []
