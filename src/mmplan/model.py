"""Robot model on Pinocchio: generalised coordinates, forward kinematics, frame Jacobians.

mmplan's generalised coordinates ``q`` have one entry per degree of freedom (Pinocchio's
velocity space, size ``nv``): continuous joints, which Pinocchio stores as ``(cos, sin)``,
appear as plain unwrapped angles [rad]. ``to_pinocchio`` maps ``q`` to Pinocchio's
configuration vector.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np
import pinocchio as pin

from .exceptions import DimensionError, FrameNotFound, JointNotFound, RobotLoadError

#: Pinocchio joint types accepted: revolute (``JointModelR*``, continuous ones as ``RUB*``)
#: and prismatic (``JointModelP*``), one coordinate each.
_SUPPORTED_SHORTNAMES_PREFIX = ("JointModelR", "JointModelP")

T = TypeVar("T")


@dataclass(frozen=True)
class FrameKinematics:
    """Kinematics of one frame at a state ``(q, q')``, world-aligned (LOCAL_WORLD_ALIGNED).

    Attributes:
        position: Frame origin in the world, shape (3,) [m].
        rotation: Frame orientation in the world, shape (3, 3).
        jacobian: Geometric Jacobian ``[J_v; J_w]``, shape (6, nv) [m/rad, 1].
        drift: Classical acceleration at zero joint acceleration ``[J_v' q'; J_w' q']``,
            shape (6,) [m/s^2, rad/s^2].
    """

    position: np.ndarray
    rotation: np.ndarray
    jacobian: np.ndarray
    drift: np.ndarray


class RobotModel:
    """A robot loaded from URDF, with mmplan's unwrapped generalised coordinates.

    Args:
        urdf_path: Path of the URDF file (kinematics never reads its meshes).
        model: An already built Pinocchio model of that file, to skip parsing it again.
        source: What messages call the robot: the user's file the URDF was built from
            (a composed URDF lives in a cache folder the user never wrote); default
            ``urdf_path``.
    """

    def __init__(
        self,
        urdf_path: str | os.PathLike[str],
        model: pin.Model | None = None,
        source: str | None = None,
    ):
        self.urdf_path = os.fspath(urdf_path)
        #: Folders of the files a composed URDF was made from (where its meshes are).
        self.source_dirs: tuple[str, ...] = ()
        self.source_label = source or self.urdf_path
        #: How the file was built from a task file's robot section
        #: (:class:`mmplan.robots.loading.BuiltUrdf`), or None.
        self.built: Any = None
        if model is None:
            model = load_pinocchio_model(self.urdf_path)
        self.model = model
        self.data = model.createData()
        self.nv = model.nv
        self.nq_pin = model.nq
        names: list[str] = []
        plain_q: list[int] = []
        plain_v: list[int] = []
        cont_q: list[int] = []
        cont_v: list[int] = []
        for joint_id in range(1, model.njoints):
            joint = model.joints[joint_id]
            name = model.names[joint_id]
            kind = joint.shortname()
            if joint.nv == 0:
                continue
            if joint.nv != 1 or not kind.startswith(_SUPPORTED_SHORTNAMES_PREFIX):
                raise RobotLoadError(
                    f"{self.source_label}: joint '{name}' has Pinocchio type {kind}; mmplan "
                    "supports revolute, continuous and prismatic joints"
                )
            names.append(name)
            if joint.nq == 1:
                plain_q.append(joint.idx_q)
                plain_v.append(joint.idx_v)
            else:  # continuous: (cos, sin)
                cont_q.append(joint.idx_q)
                cont_v.append(joint.idx_v)
        self.coordinate_names: tuple[str, ...] = tuple(names)
        self._index = {n: i for i, n in enumerate(names)}
        self._plain_q = np.array(plain_q, dtype=int)
        self._plain_v = np.array(plain_v, dtype=int)
        self._cont_q = np.array(cont_q, dtype=int)
        self._cont_v = np.array(cont_v, dtype=int)
        self.continuous = tuple(names[i] for i in cont_v)
        self._q_neutral = pin.neutral(model)
        self._zero_v = np.zeros(self.nv)
        self._shared: dict[tuple[Any, ...], Any] = {}

    def shared(self, key: tuple[Any, ...], build: Callable[[], T]) -> T:
        """``build()``, called once per ``key`` for this model and kept: for objects made
        from the model alone that hold no state between calls (:meth:`frame_terms_reader`,
        :meth:`mmplan.objectives.Manipulability.of`), which every generator on the model
        (a sweep's points, each with its own generator) then shares instead of building
        and checking its own. An exception of ``build`` is raised, and nothing kept."""
        try:
            return self._shared[key]
        except KeyError:
            value = self._shared[key] = build()
            return value

    # ----------------------------------------------------------------- names and indices
    def index(self, name: str) -> int:
        """Index of coordinate (= joint) ``name`` in ``q``; raises JointNotFound."""
        try:
            return self._index[name]
        except KeyError:
            raise JointNotFound(name, self.coordinate_names, what="joint") from None

    def indices(self, names: Sequence[str]) -> np.ndarray:
        """Indices of several coordinates, shape (len(names),)."""
        return np.array([self.index(n) for n in names], dtype=int)

    @property
    def frame_names(self) -> tuple[str, ...]:
        """Every frame of the model (links, joints, fixed frames)."""
        return tuple(f.name for f in self.model.frames)

    def frame_id(self, name: str) -> int:
        """Pinocchio id of frame ``name``; raises FrameNotFound listing valid frames.

        Where a link and a joint share the name, the link's (BODY) frame is taken."""
        ids = [i for i, frame in enumerate(self.model.frames) if frame.name == name]
        if not ids:
            raise FrameNotFound(name, self.frame_names)
        bodies = [i for i in ids if self.model.frames[i].type == pin.FrameType.BODY]
        return int((bodies or ids)[0])

    def frame_support(self, frame_id: int) -> np.ndarray:
        """Coordinate indices of the joints that move frame ``frame_id`` (root to frame)."""
        joint_id = self.model.frames[frame_id].parentJoint
        support = [j for j in self.model.supports[joint_id] if j > 0]
        return np.array([self.model.joints[j].idx_v for j in support], dtype=int)

    # ----------------------------------------------------------------- configurations
    def to_pinocchio(self, q: np.ndarray) -> np.ndarray:
        """Pinocchio configuration of mmplan coordinates ``q`` (nv,) -> (nq,), a new array.

        ``q`` is a displacement from Pinocchio's neutral configuration (zero angles and
        offsets, ``(cos, sin) = (1, 0)`` for continuous joints), so this is one
        ``pin.integrate(neutral, q)``: plain joints get ``q_i``, continuous joints
        ``(cos q_i, sin q_i)``.
        """
        return pin.integrate(self.model, self._q_neutral, q)

    def check_state(self, q: np.ndarray, name: str = "q") -> np.ndarray:
        """Return ``q`` as a float array of shape (nv,), or raise DimensionError."""
        q = np.asarray(q, dtype=float)
        if q.shape != (self.nv,):
            raise DimensionError(name, (self.nv,), q.shape)
        return q

    # ----------------------------------------------------------------- kinematics
    def update(self, q: np.ndarray, q_dot: np.ndarray | None = None) -> None:
        """Run forward kinematics (placements, velocities, zero-acceleration drift) and
        joint Jacobians at ``(q, q')``; frame queries below read the result."""
        v = self._zero_v if q_dot is None else q_dot
        pin.forwardKinematics(self.model, self.data, self.to_pinocchio(q), v, self._zero_v)
        pin.computeJointJacobians(self.model, self.data)

    def frame_terms(
        self, q: np.ndarray, q_dot: np.ndarray, frame_id: int
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`update` at ``(q, q')``, then what :meth:`frame_jacobian`,
        ``frame_placement(frame_id).translation`` and :meth:`frame_drift` return (the
        same Pinocchio calls, one Python call): ``(J, p, a)``, shapes (6, nv), (3,),
        (6,)."""
        model, data = self.model, self.data
        pin.forwardKinematics(
            model, data, pin.integrate(model, self._q_neutral, q), q_dot, self._zero_v
        )
        pin.computeJointJacobians(model, data)
        world = pin.LOCAL_WORLD_ALIGNED
        return (
            pin.getFrameJacobian(model, data, frame_id, world),
            pin.updateFramePlacement(model, data, frame_id).translation,
            pin.getFrameClassicalAcceleration(model, data, frame_id, world).vector,
        )

    def frame_terms_reader(
        self, frame_id: int
    ) -> Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """:meth:`frame_terms` of ``frame_id`` as a function of ``(q, q')``, with fewer
        Python steps: Pinocchio's functions bound once, and the frame origin read from a
        view of ``data.oMf[frame_id]`` that ``getFrameJacobian`` writes (the placement
        ``updateFramePlacement`` computes, the same product), checked here at two
        configurations; where that check fails, ``updateFramePlacement`` is called.
        The origin returned is then that view: read it before the next update. One
        reader per frame is built and checked for this model (:meth:`shared`)."""
        return self.shared(("frame terms reader", frame_id), lambda: self._terms_reader(frame_id))

    def _terms_reader(
        self, frame_id: int
    ) -> Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """A new :meth:`frame_terms_reader` of ``frame_id``."""
        model, data, neutral, zero = self.model, self.data, self._q_neutral, self._zero_v
        integrate, kinematics = pin.integrate, pin.forwardKinematics
        jacobians, frame_jacobian = pin.computeJointJacobians, pin.getFrameJacobian
        acceleration, world = pin.getFrameClassicalAcceleration, pin.LOCAL_WORLD_ALIGNED
        origin = _written_origin(self, frame_id)
        if origin is None:
            return lambda q, q_dot: self.frame_terms(q, q_dot, frame_id)

        def terms(q: np.ndarray, q_dot: np.ndarray):
            kinematics(model, data, integrate(model, neutral, q), q_dot, zero)
            jacobians(model, data)
            J = frame_jacobian(model, data, frame_id, world)  # writes data.oMf[frame_id]
            return J, origin, acceleration(model, data, frame_id, world).vector

        return terms

    def frame_placement(self, frame_id: int) -> pin.SE3:
        """World placement of a frame after :meth:`update`."""
        return pin.updateFramePlacement(self.model, self.data, frame_id)

    def frame_jacobian(self, frame_id: int) -> np.ndarray:
        """World-aligned geometric Jacobian ``[J_v; J_w]`` after :meth:`update`, (6, nv)."""
        return pin.getFrameJacobian(self.model, self.data, frame_id, pin.LOCAL_WORLD_ALIGNED)

    def frame_drift(self, frame_id: int) -> np.ndarray:
        """Classical (not spatial) acceleration of the frame at ``q'' = 0``, world-aligned,
        ``[J_v' q'; J_w' q']`` after :meth:`update`, shape (6,) [m/s^2, rad/s^2]."""
        return pin.getFrameClassicalAcceleration(
            self.model, self.data, frame_id, pin.LOCAL_WORLD_ALIGNED
        ).vector

    def frame_kinematics(
        self, frame_id: int, q: np.ndarray, q_dot: np.ndarray | None = None
    ) -> FrameKinematics:
        """Placement, Jacobian and drift of one frame at ``(q, q')`` (convenience, copies)."""
        self.update(q, q_dot)
        placement = self.frame_placement(frame_id)
        return FrameKinematics(
            position=placement.translation.copy(),
            rotation=placement.rotation.copy(),
            jacobian=self.frame_jacobian(frame_id).copy(),
            drift=self.frame_drift(frame_id).copy(),
        )


def _written_origin(robot: RobotModel, frame_id: int) -> np.ndarray | None:
    """A view of ``data.oMf[frame_id].translation`` where ``getFrameJacobian`` writes the
    frame's placement there (Pinocchio's bindings giving views, not copies), checked
    against ``updateFramePlacement`` at two configurations; else None."""
    model, data = robot.model, robot.data
    view = data.oMf[frame_id].translation
    if not isinstance(view, np.ndarray):
        return None
    rng = np.random.default_rng(0)
    zero = robot._zero_v
    for _ in range(2):  # the second finds the first's placement unless it is written
        q = pin.integrate(model, robot._q_neutral, rng.uniform(-1.0, 1.0, robot.nv))
        pin.forwardKinematics(model, data, q, zero, zero)
        pin.computeJointJacobians(model, data)
        pin.getFrameJacobian(model, data, frame_id, pin.LOCAL_WORLD_ALIGNED)
        seen = view.copy()
        if not np.array_equal(seen, pin.updateFramePlacement(model, data, frame_id).translation):
            return None
    return view


def load_pinocchio_model(urdf_path: str) -> pin.Model:
    """Build a Pinocchio model from a URDF file, with an error that names the file and
    gives the parser's reason (urdfdom prints it on the C-level stderr, which is captured
    here instead of reaching the terminal). The file is first read strictly and its tree
    checked (:func:`mmplan.robots.urdf_tree.read_urdf`: loops, size, depth, malformed
    XML), so that urdfdom never sees what would crash it."""
    if not os.path.isfile(urdf_path):
        raise RobotLoadError(f"{urdf_path}: URDF file does not exist")
    from .robots.urdf_tree import read_urdf

    read_urdf(urdf_path)  # strict XML, a tree of bounded size: urdfdom cannot crash on it
    with _captured_c_stderr() as parser_output:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                model = pin.buildModelFromUrdf(urdf_path)
            failure = None
        except Exception as exc:  # Pinocchio raises ValueError / RuntimeError, C++ text
            failure = exc
    if failure is not None:
        reasons = [
            line.strip().removeprefix("Error:").strip()
            for line in parser_output.text.splitlines()
            if line.strip().startswith("Error:")
        ]
        why = "; ".join(reasons) if reasons else str(failure)
        raise RobotLoadError(f"{urdf_path}: URDF does not load: {why}")
    return model


class _CapturedText:
    text = ""


@contextlib.contextmanager
def _captured_c_stderr():
    """Redirect file descriptor 2 to a temporary file for the block; the text is
    available on the yielded object afterwards."""
    captured = _CapturedText()
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile(mode="w+b") as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield captured
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            captured.text = sink.read().decode(errors="replace")
