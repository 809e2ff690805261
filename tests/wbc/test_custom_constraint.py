"""A constraint added from outside the package: a cap on every foot's planned vertical force.

``VerticalForceCap`` (defined here, against the public ``InequalityConstraint`` contract
only) bounds ``f_{i,z} <= cap`` for each foot. Registered on the default stack with a cap
below the default trot's peak, every tick's QP is solved as composed and its planned forces
never exceed the cap while solo12 keeps trotting: the load moves to the other stance foot
and the base still tracks. (The cap is a soft row, ``soft_in_fallback`` True: the relaxed
fallback QP keeps the hard rows and puts slacks on the soft ones, this cap included, so
the bound is asserted on ticks solved without the fallback - here all of them.)
"""

import numpy as np
from wbc_helpers import physics_dt_for

from quadwbc import models, sim, wbc
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.heuristic import generate
from quadwbc.wbc.constraints.constraint import INF, InequalityConstraint

CAP_PER_WEIGHT = 0.6  # the default trot's planned peak is about 0.73 m g on solo12
DURATION_S = 4.0


class VerticalForceCap(InequalityConstraint):
    """``-inf <= f_{i,z} <= cap`` for the four feet (rows constant, set once)."""

    def __init__(self, cap: float):
        super().__init__(4)
        self.cap = cap

    def setup(self, layout, C, l, u):
        for i in range(4):
            C[i, layout.force(i).start + 2] = 1.0
        l[:] = -INF
        u[:] = self.cap

    def update(self, ctx, C, l, u):
        pass


def _trot(robot, ref, stack=None):
    c = wbc.WholeBodyController(robot, wbc.WBCConfig(), reference=ref, stack=stack)
    s = sim.Simulator(robot, surface="hard", physics_dt=physics_dt_for(robot))
    s.reset(ref.q[0], ref.v[0])
    return sim.run(s, c, DURATION_S, 1e-3, progress=False)


def _planned_fz(log):
    return np.stack([log.diagnostic(f"f_{leg}_z") for leg in models.LEG_NAMES], axis=1)


def test_a_force_cap_composed_from_outside_holds_while_the_trot_goes_on():
    robot = models.load("solo12")
    ref = generate(robot, GaitSchedule.named("trot", 1.5), speed=(0.3, 0.0, 0.0), dt=0.005)
    cap = CAP_PER_WEIGHT * robot.weight
    stack = wbc.default_stack(robot, wbc.WBCConfig(), ref)
    stack.add_constraint("force_cap", VerticalForceCap(cap))
    log = _trot(robot, ref, stack)
    log_default = _trot(robot, ref)

    for lg in (log, log_default):
        assert lg.stop_reason == "completed"
    # the cap is active: the default stack plans more than it allows
    assert _planned_fz(log_default).max() > cap + 1.0
    # every tick solved the composed QP (no relaxed fallback, which would slacken the cap)
    assert np.all(log.diagnostic("qp_status") == 0)
    assert _planned_fz(log).max() <= cap + 1e-5  # ProxQP's eps_abs is 1e-7
    # the robot still trots: it stays up and covers the default run's distance
    assert log.q[:, 2].min() > 0.9 * robot.base_height_nominal
    dx, dx_default = log.q[-1, 0] - log.q[0, 0], log_default.q[-1, 0] - log_default.q[0, 0]
    assert abs(dx - dx_default) < 0.05 * dx_default
