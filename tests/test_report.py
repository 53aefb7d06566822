"""report.html: self-contained, metric tables equal to summary.json and the window metrics."""

from __future__ import annotations

import base64
import math
import re
from html.parser import HTMLParser

import pytest

from mmplan.commands.common import load_planner
from mmplan.comparison import ratio, stage_window, window_metrics
from mmplan.config import dump_resolved
from mmplan.figures import RunSeries
from mmplan.report import SUMMARY_ROWS, TIMING_ROWS, ReportRun, format_value, render_report
from mmplan.result import summarize

from .conftest import paper_config_copy


class Cells(HTMLParser):
    """Collects every td with data-key: {(table class, run, key): (attrs, text)}."""

    def __init__(self):
        super().__init__()
        self.cells, self.images, self.table, self.current = {}, [], None, None
        self.tags = set()

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        self.tags.add(tag)
        if tag == "table":
            self.table = attrs.get("class")
        if tag == "td" and "data-key" in attrs:
            self.current = [attrs, ""]
            kind = "ratio" if "data-ratio" in attrs else "value"
            self.cells[(self.table, kind, attrs["data-run"], attrs["data-key"])] = self.current
        if tag == "img":
            self.images.append(attrs["src"])

    def handle_data(self, data):
        if self.current is not None:
            self.current[1] += data

    def handle_endtag(self, tag):
        if tag == "td":
            self.current = None


def entry(path):
    loaded, planner = load_planner(path)
    result = planner.run()
    summary = summarize(result, loaded.config.metrics.tracking_threshold)
    summary["config"] = str(path)
    series = RunSeries.from_result(result, summary, loaded.config)
    return ReportRun(series, summary, dump_resolved(loaded), series.label)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("report")
    runs = [
        entry(paper_config_copy(tmp, "paper_eq13", duration=2.0, max_speed=5.0)),
        entry(paper_config_copy(tmp, "paper_eq20", duration=2.0)),
    ]
    window = stage_window([r.series for r in runs], stage_start=0.5)
    png = {"wheel_speed": b"\x89PNG fake bytes 1", "plane": b"\x89PNG fake bytes 2"}
    text = render_report(runs, window, png, title="test <report>")
    parser = Cells()
    parser.feed(text)
    return runs, window, png, text, parser


def test_summary_table_holds_the_summary_values(report):
    """Every summary row shows each run's summary.json value, exactly (data-value) and
    as printed (format_value)."""
    runs, _, _, _, parser = report
    for run in runs:
        for key, _ in SUMMARY_ROWS + TIMING_ROWS:
            table = "summary-metrics" if (key, _) in SUMMARY_ROWS else "timing"
            attrs, text = parser.cells[(table, "value", run.label, key)]
            value = run.summary[key]
            assert text == format_value(value)
            if isinstance(value, float):
                assert float(attrs["data-value"]) == value
            elif value is None:
                assert attrs["data-value"] == ""
            else:
                assert attrs["data-value"] == str(value)


def test_ratio_columns(report):
    """Ratio cells are the second run's value over the first run's."""
    runs, _, _, _, parser = report
    a, b = runs
    checked = 0
    for key, _ in SUMMARY_ROWS:
        attrs, text = parser.cells[("summary-metrics", "ratio", b.label, key)]
        expected = ratio(b.summary[key], a.summary[key])
        if expected is None:
            assert text == "\u2013"
        else:
            assert float(attrs["data-ratio"]) == expected
            checked += 1
    assert checked >= 5


def test_window_table_and_reason(report):
    """The window paragraph names the window; its table holds window_metrics."""
    runs, window, _, text, parser = report
    assert "set by --stage-start" in text and 'data-start="0.5"' in text
    for run in runs:
        for key, value in window_metrics(run.series, window).items():
            attrs, _ = parser.cells[("window-metrics", "value", run.label, key)]
            assert (
                (attrs["data-value"] == "")
                if value is None
                else (float(attrs["data-value"]) == value)
            )


def test_status_marks_the_diverged_run(report):
    """A diverged run's status cell says diverged, with its time, in the 'bad' style."""
    runs, _, _, _, parser = report
    diverged, ok = runs
    assert diverged.summary["status"] == "diverged" and ok.summary["status"] == "ok"
    attrs, text = parser.cells[(None, "value", diverged.label, "status")]
    assert attrs["class"] == "bad"
    assert f"diverged at t = {diverged.summary['diverged_at']:.3f} s" in text
    assert parser.cells[(None, "value", ok.label, "status")][0]["class"] == "ok"


def test_self_contained(report):
    """Images are embedded base64 PNG (the given bytes); nothing is fetched from outside."""
    _, _, png, text, parser = report
    assert [base64.b64decode(src.split(",", 1)[1]) for src in parser.images] == list(png.values())
    assert all(src.startswith("data:image/png;base64,") for src in parser.images)
    assert not {"script", "link", "iframe"} & parser.tags
    assert not re.search(r"(src|href)=\"(https?:)?//", text)


def test_configs_and_title_are_escaped(report):
    """Each resolved config is shown (HTML-escaped), and so is the title."""
    runs, _, _, text, _ = report
    assert "<title>test &lt;report&gt;</title>" in text
    for run in runs:
        assert "generator:" in run.config_text
        assert run.config_text.replace("'", "&#x27;").replace('"', "&quot;") in text


def test_format_value():
    """None and non-finite as a dash, floats to 4 significant digits."""
    assert format_value(None) == "\u2013" and format_value(math.nan) == "\u2013"
    assert format_value(0.000123456) == "0.0001235" and format_value(3) == "3"
    assert format_value("ok") == "ok"
