"""Every figure in docs/ is made by scripts/docs_figures.py from a real run, and every page
that shows a figure cites the script's command for it."""

from __future__ import annotations

import re
import shutil

import pytest

from .conftest import CONFIGS, PAPER_URDF, ROOT, load_script

DOCS = ROOT / "docs"
IMAGE = re.compile(r"!\[[^\]]*\]\((?:docs/)?([\w.-]+\.png)\)")


def figures_script():
    return load_script("docs_figures")


def test_every_png_in_docs_is_made_by_the_script():
    made = {png for figure in figures_script().FIGURES.values() for png in figure.figures()}
    assert made == {path.name for path in DOCS.glob("*.png")}


def test_each_page_shows_its_figures_with_the_command():
    """Each docs page that embeds a figure names ``python scripts/docs_figures.py NAME`` of
    it, and the paper figures, view screenshot, vibration spectrum, sweep figure and
    clearance figure are each on the page that discusses them."""
    figures = figures_script().FIGURES
    maker = {png: name for name, figure in figures.items() for png in figure.figures()}
    shown = {}
    for page in sorted(DOCS.glob("*.md")):
        text = page.read_text()
        for png in IMAGE.findall(text):
            shown.setdefault(png, page.name)
            assert f"python scripts/docs_figures.py {maker[png]}" in " ".join(text.split()), (
                f"{page.name} shows {png} without the command that makes it"
            )
    assert {
        png: shown.get(png)
        for png in (
            "paper_wheel_speed.png",
            "view.png",
            "paper_vibration_psd.png",
            "sweep_gamma.png",
            "collision_clearance.png",
        )
    } == {
        "paper_wheel_speed.png": "index.md",
        "view.png": "index.md",
        "paper_vibration_psd.png": "vibration.md",
        "sweep_gamma.png": "sweeps.md",
        "collision_clearance.png": "collisions.md",
    }


def test_the_screenshot_seeks_the_player_and_is_checked():
    """The view figure is Chromium's screenshot of the run's own animation.html with the
    player seeked to 20 s (the script refuses a page whose player is elsewhere)."""
    script = figures_script()
    shot = script.FIGURES["view"].screenshot
    assert (shot.page, shot.t, shot.figure) == ("paper_eq20/animation.html", 20.0, "view.png")
    assert "configs/paper_eq20.yaml" in script.FIGURES["view"].command
    args = script.screenshot_args("chromium", shot, ROOT / "a.html", ROOT / "a.png")
    assert "--headless" in args and "--dump-dom" in args and "--window-size=1200,720" in args
    assert "v.animator.seek(TIME)" in script.SEEK_JS


@pytest.mark.skipif(shutil.which("chromium") is None, reason="chromium is absent")
def test_the_screenshot_of_a_short_run(tmp_path):
    """The script's screenshot of a 2 s paper run's animation.html at t = 1 s: Chromium
    shows the seeked player (checked by the script) and writes a PNG of the window size."""
    from mmplan.cli import main

    config = tmp_path / "paper_eq20.yaml"
    text = (CONFIGS / "paper_eq20.yaml").read_text().replace("duration: 30.0", "duration: 2.0")
    config.write_text(text.replace("../robots/", f"{PAPER_URDF.parent}/"))
    out = tmp_path / "paper_eq20"
    assert main(["run", str(config), "--out", str(out), "--quiet", "--no-figures"]) == 0
    script = figures_script()
    shot = script.Screenshot("paper_eq20/animation.html", 1.0, "view.png", (400, 300))
    script.take_screenshot(shot, out / "animation.html", tmp_path / "view.png")
    png = (tmp_path / "view.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert (int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")) == (400, 300)
