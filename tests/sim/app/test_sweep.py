"""quad sweep on dask.distributed: a LocalCluster sweep equals the serial run, a failing
case is reported without losing the others, unreachable schedulers say so."""

import json
from dataclasses import replace

import pytest

from quadwbc.sim.app import StudyCase, SweepError
from quadwbc.sim.app.cli import main
from quadwbc.sim.app.sweep import SweepSpec, connect, run_distributed, run_serial, run_sweep

BASE = StudyCase(frequency=2.0, duration=0.55, settle_time=0.0)


@pytest.fixture(scope="module")
def cases():
    spec = SweepSpec(surfaces=("hard", "soft"), frequencies=(2.0, 2.5), speeds=(0.05, 0.1),
                     base=BASE)
    good = spec.cases()
    assert len(good) == 8
    bad = replace(good[0], physics_dt=0.01)  # above the contact stability bound: raises
    return good + [bad]


def test_local_cluster_equals_serial_and_reports_the_failure(cases, tmp_path):
    dist = run_distributed(cases, tmp_path, n_workers=2)
    serial = run_serial(cases[:8])
    assert [o.ok for o in dist] == [True] * 8 + [False]
    for d, s in zip(dist[:8], serial):
        assert d.case == s.case and d.result == s.result  # field for field
        assert (tmp_path / f"{d.case.name}.npz").is_file()
    assert dist[8].result is None and dist[8].error.startswith("TimestepTooLarge: ")
    # the cases really differ (the grid is not a no-op)
    assert len({o.result.peak_true_mean for o in dist[:8]}) > 4


def test_unreachable_and_malformed_scheduler():
    with pytest.raises(SweepError, match=r"cannot reach the dask scheduler at "
                                         r"tcp://127.0.0.1:9 within 1 s.*dask scheduler"):
        connect("tcp://127.0.0.1:9", timeout=1.0)
    with pytest.raises(SweepError, match="has no protocol; use tcp://HOST:PORT"):
        connect("localhost:8786")
    with pytest.raises(SweepError, match="workers must be an integer >= 1"):
        connect(None, n_workers=0)


def test_empty_axis_is_rejected():
    with pytest.raises(SweepError, match="sweep axis 'seeds' is empty"):
        SweepSpec(seeds=(), base=BASE).cases()


def test_cli_serial_sweep_writes_table_and_json(tmp_path, capsys):
    out = tmp_path / "sw"
    assert main(["sweep", "--surfaces", "hard", "--duration", "0.8", "--settle", "0",
                 "--serial", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "1 cases, 1 ran, 0 failed" in text
    data = json.loads((out / "sweep.json").read_text())
    assert data[0]["error"] is None and data[0]["result"]["case"]["surface"] == "hard"
    # every case failing: exit 1, reported per case
    assert main(["sweep", "--surfaces", "hard", "--duration", "0.8", "--settle", "0",
                 "--physics-dt", "0.01", "--serial", "--out", str(out)]) == 1
    assert "FAILED: TimestepTooLarge" in capsys.readouterr().out


def test_cli_bad_input(tmp_path, capsys):
    for argv, message in (
        (["--frequencies", "1.5,x"], "--frequencies must be comma-separated numbers"),
        (["--seeds", "a"], "--seeds must be comma-separated integers"),
        (["--surfaces", "hard,mud"], "unknown surface 'mud'"),
        (["--scheduler", "localhost:1"], "has no protocol"),
        (["--workers", "0"], "--workers must be >= 1"),
    ):
        assert main(["sweep", *argv, "--out", str(tmp_path / "o")]) == 2
        err = capsys.readouterr().err.strip()
        assert message in err and len(err.splitlines()) == 1, err
    assert main(["sweep", "--out", "/proc/nope/x"]) == 2
    err = capsys.readouterr().err.strip()
    assert "--out /proc/nope/x is not writable" in err and len(err.splitlines()) == 1, err


def test_run_sweep_files(cases, tmp_path):
    outcomes, table = run_sweep(SweepSpec(surfaces=("soft",), frequencies=(2.0,), base=BASE),
                                tmp_path,
                                serial=True)
    assert outcomes[0].ok and "wall time" in table
    assert (tmp_path / "sweep.txt").read_text().startswith("robot")
