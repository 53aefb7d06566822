"""Start-up: `mmplan --version` and `mmplan validate` import nothing they do not need
(matplotlib, meshcat, numba, scipy, yourdfpy, tqdm); numeric noise never reaches the
user (no RuntimeWarning on stderr, an overflow is a divergence, not a lost rank).
Timings are measured in scripts/bench.py (startup.version_s, startup.validate_s)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from .conftest import CONFIGS, ROOT, paper_config_copy

HEAVY = ("matplotlib", "meshcat", "numba", "scipy", "yourdfpy", "trimesh", "tqdm", "zmq")
ENV = {**os.environ, "PYTHONPATH": str(ROOT / "src")}


#: mmplan modules a validate of a task without collision constraints (the paper's: no
#: collision geometry, no obstacles) does not need: the verdict store (with --no-cache),
#: the run's integration and recording loop, the collision model, distances and rows,
#: the mesh lookup (importlib.metadata). tests/test_architecture.py: OFF_START_UP.
UNUSED_BY_VALIDATE = (
    "mmplan.verdicts",
    "mmplan.integrators",
    "mmplan.events",
    "mmplan.recorder",
    "mmplan.result",
    "mmplan.collision.build",
    "mmplan.collision.constraints",
    "mmplan.collision.distances",
    "mmplan.collision.geometry",
    "mmplan.collision.record",
    "mmplan.mesh_paths",
)


def imported_by(*argv: str, among: tuple[str, ...] = HEAVY) -> list[str]:
    """Modules of ``among`` (default the heavy ones) in sys.modules after `mmplan ARGV`
    ran in a fresh interpreter."""
    probe = (
        "import sys\nfrom mmplan.cli import main\n"
        "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
        f"print('HEAVY=' + ','.join(m for m in {among!r} if m in sys.modules))"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe, *argv], capture_output=True, text=True, env=ENV, timeout=60
    )
    line = [x for x in done.stdout.splitlines() if x.startswith("HEAVY=")]
    assert line, done.stdout + done.stderr
    return [m for m in line[0][len("HEAVY=") :].split(",") if m]


@pytest.mark.parametrize(
    "argv",
    [("--version",), ("validate", str(CONFIGS / "paper_eq20.yaml"))],
    ids=["version", "validate"],
)
def test_start_up_imports_nothing_heavy(argv):
    """--version and validate of the paper config load none of the heavy modules."""
    assert imported_by(*argv) == []


def test_validate_without_collision_imports_only_what_it_needs():
    """validate --no-cache of the paper config (no collision geometry, no obstacles)
    loads no collision model, no run loop and no verdict store; a task with collision
    rows (z1_table_post: shapes and obstacles) loads the collision modules it describes."""
    paper = str(CONFIGS / "paper_eq20.yaml")
    assert imported_by("validate", "--no-cache", paper, among=UNUSED_BY_VALIDATE) == []
    table = str(CONFIGS / "z1_table_post_eq20.yaml")
    built = imported_by("validate", "--no-cache", table, among=UNUSED_BY_VALIDATE)
    assert "mmplan.collision.constraints" in built and "mmplan.verdicts" not in built


def test_only_a_plain_validate_imports_the_verdict_store():
    """mmplan.verdicts (hashlib, json) is imported by no command line but the program's
    `validate FILE` (which reads and stores verdicts: tests/test_validate_cache.py):
    not at mmplan.cli's import, not by --version or info."""
    paper = str(CONFIGS / "paper_eq20.yaml")
    assert imported_by("--version", among=("mmplan.verdicts",)) == []
    assert imported_by("info", paper, among=("mmplan.verdicts",)) == []


def test_import_mmplan_is_light():
    """`import mmplan` loads no Pinocchio, numba or matplotlib; names resolve on use."""
    probe = (
        "import sys, mmplan\nprint(sorted(m for m in ('pinocchio', 'numba', 'matplotlib',"
        " 'scipy') if m in sys.modules))\nprint(mmplan.Planner.__name__, mmplan.__version__)"
    )
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=ENV)
    assert done.stdout.splitlines() == ["[]", "Planner 0.1.0"], done.stderr


def test_overflow_is_a_divergence_without_warnings(tmp_path):
    """A state that overflows (x_c = 1e300): status diverged, 'numeric overflow' (not
    'lost rank'), exit 3, and no numpy RuntimeWarning on stderr."""
    config = paper_config_copy(tmp_path, duration=0.5)
    config.write_text(config.read_text().replace("x_c: 0.0", "x_c: 1.0e+300"))
    out = tmp_path / "out"
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "mmplan.cli",
            "run",
            str(config),
            "--out",
            str(out),
            "--quiet",
            "--no-figures",
        ],
        capture_output=True,
        text=True,
        env=ENV,
        timeout=120,
    )
    assert done.returncode == 3, done.stderr
    assert "RuntimeWarning" not in done.stderr and "lost rank" not in done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "diverged" and "numeric overflow" in summary["message"]


def test_program_exit_freezes_the_collector_only_as_a_program(tmp_path):
    """`main()` as the program (no argv) calls gc.freeze before the process exits (the
    final collection then skips the objects built: shorter exit); `main(argv)` in-process
    leaves the collector alone."""
    probe = (
        "import gc, sys\nfrom mmplan.cli import main\n"
        "try:\n    main(['validate', sys.argv[1]])\nexcept SystemExit:\n    pass\n"
        "print('IN_PROCESS', gc.get_freeze_count())\n"
        "sys.argv = ['mmplan', 'validate', sys.argv[1]]\nmain()\n"
        "print('PROGRAM', gc.get_freeze_count() > 0)"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe, str(CONFIGS / "paper_eq20.yaml")],
        capture_output=True,
        text=True,
        env=ENV,
        timeout=60,
    )
    assert "IN_PROCESS 0" in done.stdout and "PROGRAM True" in done.stdout, done.stderr
