"""``quad sweep``: study cases over surfaces × frequency × speed × robot × seed, in parallel."""

from __future__ import annotations

import argparse

from quadwbc import models
from quadwbc.sim.app.budget import check_seed
from quadwbc.sim.app.commands.study import add_case_arguments, case_settings, check_case_size
from quadwbc.sim.app.errors import CLIError, SweepError
from quadwbc.sim.app.files import writable_dir
from quadwbc.sim.app.progress_options import add_progress_arguments, progress_choice
from quadwbc.sim.app.study_case import StudyCase
from quadwbc.sim.app.sweep import SweepSpec, run_sweep
from quadwbc.sim.app.sweep_pool import START_METHODS
from quadwbc.sim.surface import SURFACE_NAMES


def _floats(text: str, name: str) -> tuple[float, ...]:
    try:
        vals = tuple(float(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise CLIError(f"--{name} must be comma-separated numbers, got {text!r}") from None
    if not vals:
        raise CLIError(f"--{name} is empty")
    return vals


def _names(text: str, name: str) -> tuple[str, ...]:
    vals = tuple(x.strip() for x in text.split(",") if x.strip())
    if not vals:
        raise CLIError(f"--{name} is empty")
    return vals


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``sweep`` sub-command."""
    p = sub.add_parser(
        "sweep", help="many study cases in parallel (local worker processes or dask)",
        description="Run the study case for every combination of the comma-separated "
                    "values, in parallel on local worker processes that start once and run "
                    "many cases (default) or on an existing dask.distributed scheduler "
                    "(--scheduler; pip install 'quadwbc[dask]'). A failed or crashed case "
                    "is reported; the others are saved.")
    p.add_argument("--robots", default="fivebar12",
                   help=f"robot names of {', '.join(models.available())} (default fivebar12)")
    p.add_argument("--surfaces", default="hard,soft",
                   help=f"surface names of {', '.join(SURFACE_NAMES)} (default hard,soft)")
    p.add_argument("--frequencies", default="1.5", help="gait frequencies [Hz] (default 1.5)")
    p.add_argument("--speeds", default="0.1", help="forward speeds [m/s] (default 0.1)")
    p.add_argument("--seeds", default="0",
                   help="simulator and sensor noise seeds (default 0)")
    add_case_arguments(p, duration=4.0, settle=1.0, per="case")
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                   help="an existing dask scheduler (default: local worker processes)")
    p.add_argument("--workers", type=int, default=2, help="local worker processes (default 2)")
    p.add_argument("--start-method", choices=START_METHODS, default=None,
                   help="how the local workers start (default: fork on Linux, forked from "
                        "the warmed-up parent; else spawn)")
    p.add_argument("--serial", action="store_true", help="run in this process, no dask")
    p.add_argument("--out", default="sweep", help="output directory (logs, sweep.txt/json)")
    add_progress_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Validate every case, run the sweep, print the table; exit 1 if a case failed."""
    try:
        seeds = tuple(int(x) for x in args.seeds.split(",") if x.strip())
    except ValueError:
        raise CLIError(f"--seeds must be comma-separated integers, got {args.seeds!r}") from None
    if not seeds:
        raise CLIError("--seeds is empty")
    for seed in seeds:
        check_seed(seed, CLIError)
    if args.workers < 1:
        raise CLIError(f"--workers must be >= 1, got {args.workers}")
    if args.scheduler is not None and "://" not in args.scheduler:
        raise SweepError(f"scheduler address {args.scheduler!r} has no protocol; use "
                         "tcp://HOST:PORT")
    robots = _names(args.robots, "robots")
    base = StudyCase(robot=robots[0], **case_settings(args))
    frequencies = _floats(args.frequencies, "frequencies")
    check_case_size(base, tuple(f for f in frequencies if f > 0))
    spec = SweepSpec(robots=robots, surfaces=_names(args.surfaces, "surfaces"),
                     frequencies=frequencies,
                     speeds=_floats(args.speeds, "speeds"), seeds=seeds, base=base)
    cases = spec.cases()  # validates every combination before any work
    out = writable_dir(args.out, "--out")
    print(f"sweep: {len(cases)} cases -> {out}/")
    outcomes, table = run_sweep(spec, out, scheduler=args.scheduler, n_workers=args.workers,
                                serial=args.serial, progress=progress_choice(args),
                                start_method=args.start_method)
    print(table)
    print(f"wrote {out}/sweep.txt, {out}/sweep.json and the logs of the cases that ran")
    return 0 if all(o.ok for o in outcomes) else 1
