"""Task files: schema validation, expressions, relative paths, errors naming file and key."""

from __future__ import annotations

import math
import shutil

import pydantic
import pytest
import yaml

from mmplan.config import dump_resolved, load_task_file, parse_real
from mmplan.exceptions import ConfigError
from mmplan.planner import Planner

from .conftest import CONFIGS, PAPER_URDF


def paper_data():
    return yaml.safe_load((CONFIGS / "paper_eq20.yaml").read_text())


def write(tmp_path, data, name="task.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data) if not isinstance(data, str) else data)
    return path


def load_error(tmp_path, data, build=False):
    path = write(tmp_path, data)
    with pytest.raises(ConfigError) as info:
        loaded = load_task_file(path)
        if build:
            Planner.from_task_file(loaded)
    message = str(info.value)
    assert message.startswith(str(path)), message
    return info.value


def test_paper_configs_load():
    """Both shipped paper configs validate, with the paper's parameters."""
    for name in ("eq13", "eq20"):
        cfg = load_task_file(CONFIGS / f"paper_{name}.yaml").config
        assert cfg.generator.type == name
        assert cfg.initial_state.q["theta"] == pytest.approx(math.pi / 2)
        assert cfg.platform.wheel_radius == 0.075 and cfg.platform.half_axle == 0.3
        assert (cfg.generator.gains.Ll, cfg.generator.gains.Lv, cfg.generator.gains.Lc) == (1, 2, 3)


@pytest.mark.parametrize(
    "text,value",
    [("pi/2", math.pi / 2), ("-pi/4", -math.pi / 4), ("2*pi", 2 * math.pi), ("1e-3", 1e-3), (3, 3)],
)
def test_expressions(text, value):
    """Numbers may be written as arithmetic of pi."""
    assert parse_real(text) == pytest.approx(value)


@pytest.mark.parametrize("text", ["__import__('os')", "pi/0", "x", "2**", "[1]"])
def test_bad_expressions(text):
    """Anything but arithmetic of numbers and pi is rejected."""
    with pytest.raises(ValueError, match="not a number"):
        parse_real(text)


def test_relative_paths_follow_the_task_file(tmp_path):
    """robot.urdf is resolved relative to the task file, not the working directory."""
    (tmp_path / "robots").mkdir()
    shutil.copy(PAPER_URDF, tmp_path / "robots" / "r.urdf")
    data = paper_data()
    data["robot"]["urdf"] = "robots/r.urdf"
    loaded = load_task_file(write(tmp_path, data))
    assert loaded.resolve(loaded.config.robot.urdf) == (tmp_path / "robots" / "r.urdf").resolve()
    assert Planner.from_task_file(loaded).model.nv == 7
    resolved = yaml.safe_load(dump_resolved(loaded))
    assert resolved["robot"]["urdf"] == str((tmp_path / "robots" / "r.urdf").resolve())
    assert resolved["simulation"]["max_speed"] == 1000.0  # defaults are filled in


def test_malformed_yaml(tmp_path):
    """Malformed YAML names the file and the line."""
    err = load_error(tmp_path, "robot: {urdf: x\nplatform: [\n")
    assert "malformed YAML at line" in str(err)


def test_top_level_not_a_mapping(tmp_path):
    """A YAML list instead of sections is rejected."""
    assert "expected a mapping" in str(load_error(tmp_path, "- 1\n- 2\n"))


@pytest.mark.parametrize(
    "section,key,suggestion",
    [
        (None, "simulaton", "simulation"),
        ("generator", "gama", "gamma"),
        ("simulation", "intergrator", "integrator"),
        ("platform", "wheel_raduis", "wheel_radius"),
    ],
)
def test_unknown_keys_suggest_the_closest(tmp_path, section, key, suggestion):
    """An unknown key is an error naming its dotted path and the closest valid key."""
    data = paper_data()
    (data if section is None else data[section])[key] = 1
    err = load_error(tmp_path, data)
    assert err.key == (key if section is None else f"{section}.{key}")
    assert f"did you mean '{suggestion}'?" in str(err)


@pytest.mark.parametrize(
    "path,value,key,text",
    [
        (("simulation", "dt"), 0, "simulation.dt", "greater than 0"),
        (("simulation", "dt"), -0.01, "simulation.dt", "greater than 0"),
        (("simulation", "duration"), "long", "simulation.duration", "not a number"),
        (("generator", "gains", "Ll"), -1.0, "generator.gains.Ll", "greater than 0"),
        (("generator", "gains", "Lv"), [2.0, 0.0], "generator.gains.Lv.1", "greater than 0"),
        (("generator", "gamma"), 0.0, "generator.gamma", "greater than 0"),
        (("generator", "damping"), -0.1, "generator.damping", "greater than or equal to 0"),
        (("generator", "type"), "eq14", "generator.type", "'eq13' or 'eq20'"),
        (("simulation", "integrator"), "euler", "simulation.integrator", "'rk4', 'sampled'"),
        (("reference", "radius"), True, "reference.radius", "boolean"),
        (("platform", "wheels"), ["phi_1"], "platform.wheels.1", "required"),
    ],
)
def test_invalid_values_name_the_key(tmp_path, path, value, key, text):
    """Wrong types and non-positive gains or dt name the file, the key and the problem."""
    data = paper_data()
    node = data
    for part in path[:-1]:
        node = node[part]
    node[path[-1]] = value
    err = load_error(tmp_path, data)
    assert err.key == key
    assert text in str(err)


def test_missing_section(tmp_path):
    """A missing required section is named."""
    data = paper_data()
    del data["simulation"]
    assert load_error(tmp_path, data).key == "simulation"


@pytest.mark.parametrize(
    "mutate,key,text",
    [
        (
            lambda d: d["initial_state"]["q"].update({"q_3": 1.0}),
            "initial_state.q.q_3",
            "unknown joint 'q_3'",
        ),
        (lambda d: d["task"].update({"frame": "tool0"}), "task.frame", "unknown frame 'tool0'"),
        (
            lambda d: d["platform"].update({"wheels": ["phi_1", "q_1"]}),
            "platform.wheels",
            "'q_1' is not a continuous joint",
        ),
        (
            lambda d: d["platform"].update({"wheels": ["phi_1", "wheel_l"]}),
            "platform.wheels",
            "unknown joint 'wheel_l'",
        ),
        (lambda d: d["platform"].update({"theta": "yaw"}), "platform.theta", "unknown joint"),
        (lambda d: d["robot"].update({"urdf": "missing.urdf"}), "robot.urdf", "does not exist"),
        (
            lambda d: d.update({"arm_joints": ["q_1", "phi_1"]}),
            "arm_joints",
            "platform coordinates",
        ),
        (lambda d: d["reference"].update({"center": [1.0, 2.0, 3.0]}), "reference", "dimension 3"),
    ],
)
def test_semantic_errors_name_the_key(tmp_path, mutate, key, text):
    """Unknown joints and frames (listing the valid ones), bad wheels, a missing URDF."""
    data = paper_data()
    data["robot"]["urdf"] = str(PAPER_URDF)
    mutate(data)
    err = load_error(tmp_path, data, build=True)
    assert err.key == key and text in str(err)
    if "unknown" in text:
        assert "valid" in str(err)


def test_urdf_that_does_not_load(tmp_path):
    """A URDF that is not valid XML is reported with its path under robot.urdf."""
    (tmp_path / "broken.urdf").write_text("<robot name='b'><link name='a'>")
    data = paper_data()
    data["robot"]["urdf"] = "broken.urdf"
    err = load_error(tmp_path, data, build=True)
    assert err.key == "robot.urdf" and "broken.urdf" in str(err)


def test_wrong_wheel_radius_is_an_error(tmp_path):
    """A wheel_radius that disagrees with the URDF's wheel cylinders is an error under
    platform.wheel_radius (as a wrong half_axle is: the wheels would slip), issue 10."""
    data = paper_data()
    data["robot"]["urdf"] = str(PAPER_URDF)
    data["platform"]["wheel_radius"] = 0.09
    err = load_error(tmp_path, data, build=True)
    assert err.key == "platform.wheel_radius"
    assert "wheel_radius 0.09 m differs from the 0.075 m cylinder of wheel 'phi_1'" in str(err)
    assert str(PAPER_URDF) in str(err)


def test_geometry_defaults_to_the_urdf(tmp_path):
    """Without wheel_radius / half_axle the URDF's wheel cylinders and placements are used."""
    data = paper_data()
    data["robot"]["urdf"] = str(PAPER_URDF)
    del data["platform"]["wheel_radius"], data["platform"]["half_axle"]
    planner = Planner.from_task_file(load_task_file(write(tmp_path, data)))
    assert planner.platform.r == pytest.approx(0.075) and planner.platform.a == pytest.approx(0.3)


def test_configs_are_immutable():
    """A validated configuration cannot be changed in place."""
    cfg = load_task_file(CONFIGS / "paper_eq20.yaml").config
    with pytest.raises(pydantic.ValidationError, match="frozen"):
        cfg.simulation.dt = 0.1  # type: ignore[misc]


def test_unknown_type_suggests_the_closest(tmp_path):
    """A misspelt reference type names the value given and the closest valid type."""
    data = paper_data()
    data["reference"]["type"] = "circel"
    err = load_error(tmp_path, data)
    assert err.key == "reference"
    assert "unknown type 'circel' (did you mean 'circle'?); valid types: circle" in str(err)


def test_union_alternatives_are_not_listed_as_errors(tmp_path):
    """A mistake inside a mounted-arm robot section is reported alone, without the
    other robot form's missing keys as 'also invalid'."""
    data = paper_data()
    data["robot"] = {"arm": "panda", "mount": {"xyz": [0.0, 0.0, "x"]}}
    err = load_error(tmp_path, data)
    assert err.key == "robot.mount.xyz.2" and "also invalid" not in str(err)


def test_tiny_dt_is_rejected_before_allocating(tmp_path):
    """A dt that would need gigabytes of samples is an error naming simulation.dt."""
    data = paper_data()
    data["robot"]["urdf"] = str(PAPER_URDF)
    data["simulation"]["dt"] = 1e-9
    err = load_error(tmp_path, data, build=True)
    assert err.key == "simulation.dt" and "GiB" in str(err)


@pytest.mark.parametrize("name", ["../../etc", "/abs/path", "a/b", ".hidden", ""])
def test_name_must_be_a_plain_file_name(tmp_path, name):
    """`name` sets the default output folder out/<name>: it cannot climb out of it."""
    data = paper_data()
    data["name"] = name
    err = load_error(tmp_path, data)
    assert err.key == "name"


def test_zero_circle_axis_is_rejected(tmp_path):
    """A zero axis vector is an error under the reference key, not a NaN run."""
    data = paper_data()
    data["robot"]["urdf"] = str(PAPER_URDF)
    data["reference"]["axes"] = [[0.0, 0.0], [0.0, 1.0]]
    err = load_error(tmp_path, data, build=True)
    assert err.key == "reference" and "axis u is the zero vector" in str(err)


@pytest.mark.parametrize(
    "mutate,key",
    [
        (lambda d: d["generator"]["gains"].update(Ll=[1.0, 2.0, 3.0]), "generator.gains.Ll"),
        (lambda d: d["task"].update(components=["x", "x"]), "task.components"),
    ],
)
def test_errors_name_the_item_not_its_section(tmp_path, mutate, key):
    """A gain of the wrong length and repeated task components name their own key."""
    data = paper_data()
    data["robot"]["urdf"] = str(PAPER_URDF)
    mutate(data)
    assert load_error(tmp_path, data, build=True).key == key


def test_value_is_not_repeated(tmp_path):
    """An expression error quotes the value once."""
    data = paper_data()
    data["simulation"]["duration"] = "pi//2"
    assert str(load_error(tmp_path, data)).count("'pi//2'") == 1


# ------------------------------------------------------------------ hostile inputs (issue 11)
def paper_text(**replace: str) -> str:
    """configs/paper_eq20.yaml's text with the URDF path made absolute and each
    ``old=new`` pair (keys are the old text, via a dict) replaced."""
    text = (CONFIGS / "paper_eq20.yaml").read_text()
    text = text.replace("../robots/unicycle_scara.urdf", str(PAPER_URDF))
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new)
    return text


HOSTILE_NUMBERS = [
    ("radius: 0.4", 'radius: "9**9**9"', "reference.radius", "overflows"),
    ("gamma: 1.0", "gamma: pi**pi**pi**pi", "generator.gamma", "overflows"),
    ("radius: 0.4", 'radius: "' + "+".join(["1"] * 50_000) + '"', "reference.radius", "characters"),
    ("radius: 0.4", 'radius: "' + "-" * 20_000 + '1"', "reference.radius", "characters"),
    ("radius: 0.4", "radius: " + "1" * 5000, None, "integer of 5000 digits"),
    ("damping: 0.0", "damping: 1e300", "generator.damping", "less than or equal"),
    ("radius: 0.4", 'radius: "True"', "reference.radius", "not a number"),
]


@pytest.mark.parametrize("old,new,key,words", HOSTILE_NUMBERS, ids=lambda v: str(v)[:20])
def test_hostile_numbers_are_config_errors(tmp_path, old, new, key, words):
    """Overflowing powers, 50,000-term sums, 20,000 minus signs, a 5,000-digit integer,
    damping 1e300 and the string "True" are ConfigErrors naming the key (no
    OverflowError / RecursionError / MemoryError / ValueError, no silent 1.0), and the
    message stays short (the value is not echoed whole)."""
    path = write(tmp_path, paper_text(**{old: new}))
    with pytest.raises(ConfigError) as info:
        Planner.from_task_file(load_task_file(path))
    message = str(info.value)
    assert info.value.key == key and words.split()[0] in message, message
    assert len(message) < 400


def test_yaml_nested_500_deep_is_an_error(tmp_path):
    """YAML nested 500 levels deep is a ConfigError with the line, not a RecursionError."""
    path = write(tmp_path, paper_text() + "extra: " + "[" * 500 + "]" * 500 + "\n")
    with pytest.raises(ConfigError, match=r"nested deeper than 32 levels at line \d+"):
        load_task_file(path)


def test_duplicate_keys_name_the_key_and_both_lines(tmp_path):
    """A second `simulation:` is an error naming the key and both lines, not a silent
    replacement of the first."""
    path = write(tmp_path, paper_text() + "simulation:\n  duration: 1.0\n")  # after limits:
    with pytest.raises(ConfigError, match=r"duplicate key 'simulation' at lines 27 and 33"):
        load_task_file(path)
    nested = paper_text(**{"radius: 0.4": "radius: 0.4\n  radius: 0.5"})
    with pytest.raises(ConfigError, match=r"duplicate key 'radius' at lines 18 and 19"):
        load_task_file(write(tmp_path, nested, "nested.yaml"))


@pytest.mark.parametrize(
    "value", ["!!set {4.0, 3.0}", "!!binary aGVsbG8=", "!!python/tuple [4.0, 3.0]", "2020-01-01"]
)
def test_only_plain_yaml_types(tmp_path, value):
    """Only mappings, lists and plain scalars: !!set, !!binary, python tags and dates are
    errors naming the tag and line, not (3.0, 4.0) or a date object."""
    path = write(tmp_path, paper_text(**{"center: [4.0, 3.0]": f"center: {value}"}))
    with pytest.raises(ConfigError, match=r"value not accepted .* at line 17"):
        load_task_file(path)


def test_huge_duration_is_rejected_before_planning(tmp_path):
    """duration 1.7e5 at dt 0.01 (1.7e7 samples) is refused under simulation.dt before any
    allocation; dt = 1e-300 gives a short message (no 300-digit GiB figure)."""
    for old, new in (("duration: 30.0", "duration: 1.7e5"), ("dt: 0.01", "dt: 1e-300")):
        path = write(tmp_path, paper_text(**{old: new}))
        with pytest.raises(ConfigError) as info:
            Planner.from_task_file(load_task_file(path))
        assert info.value.key == "simulation.dt"
        assert len(str(info.value)) < 300 and "e+" in str(info.value), str(info.value)
