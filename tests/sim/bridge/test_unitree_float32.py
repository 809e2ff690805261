"""The WBC through Unitree SDK2's float32 messages: what single precision changes.

A lockstep run over the bridge is the in-process run with the wire's conversions (the
native test shows it bit for bit), so the WBC sees here exactly what a lockstep client of
``--bridge-types unitree`` would: the state as ``LowState_`` (float32, foot forces rounded
to N, contact from ``foot_force``), the command as ``LowCmd_`` (float32), each serialized
and read back. It cannot be the float64 run bit for bit; it must still trot the same way.
"""

import dataclasses

import numpy as np

from quadwbc.sim.app.options import ScenarioOptions
from quadwbc.sim.app.scenario import build_scenario, run_scenario
from quadwbc.sim.bridge.unitree_convert import UnitreeCodec
from quadwbc.sim.bridge.unitree_messages import LowCmd_, LowState_


class ThroughUnitreeTypes:
    """A controller behind Unitree's messages (module docstring)."""

    def __init__(self, inner, simulator):
        self.inner, self.simulator = inner, simulator
        self.codec = UnitreeCodec(simulator.robot)
        self.diagnostic_names = getattr(inner, "diagnostic_names", ())
        self.tick = 0

    def reset(self):
        self.tick = 0
        self.inner.reset()

    def diagnostics(self):
        return self.inner.diagnostics()

    def __call__(self, t, readings):
        state = self.codec.state_message(self.tick, readings, self.simulator.tick_tau)
        self.tick += 1
        seen = self.codec.readings_of(LowState_.deserialize(state.serialize()), t)
        cmd = self.codec.command_message(self.inner(t, seen))
        got = LowCmd_.deserialize(cmd.serialize())
        assert self.codec.command_problem(got) is None
        return self.codec.command_of(got)


def test_the_wbc_trots_the_same_through_unitrees_float32_messages():
    opt = ScenarioOptions(robot="go1", duration=4.0, seed=3)
    a = run_scenario(opt).log
    sc = build_scenario(opt)
    wired = dataclasses.replace(sc, controller=ThroughUnitreeTypes(sc.controller, sc.simulator))
    b = run_scenario(opt, scenario=wired).log
    assert a.stop_reason == b.stop_reason == "completed" and len(a) == len(b)
    dev_base = np.abs(a.q[:, :3] - b.q[:, :3]).max()
    dev_joint = np.abs(a.q[:, 7:] - b.q[:, 7:]).max()
    print(f"float32 Unitree messages vs float64: base position max deviation "
          f"{dev_base * 1e3:.2f} mm, joints {np.degrees(dev_joint):.2f} deg over 4 s")
    assert not np.array_equal(a.q, b.q)  # single precision shows
    walked = a.q[-1, 0] - a.q[0, 0]
    assert walked > 0.8 and abs((b.q[-1, 0] - b.q[0, 0]) - walked) < 0.1 * walked
    assert dev_base < 0.05
