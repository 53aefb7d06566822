"""A live meshcat server: started on localhost as a subprocess, or one already running.

The started server (meshcat's bridge, run by :mod:`.local_server` so that both its sockets
are bound to 127.0.0.1) listens for commands on a ZeroMQ socket (from
``tcp://127.0.0.1:6000``) and serves the browser viewer over HTTP (from
``http://127.0.0.1:7000/static/``); a busy port makes it take the next free one, which
:meth:`MeshcatServer.start` reports. The server runs in its own session so that a Ctrl-C
in the terminal reaches mmplan only, which then stops it (:meth:`MeshcatServer.close`);
whatever else ends mmplan (SIGHUP, SIGKILL), the server ends with it
(:func:`mmplan.viewer.local_server.die_with_parent`).
Commands are sent with a receive timeout, so a server that stops answering is an error,
not a hang.
"""

from __future__ import annotations

import os
import queue
import re
import subprocess
import sys
import tempfile
import threading
import time

from .errors import ViewerError, require_meshcat
from .scene import Scene

#: A ZeroMQ address mmplan can connect to: ``tcp://HOST:PORT`` (a name, an IPv4 address
#: or a bracketed IPv6 address).
ZMQ_URL = re.compile(r"^tcp://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9][A-Za-z0-9.-]*):([0-9]{1,5})$")


def check_zmq_url(url: str) -> str:
    """``url`` if it is ``tcp://HOST:PORT`` with ``1 <= PORT <= 65535``, else ViewerError
    naming it (checked when the options are parsed, so before any planning)."""
    match = ZMQ_URL.match(url)
    if match is None or not 1 <= int(match.group(2)) <= 65535:
        raise ViewerError(
            f"--zmq-url {url!r} is not a ZeroMQ address tcp://HOST:PORT "
            "(e.g. tcp://127.0.0.1:6000, as meshcat-server prints it)"
        )
    return url


#: Seconds to wait for a started server to print its addresses.
START_TIMEOUT_S = 30.0

#: Seconds to wait for a server's reply to one command.
REPLY_TIMEOUT_S = 20.0

#: Seconds :meth:`MeshcatServer.connect` waits for a server at ``--zmq-url`` to answer.
CONNECT_TIMEOUT_S = 5.0


class MeshcatServer:
    """A meshcat server mmplan talks to.

    Attributes:
        zmq_url: Its ZeroMQ command address.
        web_url: The viewer page's address.
        process: The server process when mmplan started it, else None.
        notes: What happened on the way (e.g. ports found busy).
    """

    def __init__(
        self,
        zmq_url: str,
        web_url: str,
        process: subprocess.Popen | None = None,
        notes: list[str] | None = None,
        log_path: str | None = None,
    ):
        import zmq

        self.zmq_url = zmq_url
        self.web_url = web_url
        self.process = process
        self.notes = list(notes or [])
        self._log_path = log_path
        self._context: zmq.Context = zmq.Context.instance()
        self._socket: zmq.Socket | None = None

    # ----------------------------------------------------------------- construction
    @classmethod
    def start(cls, timeout: float = START_TIMEOUT_S) -> MeshcatServer:
        """Start ``python -m mmplan.viewer.local_server`` and wait until it prints its
        addresses; raises ViewerError (with its output) if it does not."""
        require_meshcat()
        log = tempfile.NamedTemporaryFile(prefix="mmplan-meshcat-", suffix=".log", delete=False)
        command = [sys.executable, "-u", "-m", "mmplan.viewer.local_server"]
        command += ["--parent-pid", str(os.getpid()), "--log", log.name]  # dies with mmplan
        if threading.current_thread() is threading.main_thread():
            # Linux's parent-death signal fires when the *thread* that started the child
            # ends: only the main thread's end is the process's (else: the watchdog only)
            command.append("--parent-death-signal")
        process = subprocess.Popen(
            command,
            stdout=subprocess.PIPE,
            stderr=log,
            stdin=subprocess.DEVNULL,
            start_new_session=True,
        )
        lines: queue.Queue[str | None] = queue.Queue()

        def drain() -> None:
            assert process.stdout is not None
            for raw in iter(process.stdout.readline, b""):
                lines.put(raw.decode("utf-8", "replace").strip())
            lines.put(None)

        threading.Thread(target=drain, daemon=True, name="meshcat-stdout").start()
        urls: dict[str, str] = {}
        deadline = time.monotonic() + timeout
        while len(urls) < 2:
            remaining = deadline - time.monotonic()
            try:
                line = lines.get(timeout=max(remaining, 0.01)) if remaining > 0 else None
            except queue.Empty:
                line = None
            if line is None:
                process.kill()
                process.wait()
                raise ViewerError(
                    "the meshcat server did not start (exit status "
                    f"{process.returncode}): {_tail(log.name)}"
                )
            match = re.match(r"^(zmq_url|web_url)=(.*)$", line)
            if match:
                urls[match.group(1)] = match.group(2)
        busy = re.findall(r"Port: (\d+) in use", _tail(log.name, 100_000))
        notes = [f"port {p} is busy; meshcat took the next free one" for p in busy]
        server = cls(urls["zmq_url"], urls["web_url"], process, notes, log.name)
        server.request(b"url")  # answers once its event loop runs
        return server

    @classmethod
    def connect(cls, zmq_url: str, timeout: float | None = None) -> MeshcatServer:
        """A server already running at ``zmq_url``; raises ViewerError if none answers
        within ``timeout`` seconds (default :data:`CONNECT_TIMEOUT_S`)."""
        if timeout is None:
            timeout = CONNECT_TIMEOUT_S
        require_meshcat()
        check_zmq_url(zmq_url)
        server = cls(zmq_url, "")
        try:
            server.web_url = server.request(b"url", timeout=timeout).decode("utf-8")
        except ViewerError:
            server.close()
            raise ViewerError(
                f"no meshcat server answers at --zmq-url {zmq_url} (waited {timeout:g} s)"
            ) from None
        return server

    # ----------------------------------------------------------------- talking
    def request(self, *frames: bytes, timeout: float = REPLY_TIMEOUT_S) -> bytes:
        """Send one multipart message and return the reply; a lost reply is an error."""
        import zmq

        try:
            if self._socket is None:
                self._socket = self._context.socket(zmq.REQ)
                self._socket.setsockopt(zmq.LINGER, 0)
                self._socket.connect(self.zmq_url)
            self._socket.setsockopt(zmq.RCVTIMEO, int(1000 * timeout))
            self._socket.send_multipart(list(frames))
            return self._socket.recv()
        except zmq.ZMQError as exc:
            if self._socket is not None:
                self._socket.close(0)
                self._socket = None
            raise ViewerError(f"meshcat server at {self.zmq_url} did not answer: {exc}") from None

    def send(self, scene: Scene) -> None:
        """Replace what the server shows by ``scene`` (a ``delete`` of ``/meshcat``, then
        every command in order)."""
        import umsgpack

        commands = [{"type": "delete", "path": "/meshcat"}, *scene.commands]
        for command in commands:
            reply = self.request(
                command["type"].encode(), command["path"].encode(), umsgpack.packb(command)
            )
            if reply != b"ok":
                raise ViewerError(
                    f"meshcat server at {self.zmq_url} refused "
                    f"{command['type']} {command['path']}: {reply[:200]!r}"
                )

    def alive(self) -> bool:
        """Whether the server mmplan started still runs (True for an external one)."""
        return self.process is None or self.process.poll() is None

    def failure(self) -> str:
        """The end of the server's log (for an error message)."""
        return _tail(self._log_path) if self._log_path else ""

    def close(self) -> None:
        """Close the connection and stop the server if mmplan started it."""
        if self._socket is not None:
            self._socket.close(0)
            self._socket = None
        if self.process is not None and self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        if self._log_path and self.process is not None:
            try:
                os.unlink(self._log_path)
            except OSError:
                pass
            self._log_path = None

    def __enter__(self) -> MeshcatServer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _tail(path: str | None, size: int = 2000) -> str:
    if not path:
        return ""
    try:
        with open(path, "rb") as handle:
            handle.seek(0, os.SEEK_END)
            handle.seek(max(handle.tell() - size, 0))
            return handle.read().decode("utf-8", "replace").strip()
    except OSError:
        return ""
