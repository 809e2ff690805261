"""The MPC controller closed loop, blind, over the whole time each claim needs.

Each run is a ``quad sim`` scenario (``ScenarioOptions``) of solo12 at the 1.5 Hz trot,
on the simulator's true state (``TRUTH_STATE``; the estimated state:
``test_mpc_sensed.py``, and the slopes here);
"recovered" means every gait-period mean of the planar velocity within 0.1 m/s of the
command from 2 s after the push to the end of the run (no drift after).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from mpc_runs import assert_recovered, mean_last, run_mpc

from quadwbc import sim
from quadwbc.sim.app.errors import ScenarioError
from quadwbc.sim.app.options import ScenarioOptions
from quadwbc.sim.app.scenario import run_scenario
from quadwbc.sim.payload import Payload


def _run(**kw):
    """On the simulator's true state, checked upright within 45° every 20 ticks."""
    return run_mpc(truth=True, tilt_deg=45.0, every=20, **kw)


def test_trot_tracks_the_speed_and_replans_at_50_hz():
    res, v = _run(duration=8.0)
    mean = mean_last(res, v)
    assert abs(mean[0] - 0.3) <= 0.03 and abs(mean[1]) <= 0.03
    log = res.log
    names = log.diagnostic_names
    replans = log.diagnostics[-1, names.index("mpc_replans")]
    assert abs(replans - 50 * 8.0) <= 2
    assert log.diagnostics[-1, names.index("mpc_fallbacks")] == 0


@pytest.mark.parametrize("direction, dv", [((0.0, 1.0), 0.5), ((0.0, 1.0), 1.0),
                                           ((1.0, 0.0), 1.0), ((-1.0, 0.0), 1.0)],
                         ids=["lateral 0.5", "lateral 1.0", "forward 1.0", "backward 1.0"])
def test_push_is_recovered_without_drift(direction, dv):
    """The README's lateral push (Δv 0.5 m/s, which the fixed-reference WBC does not
    survive) and Δv = 1 m/s lateral, forward and backward. Margins measured on this
    controller: lateral 0.4–1.0 m/s recover and 1.1 falls; backward 0.8–1.2 and forward
    0.9–1.1 recover."""
    f = dv * 2.5 / 0.1  # impulse = Δv · m over 0.1 s (solo12: 2.5 kg)
    res, v = _run(duration=10.0, pushes=(sim.Push(3.0, 0.1, (direction[0] * f,
                                                             direction[1] * f, 0.0)),))
    assert_recovered(res, v, t_from=5.1)


def test_unknown_payload_of_half_the_mass_keeps_the_height():
    res, _ = _run(duration=8.0, payload=Payload(0.5 * 2.4955))
    z = res.log.q[res.log.t > 3.0, 2]
    assert abs(z.mean() - res.scenario.robot.base_height_nominal) <= 0.02


@pytest.mark.parametrize("slope_deg", [20.0, -20.0], ids=["up", "down"])
def test_blind_20_degree_slope_with_the_base_pitched_like_the_ground(slope_deg):
    """On the default estimate (realistic sensors, 1 tick latency; the invariant EKF off
    level ground: no flat-ground rows, roll and pitch from the IMU unit's attitude)."""
    res, v = run_mpc(tilt_deg=45.0, every=20, duration=8.0,
                     terrain=f"slope:slope_deg={slope_deg:g}")
    pitch = [pin.rpy.matrixToRpy(pin.Quaternion(q[3:7]).matrix())[1]
             for q in res.log.q[res.log.t > 3.0]]
    assert abs(np.degrees(np.mean(pitch)) + slope_deg) < 5.0  # up: nose up, negative pitch
    assert mean_last(res, v)[0] > 0.2


def test_yaw_command_is_tracked():
    res, v = _run(duration=8.0, speed=(0.3, 0.0, 0.5))
    mean = mean_last(res, v)
    assert abs(mean[0] - 0.3) <= 0.03 and abs(mean[2] - 0.5) <= 0.05


def test_a_gait_schedule_stand_trot_walk_trot_stand_runs_without_a_fall():
    """Gait changes with continuous phase and speed changes (the schedule through a
    pace, a line support on one side: tests/sim/app/test_mpc_gaits.py)."""
    res, v = _run(duration=12.0, commands="0:0,0,0:stand;1:0.2,0,0:trot;4:0.2,0,0:walk;"
                  "7:0.3,0,0:trot;10:0,0,0:stand")
    log = res.log
    names = log.diagnostic_names
    f = log.diagnostics[:, names.index("gait_frequency")]
    assert f[log.t < 0.9].max() == 0.0 and f[(log.t > 2) & (log.t < 9)].min() > 0
    # standing at the end: every foot down, at rest
    assert np.all(log.contact[-50:])
    assert np.abs(v[-100:, :2]).max() < 0.05


@pytest.mark.parametrize("commands, message", [
    ("0:0,0,0:stand;1:0.3,0,0:gallop", r"unknown gait 'gallop'"),
    ("0:0,0,0:stand;2:0.3,0,0:trot;1:0,0,0:stand", r"not after the previous step's 2 s"),
    ("0:0,0,0:stand;1:9,0,0:trot", r"exceeds the legs' reach; allowed 0"),
])
def test_bad_schedules_are_refused_before_the_run(commands, message):
    with pytest.raises(ScenarioError, match=message):
        run_scenario(ScenarioOptions(controller="mpc", commands=commands, duration=1.0),
                     progress=False)


def test_contradictions_are_refused(tmp_path):
    with pytest.raises(ScenarioError, match=r"--commands needs --controller mpc"):
        ScenarioOptions(controller="wbc", commands="0:0,0,0:stand")
    ref = tmp_path / "ref.npz"
    from quadwbc import models
    from quadwbc.wbc import standing_reference
    standing_reference(models.load("solo12")).save(ref)
    with pytest.raises(ScenarioError, match=r"--reference cannot be used with --controller mpc"):
        ScenarioOptions(controller="mpc", reference_path=str(ref))
