"""A stop signal that arrives while numba loads or compiles a kernel (where llvmlite's
ctypes callbacks would swallow the exception) is raised right after, not lost."""

from __future__ import annotations

import os
import signal

import pytest

from mmplan import interrupts
from mmplan.interrupts import Stopped


@pytest.fixture(autouse=True)
def nothing_received_left():
    """raise_stop called by hand records its signal: forget it after each test."""
    yield
    interrupts.forget_received()


@pytest.fixture
def sigterm_raises_stop():
    previous = signal.signal(signal.SIGTERM, interrupts.raise_stop)
    yield
    signal.signal(signal.SIGTERM, previous)


def test_signal_inside_the_compiler_lock_is_raised_at_its_release(sigterm_raises_stop):
    from numba.core import event

    interrupts.guard_numba()
    event.start_event("numba:compiler_lock")
    os.kill(os.getpid(), signal.SIGTERM)
    total = sum(range(1000))  # bytecode runs: the handler has run and held the signal
    assert total == 499500
    with pytest.raises(Stopped) as caught:
        event.end_event("numba:compiler_lock")
    assert caught.value.signum == signal.SIGTERM


def test_nested_lock_raises_only_at_the_outermost_release(sigterm_raises_stop):
    from numba.core import event

    interrupts.guard_numba()
    event.start_event("numba:compiler_lock")
    event.start_event("numba:compiler_lock")
    os.kill(os.getpid(), signal.SIGTERM)
    sum(range(1000))
    event.end_event("numba:compiler_lock")  # still inside the outer one: held
    with pytest.raises(Stopped):
        event.end_event("numba:compiler_lock")


def test_outside_the_lock_the_signal_raises_at_once(sigterm_raises_stop):
    with pytest.raises(Stopped):
        os.kill(os.getpid(), signal.SIGTERM)
        sum(range(1000))


def test_sigint_becomes_keyboard_interrupt_not_stopped():
    with pytest.raises(KeyboardInterrupt) as caught:
        interrupts.raise_stop(signal.SIGINT)
    assert not isinstance(caught.value, Stopped)


def _stop_rewrapped(args):
    """A command whose library catches Ctrl-C's exception and raises its own error in
    its place (as pydantic-core's SchemaError does while it builds a schema)."""
    try:
        interrupts.raise_stop(signal.SIGINT)
    except KeyboardInterrupt:
        raise RuntimeError("SchemaError: KeyboardInterrupt") from None
    return 0


def _stop_swallowed(subparsers):
    """A command whose import catches Ctrl-C's exception and goes on (trimesh's
    optional imports)."""
    try:
        interrupts.raise_stop(signal.SIGTERM)
    except KeyboardInterrupt:
        pass
    return subparsers.add_parser("validate")


def test_a_stop_a_library_rewraps_is_reported_as_the_stop(monkeypatch, capsys):
    from mmplan import cli
    from mmplan.commands import validate

    monkeypatch.setattr(validate, "run", _stop_rewrapped)
    assert cli.main(["validate", "x.yaml"]) == 130
    err = capsys.readouterr().err
    assert "interrupted" in err and "RuntimeError" not in err


def test_a_stop_an_import_swallows_still_stops_the_command(monkeypatch, capsys):
    from mmplan import cli
    from mmplan.commands import validate

    ran = []
    monkeypatch.setattr(validate, "add_parser", _stop_swallowed)
    monkeypatch.setattr(validate, "run", lambda args: ran.append(args) or 0)
    assert cli.main(["validate"]) == 128 + signal.SIGTERM
    assert ran == [] and "stopped by SIGTERM" in capsys.readouterr().err


def test_an_error_with_no_stop_behind_it_is_not_a_stop(monkeypatch):
    from mmplan import cli
    from mmplan.commands import validate

    def broken(args):
        raise RuntimeError("a bug")

    monkeypatch.setattr(validate, "run", broken)
    with pytest.raises(RuntimeError, match="a bug"):
        cli.main(["validate", "x.yaml"])


def test_a_stop_swallowed_before_is_raised_before_the_work_starts():
    """A stop whose exception a library swallowed (trimesh's imports) stops the next
    run_interruptibly before its work starts; a command's end forgets it."""
    try:
        interrupts.raise_stop(signal.SIGINT)
    except KeyboardInterrupt:
        pass
    ran = []
    with pytest.raises(KeyboardInterrupt):
        interrupts.run_interruptibly(lambda: ran.append(1))
    assert ran == []
    interrupts.forget_received()
    interrupts.run_interruptibly(lambda: ran.append(1))
    assert ran == [1]


def test_a_worker_a_stop_left_running_is_busy_until_it_returns(sigterm_raises_stop):
    """A stop while run_interruptibly waits raises in the main thread at once, and busy()
    says the worker still runs (the CLI then exits without the interpreter's shutdown,
    which would run beside the worker's compile); once the worker returns, not busy."""
    import threading
    import time

    release = threading.Event()

    def work() -> None:
        time.sleep(0.2)  # the main thread is waiting on this worker by now
        os.kill(os.getpid(), signal.SIGTERM)  # handled there, as it waits
        release.wait(30)

    try:
        with pytest.raises(Stopped):
            interrupts.run_interruptibly(work)
        assert interrupts.busy()
    finally:
        release.set()
    for _ in range(300):
        if not interrupts.busy():
            break
        time.sleep(0.01)
    assert not interrupts.busy()
