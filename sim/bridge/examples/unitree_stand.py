"""A Unitree SDK2 low-level client: crouch, then stand up with a joint PD (Go1/Go2).

Written only against Unitree SDK2 for Python (``unitree_sdk2py``: ``ChannelFactoryInitialize``,
``ChannelPublisher``, ``ChannelSubscriber``, ``LowCmd_``, ``LowState_``, ``CRC``,
``RecurrentThread``), in the structure of Unitree's go2 low-level stand example: read
``rt/lowstate``; every ``dt`` move the targets linearly from the first joint angles to a
crouch, then to the stand pose, then hold it; publish ``rt/lowcmd`` with ``q, dq, kp, kd,
tau`` per motor (Unitree's order FR, FL, RR, RL; hip, thigh, calf) and its CRC. Nothing of
quadwbc is imported: the same script drives a robot or any simulator speaking
``unitree_go``'s messages. Against quadwbc's simulator::

    quad sim --serve --bridge-types unitree --robot go2 --domain 1 --duration 4
    PYTHONPATH=.unitree-sdk python sim/bridge/examples/unitree_stand.py --domain 1 lo

It prints the final joint error and exits 0 once the hold is over.
"""

import argparse
import sys
import threading
import time

from unitree_sdk2py.core.channel import (
    ChannelFactoryInitialize,
    ChannelPublisher,
    ChannelSubscriber,
)
from unitree_sdk2py.idl.default import unitree_go_msg_dds__LowCmd_
from unitree_sdk2py.idl.unitree_go.msg.dds_ import LowCmd_, LowState_
from unitree_sdk2py.utils.crc import CRC
from unitree_sdk2py.utils.thread import RecurrentThread

POS_STOP_F = 2.146e9  # Unitree's "no position target"
VEL_STOP_F = 16000.0  # and "no velocity target"
CROUCH = [0.0, 1.0, -2.0, 0.0, 1.0, -2.0, 0.0, 1.0, -2.0, 0.0, 1.0, -2.0]
STAND = [0.0, 0.67, -1.3, 0.0, 0.67, -1.3, 0.0, 0.67, -1.3, 0.0, 0.67, -1.3]


class Stand:
    """The stand-up sequence: first state -> ``CROUCH`` -> ``STAND`` -> held.

    ``n_crouch``, ``n_stand``, ``n_hold``: the ticks of each phase.
    """

    def __init__(self, kp, kd, n_crouch, n_stand, n_hold):
        self.kp, self.kd = kp, kd
        self.n = (n_crouch, n_stand, n_hold)
        self.count = 0
        self.start = None
        self.state = None
        self.have_state = threading.Event()
        self.done = threading.Event()
        self.crc = CRC()
        self.cmd = unitree_go_msg_dds__LowCmd_()
        self.cmd.head[0], self.cmd.head[1] = 0xFE, 0xEF
        self.cmd.level_flag = 0xFF
        for m in self.cmd.motor_cmd:
            m.mode, m.q, m.dq, m.kp, m.kd, m.tau = 0x01, POS_STOP_F, VEL_STOP_F, 0.0, 0.0, 0.0

    def on_state(self, msg: LowState_):
        """The subscriber's handler: keep the newest state."""
        self.state = msg
        self.have_state.set()

    def targets(self):
        """The 12 joint targets of this tick (linear interpolation per phase)."""
        n1, n2, _ = self.n
        k = self.count
        if k < n1:
            a, b, s = self.start, CROUCH, (k + 1) / n1
        else:
            a, b, s = CROUCH, STAND, min((k + 1 - n1) / n2, 1.0)
        return [(1 - s) * x + s * y for x, y in zip(a, b)]

    def write(self, pub):
        """One tick of the writer thread: the targets, the CRC, publish (until done)."""
        if self.done.is_set():
            return
        if self.start is None:
            self.start = [self.state.motor_state[i].q for i in range(12)]
        for i, q in enumerate(self.targets()):
            m = self.cmd.motor_cmd[i]
            m.q, m.dq, m.kp, m.kd, m.tau = q, 0.0, self.kp, self.kd, 0.0
        self.cmd.crc = self.crc.Crc(self.cmd)
        pub.Write(self.cmd)
        self.count += 1
        if self.count >= sum(self.n):
            self.done.set()


def main(argv=None) -> int:
    """Crouch, stand, hold; 0 when done."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("interface", nargs="?", default="lo", help="network interface")
    ap.add_argument("--domain", type=int, default=1, help="DDS domain id")
    ap.add_argument("--dt", type=float, default=0.002, help="command period [s]")
    ap.add_argument("--kp", type=float, default=60.0)
    ap.add_argument("--kd", type=float, default=5.0)
    ap.add_argument("--crouch", type=float, default=1.0, help="time to the crouch [s]")
    ap.add_argument("--stand", type=float, default=1.0, help="time to the stand pose [s]")
    ap.add_argument("--hold", type=float, default=2.0, help="time holding it [s]")
    ap.add_argument("--wait", type=float, default=600.0, help="wait for a state [s]")
    args = ap.parse_args(argv)

    ChannelFactoryInitialize(args.domain, args.interface)
    stand = Stand(args.kp, args.kd, *(max(1, round(t / args.dt))
                                      for t in (args.crouch, args.stand, args.hold)))
    sub = ChannelSubscriber("rt/lowstate", LowState_)
    sub.Init(stand.on_state, 10)
    pub = ChannelPublisher("rt/lowcmd", LowCmd_)
    pub.Init()
    if not stand.have_state.wait(args.wait):
        print(f"unitree_stand: no rt/lowstate within {args.wait:g} s", file=sys.stderr)
        return 1
    thread = RecurrentThread(interval=args.dt, target=stand.write, args=(pub,),
                             name="lowcmd")
    thread.Start()
    while not stand.done.wait(0.1):
        pass
    time.sleep(0.1)  # the last state in
    err = max(abs(stand.state.motor_state[i].q - STAND[i]) for i in range(12))
    print(f"unitree_stand: done after {stand.count} commands; largest joint error "
          f"{err:.3f} rad")
    return 0


if __name__ == "__main__":
    sys.exit(main())
