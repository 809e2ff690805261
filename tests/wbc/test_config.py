"""WBCConfig composes one dataclass per task; its flat keywords stay the caller's API."""

import pytest

from quadwbc import wbc
from quadwbc.wbc.config import SHORTCUTS

#: The defaults of the flat WBCConfig before it was split per task (literal, not derived).
OLD_FLAT_DEFAULTS = {
    "mu": 0.6, "friction_margin": 0.1, "friction_facets": 4, "f_min_per_weight": 0.01,
    "f_max_per_weight": 2.0, "contact_mode": "hard", "w_contact": 1e3, "blend_time": 0.02,
    "allow_flight_phase": False, "base_kp_lin": 400.0, "base_kd_lin": 40.0,
    "base_kp_ang": 200.0, "base_kd_ang": 28.0, "base_max_position_error_per_leg_length": 0.05,
    "base_max_horizontal_acceleration_per_g": None, "swing_kp": 900.0, "swing_kd": 60.0,
    "posture_kp": 50.0, "posture_kd": 14.0, "foothold_kp": 1.0, "foothold_kv": None,
    "foothold_max_offset_per_leg_length": 0.5, "foothold_deadband_position": None,
    "foothold_deadband_velocity": None, "w_base_lin": 10.0, "w_base_ang": 10.0,
    "w_swing": 10.0, "w_posture": 0.05, "w_force": 1e-2, "w_reg_dv": 1e-5, "w_reg_f": 1e-5,
    "tau_max": None, "solver": "daqp-reduced", "eps_abs": 1e-7, "max_iter": 200,
    "fallback_slack_weight": 1e4, "closure_omega": 20.0,
}


def test_flat_keywords_set_and_read_their_part():
    c = wbc.WBCConfig(mu=0.5, friction_margin=0.2, swing_kp=600.0, solver="daqp",
                      w_base_ang=20.0, tau_max=(2.0,) * 12)
    assert c.friction == wbc.FrictionConfig(mu=0.5, margin=0.2)
    assert (c.mu, c.friction_margin, c.mu_effective) == (0.5, 0.2, 0.5 * 0.8)
    assert c.swing_foot.kp == c.swing_kp == 600.0
    assert c.qp.name == c.solver == "daqp"
    assert c.base_pose.w_orientation == c.w_base_ang == 20.0
    assert c.torque_limits.tau_max == c.tau_max == (2.0,) * 12
    # every shortcut reads back the default of the old flat config
    d = wbc.WBCConfig()
    assert set(OLD_FLAT_DEFAULTS) == set(SHORTCUTS)
    for flat, value in OLD_FLAT_DEFAULTS.items():
        assert getattr(d, flat) == value, flat


def test_parts_and_shortcuts_compose():
    c = wbc.WBCConfig(swing_foot=wbc.SwingFootConfig(kp=500.0, kd=40.0), swing_kd=45.0)
    assert (c.swing_foot.kp, c.swing_foot.kd) == (500.0, 45.0)
    assert wbc.WBCConfig(posture=wbc.PostureConfig(weight=0.1)).w_posture == 0.1
    assert wbc.WBCConfig() == wbc.WBCConfig(friction=wbc.FrictionConfig())


def test_bad_values_are_named_as_written():
    with pytest.raises(wbc.WBCConfigError, match=r"swing_kp: must be a finite number >= 0"):
        wbc.WBCConfig(swing_kp=-1.0)
    with pytest.raises(wbc.WBCConfigError, match=r"^wbc: kp: must be a finite number >= 0"):
        wbc.SwingFootConfig(kp=-1.0)
    with pytest.raises(wbc.WBCConfigError, match=r"w_swin: is not a WBCConfig field"):
        wbc.WBCConfig(w_swin=1.0)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        _ = wbc.WBCConfig().nope
