"""The progress bar: drawn on a terminal only, after a delay, and never into files."""

from __future__ import annotations

import io

import yaml

from mmplan.commands.common import load_planner
from mmplan.progress import ProgressBar

from .conftest import CONFIGS, PAPER_URDF


class Terminal(io.StringIO):
    def isatty(self):
        return True


class Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_draws_on_a_terminal_after_the_delay():
    """Nothing before delay_s; then the bar with the simulated time; close ends the line."""
    stream, clock = Terminal(), Clock()
    bar = ProgressBar("run", stream, delay_s=0.5, min_interval_s=0.0, width=10, clock=clock)
    bar(1.0, 10.0)
    assert stream.getvalue() == ""
    clock.now = 1.0
    bar(5.0, 10.0)
    assert stream.getvalue() == "\rrun [#####.....]    5.0/10.0 s sim    1.0 s"
    bar.close()
    assert stream.getvalue().endswith("\n")


def test_silent_when_not_a_terminal_or_disabled():
    """A pipe / file / --quiet gets no bar at all."""
    clock = Clock()
    clock.now = 10.0
    for stream, enabled in ((io.StringIO(), True), (Terminal(), False)):
        bar = ProgressBar("run", stream, enabled=enabled, delay_s=0.0, clock=clock)
        with bar:
            bar(5.0, 10.0)
        assert stream.getvalue() == ""


def test_min_interval_limits_redraws():
    """Calls closer than min_interval_s are not redrawn."""
    stream, clock = Terminal(), Clock()
    bar = ProgressBar("r", stream, delay_s=0.0, min_interval_s=0.1, width=4, clock=clock)
    bar(1.0, 4.0)
    clock.now = 0.05
    bar(2.0, 4.0)
    assert stream.getvalue().count("\r") == 1
    clock.now = 0.2
    bar(3.0, 4.0)
    assert stream.getvalue().count("\r") == 2


def test_planner_reports_progress_to_the_end(tmp_path):
    """Planner.run(progress=bar) drives the bar up to the last simulated sample."""
    data = yaml.safe_load((CONFIGS / "paper_eq20.yaml").read_text())
    data["robot"]["urdf"] = str(PAPER_URDF)
    data["simulation"]["duration"] = 1.0
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(data))
    _, planner = load_planner(path)
    stream = Terminal()
    with ProgressBar("short", stream, delay_s=0.0, min_interval_s=0.0, width=10) as bar:
        planner.run(progress=bar)
    text = stream.getvalue()
    assert "[##########]    1.0/1.0 s sim" in text and text.endswith("\n")
    assert text.count("\r") >= 2
