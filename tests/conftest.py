"""Shared fixtures: the paper's robot and task files, built once per session."""

from __future__ import annotations

import contextlib
import fcntl
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = ROOT / "robots"
CONFIGS = ROOT / "configs"
PAPER_URDF = ROBOTS / "unicycle_scara.urdf"


#: A cold numba cache (a fresh clone) compiles the kernels on first use, which takes tens
#: of seconds on a slow machine; each warm-up below is bounded by this [s].
WARM_UP_TIMEOUT = 900


#: The name of this pytest-xdist worker (``gw0``, ``gw1``...), or None in a plain run.
XDIST_WORKER = os.environ.get("PYTEST_XDIST_WORKER")


def load_script(name: str):
    """``scripts/<name>.py`` imported as module ``name`` (registered while it runs: a
    script's dataclasses look their module up), not left in ``sys.modules``."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    finally:
        del sys.modules[name]
    return module


def pytest_collection_modifyitems(session, config, items):
    """tests/test_bench.py's tests run last in a plain run, their report made in the
    background meanwhile (:data:`BACKGROUND_BENCH`); among xdist workers they run first,
    the benchmark in its worker while the other works through the rest."""
    in_worker = XDIST_WORKER is not None
    items.sort(key=lambda item: (item.path.name == "test_bench.py") != in_worker)  # stable


#: The quick benchmark of tests/test_bench.py, started in the background once the kernels
#: are compiled (it then runs on the core the rest of the suite leaves idle): the process
#: and the JSON report it writes.
BACKGROUND_BENCH: dict[str, object] = {}


@pytest.fixture(scope="session", autouse=True)
def compiled_kernels(tmp_path_factory, request):
    """Compile every numba kernel a plan and a vibration run use, once per test session
    and before any test starts: ``mmplan run`` of the paper (Eq. (20) and Eq. (13)) and
    ``mmplan vibration``, in child processes that fill numba's on-disk cache (beside the
    sources). Tests that time a real process (signals, the live viewer) then meet a warm
    cache whatever the machine and whatever test runs first. When tests/test_bench.py is
    collected, ``scripts/bench.py --quick`` then starts in the background (ended at the
    end of the session if still running)."""
    folder = tmp_path_factory.mktemp("warm_up")
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    with first_worker_compiles(tmp_path_factory):
        warm_up(folder, env)
    if XDIST_WORKER is None and any(
        item.path.name == "test_bench.py" for item in request.session.items
    ):
        report = folder / "bench.json"
        BACKGROUND_BENCH["report"] = report
        BACKGROUND_BENCH["process"] = subprocess.Popen(
            [sys.executable, str(ROOT / "scripts" / "bench.py"), "--quick", "--json", str(report)],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )
    yield
    process = BACKGROUND_BENCH.pop("process", None)
    if isinstance(process, subprocess.Popen) and process.poll() is None:
        process.kill()
        process.wait()


@contextlib.contextmanager
def first_worker_compiles(tmp_path_factory):
    """Among xdist workers, one compiles the kernels while the others wait for it (then
    find numba's cache warm), instead of all compiling the same kernels at once: a lock
    file in the folder the workers' temporary folders share."""
    if XDIST_WORKER is None:
        yield
        return
    lock = tmp_path_factory.getbasetemp().parent / "compiled_kernels.lock"
    with open(lock, "w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def warm_up(folder: Path, env: dict[str, str]) -> None:
    """Run the paper's plans and its vibration run briefly, so numba's cache is filled."""
    for name, command in (
        ("paper_eq20", "run"),
        ("paper_eq13", "run"),
        ("paper_eq20", "vibration"),
    ):
        config = paper_config_copy(folder, name, duration=0.05)
        out = folder / f"{command}_{name}"
        args = [command, str(config), "--out", str(out), "--quiet"]
        args += ["--no-figures"] if command == "run" else []
        subprocess.run(
            [sys.executable, "-m", "mmplan.cli", *args],
            env=env,
            capture_output=True,
            timeout=WARM_UP_TIMEOUT,
            check=False,  # a failing command fails in its own tests, with its message
        )


@pytest.fixture(scope="session")
def paper_model():
    from mmplan.model import RobotModel

    return RobotModel(PAPER_URDF)


@pytest.fixture(scope="session")
def paper_platform(paper_model):
    from mmplan.platforms import DifferentialDrive

    return DifferentialDrive(paper_model, ("phi_1", "phi_2"), 0.075, 0.3)


@pytest.fixture
def rng():
    return np.random.default_rng(20150101)


def paper_config_copy(tmp_path: Path, name: str = "paper_eq20", **simulation) -> Path:
    """A copy of ``configs/<name>.yaml`` in ``tmp_path`` with the URDF path made absolute
    and ``simulation`` keys overridden (e.g. a short ``duration``); a new file per call."""
    import yaml

    data = yaml.safe_load((CONFIGS / f"{name}.yaml").read_text())
    data["robot"]["urdf"] = str(PAPER_URDF)
    data["simulation"].update(simulation)
    path = tmp_path / f"{name}.yaml"
    k = 0
    while path.exists():
        k += 1
        path = tmp_path / f"{name}_{k}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path
