"""The ``quad`` command line (the app layer).

Each sub-command lives in ``sim/app/commands/<name>.py`` and exposes
``register(subparsers)``, which adds its parser and sets ``func(args) -> int``.
Errors of any package become one line on stderr and exit code 2 (usage errors too:
``sim.app.parser``); SIGINT, SIGTERM and SIGHUP stop a command as Ctrl-C does
(``sim.interrupt``: a run keeps its log so far) with exit code ``128 + signal``.
"""

from __future__ import annotations

import argparse
import logging
import sys

from quadwbc.models.errors import ModelError
from quadwbc.sim.app.commands import (
    demo,
    listings,
    plot,
    robots,
    sim,
    study,
    sweep,
    trajopt,
    view,
)
from quadwbc.sim.app.errors import CLIError
from quadwbc.sim.app.parser import QuadParser, unknown_option
from quadwbc.sim.errors import SimError
from quadwbc.sim.interrupt import (
    exit_code,
    handle_stop_signals,
    ignore_stop_signals,
    interrupt_signal,
)
from quadwbc.trajopt.errors import TrajoptError
from quadwbc.wbc.errors import WBCError

#: The sub-command modules, in ``quad --help`` order.
COMMANDS = (robots, listings, trajopt, sim, view, plot, demo, study, sweep)
#: The exceptions ``quad`` reports as one line (exit code 2).
ERROR_ROOTS: tuple[type[BaseException], ...] = (CLIError, ModelError, SimError, WBCError,
                                                TrajoptError)


def build_parser() -> argparse.ArgumentParser:
    """The ``quad`` parser with every registered sub-command."""
    parser = QuadParser(
        prog="quad", description="quadwbc: trot optimization, whole-body control, simulation."
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for command in COMMANDS:
        command.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``quad``; returns the exit code."""
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    args, extras = parser.parse_known_args(argv)
    if extras:
        unknown_option(parser, argv, extras)
    logging.basicConfig(
        level=logging.DEBUG if args.verbose else logging.INFO, format="%(message)s"
    )
    try:
        with handle_stop_signals() as stop:
            try:
                code = int(args.func(args) or 0)
            except ERROR_ROOTS as exc:
                print(f"quad {args.command}: error: {exc}", file=sys.stderr)
                return 2
            except KeyboardInterrupt as exc:  # Ctrl-C, SIGTERM or SIGHUP (sim.interrupt)
                name = interrupt_signal(exc)
                print(f"quad {args.command}: interrupted by {name}", file=sys.stderr)
                return exit_code(name)
            if stop.deferred and code == 0:  # a signal while saving: done, but say it stopped
                return stop.exit_code
            return code
    finally:
        if stop.received is not None:  # stopping: a later signal keeps the first's exit code
            ignore_stop_signals()


if __name__ == "__main__":
    sys.exit(main())
