"""Arrays (and one C function) reached by address from compiled code: one argument per call.

A numba call costs about 0.2-0.6 µs per argument to dispatch (each argument's type is
checked and unboxed), more than the arithmetic of a small kernel. Arrays that never move
(the QP's buffers, DAQP's workspaces) are recorded once as rows ``[address, shape[0],
shape[1]]`` of an ``int64`` table; a kernel rebuilds them inside compiled code
(``numba.carray``). The same scheme as the simulator's address table (its step kernels),
kept here because ``wbc`` does not import ``sim``. :func:`call3` calls a C function of
three pointer arguments by its address (DAQP's ``daqp_quadprog``), so no Python-level
ctypes call sits between the kernels.
"""

from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba import carray, farray, njit, typeof, types
from numba.core import cgutils
from numba.extending import intrinsic

from quadwbc.wbc.errors import WBCError


@intrinsic
def voidptr(typingctx, address):  # pragma: no cover - compiled
    """The ``int64`` ``address`` as a ``void *``."""
    sig = types.voidptr(address)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], cgutils.voidptr_t)

    return sig, codegen


@intrinsic
def call3(typingctx, fn, a, b, c):  # pragma: no cover - compiled
    """Call ``void fn(void *, void *, void *)`` at address ``fn`` with addresses a, b, c."""
    sig = types.void(fn, a, b, c)

    def codegen(context, builder, signature, args):
        ptr = ir.IntType(8).as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [ptr, ptr, ptr])
        f = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(f, [builder.inttoptr(x, ptr) for x in args[1:]])
        return context.get_dummy_value()

    return sig, codegen


@njit(cache=True, nogil=True, inline="always")
def vec(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 1-D float array."""
    return carray(voidptr(tab[row, 0]), (tab[row, 1],), np.float64)


@njit(cache=True, nogil=True, inline="always")
def mat(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 2-D C-ordered float array."""
    return carray(voidptr(tab[row, 0]), (tab[row, 1], tab[row, 2]), np.float64)


@njit(cache=True, nogil=True, inline="always")
def ivec(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 1-D ``int64`` array."""
    return carray(voidptr(tab[row, 0]), (tab[row, 1],), np.int64)


@njit(cache=True, nogil=True, inline="always")
def i32vec(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 1-D ``int32`` array."""
    return carray(voidptr(tab[row, 0]), (tab[row, 1],), np.int32)


def entry_point(kernel, *example_args):
    """The compiled function of ``kernel`` for the types of ``example_args``.

    Calling it skips the dispatcher's type resolution: pass arguments of exactly those
    types. ``kernel`` is compiled (or loaded from its cache) for them, not run.
    """
    return kernel.compile(tuple(typeof(a) for a in example_args))


class AddressTable:
    """Rows ``[address, shape[0], shape[1]]`` of arrays kept alive here (module docstring).

    Args:
        n_rows: Number of rows.
    """

    def __init__(self, n_rows: int):
        self.table = np.zeros((n_rows, 3), dtype=np.int64)
        self._keep: list = [None] * n_rows

    def set(self, row: int, array: np.ndarray, dtype=np.float64, order: str = "C") -> None:
        """Record the 1-D or 2-D ``array`` of ``dtype``, contiguous in ``order``, at ``row``.

        Raises:
            WBCError: Another dtype, layout or number of dimensions.
        """
        ok = array.flags.c_contiguous if order == "C" else array.flags.f_contiguous
        if not ok or array.ndim > 2 or array.dtype != dtype:
            raise WBCError(f"wbc: address table row {row} needs a {order}-contiguous 1-D or "
                           f"2-D {np.dtype(dtype)} array, got {array.dtype} {array.shape}")
        shape = array.shape + (0,) * (2 - array.ndim)
        self.table[row] = (array.ctypes.data, shape[0], shape[1])
        self._keep[row] = array

    def set_ints(self, row: int, a: int, b: int = 0, c: int = 0) -> None:
        """Three integers at ``row`` (addresses of C objects, sizes)."""
        self.table[row] = (a, b, c)


@njit(cache=True, nogil=True, inline="always")
def mat_f(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 2-D Fortran-ordered float array (Eigen's column-major matrices)."""
    return farray(voidptr(tab[row, 0]), (tab[row, 1], tab[row, 2]), np.float64)


@njit(cache=True, nogil=True, inline="always")
def mat_bool(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 2-D C-ordered bool array."""
    return carray(voidptr(tab[row, 0]), (tab[row, 1], tab[row, 2]), np.bool_)
