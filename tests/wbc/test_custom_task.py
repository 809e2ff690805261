"""A task added from outside the package: the caller composes the default stack with it.

``BaseHeightTask`` (defined here, against the public ``wbc.Task`` contract only) asks
for a world base height ``z_ref + Δ(t)``; registered with a weight well above the base
pose task's, it makes a trotting solo12 crouch by the commanded ``Δ`` while the default
stack keeps the reference height.
"""

import numpy as np
import pinocchio as pin
from wbc_helpers import physics_dt_for

from quadwbc import models, sim, wbc
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.heuristic import generate

OFFSET_M = -0.03  # commanded height offset
RAMP_S = (0.2, 0.7)  # ramped in smoothly over this interval
SETTLED_S = 1.2  # from here on the height must track the offset
DURATION_S = 3.0


def height_offset(t: float) -> float:
    """``Δ(t)`` [m]: 0, a smoothstep to ``OFFSET_M`` over ``RAMP_S``, then constant."""
    x = min(max((t - RAMP_S[0]) / (RAMP_S[1] - RAMP_S[0]), 0.0), 1.0)
    return OFFSET_M * x * x * (3.0 - 2.0 * x)


class BaseHeightTask(wbc.Task):
    """One row on the base's world vertical acceleration.

    With ``R`` the base orientation and ``ν = (v_b, ω_b)`` the base twist in the base
    frame, ``z̈ = e_zᵀ R (v̇_b + ω_b × v_b)``; the row is
    ``e_zᵀ R v̇_b = z̈_ref + kp (z_ref + Δ(t) − z) + kd (ż_ref − ż) − e_zᵀ R (ω_b × v_b)``.
    Error: ``|z_ref + Δ − z|`` [m].
    """

    def __init__(self, offset, kp: float = 400.0, kd: float = 40.0):
        super().__init__(1)
        self.offset, self.kp, self.kd = offset, kp, kd

    def setup(self, layout, A, b, w):
        w[0] = 1.0

    def update(self, ctx, A, b, w):
        s, ref = ctx.state, ctx.ref
        R, v = s.R_base, s.v
        R_ref = pin.Quaternion(np.asarray(ref.q[3:7])).toRotationMatrix()
        A[0, :3] = R[2]
        z_dot = R[2] @ v[:3]
        z_dot_ref = R_ref[2] @ ref.v[:3]
        z_ddot_ref = R_ref[2] @ (ref.a[:3] + np.cross(ref.v[3:6], ref.v[:3]))
        e = ref.q[2] + self.offset(ctx.t) - s.p_base[2]
        b[0] = (z_ddot_ref + self.kp * e + self.kd * (z_dot_ref - z_dot)
                - R[2] @ np.cross(v[3:6], v[:3]))
        self.errors[0] = abs(e)


def _trot(robot, ref, stack=None):
    c = wbc.WholeBodyController(robot, wbc.WBCConfig(), reference=ref, stack=stack)
    s = sim.Simulator(robot, surface="hard", physics_dt=physics_dt_for(robot))
    s.reset(ref.q[0], ref.v[0])
    return sim.run(s, c, DURATION_S, 1e-3, progress=False), c


def test_a_base_height_task_composed_from_outside_makes_the_trot_crouch():
    robot = models.load("solo12")
    ref = generate(robot, GaitSchedule.named("trot", 1.5), speed=(0.3, 0.0, 0.0), dt=0.005)
    stack = wbc.default_stack(robot, wbc.WBCConfig(), ref)
    stack.add_task("height", BaseHeightTask(height_offset), weight=1000.0)
    log, c = _trot(robot, ref, stack)
    log_default, _ = _trot(robot, ref)

    # the task's error is logged under its registration name, after the default ones
    k = wbc.DIAGNOSTIC_KEYS.index("err_posture") + 1
    assert log.diagnostic_names == (*wbc.DIAGNOSTIC_KEYS[:k], "err_height",
                                    *wbc.DIAGNOSTIC_KEYS[k:])
    assert log_default.diagnostic_names == wbc.DIAGNOSTIC_KEYS
    for lg in (log, log_default):
        assert lg.stop_reason == "completed"
        assert lg.diagnostic("fallback_count")[-1] == 0
    z_ref = np.array([ref.sample(t).q[2] for t in log.t])
    delta = np.array([height_offset(t) for t in log.t])
    settled = log.t >= SETTLED_S
    # with the task: the base follows z_ref + Δ over the whole settled run (a trot sways
    # a few mm); without it: the reference height, 3 cm above
    dz = log.q[:, 2] - z_ref
    dz_default = log_default.q[:, 2] - z_ref
    assert np.max(np.abs(dz[settled] - delta[settled])) < 0.002
    assert np.max(np.abs(dz_default[settled])) < 0.006
    assert np.max(log.diagnostic("err_height")[settled]) < 0.002
    # during the ramp the height goes down with the command, never far from it
    assert np.max(np.abs(dz - delta)) < 0.012
