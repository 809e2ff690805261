"""``quad plot run.npz [other.npz] --out figs/``: the two papers' figures as PNG and PDF.

One log: joint angles and torques of one leg over the last gait cycles, the
actuator torques (``--ncm`` for N·cm) and the contact force per leg. A second
log (same robot, e.g. the soft-ground run) adds the overlay of both.
"""

from __future__ import annotations

import argparse

from quadwbc import models
from quadwbc.models import LEG_NAMES
from quadwbc.sim.app.errors import CLIError
from quadwbc.sim.app.files import load_log, writable_dir
from quadwbc.sim.app.names import one_of


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``plot`` sub-command."""
    p = sub.add_parser("plot", help="write the two papers' figures of a run log (PNG + PDF)",
                       description=__doc__.splitlines()[0].replace("``", ""))
    p.add_argument("log", help="run log (.npz)")
    p.add_argument("other", nargs="?", help="second run log to overlay (e.g. soft ground)")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created)")
    p.add_argument("--leg", default="LF", help="leg of the per-leg figures: "
                   f"{one_of(LEG_NAMES)} (default LF)")
    p.add_argument("--ncm", action="store_true",
                   help="actuator torques in N·cm (the five-bar paper's unit)")
    p.add_argument("--robot", help="expected robot name (error if a log is of another robot): "
                   f"{one_of(models.available())}")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Validate everything, then write the figures and list them."""
    # matplotlib is a heavy import that only this command needs (not `quad --help`)
    from quadwbc.sim.analysis.plots import write_all

    if args.leg not in LEG_NAMES:
        raise CLIError(f"--leg {args.leg!r} is not a leg; allowed: {', '.join(LEG_NAMES)}")
    out = writable_dir(args.out, "output directory")
    log, robot = load_log(args.log, args.robot)
    other = None
    if args.other:
        other, robot_b = load_log(args.other, args.robot)
        if robot_b.name != robot.name:
            raise CLIError(f"{args.other} is a log of robot {robot_b.name!r} but {args.log} "
                           f"of {robot.name!r}; the overlay needs the same robot")
    files = write_all(log, robot, out, leg=args.leg, ncm=args.ncm, other=other)
    pngs = [f for f in files if f.suffix == ".png"]
    print(f"wrote {len(files)} files ({len(pngs)} figures, PNG + PDF) to {out}:")
    for f in pngs:
        print(f"  {f.name} (+ .pdf)")
    return 0
