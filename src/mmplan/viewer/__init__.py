"""Watching a plan in the browser with meshcat: live, or as a self-contained HTML file.

Modules, one concept each: :mod:`.geometry` (URDF visuals, mesh paths), :mod:`.motion`
(forward kinematics of a run, frames), :mod:`.objects` (meshcat objects),
:mod:`.animation` (keyframe tracks), :mod:`.scene` (the whole view as meshcat commands),
:mod:`.html` (``animation.html``), :mod:`.server` (a live meshcat server) and
:mod:`.cli` (the ``--view`` options). meshcat is imported only when a scene object is
built, so importing this package (and planning) never needs it.
"""

from .cli import add_view_arguments, view_runs, write_animation_file
from .errors import ViewerError
from .scene import Scene, ViewOptions, ViewRun, build_scene

__all__ = [
    "Scene",
    "ViewOptions",
    "ViewRun",
    "ViewerError",
    "add_view_arguments",
    "build_scene",
    "view_runs",
    "write_animation_file",
]
