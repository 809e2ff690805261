"""One tick of :class:`KinematicKalmanEstimator` after Pinocchio's kinematics: one kernel.

It calls the pieces each law lives in once: the foot Jacobians and velocities
(:func:`wbc.kernels.robot_state.state_terms`), the attitude
(:func:`~wbc.estimation.attitude_kernels.mahony_step`), the torque force estimate and the
contact fusion (:mod:`~wbc.estimation.contact_kernels`), the filter
(:mod:`~wbc.estimation.kalman_kernels`).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from quadwbc.wbc.estimation.attitude_kernels import mahony_step
from quadwbc.wbc.estimation.contact_kernels import fuse_contacts, leg_force_estimate
from quadwbc.wbc.estimation.kalman_kernels import kf_measurements, kf_predict, kf_update
from quadwbc.wbc.kernels.options import NJIT
from quadwbc.wbc.kernels.robot_state import state_terms
from quadwbc.wbc.kernels.rotation import quat_to_rot


@numba.njit(**NJIT)
def leg_kinematics(J_world: np.ndarray, p0: np.ndarray, p1: np.ndarray, p2: np.ndarray,
                   p3: np.ndarray, chains: np.ndarray, v_kin: np.ndarray, dummy_nn: np.ndarray,
                   dummy_n: np.ndarray, r_feet: np.ndarray, J_feet: np.ndarray,
                   rdot_feet: np.ndarray) -> None:
    """Feet relative to the base (base frame), from joint Jacobians at the base origin.

    ``r_i`` from the frame placements ``p0..p3``, ``J_i`` and ``ṙ_i = J_i v_kin``
    (``v_kin`` has a zero base velocity) by :func:`state_terms`.
    """
    for k in range(3):
        r_feet[0, k] = p0[k]
        r_feet[1, k] = p1[k]
        r_feet[2, k] = p2[k]
        r_feet[3, k] = p3[k]
    state_terms(dummy_nn, dummy_n, J_world, r_feet, chains, v_kin, dummy_nn, dummy_n, J_feet,
                rdot_feet)


@numba.njit(**NJIT)
def estimator_step(dt: float, gyro: np.ndarray, f_imu: np.ndarray, quat_meas: np.ndarray,
                   use_ahrs: bool, att: np.ndarray, planned: np.ndarray, has_plan: bool,
                   fn: np.ndarray, use_force: bool, tau: np.ndarray, use_torque: bool,
                   g_gen: np.ndarray, fuse: np.ndarray, kf: np.ndarray, gravity: np.ndarray,
                   r_feet: np.ndarray, rdot_feet: np.ndarray, J_feet: np.ndarray,
                   leg_cols: np.ndarray, leg_n: np.ndarray, idx_a: np.ndarray,
                   idx_b: np.ndarray, quat: np.ndarray, bias: np.ndarray, x: np.ndarray,
                   P: np.ndarray, contact: np.ndarray, p_contact: np.ndarray,
                   trust: np.ndarray, fz: np.ndarray, omega: np.ndarray, R: np.ndarray,
                   work: np.ndarray, y: np.ndarray, r: np.ndarray, q_diag: np.ndarray,
                   predict: bool) -> bool:
    """Attitude, contact fusion, predict and update; False if the result is not finite.

    ``att = (g, kp, ki, gate)``; ``fuse = (confidence, f0, fw, t0, tw, max_lo, p_on,
    p_off)`` [N]; ``kf = (var_p, var_v, var_foot, var_swing, var_pos, var_vel, var_height,
    distrust_gain, foot_height)`` (process variances per second, measurement variances).
    """
    if use_ahrs:
        for k in range(4):
            quat[k] = quat_meas[k]
        for k in range(3):
            omega[k] = gyro[k]
    elif predict:
        mahony_step(quat, bias, gyro, f_imu, dt, att[0], att[1], att[2], att[3], omega)
    else:
        for k in range(3):
            omega[k] = gyro[k] - bias[k]
    quat_to_rot(quat, R)
    if use_torque:
        leg_force_estimate(J_feet, leg_cols, leg_n, tau, g_gen, R, 1e-9, fz)
    fuse_contacts(planned, has_plan, fn, use_force, fz, use_torque, fuse[0], fuse[1], fuse[2],
                  fuse[3], fuse[4], fuse[5], fuse[6], fuse[7], contact, p_contact, trust)
    if predict:
        a0 = R[0, 0] * f_imu[0] + R[0, 1] * f_imu[1] + R[0, 2] * f_imu[2] + gravity[0]
        a1 = R[1, 0] * f_imu[0] + R[1, 1] * f_imu[1] + R[1, 2] * f_imu[2] + gravity[1]
        a2 = R[2, 0] * f_imu[0] + R[2, 1] * f_imu[1] + R[2, 2] * f_imu[2] + gravity[2]
        a = np.empty(3)
        a[0], a[1], a[2] = a0, a1, a2
        for k in range(3):
            q_diag[k] = kf[0] * dt
            q_diag[3 + k] = kf[1] * dt
        for i in range(4):
            v_f = (kf[2] + (1.0 - trust[i]) * kf[3]) * dt
            for k in range(3):
                q_diag[6 + 3 * i + k] = v_f
        kf_predict(x, P, a, dt, q_diag)
    kf_measurements(R, r_feet, rdot_feet, omega, trust, kf[8], kf[4], kf[5], kf[6], kf[7],
                    y, r)
    kf_update(x, P, y, r, idx_a, idx_b, work)
    ok = True
    for k in range(x.shape[0]):
        ok = ok and math.isfinite(x[k])
    for k in range(4):
        ok = ok and math.isfinite(quat[k])
    for k in range(3):
        ok = ok and math.isfinite(omega[k])
    return ok
