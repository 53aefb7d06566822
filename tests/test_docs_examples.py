"""Every example in README.md and docs/*.md runs and prints what the page shows.

The markers that shorten, skip or relax a block are described in tests/docs_blocks.py;
each page's blocks run in order in one scratch copy of configs/ and robots/.
"""

from __future__ import annotations

import contextlib
import dataclasses
import importlib.util
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from .conftest import ROOT
from .docs_blocks import (
    SHORTENING,
    Block,
    blocks,
    check_markers,
    compare,
    not_run,
    set_duration,
    tally,
)

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK_TIMEOUT = 600  # [s] one block, on a loaded 2-core machine


def page_blocks(page: Path) -> list[Block]:
    name = page.relative_to(ROOT) if page.is_relative_to(ROOT) else page
    return blocks(page.read_text(), str(name))


def run_block(block: Block, cwd: Path) -> str:
    """Run a shell or python block in ``cwd``; returns stdout (fails on a non-zero exit).

    The block runs in a process group of its own, and whatever it started in the
    background (a Dask scheduler, its workers) is ended with the group on every path."""
    if "module" in block.markers:
        return import_module_block(block, cwd)
    code, port = block.command(), block.markers.get("port")
    free = str(free_port()) if port else None
    if port:
        code = re.sub(rf"\b{port}\b", free, code)
    if block.kind == "shell":
        args = ["bash", "-e", "-o", "pipefail", "-c", code]
    else:
        script = cwd / f"block_{block.line}.py"
        script.write_text(code)
        args = [sys.executable, str(script)]
    stdout, stderr = cwd / f"block_{block.line}.out", cwd / f"block_{block.line}.err"
    with stdout.open("w") as out, stderr.open("w") as err:
        process = subprocess.Popen(
            args, cwd=cwd, env=block_env(), stdout=out, stderr=err,
            stdin=subprocess.DEVNULL, start_new_session=True,
        )  # fmt: skip
    try:
        if "serves" in block.markers:
            exit_code, wanted = serve_then_interrupt(block, process, stdout), 0
        else:
            exit_code, wanted = process.wait(timeout=BLOCK_TIMEOUT), 0
    finally:
        end_group(process)
    printed = stdout.read_text()
    assert exit_code == wanted, (
        f"{block.where}: exit {exit_code} (expected {wanted})\n{printed[-3000:]}\n"
        f"{stderr.read_text()[-3000:]}"
    )
    return printed.replace(free, port) if port else printed


def block_env() -> dict[str, str]:
    return {
        **os.environ,
        "MPLBACKEND": "Agg",
        "COLUMNS": "100",
        "PYTHONUNBUFFERED": "1",  # a serving block's URL is read from its output file
        "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}",
    }


def free_port() -> int:
    """A TCP port of 127.0.0.1 that nothing listens on now."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def serve_then_interrupt(block: Block, process: subprocess.Popen, stdout: Path) -> int:
    """Wait for the ``serves`` pattern in the block's output, fetch the URL it captured
    (it must answer 200 with a page), then Ctrl-C (SIGINT to the group); the exit code,
    once none of the group's processes (the server it started) runs any more."""
    pattern, deadline = re.compile(block.markers["serves"]), time.monotonic() + BLOCK_TIMEOUT
    while (found := pattern.search(stdout.read_text())) is None:
        assert process.poll() is None, f"{block.where}: exit {process.returncode} before serving"
        assert time.monotonic() < deadline, f"{block.where}: not serving after {BLOCK_TIMEOUT} s"
        time.sleep(0.1)
    with urllib.request.urlopen(found.group(1), timeout=60) as answer:
        assert answer.status == 200 and b"<html" in answer.read().lower(), found.group(1)
    os.killpg(process.pid, signal.SIGINT)
    code, deadline = process.wait(timeout=60), time.monotonic() + 30
    while group_alive(process):
        assert time.monotonic() < deadline, f"{block.where}: left processes running after Ctrl-C"
        time.sleep(0.1)
    return code


def end_group(process: subprocess.Popen, grace: float = 5.0) -> None:
    """SIGTERM to the block's process group, SIGKILL to what is left after ``grace`` [s]."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        if not group_alive(process):
            return
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, sig)
        deadline = time.monotonic() + grace
        while group_alive(process) and time.monotonic() < deadline:
            time.sleep(0.05)
    assert not group_alive(process), f"processes of group {process.pid} outlived SIGKILL"


def group_alive(process: subprocess.Popen) -> bool:
    """Whether a process of the block's group still runs (zombies left to a parent that
    does not reap them do not count)."""
    process.poll()  # reaps the block's own process once it exits
    proc = Path("/proc")
    if not proc.is_dir():
        try:
            os.killpg(process.pid, 0)
        except ProcessLookupError:
            return False
        return True
    for stat in proc.glob("[0-9]*/stat"):
        with contextlib.suppress(OSError):
            fields = stat.read_text().rsplit(")", 1)[1].split()
            if fields[0] != "Z" and int(fields[2]) == process.pid:  # state, ..., pgrp
                return True
    return False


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
    for folder in ("configs", "robots", "scripts"):
        shutil.copytree(ROOT / folder, scratch / folder)
    (scratch / "docs").mkdir()  # what a block writes into docs/ stays in the copy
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
            started = time.monotonic()
            shortened = bool(SHORTENING & set(block.markers))
            printed, comparable = run_shortened(block, scratch), not shortened
            print(f"{block.where}: {time.monotonic() - started:.1f} s")
            counts["shortened" if shortened else "run"] += 1
        elif block.kind == "output":
            assert last is not None, f"{block.where}: an output block with no command before it"
            if "rerun" in block.markers:
                started = time.monotonic()
                printed = run_shortened(last, scratch)
                print(f"{block.where} (rerun of {last.where}): {time.monotonic() - started:.1f} s")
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
    if "args" in block.markers:
        block = dataclasses.replace(block, text=f"{block.text.rstrip()} {block.markers['args']}")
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
    assert counts == tally([page], ROOT)  # what `python -m tests.docs_blocks` reports


def test_blocks_not_run_are_the_known_ones():
    """Every shell and Python block runs but these four, each with its reason: the test
    suite's own command (twice; .ci/run runs it), installing the docs extra, and
    ``ros2 bag play`` (no ROS 2 here). ``python -m tests.docs_blocks`` prints the counts."""
    skipped = not_run(PAGES, ROOT)
    pages = sorted(where.rsplit(":", 1)[0] for where, _ in skipped)
    assert pages == ["README.md", "README.md", "docs/export.md", "docs/index.md"]
    counts = tally(PAGES, ROOT)
    print(", ".join(f"{value} {key}" for key, value in counts.items()))
    assert counts["not-run"] == 4 and counts["not-compared"] == 0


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


def test_background_processes_end_with_the_block(tmp_path):
    """What a block starts in the background is ended when the block ends, whether it
    exits 0 or fails."""
    for name, last in (("ok", "true"), ("fails", "exit 3")):
        scratch = tmp_path / name
        scratch.mkdir()
        page = tmp_path / f"{name}.md"
        page.write_text(f"```bash\nsleep 300 &\necho $! > sleeper.pid\n{last}\n```\n")
        if last == "true":
            run_page(page, scratch)
        else:
            with pytest.raises(AssertionError, match="exit 3"):
                run_page(page, scratch)
        pid = (scratch / "sleeper.pid").read_text().strip()
        stat = Path(f"/proc/{pid}/stat")
        assert not stat.exists() or stat.read_text().rsplit(")", 1)[1].split()[0] == "Z"


def test_a_serving_block_is_fetched_then_stopped_by_ctrl_c(tmp_path):
    """A ``serves`` block: the URL its output names answers, then Ctrl-C ends it with 0."""
    page = tmp_path / "page.md"
    page.write_text(
        '<!-- test: serves="serving (http://\\S+)" -->\n```bash\n'
        "python -c \"import http.server as h, sys; s = h.HTTPServer(('127.0.0.1', 0), "
        "h.SimpleHTTPRequestHandler); print('serving http://127.0.0.1:%d/page.html' "
        "% s.server_port, flush=True)\n"
        'try:\n    s.serve_forever()\nexcept KeyboardInterrupt:\n    sys.exit(0)"\n```\n'
    )
    scratch = tmp_path / "scratch"
    scratch.mkdir()
    (scratch / "page.html").write_text("<html><body>served</body></html>")
    assert run_page(page, scratch)["run"] == 1
