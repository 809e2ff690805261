"""Processes of bridge tests: a free DDS domain per test, servers and clients, cleaned up."""

from __future__ import annotations

import contextlib
import itertools
import os
import socket
import subprocess
import sys

QUAD = [sys.executable, "-m", "quadwbc.sim.app.cli"]
_COUNTER = itertools.count()


def _free(domain: int) -> bool:
    for port in (7444 + 250 * domain, 7445 + 250 * domain):
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            try:
                s.bind(("127.0.0.1", port))
            except OSError:
                return False
    return True


def free_domain() -> int:
    """A DDS domain whose server port is free, different for each call and each process."""
    start = (os.getpid() * 7 + 13 * next(_COUNTER)) % 200 + 20
    for d in range(start, start + 200):
        if _free(d % 220 + 10):
            return d % 220 + 10
    raise RuntimeError("no free DDS domain")


def prefix() -> str:
    """Topic prefix unique to this process and call."""
    return f"t{os.getpid()}_{next(_COUNTER)}_"


def env() -> dict:
    return {**os.environ, "OMP_NUM_THREADS": "1"}


@contextlib.contextmanager
def started(*commands: list[str], envs: list[dict | None] | None = None):
    """Start processes; on exit, end those still running (by their own pid) and wait.

    ``envs``: each process's environment (None: ``env()``).
    """
    envs = [None] * len(commands) if envs is None else envs
    procs = [subprocess.Popen(c, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              env=env() if e is None else e) for c, e in zip(commands, envs)]
    try:
        yield procs
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
            p.communicate()


def finish(p: subprocess.Popen, timeout: float = 900) -> tuple[int, str, str]:
    """Wait for ``p``; its code, stdout and stderr."""
    out, err = p.communicate(timeout=timeout)
    return p.returncode, out, err
