"""``quad sim --serve`` and ``quad sim --connect``: the scenario split over the DDS bridge.

The server builds the scenario as ``quad sim`` does and runs it with a
``sim.bridge.server.RemoteController`` in place of the controller; the client builds the
same scenario (the same options) and runs its controller in ``serve_controller``. The
log of the server is the run's log, with ``metadata["bridge"]`` (round trips, refused
commands, the watchdog).
"""

from __future__ import annotations

import argparse
import dataclasses
import logging
import sys

from quadwbc.sim.app.errors import CLIError
from quadwbc.sim.app.options import ScenarioOptions
from quadwbc.sim.app.scenario import ScenarioResult, build_scenario, run_scenario
from quadwbc.sim.bridge import LOCKSTEP, MODES, REALTIME, TYPES, UNITREE, BridgeSettings
from quadwbc.sim.interrupt import saving
from quadwbc.sim.log_fallback import save_log

logger = logging.getLogger(__name__)


def add_bridge_arguments(p: argparse.ArgumentParser) -> None:
    """``--domain``, ``--address``, ``--topic-prefix``, ``--connect-timeout``."""
    d = BridgeSettings()
    p.add_argument("--domain", type=int, default=d.domain, metavar="ID",
                   help=f"DDS domain id 0..232 of the bridge (default {d.domain}; the server "
                        "takes the port 7444 + 250 ID)")
    p.add_argument("--address", default=d.address,
                   help="IPv4 address of the one interface the bridge uses (default "
                        f"{d.address}: loopback only; name another only on purpose)")
    p.add_argument("--topic-prefix", default=d.topic_prefix, metavar="PREFIX",
                   help="prefix of the topics rt/lowstate and rt/lowcmd (default none)")
    p.add_argument("--connect-timeout", type=float, default=d.connect_timeout_s,
                   metavar="S", help="how long to wait for the other side [s] (default "
                                     f"{d.connect_timeout_s:g})")


def add_serve_arguments(p: argparse.ArgumentParser) -> None:
    """``--serve`` / ``--connect`` and their bridge options on ``quad sim``."""
    d = BridgeSettings()
    g = p.add_argument_group("bridge (--serve, --connect)")
    side = g.add_mutually_exclusive_group()
    side.add_argument("--serve", action="store_true",
                      help="run the simulator as a DDS server: publish rt/lowstate, apply the "
                           "rt/lowcmd of a separate controller process (quad sim --connect "
                           "with the same options, or any client of sim.bridge.messages)")
    side.add_argument("--connect", action="store_true",
                      help="run only the controller, as a client of a quad sim --serve given "
                           "the same scenario options; the server keeps the log")
    g.add_argument("--stop-after", type=int, default=None, metavar="TICKS",
                   help="--connect: stop sending after this many commands (to try the "
                        "server's watchdog)")
    g.add_argument("--idle-timeout", type=float, default=10.0, metavar="S",
                   help="--connect: end when no state arrives for S seconds (default 10)")
    g.add_argument("--bridge-mode", default=d.mode, choices=MODES,
                   help="lockstep: wait for each command (deterministic); realtime: wall "
                        f"clock, hold the last command (default {d.mode})")
    g.add_argument("--bridge-types", default=d.types, choices=TYPES,
                   help="--serve: the messages of rt/lowstate and rt/lowcmd: quadwbc (the "
                        "native float64 types of sim.bridge.messages) or unitree (Unitree "
                        "SDK2's unitree_go LowState_/LowCmd_, float32, CRC checked; for go1, "
                        "go2, a1: an unmodified unitree_sdk2py client drives the robot) "
                        f"(default {d.types})")
    g.add_argument("--watchdog", type=float, default=d.watchdog_s, metavar="S",
                   help="no valid command for S seconds of wall time: safe mode, the joints "
                        f"damped while the robot lies down (default {d.watchdog_s:g})")
    add_bridge_arguments(g)


def bridge_settings(args: argparse.Namespace, mode: str = LOCKSTEP,
                    watchdog_s: float | None = None, types: str | None = None
                    ) -> BridgeSettings:
    """The ``BridgeSettings`` of parsed arguments (``BridgeError`` on bad values)."""
    d = BridgeSettings()
    return BridgeSettings(domain=args.domain, address=args.address,
                          topic_prefix=args.topic_prefix, mode=mode,
                          watchdog_s=d.watchdog_s if watchdog_s is None else watchdog_s,
                          connect_timeout_s=args.connect_timeout,
                          types=d.types if types is None else types)


def serve_settings(args: argparse.Namespace) -> BridgeSettings:
    """The server's settings (``quad sim --serve``); bridge options need ``--serve``."""
    return bridge_settings(args, args.bridge_mode, args.watchdog, args.bridge_types)


def refuse_bridge_contradictions(args: argparse.Namespace) -> None:
    """Refuse what a bridged side would ignore (one line naming both).

    Raises:
        CLIError: ``--out``, ``--viz`` or ``--realtime`` with ``--connect`` (the server
            keeps the log, paces the run and is what a viewer would show),
            ``--stop-after`` without ``--connect``, or ``--bridge-types unitree`` with
            ``--connect`` (its client is any unitree_sdk2py program).
    """
    if args.connect and args.bridge_types == UNITREE:
        raise CLIError("--bridge-types unitree cannot be used with --connect: the client of "
                       "a Unitree-typed server is a unitree_sdk2py program (see "
                       "sim/bridge/examples/unitree_stand.py)")
    if args.connect:
        for flag, given in (("--out", args.out is not None), ("--viz", args.viz),
                            ("--realtime", args.realtime)):
            if given:
                raise CLIError(f"{flag} cannot be used with --connect: the server (quad sim "
                               "--serve) keeps the log and the clock")
    elif args.stop_after is not None:
        raise CLIError("--stop-after needs --connect (only a client stops sending)")


def connect_scenario(opt: ScenarioOptions, settings: BridgeSettings, stop_after: int | None,
                     idle_timeout_s: float, progress: bool | None = None) -> int:
    """Build the scenario's controller and answer the server's states; the exit code.

    0 when the server ended the run (or ``stop_after`` commands were sent, or its
    watchdog took over), 1 when it went silent.

    Raises:
        BridgeError: No server answered within ``settings.connect_timeout_s``.
    """
    # heavy: cyclonedds (the DDS library) only for a bridged run, not for quad --help
    from quadwbc.sim.bridge.client import serve_controller

    sc = build_scenario(opt, progress)
    print(f"quad sim --connect: {opt.controller} for {opt.robot} on {settings.address}, DDS "
          f"domain {settings.domain}; waiting for quad sim --serve", file=sys.stderr, flush=True)
    res = serve_controller(sc.controller, settings, idle_timeout_s=idle_timeout_s,
                           stop_after_ticks=stop_after)
    print(f"quad sim --connect: {res.stop_reason} after {res.ticks} commands (t = "
          f"{res.t_last:.3f} s)", file=sys.stderr)
    return 0 if res.stop_reason in ("ended", "stopped", "safe mode") else 1


def serve_scenario(opt: ScenarioOptions, settings: BridgeSettings,
                   progress: bool | None = None) -> ScenarioResult:
    """Build the scenario, wait for a client, run it over the bridge, keep the log.

    Raises:
        BridgeError: The port is in use or no client connected in time.
        CLIError: ``--viz`` with ``--serve``.
    """
    # heavy: cyclonedds (the DDS library) only for a bridged run, not for quad --help
    from quadwbc.sim.bridge.server import RemoteController

    if opt.viz:
        raise CLIError("--viz cannot be used with --serve (watch the client's side instead)")
    if settings.mode == REALTIME and not opt.realtime:
        opt = dataclasses.replace(opt, realtime=True)
    sc = build_scenario(opt, progress)
    remote = RemoteController(sc.simulator, settings)
    print(f"quad sim --serve: {settings.mode}, {settings.types} types, on "
          f"{settings.address}, DDS domain {settings.domain}, topics "
          f"{settings.topic('rt/lowstate')} and {settings.topic('rt/lowcmd')}; waiting for a "
          "client",
          file=sys.stderr, flush=True)
    if not settings.loopback:
        logger.warning("quad sim --serve: the bridge is on %s, not loopback: reachable from "
                       "that network", settings.address)
    if not remote.wait_for_client():
        raise CLIError(f"no client connected within {settings.connect_timeout_s:g} s "
                       "(start quad sim --connect with the same options, or raise "
                       "--connect-timeout)")
    try:
        res = run_scenario(opt, progress=progress,
                           scenario=dataclasses.replace(sc, controller=remote))
    finally:
        remote.finish()
    meta = {**res.log.metadata, "bridge": remote.describe()}
    log = dataclasses.replace(res.log, metadata=meta)
    if opt.out is not None:
        with saving():  # the bridge's numbers join the log already saved by sim.run
            log = save_log(log, opt.out)
    return dataclasses.replace(res, log=log)


def bridge_line(bridge: dict) -> str:
    """One summary line of a bridged run: round trips, refusals, the watchdog."""
    rt = bridge["round_trip"]
    parts = [f"bridge ({bridge['mode']}): round trip median {rt['median_ms']:.3f} ms, "
             f"p99 {rt['p99_ms']:.3f} ms, jitter (std) {rt['jitter_ms']:.3f} ms over "
             f"{rt['n']} commands"]
    if bridge["refused"]:
        parts.append("refused " + ", ".join(f"{n} x {k}" for k, n in bridge["refused"].items()))
    wd = bridge["watchdog"]
    if wd is not None:
        parts.append(f"watchdog fired at t = {wd['t']:.3f} s after {wd['waited_s']:.3f} s")
    return "; ".join(parts)
