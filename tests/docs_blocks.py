"""The code blocks of README.md and docs/*.md, and what running them must print.

Each fenced block is classified by its language and by the ``<!-- test: ... -->`` markers on
the lines just before it (blank lines between are allowed):

- ``bash`` / ``sh`` / ``console`` and ``python`` blocks are run, in page order, in one
  scratch copy of the repository's ``configs/``, ``robots/`` and ``scripts/`` per page
  (``cwd`` there, with an empty ``docs/``, so every ``out/...`` lands in the copy), each in a
  process group of its own that is ended after it (what it started in the background
  too); a ``console`` block's ``$ `` prompts are stripped.
- a ``text`` block is the output of the nearest run block before it on the page: what that
  block printed must equal it, line by line (trailing spaces ignored).

Markers (keys separated by spaces, values in double quotes where they hold spaces):

- ``not-run reason="..."``: a run block that is shown but not run (the reason is
  required); a ``text`` block after it is not compared either.
- ``strip-setup``: a shell block that starts by creating a virtual environment and
  installing mmplan runs only the command after its last ``pip install ... &&`` (the tests
  already run in an installed environment).
- ``duration=SECONDS``: a shortened run: before the block, every task file in the copy's
  ``configs/`` gets ``simulation.duration`` = SECONDS (restored after the block). The
  printed output of a shortened block is not compared.
- ``args="ARGS"``: a shortened run of a shell block of one command: ARGS are appended
  to it (an explicit override, such as the benchmark's ``--quick``); its printed output
  is not compared.
- ``serves="REGEX"``: a shell block that serves until Ctrl-C: once its output matches
  REGEX, the URL in the first group must answer HTTP 200 with a page, then Ctrl-C (SIGINT
  to the block's process group) must end it with exit 0 (mmplan's status for a view
  served until Ctrl-C) and leave none of its processes running.
- ``port=NUMBER``: the block runs with a free port of 127.0.0.1 in place of every
  NUMBER in it (runs beside each other never collide), and NUMBER is put back in what it
  printed before comparing.
- ``speed-dependent="REGEX"``: on a ``text`` block, every match of REGEX (Python syntax)
  is replaced by ``<*>`` in both the shown and the printed text before comparing: numbers
  that depend on the machine's speed or size (timings, ports, worker counts).
- ``rerun``: on a ``text`` block: run the previous run block again and compare its output
  with this one.
- ``module=NAME``: a ``python`` block that is a module's source: it is imported as NAME
  (relative imports resolve in NAME's package) instead of run as a script.
- ``shown``: a ``text`` block that is not an output (a synopsis, a quoted file).
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass, field
from pathlib import Path

RUN_LANGUAGES = {"bash": "shell", "sh": "shell", "console": "shell", "python": "python"}
MARKER = re.compile(r"^<!--\s*test:(.*?)-->\s*$")
FENCE = re.compile(r"^```([\w-]*)\s*$")
SETUP = re.compile(r"^.*pip install [^&]*&&\s*")
#: Markers that shorten a run (its output is then not compared).
SHORTENING = {"duration", "args"}


@dataclass
class Block:
    """One fenced block of a page: ``kind`` is ``shell``, ``python``, ``output`` or
    ``other``; ``line`` its fence's 1-based line number."""

    page: str
    line: int
    language: str
    text: str
    markers: dict[str, str] = field(default_factory=dict)

    @property
    def kind(self) -> str:
        if self.language in RUN_LANGUAGES:
            return RUN_LANGUAGES[self.language]
        if self.language == "text" and "shown" not in self.markers:
            return "output"
        return "other"

    @property
    def where(self) -> str:
        return f"{self.page}:{self.line}"

    def command(self) -> str:
        """The code to run, after ``strip-setup`` and console prompts."""
        text = self.text
        if self.language == "console":
            text = "\n".join(line[2:] for line in text.splitlines() if line.startswith("$ "))
        if "strip-setup" in self.markers:
            text = SETUP.sub("", text, count=1)
        return text


def parse_markers(text: str) -> dict[str, str]:
    """``a b=1 c="x y"`` -> {"a": "", "b": "1", "c": "x y"}."""
    markers = {}
    for token in shlex.split(text):
        key, _, value = token.partition("=")
        markers[key] = value
    return markers


def blocks(text: str, page: str) -> list[Block]:
    """The fenced blocks of a Markdown page, each with the markers just before it."""
    found, pending, lines = [], {}, text.splitlines()
    i = 0
    while i < len(lines):
        marker, fence = MARKER.match(lines[i]), FENCE.match(lines[i])
        if marker:
            pending.update(parse_markers(marker.group(1)))
        elif fence:
            start, body = i, []
            i += 1
            while i < len(lines) and not lines[i].startswith("```"):
                body.append(lines[i])
                i += 1
            found.append(Block(page, start + 1, fence.group(1), "\n".join(body), pending))
            pending = {}
        elif lines[i].strip():
            pending = {}  # a marker applies to the block right after it
        i += 1
    return found


def check_markers(block: Block) -> None:
    """Refuse a marker that does not fit its block (a typo would silently do nothing)."""
    allowed = {
        "shell": {"not-run", "reason", "strip-setup", "duration", "args", "serves", "port"},
        "python": {"not-run", "reason", "duration", "module", "port"},
        "output": {"speed-dependent", "rerun"},
        "other": {"shown"},
    }[block.kind]
    unknown = set(block.markers) - allowed
    if unknown:
        raise ValueError(
            f"{block.where}: marker(s) {sorted(unknown)} do not apply to a "
            f"{block.language or 'plain'} block"
        )
    if "not-run" in block.markers and not block.markers.get("reason"):
        raise ValueError(f'{block.where}: not-run needs reason="..."')


def normalise(text: str, pattern: str | None) -> list[str]:
    """Lines without trailing spaces or blank ends, speed-dependent parts as ``<*>``."""
    if pattern:
        text = re.sub(pattern, "<*>", text)
    return [line.rstrip() for line in text.strip("\n").splitlines()]


def compare(shown: Block, printed: str) -> str | None:
    """None when ``printed`` is what ``shown`` shows, else a readable difference."""
    pattern = shown.markers.get("speed-dependent")
    want, got = normalise(shown.text, pattern), normalise(printed, pattern)
    if want == got:
        return None
    import difflib

    diff = "\n".join(difflib.unified_diff(want, got, "shown in the docs", "printed", lineterm=""))
    return f"{shown.where}: the output differs from the docs\n{diff}"


def set_duration(configs: Path, seconds: str) -> dict[Path, str]:
    """Give every task file in ``configs`` ``simulation.duration: seconds``; returns the
    original texts (to restore)."""
    import yaml

    originals = {}
    for path in sorted(configs.glob("*.yaml")):
        text = path.read_text()
        data = yaml.safe_load(text)
        if isinstance(data, dict) and isinstance(data.get("simulation"), dict):
            originals[path] = text
            data["simulation"]["duration"] = float(seconds)
            path.write_text(yaml.safe_dump(data, sort_keys=False))
    return originals


def tally(pages: list[Path], root: Path) -> dict[str, int]:
    """What the docs-examples test does with the blocks of ``pages``, counted from their
    markers: run blocks run in full, shortened or not run; outputs compared or not."""
    counts = {"run": 0, "shortened": 0, "not-run": 0, "compared": 0, "not-compared": 0}
    for page in pages:
        comparable = False
        for block in blocks(page.read_text(), str(page.relative_to(root))):
            if block.kind in ("shell", "python"):
                if "not-run" in block.markers:
                    counts["not-run"] += 1
                elif SHORTENING & set(block.markers):
                    counts["shortened"] += 1
                else:
                    counts["run"] += 1
                comparable = not ({"not-run", *SHORTENING} & set(block.markers))
            elif block.kind == "output":
                counts["compared" if comparable else "not-compared"] += 1
    return counts


def not_run(pages: list[Path], root: Path) -> list[tuple[str, str]]:
    """(page:line, reason) of every block shown but not run."""
    return [
        (block.where, block.markers["reason"])
        for page in pages
        for block in blocks(page.read_text(), str(page.relative_to(root)))
        if block.kind in ("shell", "python") and "not-run" in block.markers
    ]


def main() -> None:
    """``python -m tests.docs_blocks``: the counts, and each block not run with its reason."""
    root = Path(__file__).resolve().parents[1]
    pages = [root / "README.md", *sorted((root / "docs").glob("*.md"))]
    counts = tally(pages, root)
    print(", ".join(f"{value} {key}" for key, value in counts.items()))
    for where, reason in not_run(pages, root):
        print(f"not run: {where}: {reason}")


if __name__ == "__main__":
    main()
