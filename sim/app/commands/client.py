"""``quad client``: run quadwbc's controller as a separate process against ``quad sim --serve``.

It takes the scenario options of ``quad sim`` (the same robot, gait, controller,
estimator and seed build the same controller; the simulator's options are the
server's) and answers every state the server publishes with that controller's command.
"""

from __future__ import annotations

import argparse
import sys

from quadwbc.sim.app.commands.sim import add_scenario_arguments, scenario_options
from quadwbc.sim.app.scenario import build_scenario
from quadwbc.sim.app.serve import add_bridge_arguments, bridge_settings


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``client`` sub-command."""
    p = sub.add_parser(
        "client", help="run the controller as a separate process over the DDS bridge",
        description="Build the controller of a quad sim scenario and drive the robot of a "
                    "quad sim --serve over DDS (rt/lowstate in, rt/lowcmd out) until the "
                    "server ends the run. Give the scenario options the server was given.")
    add_scenario_arguments(p)
    add_bridge_arguments(p)
    p.add_argument("--stop-after", type=int, default=None, metavar="TICKS",
                   help="stop sending after this many commands (to try the server's "
                        "watchdog)")
    p.add_argument("--idle-timeout", type=float, default=10.0, metavar="S",
                   help="end when no state arrives for S seconds (default 10)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Build the controller, connect, answer every state; 0 when the server ended the run."""
    # heavy: cyclonedds (the DDS library) only for a bridged run, not for quad --help
    from quadwbc.sim.bridge.client import serve_controller

    opt = scenario_options(args)
    settings = bridge_settings(args)
    sc = build_scenario(opt, progress=False)
    print(f"quad client: {opt.controller} for {opt.robot} on {settings.address}, DDS domain "
          f"{settings.domain}; waiting for quad sim --serve", file=sys.stderr, flush=True)
    res = serve_controller(sc.controller, settings, idle_timeout_s=args.idle_timeout,
                           stop_after_ticks=args.stop_after)
    print(f"quad client: {res.stop_reason} after {res.ticks} commands (t = {res.t_last:.3f} s)",
          file=sys.stderr)
    return 0 if res.stop_reason in ("ended", "stopped", "safe mode") else 1
