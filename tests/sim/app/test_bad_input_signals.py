"""Bad input, kind "signals": SIGTERM and SIGHUP stop a run as Ctrl-C does.

The run keeps its log so far (loadable, ``stop_signal`` recorded), says why it stopped
and exits ``128 + signal``; a second signal while the log is saved does not lose the
log or change the exit code.
"""

import os
import re
import signal
import subprocess
import sys
import time

import pytest

from quadwbc.sim.interrupt import RunInterrupted, exit_code, handle_stop_signals, saving
from quadwbc.sim.log import Log

RUN = ["sim", "--controller", "rnea-pd", "--gait", "stand", "--speed", "0", "--duration", "60",
       "--progress"]


def _signal_mid_run(out, *signals, run=RUN):
    """Start a long ``quad`` run, wait for its first simulated ticks, send ``signals``.

    The bar's first frame ("0.00/60.00 s") is drawn before any tick runs, so the wait is
    for a frame with simulated time on it: a loaded machine may take seconds to get there.
    """
    p = subprocess.Popen([sys.executable, "-m", "quadwbc.sim.app.cli", *run, "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env={**os.environ, "OMP_NUM_THREADS": "1"})
    seen = ""
    deadline = time.monotonic() + 300
    ran = re.compile(r"(\d+\.\d\d)/\d+\.\d\d s .*real time")
    while time.monotonic() < deadline:  # the bar shows simulated time: ticks run
        ch = p.stderr.read(1)
        if not ch:
            break
        seen += ch
        if ch in "\r\n" and any(float(m) > 0 for m in ran.findall(seen[-200:])):
            break
    assert any(float(m) > 0 for m in ran.findall(seen)), seen
    time.sleep(0.5)
    for s in signals:
        p.send_signal(s)
        time.sleep(0.02)
    out_text, err = p.communicate(timeout=300)
    return p.returncode, out_text, seen + err


def test_sigterm_mid_run_keeps_a_loadable_partial_log(tmp_path):
    out = tmp_path / "run.npz"
    code, stdout, err = _signal_mid_run(out, signal.SIGTERM)
    assert code == 128 + signal.SIGTERM == 143
    assert "Traceback" not in err
    assert "interrupted by SIGTERM at t = " in err and f"partial log: {out}" in err
    assert "stopped             interrupted" in stdout  # the summary is printed
    log = Log.load(out)
    assert log.interrupted and log.metadata["stop_signal"] == "SIGTERM"
    assert 0 < log.t[-1] < 60.0


def test_a_second_signal_while_stopping_keeps_the_first_exit_code(tmp_path):
    out = tmp_path / "run.npz"
    code, _, err = _signal_mid_run(out, signal.SIGHUP, signal.SIGINT)
    assert code == 128 + signal.SIGHUP
    assert "Traceback" not in err and "interrupted by SIGHUP" in err
    assert Log.load(out).metadata["stop_signal"] == "SIGHUP"


def test_sigterm_stops_a_study_after_the_case_it_interrupts(tmp_path):
    """The study does not go on to the next surface: it summarizes what ran and exits 143."""
    run = ["study", "surfaces", "--surfaces", "hard,soft", "--duration", "60", "--progress"]
    code, stdout, err = _signal_mid_run(tmp_path, signal.SIGTERM, run=run)
    assert code == 143
    assert "Traceback" not in err
    assert "interrupted by SIGTERM on surface 'hard'" in err and "1 case(s) run" in err
    assert not (tmp_path / "trot_soft.npz").exists() and not any(tmp_path.glob("*_soft*"))
    hard = [p for p in tmp_path.glob("*.npz")]
    assert len(hard) == 1 and Log.load(hard[0]).metadata["stop_signal"] == "SIGTERM"
    assert (tmp_path / "summary.txt").exists()


def test_handler_raises_once_and_defers_while_saving():
    before = signal.getsignal(signal.SIGTERM)
    with handle_stop_signals() as state:
        with pytest.raises(RunInterrupted) as e:
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(1)  # the handler runs here
        assert e.value.signal_name == "SIGTERM" and state.exit_code == 143
        os.kill(os.getpid(), signal.SIGINT)  # a second one: noted, not raised
        time.sleep(0.05)
    assert state.received == signal.SIGTERM and not state.deferred
    with handle_stop_signals() as state:
        with saving():
            os.kill(os.getpid(), signal.SIGHUP)  # during a save: deferred
            time.sleep(0.05)
        assert state.deferred and state.exit_code == 129
    assert signal.getsignal(signal.SIGTERM) == before  # restored
    assert exit_code("SIGINT") == 130 and exit_code("SIGTERM") == 143
