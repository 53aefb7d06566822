"""``mmplan mount ARM -o robots/<name>.urdf``: mount a URDF arm on a differential-drive base
(or, with ``--planar-root``, add ``x_c, y_c, theta`` to a whole mobile manipulator)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..exceptions import MmplanError
from ..robots import ARMS, BaseDescription, mount_arm
from ..robots.library import MOBILE_MANIPULATORS, mobile_manipulator_urdf
from ..robots.wheels import add_planar_root
from .common import EXIT_OK


def _lock(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"expected JOINT=VALUE, got {text!r}")
    try:
        return name, float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{name}: posture {value!r} is not a number") from None


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = sub.add_parser(
        "mount",
        help="compose an arm and a differential-drive base into one URDF",
        description="Mount a URDF arm (a path or one of: " + ", ".join(ARMS) + ") on a "
        "differential-drive base: coordinates x_c, y_c, theta, phi_1, phi_2, then the arm. "
        "With --planar-root, ARM is a whole mobile manipulator (a path or one of: "
        + ", ".join(MOBILE_MANIPULATORS)
        + ") that gets x_c, y_c, theta at its root.",
    )
    parser.add_argument("arm", help="arm URDF path or catalogue name")
    parser.add_argument("-o", "--output", type=Path, help="URDF to write (default: stdout)")
    parser.add_argument(
        "--xyz",
        type=float,
        nargs=3,
        metavar=("X", "Y", "Z"),
        help="mount position in base_link [m] (default: top of the body)",
    )
    parser.add_argument(
        "--rpy",
        type=float,
        nargs=3,
        default=(0.0, 0.0, 0.0),
        metavar=("R", "P", "Y"),
        help="mount orientation [rad]",
    )
    parser.add_argument(
        "--lock",
        type=_lock,
        action="append",
        default=None,
        metavar="JOINT=VALUE",
        help="lock a joint at a posture (repeatable; replaces the catalogue's gripper locks)",
    )
    parser.add_argument(
        "--no-locks",
        action="store_true",
        help="lock nothing (not even the catalogue's gripper joints)",
    )
    defaults = BaseDescription()
    parser.add_argument(
        "--wheel-radius",
        type=float,
        default=defaults.wheel_radius,
        help="r [m] (default %(default)s)",
    )
    parser.add_argument(
        "--half-axle", type=float, default=defaults.half_axle, help="a [m] (default %(default)s)"
    )
    parser.add_argument("--wheel-width", type=float, default=defaults.wheel_width)
    parser.add_argument(
        "--body-size",
        type=float,
        nargs=3,
        default=defaults.body_size,
        metavar=("L", "W", "H"),
        help="body box [m] (default %(default)s)",
    )
    parser.add_argument(
        "--body-offset", type=float, default=defaults.body_offset, help="x of the body centre [m]"
    )
    parser.add_argument(
        "--body-elevation",
        type=float,
        default=defaults.body_elevation,
        help="height of the body's underside [m]",
    )
    parser.add_argument("--name", help="robot name (default <arm>_diffdrive)")
    parser.add_argument(
        "--planar-root",
        action="store_true",
        help="ARM is a whole mobile manipulator: add x_c, y_c, theta only",
    )
    return parser


def run(args: argparse.Namespace) -> int:
    locked = {} if args.no_locks else (dict(args.lock) if args.lock else None)
    if args.planar_root:
        path = Path(args.arm)
        label = path.name
        if not path.is_file() and args.arm in MOBILE_MANIPULATORS:
            path, label = mobile_manipulator_urdf(args.arm), f"example-robot-data:{args.arm}"
        if not path.is_file():
            raise MmplanError(f"{path}: URDF file does not exist")
        text = add_planar_root(path, locked or {}, output=args.output, label=label)
    else:
        base = BaseDescription(
            wheel_radius=args.wheel_radius,
            half_axle=args.half_axle,
            wheel_width=args.wheel_width,
            body_size=tuple(args.body_size),
            body_offset=args.body_offset,
            body_elevation=args.body_elevation,
        )
        mount = None if args.xyz is None else {"xyz": args.xyz, "rpy": args.rpy}
        text = mount_arm(base, args.arm, mount, locked, name=args.name, output=args.output)
    if args.output is None:
        print(text, end="")
    else:
        print(f"wrote {args.output}")
    return EXIT_OK
