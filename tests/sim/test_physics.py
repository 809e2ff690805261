"""Physics of the simulator: standing force balance, energy, stick/slip on a slope,
time-step convergence."""

import numpy as np
import pinocchio as pin
import pytest
from sim_helpers import pd_hold, raised

from quadwbc import sim
from quadwbc.sim import Slope, Surface


@pytest.mark.parametrize("name, kp, kd", [("solo12", 5.0, 0.1), ("go1", 40.0, 2.0)])
def test_standing_average_vertical_force_equals_weight(name, kp, kd, request):
    robot = request.getfixturevalue("solo" if name == "solo12" else "go1")
    s = sim.Simulator(robot, surface="hard", physics_dt=5e-4)
    cmd = pd_hold(robot, kp, kd)
    fz = []
    for k in range(3000):
        s.step(cmd)
        if k >= 1000:
            fz.append(s.contact_forces[:, 2].sum())
    weight = robot.mass * 9.81
    assert abs(np.mean(fz) - weight) < 0.005 * weight
    assert s.contact_flags.all()
    # settled on the static sinkage of the hard surface (1.5 mm per foot)
    delta = s.contact.delta
    np.testing.assert_allclose(delta.mean(), 1.5e-3, rtol=0.2)


def _pd_energy(s, robot, kp):
    dq = s.q[7:] - robot.q_nominal[7:]
    return s.energy() + 0.5 * kp * float(dq @ dq)


def test_undamped_frictionless_bounce_conserves_energy_rk4(solo):
    kp = 5.0  # kd = 0: the PD is a conservative joint spring, its energy is counted
    K = Surface.named("hard", solo).K
    elastic = Surface("elastic", K=K, B=0.0, K_t=0.0, B_t=0.0, mu=0.5)
    s = sim.Simulator(solo, surface=elastic, physics_dt=5e-4, integrator="rk4")
    h = 0.03
    s.reset(raised(solo.q_nominal, h))
    cmd = pd_hold(solo, kp, 0.0)
    e0 = _pd_energy(s, solo, kp)
    scale = solo.mass * 9.81 * h  # the energy that goes into the bounce
    n_contact, worst = 0, 0.0
    for _ in range(4000):  # 2 s
        s.step(cmd)
        n_contact += bool(s.contact_flags.any())
        worst = max(worst, abs(_pd_energy(s, solo, kp) - e0))
    assert n_contact > 500  # it really bounced on the springs
    assert worst < 0.01 * scale


@pytest.mark.parametrize("integrator", ["rk4"])
def test_damped_passive_drop_never_gains_energy(solo, integrator):
    kp = 5.0
    s = sim.Simulator(solo, surface="hard", physics_dt=5e-4, integrator=integrator)
    h = 0.03
    s.reset(raised(solo.q_nominal, h))
    cmd = pd_hold(solo, kp, 0.05)
    scale = solo.mass * 9.81 * h
    e = [_pd_energy(s, solo, kp)]
    for _ in range(2000):
        s.step(cmd)
        e.append(_pd_energy(s, solo, kp))
    de = np.diff(e)
    # never increases beyond the RK4 truncation error (1e-5 m g h per step) ...
    assert de.max() < 1e-5 * scale
    # ... while the contact and joint damping dissipate most of the drop energy
    assert e[-1] - e[0] < -0.5 * scale


def _on_slope(robot, theta):
    """q_nominal rotated about y so the feet rest on the plane z = tan(theta) x."""
    R = pin.utils.rotate("y", -theta)
    q = np.array(robot.q_nominal)
    q[:3] = R @ q[:3]
    q[3:7] = pin.Quaternion(R).coeffs()
    return q


def _slide(robot, mu, slope_deg=20.0, steps=2000):
    th = np.radians(slope_deg)
    surf = Surface.named("hard", robot).with_(mu=mu)
    s = sim.Simulator(robot, terrain=Slope(slope_deg), surface=surf, physics_dt=5e-4)
    s.reset(_on_slope(robot, th))
    cmd = pd_hold(robot, 20.0, 0.2)
    uphill = np.array([np.cos(th), 0.0, np.sin(th)])
    ts, d, feet, slip = [], [], [], []
    p0 = s.q[:3]
    for k in range(steps):
        s.step(cmd)
        if k % 10 == 9:
            ts.append(s.t)
            d.append((s.q[:3] - p0) @ uphill)
            feet.append(s.contact.points @ uphill)
            slip.append(s.contact.slipping.copy())
    return np.array(ts), np.array(d), np.array(feet), np.array(slip)


def test_slope_sticks_when_tan_theta_below_mu(solo):
    assert np.tan(np.radians(20.0)) < 0.8
    t, d, feet, slip = _slide(solo, mu=0.8)
    late = t >= 0.2
    # the feet stick: no slip; the contact points only move by the feet rolling (< 1 mm);
    # the base sways on the legs but goes nowhere
    assert not slip[late].any()
    assert np.ptp(feet[late], axis=0).max() < 1e-3
    assert np.ptp(d[late]) < 5e-3  # vs ~0.8 m when sliding at mu = 0.2


def test_slope_slides_with_coulomb_acceleration(solo):
    mu, th = 0.2, np.radians(20.0)
    assert np.tan(th) > mu
    t, d, _, slip = _slide(solo, mu=mu)
    assert slip[t >= 0.3].all()
    late = t >= 0.3
    a = 2.0 * np.polyfit(t[late], d[late], 2)[0]
    a_expected = -9.81 * (np.sin(th) - mu * np.cos(th))
    assert abs(a - a_expected) < 0.02 * abs(a_expected)


def test_halving_physics_dt_changes_trajectory_little(solo):
    """A 1 s drop-and-stand: base position within 1 mm, attitude within 2 mrad."""

    def trajectory(dt):
        s = sim.Simulator(solo, surface="hard", physics_dt=dt)
        s.reset(raised(solo.q_nominal, 0.02))
        cmd = pd_hold(solo, 5.0, 0.1)
        every = int(round(2e-3 / dt))
        out = []
        for k in range(int(round(1.0 / dt))):
            s.step(cmd)
            if (k + 1) % every == 0:
                out.append(s.q)
        return np.array(out)

    a, b = trajectory(5e-4), trajectory(2.5e-4)
    assert np.abs(a[:, :3] - b[:, :3]).max() < 1e-3
    assert np.abs(a[:, 3:7] - b[:, 3:7]).max() < 2e-3
    assert np.abs(a[:, 7:] - b[:, 7:]).max() < 1e-2
