"""The shipped robots and task files, found in an installed wheel or in a checkout.

The repository's top-level ``robots/`` and ``configs/`` are the package data
``mmplan.data.robots`` and ``mmplan.data.configs`` of the wheel (``setup.py`` maps them),
so a plain ``pip install`` carries the paper's robot and every shipped task file. In a
checkout (an editable install, or ``PYTHONPATH=src``) they are read where they are. The
task files name their robot as ``../robots/<name>.urdf``, which holds in both layouts.

An *example* is a group of shipped task files that share a name before
``_eq13`` / ``_eq20`` (``paper``: ``paper_eq13.yaml``, ``paper_eq20.yaml``), with the
packaged robots they use (:func:`example_files`).
"""

from __future__ import annotations

import re
from pathlib import Path

from ..exceptions import MmplanError, did_you_mean

ROBOTS = "robots"
CONFIGS = "configs"

#: A task file name of an example: ``<example>_<generator>.yaml``.
_EXAMPLE_FILE = re.compile(r"^(?P<example>.+)_(?P<generator>eq13|eq20)\.yaml$")


def data_dir(kind: str) -> Path:
    """Folder of the shipped ``robots`` or ``configs``: the package's own copy (a wheel),
    else the checkout's top-level folder (``src/mmplan/data`` -> the repository)."""
    packaged = Path(__file__).resolve().parent / kind
    if packaged.is_dir():
        return packaged
    checkout = Path(__file__).resolve().parents[3]
    if (checkout / kind).is_dir() and (checkout / "pyproject.toml").is_file():
        return checkout / kind
    raise MmplanError(
        f"the shipped {kind}/ folder is missing from this installation "
        f"(looked in {packaged} and {checkout / kind}); reinstall mmplan"
    )


def packaged_robots() -> dict[str, Path]:
    """Name (file stem) -> URDF of every packaged robot, sorted by name."""
    return {p.stem: p for p in sorted(data_dir(ROBOTS).glob("*.urdf"))}


def packaged_robot(name: str) -> Path | None:
    """The packaged URDF named ``name`` (``unicycle_scara``), or None."""
    if not name or "/" in name or "\\" in name or name.endswith(".urdf"):
        return None
    return packaged_robots().get(name)


def examples() -> dict[str, list[Path]]:
    """Example name -> its shipped task files, sorted (``paper``, ``panda_pose``, ...)."""
    found: dict[str, list[Path]] = {}
    for path in sorted(data_dir(CONFIGS).glob("*.yaml")):
        match = _EXAMPLE_FILE.match(path.name)
        if match:
            found.setdefault(match.group("example"), []).append(path)
    return found


def example_files(name: str) -> dict[str, Path]:
    """Files of example ``name``: relative path in the written folder -> shipped file
    (``configs/<task>.yaml`` for its task files, ``robots/<robot>.urdf`` for each
    packaged robot they name as ``../robots/<robot>.urdf``)."""
    import yaml

    known = examples()
    if name not in known:
        raise MmplanError(
            f"unknown example '{name}'{did_you_mean(name, known)}; examples: {', '.join(known)}"
        )
    files: dict[str, Path] = {}
    robots = data_dir(ROBOTS)
    for path in known[name]:
        files[f"{CONFIGS}/{path.name}"] = path
        robot = (yaml.safe_load(path.read_text()) or {}).get("robot", {})
        for key in ("urdf", "arm"):
            value = robot.get(key) if isinstance(robot, dict) else None
            if isinstance(value, str) and value.startswith(f"../{ROBOTS}/"):
                urdf = robots / value.removeprefix(f"../{ROBOTS}/")
                if not urdf.is_file():
                    raise MmplanError(f"{path}: key 'robot.{key}': {urdf} is not shipped")
                files[f"{ROBOTS}/{urdf.name}"] = urdf
    return files


__all__ = [
    "CONFIGS",
    "ROBOTS",
    "data_dir",
    "example_files",
    "examples",
    "packaged_robot",
    "packaged_robots",
]
