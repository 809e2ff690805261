"""One tick of :class:`KinematicKalmanEstimator` after Pinocchio's kinematics: one kernel.

It calls the pieces each law lives in once: the foot Jacobians and velocities
(:func:`wbc.kernels.robot_state.state_terms`), the attitude
(:func:`~wbc.estimation.attitude_kernels.mahony_step`), the torque force estimate and the
contact fusion (:mod:`~wbc.estimation.contact_kernels`), the filter
(:mod:`~wbc.estimation.kalman_kernels`). Its working arrays live in one float buffer
laid out by :class:`TickBuffers` (few arguments: numba's per-argument call cost is the
largest part of a tick otherwise).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from quadwbc.wbc.estimation.attitude_kernels import mahony_step
from quadwbc.wbc.estimation.contact_kernels import fuse_contacts, leg_force_estimate
from quadwbc.wbc.estimation.ground_kernels import fit_plane, level_test, plane_height
from quadwbc.wbc.estimation.kalman_kernels import (
    N_STATE,
    ROWS_PER_FOOT,
    kf_measurements,
    kf_predict,
    kf_update,
)
from quadwbc.wbc.kernels.options import NJIT
from quadwbc.wbc.kernels.robot_state import state_terms
from quadwbc.wbc.kernels.rotation import quat_to_rot

#: Names and sizes (``nv`` = velocity dimension) of the blocks of the float buffer.
_BLOCKS = (("x", lambda nv: N_STATE), ("P", lambda nv: N_STATE * N_STATE),
           ("quat", lambda nv: 4), ("bias", lambda nv: 3), ("omega", lambda nv: 3),
           ("R", lambda nv: 9), ("r_feet", lambda nv: 12), ("rdot_feet", lambda nv: 12),
           ("w_feet", lambda nv: 12), ("J_feet", lambda nv: 12 * nv),
           ("p_contact", lambda nv: 4), ("trust", lambda nv: 4), ("fz", lambda nv: 4),
           ("work", lambda nv: N_STATE), ("y", lambda nv: 4 * ROWS_PER_FOOT),
           ("r", lambda nv: 4 * ROWS_PER_FOOT), ("q_diag", lambda nv: N_STATE),
           ("v_kin", lambda nv: nv), ("dummy_nn", lambda nv: nv * nv),
           ("dummy_n", lambda nv: nv), ("a", lambda nv: 3), ("a_lp", lambda nv: 3),
           ("v_prev", lambda nv: 3), ("f_comp", lambda nv: 3), ("cal", lambda nv: 5),
           ("holds", lambda nv: 12), ("plane", lambda nv: 3), ("level", lambda nv: 2))
#: Parameter vector: attitude, contact fusion, filter (see :func:`estimator_tick`).
PARAMS = ("g", "kp", "ki", "gate", "confidence", "f0", "fw", "t0", "tw", "max_lo", "max_lo_t",
          "p_on", "p_off", "var_p", "var_v", "var_foot", "var_swing", "var_pos", "var_vel",
          "var_height", "distrust_gain", "foot_height", "foot_radius", "gx", "gy", "gz",
          "accel_lp_time", "cal_time", "still_rate", "still_accel", "level_gate")


class TickBuffers:
    """The float buffer of one estimator and named views into it.

    Args:
        nv: Velocity dimension of the robot.
    """

    def __init__(self, nv: int):
        self.offsets = np.zeros(len(_BLOCKS) + 1, np.int64)
        for k, (_, size) in enumerate(_BLOCKS):
            self.offsets[k + 1] = self.offsets[k] + size(nv)
        self.buf = np.zeros(int(self.offsets[-1]))
        self.nv = nv
        shapes = {"P": (N_STATE, N_STATE), "R": (3, 3), "r_feet": (4, 3),
                  "rdot_feet": (4, 3), "w_feet": (4, 3), "J_feet": (4, 3, nv),
                  "dummy_nn": (nv, nv), "holds": (4, 3)}
        for k, (name, _) in enumerate(_BLOCKS):
            v = self.buf[self.offsets[k]:self.offsets[k + 1]]
            setattr(self, name, v.reshape(shapes[name]) if name in shapes else v)


#: The world's "up": the linear filter's attitude is referenced to gravity.
_UP = np.array([0.0, 0.0, 1.0])


@numba.njit(**NJIT)
def _block(buf: np.ndarray, off: np.ndarray, k: int) -> np.ndarray:
    return buf[off[k]:off[k + 1]]


@numba.njit(**NJIT)
def _finite(a: np.ndarray) -> bool:
    for x in a:
        if not math.isfinite(x):
            return False
    return True


@numba.njit(**NJIT)
def gyro_still_bias(cal: np.ndarray, gyro: np.ndarray, f: np.ndarray, g: float,
                    still_rate: float, still_accel: float, bias: np.ndarray) -> None:
    """Start-up gyro calibration: ``b̂`` = the mean gyro over the still samples so far.

    A sample is still when ``|ω| < still_rate`` [rad/s] and ``| |f| - g | < still_accel g``;
    ``cal[1:4]`` sums them, ``cal[4]`` counts them.
    """
    w2 = gyro[0] * gyro[0] + gyro[1] * gyro[1] + gyro[2] * gyro[2]
    fn = math.sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2])
    if w2 < still_rate * still_rate and abs(fn - g) < still_accel * g:
        cal[4] += 1.0
        for k in range(3):
            cal[1 + k] += gyro[k]
            bias[k] = cal[1 + k] / cal[4]


@numba.njit(**NJIT)
def estimator_tick(dt: float, flags: np.ndarray, gyro: np.ndarray, f_imu: np.ndarray,
                   quat_meas: np.ndarray, fn: np.ndarray, plan: np.ndarray, tau: np.ndarray,
                   q_joints: np.ndarray, v_joints: np.ndarray, J_world: np.ndarray,
                   p0: np.ndarray, p1: np.ndarray, p2: np.ndarray, p3: np.ndarray,
                   g_gen: np.ndarray, par: np.ndarray, ints: np.ndarray, chains: np.ndarray,
                   contact: np.ndarray, buf: np.ndarray, off: np.ndarray, q_out: np.ndarray,
                   v_out: np.ndarray) -> bool:
    """Kinematics, attitude, contact fusion, predict, update, output; False if not finite.

    ``flags = (predict, use_ahrs, has_plan, use_force, use_torque)``; ``par`` follows
    :data:`PARAMS` (process variances per second, measurement variances, forces [N]);
    ``ints = [idx_a (28), idx_b (28), leg_n (4), leg_cols (4 × n_max)]``. The feet
    relative to the base come from joint Jacobians ``J_world`` taken with the base at
    the origin (``r_i`` = ``p0..p3``; ``J_i``, ``ṙ_i`` by :func:`state_terms` at a zero
    base velocity; ``w_i = Σ_c J_ang[:, c] v_c`` over the foot's chain). Writes
    ``q_out = [p_base_world, quat, q_joints]``, ``v_out = [Rᵀ v_base_world, ω, v_joints]``.
    The stance feet's height rows hold them at ``foot_height`` while the plane through the
    four legs' last stance points (``holds``) is level within ``level_gate`` [rad] of the
    world's vertical (``< 0``: always), else on that plane
    (:func:`~wbc.estimation.ground_kernels.plane_height`). A non-finite input returns False
    at once, leaving the state as it was.
    """
    nv = v_out.shape[0]
    x = _block(buf, off, 0)
    P = _block(buf, off, 1).reshape((N_STATE, N_STATE))
    quat, bias, omega = _block(buf, off, 2), _block(buf, off, 3), _block(buf, off, 4)
    R = _block(buf, off, 5).reshape((3, 3))
    r_feet = _block(buf, off, 6).reshape((4, 3))
    rdot = _block(buf, off, 7).reshape((4, 3))
    w_feet = _block(buf, off, 8).reshape((4, 3))
    J_feet = _block(buf, off, 9).reshape((4, 3, nv))
    p_contact, trust, fz = _block(buf, off, 10), _block(buf, off, 11), _block(buf, off, 12)
    work, y, r = _block(buf, off, 13), _block(buf, off, 14), _block(buf, off, 15)
    q_diag, v_kin = _block(buf, off, 16), _block(buf, off, 17)
    dummy_nn = _block(buf, off, 18).reshape((nv, nv))
    dummy_n, a = _block(buf, off, 19), _block(buf, off, 20)
    a_lp, v_prev, f_comp = _block(buf, off, 21), _block(buf, off, 22), _block(buf, off, 23)
    cal = _block(buf, off, 24)  # elapsed time [s], gyro sum (3), samples
    m_rows = 4 * ROWS_PER_FOOT
    idx_a, idx_b = ints[:m_rows], ints[m_rows:2 * m_rows]
    leg_n = ints[2 * m_rows:2 * m_rows + 4]
    n_max = (ints.shape[0] - 2 * m_rows - 4) // 4
    leg_cols = ints[2 * m_rows + 4:].reshape((4, n_max))
    predict, use_ahrs, has_plan = flags[0] != 0, flags[1] != 0, flags[2] != 0
    use_force, use_torque = flags[3] != 0, flags[4] != 0
    if not (_finite(gyro) and _finite(f_imu) and _finite(fn) and _finite(q_joints)
            and _finite(v_joints) and (not use_ahrs or _finite(quat_meas))
            and (not has_plan or _finite(plan)) and (not use_torque or _finite(tau))
            and math.isfinite(dt)):
        return False  # the state is left as it was
    # leg kinematics relative to the base
    for k in range(3):
        r_feet[0, k], r_feet[1, k], r_feet[2, k], r_feet[3, k] = p0[k], p1[k], p2[k], p3[k]
    for j in range(nv - 6):
        v_kin[6 + j] = v_joints[j]
    state_terms(dummy_nn, dummy_n, J_world, r_feet, chains, v_kin, dummy_nn, dummy_n, J_feet,
                rdot)
    for i in range(4):
        for k in range(3):
            s = 0.0
            for c in range(nv):
                if chains[i, c]:
                    s += J_world[3 + k, c] * v_kin[c]
            w_feet[i, k] = s
    # attitude
    if use_ahrs:
        for k in range(4):
            quat[k] = quat_meas[k]
        for k in range(3):
            omega[k] = gyro[k]
    elif predict:
        cal[0] += dt
        if cal[0] <= par[27]:
            gyro_still_bias(cal, gyro, f_imu, par[0], par[28], par[29], bias)
        # the gravity the accelerometer sees: f - Rᵀ a, with a the low-passed derivative
        # of the filter's velocity (par[26] > 0; else f as measured)
        for k in range(3):
            f_comp[k] = f_imu[k]
            if par[26] > 0.0:
                f_comp[k] -= R[0, k] * a_lp[0] + R[1, k] * a_lp[1] + R[2, k] * a_lp[2]
        mahony_step(quat, bias, gyro, f_comp, dt, par[0], par[1], par[2], par[3], omega)
    else:
        for k in range(3):
            omega[k] = gyro[k] - bias[k]
    quat_to_rot(quat, R)
    # contacts
    if use_torque:
        leg_force_estimate(J_feet, leg_cols, leg_n, tau, g_gen, R, 1e-9, fz)
    fuse_contacts(plan, has_plan, fn, use_force, fz, use_torque, par[4], par[5], par[6],
                  par[7], par[8], par[9], par[10], par[11], par[12], contact, p_contact, trust)
    # filter
    if predict:
        for k in range(3):
            a[k] = R[k, 0] * f_imu[0] + R[k, 1] * f_imu[1] + R[k, 2] * f_imu[2] + par[23 + k]
            q_diag[k] = par[13] * dt
            q_diag[3 + k] = par[14] * dt
        for i in range(4):
            v_f = (par[15] + (1.0 - trust[i]) * par[16]) * dt
            for k in range(3):
                q_diag[6 + 3 * i + k] = v_f
        for k in range(3):
            v_prev[k] = x[3 + k]
        kf_predict(x, P, a, dt, q_diag)
    kf_measurements(R, r_feet, rdot, w_feet, omega, trust, par[21], par[22], par[17], par[18],
                    par[19], par[20], y, r)
    if par[19] > 0.0 and par[30] >= 0.0:  # the height rows: on level ground only
        holds = _block(buf, off, 25).reshape((4, 3))
        plane, level = _block(buf, off, 26), _block(buf, off, 27)
        fit_plane(holds, plane)  # a degenerate stance keeps the last plane
        level[1] = level_test(_UP, plane, par[30])
        level[0] = 1.0 if level[1] <= par[30] else 0.0
        if level[0] == 0.0:  # a slope: the stance feet on the plane the footholds felt
            for i in range(4):
                y[7 * i + 6] = plane_height(plane, x[6 + 3 * i], x[7 + 3 * i])
    kf_update(x, P, y, r, idx_a, idx_b, work)
    for i in range(4):  # the stance feet are the footholds
        if trust[i] > 0.0:
            for k in range(3):
                buf[off[25] + 3 * i + k] = x[6 + 3 * i + k]
    if predict and par[26] > 0.0:
        alpha = dt / (par[26] + dt)
        for k in range(3):
            a_lp[k] += alpha * ((x[3 + k] - v_prev[k]) / dt - a_lp[k])
    # output
    ok = True
    for k in range(3):
        q_out[k] = x[k]
        v_out[k] = R[0, k] * x[3] + R[1, k] * x[4] + R[2, k] * x[5]
        v_out[3 + k] = omega[k]
    for k in range(4):
        q_out[3 + k] = quat[k]
    for j in range(nv - 6):
        q_out[7 + j] = q_joints[j]
        v_out[6 + j] = v_joints[j]
    for k in range(q_out.shape[0]):
        ok = ok and math.isfinite(q_out[k])
    for k in range(nv):
        ok = ok and math.isfinite(v_out[k])
    for k in range(N_STATE):
        ok = ok and math.isfinite(x[k])
    return ok
