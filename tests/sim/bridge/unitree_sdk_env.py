"""Unitree SDK2 for Python for the tests: installed once into ``.unitree-sdk`` of the repo.

``sim.bridge.unitree_sdk.install`` (pip, no dependencies, two repairs). Where it cannot
be installed (no network, no C compiler) the tests that need it are skipped with the
reason, unless ``QUADWBC_REQUIRE_UNITREE_SDK`` is set (CI): then they fail.
"""

from __future__ import annotations

import fcntl
import os
import sys
from functools import lru_cache
from pathlib import Path

import pytest

from quadwbc.sim.bridge.unitree_sdk import install

ROOT = Path(__file__).resolve().parents[3]
TARGET = ROOT / ".unitree-sdk"


@lru_cache(maxsize=1)
def _install() -> tuple[Path | None, str]:
    try:
        with open(ROOT / ".unitree-sdk.lock", "w") as lock:  # xdist workers: one installs
            fcntl.flock(lock, fcntl.LOCK_EX)
            return install(TARGET), ""
    except (RuntimeError, OSError) as exc:
        return None, str(exc)


def sdk_dir() -> Path:
    """The directory holding ``unitree_sdk2py`` (skip or fail the test without it)."""
    where, why = _install()
    if where is None:
        text = f"unitree_sdk2py could not be installed: {why}"
        if os.environ.get("QUADWBC_REQUIRE_UNITREE_SDK"):
            pytest.fail(f"QUADWBC_REQUIRE_UNITREE_SDK is set but {text}", pytrace=False)
        pytest.skip(text)
    return where


def import_sdk() -> Path:
    """``sdk_dir()``, importable in this process too (on our cyclonedds)."""
    where = sdk_dir()
    if str(where) not in sys.path:
        sys.path.append(str(where))
    return where


def sdk_env() -> dict:
    """The environment of a client process that imports ``unitree_sdk2py``."""
    where = sdk_dir()
    path = os.environ.get("PYTHONPATH")
    return {**os.environ, "OMP_NUM_THREADS": "1",
            "PYTHONPATH": str(where) if not path else f"{where}{os.pathsep}{path}"}
