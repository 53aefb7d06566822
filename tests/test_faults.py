"""Faults with real processes: signals to a real `mmplan run`, two concurrent runs, a full
disk, Ctrl-C during start-up, and the --view server child outliving its parent. Output
is all-or-nothing, nothing leaks, every process started here is ended here."""

from __future__ import annotations

import contextlib
import os
import resource
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from .conftest import ROOT, paper_config_copy

ENV = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
MMPLAN = [sys.executable, "-m", "mmplan.cli"]


def start(*args: str, **kwargs) -> subprocess.Popen:
    return subprocess.Popen(
        [*MMPLAN, *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ENV,
        **kwargs,
    )


def wait_for(condition, timeout: float = 60.0, what: str = "condition") -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.02)


def temporaries(out: Path) -> list[str]:
    """Siblings of ``out`` that output_folder creates (temporary folders, the lock)."""
    return sorted(p.name for p in out.parent.glob(f".{out.name}.*"))


def finish(process: subprocess.Popen, timeout: float = 120.0) -> tuple[int, str, str]:
    try:
        stdout, stderr = process.communicate(timeout=timeout)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    return process.returncode, stdout, stderr


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory):
    """A complete run folder (data files and animation.html), planned once."""
    folder = tmp_path_factory.mktemp("finished")
    out = folder / "out"
    config = paper_config_copy(folder, duration=0.5)
    done = subprocess.run(
        [*MMPLAN, "run", str(config), "--out", str(out), "--no-figures", "--quiet"],
        env=ENV,
        capture_output=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    return out


@pytest.fixture
def old_run(tmp_path, finished_run):
    """An earlier, complete run in ``tmp_path/out`` (and the bytes of its files)."""
    import shutil

    out = tmp_path / "out"
    shutil.copytree(finished_run, out)
    return out, {p.name: p.read_bytes() for p in out.iterdir()}


@pytest.mark.parametrize(
    "signum,status,phase",
    [
        (signal.SIGINT, 130, "planning"),
        (signal.SIGTERM, 143, "planning"),
        (signal.SIGHUP, 129, "planning"),
        (signal.SIGINT, 130, "writing"),
    ],
)
def test_signal_leaves_the_older_run_untouched(tmp_path, old_run, signum, status, phase):
    """Ctrl-C, SIGTERM or SIGHUP while a run plans (or writes its files, after planning):
    exit 128 + N with one line and no traceback; the older run in --out is exactly as it
    was (no new CSV next to an old animation), no temporary file or folder is left."""
    out, before = old_run
    config = paper_config_copy(tmp_path, duration=300.0 if phase == "planning" else 40.0)
    process = start("run", str(config), "--out", str(out))
    try:
        if phase == "planning":
            wait_for(lambda: any(".tmp-" in n for n in temporaries(out)), what="the run folder")
            time.sleep(0.3)
        else:
            wait_for(
                lambda: any(out.parent.glob(f".{out.name}.tmp-*/trajectory.csv")),
                timeout=120,
                what="trajectory.csv",
            )
        process.send_signal(signum)
        code, _, stderr = finish(process)
    finally:
        if process.poll() is None:
            process.kill()
    assert code == status, stderr
    assert "Traceback" not in stderr and "nothing half-written" in stderr, stderr
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert temporaries(out) == []


def test_concurrent_runs_into_one_folder(tmp_path):
    """Two runs into the same --out: the second fails at once (exit 2, naming the first's
    pid) instead of mixing its files with the first's; the first completes alone."""
    out = tmp_path / "out"
    first_config = paper_config_copy(tmp_path, duration=2.0)
    second_config = paper_config_copy(tmp_path, duration=1.0)
    first = start("run", str(first_config), "--out", str(out), "--no-figures", "--quiet")
    try:
        wait_for(lambda: any(".tmp-" in n for n in temporaries(out)), what="the first run")
        first.send_signal(signal.SIGSTOP)  # hold it inside its locked section
        second = subprocess.run(
            [*MMPLAN, "run", str(second_config), "--out", str(out), "--quiet"],
            env=ENV,
            capture_output=True,
            text=True,
            timeout=120,
        )
        first.send_signal(signal.SIGCONT)
        code, _, stderr = finish(first)
    finally:
        with contextlib.suppress(ProcessLookupError):
            first.send_signal(signal.SIGCONT)
        if first.poll() is None:
            first.kill()
    assert second.returncode == 2, second.stderr
    assert f"being written by another mmplan (pid {first.pid})" in second.stderr
    assert code == 0, stderr
    summary = (out / "summary.json").read_text()
    assert str(first_config) in summary and str(second_config) not in summary
    assert temporaries(out) == []


def test_full_disk_leaves_nothing(tmp_path):
    """A disk that fills up while the files are written (here: a 64 KiB file-size limit,
    EFBIG like ENOSPC): exit 2 'cannot write', and no file or folder is left."""
    out = tmp_path / "out"
    config = paper_config_copy(tmp_path, duration=5.0)

    def small_files():
        resource.setrlimit(resource.RLIMIT_FSIZE, (64 * 1024, 64 * 1024))

    done = subprocess.run(
        [*MMPLAN, "run", str(config), "--out", str(out), "--quiet"],
        env={**ENV, "NUMBA_CACHE_DIR": str(tmp_path / "numba")},
        capture_output=True,
        text=True,
        timeout=120,
        preexec_fn=small_files,
    )
    assert done.returncode == 2, done.stderr
    assert "cannot write" in done.stderr and "Traceback" not in done.stderr, done.stderr
    assert not out.exists() and temporaries(out) == []


def loaded(pid: int, library: str) -> bool:
    """Whether process ``pid`` has mapped a shared library whose path holds ``library``
    (Linux /proc; False once it has ended)."""
    try:
        return library in Path(f"/proc/{pid}/maps").read_text()
    except OSError:
        return True  # ended: nothing left to wait for


@pytest.mark.parametrize("delay", [0.0, 0.2, 0.5])
def test_ctrl_c_during_start_up_is_no_traceback(tmp_path, delay):
    """Ctrl-C while mmplan starts (importing, validating): one line, no traceback; exit
    130, or done. The signal is sent ``delay`` after numpy's library is mapped, so it
    comes while mmplan's own code runs whatever the machine's speed (before that, the
    interpreter itself may still be starting: its own traceback or fatal error is not
    mmplan's to give). -2 (ended by SIGINT, which a shell shows as 130 too): in about
    1 in 12 tries here, CPython itself ends the ``python -m`` process by SIGINT after
    mmplan's cleanup and its message, the conventional end of a program Ctrl-C stopped;
    and in about 1 in 35 here after the command finished (its verdict printed, nothing
    on stderr): the signal came while the interpreter exited, with nothing left to stop."""
    config = paper_config_copy(tmp_path)
    process = start("validate", "--no-cache", str(config))
    wait_for(lambda: loaded(process.pid, "numpy"), timeout=120, what="numpy imported")
    time.sleep(delay)
    process.send_signal(signal.SIGINT)
    code, stdout, stderr = finish(process, timeout=60)
    assert code in (0, 130, -2), stderr
    assert "Traceback" not in stderr, stderr
    finished = code == -2 and ": valid (" in stdout and stderr == ""
    assert code == 0 or "interrupted" in stderr or finished, (code, stdout, stderr)


def children(pid: int) -> list[int]:
    """Child process ids of ``pid`` (Linux /proc)."""
    found = []
    for task in Path(f"/proc/{pid}/task").glob("*/children"):
        found += [int(c) for c in task.read_text().split()]
    return found


def gone(pid: int) -> bool:
    """Whether process ``pid`` has ended (absent, or a zombie waiting to be reaped)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return True
    return state in ("Z", "X")


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="reads /proc (Linux)")
@pytest.mark.parametrize("signum", [signal.SIGKILL, signal.SIGHUP])
def test_view_server_dies_with_mmplan(tmp_path, signum):
    """`mmplan run --view` serving on 127.0.0.1: whatever signal ends mmplan (SIGKILL
    included, which no handler sees), its meshcat server child ends within seconds and
    its log in the temporary folder goes with it."""
    config = paper_config_copy(tmp_path, duration=0.5)
    out = tmp_path / "out"
    process = start("run", str(config), "--out", str(out), "--no-figures", "--view")
    lines: list[str] = []
    reader = threading.Thread(
        target=lambda: lines.extend(iter(process.stdout.readline, "")), daemon=True
    )
    reader.start()
    server = None
    try:
        wait_for(lambda: any("serving" in line for line in lines), timeout=90, what="--view")
        (server,) = children(process.pid)
        log = next(
            a for a in Path(f"/proc/{server}/cmdline").read_text().split("\0") if a.endswith(".log")
        )
        assert any("127.0.0.1" in line for line in lines), lines
        process.send_signal(signum)
        wait_for(lambda: gone(server), timeout=60, what="the server child to end")
        process.wait(timeout=120)
        wait_for(lambda: not Path(log).exists(), timeout=60, what="the server log to go")
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
        if server is not None and not gone(server):
            os.kill(server, signal.SIGKILL)
        process.stdout.close()
        process.stderr.close()
