"""Standing still: the MPC's forces carry the weight with no net moment."""

from __future__ import annotations

import numpy as np
import pytest
from _mpc_fixtures import solo12, standing_input

from quadwbc.trajopt.mpc import ConvexMPC, MPCSettings


@pytest.mark.parametrize("solver", ["proxsuite-dense", "proxsuite-sparse"])
def test_standing_forces_carry_the_weight_without_moment(solver):
    robot, body, x0, r = solo12()
    mpc = ConvexMPC(body, MPCSettings(solver=solver), robot.gravity)
    plan = mpc.solve(standing_input())
    assert plan.solved and not plan.fallback
    weight = body.mass_kg * 9.81
    # α‖u‖² trades weight support for force where a force moves few weighted states:
    # at the end of the horizon (the last force supports ~86 %); the first half of the
    # horizon carries the weight within 1e-3, the applied (first) force within 1e-5
    for k, f in enumerate(plan.forces_world[:8]):
        tol = 1e-5 if k == 0 else 1e-3
        np.testing.assert_allclose(f.sum(axis=0), [0.0, 0.0, weight], atol=tol * weight)
        np.testing.assert_allclose(np.cross(r, f).sum(axis=0), 0.0, atol=1e-6 * weight)
    # the feet are placed symmetrically about the COM (solo12 nominal): a quarter each
    np.testing.assert_allclose(plan.forces_world[0, :, 2], weight / 4, rtol=2e-2)
    # and the predicted states stay at the reference
    np.testing.assert_allclose(plan.states[:9], np.tile(x0, (9, 1)), atol=1e-5)
