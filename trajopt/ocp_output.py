"""Between the problem's coordinates and :class:`trajopt.Reference` (both directions).

The solution becomes a Reference labelled with Pinocchio itself: foot positions,
velocities and classical accelerations from ``framesForwardKinematics`` /
``getFrameVelocity`` / ``getFrameClassicalAcceleration`` (``LOCAL_WORLD_ALIGNED``) and
the joint torques from ``pinocchio.rnea(q, v, a, f_ext)`` with the optimized ground
reaction forces as external forces at the feet.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from models.closed_chain import ClosedChainKinematics
from models.robot import Robot
from trajopt.ocp_schedule import KnotSchedule
from trajopt.reference import Reference

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def _rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rpy_rate_matrix(rpy: np.ndarray) -> np.ndarray:
    """``E`` with ``w_world = E(rpy) rpy_dot`` (ZYX angles)."""
    p, y = rpy[1], rpy[2]
    return np.array([
        [np.cos(y) * np.cos(p), -np.sin(y), 0.0],
        [np.sin(y) * np.cos(p), np.cos(y), 0.0],
        [-np.sin(p), 0.0, 1.0],
    ])


def to_pinocchio(x: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pinocchio ``(q, v)`` of one knot's coordinates ``x`` and rates ``u``."""
    R = pin.rpy.rpyToMatrix(*x[3:6])
    quat = pin.Quaternion(R).coeffs()  # x, y, z, w
    q = np.concatenate([x[:3], quat, x[6:]])
    v = np.concatenate([R.T @ u[:3], R.T @ (_rpy_rate_matrix(x[3:6]) @ u[3:6]), u[6:]])
    return q, v


def from_pinocchio(q: np.ndarray, v: np.ndarray, yaw_hint: float = 0.0):
    """Coordinates ``x`` and rates ``u`` of a Pinocchio state (yaw unwrapped near a hint)."""
    R = pin.Quaternion(q[6], q[3], q[4], q[5]).matrix()
    rpy = pin.rpy.matrixToRpy(R)
    rpy[2] += 2 * np.pi * np.round((yaw_hint - rpy[2]) / (2 * np.pi))
    x = np.concatenate([q[:3], rpy, q[7:]])
    u = np.concatenate([R @ v[:3], np.linalg.solve(_rpy_rate_matrix(rpy), R @ v[3:6]), v[6:]])
    return x, u


def knot_states(x: np.ndarray, u: np.ndarray, f: np.ndarray, stride) -> tuple:
    """Append knot N = G(knot 0) to the variable knots 0..N−1 (numerically)."""
    dx, dy, dyaw = stride
    Rz = _rot_z(dyaw)
    xN = x[0].copy()
    xN[0] += dx
    xN[1] += dy
    xN[5] += dyaw
    uN = u[0].copy()
    uN[:3] = Rz @ u[0, :3]
    fN = f[0] @ Rz.T
    return np.vstack([x, xN]), np.vstack([u, uN]), np.concatenate([f, fN[None]], axis=0)


def build_reference(robot: Robot, schedule: KnotSchedule, x: np.ndarray, u: np.ndarray,
                    f_scaled: np.ndarray, dt: float, stride, speed, source: str) -> Reference:
    """The :class:`Reference` of a solution (knots 0..N−1 as optimized).

    Joint accelerations are central differences of ``v`` (periodic wrap: base-frame
    velocities and joint rates repeat exactly), second-order accurate for the
    trapezoidal scheme. The base acceleration is then solved from the Newton–Euler
    rows of the floating base, ``M_bb a_b = −(M_bj a_j + h_b − J_bᵀ F)``, so that
    ``(q, v, a, f_feet)`` is dynamically consistent (base rows of RNEA vanish) and
    ``tau = RNEA(q, v, a, f_ext)[6:]`` is the exact feed-forward torque. With loop
    closures the passive joints' torques are moved onto the motors through the closure
    forces (:meth:`models.closed_chain.ClosedChainKinematics.motor_torques`).
    """
    m, d = robot.model, robot.new_data()
    weight = float(np.linalg.norm(robot.gravity)) * robot.mass
    X, U, F = knot_states(x, u, f_scaled * weight, stride)
    K = X.shape[0]  # N + 1
    qs, vs = zip(*(to_pinocchio(X[k], U[k]) for k in range(K)))
    q, v = np.array(qs), np.array(vs)
    N = K - 1
    a = np.empty_like(v)
    for k in range(K):
        kp, km = (k + 1) % N, (k - 1) % N
        a[k] = (v[kp] - v[km]) / (2 * dt)
    p_feet = np.zeros((K, 4, 3))
    v_feet = np.zeros((K, 4, 3))
    a_feet = np.zeros((K, 4, 3))
    tau = np.zeros((K, robot.nj))
    closed = ClosedChainKinematics(robot) if robot.loop_closures else None
    for k in range(K):
        pin.framesForwardKinematics(m, d, q[k])
        fext = [pin.Force.Zero() for _ in range(m.njoints)]
        for i, fid in enumerate(robot.foot_frame_ids):
            fr = m.frames[fid]
            fl = d.oMi[fr.parentJoint].rotation.T @ F[k, i]
            fext[fr.parentJoint] += pin.Force(fl, pin.skew(fr.placement.translation) @ fl)
        a[k, :6] = 0.0
        r0 = pin.rnea(m, d, q[k], v[k], a[k], fext)[:6].copy()
        M = pin.crba(m, d, q[k])
        a[k, :6] = -np.linalg.solve(M[:6, :6], r0)
        tau_tree = pin.rnea(m, d, q[k], v[k], a[k], fext)
        tau[k] = (closed.motor_torques(q[k], tau_tree) if closed else tau_tree)[6:]
        pin.forwardKinematics(m, d, q[k], v[k], a[k])
        pin.updateFramePlacements(m, d)
        for i, fid in enumerate(robot.foot_frame_ids):
            p_feet[k, i] = d.oMf[fid].translation
            v_feet[k, i] = pin.getFrameVelocity(m, d, fid, LWA).linear
            a_feet[k, i] = pin.getFrameClassicalAcceleration(m, d, fid, LWA).linear
    gait = schedule.gait
    return Reference(
        robot_name=robot.name, gait=gait.name, frequency=gait.frequency,
        t=dt * np.arange(K), q=q, v=v, a=a, p_feet=p_feet, v_feet=v_feet, a_feet=a_feet,
        contact=schedule.contact.copy(), f_feet=F, tau=tau, period=N * dt,
        stride=tuple(float(s) for s in stride), duty_factor=gait.duty_factor,
        phase_offsets=gait.phase_offsets, speed=tuple(float(s) for s in speed), source=source,
    )


def guess_from_reference(robot: Robot, reference: Reference, schedule: KnotSchedule,
                         dt: float) -> dict[str, np.ndarray]:
    """Initial guess (x, u, h, f) at knots 0..N−1 sampled from a reference.

    The reference is moved so its first base pose has ``x = y = yaw = 0`` (the
    problem's gauge).
    """
    m, d = robot.model, robot.new_data()
    weight = float(np.linalg.norm(robot.gravity)) * robot.mass
    N = schedule.n_intervals
    s0 = reference.sample(0.0)
    x0, _ = from_pinocchio(s0.q, s0.v)
    yaw0, p0 = x0[5], s0.q[:3].copy()
    Rz0 = _rot_z(-yaw0)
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
        Rz = _rot_z(wz * t)
        U[k, :3] = Rz @ [vx, vy, 0.0]
        U[k, 5] = wz
        H[k, :3] = U[k, :3]
        n = max(int(schedule.contact[k].sum()), 1)
        F[k, :, 2] = schedule.contact[k] / n
    return {"x": X, "u": U, "h": H, "f": F}
