"""FeltGround: plane fit to touchdowns, its normal, attitude and the nearest-contact height."""

import math

import numpy as np
import pytest

from quadwbc.trajopt.errors import InvalidPlannerParameter
from quadwbc.trajopt.mpc import FeltGround

FLAT = np.array([[0.2, 0.15, 0.0], [0.2, -0.15, 0.0], [-0.2, 0.15, 0.0], [-0.2, -0.15, 0.0]])


def on_plane(xy, a, b, c):
    return np.column_stack([xy, a + b * xy[:, 0] + c * xy[:, 1]])


def test_recovers_a_tilted_plane_from_noise_free_touchdowns():
    rng = np.random.default_rng(5)
    a, b, c = 0.03, 0.2, -0.1
    g = FeltGround(FLAT, ridge=0.0)
    g_ridge = FeltGround(FLAT)
    for k in range(8):
        leg = k % 4
        xy = FLAT[leg, :2] + rng.uniform(-0.05, 0.05, 2) + [0.1 * k, 0.0]
        p = on_plane(xy[None], a, b, c)[0]
        g.update_touchdown(leg, p)
        g_ridge.update_touchdown(leg, p)
    np.testing.assert_allclose(g.coefficients, [a, b, c], atol=1e-12)
    n = np.array([-b, -c, 1.0]) / math.sqrt(1 + b * b + c * c)
    np.testing.assert_allclose(g.normal(), n, atol=1e-12)
    np.testing.assert_allclose(g_ridge.coefficients[1:], [b, c], rtol=2e-2)  # the ridge bias
    assert g.height(1.0, 2.0) == pytest.approx(a + b + 2 * c)


def test_a_20_degree_slope_has_the_tilted_normal_and_pitch():
    s = math.tan(math.radians(20.0))
    g = FeltGround(on_plane(FLAT[:, :2], 0.0, s, 0.0), ridge=0.0)
    np.testing.assert_allclose(g.normal(), [-math.sin(math.radians(20)), 0.0,
                                            math.cos(math.radians(20))], atol=1e-12)
    pitch, roll = g.pitch_roll_for_yaw(0.0)
    assert pitch == pytest.approx(-math.radians(20.0)) and roll == pytest.approx(0.0)
    pitch, roll = g.pitch_roll_for_yaw(math.pi / 2)  # facing +y: the slope rises to the right
    assert pitch == pytest.approx(0.0, abs=1e-12) and roll == pytest.approx(-math.radians(20))
    for yaw in (0.3, 2.0, -1.2):  # the base z axis is the normal
        pitch, roll = g.pitch_roll_for_yaw(yaw)
        cy, sy, cp, sp, cr, sr = (f(x) for x in (yaw, pitch, roll) for f in (math.cos, math.sin))
        z_axis = np.array([cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr])
        np.testing.assert_allclose(z_axis, g.normal(), atol=1e-12)


def test_recent_touchdowns_weigh_more_and_the_nearest_contact_sets_foothold_height():
    g = FeltGround(FLAT, memory=2, decay=0.5, local_radius=0.1)
    step = FLAT[0] + [0.1, 0.0, 0.05]  # LF steps onto a 5 cm block
    g.update_touchdown(0, step)
    assert 0.0 < g.height(*step[:2]) < 0.05  # the plane averages the step
    assert g.foothold_height(*step[:2]) == pytest.approx(0.05)  # the nearest contact
    far = g.foothold_height(-1.0, -1.0)
    assert far == pytest.approx(g.height(-1.0, -1.0), abs=1e-9)
    np.testing.assert_allclose(g.project(np.array([*step[:2], 9.0])), step)
    g.update_touchdown(0, step)  # the older flat touchdown of LF now weighs a quarter
    assert g.height(*step[:2]) > 0.0


def test_bad_inputs_are_refused():
    with pytest.raises(InvalidPlannerParameter, match="4x3"):
        FeltGround(np.zeros((3, 3)))
    with pytest.raises(InvalidPlannerParameter, match="decay"):
        FeltGround(FLAT, decay=0.0)
    with pytest.raises(InvalidPlannerParameter, match="memory"):
        FeltGround(FLAT, memory=0)
    with pytest.raises(InvalidPlannerParameter, match="ridge"):
        FeltGround(FLAT, ridge=-1.0)
    with pytest.raises(InvalidPlannerParameter, match="local_radius"):
        FeltGround(FLAT, local_radius=math.nan)
    with pytest.raises(InvalidPlannerParameter, match="not finite"):
        FeltGround(FLAT).update_touchdown(0, [0.0, math.inf, 0.0])


def test_observe_records_rising_contact_edges_only():
    g = FeltGround(FLAT, ridge=0.0)
    lifted = np.array([False, True, True, False])
    g.observe(lifted, FLAT)
    assert g.n_touchdowns == 0
    raised = FLAT + [0.0, 0.0, 0.02]
    g.observe(np.ones(4, bool), raised)
    g.observe(np.ones(4, bool), raised + 1.0)  # still down: nothing new
    assert g.n_touchdowns == 2
    assert g.height(0.2, 0.0) > 0.0
