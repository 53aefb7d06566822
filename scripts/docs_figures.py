#!/usr/bin/env python
"""Make the figures of the documentation from real runs, and say which command makes each.

    python scripts/docs_figures.py            # every figure, into docs/
    python scripts/docs_figures.py --list     # the figures and their commands only
    python scripts/docs_figures.py sweep      # only the figures of one command

Each figure of docs/ is a file that an mmplan command writes; this script runs the command
(outputs under out/docs-figures/) and copies the file into docs/. The pages cite the same
commands. docs/view.png is a screenshot of the paper run's ``animation.html`` at t = 20 s in
Debian's headless Chromium (WebGL in software): a copy of the page with a script that
pauses meshcat's animation player and seeks it to t = 20 s; Chromium also writes the page
as it stands after its scripts ran, and the script checks that the player is at 20 s.
"""

from __future__ import annotations

import argparse
import re
import shlex
import shutil
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = Path("out/docs-figures")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-dev-shm-usage",  # containers often have a small /dev/shm
    "--disable-background-networking",
    "--no-first-run",
    "--hide-scrollbars",
    "--virtual-time-budget=5000",  # [ms] of page time for the scene to load and render
]

#: Pauses meshcat's player of an mmplan page and seeks it to TIME [s] (the clip's time is
#: the plan's time); marks the body with the time the player is at, for the check.
SEEK_JS = """<script>
(function () {
  const v = window.viewer;
  if (!window.mmplanReady || !v || v.animator.actions.length === 0) return;
  v.animator.pause();
  v.animator.seek(TIME);
  document.body.setAttribute("data-mmplan-time", String(v.animator.actions[0].time));
})();
</script>
"""


@dataclass(frozen=True)
class Screenshot:
    """A browser screenshot of ``page`` (a file the command writes) at plan time ``t`` [s]."""

    page: str
    t: float
    figure: str
    size: tuple[int, int] = (1200, 720)  # [px]


@dataclass(frozen=True)
class Figure:
    """A command and the figures it makes: ``files`` maps a file it writes (under OUT) to
    the figure in docs/."""

    command: str
    files: dict[str, str] = field(default_factory=dict)
    screenshot: Screenshot | None = None

    def figures(self) -> list[str]:
        return [*self.files.values(), *([self.screenshot.figure] if self.screenshot else [])]


FIGURES: dict[str, Figure] = {
    "paper": Figure(
        f"mmplan compare configs/paper_eq13.yaml configs/paper_eq20.yaml --out {OUT}/paper "
        "--no-animation",
        {
            "paper/figures/wheel_speed.png": "paper_wheel_speed.png",
            "paper/figures/manipulability.png": "paper_manipulability.png",
            "paper/figures/tracking_error_log.png": "paper_tracking_error_log.png",
            "paper/figures/plane.png": "paper_plane.png",
        },
    ),
    "view": Figure(
        f"mmplan run configs/paper_eq20.yaml --out {OUT}/paper_eq20 --no-figures",
        screenshot=Screenshot("paper_eq20/animation.html", 20.0, "view.png"),
    ),
    "vibration": Figure(
        f"mmplan vibration configs/paper_eq13.yaml configs/paper_eq20.yaml --out {OUT}/vibration",
        {
            "vibration/figures/vibration_time.png": "paper_vibration_time.png",
            "vibration/figures/vibration_psd.png": "paper_vibration_psd.png",
        },
    ),
    "sweep": Figure(
        "mmplan sweep configs/paper_eq20.yaml --set generator.gamma=0.1,0.3,1,3,10 "
        f"--set 'initial_state.q.theta=linspace(0,2*pi,8)' --out {OUT}/sweep",
        {"sweep/figures/sweep_generator_gamma.png": "sweep_gamma.png"},
    ),
    "clearance": Figure(
        f"mmplan run configs/z1_table_post_eq20.yaml --out {OUT}/z1_table_post --no-animation",
        {"z1_table_post/figures/clearance.png": "collision_clearance.png"},
    ),
}


def chromium() -> str:
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if found is None:
        sys.exit("docs_figures: chromium is not on PATH (apt-get install chromium)")
    return found


def screenshot_args(browser: str, shot: Screenshot, html: Path, png: Path) -> list[str]:
    width, height = shot.size
    return [
        browser,
        *CHROMIUM_ARGS,
        f"--window-size={width},{height}",
        f"--screenshot={png}",
        "--dump-dom",
        html.resolve().as_uri(),
    ]


def take_screenshot(shot: Screenshot, page: Path, target: Path) -> None:
    """Write ``target``: ``page`` with SEEK_JS, shot by Chromium; exit if the player was
    not at ``shot.t`` when the page was shot."""
    text = page.read_text()
    end = text.rindex("</body>")
    html = page.with_name(f"{page.stem}_at_{shot.t:g}s.html")
    html.write_text(text[:end] + SEEK_JS.replace("TIME", repr(shot.t)) + text[end:])
    png = html.with_suffix(".png")
    png.unlink(missing_ok=True)
    args = screenshot_args(chromium(), shot, html, png)
    print(f"$ {shlex.join(args)}", flush=True)
    done = subprocess.run(args, capture_output=True, text=True, timeout=120, check=True)
    seen = re.search(r'data-mmplan-time="([^"]+)"', done.stdout)
    if seen is None or abs(float(seen.group(1)) - shot.t) > 1e-9 or not png.is_file():
        sys.exit(f"docs_figures: {html} did not show t = {shot.t} s (player at {seen})")
    shutil.copyfile(png, target)
    print(f"  {png} (t = {shot.t:g} s) -> {target}")


def make(name: str) -> None:
    figure = FIGURES[name]
    print(f"$ {figure.command}", flush=True)
    subprocess.run(shlex.split(figure.command), cwd=ROOT, check=True)
    for produced, target in figure.files.items():
        shutil.copyfile(ROOT / OUT / produced, ROOT / "docs" / target)
        print(f"  {OUT / produced} -> docs/{target}")
    if figure.screenshot is not None:
        shot = figure.screenshot
        take_screenshot(shot, ROOT / OUT / shot.page, ROOT / "docs" / shot.figure)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", help=f"of {', '.join(FIGURES)}; default: all")
    parser.add_argument("--list", action="store_true", help="print the commands only")
    args = parser.parse_args(argv)
    unknown = set(args.names) - set(FIGURES)
    if unknown:
        parser.error(f"unknown figure(s) {sorted(unknown)}; known: {', '.join(FIGURES)}")
    for name in args.names or FIGURES:
        if args.list:
            figure = FIGURES[name]
            shot = figure.screenshot
            then = f"\n  then Chromium at t = {shot.t:g} s of {OUT / shot.page}" if shot else ""
            print(f"{', '.join(figure.figures())}:\n  {figure.command}{then}")
        else:
            make(name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
