"""Where quadwbc caches compiled code: the user's cache directory, not the source tree.

``cache_root()`` is ``$QUADWBC_CACHE``, else ``$XDG_CACHE_HOME/quadwbc``, else
``~/.cache/quadwbc``. Importing this module points numba's on-disk cache (``cache=True``
kernels) at ``<cache_root>/numba`` by setting ``NUMBA_CACHE_DIR`` — unless the variable is
already set, which then wins. It must run before numba is imported: ``trajopt``, ``wbc`` and
``sim`` import it first.

The cache is keyed by the sources of the compiled code: numba invalidates a cached kernel
only when *its own* file changes, not when a constant or an ``@njit`` function it uses from
another module does (a stale kernel then runs with the old value, silently). So the
directory is ``<cache_root>/numba/<digest>``, where the digest hashes the text of every
package module that imports numba and of every package module those import, transitively
(:func:`kernel_source_digest`): an upgrade or an edit of any of them starts a new cache; an
edit elsewhere (the command line, the docs, a module that only calls kernels or names
numba in its text) keeps it, so such an edit does not recompile every kernel. Digests
beyond the newest ``KEEP_CACHES`` are removed once unused for ``PRUNE_AGE_S``.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import time
from pathlib import Path

#: The environment variable numba reads its cache directory from (at its import).
NUMBA_CACHE_ENV = "NUMBA_CACHE_DIR"


def cache_root() -> Path:
    """``$QUADWBC_CACHE``, else ``$XDG_CACHE_HOME/quadwbc``, else ``~/.cache/quadwbc``."""
    root = os.environ.get("QUADWBC_CACHE")
    if root:
        return Path(root)
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(xdg) / "quadwbc"


#: The folders installed as ``quadwbc.<name>`` (siblings in a checkout and in site-packages).
PACKAGES = ("models", "trajopt", "wbc", "sim")

#: How many source digests' caches to keep under ``<cache_root>/numba`` at least.
KEEP_CACHES = 3

#: A cache used within this many seconds is never removed (other checkouts in use).
PRUNE_AGE_S = 86400.0

_NUMBA_IMPORT = re.compile(r"^\s*(?:import\s+numba\b|from\s+numba\b)", re.MULTILINE)

_IMPORT = re.compile(r"^\s*(?:from\s+quadwbc\.([\w.]+)\s+import\s+(\([^)]*\)|[^\n]*)"
                     r"|import\s+quadwbc\.([\w.]+))", re.MULTILINE)


def _module_files(root: Path, dotted: str, names: str) -> list[Path]:
    """The files ``from quadwbc.<dotted> import <names>`` may read.

    They are the module, its package's ``__init__``, and ``<dotted>/<name>.py`` for names
    that are submodules.
    """
    base = root.joinpath(*dotted.split("."))
    out = [base.with_suffix(".py"), base / "__init__.py"]
    out += [base / f"{n}.py" for n in re.findall(r"\w+", names)]
    return [p for p in out if p.is_file()]


def kernel_source_digest(root: Path | None = None) -> str:
    """A digest of the compiled code's sources under ``root`` (the folder holding PACKAGES).

    ``D = sha256(Σ_files relpath ‖ text)`` over the closure ``C``: the modules with an
    ``import numba`` or ``from numba`` statement, then every ``quadwbc`` module a member
    of ``C`` imports, until no file is added.

    Args:
        root: The folder holding ``models/``, ``trajopt/``, ``wbc/``, ``sim/``; default the
            installed package's.

    Returns:
        The first 16 hex digits of ``D``.
    """
    root = Path(__file__).resolve().parent.parent if root is None else Path(root)
    texts = {p: p.read_text(encoding="utf-8") for pkg in PACKAGES
             for p in (root / pkg).rglob("*.py")}
    todo = [p for p, text in texts.items() if _NUMBA_IMPORT.search(text)]
    closure = set(todo)
    while todo:
        for m in _IMPORT.finditer(texts[todo.pop()]):
            dotted, names = (m.group(1), m.group(2)) if m.group(1) else (m.group(3), "")
            for dep in _module_files(root, dotted, names):
                if dep not in closure and dep in texts:
                    closure.add(dep)
                    todo.append(dep)
    h = hashlib.sha256()
    for p in sorted(closure):
        h.update(p.relative_to(root).as_posix().encode() + b"\0" + texts[p].encode() + b"\0")
    return h.hexdigest()[:16]


_DIGEST_NAME = re.compile(r"[0-9a-f]{16}")


def _prune(parent: Path, keep: Path) -> None:
    """Remove digest folders under ``parent`` beyond the ``KEEP_CACHES`` newest (best effort).

    Only folders named like a digest and untouched for ``PRUNE_AGE_S`` are removed (several
    checkouts in use at once each keep theirs); anything else there is left alone.
    """
    try:
        dirs = sorted((d for d in parent.iterdir()
                       if d.is_dir() and d != keep and _DIGEST_NAME.fullmatch(d.name)),
                      key=lambda d: d.stat().st_mtime, reverse=True)
    except OSError:
        return
    now = time.time()
    for d in dirs[KEEP_CACHES - 1:]:
        try:
            if now - d.stat().st_mtime > PRUNE_AGE_S:
                shutil.rmtree(d, ignore_errors=True)
        except OSError:
            pass


def _stat_key(root: Path) -> str:
    """A cheap key of the sources' state: every module's path, size and mtime (stat only)."""
    h = hashlib.sha256()
    for pkg in PACKAGES:
        for p in sorted((root / pkg).rglob("*.py")):
            st = p.stat()
            h.update(f"{p}\0{st.st_size}\0{st.st_mtime_ns}\0".encode())
    return h.hexdigest()[:32]


def _memoized_digest(parent: Path) -> str:
    """``kernel_source_digest()``, remembered in ``parent/digests.txt`` by ``_stat_key``.

    Reading and hashing the sources costs tens of ms; the stat walk a few. The memo keeps
    the last 16 keys; a memo that cannot be read or written is ignored.
    """
    root = Path(__file__).resolve().parent.parent
    key = _stat_key(root)
    memo = parent / "digests.txt"
    try:
        lines = memo.read_text().splitlines()
    except OSError:
        lines = []
    for line in lines:
        k, _, d = line.partition(" ")
        if k == key and _DIGEST_NAME.fullmatch(d):
            return d
    digest = kernel_source_digest(root)
    try:
        parent.mkdir(parents=True, exist_ok=True)
        tmp = memo.with_name(f"digests.{os.getpid()}.tmp")
        tmp.write_text("\n".join([*lines[-15:], f"{key} {digest}"]) + "\n")
        tmp.replace(memo)
    except OSError:
        pass
    return digest


def numba_cache_dir() -> Path:
    """Numba's cache directory.

    ``$NUMBA_CACHE_DIR`` if set, else ``cache_root() / "numba" / kernel_source_digest()``.
    """
    return Path(os.environ.get(NUMBA_CACHE_ENV) or _default_numba_dir())


def _default_numba_dir() -> Path:
    parent = cache_root() / "numba"
    return parent / _memoized_digest(parent)


if NUMBA_CACHE_ENV not in os.environ:
    _dir = _default_numba_dir()
    os.environ[NUMBA_CACHE_ENV] = str(_dir)
    if not _dir.is_dir():  # a new digest: the first process with it clears the old ones
        _prune(_dir.parent, _dir)
