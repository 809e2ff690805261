"""The options of one run (``quad sim``, the demo, the study's WBC cases), validated.

:class:`ScenarioOptions` checks every field against its registry (robots, gaits,
surfaces, terrains, controllers, integrators) before any model is loaded or any work
is done; a bad value raises :class:`~sim.app.errors.ScenarioError` in one line.
"""

from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

from quadwbc import models
from quadwbc.sim.actuator_data import ACTUATOR_DATA, ACTUATOR_KINDS
from quadwbc.sim.app.budget import (
    check_latency_fits,
    check_run_size,
    check_schedule,
    check_seed,
    check_terrain_size,
)
from quadwbc.sim.app.errors import ScenarioError
from quadwbc.sim.app.locomotion import command_schedule, mpc_controller
from quadwbc.sim.app.names import require_name
from quadwbc.sim.errors import InvalidParameter, SimError
from quadwbc.sim.hydraulic import HYDRAULIC_ROBOTS
from quadwbc.sim.integrators import INTEGRATORS
from quadwbc.sim.payload import Payload, with_payload
from quadwbc.sim.push import Push
from quadwbc.sim.rigid import CONTACT_MODELS
from quadwbc.sim.run import check_latency_ticks
from quadwbc.sim.sensors.file import check_sensor_spec
from quadwbc.sim.surface import SURFACE_NAMES, resolve_surface
from quadwbc.sim.terrain import Terrain, make_terrain
from quadwbc.sim.terrain.registry import terrain_factory
from quadwbc.trajopt.gait import GAIT_NAMES, GaitSchedule
from quadwbc.trajopt.reference import Reference
from quadwbc.wbc import WBCConfig, WholeBodyController
from quadwbc.wbc.controllers import RneaPdController
from quadwbc.wbc.estimation import (
    DEFAULT_ESTIMATOR,
    ESTIMATOR_NAMES,
    KF_CLOSED_LOOP,
    StateEstimator,
    make_estimator,
)
from quadwbc.wbc.latency_compensation import LatencyCompensated

#: ``quad sim --state``: what the controller acts on. ``"truth"``: the simulator's state
#: (``readings.ground_truth``); ``"estimated"``: :func:`state_estimator` on the readings.
#: The RNEA-PD baseline acts on its encoders in either case (it needs no base state).
STATE_SOURCES = ("truth", "estimated")

#: The options of a run on the simulator's own state, exact and undelayed (``quad sim
#: --state truth --sensors ideal --latency-ticks 0``; the defaults are the estimate on
#: the datasheet sensors with one tick of latency): physics checks and the benchmarks
#: that measure the controllers themselves.
TRUTH_STATE = MappingProxyType({"state": "truth", "sensors": "ideal", "latency_ticks": 0})

#: The linear filter's settings in a closed loop (``quad sim --estimator kf``; the default
#: estimator is ``wbc.estimation.DEFAULT_ESTIMATOR``, see ``wbc/estimation/registry.py``).
CLOSED_LOOP_ESTIMATOR = KF_CLOSED_LOOP


def state_estimator(opt, robot) -> StateEstimator | LatencyCompensated | None:
    """The estimator of a run (``opt.state == "estimated"``), else None (the truth).

    With ``opt.latency_ticks`` > 0 its state is predicted over the delay
    (:class:`~wbc.latency_compensation.LatencyCompensated`, ``latency_ticks *
    control_dt``): without it bionic16 bounces by 3 cm for 10 s of a 30 s trot at one tick.
    """
    if opt.state != "estimated":
        return None
    est = make_estimator(opt.estimator, robot)
    if opt.latency_ticks:
        return LatencyCompensated(est, robot, opt.latency_ticks * opt.control_dt)
    return est


def _whole_body(robot, reference, opt, q0) -> WholeBodyController:
    return WholeBodyController(robot, WBCConfig(mu=assumed_mu(opt, robot)), reference,
                               estimator=state_estimator(opt, robot))


def _mpc(robot, reference, opt, q0):
    return mpc_controller(robot, opt, q0, assumed_mu(opt, robot),
                          estimator=state_estimator(opt, robot))


def _rnea_pd(robot, reference, opt, q0) -> RneaPdController:
    return RneaPdController(robot, reference)  # encoders only: no base state to estimate


#: ``quad sim --controller`` name -> factory ``(robot, reference, options, q0) ->
#: controller`` (``q0``: the configuration the run starts from).
CONTROLLER_FACTORIES = {"wbc": _whole_body, "mpc": _mpc, "rnea-pd": _rnea_pd}
#: The controllers with a friction model (told :func:`assumed_mu`).
FRICTION_MODEL_CONTROLLERS = ("wbc", "mpc")
#: The controller names, from :data:`CONTROLLER_FACTORIES`.
CONTROLLERS: tuple[str, ...] = tuple(CONTROLLER_FACTORIES)


def finite_number(x) -> bool:
    """``x`` is a finite int or float (not a bool)."""
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def parse_terrain(spec: str) -> Terrain:
    """``NAME`` or ``NAME:key=value,key=value`` → a ``sim`` terrain.

    Raises:
        ScenarioError: Malformed parameters.
        sim.errors.UnknownTerrain: Unknown name (lists the names).
    """
    name, _, rest = spec.partition(":")
    params = {}
    if rest:
        for item in rest.split(","):
            key, eq, val = item.partition("=")
            if not eq or not key:
                raise ScenarioError(
                    f"terrain {spec!r}: parameters must be key=value pairs separated by ',' "
                    "(e.g. slope:slope_deg=5)"
                )
            try:
                params[key.strip()] = int(val) if key.strip() == "seed" else float(val)
            except ValueError as exc:
                raise ScenarioError(f"terrain {spec!r}: {key}={val!r} is not a number") from exc
    check_terrain_size(spec, terrain_factory(name.strip()), params, ScenarioError)
    try:
        return make_terrain(name.strip(), **params)
    except TypeError as exc:
        raise ScenarioError(f"terrain {spec!r}: {exc}") from exc


@dataclass(frozen=True)
class ScenarioOptions:
    """Everything one run needs (validated on construction).

    Attributes:
        robot: Registry name.
        gait: Gait name (for a generated reference).
        frequency: Gait frequency [Hz].
        duty_factor: Duty factor (None: the gait's default).
        speed: Commanded ``(vx, vy, yaw_rate)`` [m/s, m/s, rad/s].
        duration: Simulated time [s].
        surface: Surface name (``sim.SURFACE_NAMES``).
        terrain: Terrain spec (``NAME[:key=value,...]``, ``sim.TERRAIN_NAMES``).
        controller: ``"wbc"`` (QP whole-body controller on the reference), ``"mpc"``
            (convex MPC replanning online above the WBC) or ``"rnea-pd"`` (baseline).
        pushes: ``sim.Push`` disturbances.
        reference_path: A saved ``trajopt.Reference`` to track instead of generating one.
        stand_time: Standing time before the gait (generated reference) [s].
        ramp_time: Speed ramp after standing (generated reference) [s].
        reference_dt: Knot spacing of the generated reference [s].
        physics_dt: Physics step [s]; None: the largest ``control_dt / n`` that is at
            most 0.5 ms and at most ``sim.stability.STABILITY_SAFETY`` times the
            contact stability bound of the robot on the chosen surface.
        control_dt: Control period [s].
        integrator: ``"euler"`` or ``"rk4"``.
        seed: Simulator seed.
        out: Where to save the log (None: not saved).
        viz: Show the run live in meshcat (browser), paced to real time.
        viz_port: Web port of the live view (None: the first free one from 7000).
        realtime: Pace the run to wall-clock time (implied by ``viz``).
        stop_on_fall: End the run when the robot falls (``sim.fall``; stop reason
            ``"fell"``, the log kept).
        commands: ``--controller mpc`` only: a command schedule
            (``t:vx,vy,yaw_rate:gait[@Hz];…``) or a TOML file of ``[[step]]`` tables; None:
            stand for ``stand_time``, then ``gait`` at ``speed``.
        terrain_known: Let the planner of a generated reference read the terrain
            (footholds and base height on it). Default False: every controller is blind,
            planning for flat ground at the start height whatever the simulator's terrain.
        payload: A ``sim.payload.Payload`` carried by the simulated robot only (the
            controller keeps the robot without it); None: no payload.
        assumed_mu: The friction coefficient the controller is told (its friction
            pyramid); None: the chosen surface's true ``mu`` (:func:`assumed_mu`).
        sensors: ``"ideal"``, ``"realistic"`` (the default: the datasheet models) or a
            TOML sensor file (``sim.sensors.sensor_suite``), seeded with ``seed``.
        latency_ticks: Sensor-to-actuator delay in control ticks (``sim.run``; default
            1).
        scan: Mount the depth sensor with its defaults (``sim.sensors.HeightScanModel``)
            and fill ``readings.height_scan``; a sensor file's ``[height_scan]`` table
            wins. Default False: blind.
        perception: ``--controller mpc`` with ``scan`` only: plan on an elevation map of
            the scans (``trajopt.perception``: footholds on its best cells, base height
            and attitude from it). Default False: the blind felt ground.
        joint_friction: Simulate the URDF's joint damping and friction.
        actuator: ``"ideal"`` (saturation only), ``"datasheet"`` (the robot's published
            torque-speed envelope, ``sim.actuator_data``) or ``"hydraulic"`` (valve,
            chambers and inner torque loop, ``sim.hydraulic``).
        state: What the controller acts on (:data:`STATE_SOURCES`): ``"estimated"``
            (the default, :func:`state_estimator`; ignored by ``"rnea-pd"``) or
            ``"truth"``. ``state="truth", sensors="ideal", latency_ticks=0``: the
            simulator's own state, exact and undelayed (physics checks).
        contact: The simulator's contact model (``sim.rigid.CONTACT_MODELS``):
            ``"penalty"`` (default) or ``"rigid"`` (exact Coulomb cone, Euler only).
        estimator: Which estimator ``"estimated"`` runs (``wbc.estimation.ESTIMATORS``:
            ``"iekf"``, the default, or ``"kf"``).
    """

    robot: str = "solo12"
    gait: str = "trot"
    frequency: float = 1.5
    duty_factor: float | None = None
    speed: tuple[float, float, float] = (0.3, 0.0, 0.0)
    duration: float = 10.0
    surface: str = "hard"
    terrain: str = "flat"
    controller: str = "wbc"
    pushes: tuple = ()
    reference_path: str | None = None
    stand_time: float = 0.5
    ramp_time: float = 1.0
    reference_dt: float = 0.01
    physics_dt: float | None = None
    control_dt: float = 1e-3
    integrator: str = "euler"
    seed: int = 0
    out: str | None = None
    viz: bool = False
    viz_port: int | None = None
    realtime: bool = False
    stop_on_fall: bool = True
    terrain_known: bool = False
    commands: str | None = None
    payload: Payload | None = None
    assumed_mu: float | None = None
    sensors: str = "realistic"
    latency_ticks: int = 1
    scan: bool = False
    perception: bool = False
    joint_friction: bool = True
    actuator: str = "ideal"
    state: str = "estimated"
    contact: str = "penalty"
    estimator: str = DEFAULT_ESTIMATOR

    def __post_init__(self):
        require_name("robot", self.robot, models.available(), ScenarioError)
        if self.reference_path is None:
            require_name("gait", self.gait, GAIT_NAMES, ScenarioError)
        if not (finite_number(self.frequency) and self.frequency > 0):
            raise ScenarioError(f"frequency must be > 0 Hz, got {self.frequency!r}")
        if self.duty_factor is not None and not (
                finite_number(self.duty_factor) and 0 < self.duty_factor < 1):
            raise ScenarioError(f"duty factor must lie in (0, 1), got {self.duty_factor!r}")
        if self.reference_path is None:
            GaitSchedule.named(self.gait, self.frequency, self.duty_factor)  # raises if bad
        sp = tuple(self.speed)
        if len(sp) != 3 or not all(finite_number(float(s)) for s in sp):
            raise ScenarioError(
                f"speed must be vx or vx,vy,yaw_rate (finite numbers), got {self.speed!r}"
            )
        object.__setattr__(self, "speed", tuple(float(s) for s in sp))
        if self.reference_path is None and self.gait == "stand" and any(self.speed):
            raise ScenarioError("gait 'stand' cannot move: use --speed 0 or a stepping gait")
        for name, lo in (("duration", 0.0), ("reference_dt", 0.0), ("physics_dt", 0.0),
                         ("control_dt", 0.0)):
            val = getattr(self, name)
            if name == "physics_dt" and val is None:
                continue
            if not (finite_number(val) and val > lo):
                raise ScenarioError(f"{name} must be > 0 s, got {val!r}")
        for name in ("stand_time", "ramp_time"):
            val = getattr(self, name)
            if not (finite_number(val) and val >= 0):
                raise ScenarioError(f"{name} must be >= 0 s, got {val!r}")
        check_seed(self.seed, ScenarioError)
        check_run_size(self.duration, self.control_dt, self.physics_dt, ScenarioError,
                       frequency=None if self.reference_path else self.frequency,
                       reference_dt=self.reference_dt,
                       start_up=self.stand_time + self.ramp_time)
        require_name("surface", self.surface, SURFACE_NAMES, ScenarioError)
        require_name("controller", self.controller, CONTROLLERS, ScenarioError)
        if self.integrator not in INTEGRATORS:
            raise ScenarioError(f"unknown integrator {self.integrator!r}; use "
                                f"{' or '.join(INTEGRATORS)}")
        for p in self.pushes:
            if not isinstance(p, Push):
                raise ScenarioError(f"pushes must be sim.Push objects, got {type(p).__name__}")
            if p.t_start >= self.duration:
                raise ScenarioError(
                    f"push at t = {p.t_start:g} s starts after the run ends "
                    f"({self.duration:g} s)"
                )
        if self.reference_path is not None:
            if not os.path.isfile(self.reference_path):
                raise ScenarioError(f"reference file {self.reference_path!r} does not exist")
            name = Reference.load(self.reference_path).robot_name
            if name != self.robot:
                raise ScenarioError(
                    f"reference {self.reference_path!r} was made for {name!r}, not "
                    f"{self.robot!r}; pass --robot {name}"
                )
        parse_terrain(self.terrain)
        if self.controller == "mpc":
            if self.reference_path is not None:
                raise ScenarioError("--reference cannot be used with --controller mpc (it "
                                    "plans online from velocity commands: use --commands)")
            schedule = command_schedule(self)  # raises on a malformed schedule
            if self.commands is not None:
                check_schedule(schedule, self.duration, self.control_dt, self.reference_dt,
                               ScenarioError)
        elif self.commands is not None:
            raise ScenarioError(f"--commands needs --controller mpc (the {self.controller} "
                                "controller tracks a fixed reference: use --gait/--speed)")
        if self.perception and self.controller != "mpc":
            raise ScenarioError(f"--perception needs --controller mpc (the {self.controller} "
                                "controller does not plan footholds)")
        if self.perception and not self.scan:
            raise ScenarioError("--perception needs --scan (the elevation map is built from "
                                "the depth sensor's scans)")
        if self.out is not None:
            check_writable(self.out)
            if Path(self.out).suffix != ".npz":
                raise ScenarioError(f"--out {self.out!r}: a log is an .npz file; give a name "
                                    "ending in .npz (e.g. run.npz)")
        if self.viz_port is not None and not (isinstance(self.viz_port, int)
                                               and 1 <= self.viz_port <= 65535):
            raise ScenarioError(f"viz port must be in 1..65535, got {self.viz_port!r}")
        require_name("actuator", self.actuator, ACTUATOR_KINDS, ScenarioError)
        require_name("state", self.state, STATE_SOURCES, ScenarioError)
        require_name("contact model", self.contact, CONTACT_MODELS, ScenarioError)
        if self.contact == "rigid" and self.integrator != "euler":
            raise ScenarioError(f"--contact rigid steps with euler, not {self.integrator!r} "
                                "(its velocity-level step is semi-implicit Euler)")
        require_name("estimator", self.estimator, ESTIMATOR_NAMES, ScenarioError)
        if self.actuator == "datasheet" and self.robot not in ACTUATOR_DATA:
            raise ScenarioError(f"no published actuator data for {self.robot!r}; "
                                f"--actuator datasheet needs one of {', '.join(ACTUATOR_DATA)}")
        if self.actuator == "hydraulic" and self.robot not in HYDRAULIC_ROBOTS:
            raise ScenarioError(f"no hydraulic drive data for {self.robot!r}; --actuator "
                                f"hydraulic needs one of {', '.join(HYDRAULIC_ROBOTS)}")
        try:
            check_sensor_spec(self.sensors)
            check_latency_ticks(self.latency_ticks)
        except SimError as exc:
            raise ScenarioError(str(exc)) from None
        check_latency_fits(self.latency_ticks, self.duration, self.control_dt, ScenarioError)
        check_model_error(self)


#: Range of ``--assumed-mu``.
ASSUMED_MU_MAX = 2.0


def check_model_error(opt: ScenarioOptions) -> None:
    """Validate the payload and the assumed friction coefficient of ``opt``.

    Raises:
        ScenarioError: ``payload`` not a ``Payload`` or heavier than 3 robot masses;
            ``assumed_mu`` outside (0, 2] or given to a controller without friction model.
    """
    if opt.payload is not None:
        if not isinstance(opt.payload, Payload):
            raise ScenarioError(f"payload must be a sim Payload, got {opt.payload!r}")
        try:
            with_payload(models.load(opt.robot), opt.payload)
        except InvalidParameter as exc:
            raise ScenarioError(f"--payload: {exc}") from None
    mu = opt.assumed_mu
    if mu is not None:
        if not (finite_number(mu) and 0 < mu <= ASSUMED_MU_MAX):
            raise ScenarioError(f"assumed mu must be in (0, {ASSUMED_MU_MAX:g}], got {mu!r}")
        if opt.controller not in FRICTION_MODEL_CONTROLLERS:
            raise ScenarioError(f"--assumed-mu: controller {opt.controller!r} has no friction "
                                f"model (use {' or '.join(FRICTION_MODEL_CONTROLLERS)})")


def assumed_mu(opt: ScenarioOptions, robot) -> float:
    """The controller's friction coefficient: ``opt.assumed_mu``, else the surface's true mu."""
    if opt.assumed_mu is not None:
        return float(opt.assumed_mu)
    return resolve_surface(opt.surface, robot).mu


def check_writable(path: str) -> None:
    """Raise :class:`ScenarioError` unless ``path`` can be created or overwritten."""
    p = Path(path)
    if p.is_dir():
        raise ScenarioError(f"--out {path!r} is a directory; give a file name like run.npz")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise ScenarioError(f"cannot write {path!r}: directory {str(parent)!r} does not exist")
    if (p.exists() and not os.access(p, os.W_OK)) or not os.access(parent, os.W_OK):
        raise ScenarioError(f"cannot write {path!r}: permission denied")
    try:  # what the access bits do not tell (/proc, a read-only mount)
        with tempfile.NamedTemporaryFile(dir=parent, prefix=".quad-write-test-"):
            pass
    except OSError as exc:
        raise ScenarioError(f"cannot write {path!r}: {exc.strerror or exc}") from None
