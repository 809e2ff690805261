"""What the controller is told apart from the truth: the assumed mu, the unknown payload."""

import math

import numpy as np
import pytest
from sim_helpers import pd_hold

from quadwbc import sim
from quadwbc.sim.app import ScenarioError, ScenarioOptions, build_scenario
from quadwbc.sim.app.cli import main
from quadwbc.sim.app.options import assumed_mu
from quadwbc.sim.payload import Payload
from quadwbc.sim.surface import SurfaceWithFriction, resolve_surface
from quadwbc.sim.viz.terrain import surface_kind, terrain_from_description

STAND = dict(gait="stand", speed=(0.0, 0.0, 0.0), duration=0.2)


@pytest.mark.parametrize("kwargs, message", [
    ({"assumed_mu": 0.0}, r"assumed mu must be in \(0, 2\], got 0.0"),
    ({"assumed_mu": 2.5}, r"assumed mu must be in \(0, 2\]"),
    ({"assumed_mu": math.nan}, r"assumed mu must be in \(0, 2\]"),
    ({"assumed_mu": 0.5, "controller": "rnea-pd"}, r"'rnea-pd' has no friction model"),
    ({"payload": 3.0}, r"payload must be a sim Payload"),
    ({"payload": Payload(8.0)}, r"--payload: payload mass \[kg\] = 8.0 is invalid; "
                                r"allowed: 0 \.\. 7\.5 kg"),
])
def test_bad_model_error_options_are_one_clear_line(kwargs, message):
    with pytest.raises(ScenarioError, match=message) as e:
        ScenarioOptions(**kwargs)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("surface", ["hard", "soft", "ice"])
def test_the_controller_is_told_the_surface_mu_by_default(solo, surface):
    opt = ScenarioOptions(surface=surface, **STAND)
    sc = build_scenario(opt)
    true_mu = resolve_surface(surface, solo).mu
    assert sc.simulator.surface.mu == true_mu
    assert sc.controller.config.mu == true_mu == assumed_mu(opt, solo)


def test_assumed_mu_sets_the_controller_apart_from_the_truth(solo):
    sc = build_scenario(ScenarioOptions(surface="hard", assumed_mu=0.3, **STAND))
    assert sc.controller.config.mu == 0.3 and sc.simulator.surface.mu == 0.8


def _cli(capsys, *argv):
    code = main(["sim", "--gait", "stand", "--speed", "0", "--duration", "0.2", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_the_summary_prints_both_mu_and_the_payload(capsys):
    code, out, err = _cli(capsys, "--assumed-mu", "0.45", "--payload", "0.4:0.02,0,0")
    assert code == 0, err
    assert "friction mu         surface 0.8, controller told 0.45" in out
    assert "payload             0.4 kg on the base, unknown to the controller" in out
    code, out, err = _cli(capsys, "--controller", "rnea-pd")
    assert "controller told n/a (no friction model)" in out and "payload" not in out


@pytest.mark.parametrize("argv, message", [
    (["--payload", "heavy"], "not numbers; use KG or KG:X,Y,Z"),
    (["--payload", "1:0,0"], "Payload.offset_in_base_m"),
    (["--payload", "-1"], "Payload.mass_kg = -1.0 is invalid"),
    (["--assumed-mu", "x"], "invalid float value"),
])
def test_malformed_payload_and_mu_are_argparse_errors(capsys, argv, message):
    with pytest.raises(SystemExit) as e:
        _cli(capsys, *argv)
    assert e.value.code == 2
    assert message in capsys.readouterr().err


def test_too_heavy_payload_exits_2_with_the_range(capsys):
    code, _, err = _cli(capsys, "--payload", "100")
    assert code == 2 and "allowed: 0 .. 7.5 kg" in err and err.count("\n") == 1


def test_friction_patch_is_a_strip_of_hard_ground_with_another_mu(solo):
    terrain = sim.make_terrain("friction_patch", x_start=1.0, length=1.0, mu=0.1)
    s = sim.Simulator(solo, terrain=terrain)
    hard, patch = s.surfaces
    assert patch.mu == 0.1 and patch.K == hard.K and patch.B == hard.B
    np.testing.assert_array_equal(terrain.surface_index(np.array([0.9, 1.5, 2.1, 1.5]),
                                                        np.array([0.0, 0.9, 0.0, 1.1])),
                                  [0, 1, 0, 0])
    again = terrain_from_description(terrain.describe())  # what the viewer rebuilds
    assert again.patches == terrain.patches
    assert surface_kind(resolve_surface(again.patches[0].surface, solo)) == "ice"
    with pytest.raises(sim.errors.InvalidParameter, match="friction_patch.length"):
        sim.make_terrain("friction_patch", length=0.0)
    with pytest.raises(sim.errors.InvalidParameter, match="SurfaceWithFriction.mu"):
        SurfaceWithFriction("hard", 0.0)
    with pytest.raises(sim.errors.UnknownSurface):
        SurfaceWithFriction("mud", 0.1)


def _slide_decel(robot, terrain):
    """Mean deceleration [m/s^2] of solo12 holding its posture, sliding at 0.6 m/s."""
    s = sim.Simulator(robot, terrain=terrain)
    v = np.zeros(robot.nv)
    v[0] = 0.6
    s.reset(s.q, v)
    vx = []
    for _ in range(500):
        s.step(pd_hold(robot, 5.0, 0.1))
        vx.append(s.v[0])
    return (vx[100] - vx[499]) / (399 * s.physics_dt)


def test_a_robot_sliding_on_the_patch_decelerates_at_about_mu_g(solo):
    patch = sim.make_terrain("friction_patch", x_start=-1.0, length=3.0, mu=0.1)
    assert 0.7 * 0.981 < _slide_decel(solo, patch) < 1.5 * 0.981
