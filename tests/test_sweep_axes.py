"""mmplan.sweep axes, points and tables: --set parsing, product and random draws,
content keys, journal and table files (no cluster)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mmplan.sweep import SweepError, content_key, grid_points, parse_set, random_points
from mmplan.sweep.axes import split_items
from mmplan.sweep.points import build_points, set_key
from mmplan.sweep.table import (
    arrow_table,
    csv_text,
    flatten,
    journal_row,
    read_journal,
    table_rows,
)

from .conftest import PAPER_URDF, paper_config_copy


def test_listed_values():
    """Numbers and pi expressions become floats, words stay text, flow lists are kept."""
    axis = parse_set("generator.gamma=0.1, 3,pi/2")
    assert axis.key == "generator.gamma" and axis.span is None
    assert axis.values == (0.1, 3.0, math.pi / 2)
    assert parse_set("generator.type=eq13,eq20").values == ("eq13", "eq20")
    assert parse_set("generator.gains.Ll=[1,2],3").values == ([1, 2], 3.0)
    assert split_items("1,[2,3],linspace(0,1,2)") == ["1", "[2,3]", "linspace(0,1,2)"]


def test_linspace_is_numpy_linspace():
    """linspace(a, b, n) spells out numpy.linspace, both ends included; its span is kept."""
    axis = parse_set("initial_state.q.theta=linspace(0, 2*pi, 8)")
    assert axis.values == tuple(np.linspace(0, 2 * np.pi, 8))
    assert axis.span == (0.0, 2 * math.pi)
    assert parse_set("generator.gamma=linspace(2,2,1)").values == (2.0,)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("generator.gamma", "expected KEY="),
        ("=1,2", "expected KEY="),
        ("generator..gamma=1", "not a dotted task-file key"),
        ("generator.gamma=1,,2", "empty value"),
        ("generator.gamma=linspace(0,1)", "linspace takes (a, b, n)"),
        ("generator.gamma=linspace(0,1,0)", "count must be >= 1"),
        ("generator.gamma=linspace(0,1,2.5)", "not an integer"),
        ("generator.gamma=linspace(0,x,3)", "'x' is not a number"),
        ("generator.gamma=linspace(0,1e999,3)", "not finite"),
    ],
)
def test_bad_set(text, words):
    """A --set that defines no axis is a SweepError quoting the argument."""
    with pytest.raises(SweepError, match="--set") as info:
        parse_set(text)
    assert words in str(info.value)


def test_product_order_and_random_draws():
    """The product varies the last key fastest; random draws are reproducible by seed,
    a listed key takes its values and a linspace key stays in its span."""
    a, b = parse_set("x.a=1,2"), parse_set("x.b=linspace(10,20,3)")
    assert grid_points([a, b]) == [
        {"x.a": 1.0, "x.b": 10.0},
        {"x.a": 1.0, "x.b": 15.0},
        {"x.a": 1.0, "x.b": 20.0},
        {"x.a": 2.0, "x.b": 10.0},
        {"x.a": 2.0, "x.b": 15.0},
        {"x.a": 2.0, "x.b": 20.0},
    ]
    draws = random_points([a, b], 50, seed=3)
    assert draws == random_points([a, b], 50, seed=3) != random_points([a, b], 50, seed=4)
    assert {p["x.a"] for p in draws} == {1.0, 2.0}
    assert all(10.0 <= p["x.b"] <= 20.0 for p in draws)
    assert len({p["x.b"] for p in draws}) == 50  # continuous, not the three grid values


def test_set_key_creates_sections_and_refuses_values():
    data = {"generator": {"gamma": 1.0}}
    set_key(data, "initial_state.q.theta", 0.5)
    assert data["initial_state"] == {"q": {"theta": 0.5}}
    with pytest.raises(SweepError, match=r"generator\.gamma is a value"):
        set_key(data, "generator.gamma.x", 1.0)


def test_points_keyed_by_resolved_content(tmp_path):
    """Equal resolved files share a key (2*pi/4 and pi/2), different ones do not, and a
    copy of the task file elsewhere gives the same keys."""
    task = paper_config_copy(tmp_path, duration=1.0)
    points = build_points(
        task,
        [
            {"generator.gamma": 0.5},
            {"generator.gamma": 2 * math.pi / 4},
            {"generator.gamma": math.pi / 2},
        ],
    )
    assert points[1].key == points[2].key != points[0].key
    assert points[0].key == content_key(points[0].text)
    assert "gamma: 0.5" in points[0].text
    other = tmp_path / "elsewhere"
    other.mkdir()
    copy = other / "copy.yaml"
    copy.write_text(task.read_text())
    assert [p.key for p in build_points(copy, [{"generator.gamma": 0.5}])] == [points[0].key]


def test_point_validation_names_point_and_key(tmp_path):
    """A point that is not a valid task file fails before anything runs, naming the
    point, its values, the file and the key."""
    task = paper_config_copy(tmp_path, duration=1.0)
    with pytest.raises(SweepError) as info:
        build_points(task, [{"generator.gamma": 1.0}, {"generator.gamma": -1.0}])
    text = str(info.value)
    assert "point 1 (generator.gamma=-1.0)" in text and "key 'generator.gamma'" in text
    assert str(task) in text
    with pytest.raises(SweepError, match=r"key 'initial_state\.q\.thetta'.*theta"):
        build_points(task, [{"initial_state.q.thetta": 1.0}])


def test_rows_flatten_and_round_trip(tmp_path):
    """Journal rows: the message becomes ``error``, nested metrics dotted columns, lists
    JSON text, NaN null; the CSV holds floats at full precision; a torn journal line is
    skipped."""
    summary = {
        "status": "diverged",
        "message": "q' exceeds 1e3",
        "config": "/x.yaml",
        "tracking_error_max": 0.1 + 0.2,
        "steps": 3,
        "limits": {"violated": False, "margin": 0.25},
        "warnings": ["a", "b"],
        "nan_metric": float("nan"),
    }
    row = journal_row("abc", summary)
    assert row == {
        "key": "abc",
        "status": "diverged",
        "error": "q' exceeds 1e3",
        "tracking_error_max": 0.1 + 0.2,
        "steps": 3,
        "limits.violated": False,
        "limits.margin": 0.25,
        "warnings": '["a", "b"]',
        "nan_metric": None,
    }
    assert flatten({"a": {"b": {"c": 1}}}) == {"a.b.c": 1}

    class P:
        index, key, params = 4, "abc", {"generator.gamma": 2.0}

    rows = table_rows([P()], {"abc": row})
    assert rows[0]["point"] == 4 and rows[0]["generator.gamma"] == 2.0
    table = arrow_table(rows, ["generator.gamma"])
    assert table.column_names[:6] == [
        "point",
        "key",
        "generator.gamma",
        "status",
        "error",
        "tracking_error_max",
    ]
    assert str(table.schema.field("steps").type) == "int64"
    assert str(table.schema.field("nan_metric").type) == "double"
    text = csv_text(rows, ["generator.gamma"])
    assert repr(0.1 + 0.2) in text and ",false," in text
    journal = tmp_path / "journal.jsonl"
    journal.write_text('{"key": "a", "status": "ok"}\n{"key": "b", "sta')
    assert list(read_journal(journal)) == ["a"]


def test_figures_plot_each_metric_against_each_key():
    """One figure per swept key, one panel per metric (settings left out, cost last);
    the dots are the table's (parameter, metric) pairs, a text key is drawn as
    categories and a diverged run as its own marker."""
    from mmplan.sweep.figures import build_sweep_figures, metric_columns

    rows = [
        {
            "point": 0,
            "key": "a",
            "generator.type": "eq13",
            "generator.gamma": 0.5,
            "status": "ok",
            "error": "",
            "dt": 0.01,
            "wall_time_s": 0.2,
            "tracking_error_max": 0.3,
        },
        {
            "point": 1,
            "key": "b",
            "generator.type": "eq13",
            "generator.gamma": 2.0,
            "status": "diverged",
            "error": "x",
            "dt": 0.01,
            "wall_time_s": 0.1,
            "tracking_error_max": 0.7,
        },
        {
            "point": 2,
            "key": "c",
            "generator.type": "eq20",
            "generator.gamma": 0.5,
            "status": "ok",
            "error": "",
            "dt": 0.01,
            "wall_time_s": 0.3,
            "tracking_error_max": None,
        },
        {
            "point": 3,
            "key": "d",
            "generator.type": "eq20",
            "generator.gamma": 2.0,
            "status": "failed",
            "error": "E: boom",
            "dt": None,
            "wall_time_s": None,
            "tracking_error_max": None,
        },
    ]
    params = ["generator.type", "generator.gamma"]
    assert metric_columns(rows, params) == ["tracking_error_max", "wall_time_s"]
    figures = build_sweep_figures(rows, params)
    assert list(figures) == ["sweep_generator_type", "sweep_generator_gamma"]

    def offsets(figure, gid):
        for ax in figure.axes:
            for collection in ax.collections:
                if collection.get_gid() == gid:
                    return collection.get_offsets().tolist()
        return None

    by_type = figures["sweep_generator_type"]
    assert offsets(by_type, "wall_time_s/points") == [[0.0, 0.2], [1.0, 0.3]]
    assert offsets(by_type, "wall_time_s/diverged") == [[0.0, 0.1]]
    assert [t.get_text() for t in by_type.axes[0].get_xticklabels()] == ["eq13", "eq20"]
    by_gamma = figures["sweep_generator_gamma"]
    assert offsets(by_gamma, "tracking_error_max/points") == [[0.5, 0.3]]
    labels = {t.get_text() for t in by_gamma.legends[0].get_texts()}
    assert labels == {"ok", "diverged / singular", "generator.type=eq13", "generator.type=eq20"}
    for row in rows:
        row["simulation.duration"] = 5.0
    assert list(build_sweep_figures(rows, [*params, "simulation.duration"])) == list(figures)


def test_point_count_over_the_cap_is_refused_before_any_point(tmp_path):
    """A linspace count, a grid or a --random count over --max-points: refused at once,
    naming the count and the cap; nothing is validated."""
    import time

    from mmplan.sweep import plan_sweep

    task = paper_config_copy(tmp_path)
    seen: list[int] = []
    started = time.perf_counter()
    with pytest.raises(SweepError, match=r"100000000 values, over the cap of 100000 points"):
        plan_sweep(task, ["simulation.duration=linspace(1,2,100000000)"])
    assert time.perf_counter() - started < 1.0
    grid = ["simulation.duration=linspace(1,2,100)", "generator.gamma=linspace(1,2,100)"]
    with pytest.raises(SweepError, match=r"grid of 10000 points is over the cap of 5000"):
        plan_sweep(task, grid, max_points=5000, progress=lambda d, n: seen.append(d))
    with pytest.raises(SweepError, match=r"--random count of 11 points is over the cap of 10"):
        plan_sweep(task, ["generator.gamma=1,2"], random=11, max_points=10)
    assert seen == []
    sweep = plan_sweep(
        task, ["generator.gamma=1,2"], max_points=2, progress=lambda d, n: seen.append(d)
    )
    assert len(sweep.points) == 2 and seen == [1, 2]


def test_points_reuse_the_base_and_run_as_a_fresh_build(tmp_path):
    """A point that changes only generator / simulation keys reuses the platform and
    task built for an earlier point, and plans bit for bit as a planner built afresh."""
    from mmplan.planner import Planner
    from mmplan.sweep.worker import build_planner, load_point

    task = paper_config_copy(tmp_path, duration=0.2)
    points = build_points(task, [{"generator.gamma": 1.0}, {"generator.gamma": 2.5}])
    _, first = build_planner(points[0].text, str(task))
    loaded, second = build_planner(points[1].text, str(task))
    assert second.platform is first.platform and second.task is first.task
    fresh = Planner.from_task_file(load_point(points[1].text, str(task)))
    assert fresh.platform is not second.platform
    a, b = second.run(), fresh.run()
    assert np.array_equal(a.q, b.q) and np.array_equal(a.q_ddot, b.q_ddot)
    assert second.notes == fresh.notes


def test_point_text_is_the_resolved_file_section_by_section(tmp_path):
    """A point's text written section by section (the sections a point does not change
    reused) is the resolved task file itself, for every shipped task file, and the
    points of a sweep change only the sections they set."""
    from pathlib import Path

    from mmplan.config import dump_resolved, load_task_file
    from mmplan.sweep.points import resolved_text

    configs = sorted((Path(__file__).parents[1] / "configs").glob("*.yaml"))
    assert configs
    sections: dict[str, str] = {}
    for config in configs:
        loaded = load_task_file(config)
        whole = dump_resolved(loaded).split("\n", 1)[1]  # without "# resolved from"
        assert resolved_text(loaded, sections) == whole == resolved_text(loaded)
    task = paper_config_copy(tmp_path, duration=1.0)
    first, second = build_points(task, [{"generator.gamma": 0.5}, {"generator.gamma": 2.0}])
    assert first.text.replace("gamma: 0.5", "gamma: 2.0") == second.text


def test_worker_reads_a_point_section_by_section():
    """A worker reads a point's text one top-level section at a time, reusing the
    sections it validated for an earlier point: the task file is the one the whole text
    gives, for every shipped task file, and a text that is not cut into sections (a
    comment at the top) is read whole."""
    from pathlib import Path

    import yaml
    from pydantic import BaseModel

    from mmplan.config import load_task_file, validate_task_data
    from mmplan.sweep.points import resolved_text
    from mmplan.sweep.worker import load_point

    for config in sorted((Path(__file__).parents[1] / "configs").glob("*.yaml")):
        text = resolved_text(load_task_file(config))
        whole = validate_task_data(yaml.safe_load(text), str(config))
        first, again = (load_point(text, str(config)).config for _ in range(2))
        assert first.model_dump() == whole.model_dump() == again.model_dump()
        sections = [n for n in type(whole).model_fields if isinstance(getattr(whole, n), BaseModel)]
        assert all(getattr(again, name) is getattr(first, name) for name in sections)
        commented = load_point("# a note\n" + text, str(config)).config
        assert commented.model_dump() == whole.model_dump()


def test_worker_validates_a_point_s_own_sections_from_their_json(tmp_path, monkeypatch):
    """The sections a point writes for itself reach the worker as JSON too
    (Point.sections): the worker validates those values without parsing their YAML, and
    the task file is the one the text alone gives; a point that changes the robot
    section has none (its paths are resolved in the text only)."""
    import json

    import yaml

    from mmplan.sweep import worker
    from mmplan.sweep.worker import load_point

    task = paper_config_copy(tmp_path, duration=0.2)
    point = build_points(task, [{"generator.gamma": 0.625, "simulation.dt": 0.02}])[0]
    assert json.loads(point.sections) == {
        name: value
        for name, value in yaml.safe_load(point.text).items()
        if name in ("generator", "simulation")
    }
    parsed = []
    real_load = yaml.load

    def counting_load(text, Loader):
        parsed.append(text.split(":", 1)[0])
        return real_load(text, Loader=Loader)

    monkeypatch.setattr(worker.yaml, "load", counting_load)
    worker._SECTIONS.clear()
    given = load_point(point.text, str(task), point.sections).config
    assert "generator" not in parsed and "simulation" not in parsed and "task" in parsed
    worker._SECTIONS.clear()
    parsed.clear()
    from_text = load_point(point.text, str(task)).config
    assert "generator" in parsed and "simulation" in parsed
    assert given.model_dump() == from_text.model_dump()
    assert given.generator.gamma == 0.625 and given.simulation.dt == 0.02
    robot = build_points(task, [{"robot.urdf": str(PAPER_URDF)}])
    assert robot[0].sections == ""


def test_worker_refuses_an_unknown_key_without_the_client_s_search(tmp_path):
    """A worker leaves out the search that names an unknown key with the closest valid
    one (its client did it): pydantic still refuses the key, so a point whose text has
    one is a failed row naming it, not a run of what the key meant."""
    from mmplan.sweep.worker import STATUS_FAILED, run_point

    task = paper_config_copy(tmp_path, duration=0.2)
    point = build_points(task, [{"generator.gamma": 0.75}])[0]
    text = point.text.replace("  gamma: 0.75\n", "  gama: 0.75\n")
    assert text != point.text
    summary = run_point(text, str(task))["summary"]
    assert summary["status"] == STATUS_FAILED and "gama" in summary["message"]
