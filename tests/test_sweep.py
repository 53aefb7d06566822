"""`mmplan sweep` on Dask: a 2-worker LocalCluster sweep of a short paper run equals
in-process runs of its points; the same sweep through a scheduler and workers started
here gives identical results; a killed sweep resumes; a failing point is a row; bad
input fails before anything runs; `mmplan plot DIR` redraws a sweep."""

from __future__ import annotations

import contextlib
import csv
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from html.parser import HTMLParser
from pathlib import Path

import pytest
import yaml

from mmplan.cli import main
from mmplan.planner import Planner
from mmplan.result import summarize
from mmplan.sweep import read_table
from mmplan.sweep.table import flatten

from .conftest import ROOT, paper_config_copy

#: 2 x 2 x 2 points of a 3 s paper run at dt = 0.02 s; max_speed 0.5 makes a run diverge.
SETS = [
    "--set",
    "generator.gamma=0.5,2",
    "--set",
    "initial_state.q.theta=linspace(pi/4,pi/2,2)",
    "--set",
    "simulation.max_speed=1e3,0.5",
]
#: Columns that time a run: they differ between any two runs of the same point.
TIMING = {"wall_time_s", "us_per_step", "real_time_factor"}
ENV = {**os.environ, "PYTHONPATH": f"{ROOT / 'src'}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}


@pytest.fixture(scope="module")
def task(tmp_path_factory):
    return paper_config_copy(tmp_path_factory.mktemp("sweep-task"), duration=3.0, dt=0.02)


@pytest.fixture(scope="module")
def local(task, tmp_path_factory):
    """The sweep on a 2-worker LocalCluster, with --keep-runs; (out, stdout)."""
    out = tmp_path_factory.mktemp("sweep-local") / "out"
    with contextlib.redirect_stdout(_Capture()) as captured:
        assert (
            main(["sweep", str(task), *SETS, "--workers", "2", "--keep-runs", "--out", str(out)])
            == 0
        )
    return out, captured.text


class _Capture:
    def __init__(self):
        self.text = ""

    def write(self, text):
        self.text += text

    def flush(self):
        pass


def direct_summary(task: Path, **keys) -> dict:
    """summary.json of one point planned in this process (no Dask)."""
    data = yaml.safe_load(task.read_text())
    for dotted, value in keys.items():
        node = data
        *parents, last = dotted.split("__")
        for part in parents:
            node = node.setdefault(part, {})
        node[last] = value
    path = task.with_name(f"direct-{len(list(task.parent.iterdir()))}.yaml")
    path.write_text(yaml.safe_dump(data))
    loaded_planner = Planner.from_yaml(path)
    result = loaded_planner.run()
    return summarize(result)


def without_timing(rows):
    return [{k: v for k, v in row.items() if k not in TIMING} for row in rows]


def test_local_sweep_rows_equal_direct_runs(task, local):
    """8 rows in point order with the parameters, status, error and every summary.json
    metric; each equals the same point planned in-process (timing aside); max_speed 0.5
    points are diverged rows with the run's message."""
    out, stdout = local
    rows = read_table(out)
    assert [r["point"] for r in rows] == list(range(8))
    assert "8 points of" in stdout and "LocalCluster, 2 worker processes" in stdout
    assert "dashboard: http://127.0.0.1:" in stdout
    for row in rows:
        summary = direct_summary(
            task,
            generator__gamma=row["generator.gamma"],
            initial_state__q__theta=row["initial_state.q.theta"],
            simulation__max_speed=row["simulation.max_speed"],
        )
        assert row["status"] == summary["status"]
        assert row["error"] == summary["message"]
        for key, value in flatten(summary).items():  # nested metrics: dotted columns
            if key in TIMING or key in ("status", "message", "config"):
                continue
            expected = json.dumps(value) if isinstance(value, list) and value else value
            expected = "" if expected == [] else expected
            assert row[key] == expected, key
    statuses = {r["simulation.max_speed"]: r["status"] for r in rows}
    assert statuses == {1e3: "ok", 0.5: "diverged"}
    assert all(r["error"] for r in rows if r["status"] == "diverged")
    assert {r["initial_state.q.theta"] for r in rows} == {math.pi / 4, math.pi / 2}


def test_local_sweep_files(local):
    """results.csv holds the parquet's rows; sweep.json the definition; --keep-runs one
    run folder per point; the report embeds one figure per swept key."""
    out, _ = local
    rows = read_table(out)
    with open(out / "results.csv", newline="") as handle:
        text_rows = list(csv.DictReader(handle))
    assert len(text_rows) == len(rows)
    for row, text in zip(rows, text_rows, strict=True):
        for key, value in row.items():
            if isinstance(value, bool):  # the CSV writes booleans in lower case
                assert text[key] == str(value).lower(), key
            elif isinstance(value, float):
                assert float(text[key]) == value, key
            elif value is None:
                assert text[key] == "", key
            else:
                assert text[key] == str(value), key
    manifest = json.loads((out / "sweep.json").read_text())
    assert manifest["parameters"] == [
        "generator.gamma",
        "initial_state.q.theta",
        "simulation.max_speed",
    ]
    assert manifest["status_counts"] == {"ok": 4, "diverged": 4}
    for row in rows:
        run = out / "runs" / row["key"]
        assert json.loads((run / "summary.json").read_text())["status"] == row["status"]
        assert (run / "trajectory.csv").is_file() and (run / "config.resolved.yaml").is_file()
    html = (out / "report.html").read_text()
    for key in ("generator_gamma", "initial_state_q_theta", "simulation_max_speed"):
        assert f'id="fig-sweep_{key}"' in html and (out / "figures" / f"sweep_{key}.png").is_file()
    assert "Every metric against generator.gamma" in html
    assert "data:image/png;base64," in html
    body = re.sub(r"data:image/png;base64,[A-Za-z0-9+/=]+", "", html.split("<body>")[1])
    assert "http" not in body  # self-contained (a figure's base64 may spell "http" by chance)
    assert html.count('class="bad" data-point=') == 4  # the diverged rows' status cells


def test_plot_redraws_a_sweep(local, tmp_path):
    """`mmplan plot DIR` redraws a sweep's figures and report from results.parquet."""
    out, _ = local
    assert main(["plot", str(out), "--out", str(tmp_path), "--quiet"]) == 0
    original = (out / "report.html").read_text()
    redrawn = (tmp_path / "report.html").read_text()
    assert sorted(p.name for p in (tmp_path / "figures").iterdir()) == sorted(
        p.name for p in (out / "figures").iterdir()
    )
    shown = cells(original)
    assert cells(redrawn) == shown
    for row in read_table(out):
        for column in ("generator.gamma", "status", "wall_time_s", "key"):
            value = row[column]
            assert shown[(str(row["point"]), column)] == (
                repr(value) if isinstance(value, float) else str(value)
            )


class _Cells(HTMLParser):
    def __init__(self):
        super().__init__()
        self.values = {}

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "td" and "data-point" in attrs:
            self.values[(attrs["data-point"], attrs["data-key"])] = attrs["data-value"]


def cells(html: str) -> dict:
    """``{(point, column): data-value}`` of a sweep report's results table."""
    parser = _Cells()
    parser.feed(html)
    return parser.values


@contextlib.contextmanager
def dask_cluster(tmp_path: Path, workers: int = 2):
    """A `distributed` scheduler and ``workers`` worker processes on 127.0.0.1, ended on exit."""
    file = tmp_path / "scheduler.json"
    python = [sys.executable, "-m"]
    procs = [
        subprocess.Popen(
            [
                *python,
                "distributed.cli.dask_scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--no-dashboard",
                "--scheduler-file",
                str(file),
            ],
            env=ENV,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    ]
    try:
        deadline = time.monotonic() + 60
        while not file.is_file() or not file.read_text().strip():
            assert time.monotonic() < deadline, "the scheduler did not start"
            assert procs[0].poll() is None, "the scheduler exited"
            time.sleep(0.1)
        address = json.loads(file.read_text())["address"]
        for _ in range(workers):
            procs.append(
                subprocess.Popen(
                    [
                        *python,
                        "distributed.cli.dask_worker",
                        address,
                        "--nthreads",
                        "1",
                        "--nworkers",
                        "1",
                        "--host",
                        "127.0.0.1",
                        "--no-dashboard",
                    ],
                    env=ENV,
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL,
                )
            )
        from distributed import Client

        with Client(address, timeout=30) as client:
            client.wait_for_workers(workers, timeout=60)
        yield address
    finally:
        for proc in reversed(procs):
            proc.terminate()
        for proc in reversed(procs):
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
    assert all(proc.poll() is not None for proc in procs)


def test_scheduler_sweep_identical(task, local, tmp_path):
    """The same sweep through a scheduler and two workers started here gives the same
    table (timing columns aside); without --keep-runs no run folder is written; a random
    sweep run twice with its seed is done the second time."""
    out = tmp_path / "remote"
    with dask_cluster(tmp_path) as address:
        assert (
            main(["sweep", str(task), *SETS, "--scheduler", address, "--out", str(out), "--quiet"])
            == 0
        )
        random_out = tmp_path / "random"
        args = [
            "sweep",
            str(task),
            "--set",
            "generator.gamma=linspace(0.5,4,2)",
            "--random",
            "3",
            "--seed",
            "7",
            "--scheduler",
            address,
            "--out",
            str(random_out),
        ]
        assert main([*args, "--quiet"]) == 0
        with contextlib.redirect_stdout(_Capture()) as again:
            assert main(args) == 0
    assert without_timing(read_table(out)) == without_timing(read_table(local[0]))
    assert not (out / "runs").exists()
    drawn = read_table(random_out)
    assert len(drawn) == 3 and all(0.5 <= r["generator.gamma"] <= 4 for r in drawn)
    assert "3 points already done in this folder: skipped" in again.text
    assert "ran 0 points" in again.text


def test_killed_sweep_resumes(task, tmp_path):
    """A sweep process killed (SIGKILL, with its workers) mid-way keeps the finished
    points in its journal; run again, it runs only the rest and keeps the first rows as
    they were (same wall times: not re-run)."""
    slow = paper_config_copy(tmp_path, duration=4.0, dt=0.01)
    out = tmp_path / "out"
    args = [
        "sweep",
        str(slow),
        "--set",
        "generator.gamma=linspace(0.5,5,24)",
        "--workers",
        "1",
        "--out",
        str(out),
        "--quiet",
    ]
    proc = subprocess.Popen(
        [sys.executable, "-m", "mmplan", *args],
        env=ENV,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    journal = out / "journal.jsonl"
    try:
        deadline = time.monotonic() + 120
        while not journal.is_file() or journal.read_text().count("\n") < 3:
            assert proc.poll() is None, "the sweep ended before it was killed"
            assert time.monotonic() < deadline, "no point finished"
            time.sleep(0.02)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    before = {}
    for line in journal.read_text().splitlines():
        with contextlib.suppress(json.JSONDecodeError):
            row = json.loads(line)
            before[row["key"]] = row
    assert 3 <= len(before) < 24
    with contextlib.redirect_stdout(_Capture()) as captured:
        assert main(args[:-1]) == 0
    assert f"{len(before)} points already done in this folder: skipped" in captured.text
    assert f"ran {24 - len(before)} points" in captured.text
    rows = read_table(out)
    assert len(rows) == 24 and all(r["status"] == "ok" for r in rows)
    for row in rows:
        if row["key"] in before:
            assert row["wall_time_s"] == before[row["key"]]["wall_time_s"]
    lines = [json.loads(line) for line in journal.read_text().splitlines() if line.endswith("}")]
    assert len({r["key"] for r in lines}) == 24


def test_failing_point_is_a_row(task, tmp_path, monkeypatch):
    """A point whose run raises is a row with status failed and the exception's message
    (exit 3); the others finish; the next call runs only the failed point again."""
    import distributed

    import mmplan.planner
    from mmplan.sweep import backends

    @contextlib.contextmanager
    def in_process(target, workers):  # threads in this process: the patch below applies
        with (
            distributed.LocalCluster(
                n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
            ) as cluster,
            distributed.Client(cluster) as client,
        ):
            yield backends.Backend(client, "in-process test cluster", None)

    run = mmplan.planner.Planner.run

    def flaky(self, progress=None):
        if self.generator.gamma == 3.0:
            raise RuntimeError("solver exploded")
        return run(self, progress)

    monkeypatch.setitem(backends.BACKENDS, "local", in_process)
    monkeypatch.setattr(mmplan.planner.Planner, "run", flaky)
    out = tmp_path / "out"
    args = ["sweep", str(task), "--set", "generator.gamma=1,3,5", "--out", str(out), "--quiet"]
    assert main(args) == 3
    rows = read_table(out)
    assert [r["status"] for r in rows] == ["ok", "failed", "ok"]
    assert rows[1]["error"].startswith("RuntimeError: solver exploded")
    assert rows[1]["tracking_error_max"] is None and rows[0]["steps"] == 150
    monkeypatch.setattr(mmplan.planner.Planner, "run", run)
    with contextlib.redirect_stdout(_Capture()) as captured:
        assert main(args[:-1]) == 0
    assert "2 points already done" in captured.text and "ran 1 point " in captured.text
    assert [r["status"] for r in read_table(out)] == ["ok", "ok", "ok"]


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--set", "generator.gama=1"], ["generator.gama", "did you mean 'gamma'"]),
        (["--set", "generator.gamma=1,-1"], ["point 1 (generator.gamma=-1.0)", "greater than 0"]),
        (["--set", "initial_state.q.thetta=0,1"], ["initial_state.q.thetta", "theta"]),
        (["--set", "simulation.dt=0.01,5"], ["simulation.dt", "exceeds duration"]),
        (["--set", "generator.type=eq21"], ["generator.type", "eq20"]),
        (["--set", "robot.urdf=/no/such.urdf"], ["key 'robot.urdf'", "does not exist"]),
        (["--set", "generator.gamma.x=1"], ["generator.gamma is a value"]),
        (["--set", "generator.gamma=linspace(0,1)"], ["linspace takes (a, b, n)"]),
        (["--set", "generator.gamma=1", "--set", "generator.gamma=2"], ["given twice"]),
        (["--set", "generator.gamma=1", "--seed", "3"], ["--seed applies to --random"]),
        (["--set", "generator.gamma=1", "--random", "0"], ["--random must be >= 1"]),
        (["--set", "generator.gamma=1", "--workers", "0"], ["--workers must be >= 1"]),
        (
            ["--set", "generator.gamma=1", "--workers", "2", "--scheduler", "tcp://127.0.0.1:9"],
            ["--workers applies to the local cluster"],
        ),
        (
            ["--set", "generator.gamma=1", "--scheduler", "tcp://127.0.0.1:9"],
            ["--scheduler tcp://127.0.0.1:9", "no Dask scheduler answers"],
        ),
        ([], ["at least one --set"]),
    ],
)
def test_bad_input_exit_2_nothing_written(task, tmp_path, capsys, monkeypatch, extra, words):
    """Every point is validated (and the scheduler reached) before anything runs: a bad
    key, value or option is exit 2, one error line naming it, and no output folder."""
    from mmplan.sweep import backends

    monkeypatch.setattr(backends, "CONNECT_TIMEOUT_S", 2.0)
    out = tmp_path / "out"
    assert main(["sweep", str(task), *extra, "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and "Traceback" not in err
    for word in words:
        assert word in err
    assert not out.exists()


def test_progress_bar_only_on_a_terminal(monkeypatch):
    """The tqdm bar of finished points draws on a terminal's stderr, not on a pipe."""
    import io

    from mmplan.commands.sweep import _Bar

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    for stream, drawn in ((io.StringIO(), False), (Terminal(), True)):
        monkeypatch.setattr(sys, "stderr", stream)
        bar = _Bar(enabled=True)
        bar.start(3, 0, print)
        for _ in range(3):
            bar.update({"status": "ok"})
        bar.close()
        assert ("3/3" in stream.getvalue()) is drawn
    quiet = Terminal()
    monkeypatch.setattr(sys, "stderr", quiet)
    bar = _Bar(enabled=False)
    bar.start(3, 0, print)
    bar.update({"status": "ok"})
    bar.close()
    assert quiet.getvalue() == ""


def test_lost_task_is_a_failed_row(task, tmp_path, monkeypatch):
    """A task that errors on the cluster itself (as a lost worker's KilledWorker does,
    outside run_point's own error handling) is a failed row naming the error."""
    import distributed

    from mmplan.sweep import plan_sweep, run_sweep, runner

    def lost(text, task_path, keep_files=False, sections=""):
        raise OSError("worker connection lost")

    monkeypatch.setattr(runner, "run_point", lost)
    sweep = plan_sweep(task, ["generator.gamma=1,2"])
    with (
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        outcome = run_sweep(sweep, tmp_path / "out", client)
    assert [r["status"] for r in outcome.rows] == ["failed", "failed"]
    assert all(r["error"].startswith("OSError: worker connection lost") for r in outcome.rows)
    assert outcome.status_counts == {"failed": 2}
