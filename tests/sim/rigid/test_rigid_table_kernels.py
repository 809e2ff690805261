"""The table kernels of the rigid step against the per-argument kernels and numpy twins."""

import numpy as np

from quadwbc import sim
from quadwbc.models import Command
from quadwbc.sim.rigid.frames import frames_table, write_frames, write_frames_table
from quadwbc.sim.rigid.kernels import add_impulse_acceleration, impulse_step


def _placements(rng):
    """Four random joint placements (F-ordered rotations, as Pinocchio's views)."""
    Rs, ps = [], []
    for _ in range(4):
        Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        Rs.append(np.asfortranarray(Q))
        ps.append(rng.normal(size=3))
    return tuple(Rs), tuple(ps)


def test_write_frames_table_writes_what_write_frames_writes_and_flags_mu():
    rng = np.random.default_rng(7)
    n = rng.normal(size=(4, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    c = rng.normal(size=(4, 3))
    joint_R, joint_p = _placements(rng)
    outs = []
    for _ in range(2):
        views = tuple(tuple(np.asfortranarray(np.zeros((3, 3))) if k % 2 == 0 else np.zeros(3)
                            for _ in range(4)) for k in range(4))
        outs.append((views, np.zeros((4, 3, 3))))
    (v1, R1), (v2, R2) = outs
    write_frames(n, c, joint_R, joint_p, *v1, R1)
    tab = frames_table(joint_R, joint_p, *v2, R2)
    mu = np.array([0.8, 0.8, 0.5, 0.8])
    assert write_frames_table(n, c, tab.table, mu, np.full(4, np.nan))  # unset: changed
    assert not write_frames_table(n, c, tab.table, mu, mu.copy())
    assert write_frames_table(n, c, tab.table, mu, np.array([0.8, 0.8, 0.8, 0.8]))
    np.testing.assert_array_equal(R1, R2)
    for a, b in zip(v1, v2):
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x, y)
    for i in range(4):  # frame 1 is the contact frame: its third axis the normal
        np.testing.assert_allclose(R2[i][:, 2], n[i], atol=1e-15)


def test_impulse_step_adopts_impulses_maps_them_and_measures_the_cone():
    rng = np.random.default_rng(8)
    J, tau = rng.normal(size=(12, 18)), rng.normal(size=18)
    lam = np.abs(rng.normal(size=12))
    lam[2::3] += 1.0
    lam[9] = 5.0  # foot 3 outside its cone: |lam_t| = |(5, lam_10)| > mu lam_n
    mu = np.full(4, 0.8)
    flat, out = np.zeros(12), np.zeros(18)
    violation = impulse_step(lam, J, flat, mu, out)
    np.testing.assert_array_equal(flat, lam)
    np.testing.assert_allclose(out, J.T @ lam, rtol=1e-13)
    a, dv = tau.copy(), rng.normal(size=18)
    add_impulse_acceleration(a, dv, 5e-4)
    np.testing.assert_allclose(a, tau + dv / 5e-4, rtol=1e-13)
    L = lam.reshape(4, 3)
    twin = max(0.0, *(np.hypot(L[:, 0], L[:, 1]) - mu * L[:, 2]), *(-L[:, 2]))
    assert violation > 0.0 and abs(violation - twin) < 1e-14


def test_rigid_robot_stands_on_its_weight_through_the_fused_step(solo):
    s = sim.Simulator(solo, physics_dt=5e-4, contact="rigid", joint_friction=False)
    assert s._fused_step is not None
    cmd = Command(tau=np.zeros(solo.nj), q_des=solo.q_nominal[7:].copy(), kp=np.full(solo.nj, 5.0),
                  kd=np.full(solo.nj, 0.1))
    for _ in range(1500):
        s.step(cmd)
    assert abs(s.contact_forces[:, 2].sum() - solo.weight) < 1e-3 * solo.weight
