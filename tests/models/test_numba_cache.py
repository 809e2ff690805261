"""numba's cache goes to the user cache directory (~/.cache/quadwbc/numba/<digest>), not the
sources, and a change of any source a kernel depends on starts a new cache."""

import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from quadwbc.models import cache

PROBE = """
import numpy as np
from quadwbc.sim.run import _state_code
import numba
_state_code(np.zeros(19), np.zeros(18), np.ones(12), 20.0, 100.0)
print(numba.config.CACHE_DIR)
"""


def _probe(env_extra, tmp_path):
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", "QUADWBC_CACHE", "XDG_CACHE_HOME")}
    env.update(env_extra)
    out = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True,
                         text=True, timeout=300, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    return Path(out.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("env, expect", [
    ({"XDG_CACHE_HOME": "{tmp}/xdg"}, "{tmp}/xdg/quadwbc/numba/{digest}"),
    ({"QUADWBC_CACHE": "{tmp}/qc"}, "{tmp}/qc/numba/{digest}"),
    ({"NUMBA_CACHE_DIR": "{tmp}/mine", "XDG_CACHE_HOME": "{tmp}/xdg"}, "{tmp}/mine"),
], ids=["xdg", "QUADWBC_CACHE", "NUMBA_CACHE_DIR wins"])
def test_numba_caches_compiled_kernels_in_the_user_cache(tmp_path, env, expect):
    env = {k: v.format(tmp=tmp_path) for k, v in env.items()}
    where = _probe(env, tmp_path)
    assert where == Path(expect.format(tmp=tmp_path, digest=cache.kernel_source_digest()))
    assert any(where.rglob("*.nbi")), "the kernel's index was written there"


def _tree(root, files):
    for rel, text in files.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)


TREE = {
    "models/__init__.py": "",
    "models/consts.py": "N_LEGS = 4\n",
    "models/unused.py": "X = 1\n",
    "sim/__init__.py": "",
    "sim/kernel.py": ("import numba\nfrom quadwbc.models.consts import N_LEGS\n"
                      "from quadwbc.sim import (\n    helper,\n)\n"),
    "sim/helper.py": "from quadwbc.models import unused\n",
    "sim/cli.py": "import argparse\n",
    "sim/caller.py": '"""Calls the numba kernels."""\nfrom quadwbc.sim import kernel\n',
    "sim/lazy.py": "def f():\n    import numba.typed\n",
    "trajopt/__init__.py": "",
    "wbc/__init__.py": "",
}


@pytest.mark.parametrize("edit, changes", [
    ("models/consts.py", True),   # a constant a kernel module imports
    ("sim/helper.py", True),      # a submodule named in a parenthesised import
    ("models/unused.py", True),   # imported by the imported module: transitive
    ("sim/kernel.py", True),      # the kernel module itself
    ("sim/cli.py", False),        # no kernel reads it
    ("sim/caller.py", False),     # names numba and calls a kernel, but no kernel reads it
    ("sim/lazy.py", True),        # imports numba (inside a function)
], ids=lambda v: str(v))
def test_the_digest_follows_what_kernels_import_and_nothing_else(tmp_path, edit, changes):
    _tree(tmp_path, TREE)
    before = cache.kernel_source_digest(tmp_path)
    assert re.fullmatch(r"[0-9a-f]{16}", before)
    assert cache.kernel_source_digest(tmp_path) == before  # deterministic
    (tmp_path / edit).write_text((tmp_path / edit).read_text() + "# edited\n")
    assert (cache.kernel_source_digest(tmp_path) != before) is changes


def test_pruning_keeps_the_newest_and_recent_digests_and_leaves_other_folders(tmp_path):
    old = time.time() - 2 * cache.PRUNE_AGE_S
    dirs = [tmp_path / f"{i:016x}" for i in range(6)]
    for i, d in enumerate(dirs):
        d.mkdir()
        os.utime(d, (old + i, old + i))
    recent = tmp_path / "00000000000000aa"  # older digest, but used within PRUNE_AGE_S: kept
    recent.mkdir()
    os.utime(recent, (time.time() - 60, time.time() - 60))
    (tmp_path / "kernels_0fb58a").mkdir()  # numba's own layout of an older quadwbc: kept
    keep = tmp_path / "ffffffffffffffff"
    cache._prune(tmp_path, keep)
    left = sorted(p.name for p in tmp_path.iterdir())
    kept_old = [d.name for d in dirs[-(cache.KEEP_CACHES - 2):]]  # recent is the newest
    assert left == sorted(["kernels_0fb58a", recent.name, *kept_old])
