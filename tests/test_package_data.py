"""Package data: the wheel carries the paper's robot and every shipped task file, a fresh
venv with only that wheel runs ``mmplan example paper`` and a ``run`` on what it wrote,
a task file may name a packaged robot, and ``mmplan example`` refuses bad input."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest
import yaml

from mmplan.cli import main
from mmplan.config import load_task_file
from mmplan.data import data_dir, example_files, examples, packaged_robots
from mmplan.exceptions import ConfigError
from mmplan.planner import Planner

from .conftest import CONFIGS, ROBOTS, ROOT

#: What a wheel is built from (a copy, so the checkout gets no build/ or egg-info).
SOURCES = ("setup.py", "pyproject.toml", "README.md", "src", "robots", "configs")


def source_copy(base: Path) -> Path:
    """A copy of what a wheel is built from (the checkout gets no build/ or egg-info)."""
    source = base / "source"
    source.mkdir()
    for name in SOURCES:
        if (ROOT / name).is_dir():
            shutil.copytree(
                ROOT / name, source / name, ignore=shutil.ignore_patterns("__pycache__")
            )
        else:
            shutil.copy2(ROOT / name, source / name)
    return source


class FreshVenv:
    """A new venv without pip or setuptools of its own: this interpreter's site-packages
    (its pip, setuptools and mmplan's dependencies) are added after the venv's own, less
    any folder holding another mmplan."""

    def __init__(self, folder: Path):
        subprocess.run(
            [sys.executable, "-m", "venv", "--without-pip", str(folder)], check=True, timeout=120
        )
        self.bin = folder / "bin"
        self.env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        # the kernels of a fresh install would compile first (10-15 s); run them as Python
        self.env["NUMBA_DISABLE_JIT"] = "1"
        self.site = self.python("-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])")
        deps = sysconfig.get_paths()["purelib"]
        (Path(self.site) / "zz_dependencies.pth").write_text(
            f"import os, site, sys; site.addsitedir({deps!r}); sys.path[:] = [p for p in "
            f"sys.path if p == {self.site!r} or not os.path.isdir(os.path.join(p, 'mmplan'))]\n"
        )

    def python(self, *args: str) -> str:
        done = subprocess.run(
            [str(self.bin / "python"), *args],
            env=self.env,
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert done.returncode == 0, done.stderr
        return done.stdout.strip()

    def install(self, *args: str) -> None:
        self.python("-m", "pip", "install", "-q", "--no-deps", "--no-index", *args)

    def mmplan(self, cwd: Path, *args: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            [str(self.bin / "mmplan"), *args],
            cwd=cwd,
            env=self.env,
            capture_output=True,
            text=True,
            timeout=300,
        )


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel, built offline from a copy of the checkout."""
    base = tmp_path_factory.mktemp("wheel")
    source = source_copy(base)
    command = [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation"]
    command += ["--no-index", "-q", "-w", str(base / "dist"), str(source)]
    subprocess.run(command, check=True, capture_output=True, timeout=300)
    (path,) = (base / "dist").glob("mmplan-*.whl")
    return path


def test_wheel_holds_the_robots_and_task_files(wheel):
    with zipfile.ZipFile(wheel) as archive:
        names = set(archive.namelist())
        for folder, pattern in ((ROBOTS, "*.urdf"), (CONFIGS, "*.yaml")):
            shipped = sorted(folder.glob(pattern))
            assert shipped
            for path in shipped:
                member = f"mmplan/data/{folder.name}/{path.name}"
                assert member in names, member
                assert archive.read(member) == path.read_bytes()
        assert "mmplan/py.typed" in names and "mmplan/data/__init__.py" in names
        assert not [n for n in names if n.startswith(("robots/", "configs/", "tests/"))]


def test_fresh_venv_runs_the_example(wheel, tmp_path):
    venv = FreshVenv(tmp_path / "venv")
    venv.install(str(wheel))
    work = tmp_path / "work"
    work.mkdir()
    where = venv.python("-c", "import mmplan; print(mmplan.__file__)")
    assert where.startswith(venv.site), where

    def mmplan(*args: str) -> subprocess.CompletedProcess:
        return venv.mmplan(work, *args)

    written = mmplan("example", "paper", "--out", "paper")
    assert written.returncode == 0, written.stderr
    folder = work / "paper"
    assert (folder / "robots" / "unicycle_scara.urdf").read_bytes() == (
        ROBOTS / "unicycle_scara.urdf"
    ).read_bytes()
    config = folder / "configs" / "paper_eq20.yaml"
    assert config.read_bytes() == (CONFIGS / "paper_eq20.yaml").read_bytes()
    # a user edits the task file (a short run) and runs it
    config.write_text(config.read_text().replace("duration: 30.0", "duration: 0.2"))
    ran = mmplan("run", "paper/configs/paper_eq20.yaml", "--out", "run", "--quiet",
                 "--no-figures", "--no-animation")  # fmt: skip
    assert ran.returncode == 0, ran.stderr
    rows = (work / "run" / "trajectory.csv").read_text().splitlines()
    assert len(rows) == 1 + 21
    resolved = yaml.safe_load((work / "run" / "config.resolved.yaml").read_text())
    assert resolved["robot"]["urdf"] == str(folder / "robots" / "unicycle_scara.urdf")


def test_editable_install_reads_the_checkouts_folders(tmp_path):
    source = source_copy(tmp_path)
    urdf = source / "robots" / "unicycle_scara.urdf"
    urdf.write_text(urdf.read_text() + "<!-- edited in this checkout -->\n")
    venv = FreshVenv(tmp_path / "venv")
    venv.install("--no-build-isolation", "-e", str(source))
    where = venv.python("-c", "import mmplan; print(mmplan.__file__)")
    assert where == str(source / "src" / "mmplan" / "__init__.py")
    written = venv.mmplan(tmp_path, "example", "paper", "--out", "paper")
    assert written.returncode == 0, written.stderr
    assert (tmp_path / "paper" / "robots" / "unicycle_scara.urdf").read_text() == urdf.read_text()


def test_task_file_may_name_a_packaged_robot(tmp_path):
    data = yaml.safe_load((CONFIGS / "paper_eq20.yaml").read_text())
    data["robot"]["urdf"] = "unicycle_scara"
    data["simulation"]["duration"] = 0.05
    path = tmp_path / "named.yaml"
    path.write_text(yaml.safe_dump(data))
    planner = Planner.from_yaml(path)
    assert Path(planner.model.urdf_path) == packaged_robots()["unicycle_scara"]
    assert planner.model.coordinate_names[-2:] == ("q_1", "q_2")
    # its run folder keeps the name, and reads back (here: for export)
    out = tmp_path / "run"
    assert main(["run", str(path), "--out", str(out), "--quiet", "--no-figures",
                 "--no-animation"]) == 0  # fmt: skip
    assert yaml.safe_load((out / "config.resolved.yaml").read_text())["robot"]["urdf"] == (
        "unicycle_scara"
    )
    assert main(["export", str(out), "--format", "csv", "-o", str(tmp_path / "x.csv")]) == 0
    data["robot"]["urdf"] = "unicycle_scra"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as error:
        Planner.from_yaml(path)
    assert error.value.key == "robot.urdf"
    assert "did you mean 'unicycle_scara'" in str(error.value)
    assert "packaged robots, named without a path: panda_diffdrive" in str(error.value)


def test_every_example_is_written_complete_and_builds(tmp_path):
    assert data_dir("robots") == ROBOTS and data_dir("configs") == CONFIGS  # a checkout
    found = examples()
    assert "paper" in found and "z1_position_waypoints" in found
    assert sum(len(v) for v in found.values()) == len(list(CONFIGS.glob("*_eq[12][03].yaml")))
    for name in found:
        out = tmp_path / name
        assert main(["example", name, "--out", str(out), "--quiet"]) == 0
        files = example_files(name)
        assert sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()) == sorted(
            [*files, "README.md"]
        )
        first = out / next(r for r in files if r.startswith("configs/"))
        Planner.from_task_file(load_task_file(first))  # its robot resolves from the folder


def test_example_bad_input_exits_2_and_writes_nothing(tmp_path, capsys):
    assert main(["example", "papr", "--out", str(tmp_path / "x")]) == 2
    assert "unknown example 'papr' (did you mean 'paper'?)" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
    out = tmp_path / "y"
    (out / "configs").mkdir(parents=True)
    (out / "configs" / "paper_eq13.yaml").write_text("mine\n")
    assert main(["example", "paper", "--out", str(out)]) == 2
    assert "already exist" in capsys.readouterr().err
    assert sorted(p.name for p in out.rglob("*")) == ["configs", "paper_eq13.yaml"]
    assert (out / "configs" / "paper_eq13.yaml").read_text() == "mine\n"
    (tmp_path / "file").write_text("")
    assert main(["example", "paper", "--out", str(tmp_path / "file")]) == 2
    assert main(["example"]) == 2
    assert "--list" in capsys.readouterr().err
    assert main(["example", "--list"]) == 0
    assert "paper" in capsys.readouterr().out
