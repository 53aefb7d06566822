"""A self-contained ``animation.html``: meshcat's viewer with the scene baked in.

The page inlines meshcat's ``main.min.js`` (three.js and the viewer, from the installed
``meshcat`` package) and the scene's commands as base64 msgpack strings, decoded and
applied in order when the page loads, so it plays offline from ``file://`` with nothing
fetched (no server, no network; :func:`offline_problems` checks the text). The viewer
object is ``window.viewer`` (a ``MeshCat.Viewer``) and ``window.mmplanReady`` is true
once every command has been applied.
"""

from __future__ import annotations

import base64
import html
import os
import re
from pathlib import Path

from ..output import write_atomic
from .errors import ViewerError, require_meshcat
from .scene import Scene

_TEMPLATE = """<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>
{viewer_js}
</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
window.viewer = viewer;
(function () {{
  var commands = [
{commands}
  ];
  for (var i = 0; i < commands.length; i++) {{
    var text = atob(commands[i]);
    var bytes = new Uint8Array(text.length);
    for (var j = 0; j < text.length; j++) bytes[j] = text.charCodeAt(j);
    viewer.handle_command_bytearray(bytes);
  }}
  window.mmplanReady = true;
}})();
</script>
</body>
</html>
"""

#: Text that would make a page load something from the network.
_NETWORK_PATTERNS = (
    re.compile(r"""<script[^>]*\ssrc\s*=""", re.I),
    re.compile(r"""<link[^>]*\shref\s*=""", re.I),
    re.compile(r"""\s(?:src|href)\s*=\s*["']?(?:https?:)?//""", re.I),
    re.compile(r"""url\(\s*["']?(?:https?:)?//""", re.I),
    re.compile(r"""(?:fetch|import)\s*\(\s*["'](?:https?:)?//""", re.I),
)


def viewer_js() -> str:
    """meshcat's bundled browser viewer (``viewer/dist/main.min.js``)."""
    meshcat = require_meshcat()
    path = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ViewerError(f"meshcat's viewer script {path} cannot be read: {exc}") from None
    if "</script" in text.lower():
        raise ViewerError(f"{path} contains '</script' and cannot be inlined")
    return text


def encode_command(command: dict) -> str:
    """base64 of the msgpack encoding of a lowered meshcat command."""
    import umsgpack

    return base64.b64encode(umsgpack.packb(command)).decode("ascii")


def static_html(scene: Scene, title: str = "mmplan") -> str:
    """The page's text (see the module docstring)."""
    commands = ",\n".join(f'    "{encode_command(c)}"' for c in scene.commands)
    return _TEMPLATE.format(title=html.escape(title), viewer_js=viewer_js(), commands=commands)


def offline_problems(page: str) -> list[str]:
    """Snippets of ``page`` that would load a resource (script/link/src/href/url()/fetch
    with a network address); empty for a page that works offline."""
    problems = []
    for pattern in _NETWORK_PATTERNS:
        for match in pattern.finditer(page):
            start = max(match.start() - 20, 0)
            problems.append(page[start : match.end() + 40])
    return problems


def write_animation(path: str | os.PathLike[str], scene: Scene, title: str = "mmplan") -> Path:
    """Write ``animation.html`` atomically; raises ViewerError if it would need the network."""
    page = static_html(scene, title)
    problems = offline_problems(page)
    if problems:
        raise ViewerError(f"{path}: page would load from the network: {problems[:3]}")
    path = Path(path)
    write_atomic(path, page)
    return path
