"""The contact law (the five-bar paper, eqs. 7-8) and the fused evaluation against the
per-method composition (both built from the same compiled equations)."""

import numpy as np
import pytest
from sim_helpers import pd_hold, raised

from quadwbc import sim
from quadwbc.sim import Surface
from quadwbc.sim.contact import ContactModel
from quadwbc.sim.terrain import Flat


def _model(surface, dt=5e-4):
    return ContactModel(4, 0.02, (surface,), dt)


def test_normal_force_is_spring_damper_and_never_pulls():
    s = Surface("t", K=1000.0, B=20.0, m=0.0, K_t=0.0, B_t=0.0, mu=1.0)
    c = _model(s)
    P = np.array([[0, 0, 0.019], [1, 0, 0.015], [2, 0, 0.021], [3, 0, 0.019]], dtype=float)
    c.geometry(P, Flat())
    np.testing.assert_allclose(c.delta, [1e-3, 5e-3, -1e-3, 1e-3], atol=1e-15)
    V = np.array([[0, 0, -0.1], [0, 0, 0.0], [0, 0, -1.0], [0, 0, 1.0]])
    F = c.forces(V, commit=True)
    # F_n = K d + B d^0 d_dot with d_dot = -v_z
    np.testing.assert_allclose(F[:, 2], [1000 * 1e-3 + 20 * 0.1, 5.0, 0.0, 0.0], atol=1e-12)
    assert F[3, 2] == 0.0  # leaving fast: K d - B v < 0 is clipped, never pulling
    np.testing.assert_allclose(F[:, :2], 0.0)
    np.testing.assert_allclose(c.points[:, 2], P[:, 2] - 0.02)


def test_damping_exponent_scales_with_penetration():
    s = Surface("hc", K=1000.0, B=2e4, m=1.0, mu=1.0, K_t=0.0, B_t=0.0)
    c = _model(s)
    c.geometry(np.array([[0, 0, 0.018]] * 4, dtype=float), Flat())
    F = c.forces(np.array([[0, 0, -0.5]] * 4), commit=False)
    np.testing.assert_allclose(F[:, 2], 1000 * 2e-3 + 2e4 * 2e-3 * 0.5)


def test_tangential_spring_sticks_then_slides_on_the_coulomb_cone():
    s = Surface("t", K=1000.0, B=0.0, K_t=2000.0, B_t=0.0, mu=0.5)
    dt = 1e-3
    c = _model(s, dt)
    P = np.array([[0, 0, 0.01]] * 4, dtype=float)  # 10 mm deep: F_n = 10 N, cone 5 N
    c.geometry(P, Flat())
    V = np.zeros((4, 3))
    V[:, 0] = 0.5  # sliding at 0.5 m/s along x
    xs = []
    for _ in range(10):
        F = c.forces(V, commit=True)
        c.advance()
        xs.append(F[0, 0])
    # stick phase: F_t = -K_t e with e growing by v dt per step, until |F_t| = mu F_n
    np.testing.assert_allclose(xs[:5], [-2000 * 0.5 * dt * k for k in range(5)], atol=1e-12)
    assert xs[-1] == pytest.approx(-5.0)
    assert c.slipping.all()
    # the anchor slid: the spring holds mu F_n, then follows the motion by v dt
    np.testing.assert_allclose(c.e[:, 0], 5.0 / 2000 + 0.5 * dt)
    # reversing the motion: the spring unloads smoothly (no jump), the foot sticks again
    V[:, 0] = -0.5
    F = c.forces(V, commit=True)
    assert F[0, 0] == pytest.approx(-5.0) and c.slipping.all()  # trial -6 N, on the cone
    c.advance()
    F = c.forces(V, commit=True)
    assert F[0, 0] == pytest.approx(-2000 * (5.0 / 2000 - 0.5 * dt)) and not c.slipping.any()


@pytest.mark.parametrize("terrain, integrator", [("flat", "euler"), ("slope", "rk4"),
                                                 ("ice_patch", "euler")])
def test_compiled_kernel_matches_numpy_reference(solo, terrain, integrator):
    if terrain == "slope":
        terrain = sim.Slope(8.0)
    logs = []
    for kernel in ("numba", "numpy"):
        s = sim.Simulator(solo, terrain=terrain, surface="hard", integrator=integrator,
                          kernel=kernel)
        assert s.kernel == kernel
        q0 = s.default_configuration()
        v0 = np.zeros(solo.nv)
        v0[0] = 0.4  # sliding in: stick, slip and the ice patch all happen
        s.reset(raised(q0, 0.01), v0)
        cmd = pd_hold(solo, 5.0, 0.1)
        out = []
        for _ in range(800):
            s.step(cmd)
            out.append(np.concatenate([s.q, s.v, s.contact_forces.ravel(),
                                       s.applied_torque]))
        logs.append(np.array(out))
    np.testing.assert_allclose(logs[0], logs[1], rtol=0, atol=1e-9)


def test_tick_means_of_compiled_and_numpy_paths_agree(solo):
    out = []
    for kernel in ("numba", "numpy"):
        s = sim.Simulator(solo, kernel=kernel)
        s.reset(raised(s.default_configuration(), 0.004))
        s.set_command(pd_hold(solo, 5.0, 0.1))
        rows = []
        for _ in range(40):
            s.advance(4)
            rows.append(np.concatenate([s.tick_force.ravel(), s.tick_tau,
                                        s.tick_contact.astype(float)]))
        out.append(np.array(rows))
    assert out[0][:, -4:].any() and not out[0][:4, -4:].all()  # touchdown inside the run
    np.testing.assert_allclose(out[0], out[1], rtol=0, atol=1e-9)


def test_jacobian_mapping_equals_pinocchio_external_forces(go1):
    """``J_lin^T F + J_ang^T (c x F)`` from data.J gives the same ABA as Pinocchio's fext
    with the force applied at the contact point (random state, points and forces)."""
    import pinocchio as pin

    from quadwbc.sim.dynamics import TreeDynamics

    rng = np.random.default_rng(0)
    m = go1.model
    dyn = TreeDynamics(go1)
    q = pin.randomConfiguration(m, -np.ones(go1.nq), np.ones(go1.nq))
    v = rng.normal(size=go1.nv)
    P = dyn.update(q).copy()
    C = P + rng.normal(scale=0.02, size=(4, 3))
    F = rng.normal(scale=20.0, size=(4, 3))
    d = go1.new_data()
    pin.forwardKinematics(m, d, q, v)
    fext = pin.StdVec_Force()
    for _ in range(m.njoints):
        fext.append(pin.Force.Zero())
    for i, f in enumerate(go1.foot_frame_ids):
        j = m.frames[f].parentJoint
        fext[j] = fext[j] + d.oMi[j].actInv(pin.Force(F[i], np.cross(C[i], F[i])))
    a_ref = pin.aba(m, d, q, v, np.zeros(go1.nv), fext)
    a = dyn.acceleration(q, v, dyn.generalized_force(C, F).copy())
    np.testing.assert_allclose(a, a_ref, atol=1e-10)
    # and the material-point velocities equal Pinocchio's frame velocities moved to c
    pin.updateFramePlacements(m, d)
    V = dyn.point_velocities(v, C)
    for i, f in enumerate(go1.foot_frame_ids):
        nu = pin.getFrameVelocity(m, d, f, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(V[i], nu.linear + np.cross(nu.angular, C[i] - P[i]),
                                   atol=1e-12)
