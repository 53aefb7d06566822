"""Verdicts of ``mmplan validate``, kept so that a task file checked before and changed
in nothing it depends on is answered without importing numpy, Pinocchio or pydantic.

A ``mmplan validate FILE`` that succeeds (exit 0) records, while it runs, everything its
verdict could depend on, and stores it with what it printed, in the user's cache folder
(``$XDG_CACHE_HOME/mmplan/validate``, default ``~/.cache/mmplan/validate``):

- the command line, the working folder, the Python interpreter, ``sys.path`` and the
  environment (all of it but the shell's bookkeeping :data:`VOLATILE_ENV`): they name
  the entry;
- every path the command opened, looked up or listed (Python's ``open`` and directory
  listing audit events, and ``os.stat`` / ``os.lstat``, which ``Path.is_file`` and the
  like call; mmplan looks a file up before compiled code reads it, a mesh before coal
  loads it, a URDF before Pinocchio does): a file by its size, modification time and
  SHA-256 of its content, a missing one as missing, a listed folder by its names;
- every module loaded (its file's size and modification time: the code that ran).

A later ``mmplan validate FILE`` with the same name checks all of that again, reading
and hashing each file, and prints the stored lines if nothing differs; anything that
differs (one byte of the URDF, a new file where a path was looked up, an upgraded
library) runs the whole validation again. Errors are never stored: a task file with an
error is validated every time. ``mmplan validate --no-cache FILE`` neither reads nor
stores a verdict. Only the ``mmplan`` program keeps verdicts (not :func:`mmplan.cli.main`
called in-process, where a test or a notebook may have changed the registries).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import stat
import sys
from collections.abc import Iterator, Sequence
from typing import Any

#: Environment variables left out of an entry's name (a shell sets them per prompt).
VOLATILE_ENV = frozenset({"_", "OLDPWD", "PWD", "SHLVL"})

#: Path prefixes not recorded (kernel interfaces, not files of the task).
SKIPPED = ("/proc/", "/dev/", "/sys/")

#: Format of an entry (a new one makes older entries misses).
FORMAT = 1

#: Most entries kept (the least recently stored go first).
MAX_ENTRIES = 256

#: ``open`` flags of a file opened to be written.
WRITE_FLAGS = os.O_WRONLY | os.O_RDWR | os.O_CREAT | os.O_APPEND | os.O_TRUNC

_lstat = os.lstat  # the real one, while recording replaces os.lstat


def entry_path(argv: Sequence[str]) -> str | None:
    """The entry file of ``argv`` (``["validate", FILE]``, nothing else), or None."""
    if len(argv) != 2 or argv[0] != "validate" or argv[1].startswith("-"):
        return None
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    env = sorted((k, v) for k, v in os.environ.items() if k not in VOLATILE_ENV)
    try:
        cwd = os.getcwd()
    except OSError:
        return None
    name = json.dumps([FORMAT, list(argv), cwd, sys.executable, sys.version, sys.path, env])
    digest = hashlib.sha256(name.encode("utf-8", "surrogateescape")).hexdigest()[:32]
    return os.path.join(base, "mmplan", "validate", digest + ".json")


def replay(path: str | None) -> int | None:
    """Print the stored verdict of entry ``path`` (:func:`entry_path`) and return its exit
    status (0) when every file and module it recorded is as it was; None otherwise
    (validate it)."""
    entry = _read_entry(path) if path else None
    if entry is None or not _unchanged(entry):
        return None
    streams = {"stdout": sys.stdout, "stderr": sys.stderr}
    for stream, text in entry["output"]:
        streams[stream].write(text)
    return 0


def _read_entry(path: str) -> dict[str, Any] | None:
    """The entry at ``path``, if it is this user's own readable file of this format."""
    try:
        with open(path, "rb") as handle:
            if os.fstat(handle.fileno()).st_uid != os.getuid():
                return None
            entry = json.loads(handle.read())
    except (OSError, ValueError):
        return None
    return entry if isinstance(entry, dict) and entry.get("format") == FORMAT else None


def _unchanged(entry: dict[str, Any]) -> bool:
    """Whether every module file and every dependency of ``entry`` is as recorded."""
    for path, size, mtime in entry["modules"]:
        try:
            info = os.stat(path)
        except OSError:
            return False
        if info.st_size != size or info.st_mtime_ns != mtime:
            return False
    listed = set(entry["listed"])
    return all(state(path, path in listed) == seen for path, seen in entry["paths"].items())


def state(path: str, listed: bool = False) -> list[Any]:
    """What a path is now: ``["missing"]``, ``["file", size, mtime_ns, sha256]``,
    ``["dir"]`` (with ``listed``: ``["dir", names]``), ``["link", target]`` or
    ``["other", mode]``."""
    try:
        info = os.lstat(path)
    except OSError:
        return ["missing"]
    if stat.S_ISLNK(info.st_mode):
        try:
            return ["link", os.readlink(path)]
        except OSError:
            return ["missing"]
    if stat.S_ISDIR(info.st_mode):
        if not listed:
            return ["dir"]
        try:
            return ["dir", sorted(os.listdir(path))]
        except OSError:
            return ["missing"]
    if not stat.S_ISREG(info.st_mode):
        return ["other", info.st_mode]
    digest = hashlib.sha256()
    try:
        with open(path, "rb") as handle:
            while block := handle.read(1 << 20):
                digest.update(block)
    except OSError:
        return ["missing"]
    return ["file", info.st_size, info.st_mtime_ns, digest.hexdigest()]


class _Recorder:
    """The paths a command touches, from Python's audit events and ``os.stat`` calls."""

    def __init__(self) -> None:
        self.active = False
        self.paths: dict[str, tuple[int, int] | None] = {}  # (size, mtime_ns) first seen
        self.listed: set[str] = set()
        self.written: set[str] = set()  # files and folders the command itself made
        self.output: list[list[str]] = []

    def note(self, path: Any, listed: bool = False, written: bool = False) -> None:
        if not self.active or isinstance(path, int):
            return  # (a file descriptor: its file was noted when it was opened)
        try:
            text = os.path.abspath(os.fsdecode(path))
        except (TypeError, ValueError):
            return
        if text.startswith(SKIPPED) or "/__pycache__/" in text:
            return
        if listed:
            self.listed.add(text)
        if written:
            self.written.add(text)
        if text not in self.paths:
            try:
                info = _lstat(text)
                self.paths[text] = (info.st_size, info.st_mtime_ns)
            except OSError:
                self.paths[text] = None

    def audit(self, event: str, args: tuple) -> None:
        if not self.active:
            return
        if event == "open":
            mode, flags = args[1], args[2]
            writes = any(c in mode for c in "wax+") if isinstance(mode, str) else False
            flags = flags if isinstance(flags, int) else 0
            self.note(args[0], written=writes or bool(flags & WRITE_FLAGS))
        elif event in ("os.mkdir", "os.rename"):
            self.note(args[1] if event == "os.rename" else args[0], written=True)
        elif event in ("os.listdir", "os.scandir"):
            self.note(args[0] if args and args[0] is not None else ".", listed=True)


_RECORDER = _Recorder()
_HOOKED: list[bool] = []  # whether the audit hook is installed in this process


class _Tee:
    """A text stream that also records what is written to it."""

    def __init__(self, stream: Any, name: str, output: list[list[str]]) -> None:
        self._stream, self._name, self._output = stream, name, output

    def write(self, text: str) -> int:
        self._output.append([self._name, text])
        return self._stream.write(text)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


@contextlib.contextmanager
def recording(path: str | None) -> Iterator[Any]:
    """Record what the command touches and prints while the block runs; the block sets
    ``code`` on the yielded object, and an exit status of 0 stores the verdict at entry
    ``path`` (:func:`entry_path`, computed before the command's modules were imported).
    ``path`` None records nothing."""
    outcome = _Outcome()
    if path is None:
        yield outcome
        return
    recorder = _RECORDER
    if not _HOOKED:
        sys.addaudithook(recorder.audit)  # for the process's life (idle once recorded)
        _HOOKED.append(True)
    real = {"stat": os.stat, "lstat": os.lstat}

    def traced(name: str) -> Any:
        def call(target: Any, *args: Any, **kwargs: Any) -> Any:
            recorder.note(target)
            return real[name](target, *args, **kwargs)

        return call

    saved = sys.stdout, sys.stderr
    recorder.active = True
    os.stat, os.lstat = traced("stat"), traced("lstat")
    sys.stdout = _Tee(sys.stdout, "stdout", recorder.output)
    sys.stderr = _Tee(sys.stderr, "stderr", recorder.output)
    try:
        yield outcome
    finally:
        recorder.active = False
        os.stat, os.lstat = real["stat"], real["lstat"]  # type: ignore[assignment]
        sys.stdout, sys.stderr = saved
    if outcome.code == 0:
        store(path, recorder)


class _Outcome:
    code: int | None = None


def store(path: str, recorder: _Recorder) -> None:
    """Write the verdict ``recorder`` saw to ``path``, unless a file it recorded changed
    while the command ran (or the cache folder cannot be written: then nothing is kept)."""
    modules = _module_files()
    known = {m[0] for m in modules}
    paths: dict[str, list[Any]] = {}
    for name, first in recorder.paths.items():
        if name in known:
            continue  # a module's file: in ``modules``
        now = state(name, name in recorder.listed)
        seen = None if now[0] == "missing" else (now[1], now[2]) if now[0] == "file" else ()
        changed = first is None and seen is not None or now[0] == "file" and first != seen
        if changed and name not in recorder.written:
            return  # it appeared or changed while it was being read: keep nothing
        paths[name] = now
    entry = {
        "format": FORMAT,
        "modules": modules,
        "paths": paths,
        "listed": sorted(recorder.listed),
        "output": recorder.output,
    }
    folder = os.path.dirname(path)
    temporary = f"{path}.{os.getpid()}.tmp"
    try:
        os.makedirs(folder, mode=0o700, exist_ok=True)
        with open(temporary, "w", encoding="utf-8") as handle:
            json.dump(entry, handle)
        os.replace(temporary, path)
    except BaseException as exc:  # a full disk, a stop signal: no half-written entry
        with contextlib.suppress(OSError):
            os.remove(temporary)
        if isinstance(exc, OSError):
            return
        raise
    _prune(folder)


def _prune(folder: str) -> None:
    """Remove the oldest entries of ``folder`` beyond :data:`MAX_ENTRIES`."""
    with contextlib.suppress(OSError):
        with os.scandir(folder) as listing:
            found = [(e.stat().st_mtime_ns, e.path) for e in listing if e.name.endswith(".json")]
        for _, old in sorted(found)[:-MAX_ENTRIES]:
            with contextlib.suppress(OSError):
                os.remove(old)


def _module_files() -> list[list[Any]]:
    """``[path, size, mtime_ns]`` of the file of every loaded module."""
    files = []
    for module in list(sys.modules.values()):
        name = getattr(module, "__file__", None)
        if not isinstance(name, str):
            continue
        try:
            info = os.stat(name)
        except OSError:
            continue
        files.append([os.path.abspath(name), info.st_size, info.st_mtime_ns])
    return sorted(files)


__all__ = ["entry_path", "recording", "replay", "state", "store"]
