"""sim.analysis.force_tracking: the run's ground forces against the reference's force plan."""

from __future__ import annotations

import numpy as np
import pytest

from quadwbc import models
from quadwbc.sim.analysis.force_tracking import force_tracking
from quadwbc.sim.errors import SimError
from quadwbc.trajopt import GaitSchedule
from quadwbc.trajopt.heuristic import generate

DT = 1e-3


@pytest.fixture(scope="module")
def reference():
    robot = models.load("solo12")
    return generate(robot, GaitSchedule.named("trot", 1.5), speed=(0.3, 0.0, 0.0),
                    duration=1 / 1.5, dt=0.01)


def _planned(reference, t):
    return np.array([reference.sample(tk + 0.5 * DT).f_feet for tk in t])


def test_the_plan_itself_has_no_error_and_whole_cycles_balance_the_weight(reference):
    t = np.arange(0.0, 2.2, DT)  # beyond the one-cycle horizon: periodic extension
    weight = models.load("solo12").mass * 9.81
    ft = force_tracking(t, _planned(reference, t), DT, reference, weight, t_start=0.1)
    assert ft.rms_error < 1e-12 and ft.peak_error < 1e-12
    assert ft.t_end - ft.t_start == pytest.approx(3 / 1.5)  # three whole gait cycles
    assert ft.mean_total_normal_ref == pytest.approx(weight, rel=1e-3)
    assert ft.mean_total_normal_sim == ft.mean_total_normal_ref


def test_an_offset_on_one_foot_is_measured_as_such(reference):
    t = np.arange(0.0, 1.4, DT)
    f = _planned(reference, t)
    f[:, 0, 2] += 1.0  # LF pushes 1 N more
    ft = force_tracking(t, f, DT, reference, 24.5)
    np.testing.assert_allclose(ft.rms_error_per_leg, [1.0, 0.0, 0.0, 0.0], atol=1e-12)
    assert ft.rms_error == pytest.approx(0.5) and ft.rms_error_normal == pytest.approx(0.5)
    assert ft.mean_total_normal_sim - ft.mean_total_normal_ref == pytest.approx(1.0)
    assert "RMS error 0.50 N per foot (2.0 % of m g)" in ft.format()


def test_empty_windows_give_none_and_bad_input_one_clear_error(reference):
    assert force_tracking(np.zeros(0), np.zeros((0, 4, 3)), DT, reference, 24.5) is None
    t = np.arange(0.0, 0.1, DT)
    assert force_tracking(t, _planned(reference, t), DT, reference, 24.5, t_start=5.0) is None
    with pytest.raises(SimError, match=r"expected t \(n,\) and f_contact \(n, 4, 3\)"):
        force_tracking(t, np.zeros((len(t), 3)), DT, reference, 24.5)
    with pytest.raises(SimError, match="control_dt and weight must be > 0"):
        force_tracking(t, _planned(reference, t), 0.0, reference, 24.5)
