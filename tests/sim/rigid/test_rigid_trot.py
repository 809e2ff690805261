"""The WBC trotting 10 s on rigid contact (``quad sim --contact rigid``) on solo12, go1 and
bionic16: no fall, base height within ±2 cm of nominal, roll and pitch within ±5°, speed
within ±20 % of the command, and every contact force of the log inside the exact cone."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from quadwbc.sim.analysis.heading import heading_velocity
from quadwbc.sim.app.options import ScenarioOptions
from quadwbc.sim.app.scenario import run_scenario


@pytest.mark.parametrize("robot", ["solo12", "go1", "bionic16"])
def test_wbc_trots_ten_seconds_on_rigid_contact(robot):
    opt = ScenarioOptions(robot=robot, contact="rigid", duration=10.0)
    res = run_scenario(opt, progress=False)
    assert res.diverged is None, res.summary.stop_reason
    log = res.log
    assert log.stop_reason == "completed" and log.t[-1] >= 10.0 - 2e-3
    assert log.metadata["contact"] == "rigid"
    h_nom = res.scenario.robot.base_height_nominal
    late = log.t > opt.stand_time + opt.ramp_time + 0.5
    assert np.all(np.abs(log.q[:, 2] - h_nom) <= 0.02)
    rpy = np.array([pin.rpy.matrixToRpy(pin.Quaternion(q[3:7]).matrix()) for q in log.q])
    assert np.all(np.abs(rpy[:, :2]) <= math.radians(5.0))
    v = heading_velocity(log.q, log.v)[late]
    assert abs(v[:, 0].mean() - 0.3) <= 0.2 * 0.3
    # every tick-mean contact force (a mean of in-cone forces: in the cone) on flat ground
    mu = res.scenario.simulator.surface.mu
    f = log.f_contact.reshape(-1, 3)
    f_t = np.hypot(f[:, 0], f[:, 1])
    assert np.all(f[:, 2] >= 0.0)
    assert np.all(f_t <= mu * f[:, 2] * (1 + 1e-9) + 1e-9)
    stats = log.metadata["contact_solver"]
    assert stats["solves"] == 20000
    assert stats["max_cone_violation_ns"] < 1e-12
    assert stats["non_converged"] <= 0.001 * stats["solves"]  # counted, rare


def test_wbc_climbs_a_slope_on_rigid_contact():
    """solo12 up a 5° slope (the planner told the terrain), 6 s: completed, upright, at
    the commanded speed, every tick's force in the cone about the slope's normal.

    On the default estimate (the invariant EKF: off level ground its roll and pitch from the
    IMU unit's attitude, no flat-ground rows; before the level test the linear filter's
    flat-ground rows made the WBC fall here at 5.9 s)."""
    opt = ScenarioOptions(robot="solo12", contact="rigid", duration=6.0,
                          terrain="slope:slope_deg=5", terrain_known=True)
    res = run_scenario(opt, progress=False)
    assert res.diverged is None, res.summary.stop_reason
    log = res.log
    rpy = np.array([pin.rpy.matrixToRpy(pin.Quaternion(q[3:7]).matrix()) for q in log.q])
    assert np.all(np.abs(rpy[:, 0]) <= math.radians(5.0))
    # placed on the slope at its pitch (-5°), the WBC levels the base (-5.0..+0.4° measured):
    # within 5° of either
    assert np.all((rpy[:, 1] >= math.radians(-10.0)) & (rpy[:, 1] <= math.radians(5.0)))
    late = log.t > opt.stand_time + opt.ramp_time + 0.5
    assert abs(heading_velocity(log.q, log.v)[late, 0].mean() - 0.3) <= 0.2 * 0.3
    th = math.radians(5.0)
    n = np.array([-math.sin(th), 0.0, math.cos(th)])
    f = log.f_contact.reshape(-1, 3)
    f_n = f @ n
    f_t = np.linalg.norm(f - f_n[:, None] * n, axis=1)
    assert np.all(f_n >= 0.0) and np.all(f_t <= 0.8 * f_n * (1 + 1e-9) + 1e-9)
    assert log.metadata["contact_solver"]["max_cone_violation_ns"] < 1e-12
