"""A family member is one class plus one registry line: the documented platform plugin
and throwaway plugins defined here validate and plan through the task-file path."""

from __future__ import annotations

import re
import sys
import types
from typing import Literal

import numpy as np
import pytest
import yaml

from mmplan.cli import main
from mmplan.config import load_task_file
from mmplan.exceptions import ConfigError
from mmplan.planner import Planner
from mmplan.platforms import PLATFORMS, DifferentialDrive
from mmplan.references import REFERENCES, Reference, ReferenceSample
from mmplan.schema import Real, Section

from .conftest import PAPER_URDF, ROOT

#: The documented example plugin file, as its first line names it.
PLUGIN_FILE = "# src/mmplan/platforms/locked_heading.py"


def documented_plugin(monkeypatch) -> types.ModuleType:
    """The code block of "Write a platform plugin" (docs/robots.md), imported as the
    module ``mmplan.platforms.locked_heading`` (its relative imports resolve there)."""
    text = (ROOT / "docs" / "robots.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    code = [b for b in blocks if b.startswith(PLUGIN_FILE)]
    assert len(code) == 1, "docs/robots.md has no single locked_heading.py example"
    module = types.ModuleType("mmplan.platforms.locked_heading")
    module.__package__ = "mmplan.platforms"
    monkeypatch.setitem(sys.modules, module.__name__, module)
    exec(compile(code[0], "docs/robots.md:locked_heading.py", "exec"), module.__dict__)
    return module


def task_data(platform: dict, reference: dict | None = None, **extra) -> dict:
    """The paper robot with ``platform``: its arm holds the end effector at a point
    (or follows ``reference``) for 0.3 s."""
    return {
        "robot": {"urdf": str(PAPER_URDF)},
        "platform": platform,
        "task": {"type": "position", "frame": "ee", "components": ["x", "y"]},
        "reference": reference or {"type": "point", "position": [0.6, 0.3]},
        "initial_state": {"q": {"theta": 0.3, "q_1": "pi/4", "q_2": "-pi/4"}},
        "simulation": {"duration": 0.3, "dt": 0.01},
        **extra,
    }


def write(tmp_path, data: dict):
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def plan(path) -> tuple[Planner, object]:
    planner = Planner.from_task_file(load_task_file(path))
    return planner, planner.run()


def test_readme_platform_plugin_validates_and_plans(tmp_path, monkeypatch, capsys):
    """The documented LockedHeading plugin, registered by its one line, validates with
    `mmplan validate` and plans: its rows hold (heading fixed, wheel rolling)."""
    module = documented_plugin(monkeypatch)
    monkeypatch.setitem(PLATFORMS, "locked_heading", module.LockedHeading)
    platform = {"type": "locked_heading", "wheel": "phi_1", "wheel_radius": 0.075}
    path = write(tmp_path, task_data(platform, arm_joints=["q_1", "q_2"]))
    assert main(["validate", str(path)]) == 0, capsys.readouterr().err
    assert "valid" in capsys.readouterr().out
    planner, result = plan(path)
    assert isinstance(planner.platform, module.LockedHeading)
    assert result.status == "ok" and len(result.t) == 31
    theta = planner.platform.ith
    assert np.allclose(result.q[:, theta], 0.3, atol=1e-9)
    assert max(result.constraint_residual) < 1e-9


def test_readme_plugin_keys_are_checked(tmp_path, monkeypatch):
    """A misspelt key of the documented plugin's section is named with the closest one."""
    monkeypatch.setitem(PLATFORMS, "locked_heading", documented_plugin(monkeypatch).LockedHeading)
    platform = {"type": "locked_heading", "wheel": "phi_1", "wheel_raduis": 0.075}
    with pytest.raises(ConfigError, match="did you mean 'wheel_radius'") as err:
        load_task_file(write(tmp_path, task_data(platform)))
    assert err.value.key == "platform.wheel_raduis"


class MirroredDrive(DifferentialDrive):
    """A throwaway platform plugin: the differential drive under another type name."""

    type_name = "mirrored_drive"

    class Config(DifferentialDrive.Config):
        type: Literal["mirrored_drive"] = "mirrored_drive"  # type: ignore[assignment]


class Hold(Reference):
    """A throwaway reference: hold ``position`` (a point under another type name)."""

    class Config(Section):
        type: Literal["hold"] = "hold"
        position: tuple[Real, ...]

    def __init__(self, position):
        self.position = np.asarray(position, dtype=float)
        self.dim = self.position.size

    def sample(self, t: float) -> ReferenceSample:
        zero = np.zeros(self.dim)
        return ReferenceSample(self.position.copy(), zero, zero.copy())


def test_a_throwaway_platform_is_one_class_and_one_line(tmp_path, monkeypatch):
    """A plugin defined here and registered by one line validates (its keys checked) and
    plans through a task file like the shipped ones."""
    monkeypatch.setitem(PLATFORMS, "mirrored_drive", MirroredDrive)
    platform = {"type": "mirrored_drive", "wheels": ["phi_1", "phi_2"], "half_axel": 0.3}
    with pytest.raises(ConfigError, match="did you mean 'half_axle'"):
        load_task_file(write(tmp_path, task_data(platform)))
    platform = {"type": "mirrored_drive", "wheels": ["phi_1", "phi_2"]}
    planner, result = plan(write(tmp_path, task_data(platform)))
    assert isinstance(planner.platform, MirroredDrive) and result.status == "ok"
    assert max(result.constraint_residual) < 1e-9
    with pytest.raises(ConfigError, match="key 'platform.wheels'.*unknown joint 'phi_9'"):
        plan(write(tmp_path, task_data({**platform, "wheels": ["phi_1", "phi_9"]})))


def test_a_throwaway_reference_is_one_class_and_one_line(tmp_path, monkeypatch):
    """A reference defined here and registered by one line validates (its type among the
    valid ones, its keys checked) and is tracked through a task file."""
    monkeypatch.setitem(REFERENCES, "hold", Hold)
    platform = {"type": "differential_drive", "wheels": ["phi_1", "phi_2"]}
    with pytest.raises(ConfigError, match="did you mean 'hold'.*valid types: .*hold") as err:
        load_task_file(write(tmp_path, task_data(platform, {"type": "hol"})))
    assert err.value.key == "reference"
    with pytest.raises(ConfigError, match="did you mean 'position'"):
        load_task_file(write(tmp_path, task_data(platform, {"type": "hold", "positon": [1]})))
    reference = {"type": "hold", "position": [0.6, 0.3]}
    planner, result = plan(write(tmp_path, task_data(platform, reference)))
    assert isinstance(planner.task.reference, Hold) and result.status == "ok"
    assert np.allclose(result.reference, [0.6, 0.3])
    with pytest.raises(ConfigError, match="key 'reference'.*dimension 3"):
        plan(write(tmp_path, task_data(platform, {"type": "hold", "position": [0, 0, 1]})))


def test_a_plugin_leaves_the_schema_when_unregistered(tmp_path):
    """After the tests above, their types are unknown again (the schema follows the
    registries)."""
    platform = {"type": "mirrored_drive", "wheels": ["phi_1", "phi_2"]}
    with pytest.raises(ConfigError, match="unknown type 'mirrored_drive'"):
        load_task_file(write(tmp_path, task_data(platform)))
