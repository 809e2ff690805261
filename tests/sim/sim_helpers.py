"""Shared helpers of the sim tests."""

import importlib.util
from pathlib import Path

import numpy as np

from quadwbc.models import Command


def pd_hold(robot, kp, kd, q_des=None):
    """A joint PD posture hold at robot.q_nominal (evaluated at physics rate)."""
    q_des = robot.q_nominal[7:].copy() if q_des is None else q_des
    return Command(tau=np.zeros(robot.nj), q_des=q_des, v_des=np.zeros(robot.nj),
                   kp=np.full(robot.nj, float(kp)), kd=np.full(robot.nj, float(kd)))


class HoldController:
    """Controller protocol: a constant PD posture hold."""

    def __init__(self, robot, kp=5.0, kd=0.1):
        self.cmd = pd_hold(robot, kp, kd)
        self.calls = 0

    def reset(self):
        self.calls = 0

    def __call__(self, t, readings):
        self.calls += 1
        return self.cmd


def raised(q, dz):
    q = np.array(q, dtype=float)
    q[2] += dz
    return q


def sim_step_bench():
    """``benchmarks/sim_step.py`` as a module (its MuJoCo scene and URDF converter)."""
    spec = importlib.util.spec_from_file_location(
        "sim_step_bench", Path(__file__).resolve().parents[2] / "benchmarks" / "sim_step.py")
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    return bench
