"""Shared set-up of the MPC tests: solo12 standing, its rigid body and feet."""

from __future__ import annotations

import functools

import numpy as np
import pinocchio as pin

from quadwbc import models
from quadwbc.trajopt.mpc import MPCInput, rigid_body_model

N = 16
Z_UP = np.tile([0.0, 0.0, 1.0], (4, 1))


@functools.lru_cache(maxsize=1)
def solo12():
    """``(robot, body, x0 standing, r_feet_world (4, 3))`` at the nominal pose."""
    robot = models.load("solo12")
    body = rigid_body_model(robot)
    q = robot.q_nominal
    data = robot.new_data()
    pin.framesForwardKinematics(robot.model, data, q)
    com = pin.centerOfMass(robot.model, data, q)
    feet = np.array([data.oMf[i].translation for i in robot.foot_frame_ids])
    x0 = np.zeros(12)
    x0[3:6] = com
    return robot, body, x0, feet - com


def standing_input(contact=None, x0=None, x_ref=None, normals=Z_UP, mu=0.8) -> MPCInput:
    """An input at the standing pose (reference = current state unless given)."""
    _, _, x_stand, r = solo12()
    x0 = x_stand if x0 is None else x0
    return MPCInput(x0=x0, x_ref=np.tile(x0, (N, 1)) if x_ref is None else x_ref,
                    contact=np.ones((N, 4), bool) if contact is None else contact,
                    r_feet_world=r, normals_world=normals, mu=mu)


def trot_contact(phase: int = 0, period: int = 8) -> np.ndarray:
    """``(N, 4)`` trot: LF+RH, then RF+LH, ``period`` knots a cycle, starting at ``phase``."""
    k = (np.arange(N) + phase) % period < period // 2
    return np.stack([k, ~k, ~k, k], axis=1)
