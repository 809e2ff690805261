"""Forward dynamics of the floating-base robot behind a small interface.

``TreeDynamics`` serves tree-structured robots with Pinocchio: one
``computeJointJacobians`` per evaluation gives the joint placements and the world-frame
joint Jacobian ``J = data.J`` (``6 x nv``, spatial velocities at the world origin), from
which the velocity of any point ``c`` on the body of foot ``i`` is
``v_c = J_lin v_i + (J_ang v_i) x c`` with ``v_i = v`` masked to foot ``i``'s support, and
a force ``F`` applied at ``c`` maps to the generalized force
``tau_c = J_lin^T F + J_ang^T (c x F)`` (the same as Pinocchio external forces, cheaper).
Both maps are written once, as the ``@njit`` functions :func:`point_velocity` and
:func:`add_point_force` that the methods below and the fused evaluation (``sim.fused``)
call.
The acceleration is Pinocchio's ABA, ``a = ABA(q, v, tau + sum_i tau_c,i)``.

A robot with closed chains (``robot.loop_closures``) needs a constrained solve; another
``ForwardDynamics`` implementing the same four methods can be passed to ``Simulator``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numba import njit

from quadwbc.models import Robot
from quadwbc.sim.errors import InvalidParameter


@njit(cache=True, nogil=True)
def point_velocity(J, sup, i, v, cx, cy, cz):  # pragma: no cover - compiled
    """``v_c = J_lin v_i + (J_ang v_i) x c`` of foot ``i``'s body at the world point ``c``.

    ``J`` is the world joint Jacobian ``data.J``, ``sup[i]`` the velocity indices of foot
    ``i``'s support (-1 padded): ``v_i`` is ``v`` masked to them.
    """
    lx = ly = lz = ax = ay = az = 0.0
    for k in range(sup.shape[1]):
        j = sup[i, k]
        if j < 0:
            break
        vj = v[j]
        lx += J[0, j] * vj
        ly += J[1, j] * vj
        lz += J[2, j] * vj
        ax += J[3, j] * vj
        ay += J[4, j] * vj
        az += J[5, j] * vj
    return lx + ay * cz - az * cy, ly + az * cx - ax * cz, lz + ax * cy - ay * cx


@njit(cache=True, nogil=True)
def add_point_force(J, sup, i, cx, cy, cz, Fx, Fy, Fz, gen):  # pragma: no cover - compiled
    """``gen += J_lin^T F + J_ang^T (c x F)`` over foot ``i``'s support (``tau + J^T F``)."""
    wx = cy * Fz - cz * Fy
    wy = cz * Fx - cx * Fz
    wz = cx * Fy - cy * Fx
    for k in range(sup.shape[1]):
        j = sup[i, k]
        if j < 0:
            break
        gen[j] += (J[0, j] * Fx + J[1, j] * Fy + J[2, j] * Fz
                   + J[3, j] * wx + J[4, j] * wy + J[5, j] * wz)


@njit(cache=True, nogil=True)
def _point_velocities(J, sup, v, points, out):  # pragma: no cover - compiled
    for i in range(points.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = point_velocity(J, sup, i, v, points[i, 0],
                                                         points[i, 1], points[i, 2])


@njit(cache=True, nogil=True)
def _generalized_force(J, sup, points, forces, gen):  # pragma: no cover - compiled
    gen[:] = 0.0
    for i in range(points.shape[0]):
        add_point_force(J, sup, i, points[i, 0], points[i, 1], points[i, 2], forces[i, 0],
                        forces[i, 1], forces[i, 2], gen)


class ForwardDynamics:
    """Interface the simulator uses: foot kinematics, force mapping and ABA."""

    def update(self, q: np.ndarray) -> np.ndarray:
        """Kinematics at ``q``; return the foot sphere centres ``(4, 3)`` in the world."""
        raise NotImplementedError

    def point_velocities(self, v: np.ndarray, points: np.ndarray) -> np.ndarray:
        """World velocity ``(4, 3)`` of the material point of each foot's body at ``points``."""
        raise NotImplementedError

    def generalized_force(self, points: np.ndarray, forces: np.ndarray) -> np.ndarray:
        """Generalized force ``(nv,)`` of world ``forces`` ``(4, 3)`` applied at ``points``."""
        raise NotImplementedError

    def acceleration(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """``a = M^-1 (tau - h)`` for the generalized force ``tau`` ``(nv,)``."""
        raise NotImplementedError

    def constrain(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The state after a step, projected onto any closures (trees: unchanged)."""
        return q, v


class TreeDynamics(ForwardDynamics):
    """Pinocchio ABA for a tree robot; contact forces mapped by the world joint Jacobian.

    Args:
        robot: The robot (its ``model`` is shared and never mutated; a private ``Data``).
    """

    def __init__(self, robot: Robot):
        if robot.loop_closures:
            raise InvalidParameter(
                "dynamics", "TreeDynamics", f"a closed-chain ForwardDynamics for {robot.name} "
                f"({len(robot.loop_closures)} loop closures)"
            )
        self.robot = robot
        self.model = robot.model
        self.data = robot.new_data()
        m = self.model
        nv = m.nv
        k = len(robot.foot_frame_ids)
        self._parents = [m.frames[f].parentJoint for f in robot.foot_frame_ids]
        self._offsets = [m.frames[f].placement.translation.copy() for f in robot.foot_frame_ids]
        mask = np.zeros((k, nv))
        for i, jid in enumerate(self._parents):
            for s in m.supports[jid]:
                if s == 0:
                    continue
                j = m.joints[s]
                mask[i, j.idx_v:j.idx_v + j.nv] = 1.0
        self.mask = mask
        #: Per foot the velocity indices of its support chain, -1 padded, ``(4, n_max)``.
        n_sup = int(mask.sum(axis=1).max())
        self.support = np.full((k, n_sup), -1, dtype=np.int64)
        for i in range(k):
            idx = np.flatnonzero(mask[i])
            self.support[i, :idx.size] = idx
        self._fids = [int(f) for f in robot.foot_frame_ids]
        #: World joint Jacobian ``data.J`` (a view, valid after :meth:`update`).
        self.J = self.data.J
        #: Views of ``data.oMf[foot].translation`` (valid after ``updateFramePlacements``).
        self.foot_views = tuple(self.data.oMf[f].translation for f in self._fids)
        pin.framesForwardKinematics(self.model, self.data, robot.q_nominal)
        #: Whether ``foot_views`` alias ``data.oMf`` (the fused evaluation needs it).
        self.foot_views_ok = all(
            v.base is None and np.array_equal(v, self.data.oMf[f].translation)
            and not v.flags.owndata for v, f in zip(self.foot_views, self._fids)
        )
        self._P = np.zeros((k, 3))
        self._V = np.zeros((k, 3))
        self._tau = np.zeros(nv)

    def update(self, q: np.ndarray) -> np.ndarray:
        """``computeJointJacobians(q)``; the foot centres from ``updateFramePlacement``."""
        m, d = self.model, self.data
        pin.computeJointJacobians(m, d, q)
        P = self._P
        upd = pin.updateFramePlacement
        f0, f1, f2, f3 = self._fids
        P[0] = upd(m, d, f0).translation
        P[1] = upd(m, d, f1).translation
        P[2] = upd(m, d, f2).translation
        P[3] = upd(m, d, f3).translation
        return P

    def point_velocities(self, v: np.ndarray, points: np.ndarray) -> np.ndarray:
        """``v_c = J_lin v_i + (J_ang v_i) x c`` (:func:`point_velocity` per foot)."""
        _point_velocities(self.J, self.support, v, points, self._V)
        return self._V

    def generalized_force(self, points: np.ndarray, forces: np.ndarray) -> np.ndarray:
        """``sum_i J_lin,i^T F_i + J_ang,i^T (c_i x F_i)`` (:func:`add_point_force` per foot)."""
        _generalized_force(self.J, self.support, points, forces, self._tau)
        return self._tau

    def acceleration(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Pinocchio ABA."""
        return pin.aba(self.model, self.data, q, v, tau)
