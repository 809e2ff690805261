"""The ``quad`` command line (the app layer).

Each sub-command lives in ``sim/commands/<name>.py`` and exposes
``register(subparsers)``, which adds its parser and sets ``func(args) -> int``.
Errors of any package become one line on stderr and a non-zero exit.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys

#: Sub-command modules under ``sim.commands``, in ``quad --help`` order.
COMMANDS = ("robots", "trajopt", "sim", "view", "plot", "demo", "study", "sweep")


class CLIError(Exception):
    """Bad command-line input: the message says what was wrong and what is allowed."""


def _error_roots() -> tuple[type[BaseException], ...]:
    roots: list[type[BaseException]] = [CLIError]
    for module, name in (
        ("quadwbc.models.errors", "ModelError"),
        ("quadwbc.sim.errors", "SimError"),
        ("quadwbc.wbc.errors", "WBCError"),
        ("quadwbc.trajopt.errors", "TrajoptError"),
    ):
        try:
            roots.append(getattr(importlib.import_module(module), name))
        except (ImportError, AttributeError):
            pass
    return tuple(roots)


def build_parser() -> argparse.ArgumentParser:
    """The ``quad`` parser with every registered sub-command."""
    parser = argparse.ArgumentParser(
        prog="quad", description="quadwbc: trot optimization, whole-body control, simulation."
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMANDS:
        importlib.import_module(f"quadwbc.sim.commands.{name}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``quad``; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.DEBUG if args.verbose else logging.INFO, format="%(message)s"
    )
    try:
        return int(args.func(args) or 0)
    except _error_roots() as exc:
        print(f"quad {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"quad {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
