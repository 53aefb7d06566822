"""Stop signals (Ctrl-C, SIGTERM, SIGHUP) raised where Python can handle them.

The CLI (:func:`install_signal_handlers`, the one place mmplan sets signal handlers)
turns SIGINT into KeyboardInterrupt and SIGTERM / SIGHUP into :class:`Stopped`,
so every ``finally`` and context manager (temporary run folders, the viewer server)
cleans up as for Ctrl-C. One place must not see that exception: numba loads and compiles
kernels through llvmlite, which calls back into Python through ctypes, and an exception
raised inside a ctypes callback is printed as "Exception ignored" and lost: the run then
goes on as if no signal had come (and ``python -m`` even exits killed by SIGINT later).
:func:`guard_numba` therefore holds a stop signal that arrives while numba holds its
compiler lock and raises it as soon as the lock is released, in ordinary Python code.

Other libraries catch the exception where it is raised and lose it or wrap it in their
own error (pydantic-core turns a KeyboardInterrupt raised while it builds a schema into a
``SchemaError``; trimesh's optional imports swallow it). :func:`received` therefore
records the first stop signal the handler saw, for the CLI to report the stop whatever
became of its exception (:func:`raise_if_received`).
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable
from typing import Any

from .exceptions import Stopped

#: Signals handled like Ctrl-C (a KeyboardInterrupt): SIGTERM (``kill``, a service
#: manager), SIGHUP (the terminal closed).
STOP_SIGNALS = tuple(getattr(signal, n) for n in ("SIGTERM", "SIGHUP") if hasattr(signal, n))


def install_signal_handlers() -> dict[int, object]:
    """Make SIGTERM and SIGHUP raise :class:`Stopped` (a KeyboardInterrupt) and SIGINT a
    KeyboardInterrupt in the main thread, so that every ``finally`` and context manager
    (temporary run folders, the viewer server) cleans up as for Ctrl-C; a signal that
    comes while numba loads a kernel is raised right after (:func:`guard_numba`).
    Ignored signals stay ignored (``nohup``). Returns the previous handlers (for
    :func:`mmplan.cli.main` to restore)."""
    previous: dict[int, object] = {}
    for signum in (signal.SIGINT, *STOP_SIGNALS):
        handler = signal.getsignal(signum)
        if handler is signal.SIG_IGN:
            continue
        if signum == signal.SIGINT and handler is not signal.default_int_handler:
            continue  # someone else's Ctrl-C handler (an embedding program): keep it
        previous[signum] = handler
        signal.signal(signum, raise_stop)
    _received.clear()
    return previous


_held_depth = 0  # nesting depth of numba's compiler lock in this process
_pending: int | None = None  # a stop signal held while that depth was > 0
_received: list[int] = []  # the first stop signal raise_stop saw since the handlers were set


def exception_for(signum: int) -> KeyboardInterrupt:
    """The exception a stop signal raises: KeyboardInterrupt for SIGINT, else Stopped."""
    return KeyboardInterrupt() if signum == signal.SIGINT else Stopped(signum)


def received() -> int | None:
    """The first stop signal :func:`raise_stop` handled since :func:`install_signal_handlers`
    ran, or None: set even where a library caught or rewrapped the signal's exception."""
    return _received[0] if _received else None


def raise_if_received() -> None:
    """Raise the exception of a stop signal that came and was lost on the way (a library
    swallowed it); nothing when none came."""
    if _received:
        raise exception_for(_received[0])


def forget_received() -> None:
    """Forget the stop signals recorded (the CLI's handlers are being taken down)."""
    _received.clear()


def raise_stop(signum: int, frame: object = None) -> None:
    """Signal handler: raise the signal's exception now, or hold it while numba compiles."""
    global _pending
    if not _received:
        _received.append(signum)
    if _held_depth > 0:
        _pending = signum if _pending is None else _pending
        return
    raise exception_for(signum)


def _hold() -> None:
    global _held_depth
    _held_depth += 1


def _release() -> None:
    global _held_depth, _pending
    _held_depth = max(0, _held_depth - 1)
    if _held_depth == 0 and _pending is not None:
        signum, _pending = _pending, None
        raise exception_for(signum)


_guarded = False


def guard_numba() -> None:
    """Hold stop signals while numba's compiler lock is held (loading a kernel from its
    cache or compiling it): installs one listener on numba's ``numba:compiler_lock``
    event, once per process; a no-op outside the main thread's handlers' reach."""
    global _guarded
    if _guarded:
        return
    from numba.core import event

    class _Listener(event.Listener):
        def on_start(self, event: Any) -> None:
            if threading.current_thread() is threading.main_thread():
                _hold()

        def on_end(self, event: Any) -> None:
            if threading.current_thread() is threading.main_thread():
                _release()

    event.register("numba:compiler_lock", _Listener())
    _guarded = True


#: One event per worker of :func:`run_interruptibly` still running (a stop signal left
#: it compiling), set when its ``fn`` returns; :func:`busy` tells the CLI to exit without
#: waiting for them. Not ``Thread.is_alive``: on Python 3.11 a ``join`` that a signal's
#: exception interrupts marks the still-running thread stopped (CPython's bpo-45274
#: handling releases the lock the thread holds), so the process would go into the
#: interpreter's shutdown with llvmlite still compiling in the worker, and abort there.
_running: list[threading.Event] = []


def run_interruptibly(fn: Callable[[], None], poll_s: float = 0.05) -> None:
    """Call ``fn()`` in a worker thread while the main thread waits for it, acting on
    a stop signal at once (within ``poll_s`` [s]) rather than after ``fn`` returns.

    For work that may load or compile numba kernels: in the main thread a signal that
    comes meanwhile is held until numba releases its compiler lock (:func:`guard_numba`,
    tens of seconds on a cold cache); in a worker the main thread stays in ordinary
    Python code, so the signal's exception is raised there, every ``finally`` cleans up
    and the caller exits while the worker may still be compiling (a daemon thread: it
    does not hold the process; see :func:`busy`). An exception ``fn`` raises is raised
    here. Called outside the main thread, ``fn`` simply runs in the caller's thread.
    A stop signal recorded earlier whose exception was lost (:func:`received`) is raised
    before ``fn`` starts.
    """
    if threading.current_thread() is not threading.main_thread():
        fn()
        return
    raise_if_received()  # a stop that an import swallowed before (trimesh's)
    failure: list[BaseException] = []
    finished = threading.Event()

    def work() -> None:
        try:
            fn()
        except BaseException as exc:  # handed to the main thread, raised there
            failure.append(exc)
        finally:
            finished.set()

    _running.append(finished)
    threading.Thread(target=work, name="mmplan-compile", daemon=True).start()
    while not finished.wait(poll_s):  # a signal's handler raises here, in the main thread
        pass
    _running.remove(finished)
    if failure:
        raise failure[0]


def busy() -> bool:
    """Whether a worker of :func:`run_interruptibly` is still running (the run was
    stopped while it compiled): the process should then exit without waiting on it."""
    _running[:] = [finished for finished in _running if not finished.is_set()]
    return bool(_running)
