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
