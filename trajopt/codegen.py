"""Native code for CasADi functions: C generation + gcc, cached on disk by source hash.

CasADi evaluates ``SX`` functions in a virtual machine (about 4–10 ns per
instruction here). :func:`compile_functions` writes each function's C code
(``casadi.CodeGenerator``), compiles it to a shared library with ``gcc`` and loads it
back with ``casadi.external`` — same name, signature and sparsity, native speed. The
library is cached under :func:`cache_dir`, named by a hash of the function's serialized
expression graph (which fixes the C source), the flags, the compiler and CasADi's
version, so a problem whose functions did not change loads
in milliseconds. The functions compile in parallel (one process per CPU core). If the
compiler is missing or fails, the original functions are returned with a warning
(the virtual machine is 3–5x slower, never wrong).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

#: gcc flags: -O1 compiles the ~100 k-statement knot Hessian in ~12 s and runs it
#: 3–4x faster than the virtual machine; -O2 took 10x longer to compile and ran slower.
DEFAULT_FLAGS = ("-O1",)


@dataclass(frozen=True)
class Lazy:
    """A function generated only if its library is not cached.

    Attributes:
        name: The function's name (``make().name()``).
        key: A string that determines the function (its cache key).
        make: Zero-argument callable returning the function.
        reverse: Also compile its first-order reverse derivative (``adj1_<name>``), so
            the loaded function can be differentiated once in reverse mode (CasADi
            finds it by name in the library).
    """

    name: str
    key: str
    make: Callable[[], ca.Function]
    reverse: bool = False


@dataclass(frozen=True)
class CompileReport:
    """What :func:`compile_functions` did.

    Attributes:
        compiled: Names of the functions now native.
        cached: Names loaded from the cache (a subset of ``compiled``).
        failed: Names left in the virtual machine (compiler missing or failed).
        time: Wall time spent generating, compiling and loading [s].
    """

    compiled: tuple[str, ...] = ()
    cached: tuple[str, ...] = ()
    failed: tuple[str, ...] = ()
    time: float = 0.0


def cache_dir() -> Path:
    """``$QUADWBC_CACHE``, else ``$XDG_CACHE_HOME/quadwbc``, else ``~/.cache/quadwbc``."""
    root = os.environ.get("QUADWBC_CACHE")
    if root:
        return Path(root) / "casadi"
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(xdg) / "quadwbc" / "casadi"


def _library(item, flags: Sequence[str], compiler: str, prepared: bool) -> Path:
    """Cached library path of a function or :class:`Lazy`.

    Named by a hash of its serialized expression graph (which fixes the generated C;
    :attr:`Lazy.key` for a lazy one), the compiler, the flags and CasADi's version.
    """
    name, text = (item.name, item.key) if isinstance(item, Lazy) else (
        item.name(), item.serialize())
    reverse = isinstance(item, Lazy) and item.reverse
    key = hashlib.sha256("\0".join([name, text, compiler, *flags, ca.__version__,
                                    "prepared" if prepared else "",
                                    "reverse" if reverse else ""]).encode())
    return cache_dir() / f"{name}-{key.hexdigest()[:24]}.so"


def _name(item) -> str:
    return item.name if isinstance(item, Lazy) else item.name()


def _made(item) -> ca.Function:
    return item.make() if isinstance(item, Lazy) else item


def _source(fn: ca.Function, reverse: bool = False) -> str:
    gen = ca.CodeGenerator(f"{fn.name()}.c", {"with_header": False})
    gen.add(fn)
    if reverse:
        gen.add(fn.reverse(1))
    return gen.dump()


def compile_functions(functions: Sequence[ca.Function | Lazy], flags: Sequence[str] = DEFAULT_FLAGS,
                      compiler: str = "gcc", prepare: Callable | None = None,
                      ) -> tuple[list[ca.Function], CompileReport]:
    """Native versions of ``functions`` (same order), compiled or from the cache.

    Args:
        functions: CasADi functions (distinct names) or :class:`Lazy` ones.
        flags: Compiler flags (optimization level).
        compiler: The C compiler (``gcc`` is on every supported machine).
        prepare: Transformation applied before generating C (e.g. common-subexpression
            elimination), only when the library is not cached; the cache key is the
            untransformed function.

    Returns:
        ``(functions, report)``; a function that could not be compiled is returned
        unchanged (and named in ``report.failed``, with a warning).
    """
    t0 = time.perf_counter()
    flags = tuple(flags)
    libs = [_library(f, flags, compiler, prepare is not None) for f in functions]
    cached = tuple(_name(f) for f, so in zip(functions, libs, strict=True) if so.exists())
    todo = []
    for f, so in zip(functions, libs, strict=True):
        if not so.exists():
            fn = _made(f)
            rev = isinstance(f, Lazy) and f.reverse
            todo.append((fn, so, _source(prepare(fn) if prepare else fn, rev)))
    errors: dict[str, str] = {}
    if todo:
        exe = shutil.which(compiler)
        if exe is None:
            errors = {f.name(): f"{compiler} not found" for f, _, _ in todo}
        else:
            errors = _compile_all(exe, flags, todo)
    out, done, failed = [], [], []
    for f, so in zip(functions, libs, strict=True):
        if _name(f) not in errors:
            try:
                out.append(ca.external(_name(f), str(so)))
                done.append(_name(f))
                continue
            except RuntimeError as exc:  # e.g. a damaged cache file
                errors[_name(f)] = f"cannot load {so.name}: {str(exc).splitlines()[-1]}"
        out.append(_made(f))
        failed.append(_name(f))
    if failed:
        warnings.warn(
            f"could not compile {', '.join(failed)} ({'; '.join(sorted(set(errors.values())))});"
            " evaluating them in CasADi's virtual machine (slower, same results)",
            RuntimeWarning, stacklevel=2)
    cached = tuple(n for n in cached if n in done)
    return out, CompileReport(tuple(done), cached, tuple(failed), time.perf_counter() - t0)


def _compile_all(exe: str, flags: tuple[str, ...], todo) -> dict[str, str]:
    """Compile ``(fn, so, src)`` items, ``os.cpu_count()`` at a time; errors by name."""
    errors: dict[str, str] = {}
    cache = todo[0][1].parent
    try:
        cache.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        return {f.name(): f"cannot create {cache}: {exc}" for f, _, _ in todo}
    with tempfile.TemporaryDirectory(prefix="quadwbc-cg-") as tmp:
        pending = list(todo)
        running: list = []
        width = max(1, os.cpu_count() or 1)
        while pending or running:
            while pending and len(running) < width:
                f, so, src = pending.pop(0)
                c = Path(tmp) / f"{f.name()}.c"
                c.write_text(src)
                part = so.with_name(f"{so.name}.{os.getpid()}.part")  # same filesystem
                proc = subprocess.Popen(
                    [exe, "-shared", "-fPIC", *flags, "-o", str(part), str(c), "-lm"],
                    stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
                running.append((f, so, part, proc))
            f, so, part, proc = running.pop(0)
            _, err = proc.communicate()
            if proc.returncode != 0:
                part.unlink(missing_ok=True)
                errors[f.name()] = f"{Path(exe).name} exit {proc.returncode}: " + (
                    err.strip().splitlines() or ["no message"])[-1]
                continue
            try:
                os.replace(part, so)  # atomic: concurrent builders never see half a file
            except OSError as exc:
                errors[f.name()] = f"cannot write {so}: {exc}"
    return errors
