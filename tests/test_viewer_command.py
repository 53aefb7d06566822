"""``mmplan view RUN_DIR``: a saved run shows the same animation as the run itself."""

from __future__ import annotations

import numpy as np
import pytest

from mmplan.cli import main
from mmplan.commands.view import saved_view_run
from mmplan.config import dump_resolved, load_task_file
from mmplan.planner import Planner
from mmplan.result import summarize
from mmplan.run_folder import write_run
from mmplan.viewer import ViewRun, build_scene
from mmplan.viewer.html import offline_problems

from .conftest import CONFIGS, PAPER_URDF


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """A 1 s run planned in-process and written as mmplan run writes it."""
    text = (CONFIGS / "paper_eq20.yaml").read_text().replace("duration: 30.0", "duration: 1.0")
    text = text.replace("../robots/", f"{PAPER_URDF.parent}/")
    root = tmp_path_factory.mktemp("view")
    (root / "short.yaml").write_text(text)
    loaded = load_task_file(root / "short.yaml")
    planner = Planner.from_task_file(loaded)
    result = planner.run()
    summary = summarize(result)
    write_run(root / "out", result, summary, dump_resolved(loaded))
    return root / "out", planner, result


def _animation(scene):
    (command,) = [c for c in scene.commands if c["type"] == "set_animation"]
    return command["animations"]


def test_saved_run_animates_like_the_planned_one(saved):
    """The scene of the saved folder has the same keyframes as the scene of the Result."""
    out, planner, result = saved
    direct = build_scene([ViewRun.from_planner("paper_eq20", planner, result)])
    again = build_scene([saved_view_run(out)])
    assert again.runs[0].name == "paper_eq20"
    a, b = _animation(direct), _animation(again)
    assert [x["path"] for x in a] == [x["path"] for x in b]
    for clip_a, clip_b in zip(a, b, strict=True):
        for track_a, track_b in zip(
            clip_a["clip"]["tracks"], clip_b["clip"]["tracks"], strict=True
        ):
            values_a = np.array([k["value"] for k in track_a["keys"]])
            values_b = np.array([k["value"] for k in track_b["keys"]])
            np.testing.assert_allclose(values_b, values_a, rtol=0, atol=1e-12)


def test_view_html_writes_offline_page(saved, tmp_path, capsys):
    """``mmplan view DIR --html FILE`` writes a self-contained page and exits 0."""
    out, _, result = saved
    page = tmp_path / "saved.html"
    assert main(["view", str(out), "--html", str(page), "--view-fps", "0"]) == 0
    assert f"({len(result.t)} frames)" in capsys.readouterr().out
    assert offline_problems(page.read_text()) == []


def test_view_of_missing_folder_is_an_input_error(tmp_path, capsys):
    """A folder that is not a run folder is exit status 2 with the folder named."""
    assert main(["view", str(tmp_path / "nope")]) == 2
    assert "no such run folder" in capsys.readouterr().err


def test_server_that_dies_while_serving_exits_1(saved, capsys, monkeypatch):
    """A meshcat server child that dies while --view serves: one clean line naming its exit
    status, exit status 1 (an error, not invalid input), no object repr or server log."""
    import subprocess
    import sys

    from mmplan.viewer.server import MeshcatServer

    class DyingServer(MeshcatServer):
        def send(self, scene):
            """Accept the scene without a server."""

    def start(timeout=None):
        child = subprocess.Popen([sys.executable, "-c", "import sys; sys.exit(7)"])
        return DyingServer("tcp://127.0.0.1:1", "http://127.0.0.1:1/static/", child)

    monkeypatch.setattr(MeshcatServer, "start", staticmethod(start))
    out, _, _ = saved
    with pytest.raises(SystemExit) as exc:
        main(["view", str(out)])
    assert exc.value.code == 1
    err = capsys.readouterr().err
    assert err.strip().splitlines() == [
        "viewer: the meshcat server stopped unexpectedly (exit status 7)"
    ]


def test_view_with_malformed_zmq_url_is_an_input_error(saved, capsys):
    """mmplan view DIR --zmq-url foo: exit 2 naming the URL, no zmq traceback."""
    out, _, _ = saved
    with pytest.raises(SystemExit) as exc:
        main(["view", str(out), "--zmq-url", "foo"])
    assert exc.value.code == 2
    assert "'foo' is not a ZeroMQ address" in capsys.readouterr().err


def test_view_with_negative_view_fps_is_a_parse_error(saved, tmp_path, capsys):
    """mmplan view DIR --view-fps -1: exit 2 at argument parsing naming the value, no
    animation written."""
    out, _, _ = saved
    page = tmp_path / "a.html"
    with pytest.raises(SystemExit) as exc:
        main(["view", str(out), "--html", str(page), "--view-fps", "-1"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "--view-fps" in err and "'-1'" in err and ">= 0" in err
    assert not page.exists()


def test_view_html_with_absent_zmq_server_writes_nothing(saved, tmp_path, capsys, monkeypatch):
    """mmplan view DIR --html FILE --zmq-url (nothing listening): exit 2, FILE not written."""
    import socket

    import mmplan.viewer.server

    monkeypatch.setattr(mmplan.viewer.server, "CONNECT_TIMEOUT_S", 0.3)
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        url = f"tcp://127.0.0.1:{s.getsockname()[1]}"
    out, _, _ = saved
    page = tmp_path / "a.html"
    assert main(["view", str(out), "--html", str(page), "--zmq-url", url]) == 2
    assert f"no meshcat server answers at --zmq-url {url}" in capsys.readouterr().err
    assert not page.exists()


def test_sigterm_while_serving_exits_143(saved):
    """A real `mmplan view DIR` given SIGTERM while it serves (its meshcat server bound to
    127.0.0.1): exit 143 with the CLI's one line, as every command, no traceback, and
    its server gone. The process is ended on every path."""
    import os
    import signal
    import subprocess
    import sys
    import threading
    import urllib.error
    import urllib.request

    pytest.importorskip("meshcat")
    out, _, _ = saved
    process = subprocess.Popen(
        [sys.executable, "-m", "mmplan", "view", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    watchdog = threading.Timer(180, process.kill)  # a hang fails, never blocks the suite
    watchdog.start()
    try:
        url = None
        assert process.stdout is not None
        for line in iter(process.stdout.readline, ""):
            if line.startswith("viewer: http"):
                url = line.split()[1]
            if "press Ctrl-C" in line:
                break
        assert url is not None and url.startswith("http://127.0.0.1:"), process.communicate()
        process.send_signal(signal.SIGTERM)
        rest, err = process.communicate(timeout=60)
    finally:
        watchdog.cancel()
        if process.poll() is None:
            process.kill()
            process.communicate()
    assert process.returncode == 143, err
    assert "viewer: stopped" in rest
    assert err.strip().splitlines()[-1] == "stopped by SIGTERM; nothing half-written was left"
    assert "Traceback" not in err
    with pytest.raises((urllib.error.URLError, ConnectionError, OSError)):
        urllib.request.urlopen(url, timeout=5)
