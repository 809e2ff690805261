"""``quad sim --scan``: the depth sensor reaches the run (and stays off by default)."""

from quadwbc.sim.app.cli import build_parser
from quadwbc.sim.app.options import ScenarioOptions
from quadwbc.sim.app.scenario import run_scenario


def test_scan_is_a_flag_of_quad_sim_off_by_default():
    parser = build_parser()
    assert parser.parse_args(["sim", "--scan"]).scan is True
    assert parser.parse_args(["sim"]).scan is False
    assert ScenarioOptions().scan is False


def test_the_scan_option_mounts_the_depth_sensor_in_the_run(tmp_path):
    common = dict(gait="stand", speed=(0, 0, 0), duration=0.03, controller="rnea-pd",
                  terrain="stones")
    meta = run_scenario(ScenarioOptions(scan=True, **common), progress=False).log.metadata
    assert meta["sensors"]["height_scan"]["rate_hz"] == 20.0
    meta = run_scenario(ScenarioOptions(**common), progress=False).log.metadata
    assert "height_scan" not in meta["sensors"]
    # a sensor file's table sets the parameters
    path = tmp_path / "s.toml"
    path.write_text("[height_scan]\nrate_hz = 50.0\n")
    meta = run_scenario(ScenarioOptions(sensors=str(path), **common),
                        progress=False).log.metadata
    assert meta["sensors"]["height_scan"]["rate_hz"] == 50.0
