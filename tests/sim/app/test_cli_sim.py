import numpy as np
import pytest

from quadwbc import sim
from quadwbc.sim.app.cli import main


def run_cli(capsys, *argv):
    code = main(["sim", *argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--robot", "spot"], "unknown robot 'spot'; available:"),
        (["--gait", "gallop"], "unknown gait 'gallop'; available: trot, pace, bound, walk"),
        (["--frequency", "-1"], "frequency must be > 0 Hz"),
        (["--duration", "0"], "duration must be > 0 s"),
        (["--surface", "mud"], "unknown surface 'mud'"),
        (["--controller", "lqr"], "unknown controller 'lqr'; available: wbc, mpc, rnea-pd"),
        (["--duty-factor", "1.0"], r"duty factor must lie in (0, 1)"),
        (["--out", "/nonexistent_dir/run.npz"], "directory '/nonexistent_dir' does not exist"),
        (["--reference", "/nonexistent/trot.npz"], "does not exist"),
        (["--terrain", "lava"], "unknown terrain"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(capsys, argv, message):
    code, out, err = run_cli(capsys, *argv)
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("quad sim: error:")
    assert message in lines[0]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--speed", "fast"], "is not a number"),
        (["--speed", "0.1,0.2"], "give vx [m/s] or vx,vy,yaw_rate"),
        (["--push", "1:0,1:0.1"], "the force needs 3 components"),
        (["--push", "1:0,1,0:-0.1"], "DURATION > 0"),
    ],
)
def test_malformed_values_are_argparse_errors(capsys, argv, message):
    with pytest.raises(SystemExit) as e:
        main(["sim", *argv])
    assert e.value.code == 2
    assert message in capsys.readouterr().err


def test_short_run_prints_summary_and_saves_log(capsys, tmp_path):
    out = tmp_path / "run.npz"
    code, text, err = run_cli(capsys, "--controller", "rnea-pd", "--gait", "stand",
                              "--speed", "0", "--duration", "0.3", "--out", str(out))
    assert code == 0, err
    for key in ("distance", "mean speed", "base height", "roll", "pitch",
                "peak ground force", "QP time", "QP failures", "real-time factor"):
        assert key in text
    log = sim.Log.load(out)
    assert log.metadata["stop_reason"] == "completed"
    assert len(log) == 300
    assert np.all(np.isfinite(log.q))


def test_divergence_says_why_and_where_the_log_is(capsys, tmp_path):
    out = tmp_path / "boom.npz"
    code, text, err = run_cli(capsys, "--controller", "rnea-pd", "--gait", "stand",
                              "--speed", "0", "--duration", "1", "--push",
                              "0.05:0,0,-2000:0.3", "--out", str(out))
    assert code == 1
    assert "diverged at t =" in err and str(out) in err
    assert "stopped             diverged" in text
    assert out.exists()


def test_wbc_controller_reports_qp_times(capsys, tmp_path):
    code, text, err = run_cli(capsys, "--controller", "wbc", "--gait", "stand", "--speed", "0",
                              "--duration", "0.3")
    assert code == 0, err
    assert "QP time             median" in text
    assert "QP failures         0" in text


def test_tracks_a_saved_reference(capsys, tmp_path):
    from quadwbc import models
    from quadwbc.trajopt import GaitSchedule
    from quadwbc.trajopt.heuristic import generate

    g = GaitSchedule.named("trot")
    ref = generate(models.load("solo12"), g, (0.25, 0.0, 0.0), duration=g.period, dt=0.02)
    path = tmp_path / "trot.npz"
    ref.save(path)
    code, text, err = run_cli(capsys, "--reference", str(path), "--controller", "rnea-pd",
                              "--duration", "0.5")
    assert code == 0, err
    assert "command 0.25, 0 m/s" in text  # the reference's own command
    assert f"reference {path}" in err
