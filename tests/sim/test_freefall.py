"""Free flight: analytic ballistic motion until touchdown, momentum conservation."""

import numpy as np
import pinocchio as pin
import pytest
from sim_helpers import raised

from quadwbc import sim


@pytest.mark.parametrize("integrator", ["euler", "rk4"])
def test_free_fall_matches_analytic_until_touchdown(solo, integrator):
    dt = 5e-4
    s = sim.Simulator(solo, surface="hard", physics_dt=dt, integrator=integrator)
    q0 = raised(solo.q_nominal, 0.10)
    v0 = np.zeros(solo.nv)
    v0[:3] = (0.3, -0.2, 0.5)  # base frame = world frame (identity attitude)
    s.reset(q0, v0)
    g = 9.81
    # touchdown when the lowest sphere bottom reaches z = 0
    t_analytic = (v0[2] + np.sqrt(v0[2] ** 2 + 2 * g * 0.10)) / g
    n = 0
    while True:
        s.step(np.zeros(solo.nj))
        if s.contact_flags.any():
            break  # this step started in contact
        n += 1
        t = n * dt
        if t > t_analytic:
            continue  # an RK4 stage of this step may already have touched
        q = s.q
        if integrator == "rk4":  # RK4 integrates a quadratic exactly
            z = q0[2] + v0[2] * t - 0.5 * g * t * t
        else:  # semi-implicit Euler: v_k = v0 - g k dt, z_k = z0 + dt sum v_j
            z = q0[2] + v0[2] * t - 0.5 * g * t * (t + dt)
        np.testing.assert_allclose(q[:2], q0[:2] + v0[:2] * t, atol=1e-9, rtol=0)
        assert abs(q[2] - z) < 1e-9
        np.testing.assert_allclose(s.v[2], v0[2] - g * t, atol=1e-9, rtol=0)
        np.testing.assert_allclose(q[7:], q0[7:], atol=1e-9, rtol=0)
        assert not np.any(s.contact_forces)
    t_td = n * dt
    assert abs(t_td - t_analytic) < 2 * dt


def test_free_flight_conserves_momentum_and_energy(solo):
    """Tumbling with limp joints: linear momentum grows by m g t, angular momentum about
    the CoM is conserved, energy is conserved (RK4)."""
    s = sim.Simulator(solo, physics_dt=5e-4, integrator="rk4")
    rng = np.random.default_rng(3)
    q0 = raised(solo.q_nominal, 2.0)
    v0 = rng.normal(scale=(0.5, 0.5, 0.5, 2.0, 2.0, 2.0) + (1.0,) * solo.nj)
    s.reset(q0, v0)
    m, d = solo.model, solo.new_data()

    def momentum(q, v):
        pin.computeCentroidalMomentum(m, d, q, v)
        return d.hg.linear.copy(), d.hg.angular.copy()

    l0, k0 = momentum(q0, v0)
    e0 = s.energy()
    for _ in range(400):
        s.step(np.zeros(solo.nj))
    assert not s.contact_flags.any()
    l1, k1 = momentum(s.q, s.v)
    np.testing.assert_allclose(l1, l0 + solo.mass * np.array([0, 0, -9.81]) * s.t, atol=1e-8)
    np.testing.assert_allclose(k1, k0, atol=1e-7)
    assert abs(s.energy() - e0) < 1e-7 * max(1.0, abs(e0))
