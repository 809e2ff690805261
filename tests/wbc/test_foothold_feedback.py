"""The swing task's foothold feedback kernel against its numpy twin, and its direction."""

import math

import numpy as np
import pinocchio as pin

from quadwbc.wbc.kernels import foothold_targets


def _dead(e, band):
    n = math.hypot(e[0], e[1])
    return e * 0.0 if n <= band else e * (1.0 - band / n)


def _numpy_twin(R, v, p, q_ref, v_ref, p_ref, v_feet_ref, stance, was_stance, p_feet, d_lo,
                progress, duration, params):
    kp, kv, max_off, db_p, db_v = params
    lifted = was_stance & ~stance
    d_lo = d_lo.copy()
    d_lo[lifted, :2] = (p_feet[lifted] - p_ref[lifted])[:, :2]
    R_ref = pin.Quaternion(q_ref[3:7]).matrix()
    e_v = (R @ v[:3] - R_ref @ v_ref[:3])[:2]
    d = np.zeros(3)
    d[:2] = kv * _dead(e_v, db_v)
    n = math.hypot(d[0], d[1])
    if n > max_off:
        d[:2] *= max_off / n
    d[:2] += kp * _dead((p - q_ref[:3])[:2], db_p)
    x = np.clip(progress, 0.0, 1.0)
    sig = (x * x * (3.0 - 2.0 * x))[:, None]
    dsig = (6.0 * x * (1.0 - x) / duration)[:, None]
    return d, d_lo, p_ref + (1.0 - sig) * d_lo + sig * d, v_feet_ref + dsig * (d - d_lo)


def _inputs(rng):
    R = pin.Quaternion(*rng.standard_normal(4)).normalized().matrix()
    qr = rng.standard_normal(4)
    q_ref = np.concatenate([rng.standard_normal(3), qr / np.linalg.norm(qr)])
    return dict(R=R, v=rng.standard_normal(6), p=rng.standard_normal(3), q_ref=q_ref,
                v_ref=rng.standard_normal(6), p_ref=rng.standard_normal((4, 3)),
                v_feet_ref=rng.standard_normal((4, 3)), stance=rng.random(4) < 0.5,
                was_stance=rng.random(4) < 0.5, p_feet=rng.standard_normal((4, 3)),
                d_lo=np.concatenate([rng.standard_normal((4, 2)), np.zeros((4, 1))], 1),
                progress=rng.uniform(-0.1, 1.1, 4), duration=rng.uniform(0.2, 0.5, 4))


def test_kernel_matches_numpy_twin():
    rng = np.random.default_rng(4)
    for params in ([1.0, 0.35, 0.16, 0.03, 0.3], [0.5, 0.2, 10.0, 0.0, 0.0],
                   [0.0, 1.0, 0.05, 0.5, 0.1]):
        for _ in range(20):
            inp = _inputs(rng)
            params = np.array(params, float)
            d_t, d_lo_t, p_t, v_t = _numpy_twin(**inp, params=params)
            d, p_des, v_des = np.zeros(3), np.zeros((4, 3)), np.zeros((4, 3))
            was, d_lo = inp["was_stance"].copy(), inp["d_lo"].copy()
            foothold_targets(inp["R"], inp["v"], inp["p"], inp["q_ref"],
                                      inp["v_ref"], inp["p_ref"], inp["v_feet_ref"],
                                      inp["stance"], was, inp["p_feet"], d_lo,
                                      inp["progress"], inp["duration"], params, d, p_des,
                                      v_des)
            np.testing.assert_allclose(d, d_t, atol=1e-12)
            np.testing.assert_allclose(d_lo, d_lo_t, atol=1e-12)
            np.testing.assert_allclose(p_des, p_t, atol=1e-12)
            np.testing.assert_allclose(v_des, v_t, atol=1e-12)
            assert np.array_equal(was, inp["stance"])


def test_body_moving_sideways_steps_further_sideways():
    """A body 0.5 m/s faster than the reference to +y, 5 cm to +y: a foot at the end of
    its swing lands k_v dz(0.5) + k_p dz(0.05) = 0.35·0.2 + 0.02 = 0.09 m further +y."""
    eye = np.eye(3)
    q_ref = np.array([0.0, 0.0, 0.24, 0.0, 0.0, 0.0, 1.0])
    v = np.array([0.0, 0.5, 0.0, 0.0, 0.0, 0.0])
    p_ref = np.zeros((4, 3))
    d, p_des, v_des = np.zeros(3), np.zeros((4, 3)), np.zeros((4, 3))
    params = np.array([1.0, 0.35, 0.16, 0.03, 0.3])
    foothold_targets(eye, v, np.array([0.0, 0.05, 0.24]), q_ref, np.zeros(6),
                              p_ref, np.zeros((4, 3)), np.zeros(4, bool),
                              np.zeros(4, bool), np.zeros((4, 3)), np.zeros((4, 3)),
                              np.ones(4), np.full(4, 0.3), params, d, p_des, v_des)
    np.testing.assert_allclose(d, [0.0, 0.35 * 0.2 + 0.02, 0.0], atol=1e-12)
    np.testing.assert_allclose(p_des[:, 1], 0.09, atol=1e-12)
