"""Between the problem's coordinates and :class:`trajopt.Reference` (solution → Reference).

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
from quadwbc.trajopt.ocp.numeric_coordinates import knot_states, to_pinocchio_knots
from quadwbc.trajopt.ocp.schedule import KnotSchedule
from quadwbc.trajopt.reference import Reference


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
    weight = robot.weight
    X, U, F = knot_states(x, u, f_scaled * weight, stride)
    K = X.shape[0]  # N + 1
    q, v = to_pinocchio_knots(X, U)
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
