"""wbc.kernels.base_pose against vectorised numpy twins at seeded random inputs."""

import numpy as np
import pinocchio as pin
from kernel_inputs import quaternion_xyzw, rotation

from quadwbc.wbc.kernels import base_pose_targets, line_weights


def _base_pose_oracle(R, v, p, q_ref, v_ref, a_ref, gains):
    """``b`` and ``(|e_p|, |e_R|)`` of BasePoseTask, written as its docstring states."""
    kp_l, kd_l, kp_a, kd_a, e_max, a_max = gains
    Rr = pin.Quaternion(q_ref[6], *q_ref[3:6]).toRotationMatrix()
    ep = q_ref[:3] - p
    errors = [np.linalg.norm(ep)]
    n_h = np.linalg.norm(ep[:2])
    if n_h > e_max:
        ep[:2] *= e_max / n_h
    eR = pin.log3(Rr @ R.T)
    errors.append(np.linalg.norm(eR))
    vr, wr = v_ref[:3], v_ref[3:6]
    a_lin = Rr @ (a_ref[:3] + np.cross(wr, vr)) + kp_l * ep + kd_l * (Rr @ vr - R @ v[:3])
    a_ang = Rr @ a_ref[3:6] + kp_a * eR + kd_a * (Rr @ wr - R @ v[3:6])
    a_h = np.linalg.norm(a_lin[:2])
    if a_h > a_max:
        a_lin[:2] *= a_max / a_h
    b = np.concatenate([R.T @ a_lin - np.cross(v[3:6], v[:3]), R.T @ a_ang])
    return b, np.array(errors)


def test_base_pose_targets_match_numpy():
    rng = np.random.default_rng(0)
    for k in range(50):
        R = rotation(rng)
        # the reference orientation within 2 rad of the actual one (log3 away from π)
        Rr = R @ pin.exp3(rng.uniform(-1.0, 1.0, 3))
        q_ref = np.concatenate([rng.normal(0, 0.05, 3), quaternion_xyzw(Rr), rng.normal(size=12)])
        v, v_ref, a_ref = rng.normal(size=18), rng.normal(size=18), rng.normal(size=18)
        p = q_ref[:3] + rng.normal(0, 0.05, 3)
        # clips active in some draws, inactive in others
        gains = np.array([400.0, 40.0, 200.0, 28.0, 0.02 if k % 2 else np.inf,
                          3.0 if k % 3 else np.inf])
        b, err = np.zeros(6), np.zeros(2)
        base_pose_targets(R, v, p, q_ref, v_ref, a_ref, gains, b, err)
        b_np, err_np = _base_pose_oracle(R, v, p.copy(), q_ref, v_ref, a_ref, gains)
        np.testing.assert_allclose(b, b_np, rtol=1e-10, atol=1e-9)
        np.testing.assert_allclose(err, err_np, rtol=1e-10, atol=1e-12)


def test_line_weights_kernel_matches_weighted_variances():
    """line_weights against numpy: activation-weighted variances, heading frame."""

    rng = np.random.default_rng(2)
    for _ in range(20):
        yaw = rng.uniform(-np.pi, np.pi)
        R = np.array([[np.cos(yaw), -np.sin(yaw), 0.0], [np.sin(yaw), np.cos(yaw), 0.0],
                      [0.0, 0.0, 1.0]])
        P = rng.normal(0.0, 0.2, (4, 3))
        Pr = P + rng.normal(0.0, 0.02, (4, 3))
        a = rng.uniform(0.0, 1.0, 4) * (rng.uniform(size=4) < 0.7)
        w = np.zeros(6)
        line_weights(R, P, Pr, a, 0.3, w)
        if a.sum() <= 1e-9:
            np.testing.assert_array_equal(w[:2], 1.0)
            continue
        xy = P[:, :2] @ R[:2, :2]  # heading-frame coordinates
        xyr = Pr[:, :2] @ R[:2, :2]
        mean = a @ xy / a.sum()
        var = a @ (xy - mean) ** 2 / a.sum()
        var_ref = xyr.var(axis=0)
        expect = np.clip(var / (0.25 * var_ref), 0.3, 1.0)
        np.testing.assert_allclose(w[:2], expect, rtol=1e-9, atol=1e-12)
