"""Every example in README.md and docs/*.md runs and prints what the page shows.

The markers that shorten, skip or relax a block are described in tests/docs_blocks.py;
each page's blocks run in order in one scratch copy of configs/ and robots/.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from .conftest import ROOT
from .docs_blocks import Block, blocks, check_markers, compare, set_duration

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK_TIMEOUT = 600  # [s] one block, on a loaded 2-core machine


def page_blocks(page: Path) -> list[Block]:
    name = page.relative_to(ROOT) if page.is_relative_to(ROOT) else page
    return blocks(page.read_text(), str(name))


def run_block(block: Block, cwd: Path) -> str:
    """Run a shell or python block in ``cwd``; returns stdout (fails on a non-zero exit)."""
    env = {
        **os.environ,
        "MPLBACKEND": "Agg",
        "COLUMNS": "100",
        "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}",
    }
    if "module" in block.markers:
        return import_module_block(block, cwd)
    if block.kind == "shell":
        args = ["bash", "-e", "-o", "pipefail", "-c", block.command()]
    else:
        script = cwd / f"block_{block.line}.py"
        script.write_text(block.command())
        args = [sys.executable, str(script)]
    done = subprocess.run(
        args,
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=BLOCK_TIMEOUT,
        stdin=subprocess.DEVNULL,
    )
    assert done.returncode == 0, (
        f"{block.where}: exit {done.returncode}\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}"
    )
    return done.stdout


def import_module_block(block: Block, cwd: Path) -> str:
    """Import a ``module=NAME`` block as NAME from a file in ``cwd`` (not in src/)."""
    name = block.markers["module"]
    path = cwd / (name.rsplit(".", 1)[-1] + ".py")
    path.write_text(block.text)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    finally:
        sys.modules.pop(name, None)
    return ""


def run_page(page: Path, scratch: Path) -> dict[str, int]:
    """Run every block of ``page``; returns the counts by what was done."""
    for folder in ("configs", "robots"):
        shutil.copytree(ROOT / folder, scratch / folder)
    counts = {"run": 0, "shortened": 0, "not-run": 0, "compared": 0, "not-compared": 0}
    last, printed, comparable = None, "", False
    for block in page_blocks(page):
        check_markers(block)
        if block.kind in ("shell", "python"):
            last = block
            if "not-run" in block.markers:
                counts["not-run"] += 1
                comparable = False
                continue
            printed, comparable = run_shortened(block, scratch), "duration" not in block.markers
            counts["shortened" if "duration" in block.markers else "run"] += 1
        elif block.kind == "output":
            assert last is not None, f"{block.where}: an output block with no command before it"
            if "rerun" in block.markers:
                printed = run_shortened(last, scratch)
            if not comparable:
                counts["not-compared"] += 1
                continue
            difference = compare(block, printed)
            assert difference is None, difference
            counts["compared"] += 1
    return counts


def run_shortened(block: Block, scratch: Path) -> str:
    originals = (
        set_duration(scratch / "configs", block.markers["duration"])
        if ("duration" in block.markers)
        else {}
    )
    try:
        return run_block(block, scratch)
    finally:
        for path, text in originals.items():
            path.write_text(text)


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_page_examples(page, tmp_path, record_property):
    """Each run block of the page exits 0 and each output block equals what it printed."""
    counts = run_page(page, tmp_path)
    record_property("blocks", counts)
    print(f"{page.name}: {counts}")


def test_comparison_fails_on_a_changed_output(tmp_path):
    """A deliberately changed copy of a page fails: the printed line is not the shown one,
    and a speed-dependent pattern excepts only what it matches."""
    page = tmp_path / "page.md"
    page.write_text(
        '```bash\necho "steps 3000  us_per_step 74.6"\n```\n\n'
        '<!-- test: speed-dependent="us_per_step +[\\d.]+" -->\n'
        "```text\nsteps 3000  us_per_step 12.0\n```\n"
    )
    scratch = tmp_path / "scratch"
    scratch.mkdir()
    assert run_page(page, scratch)["compared"] == 1
    page.write_text(
        page.read_text().replace("steps 3000  us_per_step 12.0", "steps 2999  us_per_step 12.0")
    )
    scratch2 = tmp_path / "scratch2"
    scratch2.mkdir()
    with pytest.raises(AssertionError, match="differs from the docs"):
        run_page(page, scratch2)


def test_markers_are_checked():
    """A marker that does not apply, or a not-run without its reason, is an error."""
    text = "<!-- test: rerun -->\n```bash\ntrue\n```\n<!-- test: not-run -->\n```python\n1\n```\n"
    first, second = blocks(text, "page.md")
    with pytest.raises(ValueError, match="do not apply"):
        check_markers(first)
    with pytest.raises(ValueError, match="reason"):
        check_markers(second)
    assert blocks("<!-- test: shown -->\nprose\n```text\nx\n```\n", "p")[0].markers == {}


def test_strip_setup_keeps_the_command_after_the_install():
    block = blocks(
        "<!-- test: strip-setup -->\n```bash\npython3 -m venv .venv && . .venv/bin/"
        'activate && pip install -e ".[test]" && mmplan --version\n```\n',
        "p",
    )[0]
    assert block.command() == "mmplan --version"
