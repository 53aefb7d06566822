"""A cold numba cache (a fresh install): a stop signal during the kernels' compile stops
a run at once, and a read-only package still caches its kernels (in the user's cache)."""

from __future__ import annotations

import os
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

from .conftest import ROOT, paper_config_copy


def cold_env(cache: Path, **extra: str) -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(ROOT / "src"), "NUMBA_CACHE_DIR": str(cache), **extra}


def test_sigint_while_kernels_compile_exits_130_at_once(tmp_path):
    config = paper_config_copy(tmp_path, duration=0.5)
    out = tmp_path / "out"
    args = ["run", str(config), "--out", str(out), "--no-figures", "--quiet"]
    process = subprocess.Popen(
        [sys.executable, "-m", "mmplan.cli", *args],
        env=cold_env(tmp_path / "numba_cache"),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        time.sleep(4.0)  # imports done or nearly: the kernels compile (tens of seconds cold)
        sent = time.monotonic()
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=60)
        waited = time.monotonic() - sent
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    assert process.returncode == 130, stderr
    assert waited < 5.0, f"exited {waited:.1f} s after SIGINT"
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.glob(".out.*")) == []


def read_only_copy(tmp_path: Path) -> Path:
    """The mmplan package copied under ``tmp_path/site`` without its caches, read-only."""
    site = tmp_path / "site"
    shutil.copytree(
        ROOT / "src" / "mmplan", site / "mmplan", ignore=shutil.ignore_patterns("__pycache__")
    )
    for path in [site, *site.rglob("*")]:
        mode = path.stat().st_mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH)
        path.chmod(mode)
    return site


#: As root, permissions do not stop a write: the child then refuses numba's writes inside
#: the package copy as the operating system does for any other user.
REFUSE_IN_TREE = """
import os, numba.core.caching as caching
def refuse(self, real=caching.InTreeCacheLocator.ensure_cache_path):
    if self.get_cache_path().startswith(os.environ["READ_ONLY_SITE"]):
        raise PermissionError(13, "Permission denied", self.get_cache_path())
    return real(self)
caching.InTreeCacheLocator.ensure_cache_path = refuse
"""


def test_read_only_package_caches_kernels_in_the_user_cache(tmp_path):
    site = read_only_copy(tmp_path)
    home = tmp_path / "home"
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(PYTHONPATH=str(site), HOME=str(home), XDG_CACHE_HOME=str(home / ".cache"))
    env.update(READ_ONLY_SITE=str(site))
    code = (REFUSE_IN_TREE if os.geteuid() == 0 else "") + (
        "import numpy as np; from mmplan.kernels import integrators as k; "
        "print(k.state_within(np.zeros(3), np.zeros(3), 1.0))"
    )
    try:
        done = subprocess.run(
            [sys.executable, "-B", "-c", code],
            env=env,
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert done.returncode == 0, done.stderr
        assert done.stdout.strip() == "True"
        cached = [p.name for p in home.rglob("*.nbi")]
        assert any(name.startswith("integrators.state_within") for name in cached), cached
        assert not list((site / "mmplan").rglob("*.nbi"))
    finally:
        for path in [site, *site.rglob("*")]:
            path.chmod(path.stat().st_mode | stat.S_IWUSR)


def test_sigint_while_vibration_kernels_compile_exits_130_at_once(tmp_path):
    """``mmplan vibration`` of a run folder with a cold numba cache: a SIGINT while its
    own kernels compile (their cache folder made, the step kernel's index not yet
    written) exits 130 at once, leaving no output folder."""
    config = paper_config_copy(tmp_path, duration=0.5)
    run = tmp_path / "run"
    args = ["run", str(config), "--out", str(run), "--no-figures", "--quiet"]
    subprocess.run(
        [sys.executable, "-m", "mmplan.cli", *args],
        env={**os.environ, "PYTHONPATH": str(ROOT / "src")},
        check=True,
        capture_output=True,
        timeout=300,
    )
    cache, out = tmp_path / "numba_cache", tmp_path / "vib"
    process = subprocess.Popen(
        [sys.executable, "-m", "mmplan.cli", "vibration", str(run), "--out", str(out)],
        env=cold_env(cache),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.monotonic() + 240
        while not any(cache.glob("vibration_*")) and time.monotonic() < deadline:
            assert process.poll() is None, process.communicate()
            time.sleep(0.05)
        time.sleep(0.5)  # the compile under way
        compiled = any(cache.glob("vibration_*/kernels.midpoint_step-*.nbi"))
        sent = time.monotonic()
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=120)
        waited = time.monotonic() - sent
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    if compiled and process.returncode == 0:
        pytest.skip("the kernels compiled before the signal came (a fast machine)")
    assert process.returncode == 130, stderr
    assert waited < 5.0, f"exited {waited:.1f} s after SIGINT"
    assert not out.exists()
