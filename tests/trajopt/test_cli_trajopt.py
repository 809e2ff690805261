"""``quad trajopt``: progress, report, atomic output, and one-line errors."""

from __future__ import annotations

import pytest

from quadwbc.sim.app.cli import main
from quadwbc.trajopt import Reference


def test_trajopt_writes_a_reference_and_prints_progress(tmp_path, capfd):
    out = tmp_path / "trot.npz"
    code = main(["trajopt", "--robot", "solo12", "--gait", "trot", "--frequency", "1.5",
                 "--cycles", "1", "--speed", "0.3", "--mode", "srbd", "--out", str(out)])
    captured = capfd.readouterr().out
    assert code == 0
    assert "iter" in captured and "inf_pr" in captured  # IPOPT's iteration log
    assert "status      Solve_Succeeded (success)" in captured
    assert "violation" in captured and f"wrote {out}" in captured
    ref = Reference.load(out)
    assert ref.robot_name == "solo12" and ref.gait == "trot"
    assert ref.period == pytest.approx(1 / 1.5)
    assert [p.name for p in tmp_path.iterdir()] == ["trot.npz"]  # no temp file left


@pytest.mark.parametrize(("flags", "solved"), [([], 1), (["--all-cycles"], 2)])
def test_two_cycles_are_one_cycle_repeated_unless_all_cycles_is_given(tmp_path, capfd,
                                                                      flags, solved):
    out = tmp_path / "trot.npz"
    code = main(["trajopt", "--cycles", "2", "--mode", "srbd", "--quiet", *flags,
                 "--out", str(out)])
    captured = capfd.readouterr().out
    assert code == 0
    assert f"constraints over {solved} cycle(s)" in captured
    assert f"over {solved} gait cycle" in captured  # the report's summary
    ref = Reference.load(out)
    assert ref.period == pytest.approx(2 / 1.5) and ref.n == 41


@pytest.mark.parametrize(("args", "message"), [
    (["--gait", "gallop"], "unknown gait 'gallop'; available: trot, pace"),
    (["--robot", "spot"], "unknown robot 'spot'; available: solo12"),
    (["--cycles", "0"], "--cycles must be an integer >= 1, got 0"),
    (["--speed", "5"], "speed: 5 m/s at 1.5 Hz (trot, duty 0.6) sweeps each stance foot"),
    (["--frequency", "-1"], "--frequency must be > 0 [Hz], got -1.0"),
    (["--frequency", "10"], "frequency: 10 Hz leaves 40 ms per swing"),
])
def test_bad_requests_exit_nonzero_and_keep_the_old_file(tmp_path, capsys, args, message):
    out = tmp_path / "old.npz"
    out.write_bytes(b"previous contents")
    code = main(["trajopt", *args, "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("quad trajopt: error: ") and message in err
    assert err.count("\n") == 1
    assert out.read_bytes() == b"previous contents"


def test_ipopt_failure_keeps_the_old_file(tmp_path, capfd):
    """An infeasible request that passes the checks: exit 2, IPOPT's status, file untouched.

    1.15 m/s at 1.5 Hz passes the coarse reach pre-check (<= 1.18 m/s for solo12) but
    not the SRBD problem's reach boxes: IPOPT reports Infeasible_Problem_Detected.
    """
    out = tmp_path / "old.npz"
    out.write_bytes(b"previous contents")
    code = main(["trajopt", "--robot", "solo12", "--speed", "1.15", "--cycles", "1",
                 "--mode", "srbd", "--quiet", "--out", str(out)])
    err = capfd.readouterr().err
    assert code == 2
    assert "quad trajopt: error: IPOPT failed: status Infeasible_Problem_Detected" in err
    assert out.read_bytes() == b"previous contents"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.npz"]


def test_bad_out_one_line_each(tmp_path, capsys):
    """quad trajopt checks --out before any work, with quad sim's messages."""
    for out, message in ((tmp_path / "none" / "t.npz", f"directory '{tmp_path / 'none'}' does "
                                                       "not exist"),
                         (tmp_path, "is a directory; give a file name like run.npz")):
        assert main(["trajopt", "--robot", "solo12", "--out", str(out)]) == 2
        err = capsys.readouterr().err.strip()
        assert message in err and len(err.splitlines()) == 1, err

