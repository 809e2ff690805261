"""The stacked problem equals the sum of its parts; its shape never changes."""

import numpy as np
from wbc_helpers import readings_for

from quadwbc import wbc


def _build(controller, t, q, v):
    c = controller
    c.state.update(q, v)
    c.ctx.t = t
    c.ctx.ref = c.reference.sample(t)
    c.blender.update(t)
    return c.builder.build(c.ctx)


def test_hessian_is_sum_of_weighted_task_rows(solo12, solo12_trot_reference):
    c = wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=solo12_trot_reference)
    ref = solo12_trot_reference
    shapes = set()
    seen_swing = False
    for t in (0.0, 0.05, 0.2, 0.31, 0.45):
        s = ref.sample(t)
        p = _build(c, t, s.q, s.v)
        B = c.builder
        sw = B.s * B.w  # registration weight x row weight
        H = B.T.T @ (sw[:, None] * B.T)
        g = -B.T.T @ (sw * B.t)
        np.testing.assert_allclose(p.H, H, atol=1e-9 * np.abs(H).max())
        np.testing.assert_allclose(p.g, g, atol=1e-9 * max(1.0, np.abs(g).max()))
        shapes.add((p.n, p.n_eq, p.n_in))
        # swing feet: f_i = 0 as equality rows, their friction/normal rows unbounded;
        # stance feet: f_z in [s f_min, s f_max], facets <= 0, J_i v̇ = -J̇_i v
        rows = p.in_rows["normal_force"]
        stance = c.blender.stance
        swing = ~stance
        seen_swing |= bool(swing.any())
        assert np.all(p.u[rows][swing] >= 1e20) and np.all(p.l[rows][swing] <= -1e20)
        s_act = c.blender.activation[stance]
        np.testing.assert_array_equal(p.u[rows][stance], s_act * c.config.contact.f_max_per_weight
                                      * c.weight)
        fr = p.in_rows["friction"]
        k = c.config.friction.facets
        np.testing.assert_array_equal(p.u[fr].reshape(4, k)[swing], 1e20)
        np.testing.assert_array_equal(p.u[fr].reshape(4, k)[stance], 0.0)
        A = p.A[p.eq_rows["stance_feet"]].reshape(4, 3, p.n)
        b = p.b[p.eq_rows["stance_feet"]].reshape(4, 3)
        for i in range(4):
            f_cols = np.zeros((3, p.n))
            f_cols[:, p.layout.force(i)] = np.eye(3)
            if swing[i]:
                np.testing.assert_array_equal(A[i], f_cols)
                np.testing.assert_array_equal(b[i], 0.0)
            else:
                np.testing.assert_array_equal(A[i, :, :18], c.state.J_feet[i])
                np.testing.assert_array_equal(A[i, :, 18:], 0.0)
                np.testing.assert_array_equal(b[i], -c.state.dJv_feet[i])
        # the fallback gets the swing feet's bounds back: f_z <= 0 and inside the pyramid
        l_fb, u_fb = c.builder.fallback_bounds()
        np.testing.assert_array_equal(u_fb[rows][swing], 0.0)
        np.testing.assert_array_equal(l_fb[rows], 0.0)
        np.testing.assert_array_equal(u_fb[fr], 0.0)
    assert shapes == {(18 + 12, 6 + 12, 4 * 4 + 4 + 12)}
    assert seen_swing


def test_dynamics_rows_make_rnea_base_residual_vanish(solo12, solo12_trot_reference):
    """Any x meeting the floating-base rows gives RNEA torques with zero base wrench."""
    c = wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=solo12_trot_reference)
    s = solo12_trot_reference.sample(0.1)
    p = _build(c, 0.1, s.q, s.v)
    rows = p.eq_rows["floating_base"]
    rng = np.random.default_rng(0)
    x = rng.standard_normal(p.n)
    # project onto A_fb x = b_fb by fixing the base accelerations
    A, b = p.A[rows], p.b[rows]
    x[:6] = np.linalg.solve(A[:, :6], b - A[:, 6:] @ x[6:])
    tau = c.inverse_dynamics.compute(c.state, x[:18], x[18:].reshape(4, 3))
    np.testing.assert_allclose(tau[:6], 0.0, atol=1e-9)


def test_problem_copy_is_independent(standing_controller, solo12):
    c = standing_controller
    c(0.0, readings_for(solo12.q_nominal, np.zeros(solo12.nv)))
    snap = c.builder.problem.copy()
    q = solo12.q_nominal.copy()
    q[2] -= 0.01
    c(0.001, readings_for(q, np.zeros(solo12.nv)))
    assert not np.allclose(snap.g, c.builder.problem.g)
