"""What a run with collision avoidance shows: summary.json ``collision``, the summary
line, ``collision.csv`` read back, the clearance figure, the report rows and the
obstacles in the viewer's scene (on a :class:`CollisionRecord` built here)."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from mmplan.collision.config import parse_obstacles
from mmplan.collision.record import CollisionRecord
from mmplan.collision.summary import collision_rows, collision_summary
from mmplan.commands.common import collision_line, print_summary
from mmplan.result import summarize
from mmplan.series import RunSeries

from .conftest import CONFIGS, PAPER_URDF

NAN = np.nan
PAIRS = ("link3 -- base_link", "table -- link3", "post -- link2", "bar -- link1")


def record(n: int = 5) -> CollisionRecord:
    """Four pairs over ``n`` samples (0.1 s apart): ``table -- link3`` closest (12 mm at
    t = 0.2 s), ``bar -- link1`` never within the detection distance."""
    d = np.full((n, len(PAIRS)), NAN)
    d[:, 0] = np.linspace(0.14, 0.05, n)
    d[1:4, 1] = [0.03, 0.012, 0.02]
    d[3:, 2] = 0.1
    return CollisionRecord(
        pairs=PAIRS,
        distances=d,
        active=np.array([1, 2, 3, 3, 2][:n]),
        binding=np.array([0, 1, 1, 0, 0][:n]),
        events=[
            {
                "t": np.float64(0.2),
                "kind": "task_relaxed",
                "pair": PAIRS[1],
                "detail": {"slack": 1e-3},
            }
        ],
        security_distance=0.02,
        self_security_distance=0.01,
        detection_distance=0.15,
    )


def test_summary_entry_names_the_closest_pair_and_the_times():
    """min distance with its pair and time, pairs checked, row times (dt per sample),
    events as plain JSON; off is ``{"enabled": false}``."""
    t = 0.1 * np.arange(5)
    entry = collision_summary(record(), t, 0.1)
    assert entry["min_distance"] == {"pair": "table -- link3", "distance": 0.012, "t": 0.2}
    assert [c["pair"] for c in entry["closest"]] == [PAIRS[1], PAIRS[0], PAIRS[2]]
    assert entry["pairs_checked"] == 4 and entry["pairs"] == list(PAIRS)
    assert entry["active_time_s"] == pytest.approx(0.5)
    assert entry["binding_time_s"] == pytest.approx(0.2)
    assert entry["event_counts"] == {"entering_too_fast": 0, "task_relaxed": 1}
    assert entry["events"][0]["t"] == 0.2 and type(entry["events"][0]["t"]) is float
    json.dumps(entry, allow_nan=False)
    assert collision_summary(None, t, 0.1) == {"enabled": False}
    rows = collision_rows({"collision": entry})
    assert rows["collision_min_distance"] == 0.012 and rows["collision_events"] == 1
    assert set(collision_rows({}).values()) == {None}


def test_link_pairs_with_several_shape_pairs_count_once_at_their_smallest_distance():
    """Two shape pairs of one link pair: one column, the smaller distance (nan only where
    both are), in the summary, the series and the CSV."""
    from mmplan.collision.summary import by_label

    pairs = ("a -- b", "a -- c", "a -- b #2")
    d = np.array([[0.1, NAN, 0.05], [NAN, 0.2, NAN], [0.03, NAN, 0.04]])
    labels, merged = by_label(pairs, d)
    assert labels == ("a -- b", "a -- c")
    np.testing.assert_array_equal(merged, [[0.05, NAN], [NAN, 0.2], [0.03, NAN]])
    rec = CollisionRecord(pairs, d, np.ones(3, int), np.zeros(3, int))
    entry = collision_summary(rec, 0.1 * np.arange(3), 0.1)
    assert (entry["pairs_checked"], entry["shape_pairs"]) == (2, 3)
    assert entry["min_distance"] == {"pair": "a -- b", "distance": 0.03, "t": 0.2}


def test_summary_line_is_printed_only_with_collision_on(capsys):
    entry = collision_summary(record(), 0.1 * np.arange(5), 0.1)
    line = collision_line(entry)
    assert line.startswith("min distance 12 mm (table -- link3 at 0.2 s); 4 pairs checked")
    assert "binding 0.2 s" in line and "1 task relaxed" in line
    assert collision_line({"enabled": False}) == "off"
    print_summary({"collision": entry})
    assert "  collision  " in capsys.readouterr().out.replace(" " * 30, " ")
    print_summary({"collision": {"enabled": False}})
    assert "collision" not in capsys.readouterr().out


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """A 0.5 s paper run given a collision record, written as a run folder."""
    from mmplan.config import dump_resolved, load_task_file
    from mmplan.planner import Planner
    from mmplan.run_folder import run_files, write_run

    text = (CONFIGS / "paper_eq20.yaml").read_text().replace("duration: 30.0", "duration: 0.5")
    folder = tmp_path_factory.mktemp("collision_run")
    config = folder / "short.yaml"
    config.write_text(text.replace("../robots/", f"{PAPER_URDF.parent}/"))
    loaded = load_task_file(config)
    result = Planner.from_task_file(loaded).run()
    n = len(result.t)
    rec = record()  # its 5 samples, then nothing within the detection distance
    d = np.full((n, len(PAIRS)), NAN)
    d[:5] = rec.distances
    active = np.zeros(n, int)
    active[:5] = rec.active
    binding = np.zeros(n, int)
    binding[:5] = rec.binding
    result.collision = dataclasses.replace(rec, distances=d, active=active, binding=binding)
    summary = summarize(result)
    out = folder / "run"
    write_run(out, result, summary, dump_resolved(loaded))
    assert set(run_files(result, summary, "", stream=False)) >= {"collision.csv"}
    return out, result, summary, loaded


def test_collision_csv_is_written_and_read_back(saved):
    """collision.csv holds t and the pairs that came within the detection distance
    (empty fields beyond it); load_run_dir puts them in the series, nan where empty."""
    from mmplan.run_folder import COLLISION, load_run_dir

    out, result, summary, _ = saved
    text = (out / COLLISION).read_text().splitlines()
    assert text[0] == "t,link3 -- base_link,table -- link3,post -- link2"
    assert text[1].endswith(",,")  # only link3 -- base_link within it at t = 0
    series = load_run_dir(out).series
    assert series.clearance_pairs == PAIRS[:3]
    np.testing.assert_array_equal(series.clearance, result.collision.distances[:, :3])
    assert series.security_distances == (0.02, 0.01)
    assert summary["collision"]["min_distance"]["pair"] == "table -- link3"


def test_collision_csv_from_another_run_is_refused(saved, tmp_path):
    import shutil

    from mmplan.exceptions import RunFileError
    from mmplan.run_folder import COLLISION, load_run_dir

    out = tmp_path / "copy"
    shutil.copytree(saved[0], out)
    lines = (out / COLLISION).read_text().splitlines()
    (out / COLLISION).write_text("\n".join(lines[:-2]) + "\n")
    with pytest.raises(RunFileError, match="not the run of trajectory.csv"):
        load_run_dir(out)


def test_clearance_figure_draws_the_closest_pairs_in_mm_and_the_security_distances(saved):
    """figures/clearance: the pairs that came closest (in mm, gaps beyond the detection
    distance), the d_s lines; drawn by write_run_figures and by mmplan plot."""
    from mmplan.cli import main
    from mmplan.comparison import stage_window
    from mmplan.figures import CLEARANCE_FIGURE, build_figures, write_run_figures

    out, result, summary, loaded = saved
    series = RunSeries.from_result(result, summary, loaded.config)
    figure = build_figures([series], stage_window([series]))[CLEARANCE_FIGURE]
    lines = {line.get_gid(): line for ax in figure.axes for line in ax.get_lines()}
    label = series.label
    drawn = [g for g in lines if g and g.startswith(f"{label}/clearance/")]
    assert drawn == [f"{label}/clearance/{p}" for p in (PAIRS[1], PAIRS[0], PAIRS[2])]
    np.testing.assert_array_equal(
        lines[f"{label}/clearance/{PAIRS[1]}"].get_ydata(), 1e3 * result.collision.distances[:, 1]
    )
    assert lines[f"{label}/d_s/obstacle"].get_ydata()[0] == pytest.approx(20.0)
    assert lines[f"{label}/d_s/self"].get_ydata()[0] == pytest.approx(10.0)
    paths = write_run_figures(out, result, summary, loaded.config)
    assert out / "figures" / "clearance.png" in paths
    assert main(["plot", str(out), "--out", str(out / "redrawn")]) == 0
    assert (out / "redrawn" / "clearance.png").is_file()
    no_collision = dataclasses.replace(series, clearance=None, clearance_pairs=())
    assert CLEARANCE_FIGURE not in build_figures([no_collision], stage_window([no_collision]))


def test_report_shows_the_collision_rows_and_the_clearance_figure(saved, tmp_path):
    from mmplan.comparison_folder import render_comparison
    from mmplan.report import ReportRun

    out, result, summary, loaded = saved
    series = RunSeries.from_result(result, summary, loaded.config)
    paths = render_comparison(tmp_path, [ReportRun(series, summary, "", "run")])
    html = paths["report"].read_text()
    assert 'class="collision-metrics"' in html and 'id="fig-clearance"' in html
    assert 'data-key="collision_min_distance" data-value="0.012"' in html
    assert 'data-key="collision_min_pair" data-value="table -- link3"' in html
    plain = dataclasses.replace(series, clearance=None, clearance_pairs=())
    paths = render_comparison(tmp_path / "off", [ReportRun(plain, {}, "", "run")])
    html = paths["report"].read_text()
    assert "collision-metrics" not in html and "fig-clearance" not in html


# ----------------------------------------------------------------- viewer
STL = """solid t
facet normal 0 0 1
outer loop
vertex 0 0 0
vertex 1 0 0
vertex 0 1 0
endloop
endfacet
facet normal 0 0 1
outer loop
vertex 0 0 0
vertex 0 1 0
vertex 0 0 1
endloop
endfacet
endsolid t
"""

OBSTACLES = [
    {"name": "table", "type": "box", "size": [0.8, 1.2, 0.05], "xyz": [1.2, 0.0, 0.7]},
    {"name": "post", "type": "cylinder", "radius": 0.05, "length": 1.0, "xyz": [0.8, -0.5, 0.5]},
    {"name": "bar", "type": "capsule", "radius": 0.03, "length": 0.6, "xyz": [1.0, 0, 1.1]},
    {"name": "lamp", "type": "sphere", "radius": 0.1, "xyz": [1.0, 0.3, 0.9]},
    {"name": "shelf", "type": "mesh", "path": "shelf.stl", "scale": [2, 2, 2], "xyz": [2, 0, 0]},
    {"name": "floor", "type": "plane", "normal": [0, 0, 2], "offset": 0.2},
]


def obstacle_view(tmp_path, paper_model):
    from mmplan.viewer import ViewRun

    from .test_viewer import fake_result

    (tmp_path / "shelf.stl").write_text(STL)
    q = np.zeros((3, paper_model.nv))
    return ViewRun(
        "r",
        paper_model,
        fake_result(paper_model, q, 0.1),
        "ee",
        (0, 1),
        (5, 6),
        obstacles=parse_obstacles(OBSTACLES),
        obstacle_folder=str(tmp_path),
    )


def test_obstacles_are_scene_objects_at_their_world_poses(tmp_path, paper_model):
    """Every obstacle is a node /meshcat/<run>/obstacles/<name> at its world pose, its
    shape of the task file's size (capsule: cylinder and two end spheres; plane: a thin
    box whose top face lies in the plane)."""
    from mmplan.viewer import build_scene

    scene = build_scene([obstacle_view(tmp_path, paper_model)])
    root = "/meshcat/r/obstacles"
    assert scene.runs[0].obstacle_paths == {o["name"]: f"{root}/{o['name']}" for o in OBSTACLES}
    objects = {c["path"]: c["object"] for c in scene.commands if c["type"] == "set_object"}
    moves = {
        c["path"]: np.array(c["matrix"]).reshape(4, 4).T
        for c in scene.commands
        if c["type"] == "set_transform"
    }

    def geometry(path):
        return objects[path]["geometries"][0]

    assert geometry(f"{root}/table/box")[("width")] == 0.8
    assert (geometry(f"{root}/table/box")["height"], geometry(f"{root}/table/box")["depth"]) == (
        1.2,
        0.05,
    )
    np.testing.assert_allclose(moves[f"{root}/table"][:3, 3], [1.2, 0.0, 0.7])
    assert geometry(f"{root}/post/cylinder")["radiusTop"] == 0.05
    assert geometry(f"{root}/post/cylinder")["height"] == 1.0
    for cap, z in (("cap_top", 0.3), ("cap_bottom", -0.3)):
        assert geometry(f"{root}/bar/{cap}")["radius"] == 0.03
        assert moves[f"{root}/bar/{cap}"][2, 3] == pytest.approx(z)
    assert geometry(f"{root}/lamp/sphere")["radius"] == 0.1
    assert f"{root}/shelf/mesh" in objects
    np.testing.assert_allclose(np.diag(moves[f"{root}/shelf/mesh"]), [2, 2, 2, 1])
    floor = moves[f"{root}/floor"]
    np.testing.assert_allclose(floor[:3, 2], [0, 0, 1], atol=1e-12)
    top = floor[:3, 3] + floor[:3, 2] * 0.005
    np.testing.assert_allclose(top, [0, 0, 0.1], atol=1e-12)  # 2 z <= 0.2


def test_mesh_obstacle_outside_the_folder_is_not_drawn(tmp_path, paper_model):
    from mmplan.viewer import build_scene
    from mmplan.viewer.geometry import MeshRefused

    run = obstacle_view(tmp_path, paper_model)
    outside = parse_obstacles([{"name": "s", "type": "mesh", "path": "../shelf.stl"}])
    with pytest.warns(MeshRefused, match="not drawn"):
        scene = build_scene([dataclasses.replace(run, obstacles=outside)])
    assert not any("/obstacles/s/" in c["path"] for c in scene.commands)


# ----------------------------------------------------------------- validate, info
def test_describe_collision_lists_pairs_removed_pairs_bare_links_and_obstacles(tmp_path):
    """The pairs kept (obstacle first in its label), the pairs removed with their
    reasons, the links without geometry and the obstacles; validate prints counts, info
    every pair."""
    from types import SimpleNamespace

    from mmplan.collision.constraints import CollisionConstraints
    from mmplan.collision.describe import collision_text, describe_collision, planner_collision

    from .collision_scene import build

    robot, collision, selection = build(tmp_path)
    constraints = CollisionConstraints(robot, collision, selection)
    info = describe_collision(constraints)
    assert info["shape_pairs"] == len(selection.pairs)
    assert "ball -- link3" in info["pairs"] and "link1 -- link3" in info["pairs"]
    assert {"pair": "base_link -- link1", "reason": "Adjacent"} in info["removed"]
    assert info["removed_counts"]["Adjacent"] == sum(
        1 for reason in selection.removed.values() if reason == "Adjacent"
    )
    assert info["links_without_geometry"] == ["world", "x_link", "y_link"]
    assert {"name": "floor", "type": "plane"} in info["obstacles"]
    json.dumps(info, allow_nan=False)
    short = collision_text(info)
    assert short[0].startswith(f"collision: {info['pairs_checked']} link pairs checked")
    assert short[1] == "  links without geometry: world, x_link, y_link"
    assert short[2].startswith("  obstacles: ball (sphere), bar (capsule)")
    full = collision_text(info, full=True)
    assert "    ball -- link3" in full and "    base_link -- link1: Adjacent" in full
    assert collision_text(describe_collision(None)) == ["collision: off"]
    holder = SimpleNamespace(constraints=constraints)
    planner = SimpleNamespace(generator=SimpleNamespace(limits=[object(), holder]))
    assert planner_collision(planner) is constraints
    assert planner_collision(SimpleNamespace(generator=SimpleNamespace(limits=()))) is None


def test_info_of_a_task_without_collision_says_off(capsys):
    from mmplan.cli import main

    assert main(["info", str(CONFIGS / "paper_eq20.yaml")]) == 0
    assert "collision: off" in capsys.readouterr().out.splitlines()


def test_compare_prints_collision_rows_only_when_a_run_has_collision_on(capsys):
    from types import SimpleNamespace

    from mmplan.commands.compare import print_comparison

    entry = collision_summary(record(), 0.1 * np.arange(5), 0.1)
    runs = [
        SimpleNamespace(label="on", summary={"collision": entry}),
        SimpleNamespace(label="off", summary={"collision": {"enabled": False}}),
    ]
    print_comparison(runs)
    rows = {line.split()[0]: line.split()[1:] for line in capsys.readouterr().out.splitlines()[1:]}
    assert rows["collision_min_distance"] == ["0.012", "-"]
    assert rows["collision_binding_time_s"] == ["0.2", "-"]
    print_comparison(runs[1:])
    assert "collision" not in capsys.readouterr().out
