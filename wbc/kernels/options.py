"""Compile options shared by every WBC kernel."""

#: ``numba.njit`` options: on-disk cache, no GIL, strict IEEE arithmetic (no fastmath, so
#: a kernel and its numpy oracle agree to rounding).
NJIT = {"cache": True, "nogil": True, "fastmath": False}

#: Stand-in for an infinite bound (ProxQP and the qpsolvers conversion treat it as none);
#: ``wbc.constraints.INF`` is this value.
INF = 1e20
