"""Signed distances of the kept pairs near each other, their witness points and normals,
and the distance Jacobians.

For a pair (A, B) = coal's (o1, o2): ``d`` is the signed distance [m] (negative in
penetration), ``p_A``, ``p_B`` the witness points and ``n`` the unit normal from A to B
(coal's ``normal``, valid in penetration too: ``p_B - p_A = d n``). The distance
Jacobian (1, nv) at the witness points is::

    J_d = n^T (J_B(p_B) - J_A(p_A))

where ``J_X(p)`` (3, nv) maps ``q'`` to the velocity of the point ``p`` fixed to the body
of joint ``j`` that moves X. From the WORLD joint Jacobian ``[J_v; J_w]`` (the twist at
the world origin), ``n^T J_X(p) = n^T J_v + (p x n)^T J_w``
(obstacles: joint 0, a zero row). Then ``d' = J_d q'`` for mmplan's coordinates (nv,).

**Prefilter.** Each shape has a bounding sphere (centre fixed to its joint at its AABB's
centre, radius that of the farthest hull vertex, cylinder rim or capsule cap, else half
the AABB's diagonal; both computed once when the model is built); a pair whose spheres
are farther apart than the detection distance is not given to coal (for a plane: the
sphere's height above it). Per step this is one compiled pass
(:mod:`mmplan.kernels.collision`): the joints' world poses by forward kinematics of the
chain (one-coordinate joints; another joint type takes the poses from Pinocchio
instead), the sphere centres, the gaps. A sphere contains its shape, so the pairs it
drops are farther than the detection distance and coal would have dropped them too: the
rows are the same with or without it.
"""

from __future__ import annotations

from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from ..exceptions import CollisionError, did_you_mean
from ..kernels import collision as collision_kernels
from ..kernels import drift as drift_kernels
from ..kernels import limits as limit_kernels
from ..model import RobotModel
from .drift import shape_table
from .geometry import CollisionModel, hull_vertices

#: GJK's tolerance [m] in every distance query (coal's default is 1e-6). Convex hulls go
#: through GJK/EPA; at 1e-6 their distances jitter enough that the drift and any finite
#: difference of them is off by metres per second squared (measured on the UR5's hulls:
#: 90th percentile of the d'' error 5.8 m/s^2 at 1e-6, 0.055 at 1e-10, for about 10 % more
#: time per query).
GJK_TOLERANCE = 1e-10


@dataclass(frozen=True)
class PairDistances:
    """Distances of the pairs a pass kept (``r`` of them).

    Attributes:
        index: Pair index in the selection, (r,).
        distance: Signed distance ``d`` [m], (r,).
        point_a, point_b: Witness points in the world, (r, 3) [m].
        normal: Unit normal from A to B, (r, 3).
    """

    index: np.ndarray
    distance: np.ndarray
    point_a: np.ndarray
    point_b: np.ndarray
    normal: np.ndarray

    @property
    def count(self) -> int:
        return int(self.index.size)


class DistancePass:
    """Distances of the selected pairs at a configuration, with their own Pinocchio
    ``Data`` and ``GeometryData`` (the robot's ``data`` is not touched).

    Args:
        robot: The robot.
        collision: Its collision model (with obstacles added).
        pairs: ``(a, b)`` shape indices (:class:`mmplan.collision.pairs.PairSelection`).
    """

    def __init__(self, robot: RobotModel, collision: CollisionModel, pairs):
        self.robot = robot
        self.model = robot.model
        self.data = robot.model.createData()
        gm = collision.geometry_model.copy()
        gm.removeAllCollisionPairs()
        for a, b in pairs:
            gm.addCollisionPair(pin.CollisionPair(int(a), int(b)))
        self.geometry_model = gm
        self.geometry_data = pin.GeometryData(gm)
        for request in self.geometry_data.distanceRequests:
            request.enable_signed_distance = True
            request.gjk_tolerance = GJK_TOLERANCE
        objects = collision.objects
        self._obstacles = {o.name: i for i, o in enumerate(objects) if o.obstacle}
        self.pairs = np.array(pairs, dtype=int).reshape(-1, 2)
        self.joint = np.array([o.joint for o in objects], dtype=int)
        self.center = np.array([o.center for o in objects], dtype=float).reshape(-1, 3)
        self.radius = np.array([o.radius for o in objects], dtype=float)
        shapes = collision.geometry_model.geometryObjects
        plane = [i for i, g in enumerate(shapes) if isinstance(g.geometry, coal.Halfspace)]
        self._plane = np.zeros(len(objects), dtype=bool)
        self._plane[plane] = True
        # half-space n^T x <= offset of each plane (placement on joint 0: world)
        self._plane_normal = np.zeros((len(objects), 3))
        self._plane_offset = np.zeros(len(objects))
        for i in plane:
            geom = collision.geometry_model.geometryObjects[i]
            M = geom.placement
            n = M.rotation @ np.asarray(geom.geometry.n, dtype=float)
            self._plane_normal[i] = n
            self._plane_offset[i] = float(geom.geometry.d) + float(n @ M.translation)
        # vertices of the convex hulls (coal.Convex) in their shapes' frames, (nv_i, 3)
        self.vertices = {
            i: hull_vertices(geom.geometry)
            for i, geom in enumerate(gm.geometryObjects)
            if isinstance(geom.geometry, coal.Convex)
        }
        self._joints_used, self._joint_slot = np.unique(self.joint, return_inverse=True)
        self._chain = _chain(robot.model)  # None: the poses come from Pinocchio
        nj, npairs = robot.model.njoints, len(self.pairs)
        self._R = np.zeros((nj, 3, 3))
        self._R[:] = np.eye(3)
        self._p = np.zeros((nj, 3))
        self._scratch = np.zeros((3, 3))
        self._world = np.zeros((len(objects), 3))
        self._gap = np.zeros(npairs)
        self._candidates = np.zeros(npairs, dtype=np.int64)
        self._pair_a = np.ascontiguousarray(self.pairs[:, 0], dtype=np.int64)
        self._pair_b = np.ascontiguousarray(self.pairs[:, 1], dtype=np.int64)
        self._joint_a, self._joint_b = self.joint[self._pair_a], self.joint[self._pair_b]
        self._rows = np.zeros((npairs, robot.model.nv))
        self._q: np.ndarray | None = None  # the coordinates of the current placements
        self._with_jacobians = False  # whether data.J is at self._q
        self._frames_q: np.ndarray | None = None  # the coordinates of _R, _p
        # the closed-form drift (:mod:`mmplan.collision.drift`)
        self.shapes = shape_table(gm.geometryObjects)
        self._joints = np.array(
            [(robot.model.parents[j], max(robot.model.joints[j].idx_v, 0)) for j in range(nj)],
            dtype=np.int64,
        ).reshape(nj, 2)  # parent and coordinate of each joint
        self._pairs64 = np.ascontiguousarray(self.pairs, dtype=np.int64)
        self._motion = np.zeros((2, nj, 6))
        self._drift_scratch = np.zeros((14, 3))
        self._verified = False  # the chain's poses checked against Pinocchio's once
        # _support[j, k]: coordinate k moves joint j (joint 0, the world: none)
        self._support = np.zeros((robot.model.njoints, robot.model.nv))
        for j in range(1, robot.model.njoints):
            for i in robot.model.supports[j]:
                joint = robot.model.joints[i]
                if i > 0 and joint.nv > 0:
                    self._support[j, joint.idx_v : joint.idx_v + joint.nv] = 1.0

    def move_obstacle(self, name: str, xyz, rpy=(0.0, 0.0, 0.0)) -> None:
        """Place obstacle ``name`` at the world pose ``xyz`` [m], ``rpy`` [rad] (its
        shape and bounding sphere); a plane cannot be moved."""
        i = self._obstacles.get(name)
        if i is None:
            raise CollisionError(
                f"unknown obstacle '{name}'{did_you_mean(name, self._obstacles)}; "
                f"obstacles: {', '.join(self._obstacles) or 'none'}"
            )
        if self._plane[i]:
            raise CollisionError(f"obstacle '{name}' is a plane, which cannot be moved")
        xyz, rpy = np.asarray(xyz, dtype=float), np.asarray(rpy, dtype=float)
        if xyz.shape != (3,) or rpy.shape != (3,) or not np.isfinite([*xyz, *rpy]).all():
            raise CollisionError(f"obstacle '{name}': xyz and rpy must be 3 finite numbers each")
        placement = pin.SE3(pin.rpy.rpyToMatrix(*rpy), xyz)
        geom = self.geometry_model.geometryObjects[i]
        geom.placement = placement
        self.shapes.place(i, placement.rotation, placement.translation)
        self.center[i] = placement.act(np.asarray(geom.geometry.aabb_center, dtype=float))

    # ----------------------------------------------------------------- per step
    def placements(self, q: np.ndarray, jacobians: bool = False) -> None:
        """Forward kinematics at mmplan coordinates ``q`` (nv,) and shape placements; with
        ``jacobians`` also the joint Jacobians (one pass) for :meth:`jacobians`."""
        self._q, self._with_jacobians = q, jacobians
        q_pin = self.robot.to_pinocchio(q)
        if jacobians:
            pin.computeJointJacobians(self.model, self.data, q_pin)
        else:
            pin.forwardKinematics(self.model, self.data, q_pin)
        pin.updateGeometryPlacements(self.model, self.data, self.geometry_model, self.geometry_data)

    def sphere_gaps(self) -> np.ndarray:
        """Bounding-sphere lower bound of each pair's distance [m], (npairs,), after
        :meth:`placements`."""
        self._prefilter(np.inf)
        return self._gap.copy()

    def _prefilter(self, detection: float) -> np.ndarray:
        """Pairs whose bounding-sphere gap (:meth:`sphere_gaps`, into ``self._gap``) is
        below ``detection`` [m], in order, after :meth:`placements`."""
        R, p = self._joint_frames()
        count = collision_kernels.sphere_candidates(
            R,
            p,
            self.joint,
            self.center,
            self.radius,
            self._pair_a,
            self._pair_b,
            self._plane,
            self._plane_normal,
            self._plane_offset,
            float(detection),
            self._world,
            self._gap,
            self._candidates,
        )
        return self._candidates[:count]

    def _joint_frames(self) -> tuple[np.ndarray, np.ndarray]:
        """World rotations (njoints, 3, 3) and positions (njoints, 3) of every joint at
        the current placements: compiled forward kinematics of the chain, or Pinocchio's
        where the chain has another joint type (or, checked once, disagrees with it)."""
        self._frames_q = self._q
        if self._chain is not None:
            collision_kernels.joint_frames(self._q, *self._chain, self._R, self._p, self._scratch)
            if self._verified:
                return self._R, self._p
            self._verified = True
            for j in range(1, self.model.njoints):
                M = self.data.oMi[j]
                if not (
                    np.allclose(self._R[j], M.rotation, rtol=0.0, atol=1e-9)
                    and np.allclose(self._p[j], M.translation, rtol=0.0, atol=1e-9)
                ):
                    self._chain = None
                    break
            else:
                return self._R, self._p
        for j in range(1, self.model.njoints):
            M = self.data.oMi[j]
            self._R[j], self._p[j] = M.rotation, M.translation
        return self._R, self._p

    def compute(
        self, q: np.ndarray, detection: float, candidates=None, jacobians: bool = False
    ) -> PairDistances:
        """Distances of the pairs closer than ``detection`` [m] at ``q`` (nv,).
        ``candidates``: pair indices to query (skipping the prefilter); ``jacobians``:
        also prepare :meth:`jacobians`."""
        self.placements(q, jacobians)
        if candidates is None:
            candidates = self._prefilter(detection)
        return self.query(candidates, detection)

    def query(self, candidates: np.ndarray, detection: float = np.inf) -> PairDistances:
        """coal distances of pairs ``candidates`` at the current placements, keeping those
        below ``detection``."""
        index, dist, point_a, point_b, normal = self._query_lists(candidates, detection)
        if not index:
            return PairDistances(_NO_INDEX, _NO_VALUE, _NO_POINT, _NO_POINT, _NO_POINT)
        return PairDistances(
            np.array(index, dtype=int),
            np.array(dist),
            np.array(point_a),
            np.array(point_b),
            np.array(normal),
        )

    def distance_values(self, q: np.ndarray, index: np.ndarray) -> np.ndarray:
        """Signed distances [m] (r,) of pairs ``index`` (r,) at ``q`` (nv,): queried, their
        witness points and normals left in the pass's results for :meth:`stored`."""
        self.placements(q)
        gm, gd, distance = self.geometry_model, self.geometry_data, pin.computeDistance
        return np.array([distance(gm, gd, k).min_distance for k in index.tolist()])

    def stored(self, index: np.ndarray) -> PairDistances:
        """What the latest query of each pair ``index`` (r,) found (coal's results as
        they are, no new query)."""
        results = self.geometry_data.distanceResults
        found = [results[k] for k in index.tolist()]
        return PairDistances(
            np.asarray(index, dtype=int),
            np.array([res.min_distance for res in found]),
            np.array([res.getNearestPoint1() for res in found]).reshape(-1, 3),
            np.array([res.getNearestPoint2() for res in found]).reshape(-1, 3),
            np.array([res.normal for res in found]).reshape(-1, 3),
        )

    def _query_lists(self, candidates, detection: float) -> tuple[list, ...]:
        """:meth:`query` as lists ``(index, distance, point_a, point_b, normal)`` (one
        array of each per pair: one conversion per field afterwards, not one write per
        pair and field)."""
        gm, gd, distance = self.geometry_model, self.geometry_data, pin.computeDistance
        index: list = []
        dist: list = []
        pa: list = []
        pb: list = []
        nrm: list = []
        for k in candidates.tolist() if isinstance(candidates, np.ndarray) else candidates:
            res = distance(gm, gd, k)  # the pair's result in geometry_data
            d = res.min_distance
            if d < detection:
                index.append(k)
                dist.append(d)
                pa.append(res.getNearestPoint1())
                pb.append(res.getNearestPoint2())
                nrm.append(res.normal)
        return index, dist, pa, pb, nrm

    def rates(self, index: np.ndarray, q_dot: np.ndarray, joints=None) -> np.ndarray:
        """``d' = J_d q'`` (r,) of pairs ``index`` (r,) at the current placements (made
        with ``jacobians=True``): ``self.jacobians(self.query(index)) @ q_dot``, the same
        numbers, without the copies. ``joints``: ``(joint_a, joint_b)`` of the pairs
        (:meth:`pair_joints`), when the caller has them."""
        _, _, pa, pb, nrm = self._query_lists(index, np.inf)
        out = self._rows[: len(pa)]
        joint_a, joint_b = self.pair_joints(index) if joints is None else joints
        limit_kernels.distance_jacobians(
            np.ascontiguousarray(self.data.J),
            self._support,
            joint_a,
            joint_b,
            np.array(pa),
            np.array(pb),
            np.array(nrm),
            out,
        )
        return out @ q_dot

    def pair_joints(self, index: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The joints (r,) each that move shapes A and B of pairs ``index`` (r,)."""
        return self._joint_a[index], self._joint_b[index]

    def at(self, q: np.ndarray) -> bool:
        """Whether the current placements and joint Jacobians are those of ``q`` (the
        same array, from :meth:`placements` with ``jacobians=True``)."""
        return self._q is q and self._with_jacobians

    def closed_drift(self, found: PairDistances, q_dot: np.ndarray) -> tuple[np.ndarray, int]:
        """``(c, count)``: the closed-form drift [m/s^2] (r,) of the pairs ``found`` at
        ``q'`` (nv,) (:mod:`mmplan.collision.drift`), NaN where it does not apply, and
        how many it applies to, after :meth:`placements` with ``jacobians=True`` at
        their ``q``."""
        if self._frames_q is not self._q:
            self._joint_frames()
        c = np.empty(found.count)
        shapes = self.shapes
        count = drift_kernels.analytic_drift(
            q_dot,
            self.data.J,
            self._joints,
            found.index,
            self._pairs64,
            found.distance,
            found.point_a,
            found.point_b,
            found.normal,
            shapes.ints,
            shapes.floats,
            shapes.verts,
            self._R,
            self._p,
            self._motion,
            self._drift_scratch,
            c,
        )
        return c, int(count)

    def jacobians(self, found: PairDistances) -> np.ndarray:
        """Distance Jacobians ``J_d`` (r, nv) of the pairs ``found`` (module docstring),
        after :meth:`placements` with ``jacobians=True`` at their configuration."""
        return self.point_jacobians(found.index, found.point_a, found.point_b, found.normal)

    def point_jacobians(self, index, point_a, point_b, normal, J=None) -> np.ndarray:
        """``n^T (J_B(p_B) - J_A(p_A))`` (r, nv) of pairs ``index`` (r,) for world points
        ``point_a, point_b`` fixed to their shapes' bodies and normals ``normal`` (r, 3),
        from the joint Jacobians ``J`` (6, nv) of :meth:`placements` (None: the current
        ones)."""
        index = np.asarray(index, dtype=int)
        out = np.empty((index.size, self.model.nv))
        if index.size == 0:
            return out
        J = np.asarray(self.data.J) if J is None else J  # (6, nv) WORLD, column k: its joint
        limit_kernels.distance_jacobians(
            np.ascontiguousarray(J),  # one layout, one compiled version: the same bits
            self._support,
            self._joint_a[index],
            self._joint_b[index],
            np.ascontiguousarray(point_a, dtype=float),
            np.ascontiguousarray(point_b, dtype=float),
            np.ascontiguousarray(normal, dtype=float),
            out,
        )
        return out

    def hull_points(self, shape: int) -> np.ndarray | None:
        """World positions (n, 3) of the hull vertices of shape ``shape`` after
        :meth:`placements` (None: not a hull)."""
        local = self.vertices.get(int(shape))
        if local is None:
            return None
        M = self.geometry_data.oMg[int(shape)]
        return local @ np.asarray(M.rotation).T + np.asarray(M.translation)

    def joint_poses(self) -> np.ndarray:
        """World poses (4, 4) of the joints the shapes hang on, one per shape (nshapes,
        4, 4), after :meth:`placements`."""
        oMi = self.data.oMi
        poses = np.array([oMi[int(j)].homogeneous for j in self._joints_used])
        return poses[self._joint_slot]

    def shape_poses(self, shapes: np.ndarray) -> np.ndarray:
        """``joint_poses()[shapes]`` (r, 4, 4), reading only those joints' poses."""
        oMi = self.data.oMi
        return np.array([oMi[j].homogeneous for j in self.joint[shapes].tolist()]).reshape(-1, 4, 4)


#: The empty arrays of a pass that kept no pair (read only).
_NO_INDEX = np.zeros(0, dtype=int)
_NO_VALUE = np.zeros(0)
_NO_POINT = np.zeros((0, 3))
for _empty in (_NO_INDEX, _NO_VALUE, _NO_POINT):
    _empty.flags.writeable = False


def _chain(model: pin.Model):
    """The arguments of :func:`mmplan.kernels.collision.joint_frames` for ``model``:
    ``(parent, kind, axis, index, R0, p0)``; None when a joint is not a one-coordinate
    rotation or translation about a fixed axis of its frame (then Pinocchio gives the
    poses). Each joint's axis is its motion subspace, read from the WORLD joint Jacobian
    at the neutral configuration."""
    data = model.createData()
    pin.computeJointJacobians(model, data, pin.neutral(model))
    J = np.asarray(data.J)
    nj = model.njoints
    parent = np.zeros(nj, dtype=np.int64)
    kind = np.zeros(nj, dtype=np.int64)
    index = np.zeros(nj, dtype=np.int64)
    axis = np.zeros((nj, 3))
    R0 = np.zeros((nj, 3, 3))
    R0[:] = np.eye(3)
    p0 = np.zeros((nj, 3))
    for j in range(1, nj):
        joint = model.joints[j]
        if joint.nv != 1:
            return None
        M = data.oMi[j]
        column = J[:, joint.idx_v]
        w = M.rotation.T @ column[3:]
        v = M.rotation.T @ (column[:3] - np.cross(M.translation, column[3:]))
        if np.linalg.norm(v) < 1e-12 and abs(np.linalg.norm(w) - 1.0) < 1e-12:
            kind[j], axis[j] = collision_kernels.REVOLUTE, w
        elif np.linalg.norm(w) < 1e-12 and abs(np.linalg.norm(v) - 1.0) < 1e-12:
            kind[j], axis[j] = collision_kernels.PRISMATIC, v
        else:
            return None
        parent[j], index[j] = model.parents[j], joint.idx_v
        placement = model.jointPlacements[j]
        R0[j], p0[j] = placement.rotation, placement.translation
    return parent, kind, axis, index, R0, p0
