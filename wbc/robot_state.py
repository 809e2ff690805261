"""The controller's view of the robot at one tick: Pinocchio terms computed once."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.models import Robot
from quadwbc.wbc.closure_terms import ClosureTerms
from quadwbc.wbc.kernels import robot_state as rs
from quadwbc.wbc.kernels.addresses import AddressTable, entry_point
from quadwbc.wbc.kernels.robot_state import state_terms, state_terms_drift

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
WORLD = pin.Convention.WORLD
_F64 = np.dtype(np.float64)


class RobotState:
    """Model, data and every dynamic quantity the tasks and constraints read.

    :meth:`update` runs Pinocchio's ``crba`` (world convention: kinematics, ``M`` and
    the joint Jacobians ``data.J`` in one pass) and ``nonLinearEffects`` (``h``) — what
    ``computeAllTerms`` gives of them (``M``, ``J`` to the bit, ``h`` to rounding),
    without its centroidal, energy and ``J̇`` terms — and one kernel that places the
    feet (``oMi * placement``), then forms the four foot Jacobians ``J_i``
    (``LOCAL_WORLD_ALIGNED``, linear rows) from the joint Jacobians ``data.J`` (a kernel, equal to
    ``getFrameJacobian``: tests/wbc/test_robot_state.py) and ``J̇_i v`` (the foot's
    classical acceleration at ``v̇ = 0``, ``getFrameClassicalAcceleration``) from the
    same Jacobians and ``v`` (:func:`wbc.kernels.foot_drift`, equal to Pinocchio's to
    1e-14). A robot with loop closures, or joints the kernel does not cover, takes
    ``computeAllTerms``, ``updateFramePlacements`` and Pinocchio's ``J̇ v`` instead (its
    closure terms read the frame placements and zero-``v̇`` accelerations). Arrays are
    preallocated and overwritten in place.

    Attributes:
        robot: The robot.
        data: Pinocchio data owned by this object.
        q: Configuration, ``(nq,)``.
        v: Velocity, ``(nv,)``.
        M: Joint-space inertia matrix, full symmetric, ``(nv, nv)``.
        h: Nonlinear effects ``C(q, v) v + g(q)``, ``(nv,)``.
        J_feet: Foot Jacobians ``d p_foot_world / dv``, ``(4, 3, nv)``.
        dJv_feet: ``J̇ v`` of each foot (classical acceleration at ``v̇ = 0``), ``(4, 3)``.
        p_feet: Foot-sphere centres in the world [m], ``(4, 3)``.
        v_feet: Foot velocities in the world [m/s], ``(4, 3)``.
        R_base: Base orientation ``R_base_to_world``, ``(3, 3)``.
        p_base: Base position in the world [m], ``(3,)``.
        closure: :class:`wbc.closure_terms.ClosureTerms` for a robot with loop
            closures (evaluated on ``data`` after ``computeAllTerms``), else None.
        phi_c: Closure residual ``φ(q)`` [m], ``(n_c,)`` (``(0,)`` for trees).
        J_c: Closure Jacobian ``∂φ/∂v``, ``(n_c, nv)``.
        dJv_c: Closure drift ``J̇_c v``, ``(n_c,)``.
    """

    def __init__(self, robot: Robot):
        self.robot = robot
        self.model = robot.model
        self.data = robot.new_data()
        nv = robot.nv
        self.q = robot.q_nominal.copy()
        self.v = np.zeros(nv)
        self.M = np.zeros((nv, nv))
        self.h = np.zeros(nv)
        self.J_feet = np.zeros((4, 3, nv))
        #: The same Jacobians stacked ``(12, nv)`` (a view of ``J_feet``).
        self.J_stack = self.J_feet.reshape(12, nv)
        self.dJv_feet = np.zeros((4, 3))
        self.p_feet = np.zeros((4, 3))
        self.v_feet = np.zeros((4, 3))
        m = robot.model
        # per foot, the velocity indices of the joints supporting it
        self._chains = np.zeros((4, nv), bool)
        for i, fid in enumerate(robot.foot_frame_ids):
            for j in m.supports[m.frames[fid].parentJoint]:
                if j > 0:
                    self._chains[i, m.joints[j].idx_v: m.joints[j].idx_v + m.joints[j].nv] = True
        self._fids = tuple(robot.foot_frame_ids)
        # J̇v by the kernel (foot_drift) when every joint's motion subspace is constant in
        # its own frame: the free flyer and 1-DoF joints (all robots here); else Pinocchio
        self._joint_start = np.zeros(nv, bool)
        for j in m.joints[1:]:
            self._joint_start[j.idx_v] = True
        self._drift_kernel = all(
            j.nv == 1 or (k == 1 and j.shortname() == "JointModelFreeFlyer")
            for k, j in enumerate(m.joints) if k > 0)
        # Views into Pinocchio's data (they follow every update without a copy).
        self._p_views = [self.data.oMf[f].translation for f in self._fids]
        self.R_base = self.data.oMi[1].rotation
        self.p_base = self.data.oMi[1].translation
        self.closure = ClosureTerms(robot) if robot.loop_closures else None
        if self.closure is not None:
            c = self.closure
            self.phi_c, self.J_c, self.dJv_c = c.phi, c.J, c.dJv
        else:
            self.phi_c, self.J_c, self.dJv_c = np.zeros(0), np.zeros((0, nv)), np.zeros(0)
        self._fast = self._table() if self._drift_kernel and self.closure is None else None

    def _table(self):
        """The compiled :func:`wbc.kernels.robot_state.state_terms_table` and its table."""
        m, d = self.model, self.data
        t = AddressTable(rs.T_ROWS)
        t.set(rs.T_M, d.M, order="F")
        t.set(rs.T_NLE, d.nle)
        t.set(rs.T_J, d.J, order="F")
        self._offsets = np.zeros((4, 3))
        for i, fid in enumerate(self._fids):
            j = m.frames[fid].parentJoint
            t.set(rs.T_JR + i, d.oMi[j].rotation, order="F")
            t.set(rs.T_JP + i, d.oMi[j].translation)
            self._offsets[i] = m.frames[fid].placement.translation
        t.set(rs.T_OFF, self._offsets)
        t.set(rs.T_CHAINS, self._chains, dtype=np.bool_)
        t.set(rs.T_START, self._joint_start, dtype=np.bool_)
        for row, a in ((rs.T_Q, self.q), (rs.T_V, self.v), (rs.T_P, self.p_feet),
                       (rs.T_MOUT, self.M), (rs.T_H, self.h), (rs.T_JF, self.J_stack),
                       (rs.T_VF, self.v_feet), (rs.T_DJV, self.dJv_feet)):
            t.set(row, a)
        self._tab = t
        return entry_point(rs.state_terms_table, t.table, self.q, self.v)

    def update(self, q: np.ndarray, v: np.ndarray) -> None:
        """Recompute every quantity at ``(q, v)``."""
        m, d = self.model, self.data
        if not (type(q) is np.ndarray and type(v) is np.ndarray and q.dtype == _F64
                and v.dtype == _F64 and q.shape == self.q.shape and v.shape == self.v.shape
                and q.flags.c_contiguous and v.flags.c_contiguous and q.flags.writeable
                and v.flags.writeable):
            self.q[:] = q
            self.v[:] = v
            q, v = self.q, self.v
        if self._fast is not None:
            pin.crba(m, d, q, WORLD)
            pin.nonLinearEffects(m, d, q, v)
            self._fast(self._tab.table, q, v)
            return
        # Pinocchio reads the caller's arrays; the kernel copies them into self.q, self.v
        pin.computeAllTerms(m, d, q, v)
        pin.updateFramePlacements(m, d)
        pv = self._p_views
        if self._drift_kernel:
            state_terms_drift(d.M, d.nle, d.J, pv[0], pv[1], pv[2], pv[3], self._chains,
                              self._joint_start, q, v, self.q, self.v, self.p_feet, self.M,
                              self.h, self.J_feet, self.v_feet, self.dJv_feet)
        else:
            self.q[:] = q
            self.v[:] = v
            p = self.p_feet
            p[0], p[1], p[2], p[3] = pv[0], pv[1], pv[2], pv[3]
            dJv = self.dJv_feet
            for i, fid in enumerate(self._fids):
                dJv[i] = pin.getFrameClassicalAcceleration(m, d, fid, LWA).linear
            state_terms(d.M, d.nle, d.J, p, self._chains, self.v, self.M, self.h,
                        self.J_feet, self.v_feet)
        if self.closure is not None:
            self.closure.update(d, self.v)
