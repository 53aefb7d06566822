"""docs/task-file.md is what scripts/docs_reference.py makes of the schema today."""

from __future__ import annotations

import importlib.util

from .conftest import ROOT


def load_script():
    spec = importlib.util.spec_from_file_location(
        "docs_reference", ROOT / "scripts" / "docs_reference.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_task_file_reference_is_current():
    """Regenerate with `python scripts/docs_reference.py` when this fails."""
    script = load_script()
    page = (ROOT / "docs" / "task-file.md").read_text()
    assert page == script.render(), "docs/task-file.md is stale: run scripts/docs_reference.py"


def test_reference_names_every_section_and_plugin():
    from mmplan.config import TaskFile
    from mmplan.platforms import PLATFORMS

    page = (ROOT / "docs" / "task-file.md").read_text()
    for key in TaskFile.model_json_schema()["properties"]:
        assert f"| `{key}` |" in page
    for type_name, plugin in PLATFORMS.items():
        assert f"`platform`, type `{type_name}`" in page
        for key in plugin.Config.model_json_schema()["properties"]:
            assert f"| `{key}` |" in page
