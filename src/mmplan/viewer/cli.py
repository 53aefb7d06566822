"""The viewer's command-line options, shared by ``mmplan run`` and ``mmplan compare``.

``add_view_arguments(parser)`` adds ``--view``, ``--zmq-url``, ``--view-fps``,
``--ellipsoid`` (and ``--no-animation`` for commands that write ``animation.html``);
``write_animation_file(out_dir, runs, args)`` writes a run folder's ``animation.html``;
``view_runs(runs, args)`` shows the runs live: it starts a meshcat server on localhost
(or uses the one at ``--zmq-url``), sends the scene, prints the viewer's URL and, for a
server it started, serves until Ctrl-C (then stops it and returns 0) or a stop signal
(SIGTERM, SIGHUP: it stops the server and the CLI exits 143 / 129, as every command); a
server that dies meanwhile ends mmplan with exit status 1
(:class:`mmplan.exceptions.ServerStopped`).
``--zmq-url`` must be ``tcp://HOST:PORT`` (:func:`.server.check_zmq_url`) and ``--view-fps`` a
finite number >= 0 (:func:`check_view_fps`), both checked by argparse, so a typo fails
before any planning; :func:`check_view_server` (called by the commands before they plan
or write anything) makes sure meshcat is installed for ``--view`` and that a server
answers at ``--zmq-url``, so neither fails only after the files are written. Nothing here
imports meshcat until a view is asked for.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
import warnings
from collections.abc import Sequence
from pathlib import Path

from ..exceptions import ServerStopped
from ..exit_codes import EXIT_ERROR
from ..interrupts import Stopped
from .errors import ViewerError, require_meshcat
from .geometry import MeshRefused
from .html import write_animation
from .scene import DEFAULT_MAX_FPS, Scene, ViewOptions, ViewRun, build_scene
from .server import MeshcatServer, check_zmq_url

ANIMATION_FILE = "animation.html"


def _zmq_url_argument(text: str) -> str:
    try:
        return check_zmq_url(text)
    except ViewerError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix("--zmq-url ")) from None


def check_view_fps(fps: float) -> float:
    """``fps`` if it is finite and >= 0 (0: one frame per sample), else ViewerError."""
    if not (math.isfinite(fps) and fps >= 0):
        raise ViewerError(f"--view-fps must be a finite number >= 0 (0: every sample), got {fps:g}")
    return fps


def _view_fps_argument(text: str) -> float:
    try:
        fps = float(text)
        check_view_fps(fps)
    except (ValueError, ViewerError):
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a frame rate: give a finite number >= 0 (0: every sample)"
        ) from None
    return fps


def check_view_server(args: argparse.Namespace) -> None:
    """Before planning: for ``--view``, that meshcat is installed; for ``--zmq-url``, that
    a meshcat server answers there (a ``url`` request, waiting at most
    :data:`.server.CONNECT_TIMEOUT_S`). Raises ViewerError (exit 2) otherwise, so a view
    that cannot be shown fails before any file is written."""
    if not wants_view(args):
        return
    require_meshcat()
    if getattr(args, "zmq_url", None):
        MeshcatServer.connect(args.zmq_url).close()


def add_view_arguments(parser: argparse.ArgumentParser, animation_file: bool = True) -> None:
    """Add the viewer's options to a subcommand's parser."""
    group = parser.add_argument_group("viewer")
    group.add_argument(
        "--view",
        action="store_true",
        help="show the plan in the browser (meshcat) and serve until Ctrl-C",
    )
    group.add_argument(
        "--zmq-url",
        type=_zmq_url_argument,
        default=None,
        metavar="URL",
        help="send the view to the meshcat server at this ZeroMQ address "
        "(e.g. tcp://127.0.0.1:6000) instead of starting one (implies --view)",
    )
    group.add_argument(
        "--view-fps",
        type=_view_fps_argument,
        default=DEFAULT_MAX_FPS,
        metavar="FPS",
        help="at most this many animation frames per second; one frame every "
        f"ceil(1/(dt FPS)) samples (default {DEFAULT_MAX_FPS:g}; 0: every "
        "sample)",
    )
    group.add_argument(
        "--ellipsoid",
        action="store_true",
        help="draw the arm's manipulability ellipsoid at the end-effector",
    )
    if animation_file:
        group.add_argument(
            "--no-animation",
            action="store_true",
            help=f"do not write {ANIMATION_FILE} (the offline animation)",
        )


def view_options(args: argparse.Namespace) -> ViewOptions:
    """The :class:`ViewOptions` of parsed arguments."""
    fps = getattr(args, "view_fps", DEFAULT_MAX_FPS)
    if fps is not None:
        check_view_fps(fps)
    return ViewOptions(max_fps=fps or None, ellipsoid=bool(getattr(args, "ellipsoid", False)))


def wants_view(args: argparse.Namespace) -> bool:
    """Whether ``--view`` (or ``--zmq-url``) was given."""
    return bool(getattr(args, "view", False) or getattr(args, "zmq_url", None))


def write_animation_file(
    out_dir: str | Path,
    runs: Sequence[ViewRun],
    args: argparse.Namespace,
    title: str = "mmplan",
    shown_dir: str | Path | None = None,
) -> tuple[Path | None, Scene | None]:
    """Write ``<out_dir>/animation.html`` unless ``--no-animation``; returns its path and
    the scene (to reuse for ``--view``), or ``(None, None)``. ``shown_dir``: the folder
    messages name (the run folder, where ``out_dir`` is its temporary sibling until the
    run is complete); default ``out_dir``.

    The animation is a by-product of a run: if it cannot be built (meshcat missing, a
    mesh not found) a warning says why on stderr and the run goes on; ``--view`` then
    reports the error itself.
    """
    if getattr(args, "no_animation", False):
        return None, None
    runs = [r for r in runs if len(r.result.t)]
    if not runs:
        return None, None
    path = Path(out_dir) / ANIMATION_FILE
    try:
        scene = build_scene_reporting(runs, view_options(args))
        return write_animation(path, scene, title), scene
    except ViewerError as exc:
        shown = Path(shown_dir if shown_dir is not None else out_dir) / ANIMATION_FILE
        print(f"warning: {shown} not written: {exc}", file=sys.stderr)
        return None, None


def build_scene_reporting(runs: Sequence[ViewRun], options: ViewOptions) -> Scene:
    """:func:`build_scene`, printing each refused mesh or texture (MeshRefused) as a
    ``warning:`` line on stderr, once."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", MeshRefused)
        scene = build_scene(runs, options)
    for message in dict.fromkeys(str(w.message) for w in caught if w.category is MeshRefused):
        print(f"warning: {message}", file=sys.stderr)
    return scene


def view_runs(runs: Sequence[ViewRun], args: argparse.Namespace, scene: Scene | None = None) -> int:
    """Show ``runs`` live if ``--view``/``--zmq-url`` was given; returns the exit status
    (0, also after Ctrl-C). Raises ViewerError when no server can be started or reached."""
    if not wants_view(args):
        return 0
    if scene is None:
        runs = [r for r in runs if len(r.result.t)]
        if not runs:
            raise ViewerError("nothing to view: the runs have no samples")
        scene = build_scene_reporting(runs, view_options(args))
    server = None
    try:
        if args.zmq_url:
            server = MeshcatServer.connect(args.zmq_url)
        else:
            server = MeshcatServer.start()
        for note in server.notes:
            print(f"viewer: {note}", file=sys.stderr)
        server.send(scene)
        print(f"viewer: {server.web_url}", flush=True)
        if server.process is None:
            print(f"viewer: scene sent to the meshcat server at {server.zmq_url}", flush=True)
            return 0
        print("viewer: serving; press Ctrl-C to stop", flush=True)
        while server.alive():
            time.sleep(0.2)
        status = server.process.poll()
        print(
            f"viewer: the meshcat server stopped unexpectedly (exit status {status})",
            file=sys.stderr,
            flush=True,
        )
        raise ServerStopped(EXIT_ERROR)
    except Stopped:  # SIGTERM, SIGHUP: the CLI exits 128 + N (143 for SIGTERM)
        print("viewer: stopped", flush=True)
        raise
    except KeyboardInterrupt:  # Ctrl-C is how a view is meant to end: status 0
        print("viewer: stopped", flush=True)
        return 0
    finally:
        if server is not None:
            server.close()
