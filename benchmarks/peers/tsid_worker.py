"""The TSID side of ``benchmarks/peers/wbc_vs_tsid.py``; runs in the TSID venv.

Usage (by the driver): .venv-tsid/bin/python benchmarks/peers/tsid_worker.py TICKS.npz

Reads the recorded ticks (state, reference, contact flags) and the quadwbc gains from the
npz, builds TSID's ``InverseDynamicsFormulationAccForce`` (Del Prete et al. 2016) for solo12
(example-robot-data's URDF) or the robot whose URDF, foot and base frame names the npz holds
(``urdf``, ``feet``, ``base``: bionic16) with the same terms: the base pose (SE3 task, PD
gains of the WBC's base task, weight ``w_position``), the swing feet (3-D position tasks,
the WBC's swing gains and weight), the joint posture (gains, weight), rigid point contacts
on the stance feet with the WBC's friction pyramid (``mu_effective``, 4 facets in TSID's
linearized cone) and normal-force bounds, the force regularization towards the reference
forces (the WBC's force-task weight), and the joint torque bounds; solved by TSID's
eiquadprog (``SolverHQuadProgFast``). One tick = set the references, add/remove the contacts
that switched, ``computeProblemData``, ``solve``, ``getActuatorForces``. Prints one JSON
line: the per-tick wall times [µs] and the problem size.
"""

import glob
import json
import os
import sys
import time

import numpy as np
import pinocchio as pin
import tsid.tsid_pywrap as tsid

FEET = ("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT")


def main():
    with np.load(sys.argv[1]) as f:  # into memory: an NpzFile reads the zip on every access
        d = {k: f[k] for k in f.files}
    g = {k: float(x) for k, x in d.items() if x.ndim == 0 and x.dtype.kind == "f"}
    if "urdf" in d:  # the project's own URDF (bionic16), its foot and base frames
        urdf, feet, base_frame = str(d["urdf"]), [str(x) for x in d["feet"]], str(d["base"])
    else:  # example-robot-data's solo12 URDF, installed by the venv script under cmeel's prefix
        urdf = glob.glob(os.path.join(sys.prefix, "lib", "python3*", "site-packages",
                                      "cmeel.prefix", "share", "example-robot-data", "robots",
                                      "solo_description", "robots", "solo12.urdf"))[0]
        feet, base_frame = FEET, "base_link"
    model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
    nj = model.nv - 6
    robot = tsid.RobotWrapper(model, False)
    form = tsid.InverseDynamicsFormulationAccForce("tsid", robot, False)
    q, v = d["q"], d["v"]
    form.computeProblemData(0.0, q[0], v[0])
    data = form.data()

    base = tsid.TaskSE3Equality("base", robot, base_frame)
    base.setKp(np.r_[g["kp_lin"] * np.ones(3), g["kp_ang"] * np.ones(3)])
    base.setKd(np.r_[g["kd_lin"] * np.ones(3), g["kd_ang"] * np.ones(3)])
    form.addMotionTask(base, g["w_base"], 1, 0.0)
    posture = tsid.TaskJointPosture("posture", robot)
    posture.setKp(g["kp_posture"] * np.ones(nj))
    posture.setKd(g["kd_posture"] * np.ones(nj))
    form.addMotionTask(posture, g["w_posture"], 1, 0.0)
    bounds = tsid.TaskActuationBounds("tau", robot)
    bounds.setBounds(-d["tau_max"], d["tau_max"])
    form.addActuationTask(bounds, 1.0, 0, 0.0)

    contacts, swings = [], []
    for foot in feet:
        c = tsid.ContactPoint("c_" + foot, robot, foot, np.array([0.0, 0.0, 1.0]),
                              g["mu"], g["f_min"], g["f_max"])
        c.setKp(g["kp_swing"] * np.ones(3))
        c.setKd(g["kd_swing"] * np.ones(3))
        c.useLocalFrame(False)
        contacts.append(c)
        s = tsid.TaskSE3Equality("s_" + foot, robot, foot)
        s.setKp(g["kp_swing"] * np.ones(6))
        s.setKd(g["kd_swing"] * np.ones(6))
        s.setMask(np.array([1.0, 1, 1, 0, 0, 0]))
        s.useLocalFrame(False)
        swings.append(s)
    solver = tsid.SolverHQuadProgFast("qp")

    base_ref = tsid.TrajectorySample(12, 6)
    posture_ref = tsid.TrajectorySample(nj)
    foot_ref = tsid.TrajectorySample(12, 6)
    active = [None] * 4
    times, sizes, last_size = [], set(), None
    H = pin.SE3.Identity()
    eye9 = np.eye(3).reshape(-1)
    for k in range(len(q)):
        t0 = time.perf_counter()
        contact = d["contact"][k]
        for i in range(4):
            if active[i] is not bool(contact[i]):
                if contact[i]:
                    if active[i] is False:
                        form.removeTask(swings[i].name, 0.0)
                    H.translation = d["p_feet"][k, i]
                    contacts[i].setReference(H)
                    contacts[i].setForceReference(d["f_feet"][k, i])
                    form.addRigidContact(contacts[i], g["w_force"], 1.0, 0)  # hard
                else:
                    if active[i] is True:
                        form.removeRigidContact(contacts[i].name, 0.0)
                    form.addMotionTask(swings[i], g["w_swing"], 1, 0.0)
                active[i] = bool(contact[i])
            elif contact[i]:
                contacts[i].setForceReference(d["f_feet"][k, i])
        base_ref.value(d["base_pos12"][k])
        base_ref.derivative(d["base_vel"][k])
        base_ref.second_derivative(d["base_acc"][k])
        base.setReference(base_ref)
        posture_ref.value(d["q_joints_ref"][k])
        posture_ref.derivative(d["v_joints_ref"][k])
        posture_ref.second_derivative(d["a_joints_ref"][k])
        posture.setReference(posture_ref)
        for i in range(4):
            if not contact[i]:
                foot_ref.value(np.r_[d["p_feet"][k, i], eye9])
                foot_ref.derivative(np.r_[d["v_feet"][k, i], np.zeros(3)])
                foot_ref.second_derivative(np.r_[d["a_feet"][k, i], np.zeros(3)])
                swings[i].setReference(foot_ref)
        hqp = form.computeProblemData(float(d["t"][k]), q[k], v[k])
        size = (form.nVar, form.nEq, form.nIn)
        if size != last_size:  # eiquadprog's workspace follows the contact set
            solver.resize(*size)
            last_size = size
            sizes.add(size)
        sol = solver.solve(hqp)
        tau = form.getActuatorForces(sol)
        times.append(time.perf_counter() - t0)
        if sol.status != 0 or not np.all(np.isfinite(tau)):
            raise SystemExit(f"TSID failed at tick {k}: status {sol.status}")
    _ = data
    print("TSID " + json.dumps({"times_us": [x * 1e6 for x in times],
                                "sizes": sorted(sizes)}), flush=True)


if __name__ == "__main__":
    main()
