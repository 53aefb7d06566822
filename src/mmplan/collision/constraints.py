"""Collision avoidance as general rows on the commanded acceleration ``q''``.

For each kept pair closer than the detection distance ``d_i``, the signed distance ``d``
is treated as one coordinate with the lower limit ``d_s`` (security distance) and a
deceleration budget ``a_d``. With ``d' = J_d q'`` and ``d'' = J_d q'' + c``
(:mod:`mmplan.collision.distances`), the bounds on ``d''`` of a step ``dt`` are the
mirror image of the joint position bounds (METHOD.md, "Joint bounds"; A. Del Prete,
IEEE RA-L 3(1), 2018)::

    position in one step:  d'' >= 2 (d_s - d - dt d') / dt^2
    viability (can still stop before d_s braking at a):
        d'' >= ( a dt - 2 d' - sqrt(a (a dt^2 + 4 dt d' + 8 (d - d_s))) ) / (2 dt)
        (radicand < 0: it cannot stop within the step, d'' >= -d' / dt)
    a    = max(a_d, d'^2 / (2 (d - d_s)))   (closing, d' < 0, and d > d_s; else a_d)
    lb_d = max(position, viability)

A pair closing faster than the budget ``a_d`` can stop, ``d'^2 > 2 a_d (d - d_s)`` (it
entered the detection distance too fast), is braked with the deceleration that stops
it exactly at ``d_s``, ``d'^2 / (2 (d - d_s))``, more than ``a_d`` but the least that
keeps it clear (held at ``a_d`` it would reach ``d_s`` still closing, and the one-step
bound would then ask tens of m/s^2 at once). Whether the joints can give it is the
bounded solve's to say: where no acceleration keeps every row with the box and the
Pfaffian rows, the rows are lowered to the strongest braking those allow
(:mod:`mmplan.limits.bounded_solve`), and the run records it.

(no ``|d''| <= a_d`` bound: far from ``d_s`` the pair may close as fast as the task asks),
giving one row per pair::

    J_d q'' >= lb_d - c.

**Drift.** ``c = d''`` at ``q'' = 0``: the time derivative of ``d' = J_d(q) q'`` along
``q(t) = q + t q'`` (``q'`` held). It contains the classical accelerations of the
witness points, ``n^T (a_B - a_A)``, the rate of the normal, ``n'^T (v_B - v_A)`` (as
large as ``J_d q''`` itself on a moving arm), and the sliding of the witness points on
the bodies. For most pairs all three come in closed form from the features the
witness points lie on (a vertex, edge or face of a box or hull, a sphere's centre, a
capsule's or cylinder's axis, a cap, a plane; :mod:`mmplan.collision.drift`), exact and
without another query. The others (a line or face against a face, parallel lines, a
cylinder's rim, where ``d`` is a minimum over a segment or polygon and has kinks) take
them as a central difference of ``d'`` over ``+- h`` (:data:`DRIFT_STEP`), exact to
O(h^2) wherever the pair's geometry is smooth: two extra distance queries per such row.

Where a differenced pair is not smooth (the witness points jump between two features of
a hull within ``+- h``: the one-sided differences disagree by more than
:data:`KINK_TOLERANCE`), ``d'`` jumps and its difference over ``2 h`` is no acceleration
at all (hundreds of m/s^2); there ``c`` is the secant over the step actually taken,
``c = 2 (d(q + dt q') - d - dt d') / dt^2``, the drift that puts ``d`` where it will be
at the step's end (one more query, for those pairs only).

**Look-ahead.** A row holds the features that are closest now. On hulls and boxes
another feature may take over within the step (a gripper's hull sliding along a wall,
two of its vertices nearly as close) and cross ``d_s`` before any row sees it. So each
pair is also queried at ``q + T q'`` (``T = AHEAD_STEPS dt``, ``q'' = 0``); where ``d``
there falls short of the row's own prediction ``d + T d' + T^2 c / 2`` by more than
:data:`AHEAD_TOLERANCE`, the pair gets a second row for the features found there: their
witness points fixed to their bodies and taken back to ``q``, the normal ``n_T`` fixed in
the world, ``d~ = n_T^T (p_B - p_A)`` with the same Jacobian formula and bound, and the
drift the secant that reaches that distance at ``q + T q'``,
``c~ = 2 (d(q + T q') - d~ - T d~') / T^2``. One more query per pair within the
detection distance, a row only where the features change.

**Contact patch.** A hull held at ``d_s`` by its row can turn about the witness vertex
and bring another vertex, a few micrometres farther, through ``d_s`` within one step
(the look-ahead at ``q'' = 0`` does not see it: that vertex is not moving yet). So a
pair within :data:`PATCH_NEAR` of ``d_s`` also gets rows for up to :data:`PATCH_ROWS`
vertices of each of its hulls within :data:`PATCH_MARGIN` of the witness's support plane
(and :data:`PATCH_SPACING` from the witness): the vertex and the other witness point
fixed to their bodies, the normal fixed, ``d_v = n^T (p_B - p_A) >= d``, the bound of
``d_v`` and the drift of the pair's own row (the vertex's centripetal acceleration
relative to the witness, ``|w|^2 |p_v - p_A|``, is left out: a few cm/s^2 on an arm).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..exceptions import CollisionError
from ..kernels import collision as collision_kernels
from ..model import RobotModel
from .distances import DistancePass, PairDistances
from .geometry import CollisionModel
from .pairs import PairSelection

#: Security distance ``d_s`` between a robot shape and an obstacle [m].
SECURITY_DISTANCE = 0.02

#: Security distance ``d_s`` between two of the robot's own shapes [m].
SELF_SECURITY_DISTANCE = 0.01

#: Pairs closer than this get a row [m].
DETECTION_DISTANCE = 0.15

#: Deceleration budget ``a_d`` of a distance [m/s^2].
DECELERATION = 1.0

#: Time step of the central difference that gives the drift ``c`` where it has no closed
#: form [s].
DRIFT_STEP = 1e-5

#: Largest disagreement of the forward and backward differences of ``d'`` [m/s^2] (plus
#: 10 % of ``|c|``) of a smooth pair (GJK's jitter on hulls is about 0.05 m/s^2).
KINK_TOLERANCE = 1.0


#: A pair whose distance at the step's end (at ``q'' = 0``) is below its row's prediction
#: by more than this [m] gets a look-ahead row (its closest features change in the step).
AHEAD_TOLERANCE = 1e-5

#: Hull vertices within this [m] of the witness's support plane get contact-patch rows
#: (module docstring, "Contact patch").
PATCH_MARGIN = 1e-3

#: ... if farther than this [m] from the witness point.
PATCH_SPACING = 1e-3

#: Only pairs within this [m] of their security distance get contact-patch rows.
PATCH_NEAR = 5e-3

#: At most this many contact-patch rows per hull of a pair.
PATCH_ROWS = 3

#: How many steps ahead (at ``q'' = 0``) the look-ahead rows look for a change of the
#: closest features.
AHEAD_STEPS = 3


def _moved(there: np.ndarray, here: np.ndarray, points: np.ndarray) -> np.ndarray:
    """World ``points`` (r, 3) fixed to bodies at the poses ``there`` (r, 4, 4), where
    they are with the bodies at ``here`` (r, 4, 4)."""
    local = np.einsum("rji,rj->ri", there[:, :3, :3], points - there[:, :3, 3])
    return np.einsum("rij,rj->ri", here[:, :3, :3], local) + here[:, :3, 3]


class CollisionRows(NamedTuple):
    """Rows ``G q'' >= lower`` of one step and what they came from.

    Attributes:
        G: Distance Jacobians, (r, nv) [m/rad or 1].
        lower: ``lb_d - c``, (r,) [m/s^2].
        distances: The pairs within the detection distance (r of them).
        drift: ``c``, (r,) [m/s^2].
        bound: ``lb_d``, (r,) [m/s^2].
        ahead: Pair indices of the contact-patch and look-ahead rows after the r pair
            rows, (e,) (G, lower, drift and bound have r + e rows).
    """

    G: np.ndarray
    lower: np.ndarray
    distances: PairDistances
    drift: np.ndarray
    bound: np.ndarray
    ahead: np.ndarray = np.zeros(0, dtype=int)


def distance_bounds(d, d_dot, dt, d_s, a_d) -> np.ndarray:
    """``lb_d`` of the module docstring, elementwise on arrays (r,) [m/s^2]."""
    if not dt > 0:
        raise CollisionError(f"collision rows need a positive step dt, got {dt}")
    d, d_dot = np.asarray(d, dtype=float), np.asarray(d_dot, dtype=float)
    gap = d - d_s
    one_step = 2.0 * (-gap - dt * d_dot) / (dt * dt)
    a = np.full(np.broadcast(d, d_dot).shape, float(a_d))
    fast = (d_dot < 0.0) & (gap > 0.0) & (d_dot * d_dot > 2.0 * a_d * gap)
    if np.any(fast):
        a = np.where(fast, d_dot * d_dot / (2.0 * np.where(fast, gap, 1.0)), a)
    disc = a * (a * dt * dt + 4.0 * dt * d_dot + 8.0 * gap)
    root = np.sqrt(np.maximum(disc, 0.0))
    viable = np.where(disc >= 0.0, (a * dt - 2.0 * d_dot - root) / (2.0 * dt), -d_dot / dt)
    return np.maximum(one_step, viable)


def braking(d, d_dot, d_s, a_d) -> np.ndarray:
    """The deceleration [m/s^2] :func:`distance_bounds` brakes a pair with: ``a_d``, or
    ``d'^2 / (2 (d - d_s))`` where the pair closes faster than ``a_d`` can stop."""
    d, d_dot = np.asarray(d, dtype=float), np.asarray(d_dot, dtype=float)
    gap = d - d_s
    fast = (d_dot < 0.0) & (gap > 0.0) & (d_dot * d_dot > 2.0 * a_d * gap)
    return np.where(fast, d_dot * d_dot / (2.0 * np.where(fast, gap, 1.0)), float(a_d))


class CollisionConstraints:
    """Per-step collision rows ``J_d q'' >= lb_d - c`` (module docstring).

    Args:
        robot: The robot.
        collision: Its collision model (obstacles included).
        selection: The pairs kept (:func:`mmplan.collision.pairs.select_pairs`).
        security_distance: ``d_s`` to obstacles [m].
        self_security_distance: ``d_s`` between the robot's own shapes [m].
        detection_distance: Pairs closer than this get a row [m].
        deceleration: ``a_d`` [m/s^2].
    """

    def __init__(
        self,
        robot: RobotModel,
        collision: CollisionModel,
        selection: PairSelection,
        security_distance: float = SECURITY_DISTANCE,
        self_security_distance: float = SELF_SECURITY_DISTANCE,
        detection_distance: float = DETECTION_DISTANCE,
        deceleration: float = DECELERATION,
    ):
        for name, value in (
            ("security_distance", security_distance),
            ("self_security_distance", self_security_distance),
            ("detection_distance", detection_distance),
            ("deceleration", deceleration),
        ):
            if not (np.isfinite(value) and value > 0):
                raise CollisionError(f"collision.{name} must be a positive number, got {value}")
        if detection_distance <= max(security_distance, self_security_distance):
            raise CollisionError(
                "collision.detection_distance must exceed the security distances, got "
                f"{detection_distance} <= {max(security_distance, self_security_distance)}"
            )
        self.robot = robot
        self.collision = collision
        self.selection = selection
        self.security_distance = float(security_distance)
        self.self_security_distance = float(self_security_distance)
        self.detection_distance = float(detection_distance)
        self.deceleration = float(deceleration)
        self.security = np.where(
            np.array(selection.self_pair, dtype=bool),
            float(self_security_distance),
            float(security_distance),
        )
        self.distance_pass = DistancePass(robot, collision, selection.pairs)

    @property
    def nv(self) -> int:
        return self.robot.nv

    def set_obstacle_pose(self, name: str, xyz, rpy=(0.0, 0.0, 0.0)) -> None:
        """Move obstacle ``name`` to the world pose ``xyz`` [m], ``rpy`` [rad] (a moving
        obstacle seen by a camera): the next :meth:`evaluate` sees it there."""
        self.distance_pass.move_obstacle(name, xyz, rpy)

    def pair_names(self, index: int) -> tuple[str, str]:
        """Link (or obstacle) names of pair ``index``."""
        a, b = self.selection.pairs[index]
        return self.collision.objects[a].link, self.collision.objects[b].link

    def distances(self, q: np.ndarray, jacobians: bool = False) -> PairDistances:
        """The pairs within the detection distance at ``q`` (nv,)."""
        return self.distance_pass.compute(q, self.detection_distance, jacobians=jacobians)

    def contacts(self, q: np.ndarray) -> list[tuple[str, str, float]]:
        """``(name_a, name_b, d)`` of every kept pair in contact (``d <= 0``) at ``q``."""
        found = self.distance_pass.compute(q, 1e-12)
        return [
            (*self.pair_names(int(k)), float(d))
            for k, d in zip(found.index, found.distance, strict=True)
        ]

    def check_initial_state(self, q: np.ndarray) -> None:
        """Raise CollisionError naming both links (or the obstacle and the link) of every
        pair in contact at the initial state ``q`` (nv,)."""
        touching = self.contacts(q)
        if touching:
            listed = "; ".join(f"{a} and {b} ({-d * 1e3:.1f} mm deep)" for a, b, d in touching)
            raise CollisionError(
                f"the initial state is in collision: {listed} (move the initial state, or "
                "disable the pair in the robot's SRDF or collision.ignore, with its reason)"
            )

    def evaluate(self, q: np.ndarray, q_dot: np.ndarray, dt: float) -> CollisionRows:
        """Rows of a step ``dt`` [s] from ``(q, q')`` (nv,) each: one per pair within the
        detection distance, then one per pair whose closest features change within the
        step (module docstring, "Look-ahead")."""
        dp = self.distance_pass
        found = self.distances(q, jacobians=True)
        if found.count == 0:
            empty = np.zeros(0)
            return CollisionRows(np.zeros((0, self.nv)), empty, found, empty, empty)
        G = dp.jacobians(found)
        d_dot = G @ q_dot
        moving = bool(q_dot.any())
        patch = self._patch(found)  # placements at q still
        if moving:
            c = self._drift(q, q_dot, found, d_dot, dt)  # placements at q, then moved
            # the pairs AHEAD_STEPS steps on at q'' = 0 (placements move there)
            end = dp.distance_values(q + AHEAD_STEPS * dt * q_dot, found.index)
        else:
            c = np.zeros(found.count)
        bound = self.bounds(found.distance, d_dot, dt, self.security[found.index])
        rows = CollisionRows(G, bound - c, found, c, bound)
        if patch is not None:
            rows = self._patch_rows(rows, patch, q_dot, dt)
        if not moving:
            return rows
        return self._look_ahead(rows, q, q_dot, dt, end, d_dot)

    def bounds(self, d, d_dot, dt: float, d_s) -> np.ndarray:
        """:func:`distance_bounds` (r,) with this constraint's deceleration, compiled."""
        if not dt > 0:
            raise CollisionError(f"collision rows need a positive step dt, got {dt}")
        out = np.empty(len(d))
        collision_kernels.distance_bounds(d, d_dot, float(dt), d_s, self.deceleration, out)
        return out

    def _patch(self, found: PairDistances):
        """``(row, index, point_a, point_b, d)`` of the contact-patch rows (module
        docstring, "Contact patch") of the pairs ``found`` (placements and Jacobians at
        their ``q``), or None. ``row`` (e,): the pair row each copies."""
        dp = self.distance_pass
        if not dp.vertices:
            return None
        out: list = []
        close = found.distance - self.security[found.index] < PATCH_NEAR
        if not close.any():
            return None
        for i, k in enumerate(found.index):
            if not close[i]:
                continue
            a, b = dp.pairs[k]
            n = found.normal[i]
            for shape, side in ((a, 1.0), (b, -1.0)):
                points = dp.hull_points(shape)
                if points is None:
                    continue
                witness = found.point_a[i] if side > 0 else found.point_b[i]
                height = side * (points - witness) @ n  # 0 at the witness, <= 0 elsewhere
                near = np.flatnonzero(
                    (height > -PATCH_MARGIN)
                    & (np.linalg.norm(points - witness, axis=1) > PATCH_SPACING)
                )
                for j in near[np.argsort(-height[near])][:PATCH_ROWS]:
                    pa = points[j] if side > 0 else found.point_a[i]
                    pb = found.point_b[i] if side > 0 else points[j]
                    out.append((i, k, pa, pb, float(n @ (pb - pa))))
        if not out:
            return None
        row, index, pa, pb, d = zip(*out, strict=True)
        J = np.array(dp.data.J)
        normal = found.normal[list(row)]
        G = dp.point_jacobians(np.array(index), np.array(pa), np.array(pb), normal, J)
        return np.array(row), np.array(index), G, np.array(d)

    def _patch_rows(self, rows: CollisionRows, patch, q_dot: np.ndarray, dt: float):
        """``rows`` plus the contact-patch rows ``patch`` (:meth:`_patch`), each with the
        drift of the pair row it copies."""
        row, index, G, d = patch
        c = rows.drift[row]
        bound = self.bounds(d, G @ q_dot, dt, self.security[index])
        return CollisionRows(
            np.vstack([rows.G, G]),
            np.concatenate((rows.lower, bound - c)),
            rows.distances,
            np.concatenate((rows.drift, c)),
            np.concatenate((rows.bound, bound)),
            np.concatenate((rows.ahead, index)).astype(int),
        )

    def _look_ahead(
        self,
        rows: CollisionRows,
        q: np.ndarray,
        q_dot: np.ndarray,
        dt: float,
        end: np.ndarray,
        d_dot: np.ndarray,
    ) -> CollisionRows:
        """``rows`` plus a row for each pair whose distance ``end`` (r,) at ``q + T q'``
        (``T = AHEAD_STEPS dt``; :meth:`DistancePass.distance_values`) falls short of its
        row's prediction by more than :data:`AHEAD_TOLERANCE`: the end's witness points
        fixed to their bodies and its normal fixed in the world, taken back to ``q``
        (``d_dot``: the pair rows' ``d'`` (r,); the shape poses at both and the joint
        Jacobians at ``q``, only where some pair has such a row).

        The witness points are the end query's, read from its results (no pair is
        queried in between): a second query there after the drift's does not always
        return the same (coal's queries of a pair are not independent of its earlier
        ones: measured, other witness points where faces face each other, distances
        within GJK's tolerance, in 26 of 1203 steps of ur5_pose_eq13)."""
        found, dp = rows.distances, self.distance_pass
        T = AHEAD_STEPS * dt
        r = found.count
        predicted = found.distance + T * d_dot + 0.5 * T * T * rows.drift[:r]
        jump = end < predicted - AHEAD_TOLERANCE
        if not jump.any():
            return rows
        index = found.index[jump]
        ahead = dp.stored(index)  # the end query's witness points (no query since)
        a, b = dp.pairs[index, 0], dp.pairs[index, 1]
        dp.placements(q + AHEAD_STEPS * dt * q_dot)  # placements only: no coal query
        there_a, there_b = dp.shape_poses(a), dp.shape_poses(b)
        dp.placements(q, jacobians=True)
        point_a = _moved(there_a, dp.shape_poses(a), ahead.point_a)
        point_b = _moved(there_b, dp.shape_poses(b), ahead.point_b)
        normal = ahead.normal
        d = np.einsum("ij,ij->i", normal, point_b - point_a)
        G = dp.point_jacobians(index, point_a, point_b, normal)
        d_dot = G @ q_dot
        # the feature's d at q + T q' is the end's distance: its drift is the secant
        c = 2.0 * (end[jump] - d - T * d_dot) / (T * T)
        bound = self.bounds(d, d_dot, dt, self.security[index])
        return CollisionRows(
            np.vstack([rows.G, G]),
            np.concatenate((rows.lower, bound - c)),
            found,
            np.concatenate((rows.drift, c)),
            np.concatenate((rows.bound, bound)),
            np.concatenate((rows.ahead, index)).astype(int),
        )

    def rows(self, q: np.ndarray, q_dot: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """``(G, lower)``: ``G q'' >= lower``, shapes (r, nv) and (r,), r = pairs within the
        detection distance (0 rows when none is)."""
        out = self.evaluate(q, q_dot, dt)
        return out.G, out.lower

    def drift(
        self,
        q: np.ndarray,
        q_dot: np.ndarray,
        found: PairDistances,
        d_dot: np.ndarray | None = None,
        dt: float | None = None,
    ) -> np.ndarray:
        """``c`` (r,) [m/s^2] of the pairs ``found`` at ``(q, q')``: in closed form from
        their witness features (:mod:`mmplan.collision.drift`), else a central difference
        of ``d' = J_d q'`` along ``q + t q'``; with ``d_dot = J_d q'`` (r,) and the step
        ``dt`` [s], the secant over the step where a differenced pair is not smooth
        (module docstring). May leave the pass's placements elsewhere."""
        if not q_dot.any():
            return np.zeros(found.count)
        if not self.distance_pass.at(q):
            self.distance_pass.placements(q, jacobians=True)
        return self._drift(q, q_dot, found, d_dot, dt)

    def _drift(self, q, q_dot, found, d_dot, dt) -> np.ndarray:
        """:meth:`drift` of a moving ``q'``, the placements at ``q`` (with Jacobians)."""
        dp = self.distance_pass
        c, closed = dp.closed_drift(found, q_dot)
        if closed == found.count:
            return c
        rest = np.flatnonzero(np.isnan(c))
        index = found.index[rest]
        h = DRIFT_STEP
        step = h * q_dot
        joints = dp.pair_joints(index)
        rates = []
        for there in (q + step, q - step):
            dp.placements(there, jacobians=True)
            rates.append(dp.rates(index, q_dot, joints))
        if d_dot is None or dt is None:
            c[rest] = (rates[0] - rates[1]) / (2.0 * h)
            return c
        part, kink = np.empty(rest.size), np.empty(rest.size, dtype=bool)
        rate = np.ascontiguousarray(d_dot[rest])
        if collision_kernels.central_drift(rates[0], rates[1], rate, h, KINK_TOLERANCE, part, kink):
            pairs = index[kink]
            at_end = self.distance_pass.compute(q + dt * q_dot, np.inf, pairs).distance
            distance = found.distance[rest][kink]
            part[kink] = 2.0 * (at_end - distance - dt * rate[kink]) / (dt * dt)
        c[rest] = part
        return c
