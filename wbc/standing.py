"""A constant standing :class:`trajopt.Reference` (the WBC's default target)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.models import Robot
from quadwbc.models.kinematics import foot_positions
from quadwbc.trajopt.reference import Reference
from quadwbc.wbc.robot_state import RobotState
from quadwbc.wbc.torques import InverseDynamics


def standing_reference(robot: Robot, q: np.ndarray | None = None,
                       duration: float = 1.0) -> Reference:
    """Hold configuration ``q`` (default ``robot.q_nominal``) on four feet.

    Foot forces are the static distribution that balances gravity with zero moment
    about the base: ``f_i = w_i m g`` with the weights ``w`` solving the 3x4 balance
    ``Σ w_i = 1``, ``Σ w_i (p_i - c)_{x,y} = 0`` (least norm), ``c`` the CoM;
    ``tau`` is RNEA with these forces. Not periodic: :meth:`Reference.sample` holds
    it forever.

    Args:
        robot: The robot.
        q: Configuration to hold ``(nq,)``.
        duration: Horizon [s] (any positive value; the reference is constant).
    """
    q = np.array(robot.q_nominal if q is None else q, float)
    p_feet = foot_positions(robot, q)
    d = robot.new_data()
    com = pin.centerOfMass(robot.model, d, q)
    Aw = np.vstack([np.ones(4), p_feet[:, 0] - com[0], p_feet[:, 1] - com[1]])
    w = np.linalg.lstsq(Aw, np.array([1.0, 0.0, 0.0]), rcond=None)[0]
    weight = robot.weight
    f_feet = np.zeros((4, 3))
    f_feet[:, 2] = w * weight
    state = RobotState(robot)
    state.update(q, np.zeros(robot.nv))
    tau = InverseDynamics(robot).compute(state, np.zeros(robot.nv), f_feet)[6:].copy()
    n = 2
    t = np.array([0.0, duration])
    return Reference(
        robot_name=robot.name, gait="stand", frequency=1.0 / duration, t=t,
        q=np.tile(q, (n, 1)), v=np.zeros((n, robot.nv)), a=np.zeros((n, robot.nv)),
        p_feet=np.tile(p_feet, (n, 1, 1)), v_feet=np.zeros((n, 4, 3)),
        a_feet=np.zeros((n, 4, 3)), contact=np.ones((n, 4), bool),
        f_feet=np.tile(f_feet, (n, 1, 1)), tau=np.tile(tau, (n, 1)), source="standing",
    )
