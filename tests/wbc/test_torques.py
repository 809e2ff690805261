"""Torques by RNEA: the fast form equals RNEA with Pinocchio external forces."""

import numpy as np
from wbc_helpers import random_state

from quadwbc.wbc import InverseDynamics, RobotState


def test_rnea_forms_agree_with_equations_of_motion(solo12):
    rng = np.random.default_rng(11)
    st = RobotState(solo12)
    inv = InverseDynamics(solo12)
    for _ in range(5):
        q, v = random_state(solo12, rng)
        dv = rng.standard_normal(solo12.nv)
        f = rng.standard_normal((4, 3)) * 10.0
        st.update(q, v)
        tau_fast = inv.compute(st, dv, f).copy()
        tau_fext = inv.compute_with_external_forces(st, dv, f).copy()
        tau_eom = st.M @ dv + st.h - st.J_stack.T @ f.reshape(12)
        np.testing.assert_allclose(tau_fast, tau_fext, atol=1e-9)
        np.testing.assert_allclose(tau_fast, tau_eom, atol=1e-9)


def test_static_stance_torques_balance_gravity(solo12):
    """Standing still with weight shared equally: base wrench residual is zero."""
    from quadwbc import wbc

    ref = wbc.standing_reference(solo12)
    st = RobotState(solo12)
    st.update(solo12.q_nominal, np.zeros(solo12.nv))
    tau = InverseDynamics(solo12).compute(st, np.zeros(solo12.nv), ref.f_feet[0])
    np.testing.assert_allclose(tau[:6], 0.0, atol=1e-9)
    np.testing.assert_allclose(ref.f_feet[0, :, 2].sum(), solo12.mass * 9.81, rtol=1e-12)
