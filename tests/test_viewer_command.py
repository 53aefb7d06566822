"""``mmplan view RUN_DIR``: a saved run shows the same animation as the run itself."""

from __future__ import annotations

import numpy as np
import pytest

from mmplan.cli import main
from mmplan.commands.view import saved_view_run
from mmplan.config import dump_resolved, load_task_file
from mmplan.output import write_run
from mmplan.planner import Planner
from mmplan.result import summarize
from mmplan.viewer import ViewRun, build_scene
from mmplan.viewer.html import offline_problems

from .conftest import CONFIGS, PAPER_URDF


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """A 1 s run planned in-process and written as mmplan run writes it."""
    text = (CONFIGS / "paper_eq20.yaml").read_text().replace("duration: 30.0", "duration: 1.0")
    text = text.replace("../robots/", f"{PAPER_URDF.parent}/")
    root = tmp_path_factory.mktemp("view")
    (root / "short.yaml").write_text(text)
    loaded = load_task_file(root / "short.yaml")
    planner = Planner.from_task_file(loaded)
    result = planner.run()
    summary = summarize(result)
    write_run(root / "out", result, summary, dump_resolved(loaded))
    return root / "out", planner, result


def _animation(scene):
    (command,) = [c for c in scene.commands if c["type"] == "set_animation"]
    return command["animations"]


def test_saved_run_animates_like_the_planned_one(saved):
    """The scene of the saved folder has the same keyframes as the scene of the Result."""
    out, planner, result = saved
    direct = build_scene([ViewRun.from_planner("paper_eq20", planner, result)])
    again = build_scene([saved_view_run(out)])
    assert again.runs[0].name == "paper_eq20"
    a, b = _animation(direct), _animation(again)
    assert [x["path"] for x in a] == [x["path"] for x in b]
    for clip_a, clip_b in zip(a, b, strict=True):
        for track_a, track_b in zip(
            clip_a["clip"]["tracks"], clip_b["clip"]["tracks"], strict=True
        ):
            values_a = np.array([k["value"] for k in track_a["keys"]])
            values_b = np.array([k["value"] for k in track_b["keys"]])
            np.testing.assert_allclose(values_b, values_a, rtol=0, atol=1e-12)


def test_view_html_writes_offline_page(saved, tmp_path, capsys):
    """``mmplan view DIR --html FILE`` writes a self-contained page and exits 0."""
    out, _, result = saved
    page = tmp_path / "saved.html"
    assert main(["view", str(out), "--html", str(page), "--view-fps", "0"]) == 0
    assert f"({len(result.t)} frames)" in capsys.readouterr().out
    assert offline_problems(page.read_text()) == []


def test_view_of_missing_folder_is_an_input_error(tmp_path, capsys):
    """A folder that is not a run folder is exit status 2 with the folder named."""
    assert main(["view", str(tmp_path / "nope")]) == 2
    assert "no such run folder" in capsys.readouterr().err
