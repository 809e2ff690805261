"""Initial guesses of the kinodynamic problem: sampled from a Reference, or standing."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.models.robot import Robot
from quadwbc.trajopt.ocp.numeric_coordinates import from_pinocchio
from quadwbc.trajopt.ocp.schedule import KnotSchedule
from quadwbc.trajopt.reference import Reference
from quadwbc.trajopt.rotation import np_rot_z


def guess_from_reference(robot: Robot, reference: Reference, schedule: KnotSchedule,
                         dt: float) -> dict[str, np.ndarray]:
    """Initial guess (x, u, h, f) at knots 0..N−1 sampled from a reference.

    The reference is moved so its first base pose has ``x = y = yaw = 0`` (the
    problem's gauge).
    """
    m, d = robot.model, robot.new_data()
    weight = robot.weight
    N = schedule.n_intervals
    s0 = reference.sample(0.0)
    x0, _ = from_pinocchio(s0.q, s0.v)
    yaw0, p0 = x0[5], s0.q[:3].copy()
    Rz0 = np_rot_z(-yaw0)
    X, U, H, F = (np.zeros((N, robot.nv)), np.zeros((N, robot.nv)), np.zeros((N, 6)),
                  np.zeros((N, 4, 3)))
    yaw = 0.0
    for k in range(N):
        s = reference.sample(k * dt)
        q = s.q.copy()
        q[:2] = (Rz0 @ (q[:3] - np.r_[p0[:2], 0.0]))[:2]
        Rb = pin.Quaternion(q[6], q[3], q[4], q[5]).matrix()
        q[3:7] = pin.Quaternion(Rz0 @ Rb).coeffs()
        X[k], U[k] = from_pinocchio(q, s.v, yaw_hint=yaw)
        yaw = X[k, 5]
        pin.computeCentroidalMomentum(m, d, q, s.v)
        hg = d.hg.vector.copy()
        H[k] = np.r_[Rz0 @ hg[:3], Rz0 @ hg[3:]] / robot.mass
        F[k] = (s.f_feet @ Rz0.T) / weight
    return {"x": X, "u": U, "h": H, "f": F * schedule.contact[:N, :, None]}


def simple_guess(robot: Robot, schedule: KnotSchedule, dt: float, speed) -> dict:
    """A standing robot sliding at the commanded velocity (used when no reference)."""
    N = schedule.n_intervals
    vx, vy, wz = speed
    X, U, H, F = (np.zeros((N, robot.nv)), np.zeros((N, robot.nv)), np.zeros((N, 6)),
                  np.zeros((N, 4, 3)))
    for k in range(N):
        t = k * dt
        X[k, :3] = [vx * t, vy * t, robot.q_nominal[2]]
        X[k, 5] = wz * t
        X[k, 6:] = robot.q_nominal[7:]
        Rz = np_rot_z(wz * t)
        U[k, :3] = Rz @ [vx, vy, 0.0]
        U[k, 5] = wz
        H[k, :3] = U[k, :3]
        n = max(int(schedule.contact[k].sum()), 1)
        F[k, :, 2] = schedule.contact[k] / n
    return {"x": X, "u": U, "h": H, "f": F}
