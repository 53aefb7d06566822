"""Command line entry point: ``mmplan <command> ...`` (see ``mmplan --help``).

Exit status: 0 success, 2 invalid input, 3 a run that diverged or hit a singularity
(its files are still written), 1 an unexpected internal error, 130 interrupted.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from . import __version__
from .commands import COMMAND_MODULES
from .commands.common import EXIT_INVALID, EXIT_OK
from .exceptions import MmplanError


def build_parser() -> argparse.ArgumentParser:
    """The argparse parser with every registered subcommand."""
    parser = argparse.ArgumentParser(
        prog="mmplan",
        description="Whole-body motion planning for mobile manipulators "
        "(Pajak 2015, Eqs. (13) and (20)).",
    )
    parser.add_argument("--version", action="version", version=f"mmplan {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMAND_MODULES:
        module = importlib.import_module(f".commands.{name}", __package__)
        module.add_parser(sub).set_defaults(handler=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI in-process; returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.handler(args))
    except MmplanError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INVALID
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `mmplan info --json | head`: the reader left
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # no second error when Python flushes stdout
        return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
