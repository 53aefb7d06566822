"""Shared fixtures: the paper's robot and task files, built once per session."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = ROOT / "robots"
CONFIGS = ROOT / "configs"
PAPER_URDF = ROBOTS / "unicycle_scara.urdf"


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
