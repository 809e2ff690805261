"""Joint friction from the URDF: viscous damping and Coulomb friction that sticks.

A URDF ``<dynamics damping="d" friction="f_c"/>`` (Pinocchio's ``model.damping`` and
``model.friction``) gives each joint the torque

``tau_f = -d v + tau_c``, ``|tau_c| <= f_c``,

added to the generalized force at every evaluation, as MuJoCo applies them (damping as a
passive force, friction loss as a constraint force bounded by ``f_c``). A regularized sign
``f_c tanh(v / eps)`` cannot hold a joint still under a torque below ``f_c`` (it creeps at
``eps tau / f_c``), so the Coulomb part is the elasto-plastic bristle model (Dahl 1968;
Dupont et al. 2002): a stiff spring-damper to an anchor ``q_a``,

``tau_c = -clip(k_s (q - q_a) + k_v v, -f_c, f_c)``,

and the anchor slides so that the spring never exceeds ``f_c``,
``q - q_a <- clip(q - q_a, -f_c / k_s, f_c / k_s)`` (each committed evaluation). Below
``f_c`` the joint sticks within ``tau / k_s`` of its anchor; above it the friction is
exactly ``-f_c sign(v)`` and the joint accelerates at ``(tau - f_c) / I``. The stiffness
follows the physics step as MuJoCo's soft constraints do (Todorov 2014): per joint
``k_s = I_j (0.2 / dt)^2`` and ``k_v = 2 sqrt(k_s I_j)`` (critical damping) with ``I_j =
1 / (M^-1)_jj`` at ``robot.q_nominal`` (the floating base and the other joints free: the
smallest inertia the joint sees), so ``omega dt = 0.2`` and the explicit step stays stable
for any effective inertia above ``I_j / 5``.

:func:`joint_friction_torques` is the only definition of the law; the simulator calls it
in both evaluation paths (fused and per-method).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numba import njit

from quadwbc.models import Robot
from quadwbc.sim.contact_law import STAGE

#: Bristle natural frequency times the physics step, ``omega_b dt``.
OMEGA_DT = 0.2


@njit(cache=True, nogil=True)
def joint_friction_torque(z, v, d, f_c, k_s, k_v):  # pragma: no cover - compiled
    """``(tau_f, z_next)`` of one joint: ``-d v - clip(k_s z + k_v v, -f_c, f_c)``.

    ``z = q - q_a`` is the bristle deflection [rad]; it is first clipped to
    ``[-f_c / k_s, f_c / k_s]`` (the anchor slides), and that clipped value is returned for
    the committed state.
    """
    if f_c > 0.0:
        z_max = f_c / k_s
        if z > z_max:
            z = z_max
        elif z < -z_max:
            z = -z_max
        t = k_s * z + k_v * v
        if t > f_c:
            t = f_c
        elif t < -f_c:
            t = -f_c
    else:
        t = 0.0
    return -d * v - t, z


@njit(cache=True, nogil=True)
def joint_friction_torques(q, v, jf, mode, gen):  # pragma: no cover - compiled
    """:func:`joint_friction_torque` of every joint added to ``gen[6:]``.

    ``jf`` is ``(6, nj)``: rows damping ``d``, friction ``f_c``, ``k_s``, ``k_v``, the anchor
    ``q_a`` and the last committed friction torque. A committed evaluation (``mode !=
    STAGE``) moves the anchor and records the torque.
    """
    for j in range(jf.shape[1]):
        qj = q[7 + j]
        tau, z = joint_friction_torque(qj - jf[4, j], v[6 + j], jf[0, j], jf[1, j],
                                       jf[2, j], jf[3, j])
        if mode != STAGE:
            jf[4, j] = qj - z
            jf[5, j] = tau
        gen[6 + j] += tau


def effective_joint_inertia(robot: Robot) -> np.ndarray:
    """``I_j = 1 / (M^-1)_jj`` at ``robot.q_nominal`` [kg m^2], ``(nj,)``."""
    data = robot.new_data()
    Minv = pin.computeMinverse(robot.model, data, robot.q_nominal)
    Minv = np.triu(Minv) + np.triu(Minv, 1).T
    return 1.0 / np.diag(Minv)[6:]


class JointFriction:
    """The URDF's joint damping and friction of one robot, with the bristle state.

    Args:
        robot: The robot (``model.damping`` / ``model.friction`` [N·m·s/rad, N·m]).
        physics_dt: Physics step [s] (sets the bristle stiffness, module docstring).

    Attributes:
        arena: ``(6, nj)`` rows ``d, f_c, k_s, k_v, q_a, tau_f`` (see
            :func:`joint_friction_torques`).
        active: Whether any joint has damping or friction (else the simulator skips it).
    """

    def __init__(self, robot: Robot, physics_dt: float):
        m = robot.model
        d = np.array(m.damping[6:], dtype=float)
        f_c = np.array(m.friction[6:], dtype=float)
        inertia = effective_joint_inertia(robot)
        k_s = inertia * (OMEGA_DT / physics_dt) ** 2
        k_v = 2.0 * np.sqrt(k_s * inertia)
        self.arena = np.zeros((6, robot.nj))
        self.arena[0], self.arena[1], self.arena[2], self.arena[3] = d, f_c, k_s, k_v
        self.active = bool(np.any(d > 0) or np.any(f_c > 0))

    @property
    def damping(self) -> np.ndarray:
        """Viscous damping ``d`` [N·m·s/rad] per joint."""
        return self.arena[0].copy()

    @property
    def friction(self) -> np.ndarray:
        """Coulomb friction ``f_c`` [N·m] per joint."""
        return self.arena[1].copy()

    @property
    def torque(self) -> np.ndarray:
        """Friction torque of the last committed evaluation [N·m] per joint."""
        return self.arena[5].copy()

    def reset(self, q_joints: np.ndarray) -> None:
        """Anchors at ``q_joints`` (joints start stuck), torques 0."""
        self.arena[4] = q_joints
        self.arena[5] = 0.0

    def add_to(self, q: np.ndarray, v: np.ndarray, mode: int, gen: np.ndarray) -> None:
        """``gen[6:] += tau_f(q, v)`` (:func:`joint_friction_torques`)."""
        joint_friction_torques(q, v, self.arena, mode, gen)

    def describe(self) -> dict:
        """JSON-able description."""
        return {"damping": self.arena[0].tolist(), "friction": self.arena[1].tolist(),
                "omega_dt": OMEGA_DT}
