"""The kinematic Kalman estimator against the simulator's truth: 30 s trots, four robots.

Each robot trots at 0.3 m/s scaled by leg length (as ``tests/wbc/test_closed_loop.py``)
at 1.5 Hz, assembled like ``quad sim`` (``sim.app.scenario.build_scenario``: 0.5 s stand,
1 s speed ramp, hard flat ground, 1 kHz control). The WBC runs on the ground truth; the
estimators run open loop beside it (``wbc.estimation.evaluation``): the default one in
the run, the variants replayed on the same ticks. Sensors: ideal, and
``SensorSuite.realistic`` (noise, biases, FSR gain errors). Truth contact: the
penetration flag with a positive normal force. ``slip`` is the RMS velocity of the
stance feet's contact points in the truth (foot loaded above 30 % of m g / 4): what leg
odometry assumes is 0.

``--closed-loop``: the controller acts on the estimate instead (``quad sim --state
estimated``, the estimator of ``sim.app.options.state_estimator``, predicted over the
latency), with realistic sensors
and ``--latency-ticks`` (default 1) of delay; the table gives the walk (fall, base height
about the nominal, roll and pitch, mean speed after the ramp against the command) and the
estimator against the truth over the same run.

``--slopes``: the same closed loop on the slopes (:data:`SLOPE_CASES`: the MPC blind on
go1's 15° side slope and solo12's 20° up and down, the fixed-reference WBC told solo12's
5° slope); the walk is judged above the terrain, the estimate against the truth.

``--estimators`` takes :data:`CLOSED_LOOP_VARIANTS`: the registry's ``kf`` and ``iekf``
(their height rows on level ground only) and ``kf-old``, ``iekf-old`` (the flat-ground rows
everywhere, ``level_gate_deg=None``: the filters before the level test).

Usage: ``.venv/bin/python benchmarks/estimator_accuracy.py [--duration 30] [--robots ...]
[--sensors ideal realistic] [--closed-loop | --slopes [--latency-ticks 1]
[--estimators kf kf-old iekf iekf-old]]``
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np
import pinocchio as pin

from quadwbc import models, sim
from quadwbc.models.kinematics import leg_length
from quadwbc.sim.app.options import TRUTH_STATE, ScenarioOptions
from quadwbc.sim.app.scenario import build_scenario
from quadwbc.sim.sensors import sensor_suite
from quadwbc.wbc.estimation import (
    ESTIMATORS,
    KF_CLOSED_LOOP,
    ContactFusionSettings,
    EstimatorSettings,
    InvariantEKFEstimator,
    InvariantEKFSettings,
    KinematicKalmanEstimator,
)
from quadwbc.wbc.estimation.evaluation import (
    EstimatorObserver,
    RecordingEstimator,
    compare,
    planned_stance_of,
    replay,
)
from quadwbc.wbc.latency_compensation import LatencyCompensated

VARIANTS = {
    "KF + Mahony (default)": EstimatorSettings(),
    "KF + AHRS attitude": EstimatorSettings(attitude="ahrs"),
    "KF + Mahony, no height rows": EstimatorSettings(foot_height_std=None),
    "KF + Mahony, raw accel": EstimatorSettings(accel_compensation_time=None),
    "KF + Mahony, FSR-only contact": EstimatorSettings(
        contact=ContactFusionSettings(use_torque_estimate=False)),
}


CLOSED_LOOP_VARIANTS = {
    **ESTIMATORS,
    "kf-old": lambda robot: KinematicKalmanEstimator(
        robot, dataclasses.replace(KF_CLOSED_LOOP, level_gate_deg=None)),
    "iekf-old": lambda robot: InvariantEKFEstimator(
        robot, InvariantEKFSettings(level_gate_deg=None)),
}
#: ``(label, robot, ScenarioOptions fields)``: blind MPC on slopes, the WBC told a slope.
SLOPE_CASES = (
    ("go1 MPC 15° side", "go1", dict(controller="mpc", duration=10.0,
                                     terrain="slope:slope_deg=15,direction_deg=90")),
    ("solo12 MPC 20° up", "solo12", dict(controller="mpc", duration=8.0,
                                         terrain="slope:slope_deg=20")),
    ("solo12 MPC 20° down", "solo12", dict(controller="mpc", duration=8.0,
                                           terrain="slope:slope_deg=-20")),
    ("solo12 WBC 5° known", "solo12", dict(duration=6.0, terrain="slope:slope_deg=5",
                                           terrain_known=True)),
)


def stance_slip(robot, inputs) -> float:
    """RMS world velocity of loaded stance feet's contact points in the truth [m/s]."""
    m, d = robot.model, robot.new_data()
    down = np.array([0.0, 0.0, -robot.foot_radius])
    vel = []
    for readings, _, _, contact in inputs[::5]:
        s = readings.ground_truth
        pin.forwardKinematics(m, d, s.q, s.v)
        pin.updateFramePlacements(m, d)
        for i, fid in enumerate(robot.foot_frame_ids):
            if contact[i] and readings.foot_force_normal[i] > 0.3 * robot.weight / 4:
                vf = pin.getFrameVelocity(m, d, fid, pin.LOCAL_WORLD_ALIGNED)
                vel.append(vf.linear + np.cross(vf.angular, down))
    return float(np.sqrt(np.mean(np.sum(np.square(vel), axis=1))))


def run_case(name: str, sensors: str, duration: float, seed: int):
    robot = models.load(name)
    speed = 0.3 * leg_length(robot) / leg_length(models.load("solo12"))
    opt = ScenarioOptions(robot=name, speed=(speed, 0.0, 0.0), duration=duration, seed=seed,
                          **TRUTH_STATE)  # the WBC on the truth: the estimators open loop
    sc = build_scenario(opt)
    ref, s = sc.reference, sc.simulator
    def true_contact():
        return s.contact_flags & (sim.SensorSuite.true_normal_forces(s) > 0)

    est = KinematicKalmanEstimator(robot, VARIANTS["KF + Mahony (default)"])
    obs = EstimatorObserver(sc.controller, est, planned_stance_of(ref), true_contact,
                            keep_inputs=True)
    suite = sim.SensorSuite.realistic(robot, seed=seed) if sensors == "realistic" else None
    t0 = time.perf_counter()
    log = sim.run(s, obs, duration, opt.control_dt, progress=False, sensors=suite)
    wall = time.perf_counter() - t0
    rows = [("KF + Mahony (default)", compare(obs))]
    for label, settings in list(VARIANTS.items())[1:]:
        rows.append((label, compare(replay(obs.inputs, KinematicKalmanEstimator(robot, settings)))))
    return robot, speed, log, wall, rows, stance_slip(robot, obs.inputs)


def run_closed_loop(name: str, duration: float, seed: int, latency_ticks: int,
                    sensors: str = "realistic", estimator: str | None = None, **scenario):
    """One trot with the controller on the estimate: ``(speed, log, wall, walk, errors,
    level)``.

    ``estimator``: a name of :data:`CLOSED_LOOP_VARIANTS` in place of the run's own
    (None: ``quad sim``'s default); ``scenario``: more ``ScenarioOptions`` fields (the
    speed is robot-scaled unless given).

    ``walk``: ``(completed, max |z - terrain - z_nominal| [m], max |roll|, |pitch| [deg],
    mean forward speed after the ramp [m/s])``; ``level``: the fraction of ticks the
    estimator held the ground for level (NaN if it does not say).
    """
    robot = models.load(name)
    speed = 0.3 * leg_length(robot) / leg_length(models.load("solo12"))
    speed = scenario.pop("speed", (speed, 0.0, 0.0))
    opt = ScenarioOptions(robot=name, speed=speed, duration=duration, seed=seed,
                          sensors=sensors, latency_ticks=latency_ticks, state="estimated",
                          **scenario)
    speed = speed[0]
    sc = build_scenario(opt)
    s = sc.simulator
    # the estimate at the readings' time, against their truth (inside any latency predictor)
    holder = sc.controller.estimator if isinstance(sc.controller.estimator, LatencyCompensated) \
        else sc.controller
    inner = holder.estimator if estimator is None else CLOSED_LOOP_VARIANTS[estimator](robot)
    rec = RecordingEstimator(inner,
                             lambda: s.contact_flags & (sim.SensorSuite.true_normal_forces(s) > 0))
    holder.estimator = rec
    t0 = time.perf_counter()
    try:
        log = sim.run(s, sc.controller, duration, opt.control_dt, progress=False,
                      sensors=sensor_suite(sensors, robot, seed),
                      latency_ticks=latency_ticks, fall=sim.FALL)
    except sim.SimulationDiverged as exc:
        log = exc.log
    wall = time.perf_counter() - t0
    q, t = log.q, log.t
    ground = np.array([s.terrain.height(x[0], x[1]) for x in q])
    rpy = np.degrees([pin.rpy.matrixToRpy(pin.Quaternion(x[3:7]).matrix()) for x in q])
    t_steady = opt.stand_time + opt.ramp_time + 1.0 / opt.frequency
    k0 = int(np.searchsorted(t, min(t_steady, t[-1])))
    v_mean = (q[-1, 0] - q[k0, 0]) / max(t[-1] - t[k0], 1e-9)
    walk = (log.metadata["stop_reason"] == "completed",
            float(np.max(np.abs(q[:, 2] - ground - robot.base_height_nominal))),
            float(np.max(np.abs(rpy[:, 0]))), float(np.max(np.abs(rpy[:, 1]))), float(v_mean))
    level = float(np.mean(rec.ground_level)) if rec.ground_level else float("nan")
    return speed, log, wall, walk, compare(rec), level


def closed_loop_table(robots, duration: float, seed: int, latency_ticks: int,
                      estimators=(None,)) -> None:
    """Print the closed-loop matrix (module docstring)."""
    print(f"{duration:g} s trot per robot on the estimate, realistic sensors, {latency_ticks} "
          "tick(s) latency; walk: no fall, |dz| <= 2 cm, roll/pitch <= 5 deg, speed within "
          "10 %; estimator: v RMS <= 0.05 m/s, roll/pitch <= 1 deg, drift <= 1 cm, "
          "contact >= 98 %")
    print(f"{'robot':<9}{'est':<9}{'v cmd':>6}{'t end':>6}{'|dz|':>7}{'roll':>6}{'pitch':>6}"
          f"{'v mean':>7}{'v RMS':>7}{'rp max':>7}{'rp RMS':>7}{'drift':>8}{'contact':>8}"
          f"{'wall':>6}  pass")
    for name, est in [(n, e) for n in robots for e in estimators]:
        speed, log, wall, (done, dz, roll, pitch, vm), e, _ = run_closed_loop(
            name, duration, seed, latency_ticks, estimator=est)
        ok = (done and dz <= 0.02 and roll <= 5 and pitch <= 5
              and abs(vm - speed) <= 0.1 * speed, e.velocity_rms <= 0.05,
              e.roll_pitch_max_deg <= 1.0, e.height_drift <= 0.01, e.contact_agreement >= 0.98)
        flags = "".join(c if k else "-" for c, k in zip("wvazc", ok))
        print(f"{name:<9}{est or 'run':<9}{speed:6.3f}{log.t[-1]:6.1f}{100 * dz:5.1f}cm"
              f"{roll:6.2f}{pitch:6.2f}{vm:7.3f}{e.velocity_rms:7.3f}{e.roll_pitch_max_deg:7.2f}{e.roll_pitch_rms_deg:7.2f}"
              f"{1e3 * e.height_drift:6.1f}mm{100 * e.contact_agreement:7.2f}%{wall:6.0f}  {flags}",
              flush=True)


def slope_table(seed: int, latency_ticks: int, estimators=(None,)) -> None:
    """Print the slope matrix (module docstring, ``--slopes``)."""
    print(f"slopes on the estimate, realistic sensors, {latency_ticks} tick(s) latency; "
          "|dz|: base height above the terrain about the nominal; roll/pitch: the base's "
          "true attitude [deg]; level: ticks the estimator held the ground for level")
    print(f"{'case':<21}{'est':<9}{'stop':<10}{'t end':>6}{'|dz|':>7}{'roll':>6}{'pitch':>6}"
          f"{'v mean':>7}{'v RMS':>7}{'rp max':>7}{'drift':>8}{'level':>7}{'wall':>6}")
    for (label, name, kw), est in [(c, e) for c in SLOPE_CASES for e in estimators]:
        kw = dict(kw)
        speed, log, wall, (done, dz, roll, pitch, vm), e, level = run_closed_loop(
            name, kw.pop("duration"), seed, latency_ticks, estimator=est,
            speed=(0.3, 0.0, 0.0), **kw)
        print(f"{label:<21}{est or 'run':<9}{log.metadata['stop_reason']:<10}{log.t[-1]:6.1f}"
              f"{100 * dz:5.1f}cm{roll:6.1f}{pitch:6.1f}{vm:7.3f}{e.velocity_rms:7.3f}"
              f"{e.roll_pitch_max_deg:7.2f}{1e3 * e.height_drift:6.1f}mm"
              f"{100 * level:6.0f}%{wall:6.0f}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--robots", nargs="+", default=["solo12", "go1", "anymal_c", "bionic16"])
    ap.add_argument("--sensors", nargs="+", default=["ideal", "realistic"])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--closed-loop", action="store_true",
                    help="the controller on the estimate, realistic sensors (module docstring)")
    ap.add_argument("--slopes", action="store_true",
                    help="the closed loop on the slopes (module docstring)")
    ap.add_argument("--latency-ticks", type=int, default=1)
    ap.add_argument("--estimators", nargs="+", choices=sorted(CLOSED_LOOP_VARIANTS),
                    help="closed loop: these estimators in place of quad sim's")
    args = ap.parse_args()
    if args.slopes:
        slope_table(args.seed, args.latency_ticks, args.estimators or (None,))
        return
    if args.closed_loop:
        closed_loop_table(args.robots, args.duration, args.seed, args.latency_ticks,
                          args.estimators or (None,))
        return
    print(f"{args.duration:g} s trot per robot; criteria: v RMS <= 0.05 m/s, roll/pitch <= 1 deg, "
          "|z error| <= 1 cm, contact >= 98 %")
    head = (f"{'robot':<9}{'sensors':<10}{'estimator':<31}{'v RMS':>7}{'v max':>7}{'rp max':>7}"
            f"{'rp RMS':>7}{'|dz| max':>10}{'drift':>9}{'contact':>8}  pass")
    for name in args.robots:
        for sensors in args.sensors:
            robot, speed, log, wall, rows, slip = run_case(name, sensors, args.duration,
                                                           args.seed)
            print(f"\n{name}: {speed:.2f} m/s, run {log.metadata['stop_reason']} "
                  f"({wall:.0f} s wall), stance-foot slip in the truth {slip:.3f} m/s RMS")
            print(head)
            for label, e in rows:
                ok = (e.velocity_rms <= 0.05, e.roll_pitch_max_deg <= 1.0,
                      e.height_error_max <= 0.01, e.contact_agreement >= 0.98)
                flags = "".join("v" if ok[0] else "-") + ("a" if ok[1] else "-") + \
                    ("z" if ok[2] else "-") + ("c" if ok[3] else "-")
                print(f"{name:<9}{sensors:<10}{label:<31}{e.velocity_rms:7.3f}"
                      f"{e.velocity_max:7.3f}{e.roll_pitch_max_deg:7.2f}"
                      f"{e.roll_pitch_rms_deg:7.2f}{1e3 * e.height_error_max:8.1f}mm"
                      f"{1e3 * e.height_drift:7.1f}mm{100 * e.contact_agreement:7.2f}%  {flags}")
            d = dataclasses.asdict(rows[0][1])
            print(f"  (default estimator update in the run: median {d['update_median_us']:.1f} us)")


if __name__ == "__main__":
    main()
