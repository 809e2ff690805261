"""The WBC's address tables over ``models.address_table``, and one C function by address.

The QP's buffers and DAQP's workspaces never move: they are rows ``[address, shape[0],
shape[1]]`` of one ``int64`` table (``models.address_table``: the scheme, shared with the
simulator's step kernels, its accessors and :func:`entry_point`); a bad array raises
:class:`WBCError`. :func:`call3` calls a C function of three pointer arguments by its
address (DAQP's ``daqp_quadprog``), so no Python-level ctypes call sits between the kernels.
"""

from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

from quadwbc.models.address_table import (  # noqa: F401 - the accessors, re-exported
    AddressRows,
    entry_point,
    i32vec,
    ivec,
    mat,
    mat_bool,
    mat_f,
    vec,
    voidptr,
)
from quadwbc.wbc.errors import WBCError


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


class AddressTable(AddressRows):
    """Rows ``[address, shape[0], shape[1]]`` of arrays kept alive here (module docstring).

    Args:
        n_rows: Number of rows.
    """

    def layout_error(self, row: int, array: np.ndarray, order: str, dtype) -> Exception:
        """:class:`WBCError`: another dtype, layout or number of dimensions."""
        return WBCError(f"wbc: address table row {row} needs a {order}-contiguous 1-D or "
                        f"2-D {np.dtype(dtype)} array, got {array.dtype} {array.shape}")
