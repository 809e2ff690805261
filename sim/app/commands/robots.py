"""``quad robots``: the registry as a table."""

from __future__ import annotations

import argparse

from quadwbc import models
from quadwbc.models.kinematics import leg_length


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``robots`` sub-command."""
    p = sub.add_parser("robots", help="list the robots of the registry")
    p.add_argument("names", nargs="*", metavar="NAME", help="only these robots (default: all: "
                   f"{', '.join(models.available())})")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print name, actuated joints, mass, base height, leg length and source."""
    rows = [("name", "joints", "mass [kg]", "base height [m]", "leg length [m]", "source")]
    robots = [models.load(name) for name in (args.names or models.available())]
    for r in robots:
        name = r.name
        rows.append((name, str(int(r.actuated.sum())), f"{r.mass:.2f}",
                     f"{r.base_height_nominal:.3f}", f"{leg_length(r):.3f}",
                     r.source.split(":")[0]))
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    for k, row in enumerate(rows):
        print("  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip())
        if k == 0:
            print("  ".join("-" * w for w in widths))
    return 0
