"""`mmplan compare`: per-run files as `run` writes them, figures, report, exit codes."""

from __future__ import annotations

import json
from html.parser import HTMLParser

import numpy as np
import pytest
import yaml
from matplotlib.image import imread

from mmplan.cli import main
from mmplan.commands.compare import ComparedRun, run_configs, unique_labels
from mmplan.figures import FIGURE_NAMES
from mmplan.report import SUMMARY_ROWS

from .conftest import CONFIGS, PAPER_URDF


def short_config(tmp_path, name, filename=None, **simulation):
    data = yaml.safe_load((CONFIGS / f"{name}.yaml").read_text())
    data["robot"]["urdf"] = str(PAPER_URDF)
    data["simulation"].update(simulation)
    path = tmp_path / (filename or f"{name}.yaml")
    path.write_text(yaml.safe_dump(data))
    return path


class DataCells(HTMLParser):
    def __init__(self):
        super().__init__()
        self.values = {}

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "td" and "data-value" in attrs and "summary" in (self.table or ""):
            self.values[(attrs["data-run"], attrs["data-key"])] = attrs["data-value"]
        if tag == "table":
            self.table = attrs.get("class")

    table = None


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    """`mmplan compare` of Eq. (13) and Eq. (20), 3 s each."""
    tmp = tmp_path_factory.mktemp("compare")
    configs = [short_config(tmp, n, duration=3.0) for n in ("paper_eq13", "paper_eq20")]
    out = tmp / "out"
    code = main(["compare", *map(str, configs), "--out", str(out), "--quiet"])
    return tmp, configs, out, code


def test_compare_exit_and_layout(compared):
    """Exit 0; a folder per run (with its animation.html), figures as PNG and SVG,
    report.html, compare.json."""
    _, _, out, code = compared
    assert code == 0
    for label in ("paper_eq13", "paper_eq20"):
        assert {p.name for p in (out / label).iterdir()} == {
            "trajectory.csv",
            "summary.json",
            "config.resolved.yaml",
            "animation.html",
        }
        page = (out / label / "animation.html").read_text()
        assert f"{label}.yaml</title>" in page  # that run's own animation
    assert {p.name for p in (out / "figures").iterdir()} == {
        f"{n}.{ext}" for n in FIGURE_NAMES for ext in ("png", "svg")
    }
    manifest = json.loads((out / "compare.json").read_text())
    assert [r["label"] for r in manifest["runs"]] == ["paper_eq13", "paper_eq20"]
    assert imread(out / "figures" / "plane.png").ndim == 3
    assert not list(out.rglob(".*.tmp"))


def test_run_files_are_those_of_mmplan_run(compared):
    """Each run folder's trajectory.csv is byte-identical to what `mmplan run` writes, and
    its summary.json has the same keys and the same (non-timing) values."""
    tmp, configs, out, _ = compared
    for config in configs:
        single = tmp / f"single_{config.stem}"
        assert main(["run", str(config), "--out", str(single), "--quiet", "--no-figures"]) == 0
        assert (single / "trajectory.csv").read_bytes() == (
            out / config.stem / "trajectory.csv"
        ).read_bytes()
        a = json.loads((single / "summary.json").read_text())
        b = json.loads((out / config.stem / "summary.json").read_text())
        assert a.keys() == b.keys()
        timing = {"wall_time_s", "us_per_step", "real_time_factor"}
        assert {k: v for k, v in a.items() if k not in timing} == {
            k: v for k, v in b.items() if k not in timing
        }
        assert (single / "config.resolved.yaml").read_text() == (
            out / config.stem / "config.resolved.yaml"
        ).read_text()


def test_report_holds_summary_json_values(compared):
    """report.html's summary table has every run's summary.json values."""
    _, _, out, _ = compared
    parser = DataCells()
    parser.feed((out / "report.html").read_text())
    checked = 0
    for label in ("paper_eq13", "paper_eq20"):
        summary = json.loads((out / label / "summary.json").read_text())
        for key, _ in SUMMARY_ROWS:
            shown = parser.values[(label, key)]
            value = summary[key]
            if isinstance(value, float):
                assert float(shown) == value
                checked += 1
            else:
                assert shown == ("" if value is None else str(value))
    assert checked >= 10


def test_report_embeds_the_written_figures(compared):
    """The report embeds exactly the PNG files written to figures/."""
    import base64
    import re

    _, _, out, _ = compared
    html = (out / "report.html").read_text()
    embedded = [
        base64.b64decode(m) for m in re.findall(r'src="data:image/png;base64,([^"]+)"', html)
    ]
    assert embedded == [(out / "figures" / f"{n}.png").read_bytes() for n in FIGURE_NAMES]


def test_run_configs_returns_the_runs(tmp_path):
    """run_configs (the API a viewer gets) returns config, planner, result and summary."""
    config = short_config(tmp_path, "paper_eq20", duration=0.5)
    (run,) = run_configs([config], show_progress=False)
    assert isinstance(run, ComparedRun) and run.label == "paper_eq20"
    assert run.loaded.path == config.resolve()
    assert run.result.t[-1] == pytest.approx(0.5) and run.summary["samples"] == len(run.result.t)
    assert run.planner.generator.name == "eq20"


def test_diverged_run_is_kept_and_marked(tmp_path, capsys):
    """A diverging run: exit 3, its files and figures up to the divergence, marked in the
    report; the other run is complete."""
    bad = short_config(tmp_path, "paper_eq13", "diverges.yaml", duration=2.0, max_speed=5.0)
    good = short_config(tmp_path, "paper_eq20", duration=2.0)
    out = tmp_path / "out"
    assert main(["compare", str(bad), str(good), "--out", str(out), "--quiet"]) == 3
    assert "diverged" in capsys.readouterr().err
    summary = json.loads((out / "paper_eq13" / "summary.json").read_text())
    assert summary["status"] == "diverged" and summary["diverged_at"] < 2.0
    t = np.loadtxt(out / "paper_eq13" / "trajectory.csv", delimiter=",", skiprows=1)[:, 0]
    assert len(t) == summary["samples"] and t[-1] <= summary["diverged_at"]
    html = (out / "report.html").read_text()
    assert f"diverged at t = {summary['diverged_at']:.3f} s" in html


def test_no_config_is_a_usage_error(capsys):
    """`mmplan compare` without CONFIG exits 2 with argparse's message."""
    with pytest.raises(SystemExit) as exc:
        main(["compare"])
    assert exc.value.code == 2
    assert "CONFIG" in capsys.readouterr().err


def test_bad_config_fails_before_any_run(tmp_path, capsys):
    """A missing or invalid second task file: exit 2 naming it, nothing written."""
    good = short_config(tmp_path, "paper_eq20", duration=0.5)
    out = tmp_path / "out"
    assert main(["compare", str(good), str(tmp_path / "missing.yaml"), "--out", str(out)]) == 2
    assert "missing.yaml" in capsys.readouterr().err
    bad = tmp_path / "bad.yaml"
    bad.write_text(good.read_text().replace("generator:", "generatr:"))
    assert main(["compare", str(good), str(bad), "--out", str(out)]) == 2
    assert "generatr" in capsys.readouterr().err
    assert not out.exists()


def test_unique_labels():
    """Repeated names get -2, -3; unsafe characters become _."""
    assert unique_labels(["a", "a", "b c", "a"]) == ["a", "a-2", "b_c", "a-3"]
    assert unique_labels(["../x"]) == ["_x"]


def test_different_task_components_are_refused(tmp_path, capsys):
    """Runs of different task components cannot share Figs. 6/7: exit 2, nothing run."""
    a = short_config(tmp_path, "paper_eq20", duration=0.5)
    data = yaml.safe_load(a.read_text())
    data["task"]["components"] = ["y", "x"]
    b = tmp_path / "yx.yaml"
    b.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    assert main(["compare", str(a), str(b), "--out", str(out)]) == 2
    assert "task components ['y', 'x'] differ" in capsys.readouterr().err
    assert not out.exists()


def test_run_stopped_before_its_first_sample(tmp_path, capsys):
    """A run that diverges at t = 0 (initial speed above max_speed) keeps an empty
    trajectory; compare exits 3, draws empty series for it, and plot redraws them."""
    data = yaml.safe_load(short_config(tmp_path, "paper_eq13", duration=1.0).read_text())
    data["initial_state"]["q_dot"] = {"q_1": 2000.0}
    data["name"] = "at_start"
    bad = tmp_path / "at_start.yaml"
    bad.write_text(yaml.safe_dump(data))
    good = short_config(tmp_path, "paper_eq20", duration=1.0)
    out = tmp_path / "out"
    assert main(["compare", str(bad), str(good), "--out", str(out), "--quiet"]) == 3
    capsys.readouterr()
    summary = json.loads((out / "at_start" / "summary.json").read_text())
    assert summary["samples"] == 0 and summary["diverged_at"] == 0.0
    assert (out / "figures" / "wheel_speed.png").is_file()
    assert main(["plot", str(out), "--out", str(tmp_path / "again"), "--quiet"]) == 0
    from mmplan.comparison import stage_window
    from mmplan.figures import build_figures
    from mmplan.run_folder import load_run_dir

    runs = [load_run_dir(out / name).series for name in ("at_start", "paper_eq20")]
    figs = build_figures(runs, stage_window(runs))
    (line,) = [
        ln
        for ax in figs["wheel_speed"].axes
        for ln in ax.get_lines()
        if ln.get_gid() == "at_start/wheel_speed_norm"
    ]
    assert len(line.get_xdata()) == 0


def test_no_animation_option_and_one_run_message(tmp_path, capsys):
    """--no-animation writes no animation.html; one run is reported as "1 run"."""
    config = short_config(tmp_path, "paper_eq20", duration=0.3)
    out = tmp_path / "out"
    assert main(["compare", str(config), "--out", str(out), "--no-animation"]) == 0
    assert not (out / "paper_eq20" / "animation.html").exists()
    assert (out / "paper_eq20" / "trajectory.csv").is_file()
    assert "(1 run, figures in" in capsys.readouterr().out


def test_out_that_is_a_file_fails_before_planning(tmp_path, capsys, monkeypatch):
    """--out naming an existing file: exit 2 with a message naming it, before any run."""
    import mmplan.planner

    config = short_config(tmp_path, "paper_eq20", duration=0.3)
    target = tmp_path / "taken"
    target.write_text("keep me")

    def no_planning(*args, **kwargs):
        raise AssertionError("planned although --out is unusable")

    monkeypatch.setattr(mmplan.planner.Planner, "run", no_planning)
    assert main(["compare", str(config), "--out", str(target)]) == 2
    assert f"{target} exists and is not a folder" in capsys.readouterr().err
    assert target.read_text() == "keep me"
    assert main(["compare", str(config), "--out", str(target / "sub")]) == 2
    assert "is not a folder" in capsys.readouterr().err


def test_malformed_zmq_url_fails_before_planning(tmp_path, capsys, monkeypatch):
    """--zmq-url foo: exit 2 naming the URL and the expected form, nothing planned."""
    import mmplan.planner

    config = short_config(tmp_path, "paper_eq20", duration=0.3)
    monkeypatch.setattr(mmplan.planner.Planner, "run", lambda *a, **k: 1 / 0)
    with pytest.raises(SystemExit) as exc:
        main(["compare", str(config), "--out", str(tmp_path / "o"), "--zmq-url", "foo"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "--zmq-url" in err and "'foo'" in err and "tcp://HOST:PORT" in err
    assert not (tmp_path / "o").exists()


def test_stage_start_beyond_the_durations_fails_before_planning(tmp_path, capsys, monkeypatch):
    """--stage-start past every config's duration: exit 2 with the time-span message,
    nothing planned, no compare.json and no run folder written."""
    import mmplan.planner

    configs = [
        short_config(tmp_path, "paper_eq13", duration=0.3),
        short_config(tmp_path, "paper_eq20", duration=0.5),
    ]
    monkeypatch.setattr(mmplan.planner.Planner, "run", lambda *a, **k: 1 / 0)
    out = tmp_path / "out"
    for bad in ("100", "0.5"):
        argv = ["compare", *map(str, configs), "--out", str(out), "--stage-start", bad]
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert f"--stage-start {float(bad):g} s is outside the runs' time span [0, 0.5) s" in err
        assert not out.exists()


def test_stage_start_beyond_a_diverged_run_writes_nothing(tmp_path, capsys):
    """A run that diverges (last sample 0.86 s of 2 s) and a --stage-start within its
    duration but past its last sample: exit 2 with the time-span message, nothing written."""
    bad = short_config(tmp_path, "paper_eq13", "diverges.yaml", duration=2.0, max_speed=5.0)
    out = tmp_path / "out"
    assert main(["compare", str(bad), "--out", str(out), "--stage-start", "1.5"]) == 2
    err = capsys.readouterr().err
    assert "--stage-start 1.5 s is outside the runs' time span [0, 0.86) s" in err
    assert not out.exists()
