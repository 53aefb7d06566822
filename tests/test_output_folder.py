"""Output folders all-or-nothing (output.output_folder), run names that cannot escape or
clash, and report.html links that can only be relative file links."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from mmplan.cli import main
from mmplan.exceptions import OutputError
from mmplan.output import output_folder
from mmplan.report import file_link

from .conftest import ROOT, paper_config_copy


def siblings(target):
    return sorted(p.name for p in target.parent.iterdir() if p.name != target.name)


def test_folder_appears_whole_and_replaces_the_old_one(tmp_path):
    """Inside the block the target is untouched; afterwards it holds exactly the new
    files (old ones gone), and no temporary or lock is left."""
    target = tmp_path / "out"
    target.mkdir()
    (target / "summary.json").write_text("{}")
    (target / "animation.html").write_text("old")
    with output_folder(target) as folder:
        (folder / "summary.json").write_text('{"new": 1}')
        assert (target / "animation.html").read_text() == "old"
        assert folder.parent == target.parent and folder.name.startswith(".out.tmp-")
    assert sorted(p.name for p in target.iterdir()) == ["summary.json"]
    assert (target / "summary.json").read_text() == '{"new": 1}'
    assert siblings(target) == []


def test_exception_leaves_the_old_folder(tmp_path):
    """An error (or Ctrl-C) in the block deletes the temporary folder; the target is as it
    was."""
    target = tmp_path / "out"
    target.mkdir()
    (target / "summary.json").write_text("old")
    for error in (OutputError("disk full"), KeyboardInterrupt()):
        with pytest.raises(type(error)):
            with output_folder(target) as folder:
                (folder / "summary.json").write_text("new")
                raise error
        assert (target / "summary.json").read_text() == "old"
        assert siblings(target) == []


def test_foreign_folder_is_never_replaced(tmp_path):
    """A folder mmplan did not write (no summary.json / compare.json) is refused before
    anything is built: `--out ~` cannot delete a home folder."""
    target = tmp_path / "home"
    target.mkdir()
    (target / "thesis.tex").write_text("years of work")
    with pytest.raises(OutputError, match="not an mmplan output folder"):
        with output_folder(target):
            raise AssertionError("not reached")
    assert (target / "thesis.tex").read_text() == "years of work" and siblings(target) == []


def test_second_writer_is_refused(tmp_path):
    """While one output_folder holds the lock, a second on the same target fails at once
    naming the holder's pid."""
    target = tmp_path / "out"
    with output_folder(target):
        with pytest.raises(OutputError, match=f"another mmplan \\(pid {os.getpid()}\\)"):
            with output_folder(target):
                raise AssertionError("not reached")
    assert target.is_dir()


def test_stale_temporaries_of_dead_processes_are_removed(tmp_path):
    """A `.out.tmp-<pid>-*` left by a killed process (pid gone) is deleted by the next
    run; an `.out.old-*` with no `out` (killed between the renames) is put back first."""
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True,
        text=True,
        check=True,
    )
    pid = int(dead.stdout)
    stale = tmp_path / f".out.tmp-{pid}-00ff"
    stale.mkdir()
    old = tmp_path / f".out.old-{pid}-00ff"  # killed between its two renames
    old.mkdir()
    (old / "summary.json").write_text("previous")
    with output_folder(tmp_path / "out") as folder:
        assert (tmp_path / "out" / "summary.json").read_text() == "previous"  # put back
        (folder / "summary.json").write_text("new")
    assert not stale.exists() and siblings(tmp_path / "out") == []
    assert (tmp_path / "out" / "summary.json").read_text() == "new"


def test_run_into_a_foreign_folder_is_exit_2(tmp_path, capsys):
    """`mmplan run --out DIR` on a folder holding other files: exit 2 before planning."""
    (tmp_path / "notes.txt").write_text("mine")
    config = paper_config_copy(tmp_path, duration=0.5)
    assert main(["run", str(config), "--out", str(tmp_path), "--quiet"]) == 2
    assert "not an mmplan output folder" in capsys.readouterr().err
    assert (tmp_path / "notes.txt").read_text() == "mine"


def test_file_stem_that_is_no_name(tmp_path, monkeypatch, capsys):
    """A task file `...yaml` without `name:` would write into out/.. (the current
    folder): exit 2 asking for name:, nothing written."""
    config = paper_config_copy(tmp_path, duration=0.5)
    data = config.read_text().replace("name: paper_eq20\n", "")
    assert "name:" not in data
    dots = tmp_path / "...yaml"
    dots.write_text(data)
    monkeypatch.chdir(tmp_path)
    before = sorted(os.listdir(tmp_path))
    assert main(["run", str(dots), "--no-figures", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "key 'name'" in err and "'..'" in err
    assert sorted(os.listdir(tmp_path)) == before


@pytest.mark.parametrize("name", ["report.html", "compare.json", "figures"])
def test_compare_run_names_clashing_with_its_own_files(tmp_path, capsys, name):
    """Run names report.html, compare.json, figures: exit 2 before any run is planned."""
    config = paper_config_copy(tmp_path, duration=0.5)
    config.write_text(config.read_text().replace("name: paper_eq20", f"name: {name}"))
    other = paper_config_copy(tmp_path, duration=0.5)
    out = tmp_path / "cmp"
    assert main(["compare", str(config), str(other), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert f"run name '{name}'" in err and not out.exists()


@pytest.mark.parametrize(
    "directory,href",
    [
        ("javascript:alert(1)", "./javascript%3Aalert%281%29/trajectory.csv"),
        ("runs/eq20", "./runs/eq20/trajectory.csv"),
        ("/etc", None),
        ("../elsewhere", None),
        (
            "data:text/html,<script>alert(1)</script>",
            "./data%3Atext/html%2C%3Cscript%3Ealert%281%29%3C/script%3E/trajectory.csv",
        ),
    ],
)
def test_report_links_are_relative_files_only(directory, href):
    """A run folder named javascript:... becomes a percent-encoded ./ file link; absolute
    or climbing paths are not linked at all."""
    html = file_link(directory, "trajectory.csv")
    if href is None:
        assert "<a" not in html
    else:
        assert html.startswith(f'<a href="{href}">')
    assert "<script>" not in html
    assert 'href="javascript:' not in html and 'href="data:' not in html


def test_plot_of_a_sent_folder(tmp_path, capsys):
    """`mmplan plot` of a comparison someone sent: a run folder named javascript:alert(1)
    gives no live script link; a compare.json entry outside the folder is exit 2."""
    folder = tmp_path / "sent"
    config = paper_config_copy(tmp_path, duration=0.5)
    run = folder / "javascript:alert(1)"
    assert main(["run", str(config), "--out", str(run), "--no-figures", "--quiet"]) == 0
    manifest = {"runs": [{"label": "x", "dir": "javascript:alert(1)"}], "stage_start": None}
    (folder / "compare.json").write_text(json.dumps(manifest))
    assert main(["plot", str(folder), "--quiet"]) == 0
    html = (folder / "report.html").read_text()
    assert 'href="javascript:' not in html
    assert 'href="./javascript%3Aalert%281%29/trajectory.csv"' in html
    manifest["runs"][0]["dir"] = str(ROOT)
    (folder / "compare.json").write_text(json.dumps(manifest))
    assert main(["plot", str(folder), "--quiet"]) == 2
    assert "not a relative path inside" in capsys.readouterr().err


def test_current_folder_is_never_replaced(tmp_path, monkeypatch):
    """`--out .` (an empty current folder) is refused: it is never renamed away."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(OutputError, match="current folder"):
        with output_folder(tmp_path):
            raise AssertionError("not reached")
    assert tmp_path.is_dir() and list(tmp_path.iterdir()) == []
