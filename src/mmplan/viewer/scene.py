"""The whole view of one or more runs as a list of meshcat commands.

Scene layout (meshcat paths; ``<run>`` is the run's name)::

    /meshcat/<run>/robot/<link>            one node per link with geometry, animated
    /meshcat/<run>/robot/<link>/<visual>   its URDF visuals (fixed in the link)
    /meshcat/<run>/robot/<task frame>      the end-effector node (animated; a link node
                                           when the task frame is a link with geometry)
    /meshcat/<run>/overlays/reference        d(t) for the whole run (line)
    /meshcat/<run>/overlays/reference_point  d(t) at the current frame (animated sphere)
    /meshcat/<run>/overlays/ee_trace         the end-effector's path (line)
    /meshcat/<run>/overlays/platform_path    (x_c, y_c) on the floor (line)
    /meshcat/<run>/overlays/manipulability   the arm's manipulability ellipsoid at the
                                             current frame (optional, animated)
    /meshcat/<run>/obstacles/<name>          the task file's obstacles, in the world
                                             frame (:mod:`.obstacles`)

A :class:`Scene` is the ordered list of lowered commands (plain dicts, meshcat's wire
format); :mod:`.html` packs it into a self-contained page and :mod:`.server` sends it to
a live meshcat server.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..model import RobotModel
from .animation import placement_clip, position_clip, track
from .camera import cube_corners, frame_points, shape_radius
from .errors import ViewerError
from .geometry import load_visuals
from .motion import Motion, compute_motion, frame_indices, frame_stride
from .objects import (
    line_object,
    sphere_object,
    triad_object,
    visual_node_transform,
    visual_object,
)
from .obstacles import obstacle_parts, obstacle_points, obstacle_pose

if TYPE_CHECKING:
    from ..result import Result

#: Names of the position components of a task, in world-axis order.
AXES = ("x", "y", "z")

#: Default cap on the animation's frame rate [frames/s] (see :func:`.motion.frame_stride`).
DEFAULT_MAX_FPS = 50.0

#: Displayed size of the manipulability ellipsoid: its semi-axes are ``sigma_k`` times
#: this [m per (m/rad)], i.e. the end-effector speeds of joint speeds of norm 0.25 rad/s.
ELLIPSOID_SCALE = 0.25

#: Thickness of the ellipsoid along the axes the task does not control [m].
ELLIPSOID_FLAT = 0.005

#: Colour (RGBA) of the reference path ``d(t)`` and of its current point.
REFERENCE_RGBA = (0.10, 0.70, 0.20, 1.0)

#: The reference line is drawn this much above ``d(t)`` [m] (display only), so that it
#: stays visible on top of an end-effector trace that tracks it (same height otherwise:
#: the two lines would z-fight and the trace, drawn later, would hide it).
REFERENCE_LIFT = 0.002

#: How much of the run's colour the platform path keeps (the rest is white), so that
#: the floor path and the end-effector trace of one run are told apart.
PLATFORM_TINT = 0.7


def run_rgba(generators: Sequence[str]) -> list[tuple[float, float, float, float]]:
    """Per run, the colour of its generator in the figures (:func:`mmplan.figures.style.
    run_colors`: Eq. (13) red, Eq. (20) blue, then distinct extras) as RGBA in [0, 1]."""
    from ..figures.style import run_colors

    return [
        (int(c[1:3], 16) / 255.0, int(c[3:5], 16) / 255.0, int(c[5:7], 16) / 255.0, 1.0)
        for c in run_colors(list(generators))
    ]


def tint(rgba, amount: float) -> tuple[float, float, float, float]:
    """``amount`` of colour ``rgba``, the rest white (same alpha)."""
    r, g, b, a = rgba
    return (
        amount * r + (1.0 - amount),
        amount * g + (1.0 - amount),
        amount * b + (1.0 - amount),
        a,
    )


@dataclass(frozen=True)
class ViewRun:
    """One planned run to show.

    Attributes:
        name: Its name in the scene (a meshcat path element; ``/`` is replaced).
        model: The robot it was planned for.
        result: The run.
        task_frame: Task (end-effector) frame name.
        task_rows: Per reference component, its world axis (0, 1, 2 for a position
            component ``x``, ``y``, ``z``; -1 for any other), or None.
        arm_indices: Arm coordinates (for the manipulability ellipsoid).
        package_dirs: Extra folders for ``package://`` mesh names.
        obstacles: The task file's obstacles (:func:`mmplan.collision.config.
            parse_obstacles`); obstacle_folder: its folder (mesh obstacles lie in it).
    """

    name: str
    model: RobotModel
    result: Result
    task_frame: str
    task_rows: tuple[int, ...] | None
    arm_indices: tuple[int, ...]
    package_dirs: tuple[str, ...] = ()
    obstacles: tuple = ()
    obstacle_folder: str = "."

    @classmethod
    def from_planner(
        cls,
        name: str,
        planner,
        result: Result,
        package_dirs: Sequence[str] = (),
        obstacles: Sequence = (),
        obstacle_folder: str = ".",
    ) -> ViewRun:
        """From a :class:`mmplan.planner.Planner` and the Result it returned (and the
        task file's obstacles, with its folder)."""
        task = planner.task
        frame_id = getattr(task, "frame_id", None)
        if frame_id is None:
            raise ViewerError(
                f"task {type(task).__name__} names no frame (frame_id) to show as the end-effector"
            )
        frame = planner.model.model.frames[frame_id].name
        names = getattr(task, "component_names", None)
        rows = None if names is None else tuple(AXES.index(c) if c in AXES else -1 for c in names)
        arm = getattr(planner.generator, "arm_indices", None)
        if arm is None:
            arm = np.setdiff1d(np.arange(planner.model.nv), result.platform_indices)
        return cls(
            name=name,
            model=planner.model,
            result=result,
            task_frame=frame,
            task_rows=rows,
            arm_indices=tuple(int(i) for i in arm),
            package_dirs=tuple(package_dirs) + tuple(getattr(planner.model, "source_dirs", ())),
            obstacles=tuple(obstacles),
            obstacle_folder=str(obstacle_folder),
        )


@dataclass(frozen=True)
class ViewOptions:
    """What to show. ``max_fps``: cap on the frame rate (None: a frame per sample);
    ``ellipsoid``: draw the manipulability ellipsoid; ``overlays``: draw the paths."""

    max_fps: float | None = DEFAULT_MAX_FPS
    ellipsoid: bool = False
    overlays: bool = True


@dataclass
class RunLayout:
    """Where a run's nodes are and how its frames map to samples (for tests and users)."""

    name: str
    root: str
    link_paths: dict[str, str]
    ee_path: str
    sample_indices: np.ndarray
    fps: float
    motion: Motion
    view_points: np.ndarray | None = None  # (n, 3) what the camera frames [m]
    obstacle_paths: dict[str, str] = field(default_factory=dict)


@dataclass
class Scene:
    """Ordered meshcat commands (lowered dicts) plus the layout of each run."""

    commands: list[dict] = field(default_factory=list)
    runs: list[RunLayout] = field(default_factory=list)

    def set_object(self, path: str, obj) -> None:
        """Put meshcat object ``obj`` (anything with ``lower()``) at ``path``."""
        self.commands.append({"type": "set_object", "path": path, "object": obj.lower()})

    def set_transform(self, path: str, matrix: np.ndarray) -> None:
        """Place node ``path`` in its parent: homogeneous ``matrix`` (4, 4) [m]."""
        matrix = np.asarray(matrix, dtype=float)
        self.commands.append(
            {
                "type": "set_transform",
                "path": path,
                "matrix": [float(x) for x in matrix.T.flatten()],
            }
        )

    def set_property(self, path: str, key: str, value) -> None:
        """Set three.js property ``key`` of the object at ``path``."""
        self.commands.append(
            {"type": "set_property", "path": path, "property": key, "value": value}
        )

    def set_animation(self, clips: list[dict], play: bool = True, repetitions: int = 1) -> None:
        """Load ``clips`` (``{"path", "clip"}`` dicts) as the scene's animation."""
        self.commands.append(
            {
                "type": "set_animation",
                "path": "",
                "animations": clips,
                "options": {"play": play, "repetitions": repetitions},
            }
        )

    @property
    def num_frames(self) -> int:
        """Frames of the animation (the longest run's)."""
        return max((len(r.sample_indices) for r in self.runs), default=0)


def node_name(name: str) -> str:
    """A meshcat path element: ``/`` and whitespace replaced by ``_``."""
    return re.sub(r"[/\s]+", "_", name) or "_"


def build_scene(runs: Sequence[ViewRun], options: ViewOptions = ViewOptions()) -> Scene:
    """Robot geometry, overlays, animation and camera for ``runs`` (runs after the first
    are drawn at 60 % opacity in their URDF colours). Each run's end-effector trace is
    drawn in its generator's figure colour (:func:`run_rgba`), its platform path in a
    lighter tint of it, and the reference in green, lifted by :data:`REFERENCE_LIFT`."""
    scene = Scene()
    clips: list[dict] = []
    used: set[str] = set()
    colours = run_rgba([r.result.generator for r in runs])
    for index, run in enumerate(runs):
        name = node_name(run.name)
        while name in used:
            name += "_"
        used.add(name)
        clips += _add_run(
            scene, dataclasses.replace(run, name=name), index, options, colours[index]
        )
    if clips:
        scene.set_animation(clips, play=True, repetitions=1)
    _aim_camera(scene)
    return scene


def _add_run(scene: Scene, run: ViewRun, index: int, options: ViewOptions, colour) -> list[dict]:
    root = f"/meshcat/{run.name}"
    shapes = load_visuals(run.model.urdf_path, run.package_dirs)
    links = list(dict.fromkeys(s.link for s in shapes))
    if run.task_frame not in links:
        links.append(run.task_frame)
    motion = compute_motion(
        run.model, run.result, links, run.task_frame, run.task_rows, run.arm_indices
    )
    stride = frame_stride(run.result.dt, options.max_fps)
    frames = frame_indices(len(motion.t), stride)
    fps = 1.0 / (stride * run.result.dt)
    link_paths = {link: f"{root}/robot/{node_name(link)}" for link in links}
    opacity = 1.0 if index == 0 else 0.6
    for shape in shapes:
        if opacity < 1.0:
            shape = dataclasses.replace(
                shape, rgba=(*shape.rgba[:3], opacity * shape.rgba[3]), has_material=True
            )
        path = f"{link_paths[shape.link]}/{node_name(shape.name)}"
        scene.set_object(path, visual_object(shape))
        scene.set_transform(path, visual_node_transform(shape))
    if run.task_frame not in {s.link for s in shapes}:
        scene.set_object(f"{link_paths[run.task_frame]}/marker", sphere_object(0.02, colour))
    clips = []
    for j, link in enumerate(links):
        T = motion.transforms_world_to_link[frames, j]
        scene.set_transform(link_paths[link], T[0])
        clips.append({"path": link_paths[link], "clip": placement_clip(T, fps)})
    if options.overlays:
        clips += _add_overlays(scene, root, motion, frames, fps, colour, options)
    obstacles = _add_obstacles(scene, root, run)
    points = view_points(motion, shapes, links, frames)
    scene.runs.append(
        RunLayout(
            name=run.name,
            root=root,
            link_paths=link_paths,
            ee_path=link_paths[run.task_frame],
            sample_indices=frames,
            fps=fps,
            motion=motion,
            view_points=np.concatenate([points, obstacle_points(run.obstacles)]),
            obstacle_paths=obstacles,
        )
    )
    return clips


def _add_obstacles(scene: Scene, root: str, run: ViewRun) -> dict[str, str]:
    """The run's obstacles under ``<root>/obstacles``; returns ``{name: node path}``."""
    paths = {}
    for obstacle in run.obstacles:
        path = f"{root}/obstacles/{node_name(obstacle.name)}"
        for part, obj, transform in obstacle_parts(obstacle, Path(run.obstacle_folder)):
            scene.set_object(f"{path}/{part}", obj)
            scene.set_transform(f"{path}/{part}", transform)
        scene.set_transform(path, obstacle_pose(obstacle))
        paths[obstacle.name] = path
    return paths


#: At most this many frames of a run are used to place the camera (evenly spaced).
VIEW_POINT_FRAMES = 200


def view_points(motion: Motion, shapes, links: Sequence[str], frames: np.ndarray) -> np.ndarray:
    """Points (n, 3) [m] the camera frames: the corners of each robot visual's bounding
    cube (:func:`.camera.shape_radius`) at up to :data:`VIEW_POINT_FRAMES` frames (the
    first and last included), the end-effector trace, the reference and platform paths."""
    picked = frames[np.unique(np.linspace(0, len(frames) - 1, VIEW_POINT_FRAMES).astype(int))]
    points = [motion.ee_position, motion.platform_position]
    if motion.reference_position is not None:
        points.append(motion.reference_position)
    index = {link: j for j, link in enumerate(links)}
    for shape in shapes:
        T = motion.transforms_world_to_link[picked, index[shape.link]]  # (F, 4, 4)
        offset = np.asarray(shape.transform_link_to_visual, dtype=float)[:3, 3]
        centres = T[:, :3, :3] @ offset + T[:, :3, 3]
        points.append(cube_corners(centres, shape_radius(shape.kind, shape.size)))
    return np.concatenate(points)


def _add_overlays(
    scene: Scene,
    root: str,
    motion: Motion,
    frames: np.ndarray,
    fps: float,
    colour,
    options: ViewOptions,
) -> list[dict]:
    clips = []
    base = f"{root}/overlays"
    # the trace first, then the reference (lifted): drawn over it where they coincide
    scene.set_object(f"{base}/ee_trace", line_object(motion.ee_position, colour))
    if motion.reference_position is not None:
        lifted = motion.reference_position + np.array([0.0, 0.0, REFERENCE_LIFT])
        scene.set_object(f"{base}/reference", line_object(lifted, REFERENCE_RGBA))
        point = f"{base}/reference_point"
        scene.set_object(point, sphere_object(0.03, REFERENCE_RGBA))
        scene.set_transform(point, _translation(motion.reference_position[0]))
        clips.append({"path": point, "clip": position_clip(motion.reference_position[frames], fps)})
    floor = motion.platform_position.copy()
    floor[:, 2] = 0.002
    scene.set_object(f"{base}/platform_path", line_object(floor, tint(colour, PLATFORM_TINT)))
    if options.ellipsoid and np.any(motion.ellipse_radii):
        path = f"{base}/manipulability"
        scene.set_object(path, sphere_object(1.0, (0.2, 0.6, 0.9, 0.35)))
        T = np.tile(np.eye(4), (len(frames), 1, 1))
        T[:, :3, :3] = motion.ellipse_rotation[frames]
        T[:, :3, 3] = motion.ee_position[frames]
        scale = np.maximum(ELLIPSOID_SCALE * motion.ellipse_radii[frames], ELLIPSOID_FLAT)
        scene.set_transform(path, T[0] @ np.diag([*scale[0], 1.0]))
        clips.append(
            {"path": path, "clip": placement_clip(T, fps, extra=[track("scale", "vector3", scale)])}
        )
    return clips


def _aim_camera(scene: Scene) -> None:
    """Frame every run (robot geometry over the whole run, the reference, end-effector
    and platform paths; :func:`view_points`): meshcat's camera orbits the three.js
    origin, so the ``/meshcat`` node (whose frame is the planner's world frame) and the
    floor grid are shifted by ``-c`` (``c``: the target), the default axes are replaced
    by a triad at the world origin, and the camera is put where all of it fills the view
    (:func:`.camera.frame_points`)."""
    points = [r.view_points for r in scene.runs if r.view_points is not None]
    if not points:
        return
    centre, offset = frame_points(np.concatenate(points))
    scene.set_transform("/meshcat", _translation(-centre))
    scene.set_property("/Grid", "position", [float(x) for x in -centre])
    scene.set_object("/meshcat/world_axes", triad_object(0.5))
    scene.set_property("/Axes", "visible", False)
    # the camera node is rotated by R_x(pi/2) (three.js is y-up): world (x, y, z) is
    # local (x, z, -y)
    scene.set_property(
        "/Cameras/default/rotated/<object>",
        "position",
        [float(offset[0]), float(offset[2]), float(-offset[1])],
    )


def _translation(p) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T
