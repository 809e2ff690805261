"""Speed of ``sim.Simulator.step`` vs MuJoCo ``mj_step`` on the same robot (same run).

Both simulate the robot standing on four sphere feet on a plane under a joint PD posture
hold at physics_dt = 0.5 ms, single thread:

* ``sim``: ``Simulator.step(Command(q_des, kp, kd))`` (PD evaluated inside the step) and
  ``Simulator.advance(n)`` with the command held (what ``sim.run`` does between ticks);
* ``mujoco (py PD)``: PD torques computed in Python into ``qfrc_applied``, then ``mj_step``
  (the same work per step as ``sim``);
* ``mujoco (native PD)``: the PD as MuJoCo position actuators, bare ``mj_step`` loop.

The MuJoCo model is converted from the robot's own URDF (MuJoCo's URDF importer): visual
and collision geometry stripped, joint friction/damping removed (and ``sim``'s off:
``joint_friction=False``),
non-positive-definite dummy inertias replaced by 1e-6 diagonals, joint limits off (``sim``
has no joint-limit forces), a free joint on the root link, a sphere of
``robot.foot_radius`` at each foot frame, a plane, joints mapped by name.

A second table times what the simulator side adds per control tick: ``SensorSuite.read``
with the ideal and the realistic suite (median and p99 µs per read, ratio), and
``Simulator.advance`` per step with the URDF joint friction on vs off (go1 has it).

Usage: ``.venv/bin/python benchmarks/sim_step.py [--steps 20000] [--robots solo12 go1]``
"""

from __future__ import annotations

import argparse
import time
import xml.etree.ElementTree as ET

import numpy as np

from quadwbc import models, sim
from quadwbc.models import Command

GAINS = {"solo12": (5.0, 0.1), "go1": (40.0, 2.0)}


def urdf_path(robot) -> str:
    """The URDF file recorded in ``robot.source`` (``"...: /path/file.urdf"``)."""
    path = robot.source.rsplit(": ", 1)[-1].strip()
    if not path.endswith(".urdf"):
        raise SystemExit(f"{robot.name}: no URDF path in robot.source ({robot.source!r})")
    return path


def urdf_for_mujoco(path: str) -> str:
    """The URDF text cleaned for MuJoCo's importer (see the module docstring)."""
    tree = ET.parse(path)
    root = tree.getroot()
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for el in link.findall(tag):
                link.remove(el)
        inertial = link.find("inertial")
        if inertial is not None:
            I_el = inertial.find("inertia")
            if I_el is not None:
                keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
                v = {k: float(I_el.get(k, "0")) for k in keys}
                I = np.array([[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]],
                              [v["ixz"], v["iyz"], v["izz"]]])
                if np.linalg.eigvalsh(I).min() <= 1e-9:
                    for k in keys:
                        I_el.set(k, "1e-6" if k in ("ixx", "iyy", "izz") else "0")
    for joint in root.iter("joint"):
        for el in joint.findall("dynamics"):
            joint.remove(el)
    mj = ET.SubElement(root, "mujoco")
    ET.SubElement(mj, "compiler", discardvisual="true", fusestatic="false",
                  balanceinertia="true")
    return ET.tostring(root, encoding="unicode")


class MujocoScene:
    """The robot in MuJoCo: sphere feet on a plane, joints mapped by name.

    Args:
        robot: The robot.
        physics_dt: Time step [s].
        mu: Foot friction coefficient.
        native_pd: ``(kp, kd)`` to add MuJoCo position actuators, or None (torques through
            ``qfrc_applied``).
    """

    def __init__(self, robot, physics_dt=5e-4, mu=0.8, native_pd=None):
        import mujoco

        self.mujoco = mujoco
        self.robot = robot
        spec = mujoco.MjSpec.from_string(urdf_for_mujoco(urdf_path(robot)))
        spec.option.timestep = physics_dt
        base = spec.worldbody.first_body()
        base.add_freejoint()
        spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05],
                                friction=[mu, 0.005, 0.0001])
        m_pin = robot.model
        for fid in robot.foot_frame_ids:
            frame = m_pin.frames[fid]
            body = spec.body(frame.name)
            if body is None:  # the foot frame is not a link: put the sphere in its joint's body
                body = spec.joint(m_pin.names[frame.parentJoint]).parent
                pos = frame.placement.translation
            else:
                pos = [0.0, 0.0, 0.0]
            body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[robot.foot_radius, 0, 0],
                          pos=list(pos), friction=[mu, 0.005, 0.0001], condim=3)
        if native_pd is not None:
            kp, kd = native_pd
            for name, tmax in zip(robot.joint_names, robot.tau_max):
                spec.add_actuator(
                    name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                    gaintype=mujoco.mjtGain.mjGAIN_FIXED, gainprm=[kp] + [0] * 9,
                    biastype=mujoco.mjtBias.mjBIAS_AFFINE, biasprm=[0, -kp, -kd] + [0] * 7,
                    forcelimited=1, forcerange=[-tmax, tmax],
                )
        self.model = spec.compile()
        self.model.jnt_limited[:] = 0  # sim models no joint-limit forces: same physics
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.qadr = np.array([m.joint(n).qposadr[0] for n in robot.joint_names])
        self.vadr = np.array([m.joint(n).dofadr[0] for n in robot.joint_names])

    def set_state(self, q, v=None):
        """Pinocchio ``q`` (xyzw, base-frame twist) into MuJoCo (wxyz, world linear)."""
        import pinocchio as pin

        d = self.data
        d.qpos[:3] = q[:3]
        d.qpos[3:7] = (q[6], q[3], q[4], q[5])
        d.qpos[self.qadr] = q[7:]
        d.qvel[:] = 0.0
        if v is not None:
            R = pin.Quaternion(q[3:7]).toRotationMatrix()
            d.qvel[:3] = R @ v[:3]
            d.qvel[3:6] = v[3:6]
            d.qvel[self.vadr] = v[6:]
        self.mujoco.mj_forward(self.model, d)

    def total_contact_force_z(self) -> float:
        """Sum of the normal contact forces on the robot [N] (world z, flat plane)."""
        mj, m, d = self.mujoco, self.model, self.data
        f = np.zeros(6)
        total = 0.0
        for i in range(d.ncon):
            mj.mj_contactForce(m, d, i, f)
            total += abs(f[0]) * abs(d.contact[i].frame[2])
        return total


def _sim(robot, kp, kd, joint_friction=False):
    s = sim.Simulator(robot, surface="hard", physics_dt=5e-4, joint_friction=joint_friction)
    cmd = Command(tau=np.zeros(robot.nj), q_des=robot.q_nominal[7:].copy(),
                  v_des=np.zeros(robot.nj), kp=np.full(robot.nj, kp), kd=np.full(robot.nj, kd))
    for _ in range(2000):  # settle onto four feet
        s.step(cmd)
    if not s.contact_flags.all():
        raise SystemExit(f"{robot.name}: sim is not standing on four feet")

    def step(n):
        for _ in range(n):
            s.step(cmd)

    def advance(n):
        s.set_command(cmd)
        s.advance(n)

    return s, step, advance


def _mujoco(robot, kp, kd):
    mj = __import__("mujoco")
    q = robot.q_nominal.copy()
    q[2] += 0.002
    scene = MujocoScene(robot)
    scene.set_state(q)
    d, m = scene.data, scene.model
    qadr, vadr = scene.qadr, scene.vadr
    q_des = robot.q_nominal[7:].copy()
    tmax = np.asarray(robot.tau_max)

    def py_pd(n):
        for _ in range(n):
            tau = kp * (q_des - d.qpos[qadr]) - kd * d.qvel[vadr]
            d.qfrc_applied[vadr] = np.clip(tau, -tmax, tmax)
            mj.mj_step(m, d)

    native = MujocoScene(robot, native_pd=(kp, kd))
    native.set_state(q)
    nm, nd = native.model, native.data
    nd.ctrl[:] = q_des[[robot.joint_names.index(nm.actuator(i).name) for i in range(nm.nu)]]

    def native_pd(n):
        for _ in range(n):
            mj.mj_step(nm, nd)

    py_pd(2000)
    native_pd(2000)
    return scene, py_pd, native_pd


def _time(fn, n):
    t0 = time.perf_counter()
    fn(n)
    return (time.perf_counter() - t0) / n


def measure(robot, steps, rounds, kp, kd):
    """Interleaved rounds (sim, mujoco, sim, ...): per-case median µs/step and ratios."""
    s, step, advance = _sim(robot, kp, kd)
    scene, py_pd, native_pd = _mujoco(robot, kp, kd)
    n = max(steps // rounds, 1)
    per = {"step": [], "advance": [], "py_pd": [], "native_pd": []}
    for _ in range(rounds):
        for name, fn in (("step", step), ("py_pd", py_pd), ("advance", advance),
                         ("native_pd", native_pd)):
            per[name].append(_time(fn, n))
    if not s.contact_flags.all():
        raise SystemExit(f"{robot.name}: sim fell over during the benchmark")
    t = {k: float(np.median(v)) for k, v in per.items()}
    ratio_py = float(np.median(np.array(per["py_pd"]) / np.array(per["step"])))
    ratio_nat = float(np.median(np.array(per["native_pd"]) / np.array(per["step"])))
    fz = float(s.contact_forces[:, 2].sum())
    return t, ratio_py, ratio_nat, fz, scene.total_contact_force_z(), scene.data.ncon


def _read_times(suite, s, n):
    out = np.empty(n)
    for k in range(n):
        t0 = time.perf_counter()
        suite.read(s)
        out[k] = time.perf_counter() - t0
        s.advance(2)  # 1 ms on (untimed): every read takes a new sample at 1 kHz
    return out


def sensor_and_friction_rows(robot, steps, rounds, kp, kd):
    """Interleaved rounds: read µs (ideal, realistic), advance µs (friction off, on)."""
    s, _, advance = _sim(robot, kp, kd)
    advance(1)  # holds the PD command
    ideal, real = sim.SensorSuite.ideal(robot), sim.SensorSuite.realistic(robot, seed=0)
    n = max(steps // rounds, 1)
    reads = {"ideal": [], "realistic": []}
    adv = {False: [], True: []}
    cases = {f: _sim(robot, kp, kd, joint_friction=f)[2] for f in adv}
    for _ in range(rounds):
        reads["ideal"].append(_read_times(ideal, s, n))
        reads["realistic"].append(_read_times(real, s, n))
        for f, fn in cases.items():
            adv[f].append(_time(fn, n))
    r = {k: np.concatenate(v) * 1e6 for k, v in reads.items()}
    ratio_read = float(np.median(r["realistic"]) / np.median(r["ideal"]))
    a = {f: float(np.median(v)) * 1e6 for f, v in adv.items()}
    ratio_adv = float(np.median(np.array(adv[True]) / np.array(adv[False])))
    return r, ratio_read, a, ratio_adv


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=20000)
    p.add_argument("--robots", nargs="+", default=["solo12", "go1"])
    p.add_argument("--rounds", type=int, default=10)
    args = p.parse_args(argv)
    rows = []
    for name in args.robots:
        robot = models.load(name)
        kp, kd = GAINS.get(name, (40.0, 2.0))
        rows.append((name, robot.mass * 9.81,
                     *measure(robot, args.steps, args.rounds, kp, kd)))
    print(f"physics_dt = 0.5 ms, {args.steps} steps per case standing on 4 feet, single "
          f"thread, {args.rounds} interleaved rounds (medians)\n")
    print("| robot | sim step µs (k/s) | sim advance µs (k/s) | mujoco py-PD µs (k/s) | "
          "mujoco native-PD µs (k/s) | ratio vs py-PD | ratio vs native | "
          "ΣFz sim / mujoco / m·g [N] |")
    print("|---|---|---|---|---|---|---|---|")
    for name, w, t, r_py, r_nat, fz, fzm, ncon in rows:
        def c(x):
            return f"{x * 1e6:.1f} ({1e-3 / x:.0f})"
        print(f"| {name} | {c(t['step'])} | {c(t['advance'])} | {c(t['py_pd'])} | "
              f"{c(t['native_pd'])} | {r_py:.2f}× | {r_nat:.2f}× | "
              f"{fz:.2f} / {fzm:.2f} ({ncon} contacts) / {w:.2f} |")
    print("\nratio = MuJoCo time per step / sim.step time per step (sim steps/s over MuJoCo's),"
          " median over rounds")
    print("\n| robot | SensorSuite.read ideal µs (median / p99) | realistic µs (median / p99) "
          "| ratio | advance µs/step friction off | on | ratio |")
    print("|---|---|---|---|---|---|---|")
    for name in args.robots:
        robot = models.load(name)
        kp, kd = GAINS.get(name, (40.0, 2.0))
        r, rr, a, ra = sensor_and_friction_rows(robot, args.steps, args.rounds, kp, kd)
        print(f"| {name} | {np.median(r['ideal']):.1f} / {np.percentile(r['ideal'], 99):.1f} | "
              f"{np.median(r['realistic']):.1f} / {np.percentile(r['realistic'], 99):.1f} | "
              f"{rr:.2f}× | {a[False]:.1f} | {a[True]:.1f} | {ra:.2f}× |")


if __name__ == "__main__":
    main()
