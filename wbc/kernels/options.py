"""Compile options shared by every WBC kernel."""

#: ``numba.njit`` options: on-disk cache, no GIL, strict IEEE arithmetic (no fastmath, so
#: a kernel and its numpy oracle agree to rounding).
NJIT = {"cache": True, "nogil": True, "fastmath": False}
