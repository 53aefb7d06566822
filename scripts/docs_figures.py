#!/usr/bin/env python
"""Make the figures of the documentation from real runs, and say which command makes each.

    python scripts/docs_figures.py            # every figure, into docs/
    python scripts/docs_figures.py --list     # the figures and their commands only
    python scripts/docs_figures.py sweep      # only the figures of one command

Each figure of docs/ is a file that an mmplan command writes; this script runs the command
(outputs under out/docs-figures/) and copies the file into docs/. The pages cite the same
commands. docs/view.png is a browser screenshot of the paper run's ``animation.html`` at
t = 20 s (``mmplan run configs/paper_eq20.yaml --out out/paper_eq20``, then open
``out/paper_eq20/animation.html``), taken by hand: it is listed, not remade.
"""

from __future__ import annotations

import argparse
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = Path("out/docs-figures")

#: name -> (command, {file the command writes: figure in docs/})
FIGURES: dict[str, tuple[str, dict[str, str]]] = {
    "paper": (
        f"mmplan compare configs/paper_eq13.yaml configs/paper_eq20.yaml --out {OUT}/paper "
        "--no-animation",
        {
            "paper/figures/wheel_speed.png": "paper_wheel_speed.png",
            "paper/figures/manipulability.png": "paper_manipulability.png",
            "paper/figures/tracking_error_log.png": "paper_tracking_error_log.png",
            "paper/figures/plane.png": "paper_plane.png",
        },
    ),
    "vibration": (
        f"mmplan vibration configs/paper_eq13.yaml configs/paper_eq20.yaml --out {OUT}/vibration",
        {
            "vibration/figures/vibration_time.png": "paper_vibration_time.png",
            "vibration/figures/vibration_psd.png": "paper_vibration_psd.png",
        },
    ),
    "sweep": (
        "mmplan sweep configs/paper_eq20.yaml --set generator.gamma=0.1,0.3,1,3,10 "
        f"--set 'initial_state.q.theta=linspace(0,2*pi,8)' --out {OUT}/sweep",
        {"sweep/figures/sweep_generator_gamma.png": "sweep_gamma.png"},
    ),
}


def make(name: str) -> None:
    command, files = FIGURES[name]
    print(f"$ {command}", flush=True)
    subprocess.run(shlex.split(command), cwd=ROOT, check=True)
    for produced, figure in files.items():
        shutil.copyfile(ROOT / OUT / produced, ROOT / "docs" / figure)
        print(f"  {OUT / produced} -> docs/{figure}")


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
            command, files = FIGURES[name]
            print(f"{', '.join(files.values())}:\n  {command}")
        else:
            make(name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
