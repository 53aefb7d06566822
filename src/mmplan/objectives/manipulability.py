"""Arm-only Yoshikawa manipulability ``v(q) = sqrt(det(Jr Jr^T))`` and its analytic gradient."""

from __future__ import annotations

import numpy as np

from ..exceptions import MmplanError
from ..kernels import objectives as objective_kernels
from ..model import RobotModel


class Manipulability:
    """Manipulability of the arm for the task frame, with its gradient from the kinematic
    Hessian (METHOD.md, Eq. (20) term ``grad_q v``).

    ``Jr`` is the task rows (``manipulability_rows`` of ``[J_v; J_w]``) of the frame's
    geometric Jacobian, restricted to the arm columns and expressed in the platform frame
    (the frame of the last platform joint that moves the task frame). It depends on the
    arm coordinates only, so ``grad_q v`` is non-zero only in arm coordinates, for any
    choice of rows. For row sets closed under the platform's rotation about z ((x, y),
    (x, y, z), the full pose) it equals the world-aligned value.

    Gradient: with ``M = Jr Jr^T`` and ``K = M^-1 Jr``,
    ``dv/dq_i = v * sum(K * dJr/dq_i)``. For joints ``i, j`` on the frame's serial chain,
    with axes ``w`` and point velocities ``v`` (columns of the geometric Jacobian),
    ``d[v_j; w_j]/dq_i = [w_lo x v_hi; (i < j) w_i x w_j]``, ``lo/hi = min/max(i, j)`` in
    chain order (Haviland & Corke, "Manipulator differential kinematics", 2023).

    Args:
        model: Robot model.
        frame_id: Task frame.
        rows: Rows of ``[J_v; J_w]`` taken, shape (m,).
        arm_indices: Arm coordinate indices ``q_r``, shape (r,).
        platform_indices: Platform coordinate indices ``q_p``; the platform frame is that
            of the deepest of them moving the task frame. Default: every non-arm
            coordinate. Raises MmplanError if a coordinate moving the task frame is in
            neither set.
    """

    def __init__(
        self,
        model: RobotModel,
        frame_id: int,
        rows: np.ndarray,
        arm_indices: np.ndarray,
        platform_indices: np.ndarray | None = None,
    ):
        self.nv = model.nv
        self.frame_id = frame_id
        self.rows = np.asarray(rows, dtype=int)
        self.arm_indices = np.sort(np.asarray(arm_indices, dtype=int))
        support_list = model.frame_support(frame_id).tolist()
        support = set(support_list)
        arm = set(self.arm_indices.tolist())
        if platform_indices is None:
            platform = set(range(model.nv)) - arm
        else:
            platform = set(np.asarray(platform_indices, dtype=int).tolist())
        loose = [model.coordinate_names[i] for i in support_list if i not in arm | platform]
        if loose:
            raise MmplanError(
                f"joints {loose} move frame '{model.model.frames[frame_id].name}' but are "
                "neither platform nor arm coordinates: add them to arm_joints"
            )
        platform_support = [i for i in support_list if i in platform]
        #: Pinocchio joint whose frame is the platform frame (0 = world: no platform joint).
        joint_of_coordinate = {
            model.model.joints[j].idx_v: j
            for j in range(1, model.model.njoints)
            if model.model.joints[j].nv > 0
        }
        self.base_joint = joint_of_coordinate[max(platform_support)] if platform_support else 0
        self._data = model.data
        self._base_rotation = _live_rotation_view(model, self.base_joint)
        # Arm joints that move the frame, in chain order (Pinocchio orders ancestors first).
        self.chain = np.array(sorted(i for i in self.arm_indices if i in support), dtype=int)
        n = self.chain.size
        i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")  # i: derivative, j: column
        self._lo = np.minimum(i, j).ravel()
        self._hi = np.maximum(i, j).ravel()
        self._i = i.ravel()
        self._j = j.ravel()
        self._upper = (i < j).ravel()
        self._chain_in_arm = np.searchsorted(self.arm_indices, self.chain)
        self._linear_rows = self.rows[self.rows < 3]
        self._angular_rows = self.rows[self.rows >= 3] - 3
        self._row_is_linear = self.rows < 3
        self._chain_coordinates = self.chain.astype(np.int64)
        self._chain_in_arm = self._chain_in_arm.astype(np.int64)
        self._arm64 = self.arm_indices.astype(np.int64)
        self._rows64 = self.rows.astype(np.int64)
        self._no_gradient = np.zeros(self.nv)

    @classmethod
    def of(
        cls,
        model: RobotModel,
        frame_id: int,
        rows: np.ndarray,
        arm_indices: np.ndarray,
        platform_indices: np.ndarray | None = None,
    ) -> Manipulability:
        """The manipulability of these arguments (those of the class), made once per
        model (:meth:`RobotModel.shared <mmplan.model.RobotModel.shared>`: it holds no
        state between calls, and its setup checks Pinocchio's views with two kinematics
        updates), so that every generator of the same frame, rows and coordinates on
        ``model`` shares one."""
        key = (
            cls,
            int(frame_id),
            tuple(np.asarray(rows, dtype=int).tolist()),
            tuple(np.sort(np.asarray(arm_indices, dtype=int)).tolist()),
            None if platform_indices is None else tuple(np.asarray(platform_indices).tolist()),
        )
        return model.shared(key, lambda: cls(model, frame_id, rows, arm_indices, platform_indices))

    def _rotation(self) -> np.ndarray:
        """World rotation of the platform frame after the last ``model.update``."""
        if self._base_rotation is not None:
            return self._base_rotation
        return self._data.oMi[self.base_joint].rotation

    def platform_frame_jacobian(self, jacobian: np.ndarray) -> np.ndarray:
        """Arm columns of a world-aligned (6, nv) geometric Jacobian, rotated into the
        platform frame (read from the model data of the last ``update``), (6, r)."""
        R = self._data.oMi[self.base_joint].rotation
        J = jacobian[:, self.arm_indices]
        return np.vstack([R.T @ J[:3], R.T @ J[3:]])

    def arm_jacobian(self, jacobian: np.ndarray) -> np.ndarray:
        """``Jr``: task rows of the arm Jacobian in the platform frame, (m, r)."""
        return self.platform_frame_jacobian(jacobian)[self.rows]

    def value(self, jacobian: np.ndarray) -> float:
        """``v = sqrt(det(Jr Jr^T))`` from the frame's world-aligned (6, nv) Jacobian
        after ``model.update``."""
        return self._compute(jacobian, self._no_gradient, with_gradient=False)

    def signed_volume(self, jacobian: np.ndarray) -> float | None:
        """``det Jr_c``, ``Jr_c`` the chain columns of ``Jr`` (m, m), when the arm chain has
        exactly as many joints as the task has rows; None otherwise.

        Then ``v = |det Jr_c|``, and ``grad v = sign(det Jr_c) grad det Jr_c`` jumps where
        ``det Jr_c`` changes sign (the arm passing through a singularity, e.g. the paper's
        ``q_2 = 0``): Eq. (20)'s right-hand side is discontinuous there. With more chain
        joints than rows, ``v = sqrt(det(Jr Jr^T))`` is smooth wherever it is positive and
        generically never crosses 0, so there is no such surface."""
        if self.chain.size != self.rows.size:
            return None
        Jc = self.platform_frame_jacobian(jacobian)[np.ix_(self.rows, self._chain_in_arm)]
        return float(np.linalg.det(Jc))

    def jacobian_derivative(self, jacobian: np.ndarray) -> np.ndarray:
        """``dJr/dq_i`` (platform frame, task rows) over the arm chain, shape
        (n_chain, m, n_chain): ``out[i, :, j] = d Jr[:, chain[j]] / d q_chain[i]``."""
        J = self.platform_frame_jacobian(jacobian)[:, self._chain_in_arm]
        W = J[3:]  # (3, n) joint axes
        V = J[:3]  # (3, n) point velocities
        n = self.chain.size
        lin = np.cross(W[:, self._lo].T, V[:, self._hi].T)  # (n*n, 3)
        ang = np.cross(W[:, self._i].T, W[:, self._j].T) * self._upper[:, None]
        full = np.concatenate([lin, ang], axis=1)  # (n*n, 6), row = (i, j)
        return full[:, self.rows].reshape(n, n, -1).transpose(0, 2, 1)

    def gradient(self, jacobian: np.ndarray) -> tuple[float, np.ndarray]:
        """``(v, grad_q v)``, the gradient of shape (nv,), zero outside the arm chain.

        With ``K = M^-1 Jr`` lifted to the six rows of ``[J_v; J_w]`` (``P = [P_v; P_w]``,
        zero outside the task rows), the Hessian columns above and the triple product
        ``a . (b x c) = b . (c x a)``, the sum over ``j`` folds into cumulative sums,
        O(n) in the chain length instead of the O(n^2) tensor of
        :meth:`jacobian_derivative`::

            dv/dq_i / v = w_i . ( sum_{j>=i} v_j x P_v,j + sum_{j>i} w_j x P_w,j )
                        + v_i . sum_{j<i} P_v,j x w_j

        ``M`` is factored by Cholesky (no inverse) and ``v`` is the product of its pivots
        (compiled in :func:`mmplan.kernels.objectives.manipulability_gradient`). Near a
        singularity (a squared pivot below
        :data:`mmplan.kernels.objectives.MANIPULABILITY_QR_THRESHOLD` = 1e-4 of ``M``'s
        largest diagonal entry: forming ``M`` would cost ``eps / 1e-4`` there)
        ``v`` and ``K`` come from a QR factorisation of ``Jr^T`` instead, which keeps full
        accuracy down to ``v`` ~ 1e-12 (where ``v = |sin q2|`` has its kink, the one-sided
        slope is returned). Where ``v`` is exactly 0, or the task has more rows than the arm has
        joints, zero is returned.
        """
        grad = np.zeros(self.nv)
        return self._compute(jacobian, grad, with_gradient=True), grad

    def gradient_into(self, jacobian: np.ndarray, grad: np.ndarray) -> float:
        """:meth:`gradient` written into ``grad`` (nv,) in place, returning ``v``: the
        chain entries are overwritten (zeroed where ``v = 0``), the others never
        written, so a buffer that starts at zero holds ``grad_q v`` after every call."""
        v = self._compute(jacobian, grad, with_gradient=True)
        if v == 0.0:
            grad.fill(0.0)
        return v

    def _compute(self, jacobian: np.ndarray, grad: np.ndarray, with_gradient: bool) -> float:
        """``v``, and ``grad_q v`` into ``grad`` if ``with_gradient``: the compiled
        Cholesky path, or the QR path near a singularity (see :meth:`gradient`)."""
        v = objective_kernels.manipulability_gradient(
            jacobian,
            self._rotation(),
            self._arm64,
            self._rows64,
            self._chain_in_arm,
            self._chain_coordinates,
            grad,
            with_gradient,
        )
        if v >= 0.0:
            return v
        # Near-singular: QR of Jr^T (Jr^T = Q R, M = R^T R) keeps the digits that forming
        # M = Jr Jr^T would square away; v = |prod diag R|, K = M^-1 Jr = R^-1 Q^T
        # (compiled too: a call costs microseconds, not scipy's call overhead).
        return objective_kernels.manipulability_gradient_qr(
            jacobian,
            self._rotation(),
            self._arm64,
            self._rows64,
            self._chain_in_arm,
            self._chain_coordinates,
            grad,
            with_gradient,
        )


def _live_rotation_view(model: RobotModel, joint_id: int) -> np.ndarray | None:
    """``model.data.oMi[joint_id].rotation`` as an array that follows every later
    kinematics update, or None where the Pinocchio bindings return copies (then it is
    read on each call, about 1 us). Checked here by running forward kinematics at two
    configurations; ``model.update`` overwrites the data before any use."""
    view = model.data.oMi[joint_id].rotation
    if not isinstance(view, np.ndarray) or joint_id == 0:
        return None
    rng = np.random.default_rng(0)
    for _ in range(2):
        model.update(rng.uniform(-np.pi, np.pi, model.nv))
        if not np.array_equal(view, model.data.oMi[joint_id].rotation):
            return None
    return view
