"""The HIL bridge's speed: lockstep ticks/s over DDS vs in-process, and round trips.

1. ``quad sim`` in-process vs ``quad sim --serve`` + ``quad sim --connect`` (lockstep) on the
   same scenario: control ticks per second of wall time (``wall_time_s`` of the logs).
2. The transport alone: a ``LowState``-sized ping answered by a ``LowCmd``-sized pong
   from a second process, Cyclone DDS on loopback (the bridge's configuration), and LCM
   (``lcm``, udpm multicast) in a private network namespace with only ``lo`` when
   ``unshare -n`` works and ``lcm`` is installed — LCM's UDP multicast would otherwise
   use the machine's default interface.
3. A real-time run over the bridge at 500 Hz and 1 kHz: the round trips the server
   measured (median, p99, jitter) and how many ticks got a fresh command.

    .venv/bin/python benchmarks/hil.py [--duration 2] [--n 2000] [--rounds 3] [--skip-lockstep]
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from quadwbc.sim import Log
from quadwbc.sim.bridge import BridgeSettings

QUAD = [sys.executable, "-m", "quadwbc.sim.app.cli"]
ENV = {**os.environ, "OMP_NUM_THREADS": "1"}

ECHO = r'''
import sys, time
import numpy as np
kind, role, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
STATE, CMD = bytes(760), bytes(520)
if kind == "dds":
    from cyclonedds.domain import Domain, DomainParticipant
    from cyclonedds.topic import Topic
    from cyclonedds.pub import DataWriter
    from cyclonedds.sub import DataReader
    from quadwbc.sim.bridge import BridgeSettings
    from quadwbc.sim.bridge.transport import QOS, HISTORY
    from quadwbc.sim.bridge.settings import SERVER_INDEX
    from quadwbc.sim.bridge.messages import LowCmd, LowState
    from cyclonedds.core import WaitSet, ReadCondition, ViewState, InstanceState, SampleState
    from cyclonedds.util import duration
    st = BridgeSettings(domain=int(sys.argv[4]))
    _domain = Domain(st.domain, st.dds_config(SERVER_INDEX if role == "echo" else None))
    dp = DomainParticipant(st.domain)
    nj = 12
    state = LowState(0, 0.0, 0, [0.1] * nj, [0.1] * nj, [0.1] * nj, [0, 0, 0, 1.0], [0.0] * 3,
                     [0.0] * 3, [0.0] * 4, [True] * 4, [0.1] * 19, [0.1] * 18)
    cmd = LowCmd(0, [0.1] * nj, [0.1] * nj, [0.1] * nj, [1.0] * nj, [0.1] * nj)
    a, b = (LowState, LowCmd) if role == "echo" else (LowCmd, LowState)
    r = DataReader(dp, Topic(dp, "bench/" + a.__name__, a), qos=QOS)
    w = DataWriter(dp, Topic(dp, "bench/" + b.__name__, b), qos=QOS)
    cond = ReadCondition(r, ViewState.Any | InstanceState.Any | SampleState.NotRead)
    ws = WaitSet(dp); ws.attach(cond)
    while not (w.get_publication_matched_status().current_count
               and r.get_subscription_matched_status().current_count):
        time.sleep(0.01)
    def recv():
        while True:
            got = r.take(N=HISTORY, condition=cond)
            if got:
                return got[-1]
            ws.wait(duration(seconds=5))
    if role == "echo":
        for _ in range(n + 50):
            s = recv(); cmd.tick = s.tick; w.write(cmd)
    else:
        rtt = []
        for k in range(n + 50):
            state.tick = k; t0 = time.perf_counter(); w.write(state)
            while recv().tick != k:
                pass
            rtt.append(time.perf_counter() - t0)
        print(" ".join(f"{x:.9f}" for x in rtt[50:]))
else:
    import lcm, select
    lc = lcm.LCM("udpm://239.255.76.67:7667?ttl=0")
    got = []
    lc.subscribe("PONG" if role == "ping" else "PING", lambda ch, data: got.append(data))
    if role == "echo":
        for _ in range(n + 50):
            while not got:
                lc.handle()
            got.clear(); lc.publish("PONG", CMD)
    else:
        time.sleep(0.5)
        rtt = []
        for k in range(n + 50):
            t0 = time.perf_counter(); lc.publish("PING", STATE)
            while not got:
                lc.handle()
            got.clear(); rtt.append(time.perf_counter() - t0)
        print(" ".join(f"{x:.9f}" for x in rtt[50:]))
'''


def _stats(rtt_s) -> str:
    x = np.asarray(rtt_s) * 1e3
    return f"{np.median(x):9.3f} {np.percentile(x, 99):9.3f} {x.size:6d}"


def _pair(args: list[str], tmp: str, domain: int) -> tuple[float, float, dict, bool]:
    """One in-process run and one over the bridge: ticks/s of each, the round trips."""
    subprocess.run(QUAD + ["sim", *args, "--out", f"{tmp}/in.npz"], env=ENV, check=True,
                   capture_output=True)
    br = ["--domain", str(domain)]
    server = subprocess.Popen(QUAD + ["sim", *args, "--serve", "--watchdog", "60", *br,
                                      "--out", f"{tmp}/served.npz"], env=ENV,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    client = subprocess.run(QUAD + ["sim", *args, "--connect", *br], env=ENV,
                            capture_output=True)
    server.communicate()
    assert server.returncode == 0 and client.returncode == 0
    a, b = Log.load(f"{tmp}/in.npz"), Log.load(f"{tmp}/served.npz")
    same = all(np.array_equal(getattr(a, k), getattr(b, k)) for k in ("q", "v", "tau"))
    return (len(a) / a.metadata["wall_time_s"], len(b) / b.metadata["wall_time_s"],
            b.metadata["bridge"]["round_trip"], same)


def lockstep(duration: float, rounds: int) -> None:
    run = ["--robot", "solo12", "--duration", str(duration), "--seed", "1", "-q"]
    domain = 150 + os.getpid() % 50
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for controller in ("rnea-pd", "wbc"):
            args = run + ["--controller", controller]
            if controller == "rnea-pd":
                args += ["--state", "truth"]
            res = [_pair(args, tmp, domain) for _ in range(rounds)]  # alternated
            ra = float(np.median([r[0] for r in res]))
            rb = float(np.median([r[1] for r in res]))
            med = float(np.median([r[2]["median_ms"] for r in res]))
            p99 = float(np.median([r[2]["p99_ms"] for r in res]))
            same = all(r[3] for r in res)
            rows.append(f"{controller:8s} {ra:12.0f} {rb:12.0f} {rb / ra:7.2f} "
                        f"{med:9.3f} {p99:9.3f} {str(same):>9s}")
    print(f"lockstep, solo12 trot {duration:g} s (control 1 kHz), median of {rounds} "
          "alternated rounds: ticks/s of wall time")
    print("ctrl      in-process   over DDS   ratio  rtt med ms  p99 ms  identical")
    print("\n".join(rows))


def realtime(duration: float) -> None:
    """A real-time run over the bridge: the round trips the server measured."""
    args = ["--robot", "solo12", "--duration", str(duration), "--seed", "1", "-q",
            "--controller", "rnea-pd", "--state", "truth", "--sensors", "ideal"]
    domain = 100 + os.getpid() % 50
    print(f"\nreal-time, solo12 rnea-pd {duration:g} s: the server's round trips")
    print("control    median ms   p99 ms  jitter ms  max ms  commands  ticks")
    with tempfile.TemporaryDirectory() as tmp:
        for dt in ("0.002", "0.001"):
            br = ["--domain", str(domain), "--control-dt", dt]
            server = subprocess.Popen(QUAD + ["sim", *args, *br, "--serve", "--bridge-mode",
                                              "realtime", "--watchdog", "5", "--out",
                                              f"{tmp}/rt.npz"], env=ENV,
                                      stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            subprocess.run(QUAD + ["sim", *args, *br, "--connect"], env=ENV,
                           capture_output=True)
            server.communicate()
            log = Log.load(f"{tmp}/rt.npz")
            rt = log.metadata["bridge"]["round_trip"]
            print(f"{1 / float(dt):5.0f} Hz {rt['median_ms']:11.3f} {rt['p99_ms']:8.3f} "
                  f"{rt['jitter_ms']:10.3f} {rt['max_ms']:7.2f} {rt['n']:9d} {len(log):6d}")


def transport(n: int) -> None:
    print(f"\ntransport round trip (LowState ~760 B out, LowCmd ~520 B back), {n} pings")
    print("middleware              median ms   p99 ms      n")
    domain = 200 + os.getpid() % 30
    with tempfile.NamedTemporaryFile("w", suffix=".py", delete=False) as f:
        f.write(ECHO)
    try:
        echo = subprocess.Popen([sys.executable, f.name, "dds", "echo", str(n), str(domain)],
                                env=ENV)
        out = subprocess.run([sys.executable, f.name, "dds", "ping", str(n), str(domain)],
                             env=ENV, capture_output=True, text=True, check=True).stdout
        echo.wait()
        print(f"cyclonedds (loopback)  {_stats([float(x) for x in out.split()])}")
        if shutil.which("unshare") is None:
            print("lcm: not measured (no unshare for a private network namespace)")
            return
        both = (f"ip link set lo up && ip route add 224.0.0.0/4 dev lo && "
                f"({sys.executable} {f.name} lcm echo {n} & "
                f"{sys.executable} {f.name} lcm ping {n}; wait)")
        res = subprocess.run(["unshare", "-n", "sh", "-c", both], env=ENV, capture_output=True,
                             text=True)
        if res.returncode != 0 or not res.stdout.strip():
            print(f"lcm: not measured ({(res.stderr.strip().splitlines() or ['?'])[-1]})")
            return
        print(f"lcm (udpm, netns lo)   {_stats([float(x) for x in res.stdout.split()])}")
    finally:
        Path(f.name).unlink()


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=2.0)
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--skip-lockstep", action="store_true")
    args = ap.parse_args()
    BridgeSettings()  # the bridge imports
    t0 = time.perf_counter()
    transport(args.n)
    realtime(args.duration)
    if not args.skip_lockstep:
        print()
        lockstep(args.duration, args.rounds)
    print(f"\n({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
