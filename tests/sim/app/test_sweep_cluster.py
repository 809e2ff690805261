"""quad sweep on dask (the ``quadwbc[dask]`` extra): an embedded LocalCluster's workers are
forked, an existing cluster (``--scheduler``) gives the local run's results case for case and
its logs byte for byte after its workers are warmed, a scheduler that cannot be reached is
one line and exit code 2, and without dask installed ``--scheduler`` says how to get it."""

import sys

import pytest
from dask.distributed import LocalCluster
from log_bytes import same_log_bytes

from quadwbc.sim.app import StudyCase, StudyError, SweepError
from quadwbc.sim.app.cli import main
from quadwbc.sim.app.sweep import (
    SweepSpec,
    connect,
    run_distributed,
    run_serial,
    warm_up,
    warm_up_quietly,
)
from quadwbc.sim.app.sweep_pool import PoolSettings, run_pool

BASE = StudyCase(frequency=2.0, duration=0.55, settle_time=0.0)


def _forked() -> bool:
    # a "spawn" child re-runs the parent's main module under the name __mp_main__; a forked
    # child has the parent's __main__ itself
    return sys.modules["__main__"].__name__ == "__main__"


def test_local_workers_are_forked_not_spawned():
    client = connect(None, n_workers=1)
    try:
        assert set(client.run(_forked).values()) == {True}
    finally:
        cluster = client.cluster
        client.close()
        cluster.close()


def test_existing_cluster_equals_the_local_run_for_the_same_seeds(tmp_path):
    cases = SweepSpec(surfaces=("hard", "soft"), seeds=(0, 1), frequencies=(2.0,),
                      base=BASE).cases()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None, silence_logs=40) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        dist = run_distributed(cases, tmp_path / "dask", scheduler=cluster.scheduler_address)
    local = run_pool(cases, tmp_path / "local", PoolSettings(workers=2))
    assert [o.ok for o in dist] == [True] * 4
    for d, s in zip(dist, local):
        assert d.case == s.case and d.result == s.result  # field for field
        name = f"{d.case.name}.npz"
        assert same_log_bytes(tmp_path / "dask" / name, tmp_path / "local" / name)
    assert dist[0].result != dist[1].result  # the two noise seeds give two runs
    assert [o.result for o in run_serial(cases[:1])] == [dist[0].result]


def test_without_dask_the_scheduler_option_says_how_to_install_it(monkeypatch):
    for name in ("dask", "dask.distributed"):
        monkeypatch.setitem(sys.modules, name, None)  # import dask raises ImportError
    with pytest.raises(SweepError, match=r"a sweep on dask needs dask.distributed .*"
                                         r"pip install 'quadwbc\[dask\]'"):
        connect("tcp://127.0.0.1:9", timeout=1.0)


def test_cli_unreachable_scheduler_is_one_line_exit_2(tmp_path, capsys):
    assert main(["sweep", "--surfaces", "hard", "--duration", "0.8", "--settle", "0",
                 "--scheduler", "tcp://127.0.0.1:9", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert "cannot reach the dask scheduler at tcp://127.0.0.1:9" in err, err
    assert len(err.splitlines()) == 1, err


def test_warm_up_of_an_unknown_robot():
    with pytest.raises(StudyError, match="unknown robot 'no-such-robot'"):
        warm_up("no-such-robot")
    warm_up_quietly("no-such-robot")  # a worker's warm-up never stops the sweep
