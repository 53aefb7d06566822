#!/usr/bin/env python
"""Write README.md's performance table from docs/bench.json (a full ``scripts/bench.py`` run).

    python scripts/bench.py --json docs/bench.json   # measure (about 3-5 min, idle machine)
    python scripts/readme_performance.py             # rewrite the table in README.md
    python scripts/readme_performance.py --check     # exit 1 when the README's table is stale

The table sits between the ``<!-- performance:begin -->`` and ``<!-- performance:end -->``
markers of README.md: each figure with a target (the speed and collision targets), as the
report's ``ratios`` and sections give it (every ratio is a median of ratios of figures timed
side by side in one process), with the machine the report was measured on.
tests/test_readme_performance.py fails when the README differs from this script's output.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
REPORT = ROOT / "docs" / "bench.json"
BEGIN, END = "<!-- performance:begin -->", "<!-- performance:end -->"

#: ``(what, keys into the report, format, target)``: one row per figure; a row with two
#: keys shows both (paper robot, Panda on the base), separated by " / ".
ROWS = (
    ("Eq. (20) evaluation / one pink step", ("ratios.eq20_over_pink_paper",
        "ratios.eq20_over_pink_panda"), "{:.3f}", "<= 0.1"),
    ("limits on, no bound active / unlimited evaluation", (
        "ratios.limits_inactive_over_unlimited_paper",
        "ratios.limits_inactive_over_unlimited_panda"), "{:.2f} x", "<= 1.2 x"),
    ("bounds active / unlimited evaluation", ("ratios.limits_active_over_unlimited_paper",
        "ratios.limits_active_over_unlimited_panda"), "{:.2f} x", "<= 1.5 x"),
    ("RK4 step / its four evaluations", ("ratios.rk4_step_over_four_evals_paper",
        "ratios.rk4_step_over_four_evals_panda"), "{:.2f} x", "<= 1.15 x"),
    ("Panda RK4 step with collision rows, an obstacle row in force / without",
        ("collision.panda_active_step_ratio",), "{:.2f} x", "<= 2.5 x"),
    ("same, the default self-collision rows in force / without",
        ("collision.panda_default_step_ratio",), "{:.2f} x", "<= 2.5 x"),
    ("same, no pair within the detection distance / without",
        ("collision.panda_step_ratio",), "{:.2f} x", "<= 2.5 x"),
    ("`mmplan validate` (its stored verdict) / bare `python -c pass`",
        ("ratios.validate_over_bare_python",), "{:.2f} x", "<= 8 x"),
    ("`mmplan validate --no-cache` (a first validation) / bare `python -c pass`",
        ("ratios.validate_no_cache_over_bare_python",), "{:.1f} x", "<= 8 x"),
    ("the floor of a validation: `import numpy, pinocchio, pydantic, yaml` / bare python",
        ("ratios.imports_floor_over_bare_python",), "{:.1f} x", "-"),
    ("`mmplan sweep` overhead a point (short runs, 2 workers)",
        ("sweep.overhead_per_point_ms",), "{:.1f} ms", "<= 5 ms"),
    ("first run after install (numba compiles, cold cache)",
        ("startup.first_run_s",), "{:.1f} s", "-"),
)  # fmt: skip


def lookup(report: dict, key: str) -> float:
    """``report["a"]["b"]`` for ``key = "a.b"``; KeyError naming the key when absent."""
    value = report
    for part in key.split("."):
        if not isinstance(value, dict) or part not in value:
            raise KeyError(f"docs/bench.json has no '{key}'")
        value = value[part]
    return float(value)


def render(report: dict) -> str:
    """The README's block between the markers (markers included)."""
    machine = report.get("machine", {})
    load = machine.get("load_average") or [float("nan")]
    lines = [
        BEGIN,
        f"Measured by `python scripts/bench.py --json docs/bench.json` on "
        f"{machine.get('cpu', 'an unnamed CPU')}, {machine.get('cores', '?')} cores, Python "
        f"{machine.get('python', '?')}, numpy {machine.get('numpy', '?')}, Pinocchio "
        f"{machine.get('pinocchio', '?')}, numba {machine.get('numba', '?')} (1-minute load "
        f"average {load[0]:.2f} while it ran); where a row shows two figures they are "
        "the paper robot's and the Panda's on the base:",
        "",
        "| figure | measured | target |",
        "|---|---|---|",
    ]
    for what, keys, fmt, target in ROWS:
        shown = " / ".join(fmt.format(lookup(report, key)) for key in keys)
        lines.append(f"| {what} | {shown} | {target} |")
    lines.append(END)
    return "\n".join(lines)


def rewritten(readme: str, block: str) -> str:
    """``readme`` with its block between the markers replaced by ``block``."""
    start, end = readme.find(BEGIN), readme.find(END)
    if start < 0 or end < start:
        raise SystemExit(f"README.md has no '{BEGIN}' ... '{END}' block")
    return readme[:start] + block + readme[end + len(END) :]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 when README.md is stale")
    args = parser.parse_args(argv)
    readme = README.read_text(encoding="utf-8")
    text = rewritten(readme, render(json.loads(REPORT.read_text(encoding="utf-8"))))
    if args.check:
        if text != readme:
            print("README.md's performance table is stale: run scripts/readme_performance.py")
            return 1
        return 0
    README.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
