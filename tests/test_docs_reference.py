"""docs/task-file.md is what scripts/docs_reference.py makes of the schema today."""

from __future__ import annotations

from .conftest import ROOT, load_script


def test_task_file_reference_is_current():
    """Regenerate with `python scripts/docs_reference.py` when this fails."""
    script = load_script("docs_reference")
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
