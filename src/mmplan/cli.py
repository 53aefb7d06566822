"""Command line entry point: ``mmplan <command> ...`` (see ``mmplan --help``).

Exit status (:mod:`mmplan.exit_codes`): 0 success, 2 invalid input, 3 a run that diverged
or hit a singularity (its files are still written), 1 an unexpected internal error,
128 + N for a run ended by signal N: 130 Ctrl-C (SIGINT), 143 SIGTERM, 129 SIGHUP (the
terminal closed). The three signals are handled alike, here and nowhere else: the
command stops, removes what it had not finished writing (see :mod:`mmplan.output`) and
stops the viewer server it started (a view served until Ctrl-C ends with 0).

Only the module of the command given is imported (``mmplan --version`` imports none),
and those modules import their heavy dependencies (matplotlib, meshcat, numba kernels,
scipy) inside the functions that use them, so start-up stays short.
"""

from __future__ import annotations

import sys


def _quiet_interrupt_hook(previous=sys.excepthook):
    """An excepthook that reports a KeyboardInterrupt escaping before :func:`main` runs
    (Ctrl-C while this module's imports load) as one line, not a traceback."""

    def hook(kind, value, traceback) -> None:
        if issubclass(kind, KeyboardInterrupt):
            print("interrupted", file=sys.stderr)
            return
        previous(kind, value, traceback)

    return hook


sys.excepthook = _quiet_interrupt_hook()

import argparse  # noqa: E402
import contextlib  # noqa: E402
import errno  # noqa: E402
import importlib  # noqa: E402
import os  # noqa: E402
import signal  # noqa: E402
import types  # noqa: E402
import warnings  # noqa: E402
from collections.abc import Sequence  # noqa: E402
from typing import Any  # noqa: E402

from . import __version__, interrupts  # noqa: E402
from .commands import COMMAND_MODULES  # noqa: E402
from .exceptions import MmplanError  # noqa: E402
from .exit_codes import EXIT_INVALID, EXIT_OK, EXIT_SIGNAL_BASE  # noqa: E402
from .interrupts import Stopped, install_signal_handlers  # noqa: E402

#: errno values of a full disk or file-size limit (reported as exit 2, not a traceback).
DISK_FULL = tuple(getattr(errno, n) for n in ("ENOSPC", "EFBIG", "EDQUOT") if hasattr(errno, n))


def _command_of(argv: Sequence[str]) -> str | None:
    """The subcommand named in ``argv`` (its first argument not an option), else None."""
    for arg in argv:
        if not arg.startswith("-"):
            return arg
    return None


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The argparse parser with every registered subcommand; given ``argv``, only the
    subcommand it names (none for a bare ``--version``), so that only that command's
    module is imported."""
    parser = argparse.ArgumentParser(
        prog="mmplan",
        description="Whole-body motion planning for mobile manipulators "
        "(Pajak 2015, Eqs. (13) and (20)).",
    )
    parser.add_argument("--version", action="version", version=f"mmplan {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    names: Sequence[str] = COMMAND_MODULES
    if argv is not None:
        command = _command_of(argv)
        if command in COMMAND_MODULES:
            names = [command]
        elif command is None and "--version" in argv and not {"-h", "--help"} & set(argv):
            names = []
    for name in names:
        module = importlib.import_module(f".commands.{name}", __package__)
        module.add_parser(sub).set_defaults(handler=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI in-process; returns the exit status. Called without ``argv`` (as the
    ``mmplan`` program, which exits next) it also :func:`exits_soon`."""
    as_program = argv is None
    argv = list(sys.argv[1:] if argv is None else argv)
    if as_program:
        # pydantic reads every installed distribution's entry points for its plugins
        # when it builds its first validator (tens of ms of a validate); mmplan's task
        # file schema uses none
        os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
    previous = install_signal_handlers() if threading_is_main() else {}
    try:
        with warnings.catch_warnings():
            # numpy / scipy floating-point warnings are not for the user: a run that
            # overflows is reported as diverged, with the time it happened.
            warnings.simplefilter("ignore", RuntimeWarning)
            try:
                entry = _verdict_entry(argv) if as_program else None
                replayed = _replay(entry)
                if replayed is not None:  # a validate of files unchanged since it passed
                    return replayed
                with _collector_paused(as_program):
                    args = build_parser(argv).parse_args(argv)  # imports the command's modules
                if previous:
                    interrupts.raise_if_received()  # a stop an import swallowed (trimesh)
                with _recording(entry) as done:
                    code = int(args.handler(args))
                    stopped_meanwhile = bool(previous) and interrupts.received() is not None
                    done.code = None if stopped_meanwhile else code
                return code
            except Exception as exc:
                signum = interrupts.received() if previous else None
                if signum is None:
                    raise
                # a library rewrapped the stop signal's exception (pydantic-core: a
                # SchemaError while it built the task file schema): it is still a stop
                raise interrupts.exception_for(signum) from exc
    except MmplanError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INVALID
    except Stopped as exc:
        name = signal.Signals(exc.signum).name
        print(f"stopped by {name}; nothing half-written was left", file=sys.stderr)
        return stopped(EXIT_SIGNAL_BASE + exc.signum, as_program)
    except KeyboardInterrupt:
        print("interrupted; nothing half-written was left", file=sys.stderr)
        return stopped(EXIT_SIGNAL_BASE + signal.SIGINT, as_program)
    except BrokenPipeError:  # e.g. `mmplan info --json | head`: the reader left
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # no second error when Python flushes stdout
        return EXIT_OK
    except OSError as exc:
        if exc.errno not in DISK_FULL:
            raise
        # a full disk anywhere (an output file, numba's kernel cache): what was being
        # built has been removed on the way out; say so, exit 2, no traceback
        where = f" {exc.filename}" if exc.filename else ""
        print(f"error: cannot write{where}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_INVALID
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)  # type: ignore[arg-type]
        interrupts.forget_received()
        if as_program:
            exits_soon()


def _verdict_entry(argv: Sequence[str]) -> str | None:
    """The stored-verdict entry of ``argv`` (:func:`mmplan.verdicts.entry_path`), or None.
    Only a plain ``validate FILE`` has one: any other command line is answered None
    without importing :mod:`mmplan.verdicts` (hashlib, json), which nothing else uses."""
    if len(argv) != 2 or argv[0] != "validate":
        return None
    from . import verdicts

    return verdicts.entry_path(argv)


def _replay(entry: str | None) -> int | None:
    """:func:`mmplan.verdicts.replay` of ``entry`` (None: no verdict to replay)."""
    if entry is None:
        return None
    from . import verdicts

    return verdicts.replay(entry)


def _recording(entry: str | None) -> contextlib.AbstractContextManager[Any]:
    """:func:`mmplan.verdicts.recording` of ``entry``; None records nothing (the block
    still sets ``code`` on what it yields)."""
    if entry is None:
        return contextlib.nullcontext(types.SimpleNamespace(code=None))
    from . import verdicts

    return verdicts.recording(entry)


def stopped(code: int, as_program: bool) -> int:
    """``code`` for a command a stop signal ended (its cleanup done). As the ``mmplan``
    program, with kernels still compiling in a worker thread (the signal came during a
    cold-cache compile: :func:`mmplan.interrupts.run_interruptibly`), exit now with
    ``code``: the compile would hold the interpreter's shutdown for tens of seconds,
    and nothing is left to write (every output was written or removed on the way out).
    """
    if as_program and interrupts.busy():
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(OSError, ValueError):
                stream.flush()
        os._exit(code)
    return code


@contextlib.contextmanager
def _collector_paused(as_program: bool):
    """As the ``mmplan`` program: no garbage collection while the command's modules
    import (their objects live as long as the process; collecting on the way costs a
    few percent of a ``mmplan validate``), then :func:`gc.freeze` them, so that later
    collections do not walk them either. In-process (``main(argv)``) nothing changes."""
    import gc

    if not as_program or not gc.isenabled():
        yield
        return
    gc.disable()
    try:
        yield
    finally:
        gc.freeze()
        gc.enable()


def exits_soon() -> None:
    """Prepare a process that is about to exit: :func:`gc.freeze` moves every object left
    (the Pinocchio model, pydantic schemas, numpy arrays) out of the collector's sight, so
    the interpreter's final collection does not walk them -- about 40 ms of a 0.4 s
    ``mmplan validate``. Objects are still freed as usual; every output file is written
    and closed by then (``with`` blocks), so nothing waits on a finaliser. Not called
    in-process (``main(argv)`` from tests or a notebook), where garbage must be collected.
    """
    import gc

    gc.freeze()


def threading_is_main() -> bool:
    """Whether this is the main thread (signal handlers can only be set there)."""
    import threading

    return threading.current_thread() is threading.main_thread()


if __name__ == "__main__":
    sys.exit(main())
