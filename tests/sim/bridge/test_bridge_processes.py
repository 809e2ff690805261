"""The bridge across processes: lockstep identity, the example client, the watchdog,
real-time round trips and bad input (each test on its own DDS domain and topics)."""

import signal
import sys
import time
from pathlib import Path

import numpy as np
from bridge_procs import QUAD, finish, free_domain, prefix, started

from quadwbc.sim import Log
from quadwbc.sim.fall import FALL, roll_pitch

HERE = Path(__file__).parent
SCENARIO = ["--robot", "solo12", "--seed", "3", "-q"]
PHYSICS = ("t", "q", "v", "tau", "f_contact", "contact", "sensor_q_joints",
           "sensor_v_joints", "imu_angular_velocity", "imu_specific_force",
           "imu_orientation_xyzw", "foot_force_normal", "contact_switch")


def _bridge(domain, pre):
    return ["--domain", str(domain), "--topic-prefix", pre, "--connect-timeout", "600"]


#: A lockstep run that must not depend on the load of the machine: a generous watchdog.
PATIENT = ["--watchdog", "120"]


def _load(path):
    return Log.load(path)


def test_lockstep_trot_10s_as_a_separate_process_is_the_in_process_run(tmp_path):
    d, pre = free_domain(), prefix()
    run = SCENARIO + ["--duration", "10"]
    with started(QUAD + ["sim", *run, "--out", str(tmp_path / "in.npz")],
                 QUAD + ["sim", *run, "--serve", *PATIENT, *_bridge(d, pre), "--out",
                         str(tmp_path / "served.npz")],
                 QUAD + ["sim", *run, "--connect", *_bridge(d, pre)]) as (inproc, server, client):
        assert finish(inproc)[0] == 0
        code, out, err = finish(server)
        assert code == 0, err
        assert finish(client)[0] == 0
    a, b = _load(tmp_path / "in.npz"), _load(tmp_path / "served.npz")
    assert a.stop_reason == b.stop_reason == "completed" and len(a) == len(b) == 10000
    for name in PHYSICS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name  # same bytes
    assert b.q[-1, 0] - b.q[0, 0] > 1.5  # it trotted forward
    assert "bridge (lockstep): round trip median" in out


def test_the_example_client_moves_the_robot(tmp_path):
    d, pre = free_domain(), prefix()
    with started(QUAD + ["sim", *SCENARIO, "--duration", "2.5", "--serve", *PATIENT,
                         *_bridge(d, pre),
                         "--out", str(tmp_path / "served.npz")],
                 [sys.executable, "-m", "quadwbc.sim.bridge.examples.low_level_crouch",
                  "--domain", str(d), "--topic-prefix", pre]) as (server, example):
        code, _, err = finish(server)
        assert code == 0, err
        assert finish(example)[0] == 0
    log = _load(tmp_path / "served.npz")
    z = log.q[:, 2]
    assert log.stop_reason == "completed"
    assert z[0] - z[log.t.searchsorted(1.0)] > 0.02  # crouched by more than 2 cm
    assert abs(z[-1] - z[0]) < 0.03  # and stood up again
    assert max(abs(np.degrees(roll_pitch(q[3:7]))).max() for q in log.q) < 10


def test_the_watchdog_fires_in_time_and_the_robot_lies_down_without_a_fall(tmp_path):
    d, pre = free_domain(), prefix()
    run = SCENARIO + ["--duration", "4"]
    with started(QUAD + ["sim", *run, "--serve", "--watchdog", "1", *_bridge(d, pre),
                         "--out", str(tmp_path / "served.npz")],
                 QUAD + ["sim", *run, "--connect", *_bridge(d, pre),
                         "--stop-after", "500"]) as procs:
        code, out, err = finish(procs[0])
        assert code == 0, err
        assert finish(procs[1])[0] == 0
    log = _load(tmp_path / "served.npz")
    wd = log.metadata["bridge"]["watchdog"]
    assert wd is not None and wd["tick"] == 500
    assert 1.0 <= wd["waited_s"] < 1.0 + 0.3  # within its configured time
    assert err.count("watchdog: no valid command") == 1
    assert log.stop_reason == "completed"  # not "fell": the fall law never held
    z = log.q[:, 2]  # flat ground at z = 0
    tilt = np.array([np.degrees(np.abs(roll_pitch(q[3:7]))).max() for q in log.q])
    nominal = z[0]
    assert tilt.max() < 15
    assert z[-1] < 0.75 * nominal  # lying down
    assert z.min() > FALL.height_fraction * nominal * 0.95
    assert np.abs(log.q[-1, :3] - log.q[-300, :3]).max() < 2e-3  # at rest


def test_realtime_mode_reports_the_round_trip_median_and_p99(tmp_path):
    d, pre = free_domain(), prefix()
    run = ["--robot", "solo12", "--controller", "rnea-pd", "--state", "truth",
           "--sensors", "ideal", "--duration", "1.5", "-q", "--control-dt", "0.002"]
    with started(QUAD + ["sim", *run, "--serve", "--bridge-mode", "realtime", "--watchdog",
                         "30", *_bridge(d, pre), "--out", str(tmp_path / "rt.npz")],
                 QUAD + ["sim", *run, "--connect", *_bridge(d, pre)]) as procs:
        code, out, err = finish(procs[0])
        assert code == 0, err
        finish(procs[1])
    rt = _load(tmp_path / "rt.npz").metadata["bridge"]["round_trip"]
    assert rt["n"] > 100 and 0 < rt["median_ms"] <= rt["p99_ms"]
    assert "bridge (realtime): round trip median" in out and "p99" in out


def test_bad_commands_are_refused_in_one_line_each_and_the_run_goes_on(tmp_path):
    d, pre = free_domain(), prefix()
    with started(QUAD + ["sim", *SCENARIO, "--duration", "0.3", "--serve", *PATIENT,
                         *_bridge(d, pre),
                         "--out", str(tmp_path / "bad.npz")],
                 [sys.executable, str(HERE / "bad_client.py"), str(d), pre]) as procs:
        code, out, err = finish(procs[0])
        assert code == 0, err
    refused = [line for line in err.splitlines() if "refused a command" in line]
    says = ("non-finite", "tau has 13 entries", "negative gains", "second publisher",
            "sends test::NotACommand")
    for s in says:
        assert sum(s in line for line in refused) == 1, (s, refused)
    assert len(refused) == len(says)
    log = _load(tmp_path / "bad.npz")
    assert log.stop_reason == "completed" and len(log) == 300
    assert log.metadata["bridge"]["watchdog"] is None


def test_a_second_server_on_the_same_domain_is_refused_in_one_line(tmp_path):
    d, pre = free_domain(), prefix()
    with started(QUAD + ["sim", *SCENARIO, "--duration", "0.2", "--serve",
                         "--connect-timeout", "60", *_bridge(d, pre)]) as (first,):
        while "waiting for a client" not in first.stderr.readline():  # it holds the port
            assert first.poll() is None
        with started(QUAD + ["sim", *SCENARIO, "--duration", "0.2", "--serve",
                             "--connect-timeout", "60", *_bridge(d, pre)]) as (second,):
            code, _, err = finish(second, timeout=600)
        first.kill()
    lines = [x for x in err.strip().splitlines() if "in use" in x]
    assert code == 2 and len(lines) == 1 and f"DDS domain {d}" in lines[0], err


def test_a_stopped_server_keeps_its_log_with_the_bridge_numbers(tmp_path):
    d, pre = free_domain(), prefix()
    run = SCENARIO + ["--duration", "30", "--controller", "rnea-pd", "--state", "truth"]
    out = tmp_path / "stopped.npz"
    with started(QUAD + ["sim", *run, "--serve", *PATIENT, *_bridge(d, pre), "--out", str(out)],
                 QUAD + ["sim", *run, "--connect", *_bridge(d, pre)]) as (server, client):
        while "waiting for quad sim --serve" not in client.stderr.readline():
            assert client.poll() is None
        time.sleep(4.0)  # the client is built: it connects and the run goes on
        server.send_signal(signal.SIGTERM)
        code, _, err = finish(server)
        finish(client)
    assert code == 128 + signal.SIGTERM, err
    log = _load(out)
    assert log.stop_reason == "interrupted" and 0 < len(log) < 30000
    assert abs(log.metadata["bridge"]["round_trip"]["n"] - len(log)) <= 1  # the cut tick
