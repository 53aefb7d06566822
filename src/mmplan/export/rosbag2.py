"""A plan as a ROS 2 bag (MCAP storage), written with rosbags: no ROS install needed.

Topics (message types of ROS 2 Humble; every message stamped ``epoch + k period``):

- ``/joint_states`` (sensor_msgs/msg/JointState): every coordinate, wheels and the planar
  ``x_c, y_c, theta`` included: position, velocity;
- ``/cmd_vel`` (geometry_msgs/msg/Twist): the platform's twist in its own frame,
  ``linear.x`` forward, ``linear.y`` lateral [m/s], ``angular.z`` yaw rate [rad/s] (what
  a diff-drive controller consumes; :mod:`.plan`);
- ``/tf`` (tf2_msgs/msg/TFMessage): ``odom -> <base frame>``, the platform's pose;
- ``/mmplan/ee_pose``, ``/mmplan/reference_pose`` (geometry_msgs/msg/PoseStamped): the
  planned end-effector pose and the reference pose, in ``odom``;
- ``/arm_controller/joint_trajectory`` (trajectory_msgs/msg/JointTrajectory, topic
  settable): one message at the epoch with the arm joints' positions, velocities and
  accelerations at every sample, ``time_from_start = k period``.

The planner's world frame is ``odom``. The bag is a folder (``metadata.yaml`` and
``<name>.mcap``) that ``ros2 bag play`` replays; it is built by
:func:`mmplan.output.output_folder` (a locked temporary folder next to it, renamed into
place at the end), so a failed or interrupted export (an error, Ctrl-C, SIGTERM) leaves
nothing behind and a second export to the same folder fails at once.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..exceptions import MmplanError, OutputError
from ..output import output_folder, unusable_folder
from .plan import Samples, SavedPlan
from .resample import Clock

JOINT_STATES = "/joint_states"
CMD_VEL = "/cmd_vel"
TF = "/tf"
EE_POSE = "/mmplan/ee_pose"
REFERENCE_POSE = "/mmplan/reference_pose"
TRAJECTORY_TOPIC = "/arm_controller/joint_trajectory"
ODOM_FRAME = "odom"

#: builtin_interfaces/msg/Time's ``sec`` is an int32: the last stamp a bag can hold [ns]
#: (2038-01-19T03:14:07.999999999 UTC).
MAX_BAG_STAMP_NS = 2**31 * 1_000_000_000 - 1


@dataclass(frozen=True)
class BagOptions:
    """Names in the bag: the arm trajectory's topic, the world frame, the base frame
    (None: the link the platform's ``theta`` moves)."""

    trajectory_topic: str = TRAJECTORY_TOPIC
    odom_frame: str = ODOM_FRAME
    base_frame: str | None = None


def quaternion_xyzw(rotation: np.ndarray) -> np.ndarray:
    """Unit quaternion ``(x, y, z, w)`` of a rotation matrix (3, 3), ``w >= 0``."""
    import pinocchio as pin

    coeffs = np.array(pin.Quaternion(np.asarray(rotation, dtype=float)).coeffs(), dtype=float)
    coeffs /= np.linalg.norm(coeffs)
    return -coeffs if coeffs[3] < 0 else coeffs


def write_rosbag2(
    plan: SavedPlan, clock: Clock, out: str | os.PathLike[str], options: BagOptions = BagOptions()
) -> Path:
    """Write the bag folder ``out`` (must not exist); returns its path."""
    out = Path(out)
    base = options.base_frame or plan.base_frame
    if base == options.odom_frame:  # tf2 drops a transform from a frame to itself
        raise MmplanError(
            f"--odom-frame {options.odom_frame!r} is the platform's frame too (--base-frame, "
            "default the link theta moves): /tf needs two frames"
        )
    last_ns = int(clock.stamps_ns[-1]) if len(clock.times) else clock.epoch_ns
    if last_ns > MAX_BAG_STAMP_NS:
        raise MmplanError(
            f"--epoch {clock.epoch_ns / 1e9:.10g} s: the last stamp, {last_ns / 1e9:.10g} s, "
            "is past what a ROS 2 stamp holds (int32 seconds: before 2147483648 s, "
            "2038-01-19T03:14:08 UTC)"
        )
    if out.exists() or out.is_symlink():
        raise OutputError(_EXISTS.format(out=out))
    if not out.name or out.name in (".", ".."):
        raise OutputError(f"{out}: not a folder name for a bag")
    blocker = unusable_folder(out.parent)
    if blocker is not None:
        raise OutputError(f"{out}: cannot write: {blocker} is a file, not a folder")

    def refuse(path: Path) -> bool:  # created by another process since the check above
        raise OutputError(_EXISTS.format(out=out))

    with output_folder(out, replace=refuse) as folder:
        samples = plan.sample(clock)
        bag = folder / out.name  # rosbags creates the folder itself: build it inside
        try:
            _write(bag, plan, clock, samples, options)
            for entry in bag.iterdir():  # metadata.yaml, <name>.mcap
                os.rename(entry, folder / entry.name)
            bag.rmdir()
        except OSError as exc:
            raise OutputError(f"{out}: cannot write: {exc.strerror or exc}") from None
    return out


_EXISTS = "{out}: exists; a bag is a new folder (remove it or pick another -o)"


def _write(
    path: Path, plan: SavedPlan, clock: Clock, samples: Samples, options: BagOptions
) -> None:
    from rosbags.rosbag2 import StoragePlugin, Writer

    messages = _Messages(options.odom_frame, options.base_frame or plan.base_frame)
    store = messages.store
    names = list(plan.coordinate_names)
    stamps = clock.stamps_ns
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        topics = {
            JOINT_STATES: "sensor_msgs/msg/JointState",
            CMD_VEL: "geometry_msgs/msg/Twist",
            TF: "tf2_msgs/msg/TFMessage",
            EE_POSE: "geometry_msgs/msg/PoseStamped",
            REFERENCE_POSE: "geometry_msgs/msg/PoseStamped",
            options.trajectory_topic: "trajectory_msgs/msg/JointTrajectory",
        }
        conn = {t: writer.add_connection(t, m, typestore=store) for t, m in topics.items()}

        def put(topic: str, ns: int, message) -> None:
            writer.write(conn[topic], int(ns), store.serialize_cdr(message, topics[topic]))

        trajectory = messages.trajectory(samples, plan.arm_indices, names, clock)
        put(options.trajectory_topic, int(stamps[0]), trajectory)
        for k, ns in enumerate(stamps):
            ns = int(ns)
            put(JOINT_STATES, ns, messages.joint_state(ns, names, samples, k))
            put(CMD_VEL, ns, messages.twist(samples.twist[k]))
            put(TF, ns, messages.tf(ns, samples.base_pose[k]))
            put(EE_POSE, ns, messages.pose_stamped(ns, samples.ee_pose[k]))
            put(REFERENCE_POSE, ns, messages.pose_stamped(ns, samples.reference_pose[k]))


class _Messages:
    """ROS 2 Humble messages of a bag (rosbags' type store): the odometry frame
    ``odom`` and the base frame ``base`` of ``/tf``."""

    def __init__(self, odom: str, base: str):
        from rosbags.typesys import Stores, get_typestore

        self.store = get_typestore(Stores.ROS2_HUMBLE)
        self.T = self.store.types
        self.odom, self.base = odom, base
        self.empty = np.zeros(0)

    def stamp(self, ns: int):
        """``builtin_interfaces/Time`` of ``ns`` [ns]."""
        return self.T["builtin_interfaces/msg/Time"](
            sec=int(ns // 1_000_000_000), nanosec=int(ns % 1_000_000_000)
        )

    def header(self, ns: int, frame: str = ""):
        """``std_msgs/Header`` at ``ns`` in ``frame``."""
        return self.T["std_msgs/msg/Header"](stamp=self.stamp(ns), frame_id=frame)

    def vector(self, x: float, y: float, z: float):
        """``geometry_msgs/Vector3``."""
        return self.T["geometry_msgs/msg/Vector3"](x=x, y=y, z=z)

    def quaternion(self, R: np.ndarray):
        """``geometry_msgs/Quaternion`` of rotation matrix ``R`` (3, 3)."""
        x, y, z, w = quaternion_xyzw(R)
        quaternion = self.T["geometry_msgs/msg/Quaternion"]
        return quaternion(x=float(x), y=float(y), z=float(z), w=float(w))

    def pose_stamped(self, ns: int, M: np.ndarray):
        """``geometry_msgs/PoseStamped`` in ``odom`` of placement ``M`` (4, 4)."""
        p = M[:3, 3]
        pose = self.T["geometry_msgs/msg/Pose"](
            position=self.T["geometry_msgs/msg/Point"](x=float(p[0]), y=float(p[1]), z=float(p[2])),
            orientation=self.quaternion(M[:3, :3]),
        )
        return self.T["geometry_msgs/msg/PoseStamped"](header=self.header(ns, self.odom), pose=pose)

    def trajectory(self, samples: Samples, arm: np.ndarray, names: list[str], clock: Clock):
        """The arm's ``trajectory_msgs/JointTrajectory``, stamped at the epoch (the
        controller starts it then), one point a sample."""
        T, offsets = self.T, clock.offsets_ns
        points = [
            T["trajectory_msgs/msg/JointTrajectoryPoint"](
                positions=samples.q[k, arm].copy(),
                velocities=samples.q_dot[k, arm].copy(),
                accelerations=samples.q_ddot[k, arm].copy(),
                effort=self.empty,
                time_from_start=T["builtin_interfaces/msg/Duration"](
                    sec=int(offsets[k] // 1_000_000_000), nanosec=int(offsets[k] % 1_000_000_000)
                ),
            )
            for k in range(len(clock.stamps_ns))
        ]
        return T["trajectory_msgs/msg/JointTrajectory"](
            header=self.header(int(clock.stamps_ns[0])),
            joint_names=[names[i] for i in arm],
            points=points,
        )

    def joint_state(self, ns: int, names: list[str], samples: Samples, k: int):
        """``sensor_msgs/JointState`` of sample ``k``: every coordinate."""
        return self.T["sensor_msgs/msg/JointState"](
            header=self.header(ns),
            name=names,
            position=samples.q[k].copy(),
            velocity=samples.q_dot[k].copy(),
            effort=self.empty,
        )

    def twist(self, twist: np.ndarray):
        """``geometry_msgs/Twist`` of the platform's ``(v_x, v_y, w_z)`` (3,)."""
        vx, vy, wz = (float(x) for x in twist)
        return self.T["geometry_msgs/msg/Twist"](
            linear=self.vector(vx, vy, 0.0), angular=self.vector(0.0, 0.0, wz)
        )

    def tf(self, ns: int, B: np.ndarray):
        """``tf2_msgs/TFMessage``: ``odom`` -> ``base`` at base placement ``B`` (4, 4)."""
        T = self.T
        transform = T["geometry_msgs/msg/Transform"](
            translation=self.vector(float(B[0, 3]), float(B[1, 3]), float(B[2, 3])),
            rotation=self.quaternion(B[:3, :3]),
        )
        stamped = T["geometry_msgs/msg/TransformStamped"](
            header=self.header(ns, self.odom), child_frame_id=self.base, transform=transform
        )
        return T["tf2_msgs/msg/TFMessage"](transforms=[stamped])
