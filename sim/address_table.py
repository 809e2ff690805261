"""Arrays passed to compiled kernels by address: one ``int64`` table instead of many arguments.

A numba call costs about 0.2-0.6 µs per argument to dispatch (each argument's type is
checked and unboxed), more than the arithmetic of a small kernel. Arrays that never move
(a simulator's state buffers and arenas, Pinocchio's ``data.J``, ``data.oMi`` /
``data.oMf`` placements, ``data.ddq``) are recorded once in an :class:`ArrayTable`, row
``r`` = ``[address, shape[0], shape[1]]``, and a kernel taking the table rebuilds them
inside compiled code (:func:`vec`, :func:`mat`, :func:`mat_f`, :func:`mat_int`,
:func:`mat_bool`: ``numba.carray`` / ``farray`` on the address).

A table holds raw addresses: it is valid while the arrays it names are alive and not
reallocated; :class:`ArrayTable` keeps a reference to each. :func:`entry_point` skips the
dispatcher's type resolution too (about half of a one-argument call's cost), for a kernel
always called with arguments of one type.
"""

from __future__ import annotations

import numpy as np
from numba import carray, farray, njit, typeof, types
from numba.core import cgutils
from numba.extending import intrinsic

from quadwbc.sim.errors import InvalidParameter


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
    (an ``ArrayTable.table`` and floats), nothing else. ``kernel`` is compiled (or loaded
    from its cache) for them, not run.
    """
    return kernel.compile(tuple(typeof(a) for a in example_args))


class ArrayTable:
    """Addresses and shapes ``(n_rows, 3)`` of arrays (module docstring).

    Row ``r`` is ``[address, shape[0], shape[1]]`` (``shape[1] = 0`` for vectors), or
    three integers of the caller's (:meth:`set_ints`: flags).

    Args:
        n_rows: Number of rows.
    """

    def __init__(self, n_rows: int):
        self.table = np.zeros((n_rows, 3), dtype=np.int64)
        self._keep: list = [None] * n_rows

    def set(self, row: int, array: np.ndarray, order: str = "C", dtype=np.float64) -> None:
        """Record ``array`` (of ``dtype``, contiguous in ``order``, 1-D or 2-D) at ``row``.

        Raises:
            InvalidParameter: Another dtype, layout or number of dimensions (the kernel
                would read its memory as something else).
        """
        ok = array.flags.c_contiguous if order == "C" else array.flags.f_contiguous
        if not ok or array.ndim > 2 or array.dtype != dtype:
            raise InvalidParameter(
                f"ArrayTable row {row}", f"a {array.dtype} array of shape {array.shape}",
                f"a {order}-contiguous 1-D or 2-D {np.dtype(dtype)} array")
        shape = array.shape + (0,) * (2 - array.ndim)
        self.table[row] = (array.ctypes.data, shape[0], shape[1])
        self._keep[row] = array

    def set_ints(self, row: int, a: int, b: int = 0, c: int = 0) -> None:
        """Three integers at ``row`` (flags, sizes)."""
        self.table[row] = (a, b, c)


@njit(cache=True, nogil=True, inline="always")
def vec(tab, row):  # pragma: no cover - compiled
    """Row ``row`` as a 1-D float array."""
    return carray(voidptr(tab[row, 0]), (tab[row, 1],), np.float64)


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
