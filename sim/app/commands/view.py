"""``quad view run.npz [--html run.html]``: replay a saved run in meshcat.

Without ``--html`` a meshcat server on 127.0.0.1 serves the replay (meshcat's
animation controls: Open Controls -> Animations -> play / pause / time) until
Ctrl-C. With ``--html`` one standalone file is written that replays offline
from disk.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import zipfile
from pathlib import Path


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``view`` sub-command."""
    p = sub.add_parser("view", help="replay a run log in the browser (meshcat) or as one HTML file",
                       description=__doc__.splitlines()[0].replace("``", ""))
    p.add_argument("log", help="run log (.npz written by quad sim / sim.Log.save)")
    p.add_argument("--html", metavar="FILE", help="write a standalone HTML replay instead of "
                   "serving it live")
    p.add_argument("--robot", help="expected robot name (error if the log is of another robot)")
    p.add_argument("--reference", metavar="REF.npz",
                   help="trajopt.Reference tracked in the run: draw its foot targets and base")
    p.add_argument("--port", type=int, help="web port of the live view (default: first free "
                   "from 7000); an explicit port that is in use is an error")
    p.add_argument("--fps", type=float, default=30.0, help="replay frame rate [1/s] (default 30)")
    p.add_argument("--cones", action="store_true", help="draw the friction cones")
    p.add_argument("--geometry", choices=("visual", "collision"), default="visual",
                   help="robot geometry to draw: its meshes (default) or its collision "
                   "shapes (a much smaller HTML file)")
    p.set_defaults(func=run)


def load_log(path: str | os.PathLike, robot: str | None = None):
    """Load a ``sim.Log`` for a command, or raise ``CLIError`` with one clear line.

    Args:
        path: The ``.npz`` file.
        robot: If given, the log must be of this robot.
    """
    import numpy as np

    from quadwbc import sim
    from quadwbc.sim.cli import CLIError

    p = Path(path)
    if not p.exists():
        raise CLIError(f"log file {p} does not exist")
    if not p.is_file():
        raise CLIError(f"log path {p} is not a file")
    try:
        log = sim.Log.load(p)
    except sim.SimError as exc:
        msg = _first_line(exc)
        if "pickled" in msg:  # numpy's wording for a file that is not an .npz archive
            msg = f"{p} is not a sim.Log .npz file (not an .npz archive)"
        raise CLIError(msg) from exc
    except (zipfile.BadZipFile, EOFError, OSError, ValueError) as exc:
        raise CLIError(f"{p} is not a readable sim.Log .npz (truncated or another format: "
                       f"{_first_line(exc)})") from exc
    if len(log) == 0 or log.q.ndim != 2 or not np.all(np.isfinite(log.q)):
        raise CLIError(f"{p} holds no usable samples ({len(log)} rows)")
    name = str(log.metadata.get("robot", ""))
    if robot is not None and name != robot:
        raise CLIError(f"{p} is a log of robot {name!r}, not {robot!r}")
    try:
        from quadwbc import models

        r = models.load(name)
    except Exception as exc:  # noqa: BLE001 - unknown robot in a foreign log
        raise CLIError(f"{p} names robot {name!r}, which is not in the registry") from exc
    if log.q.shape[1] != r.nq:
        raise CLIError(f"{p} has q of width {log.q.shape[1]} but robot {name} has nq={r.nq}")
    return log, r


def writable_file(path: str | os.PathLike, what: str) -> Path:
    """Create the parent directory of an output file and check it is writable."""
    return Path(writable_dir(Path(path).expanduser().resolve().parent, what)) / Path(path).name


def writable_dir(path: str | os.PathLike, what: str) -> Path:
    """Create ``path`` (and parents) and check a file can be written in it.

    Raises:
        CLIError: If it cannot be created or written (before any work is done).
    """
    from quadwbc.sim.cli import CLIError

    d = Path(path).expanduser()
    if d.exists() and not d.is_dir():
        raise CLIError(f"{what} {d} exists and is not a directory")
    try:
        d.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=d, prefix=".quad-write-test-"):
            pass
    except OSError as exc:
        raise CLIError(f"{what} {d} is not writable ({exc.strerror or exc})") from exc
    return d


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip() or type(exc).__name__
    return text.splitlines()[0]


def run(args: argparse.Namespace) -> int:
    """Replay live until Ctrl-C, or write ``--html``."""
    import math
    import time

    from quadwbc.sim.cli import CLIError
    from quadwbc.sim.viz import VizStyle
    from quadwbc.sim.viz.replay import Replay, build_replay_viewer, write_html

    if not (math.isfinite(args.fps) and 1.0 <= args.fps <= 240.0):
        raise CLIError(f"--fps {args.fps:g} is out of range; allowed: 1 to 240 frames/s")
    if args.port is not None and not 1 <= args.port <= 65535:
        raise CLIError(f"--port {args.port} is out of range; allowed: 1..65535")
    out = writable_file(args.html, "HTML output directory") if args.html else None
    log, robot = load_log(args.log, args.robot)
    reference = None
    if args.reference:
        reference = _load_reference(args.reference, robot.name)
    replay = Replay.from_log(log, reference)
    style = VizStyle(fps=args.fps, show_friction_cones=args.cones, geometry=args.geometry)
    if out is not None:
        size = write_html(robot, replay, out, style=style)
        print(f"wrote {out} ({size / 1e6:.1f} MB, {replay.duration:.2f} s of {robot.name}); "
              f"open it in a browser, it works offline: file://{out}")
        return 0
    viewer = build_replay_viewer(robot, replay, port=args.port, exact_port=args.port is not None,
                                 style=style)
    with viewer:
        print(f"meshcat replay of {args.log} ({replay.duration:.2f} s of {robot.name}): "
              f"{viewer.url}", flush=True)
        print("controls: Open Controls -> Animations (play, pause, time); Ctrl-C to stop",
              flush=True)
        try:
            while True:
                time.sleep(3600)
        except KeyboardInterrupt:
            print("stopped the viewer")
    return 0


def _load_reference(path: str, robot_name: str):
    from quadwbc.sim.cli import CLIError

    try:
        from quadwbc.trajopt.reference import Reference

        ref = Reference.load(path)
    except FileNotFoundError as exc:
        raise CLIError(f"reference file {path} does not exist") from exc
    except Exception as exc:  # noqa: BLE001 - any unreadable file
        raise CLIError(f"{path} is not a trajopt.Reference .npz ({_first_line(exc)})") from exc
    if ref.robot_name != robot_name:
        raise CLIError(f"reference {path} is for robot {ref.robot_name!r}, the log for "
                       f"{robot_name!r}")
    return ref
