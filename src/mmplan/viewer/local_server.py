"""meshcat's server bound to localhost only: ``python -m mmplan.viewer.local_server``.

meshcat's own ``meshcat.servers.zmqserver`` binds its ZeroMQ socket to 127.0.0.1 but
serves HTTP on every interface; this entry point runs the same bridge with the HTTP
server on 127.0.0.1 too, so a plan is visible only from this machine. Busy ports are
skipped as meshcat does (HTTP from 7000, ZeroMQ from 6000, next free one, each skip
reported on stderr as ``Port: N in use``). It prints ``zmq_url=...`` and
``web_url=...`` on stdout, then serves until terminated.

``--parent-pid PID`` ties the server's life to mmplan's, whatever ends mmplan (Ctrl-C,
SIGTERM, SIGHUP when the terminal closes, SIGKILL): on Linux the kernel sends the server
SIGUSR1 when its parent dies (``prctl(PR_SET_PDEATHSIG)``, through ctypes), and on every
system a watchdog thread checks every :data:`WATCHDOG_S` seconds that the parent is
still ``PID`` (an orphan is re-parented) and stops the server otherwise. ``--log PATH``
names the server's log, which it deletes when it outlives its parent (mmplan deletes it
otherwise).
"""

from __future__ import annotations

import argparse
import contextlib
import ctypes
import os
import signal
import sys
import threading
import time
import warnings

HOST = "127.0.0.1"

#: Seconds between two checks of the watchdog that the parent is alive.
WATCHDOG_S = 0.5

#: ``PR_SET_PDEATHSIG`` of ``<linux/prctl.h>``.
PR_SET_PDEATHSIG = 1


def die_with_parent(parent_pid: int, stop, death_signal: bool = True) -> None:
    """Call ``stop()`` when process ``parent_pid`` stops being this process's parent:
    the Linux parent-death signal (SIGUSR1, its own signal: the parent's SIGTERM means a
    normal close) plus a polling watchdog thread; calls it at once if the parent is
    already gone. ``stop`` must be safe from a signal handler and a thread; if the
    server has not ended :data:`WATCHDOG_S` x 10 seconds later, the process exits.
    ``death_signal`` False: the watchdog only (the parent started this server from a
    thread other than its main one, whose end is not the parent's)."""
    signal.signal(signal.SIGUSR1, lambda *_: stop())
    if death_signal and sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGUSR1), 0, 0, 0)

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(WATCHDOG_S)
        stop()
        time.sleep(10 * WATCHDOG_S)
        os._exit(0)

    threading.Thread(target=watch, daemon=True, name="parent-watchdog").start()


def main(argv: list[str] | None = None) -> int:
    with warnings.catch_warnings():  # meshcat 0.3.2 imports a deprecated pyzmq module
        warnings.simplefilter("ignore", DeprecationWarning)
        from meshcat.servers.zmqserver import ZMQWebSocketBridge

    class LocalBridge(ZMQWebSocketBridge):
        def make_app(self):
            app = super().make_app()
            listen = app.listen

            def listen_locally(port, **kwargs):
                return listen(port, address=HOST, **kwargs)

            app.listen = listen_locally
            return app

    parser = argparse.ArgumentParser(prog="python -m mmplan.viewer.local_server")
    parser.add_argument("--parent-pid", type=int, default=None)
    parser.add_argument("--log", default=None)
    parser.add_argument("--parent-death-signal", action="store_true")
    args = parser.parse_args(argv)
    bridge = LocalBridge(host=HOST)

    orphaned = []

    def stop(*_: object) -> None:
        bridge.ioloop.add_callback_from_signal(bridge.ioloop.stop)

    def stop_orphaned() -> None:
        orphaned.append(True)
        stop()

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGHUP, stop)
    if args.parent_pid is not None:
        die_with_parent(args.parent_pid, stop_orphaned, args.parent_death_signal)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass
    if args.log and orphaned:
        with contextlib.suppress(OSError):
            os.unlink(args.log)  # mmplan is gone and would have deleted it
    return 0


if __name__ == "__main__":
    sys.exit(main())
