"""An unmodified Unitree SDK2 client drives the simulator over ``--bridge-types unitree``:
the stand example (lockstep and real-time), the watchdog and bad input, each test on its
own DDS domain (a Unitree client names no topic prefix)."""

import sys
from pathlib import Path

import numpy as np
import pytest
from bridge_procs import QUAD, finish, free_domain, started
from unitree_sdk_env import sdk_env

from quadwbc import models
from quadwbc.sim import Log
from quadwbc.sim.bridge.unitree_convert import unitree_motor_order
from quadwbc.sim.fall import FALL, roll_pitch

HERE = Path(__file__).parent
EXAMPLE = HERE.parents[2] / "sim" / "bridge" / "examples" / "unitree_stand.py"
#: The stand pose of the example (Unitree's go2 example's), in Unitree's motor order.
STAND = np.array([0.0, 0.67, -1.3] * 4)
#: The server: the PD law runs in the drives; no controller of ours, truth for the estimator.
SERVER = ["--controller", "rnea-pd", "--state", "truth", "--control-dt", "0.002", "-q",
          "--bridge-types", "unitree", "--connect-timeout", "600"]


def _serve(robot, domain, seconds, out, *extra):
    return QUAD + ["sim", "--serve", "--robot", robot, "--duration", str(seconds),
                   "--domain", str(domain), *SERVER, "--out", str(out), *extra]


def _example(domain, *extra):
    return [sys.executable, str(EXAMPLE), "lo", "--domain", str(domain), *extra]


def _tilt_deg(log):
    return max(np.degrees(np.abs(roll_pitch(q[3:7]))).max() for q in log.q)


@pytest.mark.parametrize("robot", ["go1", "go2"])
def test_the_unmodified_unitree_stand_example_crouches_and_stands_the_robot(robot, tmp_path):
    d, out = free_domain(), tmp_path / "stand.npz"
    # 0.75 s to the crouch, 0.75 s to the stand pose, held: 1750 commands of 2 ms, the
    # server's 3 s are its first 1500 (lockstep: one command per tick, in order)
    with started(_serve(robot, d, 3.0, out, "--watchdog", "120"),
                 _example(d, "--crouch", "0.75", "--stand", "0.75", "--hold", "2"),
                 envs=[None, sdk_env()]) as (server, client):
        code, text, err = finish(server)
        assert code == 0, err
        c_code, c_out, c_err = finish(client)
        assert c_code == 0 and "done after 1750 commands" in c_out, c_err
    log = Log.load(out)
    assert log.stop_reason == "completed" and len(log) == 1500
    assert log.metadata["bridge"]["refused"] == {} and log.metadata["bridge"]["types"] == \
        "unitree"
    z = log.q[:, 2]
    crouch = z[: log.t.searchsorted(0.8)].min()
    assert z[0] - crouch > 0.03, (z[0], crouch)  # it crouched (go1 starts lower than go2)
    assert z[-1] - crouch > 0.06 and z[-1] > 0.95 * z[0], (z[-1], crouch)  # and stood up
    q_unitree = log.q[-1, 7:][unitree_motor_order(models.load(robot))]
    assert np.abs(q_unitree - STAND).max() < 0.12  # the pose, under its weight, kp 60
    assert np.abs(log.v[-100:, :3]).max() < 0.05  # standing still
    assert _tilt_deg(log) < 5
    assert "bridge (lockstep): round trip median" in text


def test_the_unitree_example_in_real_time_stands_the_robot(tmp_path):
    d, out = free_domain(), tmp_path / "rt.npz"
    # the drives hold no torque until the first command (a loaded machine: it may sag)
    with started(_serve("go2", d, 3.0, out, "--bridge-mode", "realtime", "--watchdog", "30",
                        "--no-fall-stop"),
                 _example(d, "--crouch", "0.5", "--stand", "0.5", "--hold", "600"),
                 envs=[None, sdk_env()]) as (server, _client):
        code, text, err = finish(server)
        assert code == 0, err
    log = Log.load(out)
    rt = log.metadata["bridge"]["round_trip"]
    assert log.stop_reason == "completed" and rt["n"] > 100
    assert log.metadata["bridge"]["watchdog"] is None
    assert log.q[-1, 2] > 0.95 * log.q[0, 2] and _tilt_deg(log) < 5, log.q[:, 2].min()
    assert "bridge (realtime): round trip median" in text


def test_the_watchdog_fires_when_the_unitree_client_stops(tmp_path):
    d, out = free_domain(), tmp_path / "wd.npz"
    with started(_serve("go2", d, 3.0, out, "--watchdog", "1"),
                 _example(d, "--crouch", "0.3", "--stand", "0.3", "--hold", "0.4"),
                 envs=[None, sdk_env()]) as (server, client):
        code, _, err = finish(server)
        assert code == 0, err
        assert finish(client)[0] == 0
    log = Log.load(out)
    wd = log.metadata["bridge"]["watchdog"]
    assert wd is not None and wd["tick"] == 500  # the client's 500 commands, in order
    assert 1.0 <= wd["waited_s"] < 1.3 and err.count("watchdog: no valid command") == 1
    z = log.q[:, 2]
    assert log.stop_reason == "completed" and _tilt_deg(log) < 15
    assert z[-1] < 0.8 * z[0] and z.min() > FALL.height_fraction * z[0] * 0.95  # lying


def test_bad_unitree_commands_are_refused_in_one_line_each_and_the_run_goes_on(tmp_path):
    d, out = free_domain(), tmp_path / "bad.npz"
    with started(_serve("go2", d, 0.3, out, "--watchdog", "120"),
                 [sys.executable, str(HERE / "unitree_bad_client.py"), str(d), "100000"],
                 envs=[None, sdk_env()]) as (server, _client):
        code, _, err = finish(server)
        assert code == 0, err
    refused = [line for line in err.splitlines() if "refused a command" in line]
    says = ("crc 0x", "motor_cmd[4] has non-finite", "motor_cmd[4] has a negative gain",
            "second publisher", "sends unitree_hg::msg::dds_::LowCmd_")
    for s in says:
        assert sum(s in line for line in refused) == 1, (s, refused)
    assert len(refused) == len(says)
    log = Log.load(out)
    assert log.stop_reason == "completed" and len(log) == 150
    assert log.metadata["bridge"]["watchdog"] is None
    assert sum(log.metadata["bridge"]["refused"].values()) == len(says)


def test_a_lockstep_run_of_the_unitree_example_is_the_same_bit_for_bit(tmp_path):
    """In order, one command per tick: the run is the client's command stream's."""
    d1, d2 = free_domain(), free_domain()
    outs = tmp_path / "a.npz", tmp_path / "b.npz"
    client = ("--crouch", "0.3", "--stand", "0.3", "--hold", "0.6")
    with started(_serve("go2", d1, 1.0, outs[0], "--watchdog", "120"), _example(d1, *client),
                 _serve("go2", d2, 1.0, outs[1], "--watchdog", "120"), _example(d2, *client),
                 envs=[None, sdk_env()] * 2) as procs:
        for p in procs:
            assert finish(p)[0] == 0
    a, b = Log.load(outs[0]), Log.load(outs[1])
    assert a.stop_reason == b.stop_reason == "completed" and len(a) == len(b) == 500
    for name in ("q", "v", "tau", "f_contact"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
