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


def test_draws_on_a_terminal():
    """With no delay the bar shows the simulated time; close ends the line."""
    stream = Terminal()
    bar = ProgressBar("run", stream, delay_s=0.0, min_interval_s=0.0, width=10)
    bar(1.0, 10.0)
    bar(5.0, 10.0)
    assert stream.getvalue().endswith("\rrun [#####.....]    5.0/10.0 s sim  00:00")
    bar.close()
    assert stream.getvalue().endswith("\n")


def test_nothing_before_the_delay():
    """A run shorter than delay_s shows nothing at all (tqdm's delay)."""
    stream = Terminal()
    with ProgressBar("run", stream, delay_s=60.0, min_interval_s=0.0) as bar:
        bar(1.0, 10.0)
        bar(10.0, 10.0)
    assert stream.getvalue() == ""


def test_silent_when_not_a_terminal_or_disabled():
    """A pipe / file / --quiet gets no bar at all."""
    for stream, enabled in ((io.StringIO(), True), (Terminal(), False)):
        bar = ProgressBar("run", stream, enabled=enabled, delay_s=0.0)
        with bar:
            bar(5.0, 10.0)
        assert stream.getvalue() == ""


def test_min_interval_limits_redraws():
    """Calls closer than min_interval_s are not redrawn (tqdm's mininterval)."""
    stream = Terminal()
    bar = ProgressBar("r", stream, delay_s=0.0, min_interval_s=60.0, width=4)
    for t in (1.0, 2.0, 3.0):
        bar(t, 4.0)
    assert stream.getvalue().count("\r") == 1  # the first draw only
    bar.close()


def test_progress_is_tqdm():
    """The bar is tqdm's (issue 11: the library, not a hand-written bar)."""
    stream = Terminal()
    bar = ProgressBar("r", stream, delay_s=0.0)
    bar(1.0, 2.0)
    from tqdm import tqdm

    assert isinstance(bar._bar, tqdm)
    bar.close()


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
