"""``quad sim --perception``: a flag of the MPC with the depth sensor; contradictions refused."""

import pytest
from quad_cli import assert_refused, quad

from quadwbc.sim.app.cli import build_parser
from quadwbc.sim.app.errors import ScenarioError
from quadwbc.sim.app.options import ScenarioOptions
from quadwbc.sim.app.scenario import build_scenario, run_scenario
from quadwbc.trajopt.mpc import FeltGround
from quadwbc.trajopt.perception import MappedGround


def test_perception_is_a_flag_off_by_default():
    parser = build_parser()
    assert parser.parse_args(["sim", "--perception"]).perception is True
    assert parser.parse_args(["sim"]).perception is False
    assert ScenarioOptions().perception is False


@pytest.mark.parametrize("args, words", [
    (["--controller", "mpc", "--perception"], ["--perception needs --scan"]),
    (["--scan", "--perception"], ["--perception needs --controller mpc"]),
    (["--controller", "rnea-pd", "--scan", "--perception"],
     ["--perception needs --controller mpc", "rnea-pd"]),
])
def test_contradictions_are_refused_in_one_line(args, words):
    assert_refused(quad("sim", *args, "--duration", "0.01"), *words, command="sim")
    with pytest.raises(ScenarioError):
        ScenarioOptions(**{"controller": "mpc" if "mpc" in args else
                           ("rnea-pd" if "rnea-pd" in args else "wbc"),
                           "scan": "--scan" in args, "perception": True})


def test_the_controller_plans_on_the_map_only_with_perception():
    common = dict(controller="mpc", terrain="stones", duration=0.12, scan=True,
                  stand_time=0.1)
    sc = build_scenario(ScenarioOptions(perception=True, **common))
    assert isinstance(sc.controller.planner.ground, MappedGround)
    assert sc.controller.planner.footholds.perception is sc.controller.planner.ground
    res = run_scenario(ScenarioOptions(perception=True, **common), progress=False,
                       scenario=sc)
    g = res.scenario.controller.planner.ground
    assert g.map.n_scans >= 2 and g.mapped_plane  # 20 Hz scans over 0.12 s, fused
    blind = build_scenario(ScenarioOptions(**common)).controller.planner
    assert type(blind.ground) is FeltGround and blind.footholds.perception is None


def test_blind_mpc_ignores_the_scan_bit_for_bit():
    """Without ``--perception`` the scans reach the controller and change nothing."""
    common = dict(controller="mpc", terrain="stones", duration=0.6, stand_time=0.2)
    with_scan = run_scenario(ScenarioOptions(scan=True, **common), progress=False).log
    without = run_scenario(ScenarioOptions(**common), progress=False).log
    assert with_scan.q.shape == without.q.shape
    assert (with_scan.q == without.q).all() and (with_scan.tau == without.tau).all()
