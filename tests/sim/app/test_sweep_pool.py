"""quad sweep's local workers: forked (or spawned) once, many cases each; the logs equal the
serial run's byte for byte; a case that raises and a worker that dies are reported while
the other cases complete."""

import json
import math
import multiprocessing
import os
import signal
from dataclasses import replace

import pytest
from log_bytes import same_log_bytes

from quadwbc.sim.app import StudyCase, SweepError
from quadwbc.sim.app import sweep_pool as pool_module
from quadwbc.sim.app.cli import main
from quadwbc.sim.app.sweep import SweepSpec, run_serial
from quadwbc.sim.app.sweep_outcome import CaseOutcome, run_case_safe
from quadwbc.sim.app.sweep_pool import (
    PoolSettings,
    read_outcome,
    result_path,
    run_pool,
    run_pool_report,
    warm_up_case,
    write_outcome,
)

BASE = StudyCase(frequency=2.0, duration=0.55, settle_time=0.0)


@pytest.fixture(scope="module")
def cases():
    return SweepSpec(surfaces=("hard", "soft"), speeds=(0.05, 0.1), frequencies=(2.0,),
                     base=BASE).cases()


@pytest.fixture(scope="module")
def serial(cases, tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    return out, run_serial(cases, out)


def test_forked_workers_equal_the_serial_run_byte_for_byte(cases, serial, tmp_path):
    serial_dir, expected = serial
    report = run_pool_report(cases, tmp_path, PoolSettings(workers=2, start_method="fork"))
    assert [o.case for o in report.outcomes] == cases  # in case order
    for got, want in zip(report.outcomes, expected):
        assert got.ok and got.result == want.result  # field for field
        name = f"{got.case.name}.npz"
        assert same_log_bytes(tmp_path / name, serial_dir / name)
        assert result_path(tmp_path, got.case).is_file()  # the outcome came back as a file
    assert len({o.result.peak_true_mean for o in report.outcomes}) == 4  # cases differ
    # two workers shared the four cases; the parent's CPU is counted separately
    assert len(report.worker_cpu_s) == 2 and all(c > 0 for c in report.worker_cpu_s)
    assert report.critical_cpu_s == report.parent_cpu_s + max(report.worker_cpu_s)


def test_a_spawned_worker_gives_the_same_result(cases, serial):
    _, expected = serial
    got = run_pool(cases[:1], None, PoolSettings(workers=1, start_method="spawn"))
    assert got[0].ok and got[0].result == expected[0].result


def _dies_on_seed_7(case, out_dir=None):
    if case.seed == 7:
        os.kill(os.getpid(), signal.SIGKILL)
    return run_case_safe(case, out_dir)


@pytest.mark.parametrize("position", [1, 3])  # a case in the middle; the last case
def test_a_worker_that_dies_loses_only_its_case(cases, serial, tmp_path, monkeypatch,
                                                position):
    _, expected = serial
    doomed = replace(cases[0], seed=7)
    mixed = [*cases[:position], doomed, *cases[position:]]
    bad = replace(cases[0], physics_dt=0.01)  # above the contact stability bound: raises
    mixed.append(bad)
    # the forked workers inherit the patched function
    monkeypatch.setattr(pool_module, "run_case_safe", _dies_on_seed_7)
    got = run_pool(mixed, tmp_path, PoolSettings(workers=2, start_method="fork"))
    lost = got[position]
    assert lost.case == doomed and lost.result is None
    assert lost.error.startswith("WorkerDied: the worker process (pid ")
    assert "ended with signal SIGKILL while running this case" in lost.error
    others = got[:position] + got[position + 1:-1]
    assert [o.result for o in others] == [o.result for o in expected]
    assert got[-1].result is None and got[-1].error.startswith("TimestepTooLarge: ")


def test_ctrl_c_in_the_parent_leaves_no_worker_behind(cases, tmp_path, monkeypatch):
    def interrupted(path):
        raise KeyboardInterrupt

    monkeypatch.setattr(pool_module, "read_outcome", interrupted)  # the parent's side only
    with pytest.raises(KeyboardInterrupt):
        run_pool(cases, tmp_path, PoolSettings(workers=2, warm_up=False))
    assert multiprocessing.active_children() == []


def test_outcome_files_round_trip_exactly(cases, serial, tmp_path):
    _, expected = serial
    for outcome in (expected[0], CaseOutcome(cases[1], None, "ValueError: no")):
        path = result_path(tmp_path, outcome.case)
        write_outcome(path, outcome)
        back = read_outcome(path)
        assert back.case == outcome.case and back.error == outcome.error
        assert back.result == outcome.result
    r = read_outcome(result_path(tmp_path, cases[0])).result
    assert r.torque_peak_ncm == expected[0].result.torque_peak_ncm  # exact floats
    assert isinstance(r.peak_true, tuple) and math.isfinite(r.peak_true[0].mean)


def test_warm_up_case_is_one_cycle():
    case = replace(BASE, duration=4.0, settle_time=1.0, frequency=1.5)
    warm = warm_up_case(case)
    assert warm.duration == pytest.approx(1 / 1.5) and warm.settle_time == 0.0
    assert replace(warm, duration=4.0, settle_time=1.0) == case


@pytest.mark.parametrize("kwargs, message", [
    (dict(workers=0), "workers must be an integer >= 1, got 0"),
    (dict(workers=True), "workers must be an integer >= 1, got True"),
    (dict(start_method="thread"),
     "unknown start method 'thread'; available: fork, spawn, forkserver"),
])
def test_bad_pool_settings(kwargs, message):
    with pytest.raises(SweepError, match=message):
        PoolSettings(**kwargs)


def test_cli_local_workers_and_bad_start_method(tmp_path, capsys):
    out = tmp_path / "sw"
    assert main(["sweep", "--surfaces", "hard,soft", "--duration", "0.8", "--settle", "0",
                 "--workers", "2", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "2 cases, 2 ran, 0 failed" in text and "2 local worker process(es), fork" in text
    data = json.loads((out / "sweep.json").read_text())
    assert [d["case"]["surface"] for d in data] == ["hard", "soft"]
    with pytest.raises(SystemExit) as stop:  # a usage error: argparse's exit code 2
        main(["sweep", "--start-method", "thread", "--out", str(out)])
    assert stop.value.code == 2
    err = capsys.readouterr().err.strip()
    assert "--start-method" in err and "invalid choice: 'thread'" in err
    assert len(err.splitlines()) == 1, err
