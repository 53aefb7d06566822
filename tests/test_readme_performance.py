"""README.md's performance table is what scripts/readme_performance.py makes of docs/bench.json."""

from __future__ import annotations

import json

from .conftest import ROOT, load_script


def test_readme_quotes_the_committed_benchmark():
    """Regenerate with `python scripts/readme_performance.py` when this fails."""
    script = load_script("readme_performance")
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    report = json.loads((ROOT / "docs" / "bench.json").read_text(encoding="utf-8"))
    block = script.render(report)
    assert block in readme, (
        "README.md's performance table is stale: run scripts/readme_performance.py"
    )


def test_every_row_reads_a_figure_the_report_has():
    """A renamed bench key fails here, naming it, rather than in a KeyError at render."""
    script = load_script("readme_performance")
    report = json.loads((ROOT / "docs" / "bench.json").read_text(encoding="utf-8"))
    for _, keys, _, _ in script.ROWS:
        for key in keys:
            value = script.lookup(report, key)
            assert value == value and value > 0, key  # a number, not nan


def test_a_changed_figure_is_seen(tmp_path):
    script = load_script("readme_performance")
    report = json.loads((ROOT / "docs" / "bench.json").read_text(encoding="utf-8"))
    report["ratios"]["eq20_over_pink_paper"] *= 2.0
    assert script.render(report) not in (ROOT / "README.md").read_text(encoding="utf-8")
