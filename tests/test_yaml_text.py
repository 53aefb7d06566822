"""mmplan.yaml_text.dump_plain: PyYAML's text of plain data, to the byte."""

from __future__ import annotations

from pathlib import Path

import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from mmplan.config import load_task_file, resolved_data
from mmplan.yaml_text import YAML_DUMPER, dump_plain

CONFIGS = Path(__file__).parents[1] / "configs"


def pyyaml(data) -> str:
    return yaml.dump(data, Dumper=YAML_DUMPER, sort_keys=False)


def test_every_shipped_task_file_resolves_to_pyyaml_s_text():
    """The resolved data of every shipped task file, whole and section by section."""
    configs = sorted(CONFIGS.glob("*.yaml"))
    assert configs
    for config in configs:
        data = resolved_data(load_task_file(config))
        assert dump_plain(data) == pyyaml(data), config
        for name, value in data.items():
            assert dump_plain({name: value}) == pyyaml({name: value}), (config, name)


SCALARS = (
    st.none()
    | st.booleans()
    | st.integers(min_value=-(10**30), max_value=10**30)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.sampled_from(["", "yes", "null", "~", "1.0", "0x1f", "- a", "a: b", "#c", " x", "é"])
    | st.text(max_size=120)
)
PLAIN = st.recursive(
    SCALARS,
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=12), inner, max_size=4)
    ),
    max_leaves=20,
)


@settings(max_examples=300, deadline=None)
@given(PLAIN)
def test_plain_data_is_pyyaml_s_text(data):
    """Any plain data (long and odd strings, every float, nesting, empty containers)."""
    assert dump_plain(data) == pyyaml(data)


def test_what_is_not_plain_is_pyyaml_s_own_dump():
    """A list met twice (PyYAML's anchor and alias), a tuple key's mapping, a float
    subclass: handed to yaml.dump itself, so the text (or its error) is PyYAML's."""
    shared = [1, 2]

    class Meters(float):
        pass

    for data in ({"a": shared, "b": shared}, {1: "x"}, {"x": [True, {"y": shared, "z": shared}]}):
        assert dump_plain(data) == pyyaml(data)
    assert "&id001" in dump_plain({"a": shared, "b": shared})
    try:
        expected = pyyaml({"m": Meters(1.5)})
    except yaml.YAMLError as exc:
        expected = type(exc)
    try:
        got = dump_plain({"m": Meters(1.5)})
    except yaml.YAMLError as exc:
        got = type(exc)
    assert got == expected
