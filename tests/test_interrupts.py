"""A stop signal that arrives while numba loads or compiles a kernel (where llvmlite's
ctypes callbacks would swallow the exception) is raised right after, not lost."""

from __future__ import annotations

import os
import signal

import pytest

from mmplan import interrupts
from mmplan.interrupts import Stopped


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
