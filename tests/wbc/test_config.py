"""WBCConfig composes one dataclass per task; its flat keywords stay the caller's API."""

import pytest

from quadwbc import wbc
from quadwbc.wbc.config import SHORTCUTS


def test_flat_keywords_set_and_read_their_part():
    c = wbc.WBCConfig(mu=0.5, friction_margin=0.2, swing_kp=600.0, solver="daqp",
                      w_base_ang=20.0, tau_max=(2.0,) * 12)
    assert c.friction == wbc.FrictionConfig(mu=0.5, margin=0.2)
    assert (c.mu, c.friction_margin, c.mu_effective) == (0.5, 0.2, 0.5 * 0.8)
    assert c.swing_foot.kp == c.swing_kp == 600.0
    assert c.qp.name == c.solver == "daqp"
    assert c.base_pose.w_orientation == c.w_base_ang == 20.0
    assert c.torque_limits.tau_max == c.tau_max == (2.0,) * 12
    # every shortcut reads back its default
    d = wbc.WBCConfig()
    for flat, (part, name) in SHORTCUTS.items():
        assert getattr(d, flat) == getattr(getattr(d, part), name)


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
