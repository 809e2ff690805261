"""The WBC tick against TSID's on the same recorded ticks (solo12, bionic16), alternated.

Usage: benchmarks/peers/make_tsid_venv.sh .venv-tsid   (once)
       OMP_NUM_THREADS=1 .venv/bin/python benchmarks/peers/wbc_vs_tsid.py
       [--tsid-python .venv-tsid/bin/python] [--duration 2] [--rounds 3]
       [--wbc-solvers daqp-reduced:eq,daqp-reduced] [--robots solo12,bionic16]

1. Records two closed loops of ``--duration`` s per robot with quadwbc's WholeBodyController
   (1 kHz, hard ground, ideal sensors, ``wbc_tick.physics_dt``: 0.5 ms on solo12): a
   heuristic 1.5 Hz trot at 0.3 m/s and a stand. Per tick:
   the true state, the reference sample (base pose and rates, joints, feet, contacts,
   forces).
2. Each round replays both recordings with a fresh ``WholeBodyController`` per
   ``--wbc-solvers`` entry (readings -> torques, timed per call)
   (``:readable``: the QP built by the per-term Python path; ``:eq``: the equality
   rows handed to DAQP instead of eliminated) and then with
   TSID (``tsid_worker.py`` in its own venv, a child process: TSID 1.7.1 needs
   Pinocchio 3.4): the same tasks and gains (base pose, swing feet, posture, force
   regularization), rigid point contacts with the friction pyramid and normal-force
   bounds, torque bounds; timed per tick inside the child.
3. Prints per case the median and p99 [µs] of both and the ratio of the medians
   (quadwbc / TSID; the target is <= 0.7), and the load average at the start and end.

The formulations differ in detail (TSID's contacts are acceleration equalities in the QP
like the WBC's hard contacts; its cost is a weighted sum of task errors at one priority
level; the WBC's foothold feedback and acceleration clipping have no TSID counterpart),
not in size: nv accelerations + 3 forces per stance foot. bionic16 (a tree, 16 joints) runs
TSID on the project's URDF (the same model, joint order and frames); fivebar12 has no TSID
run here (its loop closures would need TSID's two-frame equality task and passive joints).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import warnings

import numpy as np
import pinocchio as pin

from quadwbc import models, sim, wbc
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.heuristic import generate

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from wbc_tick import Recorder, physics_dt  # noqa: E402  (benchmarks/wbc_tick.py)


def record(robot, ref, cfg, duration):
    rec = Recorder(wbc.WholeBodyController(robot, cfg, reference=ref))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sim.SimWarning)
        s = sim.Simulator(robot, surface="hard", physics_dt=physics_dt(robot))
    s.reset(ref.q[0], ref.v[0])
    sim.run(s, rec, duration, 1e-3, progress=False)
    return rec.ticks


def tick_arrays(robot, ref, ticks, cfg) -> dict:
    """What the TSID worker needs per tick, and the gains as scalars."""
    rows = {k: [] for k in ("t", "q", "v", "contact", "p_feet", "v_feet", "a_feet",
                            "f_feet", "base_pos12", "base_vel", "base_acc", "q_joints_ref",
                            "v_joints_ref", "a_joints_ref")}
    for t, r in ticks:
        s = ref.sample(t)
        R = pin.Quaternion(np.asarray(s.q[3:7])).matrix()  # xyzw coefficients
        rows["t"].append(t)
        rows["q"].append(r.ground_truth.q)
        rows["v"].append(r.ground_truth.v)
        rows["contact"].append(s.contact)
        for k in ("p_feet", "v_feet", "a_feet", "f_feet"):
            rows[k].append(getattr(s, k))
        rows["base_pos12"].append(np.r_[s.q[:3], R.reshape(-1, order="F")])
        rows["base_vel"].append(s.v[:6])
        rows["base_acc"].append(s.a[:6])
        rows["q_joints_ref"].append(s.q[7:])
        rows["v_joints_ref"].append(s.v[6:])
        rows["a_joints_ref"].append(s.a[6:])
    out = {k: np.asarray(v) for k, v in rows.items()}
    bp, sf, ps, ct = cfg.base_pose, cfg.swing_foot, cfg.posture, cfg.contact
    out.update(kp_lin=bp.kp_lin, kd_lin=bp.kd_lin, kp_ang=bp.kp_ang, kd_ang=bp.kd_ang,
               w_base=bp.w_position, kp_swing=sf.kp, kd_swing=sf.kd, w_swing=sf.weight,
               kp_posture=ps.kp, kd_posture=ps.kd, w_posture=ps.weight,
               w_force=cfg.force.weight, mu=cfg.friction.mu_effective,
               f_min=ct.f_min_per_weight * robot.weight,
               f_max=ct.f_max_per_weight * robot.weight, tau_max=np.asarray(robot.tau_max))
    return out


def quadwbc_times(robot, ref, cfg, ticks, variant: str = "") -> np.ndarray:
    """Per-call wall time [µs] of a fresh ``WholeBodyController`` replaying ``ticks``.

    ``variant``: ``"readable"``, the QP built by the per-term Python path (the fused
    build switched off); ``"eq"``, the reduced DAQP backend with the equality rows in
    DAQP (not eliminated).
    """
    c = wbc.WholeBodyController(robot, cfg, reference=ref)
    if variant == "readable":
        c.builder.fused = None
    if variant == "eq":
        c.backend.eliminate = False
    c.reset()
    times = []
    pc = time.perf_counter
    for t, readings in ticks:
        t0 = pc()
        c(t, readings)
        times.append(pc() - t0)
    return np.array(times) * 1e6


def urdf_entries(robot) -> dict:
    """The URDF path, foot and base frame names the TSID worker loads ``robot`` from."""
    m = robot.model
    base = next(f.name for f in m.frames if f.parentJoint == 1 and f.type == pin.BODY)
    return {"urdf": os.path.join(os.path.dirname(models.__file__), "urdf", f"{robot.name}.urdf"),
            "feet": np.array([m.frames[f].name for f in robot.foot_frame_ids]),
            "base": np.array(base)}


def tsid_times(python: str, path: str) -> tuple[np.ndarray, list]:
    proc = subprocess.run([python, os.path.join(HERE, "tsid_worker.py"), path],
                          capture_output=True, text=True,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))
    line = [x for x in proc.stdout.splitlines() if x.startswith("TSID ")]
    if not line:
        raise SystemExit(f"TSID worker failed:\n{proc.stdout[-2000:]}\n{proc.stderr[-4000:]}")
    res = json.loads(line[0][5:])
    return np.array(res["times_us"]), res["sizes"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tsid-python", default=".venv-tsid/bin/python")
    ap.add_argument("--duration", type=float, default=2.0)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--robots", default="solo12,bionic16")
    ap.add_argument("--wbc-solvers", default="daqp-reduced:eq,daqp-reduced",
                    help="comma-separated WBCConfig solver names replayed (e.g. "
                    "proxsuite,daqp); a ':readable' suffix switches the fused QP build off "
                    "(the tree before it: per-term Python updates), ':eq' keeps the "
                    "equality rows in DAQP")
    a = ap.parse_args()
    solvers = a.wbc_solvers.split(",")
    print(f"load average at start: {os.getloadavg()}")
    cfg = wbc.WBCConfig()
    cases = {}
    tmp = tempfile.mkdtemp(prefix="wbc_vs_tsid_")
    robots = {n: models.load(n) for n in a.robots.split(",")}
    for rname, robot in robots.items():
        for name, gait, speed in (("trot", "trot", 0.3), ("stand", "stand", 0.0)):
            ref = generate(robot, GaitSchedule.named(gait, 1.5), speed=(speed, 0.0, 0.0),
                           dt=0.005)
            ticks = record(robot, ref, cfg, a.duration)
            path = os.path.join(tmp, f"{rname}_{name}.npz")
            extra = {} if rname == "solo12" else urdf_entries(robot)
            np.savez(path, **tick_arrays(robot, ref, ticks, cfg), **extra)
            cases[f"{rname} {name}"] = (robot, ref, ticks, path)
    who = [f"quadwbc {s}" for s in solvers] + ["tsid"]
    res = {(n, w): [] for n in cases for w in who}
    sizes = {}
    for _ in range(a.rounds):
        for name, (robot, ref, ticks, path) in cases.items():
            for s in solvers:
                solver, _, variant = s.partition(":")
                res[name, f"quadwbc {s}"].append(
                    quadwbc_times(robot, ref, wbc.WBCConfig(solver=solver), ticks, variant))
            t, sizes[name] = tsid_times(a.tsid_python, path)
            res[name, "tsid"].append(t)
    print(f"\n{a.duration:g} s recorded per case, {a.rounds} alternated rounds; "
          "per-tick wall time [µs]")
    print("| case | controller | median | p99 | / TSID |")
    print("|---|---|---|---|---|")
    for name in cases:
        peer = np.median(np.concatenate(res[name, "tsid"]))
        for w in who:
            x = np.concatenate(res[name, w])
            print(f"| {name} | {w} | {np.median(x):.1f} | {np.percentile(x, 99):.1f} | "
                  f"{np.median(x) / peer:.2f} |")
    print(f"TSID's QP sizes (n, n_eq, n_in): {sizes}")
    print(f"\nload average at end: {os.getloadavg()}")


if __name__ == "__main__":
    sys.exit(main())
