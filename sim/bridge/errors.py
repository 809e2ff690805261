"""The bridge's errors: each one line saying what was wrong and what is allowed."""

from quadwbc.sim.errors import SimError


class BridgeError(SimError):
    """The middleware bridge cannot start or go on (an address, a port, a peer)."""
