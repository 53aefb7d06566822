"""Writing output all-or-nothing: whole output folders, and single files.

**Output folders** (``mmplan run``, ``compare``, ``vibration``, ``plot``, ``example``,
``export --format rosbag2``; any new command that writes a folder should do the same)
are built with :func:`output_folder`::

    from mmplan.output import output_folder
    from mmplan.run_folder import write_run

    with output_folder(out) as folder:       # an empty temporary sibling of `out`
        ...plan...
        write_run(folder, result, summary, config_text)
        write_run_figures(folder, ...)
    # here, and only here, `out` holds the new files (an older `out` was replaced whole)

On entry :func:`output_folder` takes an exclusive lock on ``out`` (a second mmplan
writing the same folder fails at once with OutputError, exit 2, before it plans
anything), checks that an existing ``out`` is a folder mmplan wrote (or empty), so that
no other folder is ever replaced, and creates ``.<name>.tmp-<pid>-<random>`` next to it.
When the block ends normally the temporary folder is renamed to ``out`` (an older
``out`` is first renamed aside, then deleted). When it ends by an exception -- an error,
a full disk, Ctrl-C, or SIGTERM / SIGHUP (which :mod:`mmplan.cli` turns into
KeyboardInterrupt) -- the temporary folder is deleted and ``out`` is left as it was.
A process killed outright (SIGKILL, power loss) can leave only a ``.<name>.tmp-*``
folder, which the next :func:`output_folder` on the same ``out`` deletes once its
process is gone (or, killed between the two renames, the older ``out`` as
``.<name>.old-*``, which it puts back).

**Single files** are written with :func:`write_atomic`: to a temporary name
``.<name>.tmp-<pid>-*`` in the same folder, then renamed into place, so a reader never
sees half a file. A command whose output *is* one file (``mmplan export --format csv``)
uses :func:`write_output_file`: the same lock as a folder, stale temporaries of killed
processes removed, then :func:`write_atomic`. Non-finite numbers
never reach a file (a run stops at its divergence, and the summary holds None where a
metric does not exist).
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import secrets
import shutil
import tempfile
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import TextIO

from .exceptions import OutputError

#: Files whose presence marks a folder as mmplan's own output (replaceable as a whole).
OUTPUT_MARKERS = ("summary.json", "compare.json", "vibration.json")


def unusable_folder(folder: Path, need_write_access: bool = False) -> Path | None:
    """The nearest existing one of ``folder`` and its parents if it cannot hold output
    (it is not a folder, or, with ``need_write_access``, it is not writable); None when
    the output can be created there."""
    for candidate in (folder, *folder.parents):
        if candidate.exists():
            usable = candidate.is_dir() and (
                not need_write_access or os.access(candidate, os.W_OK | os.X_OK)
            )
            return None if usable else candidate
    return None


def write_atomic(path: Path, content: str | bytes | Callable[[TextIO], None]) -> None:
    """Write ``content`` to ``path`` through a temporary file and ``os.replace``, with the
    permissions a plain ``open`` would give (0666 less the umask). ``content`` may be a
    function that writes text to the open file (for large files, streamed). A path that
    cannot be written (a folder in the way, a parent that is a file, no permission, a
    full disk) raises OutputError naming it, and leaves no temporary file."""
    path = Path(path)
    blocker = unusable_folder(path.parent)
    if blocker is not None:
        raise OutputError(f"{path}: cannot write: {blocker} is a file, not a folder")
    try:
        if path.is_dir():
            raise IsADirectoryError(21, "is a folder", str(path))
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(
            dir=path.parent, prefix=f".{path.name}.tmp-{os.getpid()}-", suffix=".tmp"
        )
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror or exc}") from None
    try:
        if isinstance(content, bytes):
            with os.fdopen(fd, "wb") as handle:
                handle.write(content)
        elif callable(content):
            with os.fdopen(fd, "w", newline="") as handle:
                content(handle)
        else:
            with os.fdopen(fd, "w", newline="") as handle:
                handle.write(content)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException as exc:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise OutputError(f"{path}: cannot write: {exc.strerror or exc}") from None
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


# ------------------------------------------------------------------ output folders
def is_replaceable(folder: Path) -> bool:
    """Whether an existing ``folder`` may be replaced by a new output folder: it is empty
    or it holds one of :data:`OUTPUT_MARKERS` (mmplan wrote it)."""
    try:
        names = {p.name for p in folder.iterdir()}
    except OSError:
        return False
    return not names or any(m in names for m in OUTPUT_MARKERS)


class FolderLock:
    """An exclusive, non-blocking lock on output folder ``target``: ``flock`` on
    ``.<name>.lock`` beside it, holding the owner's pid (read for the error message).
    The lock file is removed on :meth:`release`; the kernel drops the lock itself when
    its process dies, whatever the signal."""

    def __init__(self, target: Path):
        self.target = Path(target)
        self.path = self.target.parent / f".{self.target.name}.lock"
        self._fd: int | None = None

    def acquire(self) -> FolderLock:
        """Take the lock; OutputError naming the other process if it is held."""
        import fcntl

        while True:
            try:
                fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            except OSError as exc:
                raise OutputError(f"{self.target}: cannot lock: {exc.strerror or exc}") from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                owner = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
                os.close(fd)
                if exc.errno in (errno.EAGAIN, errno.EACCES):
                    raise OutputError(
                        f"{self.target} is being written by another mmplan (pid {owner}); "
                        "wait for it or choose another --out"
                    ) from None
                raise OutputError(f"{self.target}: cannot lock: {exc.strerror or exc}") from None
            try:  # the file may have been removed by its last owner meanwhile: retry
                same = os.fstat(fd).st_ino == os.stat(self.path).st_ino
            except FileNotFoundError:
                same = False
            if same:
                os.ftruncate(fd, 0)
                os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
                self._fd = fd
                return self
            os.close(fd)

    def release(self) -> None:
        """Remove the lock file and drop the lock."""
        if self._fd is None:
            return
        with contextlib.suppress(OSError):
            os.unlink(self.path)
        os.close(self._fd)
        self._fd = None


#: ``.<name>.tmp-<pid>-<random>`` (a folder of :func:`output_folder`, or a file of
#: :func:`write_atomic`, which ends in ``.tmp``) and ``.<name>.old-<pid>-<random>``.
_TEMPORARY = re.compile(
    r"^\.(?P<name>.+)\.(?P<kind>tmp|old)-(?P<pid>\d+)-(?P<random>[0-9a-z_]+)(?P<file>\.tmp)?$"
)


def _remove_stale_temporaries(target: Path) -> None:
    """Delete ``.<name>.tmp-<pid>-*`` / ``.old-`` folders (and ``write_atomic``'s
    ``.tmp`` files) of ``target`` whose process is gone (left by a process killed
    outright); called with the lock held. An ``.old-`` folder with no ``target`` (killed
    between the two renames) is the previous output: it is put back."""
    for entry in sorted(target.parent.glob(f".{target.name}.*-*-*")):
        match = _TEMPORARY.match(entry.name)
        if not match or match["name"] != target.name or entry.is_symlink():
            continue
        pid = int(match["pid"])
        if pid == os.getpid() or _alive(pid):
            continue
        if match["file"]:
            if match["kind"] == "tmp" and entry.is_file():
                with contextlib.suppress(OSError):
                    entry.unlink()
            continue
        if not entry.is_dir():
            continue
        if match["kind"] == "old" and not target.exists():
            with contextlib.suppress(OSError):  # never delete the previous output
                os.rename(entry, target)
            continue
        shutil.rmtree(entry, ignore_errors=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


@contextlib.contextmanager
def output_folder(
    target: Path,
    replace: Callable[[Path], bool] = is_replaceable,
    inputs: Iterable[Path] = (),
) -> Iterator[Path]:
    """Build output folder ``target`` all-or-nothing (see the module docstring).

    Yields an empty temporary folder beside ``target``; when the block ends normally it
    becomes ``target`` (replacing an existing one whole), otherwise it is deleted and
    ``target`` is untouched. Raises OutputError (before the block runs) when ``target``
    is a file, is a folder that ``replace`` refuses (default :func:`is_replaceable`: not
    one mmplan wrote; ``replace`` may raise OutputError itself with its own message), is
    the current folder or one above it, holds one of the command's ``inputs`` (task
    files, run folders: replacing it would delete them), is locked by another mmplan, or
    its parent cannot be written.
    """
    target = Path(os.path.abspath(target))
    blocker = unusable_folder(target, need_write_access=True)
    if blocker is not None:
        what = "is not writable" if blocker.is_dir() else "exists and is not a folder"
        raise OutputError(f"{target}: cannot write: {blocker} {what}")
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{target}: cannot write: {exc.strerror or exc}") from None
    here = Path(os.path.realpath(os.getcwd()))
    if target.exists() and Path(os.path.realpath(target)) in (here, *here.parents):
        raise OutputError(f"{target} is the current folder (or holds it): choose another --out")
    lock = FolderLock(target).acquire()
    try:
        if target.exists() and not replace(target):
            raise OutputError(
                f"{target} exists and is not an mmplan output folder (no "
                f"{' or '.join(OUTPUT_MARKERS)}): refusing to replace it; choose another --out"
            )
        real = Path(os.path.realpath(target))
        for path in inputs:
            source = Path(os.path.realpath(path))
            if target.exists() and (source == real or real in source.parents):
                raise OutputError(
                    f"{target} holds the input {path}: writing it would delete that; "
                    "choose another --out"
                )
        _remove_stale_temporaries(target)
        token = f"{os.getpid()}-{secrets.token_hex(4)}"
        building = target.parent / f".{target.name}.tmp-{token}"
        try:
            building.mkdir()
        except OSError as exc:
            raise OutputError(f"{target}: cannot write: {exc.strerror or exc}") from None
        try:
            yield building
            _move_into_place(building, target, target.parent / f".{target.name}.old-{token}")
        except BaseException:
            shutil.rmtree(building, ignore_errors=True)
            raise
    finally:
        lock.release()


def write_output_file(path: Path, content: str | bytes | Callable[[TextIO], None]) -> None:
    """Write a command's single output file ``path`` all-or-nothing: the lock of
    :class:`FolderLock` (a second mmplan writing it fails at once), stale temporaries of
    killed processes removed, then :func:`write_atomic` (a temporary file renamed into
    place: an error, Ctrl-C or SIGTERM leaves the older file as it was)."""
    path = Path(os.path.abspath(path))
    blocker = unusable_folder(path.parent, need_write_access=True)
    if blocker is not None:
        what = "is not writable" if blocker.is_dir() else "exists and is not a folder"
        raise OutputError(f"{path}: cannot write: {blocker} {what}")
    if path.is_dir():
        raise OutputError(f"{path}: cannot write: is a folder")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror or exc}") from None
    lock = FolderLock(path).acquire()
    try:
        _remove_stale_temporaries(path)
        write_atomic(path, content)
    finally:
        lock.release()


def link_tree(source: Path, destination: Path, skip: Iterable[str] = ()) -> None:
    """Fill the (new, empty) folder ``destination`` with the entries of ``source`` but
    the names in ``skip``: sub-folders recreated, files hard-linked (copied where the
    file system cannot link), symbolic links kept as links. Used to rebuild a folder
    whole (in an :func:`output_folder`) when only some of its files change."""
    skipped = set(skip)
    for entry in sorted(Path(source).iterdir()):
        if entry.name in skipped:
            continue
        target = Path(destination) / entry.name
        try:
            if entry.is_symlink():
                os.symlink(os.readlink(entry), target)
            elif entry.is_dir():
                target.mkdir()
                link_tree(entry, target)
            else:
                try:
                    os.link(entry, target)
                except OSError:
                    shutil.copy2(entry, target)
        except OSError as exc:
            raise OutputError(f"{entry}: cannot copy: {exc.strerror or exc}") from None


def _move_into_place(building: Path, target: Path, aside: Path) -> None:
    """Rename ``building`` to ``target``; an existing ``target`` is renamed to ``aside``
    first (restored if the second rename fails) and deleted after."""
    os.chmod(building, 0o777 & ~_umask())
    old = None
    try:
        if target.exists():
            os.rename(target, aside)
            old = aside
        try:
            os.rename(building, target)
        except BaseException:
            if old is not None:
                os.rename(old, target)
                old = None
            raise
    except OSError as exc:
        raise OutputError(f"{target}: cannot write: {exc.strerror or exc}") from None
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
