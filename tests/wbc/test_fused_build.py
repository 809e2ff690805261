"""The fused QP build writes the readable build's problem, bit for bit; it applies only to
the default terms."""

import warnings

import numpy as np
import pytest
from wbc_helpers import physics_dt_for

from quadwbc import sim, wbc
from quadwbc.wbc.tasks.posture import PostureTask


class _Recording(wbc.WholeBodyController):
    """The controller, keeping (t, readings) of every tick after construction."""

    def __init__(self, *args, **kwargs):
        self.ticks = []
        super().__init__(*args, **kwargs)
        self.ticks.clear()  # the warm-up tick

    def __call__(self, t, readings):
        self.ticks.append((t, readings))
        return super().__call__(t, readings)


def _recorded_ticks(robot, ref, duration=0.6, push=True):
    c = _Recording(robot, wbc.WBCConfig(), reference=ref)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sim.SimWarning)
        s = sim.Simulator(robot, surface="hard", physics_dt=physics_dt_for(robot))
    s.reset(ref.q[0], ref.v[0])
    pushes = (sim.Push(0.3, 0.1, (25.0, 10.0, 0.0)),) if push else ()
    sim.run(s, c, duration, 1e-3, pushes=pushes, progress=False)
    return c.ticks


def _problems(c, t, r):
    """Build the problem of one tick (state, reference, contacts) and copy it."""
    assert c.update_state(r)
    c.sample_reference(t)
    c.update_contacts(t)
    return c.build().copy()


def test_fused_build_equals_readable_build_bit_for_bit(solo12, solo12_trot_reference):
    ref = solo12_trot_reference
    fused = wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=ref)
    readable = wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=ref)
    readable.builder.fused = None
    assert fused.builder.fused is not None
    fused.reset()
    readable.reset()
    seen = set()
    for t, r in _recorded_ticks(solo12, ref):
        a, b = _problems(fused, t, r), _problems(readable, t, r)
        seen.add(tuple(fused.blender.stance))
        for k in ("H", "g", "A", "b", "C", "l", "u"):
            np.testing.assert_array_equal(getattr(a, k), getattr(b, k), err_msg=f"{k} t={t}")
        np.testing.assert_array_equal(fused.builder.T, readable.builder.T)
        np.testing.assert_array_equal(fused.builder.w, readable.builder.w)
        np.testing.assert_array_equal(fused._dvals, readable._dvals)  # the task errors
        for name in ("swing",):
            fs, rs = fused.stack[name], readable.stack[name]
            np.testing.assert_array_equal(fs._d_lo, rs._d_lo)
            np.testing.assert_array_equal(fs.offset, rs.offset)
        # the fallback bounds read what the normal-force bounds kept
        for x, y in zip(fused.builder.fallback_bounds(), readable.builder.fallback_bounds()):
            np.testing.assert_array_equal(x, y)
        # and the solution goes on from the same problem
        for c in (fused, readable):
            sol, _, _ = c.solve(c.builder.problem)
            c.torques(sol)
    assert len(seen) >= 3  # four-foot support and both diagonal pairs


def test_fused_build_follows_new_normals_and_mu(solo12, solo12_trot_reference):
    ref = solo12_trot_reference
    cs = [wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=ref) for _ in range(2)]
    cs[1].builder.fused = None
    ticks = _recorded_ticks(solo12, ref, duration=0.1, push=False)
    rng = np.random.default_rng(3)
    for k, (t, r) in enumerate(ticks):
        n = np.tile([0.0, 0.0, 1.0], (4, 1)) + (0.1 * rng.standard_normal((4, 3)) if k % 7 == 0
                                               else 0.0)
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        if k == 30:
            for c in cs:
                c.stack["friction"].set_mu(0.4)
        ps = []
        for c in cs:
            c.ctx.normals = n
            ps.append(_problems(c, t, r))
        np.testing.assert_array_equal(ps[0].C, ps[1].C)
        np.testing.assert_array_equal(ps[0].u, ps[1].u)


def test_a_custom_term_keeps_the_readable_build(solo12, solo12_trot_reference):
    class Posture2(PostureTask):
        pass

    ref = solo12_trot_reference
    stack = wbc.default_stack(solo12, wbc.WBCConfig(), ref)
    stack.remove("posture")
    stack.add_task("posture", Posture2(solo12.nj, 10.0, 5.0), 1e-3)
    assert wbc.WholeBodyController(solo12, reference=ref, stack=stack).builder.fused is None
    soft = wbc.WBCConfig(contact=wbc.ContactConfig(mode="task"))
    assert wbc.WholeBodyController(solo12, soft, reference=ref).builder.fused is None


@pytest.mark.parametrize("name", ["bionic16"])
def test_other_robots_take_the_fused_build(name):
    from quadwbc import models

    robot = models.load(name)
    c = wbc.WholeBodyController(robot, reference=wbc.standing_reference(robot))
    assert c.builder.fused is not None
