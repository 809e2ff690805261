"""Between the problem's coordinates and :class:`trajopt.Reference` (both directions).

The solution becomes a Reference labelled with Pinocchio itself: foot positions from
its frame placements, velocities and classical accelerations (world-aligned) from
the spatial motions of the feet's parent joints (``forwardKinematics``), and
the joint torques from ``pinocchio.rnea(q, v, a, f_ext)`` with the optimized ground
reaction forces as external forces at the feet.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.models.closed_chain import ClosedChainKinematics
from quadwbc.models.robot import Robot
from quadwbc.trajopt.ocp.schedule import KnotSchedule
from quadwbc.trajopt.reference import Reference


def np_rot_z(a: float) -> np.ndarray:
    """Numeric rotation about the world z axis by ``a`` [rad]."""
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
    Rz = np_rot_z(dyaw)
    xN = x[0].copy()
    xN[0] += dx
    xN[1] += dy
    xN[5] += dyaw
    uN = u[0].copy()
    uN[:3] = Rz @ u[0, :3]
    fN = f[0] @ Rz.T
    return np.vstack([x, xN]), np.vstack([u, uN]), np.concatenate([f, fN[None]], axis=0)


def _to_pinocchio_knots(X: np.ndarray, U: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`to_pinocchio` of every knot at once, ``(K, nx)`` → ``(K, nq), (K, nv)``."""
    K = X.shape[0]
    R = np.empty((K, 3, 3))
    q = np.empty((K, X.shape[1] + 1))
    q[:, :3] = X[:, :3]
    q[:, 7:] = X[:, 6:]
    for k in range(K):
        R[k] = pin.rpy.rpyToMatrix(X[k, 3:6])
        q[k, 3:7] = pin.Quaternion(R[k]).coeffs()  # x, y, z, w
    p, y = X[:, 4], X[:, 5]
    cy, sy, cp = np.cos(y), np.sin(y), np.cos(p)
    rate = U[:, 3:6]
    # w_world = E(rpy) rpy_dot, E of :func:`_rpy_rate_matrix`.
    w = np.stack([cy * cp * rate[:, 0] - sy * rate[:, 1],
                  sy * cp * rate[:, 0] + cy * rate[:, 1],
                  -np.sin(p) * rate[:, 0] + rate[:, 2]], axis=1)
    v = np.empty_like(U)
    v[:, :3] = np.einsum("kji,kj->ki", R, U[:, :3])
    v[:, 3:6] = np.einsum("kji,kj->ki", R, w)
    v[:, 6:] = U[:, 6:]
    return q, v


def build_reference(robot: Robot, schedule: KnotSchedule, x: np.ndarray, u: np.ndarray,
                    f_scaled: np.ndarray, dt: float, stride, speed, source: str,
                    data: pin.Data | None = None) -> Reference:
    """The :class:`Reference` of a solution (knots 0..N−1 as optimized).

    Joint accelerations are central differences of ``v`` (periodic wrap: base-frame
    velocities and joint rates repeat exactly), second-order accurate for the
    trapezoidal scheme. The base acceleration is then solved from the Newton–Euler
    rows of the floating base, ``M_bb a_b = −(M_bj a_j + h_b − J_bᵀ F)``, so that
    ``(q, v, a, f_feet)`` is dynamically consistent (base rows of RNEA vanish) and
    ``tau = RNEA(q, v, a, f_ext)[6:]`` is the exact feed-forward torque. With loop
    closures the passive joints' torques are moved onto the motors through the closure
    forces (:meth:`models.closed_chain.ClosedChainKinematics.motor_torques`).

    ``data`` is a ``pin.Data`` of ``robot.model`` to work in (a new one when None).
    """
    m = robot.model
    d = robot.new_data() if data is None else data
    weight = float(np.linalg.norm(robot.gravity)) * robot.mass
    X, U, F = knot_states(x, u, f_scaled * weight, stride)
    K = X.shape[0]  # N + 1
    q, v = _to_pinocchio_knots(X, U)
    N = K - 1
    ks = np.arange(K)
    a = (v[(ks + 1) % N] - v[(ks - 1) % N]) / (2 * dt)
    a[:, :6] = 0.0
    # Ground forces as Pinocchio external forces at the feet' parent joints (local
    # frame): f = oR_jᵀ F, torque about the joint origin = p_foot × f. Pinocchio hands
    # out views of its data (joint and frame placements), refreshed in place by every
    # call: taken once here, copied per knot.
    fids = robot.foot_frame_ids
    parents = [m.frames[fid].parentJoint for fid in fids]
    S = np.array([pin.skew(m.frames[fid].placement.translation) for fid in fids])
    R_view = [d.oMi[j].rotation for j in parents]
    R = np.empty((K, 4, 3, 3))
    for k in range(K):
        pin.forwardKinematics(m, d, q[k])
        R[k] = R_view
    f_local = np.einsum("kiba,kib->kia", R, F)  # oR_jᵀ F
    wrench = np.concatenate([f_local, np.einsum("iab,kib->kia", S, f_local)], axis=-1)
    zero = pin.Force.Zero()
    fexts = []
    r0 = np.empty((K, 6))
    M_bb = np.empty((K, 6, 6))
    for k in range(K):
        fext = [zero] * m.njoints
        for i, j in enumerate(parents):
            f = pin.Force(wrench[k, i])
            fext[j] = f if fext[j] is zero else fext[j] + f
        fexts.append(fext)
        r0[k] = pin.rnea(m, d, q[k], v[k], a[k], fext)[:6]
        M_bb[k] = pin.crba(m, d, q[k])[:6, :6]
    a[:, :6] = -np.linalg.solve(M_bb, r0[..., None])[..., 0]
    tau = np.zeros((K, robot.nj))
    closed = ClosedChainKinematics(robot) if robot.loop_closures else None
    # Feet: placements from Pinocchio's frames, and from the parent joints' spatial
    # velocity (v, ω) and acceleration (a, α) in their own frames (forwardKinematics)
    # the world-aligned point velocity and classical acceleration of each foot at its
    # offset r from the joint (what getFrameVelocity / getFrameClassicalAcceleration
    # with LOCAL_WORLD_ALIGNED return), for all knots at once:
    #     v_p = oR (v + ω × r),   a_p = oR (a + α × r + ω × (v + ω × r)).
    r = np.array([m.frames[fid].placement.translation for fid in fids])
    p_view = [d.oMf[fid].translation for fid in fids]
    motion_view = [x for j in parents
                   for x in (d.v[j].linear, d.v[j].angular, d.a[j].linear, d.a[j].angular)]
    p_feet = np.zeros((K, 4, 3))
    motion = np.empty((K, 4, 4, 3))
    for k in range(K):
        tau_tree = pin.rnea(m, d, q[k], v[k], a[k], fexts[k])
        tau[k] = (closed.motor_torques(q[k], tau_tree) if closed else tau_tree)[6:]
        pin.forwardKinematics(m, d, q[k], v[k], a[k])
        pin.updateFramePlacements(m, d)
        p_feet[k] = p_view
        motion[k] = np.reshape(motion_view, (4, 4, 3))
    lin, ang, acc, dang = (motion[:, :, c] for c in range(4))
    v_point = lin + np.cross(ang, r)
    a_point = acc + np.cross(dang, r) + np.cross(ang, v_point)
    v_feet = np.einsum("kiab,kib->kia", R, v_point)
    a_feet = np.einsum("kiab,kib->kia", R, a_point)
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
