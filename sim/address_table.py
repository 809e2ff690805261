"""The simulator's address tables: :class:`ArrayTable` over ``models.address_table``.

The step kernels receive arrays that never move (a simulator's state buffers and arenas,
Pinocchio's ``data.J``, ``data.oMi`` / ``data.oMf`` placements, ``data.ddq``) as rows of one
``int64`` table (``models.address_table``: the scheme, its accessors and
:func:`entry_point`); a bad array raises the simulator's :class:`InvalidParameter`.
"""

from __future__ import annotations

import numpy as np

from quadwbc.models.address_table import (  # noqa: F401 - the accessors, re-exported
    AddressRows,
    entry_point,
    mat,
    mat_bool,
    mat_f,
    mat_int,
    vec,
    voidptr,
)
from quadwbc.sim.errors import InvalidParameter


class ArrayTable(AddressRows):
    """Addresses and shapes ``(n_rows, 3)`` of arrays (``models.address_table``).

    Args:
        n_rows: Number of rows.
    """

    def layout_error(self, row: int, array: np.ndarray, order: str, dtype) -> Exception:
        """:class:`InvalidParameter`: another dtype, layout or number of dimensions."""
        return InvalidParameter(
            f"ArrayTable row {row}", f"a {array.dtype} array of shape {array.shape}",
            f"a {order}-contiguous 1-D or 2-D {np.dtype(dtype)} array")
