import inspect
import math

import numpy as np
import pytest

from quadwbc import models, sim
from quadwbc.sim.app import (
    ScenarioError,
    ScenarioOptions,
    build_scenario,
    parse_terrain,
    run_scenario,
)
from quadwbc.trajopt import GaitSchedule, TrajoptError
from quadwbc.trajopt.heuristic import generate


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"robot": "spot"}, r"unknown robot 'spot'; available: solo12, .*go1"),
        ({"gait": "gallop"}, r"unknown gait 'gallop'; available: trot, pace, bound, walk"),
        ({"frequency": 0.0}, r"frequency must be > 0 Hz"),
        ({"duty_factor": 1.2}, r"duty factor must lie in \(0, 1\)"),
        ({"speed": (0.3, float("nan"), 0.0)}, r"speed must be vx or vx,vy,yaw_rate"),
        ({"duration": -1.0}, r"duration must be > 0 s"),
        ({"stand_time": -0.1}, r"stand_time must be >= 0 s"),
        ({"surface": "mud"}, r"unknown surface 'mud'; available: fivebar-paper, hard, soft, ice"),
        ({"controller": "lqr"}, r"unknown controller 'lqr'; available: wbc, mpc, rnea-pd"),
        ({"integrator": "leapfrog"}, r"unknown integrator 'leapfrog'"),
        ({"gait": "stand"}, r"gait 'stand' cannot move"),
        ({"reference_path": "/nonexistent/ref.npz"}, r"reference file .* does not exist"),
        ({"out": "/nonexistent_dir/run.npz"}, r"directory '/nonexistent_dir' does not exist"),
    ],
)
def test_bad_options_are_one_clear_line(kwargs, message):
    with pytest.raises((ScenarioError, TrajoptError), match=message) as e:
        ScenarioOptions(**kwargs)
    assert "\n" not in str(e.value)
    assert isinstance(e.value, (sim.SimError, TrajoptError))


def test_out_is_a_directory(tmp_path):
    with pytest.raises(ScenarioError, match="is a directory"):
        ScenarioOptions(out=str(tmp_path))


def test_push_after_the_end_and_bad_terrain():
    with pytest.raises(ScenarioError, match="starts after the run ends"):
        ScenarioOptions(duration=1.0, pushes=(sim.Push(2.0, 0.1, (0.0, 1.0, 0.0)),))
    with pytest.raises(sim.UnknownTerrain, match="unknown"):
        ScenarioOptions(terrain="lava")
    with pytest.raises(ScenarioError, match="key=value"):
        parse_terrain("slope:5")
    with pytest.raises(ScenarioError, match="is not a number"):
        parse_terrain("slope:slope_deg=steep")
    t = parse_terrain("slope:slope_deg=5")
    assert t.height(1.0, 0.0) == pytest.approx(math.tan(math.radians(5)), rel=1e-6)


def test_reference_for_another_robot_is_rejected(tmp_path):
    from dataclasses import replace

    from quadwbc import models

    solo = models.load("solo12")
    ref = generate(solo, GaitSchedule.named("stand"), (0, 0, 0), duration=0.1, dt=0.05)
    path = tmp_path / "go1.npz"
    replace(ref, robot_name="go1").save(path)  # only the name matters for this check
    with pytest.raises(ScenarioError, match="made for 'go1', not 'solo12'; pass --robot go1"):
        ScenarioOptions(robot="solo12", reference_path=str(path))


def test_build_starts_at_rest_on_the_reference(tmp_path):
    opt = ScenarioOptions(controller="rnea-pd", duration=0.2)
    sc = build_scenario(opt)
    np.testing.assert_allclose(sc.q0, sc.reference.q[0])
    np.testing.assert_array_equal(sc.v0, 0.0)
    assert sc.reference.periodic  # steady last period after stand + ramp
    assert sc.reference.robot_name == "solo12"
    np.testing.assert_allclose(sc.simulator.q, sc.q0)


def test_saved_reference_is_tracked_from_its_first_state(tmp_path):
    from quadwbc import models

    solo = models.load("solo12")
    g = GaitSchedule.named("trot")
    ref = generate(solo, g, (0.2, 0, 0), duration=g.period, dt=0.02)
    path = tmp_path / "trot.npz"
    ref.save(path)
    sc = build_scenario(ScenarioOptions(reference_path=str(path), controller="rnea-pd",
                                        duration=0.2))
    np.testing.assert_allclose(sc.v0, ref.v[0])  # a moving start
    assert sc.reference.equals(ref)


def test_run_scenario_summary_matches_the_log(tmp_path):
    out = tmp_path / "run.npz"
    opt = ScenarioOptions(controller="rnea-pd", gait="stand", speed=(0, 0, 0),
                          duration=0.5, out=str(out))
    res = run_scenario(opt, progress=False)
    assert res.diverged is None and out.exists()
    s = res.summary
    log = sim.Log.load(out)
    assert s.stop_reason == "completed"
    assert s.duration == pytest.approx(0.5)
    assert s.base_height_range[0] == pytest.approx(log.q[:, 2].min())
    assert s.distance < 1e-3
    assert s.qp_failures == 0 and math.isnan(s.qp_time_median_us)
    np.testing.assert_allclose(s.peak_force, np.linalg.norm(log.f_contact, axis=-1).max(0))
    assert s.real_time_factor > 0
    text = s.format()
    for key in ("distance", "mean speed", "base height", "roll", "pitch",
                "peak ground force", "QP time", "QP failures", "real-time factor", str(out)):
        assert key in text


def test_divergence_is_returned_with_the_partial_log(tmp_path):
    out = tmp_path / "boom.npz"
    # a huge downward shove drives the base into the ground
    opt = ScenarioOptions(controller="rnea-pd", gait="stand", speed=(0, 0, 0), duration=1.0,
                          pushes=(sim.Push(0.05, 0.3, (0.0, 0.0, -2000.0)),), out=str(out))
    res = run_scenario(opt, progress=False)
    assert isinstance(res.diverged, sim.SimulationDiverged)
    assert res.summary.stop_reason.startswith("diverged")
    assert out.exists() and len(sim.Log.load(out)) == len(res.log)
    assert res.summary.duration < 1.0


def test_the_default_reference_is_blind_to_the_terrain():
    sc = build_scenario(ScenarioOptions(controller="rnea-pd", duration=3.0,
                                        terrain="steps:x_start=0.3"))
    flat = build_scenario(ScenarioOptions(controller="rnea-pd", duration=3.0))
    assert sc.reference.equals(flat.reference)


def test_terrain_run_gets_a_full_length_terrain_aware_reference():
    opt = ScenarioOptions(controller="rnea-pd", duration=3.0, terrain="steps:x_start=0.3",
                          terrain_known=True)
    sc = build_scenario(opt)
    ref = sc.reference
    assert not ref.periodic and ref.t[-1] >= opt.duration
    terrain = sc.simulator.terrain
    stance = ref.contact
    z_ground = np.array([[terrain.height(*p[:2]) for p in feet] for feet in ref.p_feet])
    expected = z_ground + sc.robot.foot_radius
    np.testing.assert_allclose(ref.p_feet[..., 2][stance], expected[stance], atol=1e-9)
    assert z_ground.max() > 0.0  # the feet do reach the first step within 3 s


class _FakeViewer:
    def __init__(self):
        self.calls = []

    def update(self, t, q, **overlays):
        self.calls.append((t, np.array(q), overlays))
        return True


def test_live_view_wrapper_draws_the_true_state_and_delegates():
    from quadwbc.sim.viz.live import LiveViewController

    sc = build_scenario(ScenarioOptions(controller="rnea-pd", gait="stand", speed=(0, 0, 0),
                                        duration=0.05))
    viewer = _FakeViewer()
    wrapped = LiveViewController(sc.controller, sc.simulator, viewer, sc.reference)
    log = sim.run(sc.simulator, wrapped, 0.05, 1e-3, progress=False)
    assert len(viewer.calls) == len(log) == 50
    t, q, overlays = viewer.calls[10]
    np.testing.assert_array_equal(q, log.q[10])
    assert set(overlays) == {"f_contact", "contact", "p_feet_target", "q_base_ref"}
    assert log.diagnostic_names == tuple(sc.controller.diagnostics())
    # the run loop's protocols hold on the wrapper itself (Python >= 3.12 checks them
    # statically, past __getattr__)
    assert inspect.getattr_static(wrapped, "diagnostic_names") == sc.controller.diagnostic_names
    assert isinstance(wrapped, models.DiagnosedController)


def test_bad_viz_port():
    with pytest.raises(ScenarioError, match="viz port must be in 1..65535"):
        ScenarioOptions(viz=True, viz_port=70000)
