"""``quad sim``: run a controller on a reference in the simulator and summarize the run."""

from __future__ import annotations

import argparse
import math
import sys

from quadwbc import models
from quadwbc.sim.app.commands.listings import actuator_listing, sensor_listing
from quadwbc.sim.app.errors import CLIError
from quadwbc.sim.app.names import one_of
from quadwbc.sim.app.options import CONTROLLERS, STATE_SOURCES, ScenarioOptions
from quadwbc.sim.app.progress_options import add_progress_arguments, progress_choice
from quadwbc.sim.app.scenario import run_scenario
from quadwbc.sim.app.serve import (
    add_serve_arguments,
    bridge_line,
    bridge_settings,
    connect_scenario,
    refuse_bridge_contradictions,
    serve_scenario,
    serve_settings,
)
from quadwbc.sim.errors import InvalidParameter
from quadwbc.sim.hydraulic import HydraulicActuator
from quadwbc.sim.integrators import INTEGRATORS
from quadwbc.sim.interrupt import exit_code
from quadwbc.sim.log_fallback import save_failure
from quadwbc.sim.payload import Payload
from quadwbc.sim.push import Push
from quadwbc.sim.surface import SURFACE_NAMES
from quadwbc.sim.terrain import TERRAIN_NAMES
from quadwbc.sim.terrain.registry import terrain_listing
from quadwbc.trajopt.gait import GAIT_NAMES
from quadwbc.wbc.estimation import DEFAULT_ESTIMATOR, ESTIMATOR_NAMES


def _speed(text: str) -> tuple[float, float, float]:
    parts = text.split(",")
    if len(parts) not in (1, 3):
        raise argparse.ArgumentTypeError(
            f"{text!r}: give vx [m/s] or vx,vy,yaw_rate [m/s,m/s,rad/s]")
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not a number (vx or vx,vy,yaw_rate)") from None
    if not all(math.isfinite(v) for v in vals):
        raise argparse.ArgumentTypeError(f"{text!r}: speeds must be finite")
    return (vals[0], 0.0, 0.0) if len(vals) == 1 else tuple(vals)


def _push(text: str) -> Push:
    t, force, dur = _push_parts(text, "use T:FX,FY,FZ:DURATION, e.g. 3.0:0,12.5,0:0.1 (s, N "
                                      "in the world frame, s)", "force")
    return Push(t, dur, force)


def _push_dv(text: str) -> tuple[float, tuple[float, ...], float]:
    """``--push-dv T:DVX,DVY,DVZ:DURATION`` → ``(t [s], Δv [m/s], duration [s])``.

    It becomes the force ``Δv m / duration`` once the robot's mass is known.
    """
    return _push_parts(text, "use T:DVX,DVY,DVZ:DURATION, e.g. 3.0:0,0.5,0:0.1 (s, m/s in "
                             "the world frame, s)", "velocity change")


def _push_parts(text: str, usage: str, what: str) -> tuple[float, tuple[float, ...], float]:
    parts = text.split(":")
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"{text!r}: {usage}")
    try:
        t = float(parts[0])
        force = tuple(float(x) for x in parts[1].split(","))
        dur = float(parts[2])
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: not numbers; {usage}") from None
    if len(force) != 3:
        raise argparse.ArgumentTypeError(f"{text!r}: the {what} needs 3 components; {usage}")
    if not (math.isfinite(t) and t >= 0 and math.isfinite(dur) and dur > 0
            and all(math.isfinite(f) for f in force)):
        raise argparse.ArgumentTypeError(f"{text!r}: need T >= 0, DURATION > 0; {usage}")
    return t, force, dur


def _delta_v_pushes(args: argparse.Namespace) -> tuple[Push, ...]:
    """The ``--push-dv`` pushes as forces, ``Δv m / duration``.

    ``m`` is the robot's registry mass (a ``--payload`` is not included: the push is
    defined on the robot, the payload is a model error).
    """
    if not args.push_dv:
        return ()
    mass = models.load(args.robot).mass
    return tuple(Push.from_delta_v(t, dur, dv, mass) for t, dv, dur in args.push_dv)


def _payload(text: str) -> Payload:
    usage = "use KG or KG:X,Y,Z, e.g. 1.0:0.05,0,0 (kg; offset in the base frame, m)"
    mass, _, rest = text.partition(":")
    try:
        offset = tuple(float(x) for x in rest.split(",")) if rest else (0.0, 0.0, 0.0)
        m = float(mass)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: not numbers; {usage}") from None
    try:
        return Payload(m, offset)
    except InvalidParameter as exc:
        raise argparse.ArgumentTypeError(f"{text!r}: {exc}; {usage}") from None


def latency_arg(text: str) -> int:
    """``--latency-ticks``: a whole number of control ticks >= 0."""
    try:
        n = int(text)
    except ValueError:
        n = -1
    if n < 0 or str(n) != text.strip():
        raise argparse.ArgumentTypeError(f"{text!r}: give a whole number of control ticks >= 0")
    return n


def add_sensing_arguments(p: argparse.ArgumentParser, defaults, sensor_names: str,
                          sensor_help: str, acting: str, blind: str) -> None:
    """``--sensors``, ``--latency-ticks``, ``--state`` with the defaults of ``defaults``.

    (A dataclass with those fields: ``ScenarioOptions`` or ``StudyCase``.)
    """
    p.add_argument("--sensors", default=defaults.sensors, metavar=sensor_names,
                   help=f"sensor models, seeded with the seed: {sensor_help} (default "
                        f"{defaults.sensors})")
    p.add_argument("--latency-ticks", type=latency_arg, default=defaults.latency_ticks,
                   metavar="N", help="sensor-to-actuator delay in control ticks (default "
                                     f"{defaults.latency_ticks})")
    p.add_argument("--state", default=defaults.state, choices=STATE_SOURCES,
                   help=f"what {acting}: the simulator's true state, or the state "
                        f"estimator's from the sensor readings, predicted over the "
                        f"latency ({blind} either way; default {defaults.state})")


def report_fall(log, prog: str) -> None:
    """One stderr line when the run stopped because the robot fell (a result: exit 0)."""
    if log.stop_reason != "fell":
        return
    fall = log.metadata.get("fall", {})
    print(f"{prog}: the robot fell at t = {fall.get('t', float('nan')):.3f} s "
          f"({fall.get('reason', '?')}); the run stopped there (--no-fall-stop to go on); "
          f"log: {log.path or 'not saved (no --out)'}", file=sys.stderr)


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``sim`` sub-command."""
    p = sub.add_parser(
        "sim", help="simulate a robot tracking a gait (or a saved reference) and summarize",
        description="Simulate a robot with the whole-body QP controller (or the "
                    "bionic-robot paper's RNEA-PD baseline) tracking a heuristic gait "
                    "reference or a saved trajopt reference; print a summary and save the log.")
    add_scenario_arguments(p)
    add_serve_arguments(p)
    add_progress_arguments(p)
    p.set_defaults(func=run)


def add_scenario_arguments(p: argparse.ArgumentParser) -> None:
    """The options of one scenario (the server and the client of a bridged run share them)."""
    p.add_argument("--robot", default="solo12",
                   help=f"registry name: {one_of(models.available())} (default solo12)")
    p.add_argument("--gait", default=None, help=f"{one_of(GAIT_NAMES)} (default trot)")
    p.add_argument("--frequency", type=float, default=None,
                   help="gait frequency [Hz] (default 1.5)")
    p.add_argument("--duty-factor", type=float, default=None,
                   help="stance fraction in (0, 1) (default: the gait's)")
    p.add_argument("--speed", type=_speed, default=None,
                   help="vx [m/s] or vx,vy,yaw_rate (default 0.3)")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time [s]")
    p.add_argument("--surface", default="hard",
                   help=f"{one_of(SURFACE_NAMES)} (default hard)")
    p.add_argument("--terrain", default="flat",
                   help="NAME or NAME:key=value,... (e.g. slope:slope_deg=5) with NAME "
                        f"{one_of(TERRAIN_NAMES)} (default flat); 'help' (or quad "
                        "terrains) lists each one's parameters, units and ranges")
    p.add_argument("--terrain-known", action="store_true",
                   help="let the generated reference's planner read the terrain (default: "
                        "every controller is blind and plans for flat ground)")
    p.add_argument("--controller", default="wbc",
                   help=f"{one_of(CONTROLLERS)} (default wbc: the QP on a fixed reference; "
                        "mpc: convex MPC replanning online above the QP; rnea-pd: the "
                        "bionic-robot paper's baseline)")
    p.add_argument("--commands", default=None, metavar="SCHEDULE|FILE.toml",
                   help="--controller mpc: velocity commands over time, "
                        "'t:vx,vy,yaw_rate:gait[@Hz];...' (e.g. '0:0,0,0:stand;1:0.3,0,0:trot;"
                        "5:0.3,0,0.5:trot') or a TOML file of [[step]] tables (default: "
                        "stand, then --gait at --speed)")
    p.add_argument("--payload", type=_payload, default=None, metavar="KG[:X,Y,Z]",
                   help="a point mass on the simulated robot's base, unknown to the "
                        "controller (offset in the base frame [m]; at most 3 robot masses)")
    p.add_argument("--assumed-mu", type=float, default=None, metavar="MU",
                   help="friction coefficient the controller is told, in (0, 2] (default: "
                        "the surface's true mu)")
    p.add_argument("--push", type=_push, action="append", default=[],
                   metavar="T:FX,FY,FZ:DURATION", help="push the base with a force [N] "
                                                       "(repeatable)")
    p.add_argument("--push-dv", type=_push_dv, action="append", default=[],
                   metavar="T:DVX,DVY,DVZ:DURATION",
                   help="push the base by a velocity change [m/s]: the force Δv m / DURATION "
                        "with m the robot's mass (impulse m Δv; repeatable)")
    p.add_argument("--reference", default=None, metavar="FILE.npz",
                   help="track a saved reference (quad trajopt --out) instead of a gait")
    p.add_argument("--stand-time", type=float, default=None,
                   help="stand before walking (generated reference) [s] (default 0.5)")
    p.add_argument("--ramp-time", type=float, default=None,
                   help="speed ramp after standing (generated reference) [s] (default 1)")
    p.add_argument("--physics-dt", type=float, default=None,
                   help="physics step [s] (default: <= 0.5 ms and well inside the contact "
                        "stability bound)")
    p.add_argument("--control-dt", type=float, default=1e-3, help="control period [s]")
    p.add_argument("--integrator", default="euler",
                   help=f"{one_of(INTEGRATORS)} (default euler)")
    p.add_argument("--seed", type=int, default=0, help="simulator and sensor noise seed")
    add_sensing_arguments(p, ScenarioOptions, "ideal|realistic|FILE|help",
                          "exact readings, the datasheet models (sim.sensors), or a TOML "
                          "sensor file ('help' or quad sensors lists the models and keys)",
                          "wbc and mpc act on", "rnea-pd acts on its encoders")
    p.add_argument("--scan", action="store_true",
                   help="mount the depth sensor (sim.sensors.HeightScanModel: 60x50 deg at "
                        "2.5 deg from the front of the base, 45 deg down, 20 Hz) and fill "
                        "the readings' height_scan (default: blind; a sensor file's "
                        "[height_scan] table sets its parameters)")
    p.add_argument("--perception", action="store_true",
                   help="--controller mpc with --scan: plan footholds and base height on an "
                        "elevation map of the scans (trajopt.perception; default: blind)")
    p.add_argument("--estimator", default=None, choices=ESTIMATOR_NAMES,
                   help="the estimator of --state estimated: the invariant EKF (Hartley et "
                        "al. 2020) or the linear Kalman filter with the IMU's attitude "
                        f"(Bledt et al. 2018) (default {DEFAULT_ESTIMATOR})")
    p.add_argument("--actuator", default="ideal", metavar="ideal|datasheet|hydraulic",
                   help="drive model: saturation only, the robot's published torque-speed "
                        "envelope (solo12, go1, go2), or hydraulic servo-valve, cylinder "
                        "and inner torque loop (hyq; default ideal); 'help' (or quad "
                        "actuators) lists them")
    p.add_argument("--contact", default="penalty", metavar="penalty|rigid",
                   help="contact model: the five-bar paper's spring-damper, or rigid contact "
                        "with the exact Coulomb cone (Pinocchio's ADMM solver; default penalty)")
    p.add_argument("--no-joint-friction", dest="joint_friction", action="store_false",
                   help="ignore the URDF's joint damping and friction")
    p.add_argument("--out", default=None, help="save the log here (.npz)")
    p.add_argument("--viz", action="store_true",
                   help="watch the run live in the browser (meshcat, paced to real time)")
    p.add_argument("--viz-port", type=int, default=None,
                   help="web port of the live view (default: first free from 7000)")
    p.add_argument("--realtime", action="store_true", help="pace the run to wall-clock time")
    p.add_argument("--no-fall-stop", dest="stop_on_fall", action="store_false",
                   help="keep simulating after a fall (default: a fall (base below half its "
                        "standing height, |roll| or |pitch| > 60 deg) ends the run with stop "
                        "reason 'fell', the log kept and exit status 0: a fall is a result)")


#: Options of a generated reference: ``quad sim`` flag -> ``ScenarioOptions`` field.
GENERATED_REFERENCE_OPTIONS = {"--gait": "gait", "--frequency": "frequency",
                               "--duty-factor": "duty_factor", "--speed": "speed",
                               "--stand-time": "stand_time", "--ramp-time": "ramp_time"}
#: Of those, what ``--controller mpc`` ignores when ``--commands`` gives the schedule.
SCHEDULE_OPTIONS = ("--gait", "--speed", "--duty-factor")


def refuse_contradictions(args: argparse.Namespace) -> None:
    """Refuse options the run would ignore (one line naming both sides).

    Raises:
        CLIError: A generated reference's option with ``--reference``, ``--gait`` /
            ``--speed`` / ``--duty-factor`` beside an MPC ``--commands`` schedule,
            ``--estimator`` on the true state, or ``--viz-port`` without ``--viz``.
    """
    given = [flag for flag, field in GENERATED_REFERENCE_OPTIONS.items()
             if getattr(args, field) is not None]
    if args.reference is not None and (given or args.terrain_known):
        flag = given[0] if given else "--terrain-known"
        raise CLIError(f"{flag} cannot be used with --reference: the reference file fixes "
                       "the gait, its frequency, speed and start-up")
    if args.commands is not None:
        ignored = [f for f in given if f in SCHEDULE_OPTIONS]
        if ignored:
            raise CLIError(f"{ignored[0]} cannot be used with --commands: the schedule gives "
                           "each step's gait and speed")
    if args.estimator is not None and args.state != "estimated":
        raise CLIError(f"--estimator {args.estimator} needs --state estimated (on the "
                       f"{args.state} state no estimator runs)")
    if args.viz_port is not None and not args.viz:
        raise CLIError("--viz-port needs --viz (there is no live view without it)")
    refuse_bridge_contradictions(args)


def run(args: argparse.Namespace) -> int:
    """Validate, build, simulate, print the summary; exit 1 if the run diverged."""
    for value, listing in ((args.terrain, terrain_listing), (args.actuator, actuator_listing),
                           (args.sensors, sensor_listing)):
        if value == "help":  # --terrain help, --actuator help, --sensors help
            print(listing())
            return 0
    refuse_contradictions(args)
    opt = scenario_options(args)
    what = f"reference {opt.reference_path}" if opt.reference_path else (
        f"{opt.gait} at {opt.frequency:g} Hz, speed {opt.speed}")
    print(f"quad sim: {opt.robot}, {what}, {opt.controller} on the {opt.state} state, "
          f"{opt.sensors} sensors, {opt.latency_ticks} tick(s) latency, {opt.duration:g} s on "
          f"{opt.surface}/{opt.terrain}", file=sys.stderr)
    progress = progress_choice(args)
    if args.connect:
        return connect_scenario(opt, bridge_settings(args), args.stop_after,
                                args.idle_timeout, progress)
    if args.serve:
        res = serve_scenario(opt, serve_settings(args), progress=progress)
    else:
        res = run_scenario(opt, progress=progress, hold_viewer=opt.viz and sys.stdin.isatty())
    return report(res, opt)


def scenario_options(args: argparse.Namespace) -> ScenarioOptions:
    """The ``ScenarioOptions`` of parsed ``quad sim`` arguments."""
    generated = {field: getattr(args, field) for field in GENERATED_REFERENCE_OPTIONS.values()
                 if getattr(args, field) is not None}
    return ScenarioOptions(
        robot=args.robot, duration=args.duration, **generated,
        surface=args.surface, terrain=args.terrain, controller=args.controller,
        pushes=tuple(args.push) + _delta_v_pushes(args), reference_path=args.reference,
        physics_dt=args.physics_dt, control_dt=args.control_dt,
        integrator=args.integrator, seed=args.seed, out=args.out, viz=args.viz,
        viz_port=args.viz_port, realtime=args.realtime, terrain_known=args.terrain_known,
        commands=args.commands, payload=args.payload, assumed_mu=args.assumed_mu,
        sensors=args.sensors, scan=args.scan, perception=args.perception,
        latency_ticks=args.latency_ticks, joint_friction=args.joint_friction,
        actuator=args.actuator, state=args.state, contact=args.contact,
        stop_on_fall=args.stop_on_fall, estimator=args.estimator or DEFAULT_ESTIMATOR,
    )


def report(res, opt: ScenarioOptions) -> int:
    """Print the summary and what went wrong; the exit code (1: diverged or not saved)."""
    print(res.summary.format())
    bridge = res.log.metadata.get("bridge") if res.log is not None else None
    if bridge is not None:
        print(bridge_line(bridge))
    if isinstance(res.scenario.simulator.actuator, HydraulicActuator):
        print(res.scenario.simulator.actuator.saturation_line())
    where = log_location(res.log, opt.out)
    code = 0
    if res.diverged is not None:
        print(f"quad sim: error: the simulation diverged at t = {res.diverged.t:.4f} s: "
              f"{res.diverged.reason}; partial log: {where}", file=sys.stderr)
        code = 1
    elif res.summary.stop_reason == "interrupted":
        name = res.log.metadata.get("stop_signal", "SIGINT")
        print(f"quad sim: interrupted by {name} at t = {res.log.t[-1] if len(res.log) else 0:.4f}"
              f" s; partial log: {where}", file=sys.stderr)
        code = exit_code(name)
    else:
        report_fall(res.log, "quad sim")  # a fall is a result: exit 0
    failure = save_failure(res.log)
    if failure is not None:
        print(f"quad sim: error: could not write --out {opt.out} ({failure}); the run is kept "
              f"at {res.log.path}" if res.log.path else
              f"quad sim: error: could not write --out {opt.out} ({failure}) nor a fallback "
              "directory; the log is lost (summary above)", file=sys.stderr)
        code = code or 1
    return code


def log_location(log, out: str | None) -> str:
    """Where the log of a run is, in words (its path, or why there is none)."""
    if log is not None and log.path:
        return log.path
    return "not saved (no --out)" if out is None else "not saved (the disk refused it)"
