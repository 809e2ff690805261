"""Arrays passed to compiled kernels by address: one ``int64`` table instead of many arguments.

A numba call costs about 0.2-0.6 µs per argument to dispatch (each argument's type is
checked and unboxed), more than the arithmetic of a small kernel. Arrays that never move
are recorded once in a table, row ``r`` = ``[address, shape[0], shape[1]]``, and a kernel
taking the table rebuilds them inside compiled code (:func:`vec`, :func:`ivec`,
:func:`i32vec`, :func:`mat`, :func:`mat_f`, :func:`mat_int`, :func:`mat_bool`:
``numba.carray`` / ``farray`` on the address). The simulator's step kernels
(``sim.address_table``) and the WBC's state and QP kernels (``wbc.kernels.addresses``) use
this one scheme; each raises its own package's error for a bad array.

A table holds raw addresses: it is valid while the arrays it names are alive and not
reallocated; :class:`AddressRows` keeps a reference to each. :func:`entry_point` skips the
dispatcher's type resolution too (about half of a one-argument call's cost), for a kernel
always called with arguments of one type.
"""

from __future__ import annotations

import numpy as np
from numba import carray, farray, njit, typeof, types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def voidptr(typingctx, address):  # pragma: no cover - compiled
    """The ``int64`` ``address`` as a ``void *`` (for ``carray`` / ``farray``)."""
    sig = types.voidptr(address)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], cgutils.voidptr_t)

    return sig, codegen


def entry_point(kernel, *example_args):
    """The compiled function of the ``@njit`` ``kernel`` for the types of ``example_args``.

    Calling it skips the dispatcher's type checks: pass arguments of exactly those types
    (a table and floats), nothing else. ``kernel`` is compiled (or loaded from its cache)
    for them, not run.
    """
    return kernel.compile(tuple(typeof(a) for a in example_args))


class AddressRows:
    """Addresses and shapes ``(n_rows, 3)`` of arrays kept alive here (module docstring).

    Row ``r`` is ``[address, shape[0], shape[1]]`` (``shape[1] = 0`` for vectors), or
    three integers of the caller's (:meth:`set_ints`: flags, sizes, C objects' addresses).
    A subclass names its package's error in :meth:`layout_error`.

    Args:
        n_rows: Number of rows.
    """

    def __init__(self, n_rows: int):
        self.table = np.zeros((n_rows, 3), dtype=np.int64)
        self._keep: list = [None] * n_rows

    def layout_error(self, row: int, array: np.ndarray, order: str, dtype) -> Exception:
        """The error for an ``array`` a kernel would read as something else."""
        return ValueError(f"address table row {row} needs a {order}-contiguous 1-D or 2-D "
                          f"{np.dtype(dtype)} array, got {array.dtype} {array.shape}")

    def set(self, row: int, array: np.ndarray, order: str = "C", dtype=np.float64) -> None:
        """Record ``array`` (of ``dtype``, contiguous in ``order``, 1-D or 2-D) at ``row``.

        Raises:
            The subclass's :meth:`layout_error`: another dtype, layout or number of
            dimensions (the kernel would read its memory as something else).
        """
        ok = array.flags.c_contiguous if order == "C" else array.flags.f_contiguous
        if not ok or array.ndim > 2 or array.dtype != dtype:
            raise self.layout_error(row, array, order, dtype)
        shape = array.shape + (0,) * (2 - array.ndim)
        self.table[row] = (array.ctypes.data, shape[0], shape[1])
        self._keep[row] = array

    def set_ints(self, row: int, a: int, b: int = 0, c: int = 0) -> None:
        """Three integers at ``row``."""
        self.table[row] = (a, b, c)


@njit(cache=True, nogil=True, inline="always")
def vec(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 1-D float array."""
    return carray(voidptr(tab[row, 0]), (tab[row, 1],), np.float64)


@njit(cache=True, nogil=True, inline="always")
def ivec(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 1-D ``int64`` array."""
    return carray(voidptr(tab[row, 0]), (tab[row, 1],), np.int64)


@njit(cache=True, nogil=True, inline="always")
def i32vec(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 1-D ``int32`` array."""
    return carray(voidptr(tab[row, 0]), (tab[row, 1],), np.int32)


@njit(cache=True, nogil=True, inline="always")
def mat(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 2-D C-ordered float array."""
    return carray(voidptr(tab[row, 0]), (tab[row, 1], tab[row, 2]), np.float64)


@njit(cache=True, nogil=True, inline="always")
def mat_int(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 2-D C-ordered ``int64`` array."""
    return carray(voidptr(tab[row, 0]), (tab[row, 1], tab[row, 2]), np.int64)


@njit(cache=True, nogil=True, inline="always")
def mat_bool(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 2-D C-ordered bool array."""
    return carray(voidptr(tab[row, 0]), (tab[row, 1], tab[row, 2]), np.bool_)


@njit(cache=True, nogil=True, inline="always")
def mat_f(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 2-D Fortran-ordered float array (Eigen's column-major matrices)."""
    return farray(voidptr(tab[row, 0]), (tab[row, 1], tab[row, 2]), np.float64)
