"""Joint torques from the solved ``v̇`` and foot forces: the equations of motion (= RNEA)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.models import Robot
from quadwbc.wbc._fast import cross
from quadwbc.wbc.kernels.solution import eom_torques
from quadwbc.wbc.robot_state import RobotState


class InverseDynamics:
    """``τ = M v̇ + h − Jᵀ f`` (= RNEA with ``f`` external), the bionic-robot paper's ``u``.

    The bionic-robot paper's ``u = M q̈ + C q̇ + g − Jᵀ F``.

    Each foot force ``f_i`` (world frame, on the robot, at the foot-sphere centre)
    becomes a spatial force on the foot's parent joint, expressed in that joint's
    frame as Pinocchio expects: linear part ``R_jᵀ f_i``, moment ``p × R_jᵀ f_i`` with
    ``p`` the foot frame origin in the joint frame.

    Args:
        robot: The robot.
    """

    def __init__(self, robot: Robot):
        self.robot = robot
        self.model = robot.model
        self.data = robot.new_data()
        m = self.model
        self._parents = [m.frames[f].parentJoint for f in robot.foot_frame_ids]
        self._p_in_joint = [m.frames[f].placement.translation.copy()
                            for f in robot.foot_frame_ids]
        self._fext = pin.StdVec_Force()
        for _ in range(m.njoints):
            self._fext.append(pin.Force.Zero())
        self._zero = pin.Force.Zero()
        self.tau = np.zeros(robot.nv)

    def compute(self, state: RobotState, dv: np.ndarray, forces: np.ndarray,
                closure_forces: np.ndarray | None = None) -> np.ndarray:
        """Full torque vector ``(nv,)``: ``M v̇ + h - Σ_i J_iᵀ f_i [- J_cᵀ λ]``.

        With ``closure_forces`` ``λ`` (robots with loop closures) their generalized
        force ``J_cᵀ λ`` (``state.J_c``) is removed as well.

        ``M``, ``h`` and the stacked foot Jacobians are the state's, computed once at
        ``(q, v)`` (:class:`RobotState`): one kernel, no second dynamics pass. RNEA with
        the forces as external forces (:meth:`compute_with_external_forces`, Pinocchio's
        ``rnea``) is the same quantity (a test checks equality to 1e-9).
        """
        eom_torques(state.M, state.h, state.J_stack, dv, forces.reshape(12), self.tau)
        if closure_forces is not None and closure_forces.size:
            self.tau -= state.J_c.T @ closure_forces
        return self.tau

    def compute_with_external_forces(self, state: RobotState, dv: np.ndarray,
                                     forces: np.ndarray) -> np.ndarray:
        """Full torque vector ``(nv,)`` (the first 6 entries are the base wrench residual).

        Args:
            state: Robot state (its ``data.oMi`` gives the joint orientations at ``q``).
            dv: Accelerations ``(nv,)``.
            forces: Foot forces in the world ``(4, 3)`` [N].
        """
        fext = self._fext
        for j in self._parents:
            fext[j] = self._zero
        oMi = state.data.oMi
        for i, j in enumerate(self._parents):
            f_local = oMi[j].rotation.T @ forces[i]
            fext[j] = fext[j] + pin.Force(f_local, cross(self._p_in_joint[i], f_local))
        self.tau[:] = pin.rnea(self.model, self.data, state.q, state.v, dv, fext)
        return self.tau
