"""``mmplan info URDF|CONFIG``: joints, frames, detected wheels, and what mmplan takes as
platform and arm (for a task file: the robot it builds, the task and the generator)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from ..collision.describe import collision_text, describe_collision, planner_collision
from ..exceptions import MmplanError
from ..limits import DEFAULT_ACCELERATION, urdf_limits
from ..model import RobotModel
from ..platforms import PLATFORMS
from ..robots.library import catalogue_names, catalogue_urdf
from ..robots.sources import load_urdf
from ..robots.wheels import PLANAR_JOINTS, detect_wheels
from .common import EXIT_OK, load_planner


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = sub.add_parser(
        "info",
        help="list a robot's joints, frames, wheels, platform and arm",
        description="Describe a URDF, a catalogue robot ("
        + ", ".join(catalogue_names())
        + ") or a task file (.yaml).",
    )
    parser.add_argument(
        "target",
        nargs="?",
        help="URDF file, catalogue name or YAML task file (none: list the platform types)",
    )
    parser.add_argument("--json", action="store_true", help="print JSON instead of text")
    return parser


def _limits(joint) -> list[float] | None:
    limit = joint.limit
    if joint.type in ("fixed", "continuous") or limit is None or limit.lower is None:
        return None
    return [float(limit.lower), float(limit.upper)]


def _number(x: float) -> float | None:
    """JSON form of a limit: None where unbounded."""
    return float(x) if np.isfinite(x) else None


def coordinate_limits(names, lower, upper, velocity, acceleration, sources=None) -> list[dict]:
    """One entry per coordinate: position range, velocity and acceleration limits
    (None: unbounded) and where they come from."""
    return [
        {
            "name": n,
            "lower": _number(lower[i]),
            "upper": _number(upper[i]),
            "velocity": _number(velocity[i]),
            "acceleration": _number(acceleration[i]),
            **({"source": sources[i]} if sources else {}),
        }
        for i, n in enumerate(names)
    ]


def _print_limits(entries: list[dict] | None, header: str) -> None:
    if entries is None:
        print(f"{header}: off (limits: enabled: false)")
        return
    print(f"{header} (position [rad|m], |q'| [/s], |q''| [/s^2]; - = unbounded):")

    def fmt(x):
        return "-" if x is None else f"{x:.4g}"

    for e in entries:
        source = f"  ({e['source']})" if "source" in e else ""
        print(
            f"  {e['name']:<24} [{fmt(e['lower'])}, {fmt(e['upper'])}]  "
            f"v {fmt(e['velocity'])}  a {fmt(e['acceleration'])}{source}"
        )


def describe_platform_types() -> dict:
    """The registered platform plugins: ``platform.type``, class, Campion's class, the
    keys of their task-file section and the first line of their docstring."""

    return {
        "platform_types": [
            {
                "type": name,
                "class": plugin.__name__,
                "campion_class": list(plugin.campion_class),
                "keys": list(plugin.Config.model_fields),
                "summary": (plugin.__doc__ or "").strip().splitlines()[0],
            }
            for name, plugin in PLATFORMS.items()
        ]
    }


def _print_platform_types(info: dict) -> None:
    print("platform types (task-file platform.type):")
    for t in info["platform_types"]:
        campion = ",".join(str(v) for v in t["campion_class"])
        print(f"  {t['type']:<20} {t['class']} class ({campion}): {t['summary']}")
        print(f"  {'':<20} keys: {', '.join(t['keys'])}")


def describe_urdf(path: Path) -> dict:
    """Structure of a URDF: joints, coordinates (Pinocchio order), frames, wheels, and the
    platform / arm split mmplan would use."""
    robot = load_urdf(path).robot
    model = RobotModel(path)
    joints = [
        {
            "name": j.name,
            "type": j.type,
            "parent": j.parent,
            "child": j.child,
            "axis": None if j.type == "fixed" or j.axis is None else [float(v) for v in j.axis],
            "limits": _limits(j),
            "mimic": j.mimic.joint if j.mimic is not None else None,
        }
        for j in robot.joints
    ]
    info: dict = {
        "urdf": str(path),
        "robot": robot.name,
        "joints": joints,
        "coordinates": list(model.coordinate_names),
        "continuous": list(model.continuous),
        "frames": [f for f in model.frame_names if f != "universe"],
    }
    planar = all(n in model.coordinate_names for n in PLANAR_JOINTS)
    table = urdf_limits(model, PLANAR_JOINTS if planar else ())
    names = model.coordinate_names
    lim = np.array([table[n] for n in names]).reshape(len(names), 3)
    bounded = np.isfinite(lim).any(axis=1)
    info["coordinate_limits"] = coordinate_limits(
        names,
        lim[:, 0],
        lim[:, 1],
        lim[:, 2],
        np.where(bounded, DEFAULT_ACCELERATION, np.inf),
    )
    try:
        wheels = detect_wheels(robot, exclude=PLANAR_JOINTS)
        if wheels.sides is not None:  # wheels grouped by side: the platform types say
            raise MmplanError(f"not a wheel pair: {list(wheels.candidates)} by side")
        info["wheels"] = {
            "right": wheels.right,
            "left": wheels.left,
            "radius": wheels.radius,
            "half_axle": wheels.half_axle,
        }
        # +1: axis along the platform's +y (a positive angle rolls forward), -1: along -y
        info["wheel_axis_signs"] = [1 if axis[1] > 0 else -1 for axis in wheels.axes]
    except MmplanError as exc:
        wheels = None
        info["wheels"] = None
        info["wheels_note"] = str(exc)
    if planar and wheels is not None:
        platform = [*PLANAR_JOINTS, wheels.right, wheels.left]
        info["platform"] = platform
        info["arm"] = [n for n in model.coordinate_names if n not in platform]
        info["note"] = "differential drive: platform.wheels may be omitted (detected)"
    elif wheels is not None:
        info["platform"] = None
        info["arm"] = [n for n in model.coordinate_names if n not in wheels.joints]
        info["note"] = (
            "whole mobile manipulator without planar coordinates: use "
            "robot: {urdf: ..., planar_root: true}"
        )
    else:
        info["platform"] = None
        info["arm"] = list(model.coordinate_names)
        info["note"] = "no wheels: an arm; mount it with robot: {arm: ...} or mmplan mount"
    if planar:
        _fit_platform_types(model, info)
    return info


def _fit_platform_types(model: RobotModel, info: dict) -> None:
    """Which registered platform types build on this URDF with their defaults
    (``platform_types``: type -> "fits" or why not); the platform / arm split is the one
    of the fitting type with the most platform coordinates (a car's steering and rear
    wheels also make a differential drive, with the steering left to the arm), then the
    higher degree of mobility. Four wheel cylinders make a skid-steer differential drive
    and a mecanum base alike (the URDF does not model rollers): a skid steer fits only
    where no other type does."""

    fits, best, skid = {}, None, {}
    for name, plugin in PLATFORMS.items():
        try:
            platform, _ = plugin.from_config(model, plugin.Config())
        except MmplanError as exc:
            fits[name] = str(exc)
            continue
        if getattr(platform, "followers", ()):
            skid[name] = platform
            continue
        fits[name] = "fits"
        rank = (platform.platform_indices.size, plugin.campion_class[0])
        if best is None or rank > best[2]:
            best = (name, platform, rank)
    for name, platform in skid.items():  # a skid steer only where no other type fits
        fits[name] = "fits" if best is None else "skid steer by side; another type fits"
        if best is None:
            best = (name, platform, (0, 0))
    info["platform_types"] = fits
    if best is not None and (best[0] != "differential_drive" or skid):
        name, platform, _ = best
        info["platform"] = [model.coordinate_names[i] for i in platform.platform_indices]
        info["arm"] = [n for n in model.coordinate_names if n not in info["platform"]]
        info["note"] = f"platform type {name} (detected): platform: {{type: {name}}}"


def describe_config(path: Path) -> dict:
    """What a task file builds: robot file, platform and arm coordinates, task, generator."""
    loaded, planner = load_planner(path)
    model = planner.model
    platform, wheels = planner.platform, set(planner.platform.wheel_indices.tolist())
    roles = []
    for i in range(model.nv):
        if i in wheels:
            roles.append("wheel")
        elif i in set(platform.platform_indices.tolist()):
            roles.append("platform")
        elif i in set(planner.generator.arm_indices.tolist()):
            roles.append("arm")
        else:
            roles.append("other")
    geometry = platform.geometry() if hasattr(platform, "geometry") else None
    return {
        "config": str(path),
        "name": loaded.config.name,
        "urdf": model.urdf_path,
        **planner.provenance(),
        "coordinates": [
            {"name": n, "role": r} for n, r in zip(model.coordinate_names, roles, strict=True)
        ],
        "platform": [model.coordinate_names[i] for i in platform.platform_indices],
        "wheels": [model.coordinate_names[i] for i in platform.wheel_indices],
        "wheel_radius": geometry.wheel_radius if geometry else None,
        "half_axle": geometry.half_axle if geometry else None,
        "platform_type": getattr(platform, "type_name", None),
        "platform_numbers": platform.describe(),
        "arm": [model.coordinate_names[i] for i in planner.generator.arm_indices],
        "task": {
            "type": type(planner.task).__name__,
            "frame": planner.task.frame,
            "components": list(planner.task.component_names),
            "dim": planner.task.dim,
        },
        "constraints": platform.num_constraints,
        "generator": planner.generator.name,
        "initial_q": {
            n: float(v) for n, v in zip(model.coordinate_names, planner.q0, strict=True) if v != 0.0
        },
        "warnings": list(planner.warnings),
        "limits": None
        if (lim := planner.generator.joint_limits) is None
        else coordinate_limits(
            lim.names, lim.lower, lim.upper, lim.velocity, lim.acceleration, lim.sources
        ),
        "collision": describe_collision(planner_collision(planner)),
    }


URDF_SUFFIXES = (".urdf",)
TASK_SUFFIXES = (".yaml", ".yml")


def _resolve_target(target: str) -> tuple[str, Path]:
    path = Path(target)
    if path.is_file():
        suffix = path.suffix.lower()
        if suffix in TASK_SUFFIXES:
            return "config", path
        if suffix in URDF_SUFFIXES:
            return "urdf", path
        raise MmplanError(
            f"{target}: not a URDF or task file (expected a .urdf file, a .yaml task file "
            f"or a catalogue name: {', '.join(catalogue_names())})"
        )
    urdf = catalogue_urdf(target)
    if urdf is not None:
        return "urdf", urdf
    raise MmplanError(
        f"{target}: no such file, and not a catalogue name ({', '.join(catalogue_names())})"
    )


def _print_urdf(info: dict) -> None:
    print(f"{info['urdf']}: robot '{info['robot']}'")
    movable = [j for j in info["joints"] if j["type"] != "fixed"]
    print(f"joints ({len(info['joints'])}, {len(movable)} movable):")
    for j in info["joints"]:
        extra = ""
        if j["axis"] is not None:
            extra += f" axis {np.round(j['axis'], 4).tolist()}"
        if j["limits"] is not None:
            extra += f" limits [{j['limits'][0]:.4g}, {j['limits'][1]:.4g}]"
        if j["mimic"]:
            extra += f" mimics {j['mimic']}"
        print(f"  {j['name']:<32} {j['type']:<10} {j['parent']} -> {j['child']}{extra}")
    print(
        f"coordinates (Pinocchio order, {len(info['coordinates'])}): "
        + ", ".join(info["coordinates"])
    )
    print(f"frames ({len(info['frames'])}): " + ", ".join(info["frames"]))
    _print_limits(info["coordinate_limits"], "limits of the coordinates (a: the default)")
    if info["wheels"]:
        w = info["wheels"]
        print(
            f"wheels: right {w['right']}, left {w['left']}, r = {w['radius']:g} m, "
            f"a = {w['half_axle']:g} m"
        )
        backward = [
            n
            for n, s in zip((w["right"], w["left"]), info["wheel_axis_signs"], strict=True)
            if s < 0
        ]
        if backward:
            print(
                f"  axis along -y (a positive angle rolls backward; kept, in its sign): "
                f"{', '.join(backward)}"
            )
    elif any(why == "fits" for why in info.get("platform_types", {}).values()):
        print("wheels: not a differential-drive pair (the platform types below find theirs)")
    else:
        print(f"wheels: none detected ({info.get('wheels_note', '')})")
    if "platform_types" in info:
        fitting = [name for name, why in info["platform_types"].items() if why == "fits"]
        print("platform types that fit: " + (", ".join(fitting) or "none"))
    print("platform: " + (", ".join(info["platform"]) if info["platform"] else "-"))
    print("arm: " + (", ".join(info["arm"]) or "-"))
    print(f"note: {info['note']}")


def _print_config(info: dict) -> None:
    print(f"{info['config']}: task '{info['name']}'")
    print(f"robot: {info['urdf']}")
    print("coordinates: " + ", ".join(f"{c['name']} ({c['role']})" for c in info["coordinates"]))
    if info["half_axle"] is not None:
        print(
            f"platform: {', '.join(info['platform'])} ({info['constraints']} Pfaffian rows; "
            f"r = {info['wheel_radius']:g} m, a = {info['half_axle']:g} m)"
        )
    else:  # another platform type: its own numbers
        numbers = "; ".join(f"{k} = {v}" for k, v in info["platform_numbers"].items())
        print(
            f"platform: {', '.join(info['platform'])} ({info['platform_type']}, "
            f"{info['constraints']} Pfaffian rows; {numbers})"
        )
    print(f"arm: {', '.join(info['arm'])}")
    task = info["task"]
    print(
        f"task: {task['type']} of frame '{task['frame']}', {task['dim']} rows "
        f"({', '.join(task['components'])})"
    )
    print(f"generator: {info['generator']}")
    _print_limits(info["limits"], "limits")
    for line in collision_text(info["collision"], full=True):
        print(line)
    if "arm_holds_task" in info:
        print(
            f"arm alone holds the task: {'yes' if info['arm_holds_task'] else 'no'} (rank of the "
            f"arm's task Jacobian {info['arm_task_rank']} of {info['task_dim']})"
        )
    if info.get("robot_urdf"):
        built = info["robot_urdf"]
        print(f"built from: {built['source']} (sha256 {built['sha256'][:12]})")
    for warning in info["warnings"]:
        print(f"warning: {warning}")


def run(args: argparse.Namespace) -> int:
    if args.target is None:
        types = describe_platform_types()
        if args.json:
            print(json.dumps(types, indent=2))
        else:
            _print_platform_types(types)
        return EXIT_OK
    kind, path = _resolve_target(args.target)
    info = describe_config(path) if kind == "config" else describe_urdf(path)
    if args.json:
        print(json.dumps(info, indent=2))
    elif kind == "config":
        _print_config(info)
    else:
        _print_urdf(info)
    return EXIT_OK
