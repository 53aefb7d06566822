"""``mmplan export RUN_DIR --format rosbag2|csv [--rate HZ] -o FILE``: a saved run for a
robot, as a ROS 2 bag (MCAP, :mod:`mmplan.export.rosbag2`) or a resampled CSV."""

from __future__ import annotations

import argparse
import decimal
from pathlib import Path

from ..exceptions import MmplanError
from ..export import FORMATS, export_run
from .common import EXIT_OK


def _rate(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (value > 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"{text!r} is not a rate: give a number of Hz > 0")
    return value


def parse_epoch(text: str) -> int:
    """Seconds since the Unix epoch (a decimal number, e.g. ``1765800000.25``) -> whole
    nanoseconds, exactly (no float rounding); ``now``: the current time."""
    if text == "now":
        import time

        return time.time_ns()
    try:
        value = decimal.Decimal(text)
    except decimal.InvalidOperation:
        value = decimal.Decimal("NaN")
    if not value.is_finite() or value < 0:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not an epoch: give seconds since 1970-01-01 (>= 0) or 'now'"
        )
    ns = value * 1_000_000_000
    if ns != ns.to_integral_value():
        raise argparse.ArgumentTypeError(f"{text!r}: the epoch is finer than 1 ns")
    return int(ns)


def _epoch(text: str) -> int:
    return parse_epoch(text)


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    from ..export.rosbag2 import ODOM_FRAME, TRAJECTORY_TOPIC

    parser = sub.add_parser(
        "export",
        help="export a saved run as a ROS 2 bag (MCAP) or a resampled CSV",
        description="Export a folder written by 'mmplan run' for a robot: a ROS 2 bag "
        "(MCAP storage: /joint_states, /cmd_vel, /tf, end-effector and reference poses, "
        "the arm's JointTrajectory), or a CSV of q, q', q'' at a given rate.",
    )
    parser.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a 'mmplan run' folder")
    parser.add_argument(
        "--format", choices=list(FORMATS), default="rosbag2", help="output format (rosbag2)"
    )
    parser.add_argument(
        "-o",
        "--output",
        type=Path,
        required=True,
        metavar="FILE",
        help="the bag folder to create (rosbag2) or the CSV file",
    )
    parser.add_argument(
        "--rate",
        type=_rate,
        default=None,
        metavar="HZ",
        help="samples per second (default: the run's own, 1/dt); the period is rounded "
        "to whole nanoseconds and the plan resampled by quintic Hermite splines",
    )
    parser.add_argument(
        "--epoch",
        type=_epoch,
        default=0,
        metavar="SECONDS",
        help="stamp of the plan's t = 0, seconds since 1970 or 'now' (default 0); "
        "stamps are epoch + k period, exactly",
    )
    bag = parser.add_argument_group("rosbag2")
    bag.add_argument(
        "--trajectory-topic",
        default=TRAJECTORY_TOPIC,
        metavar="TOPIC",
        help=f"topic of the arm's JointTrajectory (default {TRAJECTORY_TOPIC})",
    )
    bag.add_argument(
        "--odom-frame",
        default=ODOM_FRAME,
        metavar="FRAME",
        help=f"the world frame (default {ODOM_FRAME})",
    )
    bag.add_argument(
        "--base-frame",
        default=None,
        metavar="FRAME",
        help="child frame of the platform pose on /tf (default: the link theta moves)",
    )
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return parser


def run(args: argparse.Namespace) -> int:
    from ..export.rosbag2 import BagOptions

    _check_topic(args.trajectory_topic)
    for key in ("odom_frame", "base_frame"):
        value = getattr(args, key)
        if value is not None and (not value or any(c.isspace() for c in value)):
            raise MmplanError(f"--{key.replace('_', '-')} {value!r} is not a frame name")
    options = BagOptions(args.trajectory_topic, args.odom_frame, args.base_frame)
    path = export_run(args.run_dir, args.format, args.output, args.rate, args.epoch, options)
    if not args.quiet:
        print(f"wrote {path}")
    return EXIT_OK


def _check_topic(topic: str) -> None:
    """A ROS 2 topic name: ``/`` then ``/``-separated tokens of letters, digits, ``_``."""
    import re

    if not re.fullmatch(r"/[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*", topic):
        raise MmplanError(
            f"--trajectory-topic {topic!r} is not a ROS 2 topic name (e.g. /arm/trajectory)"
        )
    from ..export.rosbag2 import CMD_VEL, EE_POSE, JOINT_STATES, REFERENCE_POSE, TF

    reserved = {JOINT_STATES, CMD_VEL, TF, EE_POSE, REFERENCE_POSE}
    if topic in reserved:
        raise MmplanError(f"--trajectory-topic {topic}: the bag already uses that topic")
