"""`mmplan plot`: figures redrawn from saved files equal the originals; bad inputs exit 2."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
import yaml

from mmplan.cli import main
from mmplan.commands.common import load_planner
from mmplan.comparison import stage_window
from mmplan.figures import FIGURE_NAMES, RunSeries, build_figures
from mmplan.model import RobotModel
from mmplan.result import summarize
from mmplan.run_folder import load_run_dir, trajectory_columns

from .conftest import ROBOTS, paper_config_copy


def line_data(figures):
    """{(figure, gid): xy data} of every line with a gid."""
    return {
        (name, ln.get_gid()): np.asarray(ln.get_xydata())
        for name, fig in figures.items()
        for ax in fig.axes
        for ln in ax.get_lines()
        if ln.get_gid()
    }


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """Eq. (13) (diverging at max_speed 5) and Eq. (20), 2 s, compared; plus in-memory
    figures of the same runs."""
    tmp = tmp_path_factory.mktemp("plot")
    configs = [
        paper_config_copy(tmp, "paper_eq13", duration=2.0, max_speed=5.0),
        paper_config_copy(tmp, "paper_eq20", duration=2.0),
    ]
    out = tmp / "cmp"
    assert main(["compare", *map(str, configs), "--out", str(out), "--quiet"]) == 3
    series = []
    for config in configs:
        loaded, planner = load_planner(config)
        result = planner.run()
        summary = summarize(result, loaded.config.metrics.tracking_threshold)
        series.append(RunSeries.from_result(result, summary, loaded.config))
    return tmp, out, series


def test_saved_series_equal_the_run(saved):
    """load_run_dir reads back exactly the series of the in-memory run."""
    _, out, series = saved
    for original in series:
        back = load_run_dir(out / original.label).series
        for field in (
            "t",
            "wheel_speed_norm",
            "manipulability",
            "error",
            "reference",
            "platform_xy",
        ):
            np.testing.assert_array_equal(getattr(back, field), getattr(original, field))
        assert (back.status, back.diverged_at, back.tracking_start_s, back.generator) == (
            original.status,
            original.diverged_at,
            original.tracking_start_s,
            original.generator,
        )


def test_figures_from_files_equal_figures_from_the_run(saved):
    """Every line of every figure drawn from the saved files has the in-memory data."""
    _, out, series = saved
    back = [load_run_dir(out / s.label).series for s in series]
    a = line_data(build_figures(series, stage_window(series)))
    b = line_data(build_figures(back, stage_window(back)))
    assert a.keys() == b.keys() and len(a) >= 20
    assert ("wheel_speed", "paper_eq13/diverged") in a
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])


def test_plot_comparison_reproduces_the_pngs(saved, tmp_path, capsys):
    """`mmplan plot DIR` on a compare folder redraws the same PNGs, byte for byte."""
    _, out, _ = saved
    before = {n: (out / "figures" / f"{n}.png").read_bytes() for n in FIGURE_NAMES}
    redraw = tmp_path / "redraw"
    assert main(["plot", str(out), "--out", str(redraw)]) == 0
    assert "redrew 5 figures" in capsys.readouterr().out
    for name, data in before.items():
        assert (redraw / "figures" / f"{name}.png").read_bytes() == data
    assert (redraw / "report.html").is_file()


def test_plot_run_folder_matches_mmplan_run(tmp_path):
    """`mmplan plot` on a `mmplan run` folder redraws the PNGs `run` wrote, byte for byte."""
    config = paper_config_copy(tmp_path, "paper_eq20", duration=2.0)
    run_dir = tmp_path / "run"
    assert main(["run", str(config), "--out", str(run_dir), "--quiet"]) == 0
    written = {p.name: p.read_bytes() for p in (run_dir / "figures").glob("*.png")}
    assert set(written) == {f"{n}.png" for n in FIGURE_NAMES}
    assert main(["plot", str(run_dir), "--out", str(tmp_path / "again"), "--quiet"]) == 0
    for name, data in written.items():
        assert (tmp_path / "again" / name).read_bytes() == data


def test_plot_several_run_folders(saved, tmp_path):
    """Several run folders are compared into --out; without --out it is an error."""
    _, out, _ = saved
    dirs = [str(out / "paper_eq13"), str(out / "paper_eq20")]
    assert main(["plot", *dirs, "--out", str(tmp_path / "both"), "--quiet"]) == 0
    assert (tmp_path / "both" / "report.html").is_file()
    assert main(["plot", *dirs]) == 2


def copy_run(saved, tmp_path):
    _, out, _ = saved
    run_dir = tmp_path / "run"
    shutil.copytree(out / "paper_eq20", run_dir)
    return run_dir


@pytest.mark.parametrize("missing", ["trajectory.csv", "summary.json", "config.resolved.yaml"])
def test_missing_file(saved, tmp_path, capsys, missing):
    """A run folder missing one of its files: exit 2, naming the file."""
    run_dir = copy_run(saved, tmp_path)
    (run_dir / missing).unlink()
    assert main(["plot", str(run_dir)]) == 2
    assert missing in capsys.readouterr().err


def test_missing_folder(tmp_path, capsys):
    """A folder that does not exist: exit 2."""
    assert main(["plot", str(tmp_path / "nowhere")]) == 2
    assert "no such run folder" in capsys.readouterr().err


def test_csv_from_another_robot(saved, tmp_path, capsys):
    """A trajectory.csv with another robot's coordinates (the Panda on the base) is
    refused, naming both coordinate lists."""
    run_dir = copy_run(saved, tmp_path)
    panda = RobotModel(ROBOTS / "panda_diffdrive.urdf").coordinate_names
    header = trajectory_columns(panda, 2)
    rows = np.zeros((3, len(header)))
    rows[:, 0] = [0.0, 0.01, 0.02]
    text = ",".join(header) + "\n" + "\n".join(",".join(map(str, r)) for r in rows) + "\n"
    (run_dir / "trajectory.csv").write_text(text)
    summary = json.loads((run_dir / "summary.json").read_text())
    summary["samples"] = 3
    (run_dir / "summary.json").write_text(json.dumps(summary))
    assert main(["plot", str(run_dir)]) == 2
    err = capsys.readouterr().err
    assert "another robot" in err and "panda_joint1" in err and "q_1" in err
    assert not (run_dir / "figures").exists()


def test_config_of_another_robot(saved, tmp_path, capsys):
    """--config with a task file whose robot differs from the CSV's: exit 2."""
    run_dir = copy_run(saved, tmp_path)
    data = yaml.safe_load((run_dir / "config.resolved.yaml").read_text())
    data["robot"]["urdf"] = str(ROBOTS / "panda_diffdrive.urdf")
    data["platform"].update(wheel_radius=0.1, half_axle=0.25)  # that robot's base
    data["task"]["frame"] = "panda_hand_tcp"
    data["initial_state"]["q"] = {"theta": 1.0}
    other = tmp_path / "panda.yaml"
    other.write_text(yaml.safe_dump(data))
    assert main(["plot", str(run_dir), "--config", str(other)]) == 2
    assert "another robot" in capsys.readouterr().err


def test_malformed_files(saved, tmp_path, capsys):
    """A malformed CSV, a CSV of a different length than its summary, bad JSON: exit 2."""
    run_dir = copy_run(saved, tmp_path)
    csv = run_dir / "trajectory.csv"
    good = csv.read_text()
    lines = good.splitlines()
    width = len(lines[0].split(","))
    csv.write_text("\n".join(lines[:3] + [",".join(["1"] * (width - 1) + ["not-a-number"])]))
    assert main(["plot", str(run_dir)]) == 2
    assert "malformed CSV" in capsys.readouterr().err
    csv.write_text("\n".join(lines[:-5]) + "\n")
    assert main(["plot", str(run_dir)]) == 2
    assert "different runs" in capsys.readouterr().err
    csv.write_text(good)
    (run_dir / "summary.json").write_text("{not json")
    assert main(["plot", str(run_dir)]) == 2
    assert "not valid JSON" in capsys.readouterr().err


def test_stage_start_option(saved, tmp_path, capsys):
    """--stage-start sets the report's window; one outside the runs is an error (exit 2)."""
    _, out, _ = saved
    assert (
        main(["plot", str(out), "--out", str(tmp_path / "w"), "--stage-start", "1.5", "--quiet"])
        == 0
    )
    html = (tmp_path / "w" / "report.html").read_text()
    assert 'data-start="1.5"' in html and "set by --stage-start" in html
    assert main(["plot", str(out), "--out", str(tmp_path / "x"), "--stage-start", "9"]) == 2
    assert "outside" in capsys.readouterr().err


def test_truncated_csv_names_the_line_and_column_counts(saved, tmp_path, capsys):
    """A CSV cut in the middle of a row: exit 2 with "<file>: line N has K columns,
    expected C (truncated or corrupt file?)", not numpy's `usecols` advice."""
    run_dir = copy_run(saved, tmp_path)
    csv = run_dir / "trajectory.csv"
    lines = csv.read_text().splitlines()
    width = len(lines[0].split(","))
    csv.write_text("\n".join(lines[:4] + [",".join(lines[4].split(",")[:5])]))
    assert main(["plot", str(run_dir)]) == 2
    err = capsys.readouterr().err
    assert f"{csv}: line 5 has 5 columns, expected {width} (truncated or corrupt file?)" in err
    assert "usecols" not in err


def test_csv_with_missing_columns_names_them(saved, tmp_path, capsys):
    """A CSV lacking some of the columns of its robot (e.g. a column deleted by hand) is
    reported with the missing columns, not as "from another robot"."""
    run_dir = copy_run(saved, tmp_path)
    csv = run_dir / "trajectory.csv"
    lines = [row.split(",") for row in csv.read_text().splitlines()]
    drop = [lines[0].index("q_2_ddot"), lines[0].index("manipulability")]
    kept = [",".join(v for j, v in enumerate(row) if j not in drop) for row in lines]
    csv.write_text("\n".join(kept) + "\n")
    assert main(["plot", str(run_dir)]) == 2
    err = capsys.readouterr().err
    assert "lacks the columns ['q_2_ddot', 'manipulability']" in err
    assert "another robot" not in err
