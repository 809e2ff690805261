"""The compiled equations against their readable numpy twins at seeded random inputs.

The simulator defines each law once, as small ``@njit`` functions (``sim.contact_law``,
``sim.actuators.drive_torque``, ``sim.sensors.specific_force``); the vectorised numpy
versions below are the oracles.
"""

import numpy as np
import pinocchio as pin
import pytest

from quadwbc.sim import Flat, Surface
from quadwbc.sim.actuators import Actuator, drive_torques
from quadwbc.sim.contact import ContactModel
from quadwbc.sim.contact_law import COMMIT, COMMIT_IN_PLACE, STAGE, forces_all, geometry_all
from quadwbc.sim.sensors import specific_force

N = 64  # feet per random batch


def numpy_contact_law(delta, n, V, e, in_contact, par, dt):
    """The five-bar paper's eqs. 7-8, vectorised: ``(F, e_next, slipping)``.

    ``F_n = max(0, K d + B d^m d_dot)``, ``F_t = -K_t e_t - B_t v_t`` clipped to
    ``|F_t| <= mu F_n`` (then ``e = -F_t / K_t``), ``e_next = e + v_t dt``.
    """
    K, B, m, K_t, B_t, mu = par.T
    active = delta > 0.0
    d = np.maximum(delta, 0.0)
    vn = np.einsum("ij,ij->i", V, n)
    F_n = np.maximum((K * d - B * d ** m * vn) * active, 0.0)
    vt = V - n * vn[:, None]
    et = (e - n * np.einsum("ij,ij->i", e, n)[:, None]) * in_contact[:, None]
    ft = -K_t[:, None] * et - B_t[:, None] * vt
    norm = np.linalg.norm(ft, axis=1)
    limit = mu * F_n
    slip = (norm > limit) & active
    ft *= np.where(slip, limit / np.maximum(norm, 1e-300), 1.0)[:, None] * active[:, None]
    F = n * F_n[:, None] + ft
    slip_e = np.divide(-ft, K_t[:, None], out=np.zeros_like(ft), where=K_t[:, None] > 0)
    e_next = (np.where(slip[:, None], slip_e, et) + vt * dt) * active[:, None]
    return F, e_next, slip


def _random_feet(rng):
    n = rng.normal(size=(N, 3))
    n[:, 2] = np.abs(n[:, 2]) + 0.5
    n /= np.linalg.norm(n, axis=1)[:, None]
    par = np.column_stack([rng.uniform(1e3, 3e4, N), rng.uniform(0, 200, N),
                           rng.choice([0.0, 1.0, 1.5], N), rng.uniform(0, 3e4, N),
                           rng.uniform(0, 200, N), rng.uniform(0.05, 1.0, N)])
    par[: N // 8, 3] = 0.0  # some surfaces without a tangential spring
    return dict(
        P=np.column_stack([rng.uniform(-1, 1, (N, 2)), rng.uniform(-0.01, 0.03, N)]),
        h=rng.uniform(-0.005, 0.005, N), n=n, par=par, V=rng.normal(scale=0.3, size=(N, 3)),
        e=rng.normal(scale=2e-3, size=(N, 3)), in_contact=rng.random(N) < 0.7)


def _model(feet, radius, dt):
    c = ContactModel(N, radius, (Surface("x", K=1.0, B=0.0),), dt)
    c.normal[:] = feet["n"]
    c.h[:] = feet["h"]
    c.par[:] = feet["par"]
    c.e[:] = feet["e"]
    c.in_contact[:] = feet["in_contact"]
    return c


@pytest.mark.parametrize("seed", range(5))
def test_geometry_matches_numpy(seed):
    feet = _random_feet(np.random.default_rng(seed))
    c = _model(feet, 0.02, 1e-3)
    geometry_all(c.fa, c.ba, feet["P"], 0.02, Flat().contact_geometry)
    delta = 0.02 - (feet["P"][:, 2] - feet["h"]) * feet["n"][:, 2]
    np.testing.assert_allclose(c.delta, delta, rtol=0, atol=1e-15)
    np.testing.assert_allclose(c.points, feet["P"] - 0.02 * feet["n"], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(c.active, delta > 0)


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("mode", [STAGE, COMMIT, COMMIT_IN_PLACE])
def test_contact_force_matches_numpy_law(seed, mode):
    rng = np.random.default_rng(100 + seed)
    feet = _random_feet(rng)
    dt = 1e-3
    c = _model(feet, 0.02, dt)
    geometry_all(c.fa, c.ba, feet["P"], 0.02, Flat().contact_geometry)
    F_ref, e_ref, slip_ref = numpy_contact_law(c.delta.copy(), feet["n"], feet["V"],
                                               feet["e"], feet["in_contact"], feet["par"], dt)
    assert slip_ref.any() and (~slip_ref & c.active).any()  # both regimes sampled
    forces_all(c.fa, c.ba, feet["V"], mode, dt)
    F = c.force if mode != STAGE else c.force_scratch
    np.testing.assert_allclose(F, F_ref, rtol=1e-12, atol=1e-9)
    np.testing.assert_array_equal(c.slipping, slip_ref)
    flags = c.active_committed if mode != STAGE else c.active_scratch
    np.testing.assert_array_equal(flags, c.active)
    if mode == STAGE:  # the tangential state is untouched
        np.testing.assert_array_equal(c.e, feet["e"])
        np.testing.assert_array_equal(c.force_sum, 0.0)
    else:
        e_new = c.e if mode == COMMIT_IN_PLACE else c._e_next
        in_new = c.in_contact if mode == COMMIT_IN_PLACE else c._in_next
        np.testing.assert_allclose(e_new, e_ref, rtol=1e-12, atol=1e-15)
        np.testing.assert_array_equal(in_new, c.active)
        np.testing.assert_array_equal(c.force_sum, F)
        np.testing.assert_array_equal(c.any_contact, c.active)


def numpy_drive(tau_ff, q_des, v_des, kp, kd, q, v, tau_max, saturate):
    """``tau = tau_ff + kp (q_des - q) + kd (v_des - v)``, clipped or passive-zeroed."""
    tau = tau_ff + kp * (q_des - q) + kd * (v_des - v)
    return np.clip(tau, -tau_max, tau_max) if saturate else tau * (tau_max != 0)


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("saturate", [True, False])
def test_drive_torque_matches_numpy(seed, saturate):
    rng = np.random.default_rng(200 + seed)
    nj = 40
    args = [rng.normal(scale=s, size=nj) for s in (2.0, 1.0, 5.0, 20.0, 1.0, 1.0, 5.0)]
    tau_max = rng.uniform(0.5, 3.0, nj)
    tau_max[:5] = 0.0  # passive joints
    out = np.empty(nj)
    drive_torques(*args, tau_max, saturate, out)
    ref = numpy_drive(*args, tau_max, saturate)
    np.testing.assert_allclose(out, ref, rtol=0, atol=1e-12)
    assert saturate is False or (np.abs(out) == tau_max).any()  # saturation sampled


def test_actuator_torque_is_the_drive(solo):
    rng = np.random.default_rng(3)
    act = Actuator(solo)
    q, v = rng.normal(size=solo.nj), rng.normal(size=solo.nj)
    cmd = (rng.normal(size=solo.nj), rng.normal(size=solo.nj), None,
           np.full(solo.nj, 30.0), np.full(solo.nj, 0.5))
    zero = np.zeros(solo.nj)
    ref = numpy_drive(cmd[0], cmd[1], zero, cmd[3], cmd[4], q, v, act.tau_max, True)
    np.testing.assert_allclose(act.torque(cmd, q, v), ref, rtol=0, atol=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_specific_force_matches_numpy(seed):
    rng = np.random.default_rng(300 + seed)
    g = np.array([0.0, 0.0, -9.81])
    for _ in range(20):
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        q = np.concatenate([rng.normal(size=3), quat, rng.normal(size=12)])
        v, a = rng.normal(size=18), rng.normal(size=18)
        R = pin.Quaternion(quat).toRotationMatrix()
        acc = a[:3] + np.cross(v[3:6], v[:3])
        np.testing.assert_allclose(specific_force(q, v, a, g), acc - R.T @ g, rtol=0,
                                   atol=1e-12)
