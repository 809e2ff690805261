"""The watchdog's safe mode: the joints damped while the robot lowers itself to a crouch.

When commands stop arriving, the drives switch to a soft, heavily damped joint PD whose
target moves, over ``lie_down_s``, from where the joints were to a lying posture: the
feet where they stand at the nominal posture and the base lowered to ``lie_fraction``
of its standing height (above the fall law's half height, ``sim.fall``). The target ramps
with the smoothstep ``s = 3 u^2 - 2 u^3``, ``u = (t - t_fired) / lie_down_s``:

    tau = kp (q_des(s) - q) + kd (0 - dq),   kp = kp_scale m g h,  kd = kd_scale m g h

with ``m g`` the robot's weight and ``h`` its standing base height (the gains scale like
the RNEA-PD baseline's ``m g L``; mostly damping: the robot sinks slowly and comes to
rest on its feet). A pure damping mode (``kp = 0``) would let a robot without body
collisions fold until its base reached the ground.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from quadwbc.models import Command, Robot
from quadwbc.models.ik import whole_body_ik

#: The lying posture's base height as a fraction of the standing height.
LIE_FRACTION = 0.65
#: Position gain of the safe mode over ``m g h`` [1/rad].
KP_SCALE = 2.0
#: Damping of the safe mode over ``m g h`` [s/rad].
KD_SCALE = 0.15
#: Time the target takes from the joints' positions to the lying posture [s].
LIE_DOWN_S = 1.5


def lying_posture(robot: Robot, lie_fraction: float = LIE_FRACTION) -> np.ndarray:
    """Joint angles ``(nj,)`` [rad]: the nominal footholds with the base lowered.

    The base of ``robot.q_nominal`` goes down to ``lie_fraction`` times its height; the
    feet stay where they are at the nominal posture (``models.ik.whole_body_ik``).
    """
    q = np.array(robot.q_nominal, dtype=float)
    data = robot.new_data()
    pin.framesForwardKinematics(robot.model, data, q)
    feet = np.array([data.oMf[f].translation for f in robot.foot_frame_ids])
    q_base = q[:7].copy()
    q_base[2] = lie_fraction * q[2] + (1.0 - lie_fraction) * float(feet[:, 2].mean())
    return whole_body_ik(robot, q_base, feet, q_seed=q).q[7:]


class SafeMode:
    """The safe mode's command at any time after the watchdog fired (module docstring).

    Args:
        robot: The robot.
        damping_kd: Joint damping [N m s/rad] (None: ``KD_SCALE m g h``).
        lie_down_s: Ramp time of the target [s].
    """

    def __init__(self, robot: Robot, damping_kd: float | None = None,
                 lie_down_s: float = LIE_DOWN_S):
        scale = robot.weight * robot.base_height_nominal
        nj = robot.nj
        self.kp = np.full(nj, KP_SCALE * scale)
        self.kd = np.full(nj, KD_SCALE * scale if damping_kd is None else float(damping_kd))
        self.q_lie = lying_posture(robot)
        self.lie_down_s = float(lie_down_s)
        self._zero = np.zeros(nj)
        self.t_fired: float | None = None
        self.q_start = None

    def fire(self, t: float, q_joints: np.ndarray) -> None:
        """Start the safe mode at time ``t`` [s] from the measured joints ``q_joints``."""
        self.t_fired = float(t)
        self.q_start = np.array(q_joints, dtype=float)

    @property
    def active(self) -> bool:
        """Whether the watchdog has fired."""
        return self.t_fired is not None

    def command(self, t: float) -> Command:
        """The damped PD toward the ramped lying posture at time ``t`` [s]."""
        u = min(max((t - self.t_fired) / self.lie_down_s, 0.0), 1.0)
        s = u * u * (3.0 - 2.0 * u)
        q_des = self.q_start + s * (self.q_lie - self.q_start)
        return Command(self._zero, q_des, self._zero, self.kp, self.kd)

    def describe(self) -> dict:
        """JSON-able description (log metadata)."""
        return {"kp": float(self.kp[0]), "kd": float(self.kd[0]),
                "lie_fraction": LIE_FRACTION, "lie_down_s": self.lie_down_s,
                "t_fired": self.t_fired}
