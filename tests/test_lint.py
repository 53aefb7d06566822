"""The lint command of the project passes: ``ruff check src tests scripts && ruff format
--check src tests scripts && mypy src/mmplan`` (settings in pyproject.toml)."""

from __future__ import annotations

import subprocess
import sys

from .conftest import ROOT

LINTED = ["src", "tests", "scripts"]


def run_tool(*args: str) -> None:
    """Run ``python -m <args>`` from the repository root; fail showing its output."""
    proc = subprocess.run(
        [sys.executable, "-m", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    output = (proc.stdout + proc.stderr).strip()
    assert proc.returncode == 0, f"`{' '.join(args)}` exited {proc.returncode}:\n{output}"


def test_ruff_check():
    """`ruff check` finds no lint error in src, tests and scripts."""
    run_tool("ruff", "check", *LINTED)


def test_ruff_format():
    """`ruff format --check` would reformat no file in src, tests and scripts."""
    run_tool("ruff", "format", "--check", *LINTED)


def test_mypy():
    """`mypy src/mmplan` (pydantic plugin) reports no type error."""
    run_tool("mypy", "src/mmplan")
