"""``mmplan mount ARM -o robots/<name>.urdf``: mount a URDF arm on a differential-drive base
(or, with ``--planar-root``, add ``x_c, y_c, theta`` to a whole mobile manipulator)."""

from __future__ import annotations

import argparse
import contextlib
import re
import sys
import warnings
from pathlib import Path

from ..exceptions import MeshWarning, MmplanError
from ..robots import ARMS, BaseDescription, mount_arm
from ..robots.library import MOBILE_MANIPULATORS, mobile_manipulator_urdf
from ..robots.urdf_base import mount_on_urdf
from ..robots.wheeled_bases import WHEELED_BASES
from ..robots.wheels import add_planar_root
from ..schema import parse_real
from .common import EXIT_OK, check_out_dir


def _lock(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"expected JOINT=VALUE, got {text!r}")

    try:
        return name, float(parse_real(value))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{name}: posture {value!r} is not a number") from None


#: A value that starts with "-": a number or an expression of pi (``-pi/2``, ``-2*pi``).
_NEGATIVE_VALUE = re.compile(r"^-(\d+$|\d*\.\d+$|(pi|tau|\d|\.|\()[\w.+\-*/() ]*$)")


def _real(text: str) -> float:
    """A number or an expression of pi (``pi/2``), as task files accept."""

    try:
        return float(text)  # inf / nan pass here, for MountPose to name them
    except ValueError:
        pass
    try:
        return float(parse_real(text))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = sub.add_parser(
        "mount",
        help="compose an arm and a wheeled base (diffdrive, "
        + ", ".join(WHEELED_BASES)
        + ") into one URDF",
        description="Mount a URDF arm (a path or one of: " + ", ".join(ARMS) + ") on a "
        "differential-drive base: coordinates x_c, y_c, theta, phi_1, phi_2, then the arm "
        "(--base " + " / ".join(WHEELED_BASES) + ": the other wheeled bases). "
        "With --planar-root, ARM is a whole mobile manipulator (a path or one of: "
        + ", ".join(MOBILE_MANIPULATORS)
        + ") that gets x_c, y_c, theta at its root.",
    )
    parser.add_argument("arm", help="arm URDF path or catalogue name")
    parser.add_argument(
        "-o",
        "--output",
        type=Path,
        help="URDF to write (default: stdout); missing folders are created, as run --out does",
    )
    _add_mount_arguments(parser)
    _add_base_arguments(parser)
    _add_planar_root_arguments(parser)
    add_own_base_options(parser)
    return parser


def _add_mount_arguments(parser: argparse.ArgumentParser) -> None:
    """Where the arm sits on the base and which of its joints are locked."""
    parser.add_argument(
        "--xyz",
        type=_real,
        nargs=3,
        metavar=("X", "Y", "Z"),
        help="mount position in base_link [m] (default: on the body's top, half-way "
        "between its centre and front)",
    )
    parser.add_argument(
        "--rpy",
        type=_real,
        nargs=3,
        default=None,
        metavar=("R", "P", "Y"),
        help="mount orientation [rad] (default 0 0 0; numbers or expressions of pi such as "
        "pi/2, as in task files), applied with --xyz or the default position",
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
    # argparse reads "-pi/2" as an option (only "-1", "-.5" count as negative numbers):
    # let negative expressions of pi pass as values of --xyz / --rpy / --lock.
    parser._negative_number_matcher = _NEGATIVE_VALUE


def _add_base_arguments(parser: argparse.ArgumentParser) -> None:
    """The base: its kind and dimensions."""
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
        "--base",
        choices=("diffdrive", *WHEELED_BASES),
        default="diffdrive",
        help="base kind (default %(default)s): mecanum (platform type omnidirectional, "
        "wheels phi_1..phi_4), car_like (steering delta, rear wheels phi_1, phi_2) or "
        "skid_steer (differential_drive, four wheels phi_1..phi_4)",
    )
    parser.add_argument(
        "--wheelbase",
        type=float,
        default=None,
        help="mecanum, skid_steer / car_like: front to rear axle [m] (default 0.5 / 0.6)",
    )
    parser.add_argument(
        "--steering-limit",
        type=float,
        default=None,
        help="car_like: steering range +-limit [rad] (default 0.6)",
    )


def _add_planar_root_arguments(parser: argparse.ArgumentParser) -> None:
    """``--planar-root``: a whole mobile manipulator gets x_c, y_c, theta only."""
    parser.add_argument(
        "--planar-root",
        action="store_true",
        help="ARM is a whole mobile manipulator: add x_c, y_c, theta only",
    )
    parser.add_argument(
        "--wheels",
        nargs=2,
        metavar=("RIGHT", "LEFT"),
        default=None,
        help="with --planar-root: the (right, left) wheel joints, as platform.wheels names "
        "them (default: detected, continuous joints whose link carries a cylinder)",
    )


def add_own_base_options(parser: argparse.ArgumentParser) -> None:
    """``--on BASE.urdf --at LINK --prefix P --package-dir DIR``: mount on one's own base."""
    parser.add_argument(
        "--on",
        type=Path,
        metavar="BASE.urdf",
        help="mount on this base URDF instead of mmplan's base: its two wheels are detected "
        "(or named with --wheels RIGHT LEFT) and x_c, y_c, theta added at its root",
    )
    parser.add_argument(
        "--at", metavar="LINK", help="with --on: the base link the arm hangs from (default: root)"
    )
    parser.add_argument(
        "--prefix",
        help="with --on: prefix for arm link / joint names that the base uses "
        "(default: refuse them)",
    )
    parser.add_argument(
        "--package-dir",
        action="append",
        default=[],
        metavar="DIR",
        help="folder holding ROS packages for package://NAME/... mesh names (repeatable; "
        "folders NAME beside or above each URDF are found without it)",
    )


def run_on_base(args: argparse.Namespace) -> int:
    """``mmplan mount ARM --on BASE.urdf``: :func:`mmplan.robots.mount_on_urdf`."""
    mine = ("--xyz", "--rpy", "--at", "--prefix", "--lock", "--no-locks", "--wheels", "--name")
    if args.planar_root or args.base != "diffdrive" or args.wheelbase or args.steering_limit:
        raise MmplanError(f"--on mounts on the given base URDF: it takes {', '.join(mine)}")
    created = _check_output(args.output)
    with mesh_warnings():
        text = mount_on_urdf(
            args.on,
            args.at,
            args.arm,
            tuple(args.xyz) if args.xyz is not None else (0.0, 0.0, 0.0),
            tuple(args.rpy) if args.rpy is not None else (0.0, 0.0, 0.0),
            prefix=args.prefix,
            locked_joints={} if args.no_locks else (dict(args.lock) if args.lock else None),
            wheels=tuple(args.wheels) if args.wheels else None,
            name=args.name,
            package_dirs=args.package_dir,
            output=args.output,
        )
    _report(text, args.output, created)
    return EXIT_OK


@contextlib.contextmanager
def mesh_warnings():
    """Print each :class:`~mmplan.exceptions.MeshWarning` as ``warning: ...`` on stderr."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", MeshWarning)
        yield
    for w in caught:
        if issubclass(w.category, MeshWarning):
            print(f"warning: {w.message}", file=sys.stderr)
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)


def _report(text: str, output: Path | None, created: Path | None) -> None:
    if output is None:
        print(text, end="")
    else:
        print(f"wrote {output}" + (f" (created folder {created})" if created else ""))


def run(args: argparse.Namespace) -> int:
    if args.on is not None:
        return run_on_base(args)
    if args.at is not None or args.prefix is not None:
        raise MmplanError("--at and --prefix place an arm on a base URDF: use --on BASE.urdf")
    locked = {} if args.no_locks else (dict(args.lock) if args.lock else None)
    if args.base not in ("car_like", "ackermann") and args.steering_limit is not None:
        raise MmplanError("--steering-limit applies to --base car_like only")
    if args.base == "diffdrive" and args.wheelbase is not None:
        raise MmplanError("--wheelbase applies to --base mecanum or car_like only")  # or skid
    created = _check_output(args.output)
    if args.wheels is not None and not args.planar_root:
        raise MmplanError("--wheels names a whole mobile manipulator's wheels: use --planar-root")
    if args.planar_root:
        if args.xyz is not None or args.rpy is not None:
            raise MmplanError(
                "--xyz/--rpy place an arm on the base; with --planar-root there is no mount"
            )
        path = Path(args.arm)
        label = path.name
        if not path.is_file() and args.arm in MOBILE_MANIPULATORS:
            path, label = mobile_manipulator_urdf(args.arm), f"example-robot-data:{args.arm}"
        if not path.is_file():
            raise MmplanError(f"{path}: URDF file does not exist")
        wheels = tuple(args.wheels) if args.wheels else None
        text = add_planar_root(path, locked or {}, wheels, output=args.output, label=label)
    else:
        base = BaseDescription(
            wheel_radius=args.wheel_radius,
            half_axle=args.half_axle,
            wheel_width=args.wheel_width,
            body_size=tuple(args.body_size),
            body_offset=args.body_offset,
            body_elevation=args.body_elevation,
        )
        if args.base != "diffdrive":  # same numbers, another base
            extra = {"wheelbase": args.wheelbase} if args.wheelbase is not None else {}
            if args.steering_limit is not None and args.base in ("car_like", "ackermann"):
                extra["steering_limit"] = args.steering_limit
            base = WHEELED_BASES[args.base](
                wheel_radius=args.wheel_radius,
                half_axle=args.half_axle,
                wheel_width=args.wheel_width,
                body_size=tuple(args.body_size),
                body_offset=args.body_offset,
                body_elevation=args.body_elevation,
                name=args.base,
                **extra,
            )
        mount = None
        if args.xyz is not None or args.rpy is not None:
            default_xyz, default_rpy = base.default_mount()
            mount = {
                "xyz": default_xyz if args.xyz is None else tuple(args.xyz),
                "rpy": default_rpy if args.rpy is None else tuple(args.rpy),
            }
        with mesh_warnings():
            text = mount_arm(
                base,
                args.arm,
                mount,
                locked,
                name=args.name,
                output=args.output,
                package_dirs=args.package_dir,
            )
    if args.output is None:
        print(text, end="")
    else:
        print(f"wrote {args.output}" + (f" (created folder {created})" if created else ""))
    return EXIT_OK


def _check_output(output: Path | None) -> Path | None:
    """Fail before composing when ``-o`` cannot be written (an existing folder, or a file
    or unwritable folder on its way); returns the first missing folder above it (to be
    created, like ``run --out`` creates its folder), or None."""
    if output is None:
        return None
    if output.is_dir():
        raise MmplanError(f"-o {output}: is a folder; give the URDF file to write")
    try:
        check_out_dir(output.parent)
    except MmplanError as exc:  # it names --out; this option is -o
        raise MmplanError(f"-o {output}: {str(exc).partition(': ')[2]}") from None
    missing = [p for p in output.parents if not p.exists()]
    return missing[-1] if missing else None
