"""A unitree_sdk2py client that holds the joints, sending bad commands on the way.

It answers each ``rt/lowstate`` with a joint-holding PD (``LowCmd_``, CRC set). State 5: a
wrong CRC; 10: NaN on FL_1 (CRC right); 15: a negative kd; 20: a second publisher sends
a command; from the start: a writer of Unitree's humanoid ``unitree_hg`` ``LowCmd_`` on the
same topic. Each bad command is followed by the good one of the same state. It ends
after ``argv[2]`` good commands.
"""

import math
import sys
import threading

from unitree_sdk2py.core.channel import (
    ChannelFactoryInitialize,
    ChannelPublisher,
    ChannelSubscriber,
)
from unitree_sdk2py.idl.default import unitree_go_msg_dds__LowCmd_, unitree_hg_msg_dds__LowCmd_
from unitree_sdk2py.idl.unitree_go.msg.dds_ import LowCmd_, LowState_
from unitree_sdk2py.idl.unitree_hg.msg.dds_ import LowCmd_ as HumanoidLowCmd_
from unitree_sdk2py.utils.crc import CRC


def main(domain: int, n_good: int) -> int:
    ChannelFactoryInitialize(domain, "lo")
    crc = CRC()
    foreign = ChannelPublisher("rt/lowcmd", HumanoidLowCmd_)
    foreign.Init()
    pub = ChannelPublisher("rt/lowcmd", LowCmd_)
    pub.Init()
    intruder = ChannelPublisher("rt/lowcmd", LowCmd_)
    intruder.Init()
    seen, done = [0], threading.Event()

    def command(state, **change):
        cmd = unitree_go_msg_dds__LowCmd_()
        for i in range(12):
            m = cmd.motor_cmd[i]
            m.mode, m.q, m.dq, m.kp, m.kd, m.tau = 1, state.motor_state[i].q, 0.0, 40.0, 2.0, 0.0
        for key, value in change.items():
            setattr(cmd.motor_cmd[4], key, value)
        cmd.crc = crc.Crc(cmd)
        return cmd

    def on_state(state):
        k = seen[0]
        if done.is_set():
            return
        good = command(state)
        if k == 5:
            bad = command(state)
            bad.crc ^= 1
            pub.Write(bad)
        if k == 10:
            pub.Write(command(state, q=math.nan))
        if k == 15:
            pub.Write(command(state, kd=-1.0))
        if k == 20:
            intruder.Write(good)
        pub.Write(good)
        foreign.Write(unitree_hg_msg_dds__LowCmd_())
        seen[0] = k + 1
        if seen[0] >= n_good:
            done.set()

    sub = ChannelSubscriber("rt/lowstate", LowState_)
    sub.Init(on_state, 10)
    return 0 if done.wait(600) else 1


if __name__ == "__main__":
    sys.exit(main(int(sys.argv[1]), int(sys.argv[2])))
